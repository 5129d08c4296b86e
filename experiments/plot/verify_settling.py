#!/usr/bin/env python3
"""Settling time against the initial error: DIR/samples.csv + DIR/report.json ->
DIR/settling_vs_initial_error.png.

One panel per subsystem (position xi1, attitude Z1). x: the initial position error |xi1(0)| on a log
axis; y: the settling time on a log axis, so that the three bounds of SPEC 5a (Lemma 4's T_max as
printed, the corrected T_max and the least upper bound T*; often thousands of seconds) and the
measured times (seconds) fit in one picture. Samples that did not settle within the horizon are
drawn at the horizon (triangles), diverged samples at their divergence time (crosses), t_s = 0 at
the resolution dt. In shell mode the per-shell maximum of the settled times is joined by a line: the
fixed-time claim says that this line stays below T_max however large the initial error.
Usage: verify_settling.py DIR [FIGURE_DIR] (the figure goes to FIGURE_DIR when given)
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(out_dir):
    report = json.load(open(os.path.join(out_dir, "report.json")))
    rows = list(csv.DictReader(open(os.path.join(out_dir, "samples.csv"))))
    return report, rows


def main(out_dir, fig_dir=None):
    report, rows = load(out_dir)
    horizon = report["horizon"]
    dt = report["resolution"]
    t_start = report["scenario"]["simulation"]["t_start"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    lowest = horizon
    for ax, sub, label in [(axes[0], "position", "position |xi1|"), (axes[1], "attitude", "attitude |Z1|")]:
        bound = report.get("bounds", {}).get(sub) if isinstance(report.get("bounds"), dict) else None
        tol = report["tolerances"][sub]
        xs, ys, xn, xd, yd = [], [], [], [], []
        per_shell = {}
        for r in rows:
            x = max(float(r["initial_position_error"]), 1e-6)
            if r["status"] == "diverged":
                xd.append(x)
                yd.append(max(float(r["diverged_at"]) - t_start, dt))
            elif r[sub + "_settled"] == "1":
                t = max(float(r[sub + "_settling_time"]), dt)
                xs.append(x)
                ys.append(t)
                if r["shell"] != "":
                    k = int(r["shell"])
                    per_shell.setdefault(k, []).append((x, t))
            else:
                xn.append(x)
        lowest = min([lowest] + ys + yd)
        ax.scatter(xs, ys, s=6, alpha=0.5, color="tab:blue", label=f"settled ({len(xs)})")
        if xn:
            ax.scatter(xn, [horizon] * len(xn), s=14, marker="^", alpha=0.6, color="tab:orange",
                       label=f"not settled within {horizon:g} s ({len(xn)})")
        if xd:
            ax.scatter(xd, yd, s=14, marker="x", color="tab:red", label=f"diverged, at t_div ({len(xd)})")
        if per_shell:
            shells = sorted(per_shell)
            mx = [max(p[0] for p in per_shell[k]) for k in shells]
            my = [max(p[1] for p in per_shell[k]) for k in shells]
            ax.plot(mx, my, color="tab:blue", lw=1, label="max per shell")
        if bound:  # null: the controller has no bound (pid, se3, mu = nu = 1)
            for key, style, name in (("T_max", dict(color="red", ls="--"), "T_max, Lemma 4 as printed"),
                                     ("T_max_corrected", dict(color="purple", ls="-."), "T_max, corrected"),
                                     ("T_star", dict(color="green", ls="-"), "T*, least upper bound")):
                if bound.get(key) is not None:
                    ax.axhline(bound[key], lw=1.5, label=f"{name} = {bound[key]:.4g} s", **style)
        ax.axhline(horizon, color="gray", ls=":", lw=1, label=f"horizon {horizon:g} s")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("initial position error |xi1(0)| [m]")
        ax.set_title(f"{label} <= {tol:g}: settling time vs initial error")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    top = max([horizon] + [report["bounds"][s]["T_max_corrected"] for s in ("position", "attitude")
                           if isinstance(report.get("bounds"), dict) and report["bounds"].get(s)]) * 3
    axes[0].set_ylim(max(dt / 2, lowest / 3), top)
    axes[0].set_ylabel("settling time t_s [s] (t_s = 0 drawn at dt)")
    name = report["scenario"].get("name", "")
    fig.suptitle(f"{name}: {report['samples']} samples, mu = {report['scenario']['gains']['mu']:.4g}, "
                 f"nu = {report['scenario']['gains']['nu']:.4g}")
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir or out_dir, "settling_vs_initial_error.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: verify_settling.py DIR [FIGURE_DIR]")
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
