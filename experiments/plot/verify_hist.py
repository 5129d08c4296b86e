#!/usr/bin/env python3
"""Histograms of the measured settling times: DIR/samples.csv + DIR/report.json ->
DIR/settling_hist.png.

One panel per subsystem over the samples whose subsystem settled, with p50, p95 and p99 marked;
T_max is drawn when it lies within reach of the horizon, otherwise named in the title (a bound of
thousands of seconds against times of seconds is the finding itself). The counts of samples that
did not settle or diverged are given in the legend. Usage: verify_hist.py DIR [FIGURE_DIR] (the figure goes to FIGURE_DIR when given)
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir, fig_dir=None):
    report = json.load(open(os.path.join(out_dir, "report.json")))
    rows = list(csv.DictReader(open(os.path.join(out_dir, "samples.csv"))))
    horizon = report["horizon"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, sub in zip(axes, ["position", "attitude"]):
        t = [float(r[sub + "_settling_time"]) for r in rows if r[sub + "_settled"] == "1"]
        not_settled = sum(1 for r in rows if r["status"] != "diverged" and r[sub + "_settled"] != "1")
        diverged = sum(1 for r in rows if r["status"] == "diverged")
        stats = report[sub]["settling_time"]
        t_max = report[sub]["T_max"]
        if t:
            ax.hist(t, bins=50, range=(0, horizon), color="tab:blue", alpha=0.8,
                    label=f"settled ({len(t)})")
            for key, style in [("p50", "-"), ("p95", "--"), ("p99", ":")]:
                ax.axvline(stats[key], color="black", ls=style, lw=1, label=f"{key} = {stats[key]:.3g} s")
        else:
            ax.text(0.5, 0.5, "no sample settled", transform=ax.transAxes, ha="center")
        ax.plot([], [], " ", label=f"not settled in {horizon:g} s: {not_settled}")
        ax.plot([], [], " ", label=f"diverged: {diverged}")
        bound = report["bounds"].get(sub) if isinstance(report.get("bounds"), dict) else None
        if t_max is None or not bound:  # the controller has no bound (pid, se3, mu = nu = 1)
            ax.set_title(f"{sub} settling time (tolerance {report['tolerances'][sub]:g}); no T_max")
        else:
            # the three bounds of SPEC 5a: drawn when within the horizon, else named in the title
            off = []
            for key, style, name in (("T_max", dict(color="red", ls="--"), "T_max"),
                                     ("T_max_corrected", dict(color="purple", ls="-."), "T_max corr."),
                                     ("T_star", dict(color="green", ls="-"), "T*")):
                if bound.get(key) is None:
                    continue
                if bound[key] <= horizon:
                    ax.axvline(bound[key], lw=1.5, label=f"{name} = {bound[key]:.4g} s", **style)
                else:
                    off.append(f"{name} {bound[key]:.4g} s")
            ax.set_title(f"{sub} settling time (tolerance {report['tolerances'][sub]:g})" +
                         (f"; off scale: {', '.join(off)}" if off else ""), fontsize=9)
        ax.set_xlim(0, horizon)
        ax.set_xlabel("settling time t_s [s]")
        ax.set_ylabel("samples")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir or out_dir, "settling_hist.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: verify_hist.py DIR [FIGURE_DIR]")
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
