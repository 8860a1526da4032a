#!/usr/bin/env bash
# cmake --install into a temporary prefix, then another project against the install: the
# examples/library project with find_package(ctap CONFIG REQUIRED), and the same program built
# with pkg-config alone. Both plan the real-world case with the installed policy.
#   tests/cli/install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
"$tmp/prefix/bin/ctap" check >/dev/null
cmake -S "$src/examples/library" -B "$tmp/example" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/example" -j2 >/dev/null
out=$("$tmp/example/plan_realworld")
echo "$out"
grep -q "^success 1" <<<"$out"
# the policy comes from the install tree, not from the source tree
grep -q "^policy $tmp/prefix/share/ctap/data/policy/policy.ctp$" <<<"$out"
export PKG_CONFIG_PATH="$tmp/prefix/lib/pkgconfig"
# shellcheck disable=SC2046
g++ -std=c++17 -O1 "$src/examples/library/main.cpp" -o "$tmp/plan_pc" $(pkg-config --cflags --libs ctap)
"$tmp/plan_pc" | grep -q "^success 1"
echo "install: find_package and pkg-config builds plan from $tmp/prefix"
