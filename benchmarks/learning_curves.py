#!/usr/bin/env python3
"""Learning curves of training runs side by side, as one SVG.

    benchmarks/learning_curves.py --out curves.svg LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Each RUN_DIR is a `ctap train` output (train_log.csv, eval_log.csv). Four panels: the
accumulated reward (mean over agents of the last 100 episodes' mean) and the evaluation success
(the trainer's validation cases, eval_log.csv) against environment steps and against wall time.
"""
import argparse
import csv
import os
import sys

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]


def read_run(run_dir):
    with open(os.path.join(run_dir, "train_log.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{run_dir}/train_log.csv: no rows")
    returns = [k for k in rows[0] if k.startswith("return_")]
    steps = [float(r["step"]) for r in rows]
    wall = [float(r["wall_s"]) for r in rows]
    reward = [sum(float(r[k]) for k in returns) / len(returns) for r in rows]
    with open(os.path.join(run_dir, "eval_log.csv")) as f:
        evals = [(float(r["step"]), float(r["success_rate"])) for r in csv.DictReader(f)]

    def wall_at(step):  # the log's wall time at an evaluation's step (linear between rows)
        for (s0, w0), (s1, w1) in zip(zip(steps, wall), zip(steps[1:], wall[1:])):
            if s0 <= step <= s1:
                return w0 + (w1 - w0) * (step - s0) / max(1.0, s1 - s0)
        return wall[-1] if step > steps[-1] else wall[0]

    return {
        "steps": steps,
        "wall": wall,
        "reward": reward,
        "eval_steps": [s for s, _ in evals],
        "eval_wall": [wall_at(s) for s, _ in evals],
        "eval": [100.0 * v for _, v in evals],
    }


def panel(x0, y0, w, h, title, xlabel, ylabel, series):
    """One chart at (x0, y0): series = [(label, colour, xs, ys, markers)]."""
    xs = [x for _, _, sx, _, _ in series for x in sx]
    ys = [y for _, _, _, sy, _ in series for y in sy]
    if not xs:
        return ""
    xmin, xmax = 0.0, max(xs) or 1.0
    ymin, ymax = min(ys), max(ys)
    if ymax - ymin < 1e-9:
        ymin, ymax = ymin - 1, ymax + 1
    pad = 0.05 * (ymax - ymin)
    ymin, ymax = ymin - pad, ymax + pad
    left, bottom, right, top = x0 + 60, y0 + h - 40, x0 + w - 10, y0 + 30

    def X(v):
        return left + (v - xmin) / (xmax - xmin) * (right - left)

    def Y(v):
        return bottom - (v - ymin) / (ymax - ymin) * (bottom - top)

    out = [f'<text x="{x0 + w / 2}" y="{y0 + 18}" text-anchor="middle" font-size="14">{title}</text>',
           f'<rect x="{left}" y="{top}" width="{right - left}" height="{bottom - top}" '
           'fill="none" stroke="#888"/>']
    for k in range(5):
        vx = xmin + k * (xmax - xmin) / 4
        vy = ymin + k * (ymax - ymin) / 4
        out.append(f'<text x="{X(vx)}" y="{bottom + 15}" text-anchor="middle" font-size="10">'
                   f'{vx:.3g}</text>')
        out.append(f'<text x="{left - 5}" y="{Y(vy) + 3}" text-anchor="end" font-size="10">'
                   f'{vy:.3g}</text>')
        out.append(f'<line x1="{left}" x2="{right}" y1="{Y(vy)}" y2="{Y(vy)}" stroke="#eee"/>')
    out.append(f'<text x="{(left + right) / 2}" y="{bottom + 32}" text-anchor="middle" '
               f'font-size="11">{xlabel}</text>')
    out.append(f'<text x="{x0 + 14}" y="{(top + bottom) / 2}" text-anchor="middle" font-size="11" '
               f'transform="rotate(-90 {x0 + 14} {(top + bottom) / 2})">{ylabel}</text>')
    for i, (label, colour, sx, sy, markers) in enumerate(series):
        pts = " ".join(f"{X(a):.1f},{Y(b):.1f}" for a, b in zip(sx, sy))
        out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="1.5"/>')
        if markers:
            out += [f'<circle cx="{X(a):.1f}" cy="{Y(b):.1f}" r="2.5" fill="{colour}"/>'
                    for a, b in zip(sx, sy)]
        out.append(f'<text x="{left + 8}" y="{top + 14 + 14 * i}" font-size="11" fill="{colour}">'
                   f'{label}</text>')
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="LABEL=RUN_DIR")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="Learning curves")
    a = ap.parse_args()
    runs = []
    for i, spec in enumerate(a.runs):
        if "=" not in spec:
            sys.exit(f"{spec}: expected LABEL=RUN_DIR")
        label, d = spec.split("=", 1)
        runs.append((label, COLOURS[i % len(COLOURS)], read_run(d)))
    W, H = 460, 300
    body = [
        panel(0, 30, W, H, "accumulated reward per agent", "environment steps", "reward",
              [(l, c, r["steps"], r["reward"], False) for l, c, r in runs]),
        panel(W, 30, W, H, "accumulated reward per agent", "wall time [s]", "reward",
              [(l, c, r["wall"], r["reward"], False) for l, c, r in runs]),
        panel(0, 30 + H, W, H, "evaluation success", "environment steps", "success [%]",
              [(l, c, r["eval_steps"], r["eval"], True) for l, c, r in runs]),
        panel(W, 30 + H, W, H, "evaluation success", "wall time [s]", "success [%]",
              [(l, c, r["eval_wall"], r["eval"], True) for l, c, r in runs]),
    ]
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * W}" height="{2 * H + 40}" '
           f'font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>'
           f'<text x="{W}" y="20" text-anchor="middle" font-size="16">{a.title}</text>\n'
           + "\n".join(body) + "\n</svg>\n")
    with open(a.out, "w") as f:
        f.write(svg)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
