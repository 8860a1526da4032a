#!/usr/bin/env bash
# Builds the libFuzzer programs (clang, ASan + UBSan) in build-fuzz/ and runs each for a while.
#   tests/fuzz/run.sh [SECONDS [TARGET...]]    default: 60 s each, every target
# Inputs the fuzzer finds interesting grow build-fuzz/corpus/TARGET (seeded from
# tests/fuzz/corpus/TARGET); a crash, hang or leak stops that target and leaves its input in
# build-fuzz/artifacts/TARGET/. Fix it, then keep the input in tests/fuzz/regressions/TARGET/
# (the corpus test replays it in every test run). Per target: executions per second, new inputs.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
shift || true
targets=("$@")
command -v clang++ >/dev/null || {
  echo "tests/fuzz/run.sh: needs clang (libFuzzer): sudo apt-get install clang" >&2
  exit 2
}
[ ${#targets[@]} -eq 0 ] && targets=(scenario suite train_config policy checkpoint coltrans)
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCTAP_FUZZ=ON -DCTAP_BUILD_TESTS=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
status=0
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/artifacts/$t"
  echo "== fuzz_$t for $seconds s" >&2
  # -rss_limit_mb: an input that needs more is a finding (ctap's inputs are bounded)
  if ! build-fuzz/tests/fuzz/fuzz_"$t" "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="build-fuzz/artifacts/$t/" -print_final_stats=1 \
    >"build-fuzz/$t.log" 2>&1; then
    status=1
    echo "fuzz_$t: FOUND A PROBLEM, see build-fuzz/$t.log and build-fuzz/artifacts/$t/" >&2
  fi
  execs=$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "build-fuzz/$t.log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -m1 -o 'stat::average_exec_per_sec: *[0-9]*' "build-fuzz/$t.log" | grep -o '[0-9]*$' || echo 0)
  echo "fuzz_$t: $execs executions in $seconds s ($rate per second), corpus $(ls "build-fuzz/corpus/$t" | wc -l) inputs" >&2
done
exit $status
