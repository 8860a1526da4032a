#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (CTAP_SANITIZE=ON) in
# build-asan/: any report fails the run. Left out: building the downstream examples (one builds
# ctap again, one installs it), the Python module (the interpreter is not built with ASan), the
# long training tests and `ctap train` end to end (minutes under ASan; the other training tests
# run) and the command-line suite checks (the generators and checks they call run in the unit
# tests), so that the whole of scripts/test.sh stays within CI's half hour.
# Needs scripts/setup.sh's packages. Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" \
  -DCTAP_SANITIZE=ON -DCTAP_PYTHON=OFF >/dev/null
cmake --build build-asan -j"$(nproc)" --target ctap ctap_tests
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The tests that render through MuJoCo's EGL context: the GL driver (Mesa, loaded with dlopen and
# unloaded at exit, so its frames cannot be named or suppressed) keeps allocations to the end.
# They run with every check but leak detection.
render='^(Pictures\.MujocoRendersOffscreen|cli\.compare_default|cli\.plan_video)$'
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" \
  -E "^(example\.library_from_another_project|example\.install_find_package_and_pkg_config|Trainer\.LearnsObstacleFreeReaching|Trainer\.TrainsAnyTeamWithEitherAlgorithm|cli\.train_module|cli\.paper_suite_checks)$|$render" "$@"
ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -R "$render" "$@"
