#!/usr/bin/env bash
# Set up (packages, configure, build) and run the whole test suite: the fast tier first
# (scripts/quick-test.sh: format check, unit and command-line tests), so that a broken build
# fails in minutes; then the slow tests; then everything again under ASan and UBSan
# (scripts/sanitize.sh, in build-asan/).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/quick-test.sh --built
scripts/quick-test.sh --built --slow
scripts/sanitize.sh
