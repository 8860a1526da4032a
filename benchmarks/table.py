#!/usr/bin/env python3
"""Prints a suite run's summary (DIR/summary.json of `ctap bench`) as a Markdown table; with
--cases, one row per case from DIR/runs.csv (success or status, planning time, executed path)."""
import csv
import json
import sys


def fmt(v, digits=3):
    return "–" if v is None else f"{v:.{digits}f}"


def seconds(v):  # three significant digits: learned planners take microseconds
    return "–" if v is None else f"{v:.3g}"


def table(path):
    s = json.load(open(path.rstrip("/") + "/summary.json"))
    print(f"{path}: suite {s['suite']}, {s['count']} cases, seed {s['seed']}, "
          f"wall time {s['wall_time_s']:.0f} s")
    print()
    print("| planner | success | failures | overloads | worst tension / rating | time median [s] "
          "| p95 [s] | in Ipopt median [s] | iterations (median) | path median [m] | path / bound (median) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in s["planner_order"]:
        e = s["planners"][name]
        fails = ", ".join(f"{k} {v}" for k, v in e["failures"].items() if v) or "–"
        w = e.get("worst_tension")
        worst = f"{w['ratio']:.2f} ({w['cable']}, {w['scenario']})" if w else "–"
        it = e.get("iterations", {}).get("median")
        full = e.get("iterations", {}).get("full_knots_median", it)
        solver = e.get("solver_time_s", {}).get("median")
        print(f"| `{name}` | {e['successes']}/{e['runs']} | {fails} | {e.get('overloads', 0)} | "
              f"{worst} | {seconds(e['planning_time_s']['median'])} | {seconds(e['planning_time_s']['p95'])} | "
              f"{seconds(solver)} | "
              f"{'–' if it is None else f'{it:g}' if full == it else f'{it:g} ({full:g} on full knots)'} | "
              f"{fmt(e['path_length_m']['median'])} | "
              f"{fmt(e['path_length_ratio']['median'])} |")
    print()
    online = [n for n in s["planner_order"] if "replanning" in s["planners"][n]]
    if online:  # re-solves against the clock, pooled over the runs
        print("| planner | re-solves | late | kept the previous plan | compute median [s] "
              "| p95 [s] | max [s] | stale time per run, median [s] |")
        print("|---|---|---|---|---|---|---|---|")
        for name in online:
            rp = s["planners"][name]["replanning"]
            c = rp["compute_s"]
            print(f"| `{name}` | {rp['resolves']} | {rp['late']} | {rp['kept_previous']} | "
                  f"{seconds(c['median'])} | {seconds(c['p95'])} | {seconds(c['max'])} | "
                  f"{fmt(rp['stale_time_s']['median'], 2)} |")
        print()
    if s.get("suite_note"):
        print(f"Suite: {s['suite_note']}.")
        print()


def cases(path):
    rows = list(csv.DictReader(open(path.rstrip("/") + "/runs.csv")))
    planners = list(dict.fromkeys(r["planner"] for r in rows))
    scenarios = list(dict.fromkeys(r["scenario"] for r in rows))
    cell = {(r["scenario"], r["planner"]): r for r in rows}
    print(f"{path}: per case (success: planning time, executed path length / lower bound)")
    print()
    print("| case | " + " | ".join(f"`{p}`" for p in planners) + " |")
    print("|---|" + "---|" * len(planners))
    for sc in scenarios:
        out = []
        for p in planners:
            r = cell.get((sc, p))
            if r is None:
                out.append("–")
            elif r["success"] == "true":
                out.append(f"{float(r['planning_time_s']):.3g} s, {float(r['path_length_m']):.2f} m"
                           f" / {float(r['path_length_lower_bound_m']):.2f}")
            else:
                out.append(f"**{r['status']}** ({float(r['planning_time_s']):.3g} s)")
        print(f"| {sc} | " + " | ".join(out) + " |")
    print()


per_case = "--cases" in sys.argv[1:]
for d in sys.argv[1:]:
    if d != "--cases":
        table(d)
        if per_case:
            cases(d)
