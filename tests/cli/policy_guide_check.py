"""scripts/policy_guide.py: a rewritten header loads in ctap (checksum valid) and its changed guide
setting takes effect; a setting ctap does not accept is refused, naming it, with exit 2.

    policy_guide_check.py CTAP SOURCE_DIR OUT_DIR
"""
import json
import os
import subprocess
import sys

ctap, src, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
tool = os.path.join(src, "scripts", "policy_guide.py")
shipped = os.path.join(src, "data", "policy", "policy.ctp")
scene = os.path.join(src, "data", "scenarios", "realworld.json")


def run(*args, **kw):
    return subprocess.run(list(args), capture_output=True, text=True, **kw)


before = json.loads(run(sys.executable, tool, shipped, check=True).stdout)
changed = os.path.join(out, "slow.ctp")
run(sys.executable, tool, shipped, changed, '{"speed": 0.1}', check=True)
after = json.loads(run(sys.executable, tool, changed, check=True).stdout)
assert after == dict(before, speed=0.1), after
# two thirds of the guide's speed: the learned run takes longer to reach the target
times = []
for policy in (shipped, changed):
    r = run(ctap, "plan", scene, "--planner", "marl", "--policy", policy,
            "--out", os.path.join(out, "r.json"))
    assert r.returncode == 0, r.stderr
    times.append(json.load(open(os.path.join(out, "r.json")))["reach_time_s"])
assert times[0] > 0 and times[1] > 1.2 * times[0], times
bad = os.path.join(out, "bad.ctp")
run(sys.executable, tool, shipped, bad, '{"speed": -1}', check=True)
r = run(ctap, "plan", scene, "--planner", "marl", "--policy", bad)
assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
assert "bad.ctp: header: guide.speed: expected a number" in r.stderr, r.stderr
print("policy_guide: rewritten headers load and take effect; bad settings refused")
