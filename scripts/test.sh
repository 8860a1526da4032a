#!/usr/bin/env bash
# Set up (packages, configure, build) and run the whole test suite, then again under ASan and
# UBSan (scripts/sanitize.sh, in build-asan/).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
scripts/sanitize.sh
