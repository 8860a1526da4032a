#!/usr/bin/env bash
# Set up (packages, configure, build) and run the main job on the embedded default scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/ctap compare --out out/compare "$@"
