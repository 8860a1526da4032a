#!/usr/bin/env bash
# cmake --install into a temporary prefix, then another project against the install: the
# examples/library project with find_package(ctap CONFIG REQUIRED), the same program built with
# pkg-config alone, and the installed Python module (when built). Each plans the real-world case
# with the installed policy.
#   tests/cli/install.sh BUILD_DIR SOURCE_DIR [PYTHON]
set -euo pipefail
build=$1
src=$2
python=${3:-/usr/bin/python3}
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
# include/ alone on the include path: every public header as <ctap/...>, and each one compiles
# from there (no header includes one that is not installed)
cflags=$(pkg-config --cflags ctap)
if grep -q "include/ctap" <<<"$cflags"; then
  echo "pkg-config --cflags ctap names include/ctap: $cflags" >&2
  exit 1
fi
(cd "$tmp/prefix/include" && find ctap -name '*.hpp' | sort | sed 's/.*/#include <&>/') >"$tmp/all.cpp"
test "$(wc -l <"$tmp/all.cpp")" -gt 40
# shellcheck disable=SC2086
g++ -std=c++17 -fsyntax-only $cflags "$tmp/all.cpp"
# the facade's own example, as its header gives it, compiles as C++17
{
  echo '#include <iostream>'
  sed -n 's@^//   @@p' "$tmp/prefix/include/ctap/api/api.hpp"
} | awk '/^#include/ {print; next} {body = body $0 "\n"} END {printf "int main() {\n%s}\n", body}' \
  >"$tmp/example.cpp"
# shellcheck disable=SC2086
g++ -std=c++17 -fsyntax-only -Wall -Werror $cflags "$tmp/example.cpp"
# shellcheck disable=SC2046
g++ -std=c++17 -O1 "$src/examples/library/main.cpp" -o "$tmp/plan_pc" $(pkg-config --cflags --libs ctap)
"$tmp/plan_pc" | grep -q "^success 1"
site="$tmp/prefix/lib/python3/dist-packages"
if [ -d "$site/ctap" ]; then
  PYTHONPATH="$site" "$python" -c "
import ctap, sys
assert ctap.__file__.startswith('$site'), ctap.__file__
assert ctap.default_policy_path() == '$tmp/prefix/share/ctap/data/policy/policy.ctp'
data = '$tmp/prefix/share/ctap/data/'
assert ctap.shipped_policy_paths() == [data + t + '/policy.ctp' for t in (
    'policy', 'policy-3uav', 'policy-3uav-3winch', 'policy-4uav-coltrans')], ctap.shipped_policy_paths()
r = ctap.solve(ctap.realworld())
print('python', r.success, r.trajectory.platform.shape)
sys.exit(0 if r.success else 1)"
fi
echo "install: find_package, pkg-config and Python plan from $tmp/prefix"
