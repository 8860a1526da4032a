#!/usr/bin/env bash
# Runs every experiment of benchmarks/README.md into out/ (over an hour on 2 cores) and prints
# each table (benchmarks/table.py). Needs a build: scripts/setup.sh.
#   benchmarks/experiments.sh            all experiments
#   benchmarks/experiments.sh paper      one of: paper realworld dynamic realtime failure noise uncertainty validation
#                                        validation3uav teams mappo oracle ablation kkt jobs
#                                        timelimit clutter
#                                        coltrans forest forest-paper
set -euo pipefail
cd "$(dirname "$0")/.."
ctap=${CTAP:-build/ctap}  # CTAP=...: another build or an installed ctap
only="${1:-all}"
run() {  # name, then the bench arguments
  local name=$1
  shift
  if [ "$only" = all ] || [ "$only" = "${name%%/*}" ]; then
    echo "== $name: ctap bench $*" >&2
    "$ctap" bench "$@" --out "out/$name" >/dev/null
    python3 benchmarks/table.py ${CASES:+--cases} ${UAVS:+--by-uavs} "out/$name"
  fi
}
run paper --count 100 --seed 1 --planners auto,marl,opt,opt-ompl,ompl,hybrid
run realworld --suite realworld --planners opt,opt-ompl,ompl,marl,hybrid
run dynamic --suite dynamic --count 20 --seed 1 --planners opt,replan,marl
# real-time replanning: replan's timings and obstacle models beside opt and marl on the slow
# (1-5 cm/s) and the fast (0.1-0.5 m/s, oracle-kept) dynamic suites, and on 64-box clutter
if [ "$only" = all ] || [ "$only" = realtime ]; then
  mkdir -p out/realtime
  "$ctap" suite --dynamic-fast --count 20 --seed 1 --out out/realtime/dynamic-fast.json
fi
for suite in dynamic dynamic-fast; do
  src=$suite
  [ "$suite" = dynamic-fast ] && src=out/realtime/dynamic-fast.json
  run "realtime/$suite" --suite "$src" --count 20 --seed 1 --planners opt,replan,marl
  for variant in "--replan-timing paused" "--replan-timing wall" "--replan-obstacles swept"; do
    # shellcheck disable=SC2086
    run "realtime/$suite-${variant##* }" --suite "$src" --count 20 --seed 1 --planners replan \
      $variant
  done
done
run realtime/clutter64 --suite clutter64 --count 10 --seed 1 --planners opt,replan
# ... and on the static paper suite, with the clock running and paused
run realtime/paper --count 100 --seed 1 --planners replan
run realtime/paper-paused --count 100 --seed 1 --planners replan --replan-timing paused
run failure --suite failure --count 20 --seed 1 --planners marl,opt,replan
run noise --suite noise --count 100 --seed 1 --planners marl,guide
run uncertainty --suite uncertainty --count 100 --seed 1 --planners marl,guide,opt,hybrid,replan
run validation --suite validation --count 100 --seed 1 --planners auto,opt,hybrid,marl,guide
run validation/none --suite validation --count 100 --seed 1 --planners marl,guide --marl-route none
# the validation scenes of three UAVs without winches, planned with that team's shipped policy
if [ "$only" = all ] || [ "$only" = validation3uav ]; then
  mkdir -p out
  "$ctap" suite --validation --robot tests/data/robot_3_0.json --count 100 --seed 1 \
    --out out/validation-3uav.json 2>/dev/null
fi
run validation3uav --suite out/validation-3uav.json --planners opt,hybrid,marl
# the teams trained by `ctap train --robot` (data/policy-3uav-3winch, data/policy-4uav-coltrans):
# each on 100 of its validation scenes of seed 1: its policy (picked for the team) beside the guide
# alone, following the platform route and heading for the target; the hybrid from each's rollout;
# the optimizer
for team in 3uav-3winch 4uav-coltrans; do
  if [ "$only" = all ] || [ "$only" = teams ]; then
    mkdir -p out/teams
    "$ctap" suite --validation --robot "data/policy-$team/robot.json" --count 100 --seed 1 \
      --out "out/teams/validation-$team.json" 2>/dev/null
  fi
  run "teams/$team" --suite "out/teams/validation-$team.json" --planners marl,guide,hybrid,opt
  run "teams/$team-none" --suite "out/teams/validation-$team.json" --planners marl,guide \
    --marl-route none
  run "teams/$team-guide" --suite "out/teams/validation-$team.json" --planners hybrid \
    --policy guide
done
# MATD3 against MAPPO on the paper's team (data/mappo): each algorithm's policy, and the guide
# alone, on the paper suite and the validation suite
for suite in paper validation; do
  for policy in data/policy/policy.ctp data/mappo/recipe/policy.ctp data/mappo/ppo-lr/policy.ctp \
    data/mappo/ppo-lr-wall/policy.ctp \
    guide; do
    name=$(echo "$policy" | sed 's#data/##; s#/policy.ctp##; s#/#-#g')
    run "mappo/$suite-$name" --suite "$suite" --count 100 --seed 1 --planners marl \
      --policy "$policy"
  done
done
# the KKT solver inside Ipopt: MUMPS and LDL interleaved ten cases at a time (shards, then
# merged), so that the machine's drift falls on both alike; then the paper run on both cores
if [ "$only" = all ] || [ "$only" = kkt ]; then
  echo "== kkt: ctap bench --count 100 --seed 1 --planners opt,hybrid --linear-solver" \
    "mumps|ldl, 10 interleaved shards" >&2
  rm -rf out/kkt
  for i in $(seq 1 10); do
    for solver in mumps ldl; do
      "$ctap" bench --count 100 --seed 1 --planners opt,hybrid --linear-solver "$solver" \
        --shard "$i/10" --out "out/kkt/shards-$solver" >/dev/null
    done
  done
  for solver in mumps ldl; do
    "$ctap" bench merge out/kkt/shards-$solver/shard-* --out "out/kkt/$solver" >/dev/null
    python3 benchmarks/table.py "out/kkt/$solver"
  done
fi
# the hybrid with the optimum as its learned guess (an oracle warm start), validation and paper
if [ "$only" = all ] || [ "$only" = oracle ]; then
  for suite in validation paper; do
    echo "== oracle/$suite: ctap_oracle_guess --suite $suite --count 100 --seed 1" >&2
    build/benchmarks/ctap_oracle_guess --suite "$suite" --count 100 --seed 1 \
      --out "out/oracle/$suite" 2>/dev/null
  done
fi
# cluttered scenes, 10 of each size (screened optimizer)
for n in 8 16 32 48 64; do
  run "clutter/$n" --suite "clutter$n" --count 10 --seed 1 --planners auto,opt,hybrid,opt-ompl,ompl
done
# the coltrans-planning benchmark: their four shared instances and the same environments with 3-6
# robots (benchmarks/coltrans/), imported
if [ "$only" = all ] || [ "$only" = coltrans ]; then
  mkdir -p out
  "$ctap" import coltrans benchmarks/coltrans/*.yaml \
    --out out/coltrans.json 2>/dev/null
fi
CASES=1 run coltrans --suite out/coltrans.json --planners auto,opt,opt-route,opt-ompl,ompl,hybrid
# pole forests (ctap suite --forest): 100 of 2-6 UAVs alone, 20 of the paper's team; seed 1 is
# reported, seed 2 is where the route seed's settings were chosen (docs/tuning.md)
UAVS=1 run forest --suite forest --count 100 --seed 1 --planners auto,opt,opt-route,opt-ompl,ompl
run forest-paper --suite forest-paper --count 20 --seed 1 \
  --planners auto,opt,opt-route,opt-ompl,ompl
# time limits: `ctap plan --time-limit 0.5`, the whole command timed, on three 64-box scenes and
# an infeasible start, every planner
if [ "$only" = all ] || [ "$only" = timelimit ]; then
  echo "== timelimit: ctap plan SCENE --planner P --time-limit 0.5" >&2
  mkdir -p out/timelimit
  "$ctap" suite --clutter 64 --count 3 --seed 1 --out out/timelimit/clutter64.json 2>/dev/null
  python3 - <<'PY'
import json
s = json.load(open("out/timelimit/clutter64.json"))
for c in s["scenarios"]:
    json.dump(c, open(f"out/timelimit/{c['name']}.json", "w"))
PY
  echo "| scene | planner | status | planning [s] | command [s] |"
  echo "|---|---|---|---|---|"
  for scene in out/timelimit/clutter64-00{0,1,2}.json tests/data/infeasible_start.json; do
    for p in opt opt-ompl ompl hybrid marl replan; do
      t0=$(date +%s.%N)
      line=$("$ctap" plan "$scene" --planner "$p" --time-limit 0.5)
      t1=$(date +%s.%N)
      status=$(echo "$line" | sed -n 's/.*(\(.*\))$/\1/p' | head -1)
      planning=$(echo "$line" | sed -n 's/ *planning time *\([0-9.]*\) s.*/\1/p')
      printf "| %s | %s | %s | %s | %.2f |\n" "$(basename "$scene" .json)" "$p" "$status" \
        "$planning" "$(awk "BEGIN { print $t1 - $t0 }")"
    done
  done
fi
# the paper run on one core, then on both, back to back (the machine's speed drifts over minutes)
run jobs/1 --count 100 --seed 1 --planners marl,opt,opt-ompl,ompl,hybrid --jobs 1
run jobs/2 --count 100 --seed 1 --planners marl,opt,opt-ompl,ompl,hybrid --jobs 2
# the reward ablation: each policy without execution margins, following its route (the default)
# and heading straight for the target (--marl-route none, as trained); the shipped policy's guide
# alone too (its network's share zero)
guide_only=out/ablation/guide-only.ctp
if [ "$only" = all ] || [ "$only" = ablation ]; then
  mkdir -p out/ablation
  python3 scripts/policy_guide.py data/policy/policy.ctp "$guide_only" '{"residual_scale": 0}' \
    >/dev/null
fi
for p in shipped full no_goal no_collision no_coordination guide_only; do
  policy=data/ablation/retrain/$p/policy.ctp
  [ "$p" = shipped ] && policy=data/policy/policy.ctp
  [ "$p" = guide_only ] && policy=$guide_only
  for route in ompl none; do
    CTAP_POLICY=$policy run "ablation/$route/$p" --count 100 --seed 1 --planners marl \
      --marl-inflation 0 --marl-inflation-top 0 --marl-route "$route"
  done
done
