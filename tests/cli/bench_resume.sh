#!/usr/bin/env bash
# ctap bench killed midway (SIGKILL, once a few runs are done) and started again with --resume
# gives the summary of an uninterrupted run: same runs, same results (timings aside).
set -euo pipefail
ctap=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
args=(bench --suite paper --count 10 --planners ompl,opt --jobs 2)

"$ctap" "${args[@]}" --out "$out/whole" > /dev/null 2>&1

"$ctap" "${args[@]}" --out "$out/killed" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do
  n=$(ls "$out/killed/cases" 2> /dev/null | grep -c '^case-.*\.json$' || true)
  [ "$n" -ge 3 ] && break
  sleep 0.05
done
kill -9 "$pid" 2> /dev/null || { echo "bench finished before it could be killed"; exit 1; }
wait "$pid" 2> /dev/null || true
[ -e "$out/killed/summary.json" ] && { echo "a killed run wrote its summary"; exit 1; }
left=$(ls "$out/killed/cases" | grep -c '^case-.*\.json$')
echo "killed after $left of 20 runs"

log=$("$ctap" "${args[@]}" --out "$out/killed" --resume 2>&1)
echo "$log" | grep -q "resumed: $left done before" || { echo "resume did not keep the runs: $log"; exit 1; }

# settings that differ from the journal's are bad input
set +e
"$ctap" bench --suite paper --count 10 --planners ompl --out "$out/killed" --resume > /dev/null 2> "$out/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "spec.json: key 'planner_order'" "$out/err" || {
  echo "resume with other planners: exit $rc, $(cat "$out/err")"; exit 1; }

python3 - "$out/whole/summary.json" "$out/killed/summary.json" << 'PY'
import json, sys
timing = {"planning_time_s", "wall_time_s", "solver_time_s", "decision_time_s", "time_s"}
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in timing}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
a, b = (strip(json.load(open(p))) for p in sys.argv[1:])
if a != b:
    for k in a:
        if a[k] != b.get(k):
            print("differs:", k)
    sys.exit(1)
print("resumed summary equals the uninterrupted one:", len(a["runs"]), "runs")
PY
