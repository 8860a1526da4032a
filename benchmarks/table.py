#!/usr/bin/env python3
"""Prints a suite run's summary (DIR/summary.json of `ctap bench`) as a Markdown table; with
--cases, one row per case from DIR/runs.csv (success or status, planning time, executed path);
with --by-uavs, one row per team size (the runs' UAV cables, DIR/cases/) and a column per planner:
success, median planning time and the successes' median Ipopt iterations (on full knots, where a
coarse solve came first)."""
import csv
import glob
import json
import statistics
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


def planner_columns(first, planners):  # a table's header: a first column, one per planner
    print()
    print(f"| {first} | " + " | ".join(f"`{p}`" for p in planners) + " |")
    print("|---|" + "---|" * len(planners))


def cases(path):
    rows = list(csv.DictReader(open(path.rstrip("/") + "/runs.csv")))
    planners = list(dict.fromkeys(r["planner"] for r in rows))
    scenarios = list(dict.fromkeys(r["scenario"] for r in rows))
    cell = {(r["scenario"], r["planner"]): r for r in rows}
    print(f"{path}: per case (success: planning time, executed path length / lower bound)")
    planner_columns("case", planners)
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


def by_uavs(path):
    runs = [json.load(open(f)) for f in glob.glob(path.rstrip("/") + "/cases/*.json")]
    runs = [r for r in runs if "planner" in r]
    planners = json.load(open(path.rstrip("/") + "/summary.json"))["planner_order"]
    # a case's team from any run that executed a plan (a run without one lists no cables)
    uavs = {r["scenario"]: sum(c["name"].startswith("aerial") for c in r["cables"])
            for r in runs if r.get("cables")}
    sizes = sorted(set(uavs.values()))
    print(f"{path}: by team size (success, median planning time [s], the successes' median "
          "Ipopt iterations: all, and on full knots where a coarse solve came first)")
    planner_columns("UAVs", planners)
    for n in sizes:
        out = []
        for p in planners:
            mine = [r for r in runs if r["planner"] == p and uavs.get(r["scenario"]) == n]
            if not mine:
                out.append("–")
                continue
            ok = [r for r in mine if r["success"]]
            cell = (f"{len(ok)}/{len(mine)}, "
                    f"{statistics.median(r['planning_time_s'] for r in mine):.2g} s")
            solved = [r["solver"] for r in ok if r.get("solver", {}).get("iterations", -1) >= 0]
            its = [x["iterations"] for x in solved]
            full = [x["iterations"] - x.get("coarse_iterations", 0) for x in solved]
            if its:
                cell += f", {statistics.median(its):g}"
                if full != its:
                    cell += f" ({statistics.median(full):g} on full knots)"
            out.append(cell)
        print(f"| {n} | " + " | ".join(out) + " |")
    print()


flags = {"--cases", "--by-uavs"}
for d in sys.argv[1:]:
    if d not in flags:
        table(d)
        if "--cases" in sys.argv[1:]:
            cases(d)
        if "--by-uavs" in sys.argv[1:]:
            by_uavs(d)
