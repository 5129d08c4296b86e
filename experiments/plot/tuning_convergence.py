#!/usr/bin/python3
"""Best cost against evaluation for one `ftquad tune` run.

usage: tuning_convergence.py DIR/history.csv OUT.png [TITLE]

Every evaluation is a dot (colour = stage, hollow = diverged or infeasible); the line is the best
cost so far among feasible candidates (status ok or diverged), as report.json's best_cost.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    path, out = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else "ftquad tune: convergence"
    rows = list(csv.DictReader(open(path)))
    if not rows:
        sys.exit(f"{path}: no evaluations")
    stages = []
    for r in rows:
        if r["stage"] not in stages:
            stages.append(r["stage"])
    fig, (ax, zx) = plt.subplots(2, 1, figsize=(8, 7), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, stage in enumerate(stages):
        pts = [r for r in rows if r["stage"] == stage]
        ok = [r for r in pts if r["status"] == "ok"]
        bad = [r for r in pts if r["status"] != "ok"]
        c = colours[i % len(colours)]
        ax.scatter([int(r["evaluation"]) for r in ok], [float(r["cost"]) for r in ok], s=10,
                   color=c, label=f"{stage} ({len(pts)})")
        if bad:
            ax.scatter([int(r["evaluation"]) for r in bad], [float(r["cost"]) for r in bad], s=12,
                       facecolors="none", edgecolors=c, linewidths=0.7)
    best, xs, ys = None, [], []
    for r in rows:
        if r["status"] in ("ok", "diverged"):
            c = float(r["cost"])
            best = c if best is None else min(best, c)
        if best is not None:
            xs.append(int(r["evaluation"]))
            ys.append(best)
    if xs:
        ax.step(xs, ys, where="post", color="black", lw=1.5, label=f"best so far ({ys[-1]:.4g})")
    ax.set_yscale("log")
    ax.set_ylabel("cost")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    ax.text(0.01, 0.01, "hollow: diverged or infeasible", transform=ax.transAxes, fontsize=7,
            color="gray")
    # zoom on the last few per cent: best so far relative to the final best
    if xs:
        final = ys[-1]
        rel = [100.0 * (y / final - 1.0) for y in ys]
        zx.step(xs, rel, where="post", color="black", lw=1.5)
        for i, stage in enumerate(stages):
            pts = [r for r in rows if r["stage"] == stage and r["status"] in ("ok", "diverged")]
            zx.scatter([int(r["evaluation"]) for r in pts],
                       [100.0 * (float(r["cost"]) / final - 1.0) for r in pts], s=6,
                       color=colours[i % len(colours)])
        top = max(5.0, min(50.0, rel[min(len(rel) - 1, len(rel) // 10)] * 1.2))
        zx.set_ylim(-0.05 * top, top)
        zx.set_ylabel("cost above final best [%]")
        zx.grid(True, alpha=0.3)
    zx.set_xlabel("evaluation")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
