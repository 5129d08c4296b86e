#!/usr/bin/python3
"""Best cost reachable under T_max <= bound, from the runs of experiments/tuning/run.

usage: tuning_tradeoff.py RESULTS_DIR OUT.png BOUND...

RESULTS_DIR/paper/report.json is the unconstrained run, RESULTS_DIR/tmax_<bound>/report.json the
constrained ones. Left: best cost against the bound (log x; the unconstrained run at the right
edge). Right: the best candidate's T_max against the bound, with the line T_max = bound.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def style(ax, xs, labels, ylabel, title):
    ax.set_xscale("log")
    ax.set_xticks(xs)
    ax.set_xticklabels(labels)
    ax.set_xlabel("bound on T_max [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    results, out = sys.argv[1], sys.argv[2]
    runs = []
    for b in sys.argv[3:]:
        path = os.path.join(results, f"tmax_{b}", "report.json")
        if os.path.exists(path):
            runs.append((float(b), json.load(open(path))))
    runs.sort(key=lambda r: r[0])
    free = json.load(open(os.path.join(results, "paper", "report.json")))
    edge = max([b for b, _ in runs] + [1000.0]) * 3
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    xs = [b for b, _ in runs] + [edge]
    reps = [r for _, r in runs] + [free]
    costs = [r["best_cost"] for r in reps]
    feasible = [r["best_feasible"] for r in reps]
    ax.plot(xs, costs, "o-", color="tab:blue")
    for x, c, f in zip(xs, costs, feasible):
        ax.annotate(f"{c:.3g}" + ("" if f else " (none feasible)"), (x, c), textcoords="offset points",
                    xytext=(4, 6), fontsize=8)
    ax.axhline(free["initial_cost"], color="tab:red", ls="--", lw=1,
               label=f"Table 1 gains: {free['initial_cost']:.3g}")
    labels = [f"{b:g}" for b, _ in runs] + ["none"]
    style(ax, xs, labels, "best cost", "best cost under T_max <= bound")
    tmax = [r["t_max"]["best"].get("max_s", float("nan")) for r in reps]
    bx.plot(xs, tmax, "s-", color="tab:green", label="T_max of the best gains")
    bx.plot([b for b, _ in runs], [b for b, _ in runs], "k:", lw=1, label="T_max = bound")
    bx.axhline(free["t_max"]["initial"]["max_s"], color="tab:red", ls="--", lw=1,
               label=f"Table 1: {free['t_max']['initial']['max_s']:.4g} s")
    bx.set_yscale("log")
    style(bx, xs, labels, "T_max [s] (Lemma 4, eta = 0.5)", "fixed-time bound of the best gains")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
