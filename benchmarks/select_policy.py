#!/usr/bin/env python3
"""Judge every snapshot of a training run in MuJoCo on a validation suite, best first.

    benchmarks/select_policy.py RUN_DIR SUITE [--seed S] [--ctap build/ctap] [--out selection.txt]

RUN_DIR is a `ctap train` output with snapshots (keep_snapshots); SUITE a suite file or a
generated suite's name (as `ctap bench --suite`). Each snapshot runs as `ctap bench --planners
marl` with CTAP_POLICY set to it. One line per snapshot, in step order, is written to --out:
step, successes, failures by kind (JSON), median path / bound; the best (most successes, then
the earlier step) is printed last. --seed: the generated suite's seed (default 1; choose on
another seed than the one reported).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("suite")
    ap.add_argument("--ctap", default="build/ctap")
    ap.add_argument("--seed", default="1", help="seed of a generated suite (as ctap bench --seed)")
    ap.add_argument("--out", default=None, help="selection file (default RUN_DIR/selection.txt)")
    a = ap.parse_args()
    snap_dir = os.path.join(a.run_dir, "snapshots")
    if not os.path.isdir(snap_dir):
        sys.exit(f"{snap_dir}: no snapshots (train with keep_snapshots)")
    snaps = []
    for f in os.listdir(snap_dir):
        m = re.fullmatch(r"policy-(\d+)\.ctp", f)
        if m:
            snaps.append((int(m.group(1)), os.path.join(snap_dir, f)))
    snaps.sort()
    if not snaps:
        sys.exit(f"{snap_dir}: no policy-STEP.ctp files")
    lines, best = [], None
    with tempfile.TemporaryDirectory() as tmp:
        for k, (step, path) in enumerate(snaps):
            out = os.path.join(tmp, str(step))
            env = dict(os.environ, CTAP_POLICY=path)
            subprocess.run([a.ctap, "bench", "--suite", a.suite, "--seed", a.seed, "--planners",
                            "marl", "--out", out], env=env, check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            m = json.load(open(os.path.join(out, "summary.json")))["planners"]["marl"]
            failures = {kind: n for kind, n in sorted(m["failures"].items()) if n}
            ratio = m["path_length_ratio"]["median"]
            lines.append(f"{step} {m['successes']} {json.dumps(failures)} {ratio}")
            print(f"[{k + 1}/{len(snaps)}] {lines[-1]}", file=sys.stderr)
            if best is None or m["successes"] > best[1]:
                best = (step, m["successes"])
    out_path = a.out or os.path.join(a.run_dir, "selection.txt")
    with open(out_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"best: step {best[0]}, {best[1]} successes ({out_path})")


if __name__ == "__main__":
    main()
