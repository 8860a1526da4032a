#!/usr/bin/env bash
# The fast tier (a few minutes on 2 cores once built): every C++ file clang-format clean, then the
# unit and command-line tests without the slow ones (the long training run, the downstream builds,
# the browser, video and MPI checks). scripts/test.sh runs it first, then the slow ones.
#   scripts/quick-test.sh           set up and build (scripts/setup.sh), then test
#   scripts/quick-test.sh --built   test the existing build/ only
#   scripts/quick-test.sh --slow    (with --built) the slow tests alone, no format check
set -euo pipefail
cd "$(dirname "$0")/.."
built=0 only_slow=0
while [ $# -gt 0 ]; do
  case "$1" in
    --built) built=1 ;;
    --slow) only_slow=1 ;;
    *) break ;;
  esac
  shift
done
[ "$built" = 1 ] || scripts/setup.sh
slow='^(Trainer\.LearnsObstacleFreeReaching|Trainer\.TrainsAnyTeamWithEitherAlgorithm|example\..*'
slow+='|cli\.viewer_in_a_browser|cli\.plan_video'
slow+='|cli\.bench_mpirun_shards|cli\.bench_resume_after_kill|cli\.train_module|cli\.paper_suite_checks)$'
if [ "$only_slow" = 1 ]; then
  exec ctest --test-dir build --output-on-failure -j"$(nproc)" -R "$slow" "$@"
fi
echo "quick-test: clang-format" >&2
git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror
ctest --test-dir build --output-on-failure -j"$(nproc)" -E "$slow" "$@"
