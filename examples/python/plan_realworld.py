#!/usr/bin/env python3
"""Plan the paper's real-world case from Python and plot it (matplotlib, if installed).

    PYTHONPATH=build/python python3 examples/python/plan_realworld.py [--planner hybrid] [--out plot.png]
"""
import argparse

import ctap

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--planner", default="hybrid", choices=ctap.planner_names())
parser.add_argument("--out", default="realworld.png", help="where to save the plot")
args = parser.parse_args()

scenario = ctap.realworld()
r = ctap.solve(scenario, planner=args.planner)
print(f"{r.planner}: {r.status}, planning {r.planning_time_s:.3f} s, "
      f"path {r.path_length_m:.3f} m (lower bound {r.path_length_lower_bound_m:.3f} m)")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("(matplotlib is not installed: no plot)")
    raise SystemExit(0 if r.success else 1)

tr = r.trajectory
fig, (top, tensions) = plt.subplots(1, 2, figsize=(11, 4.5))
top.plot(tr.platform[:, 0], tr.platform[:, 1], label="platform")
for i, uav in enumerate(tr.aerial):
    top.plot(uav[:, 0], uav[:, 1], "--", label=f"UAV {i}")
for box in scenario.to_dict()["obstacles"]:
    (cx, cy, _), (sx, sy, _) = box["center"], box["size"]
    top.add_patch(plt.Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, color="0.6"))
top.set(xlabel="x [m]", ylabel="y [m]", title="top view", aspect="equal")
top.legend()
names = [f"aerial {i}" for i in range(scenario.n_aerial)] + \
        [f"ground {j}" for j in range(scenario.n_ground)]
for name, t in zip(names, tr.tensions):
    tensions.plot(tr.t, t, label=name)
tensions.set(xlabel="time [s]", ylabel="tension [N]", title="executed cable tensions")
tensions.legend()
fig.tight_layout()
fig.savefig(args.out, dpi=120)
print(f"wrote {args.out}")
raise SystemExit(0 if r.success else 1)
