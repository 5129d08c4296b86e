#!/usr/bin/env python3
"""Histograms of a Monte-Carlo study: DIR/samples.csv + DIR/report.json -> DIR/histograms.png.

One panel per headline metric over the completed samples, with p50 and p95 marked and the success
bound (if the study sets one for that metric) drawn in red; a last panel shows when and why the
diverged samples diverged. Usage: robustness_histograms.py DIR [FIGURE_DIR]
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("rms_position_error", "RMS position error [m]"),
    ("max_position_error", "max position error [m]"),
    ("rms_attitude_error", "RMS attitude error [rad]"),
    ("max_tilt", "max tilt [rad]"),
    ("max_thrust", "max thrust U1 [N]"),
    ("settling_time_position", "position settling time [s]"),
    ("control_effort_torque", "torque effort [N² m² s]"),
]


def main(out_dir, fig_dir=None):
    report = json.load(open(os.path.join(out_dir, "report.json")))
    rows = list(csv.DictReader(open(os.path.join(out_dir, "samples.csv"))))
    ok = [r for r in rows if r["status"] == "ok"]
    bounds = report["study"]["success"]["bounds"]
    fig, axes = plt.subplots(2, 4, figsize=(16, 7.5))
    axes = axes.ravel()
    for ax, (key, label) in zip(axes, PANELS):
        values = [float(r[key]) for r in ok if r[key] != ""]  # empty: not reached (SPEC §6)
        if values:
            ax.hist(values, bins=50, color="#4c72b0", alpha=0.85)
            q = report["metrics"][key]
            for name, style in (("p50", "-"), ("p95", "--")):
                if q.get(name) is None:
                    continue
                ax.axvline(q[name], color="black", ls=style, lw=1, label=f"{name} {q[name]:.3g}")
            if key in bounds:
                ax.axvline(bounds[key], color="red", lw=1.5, label=f"bound {bounds[key]:.3g}")
            ax.legend(fontsize=8)
        ax.set_xlabel(label)
        ax.set_ylabel("samples")
    ax = axes[len(PANELS)]
    diverged = [r for r in rows if r["status"] == "diverged"]
    causes = sorted({r["cause"] for r in diverged})
    if diverged:
        ax.hist([[float(r["diverged_at"]) for r in diverged if r["cause"] == c] for c in causes],
                bins=30, stacked=True, label=causes)
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no sample diverged", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("divergence time [s]")
    ax.set_ylabel("samples")
    c = report["counts"]
    lo, hi = report["success_rate_wilson95"]
    fig.suptitle(
        f"{report['study']['name']}: {c['samples']} samples, success "
        f"{100 * report['success_rate']:.1f} % (95 % CI {100 * lo:.1f}-{100 * hi:.1f} %), "
        f"{c['diverged']} diverged")
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir or out_dir, "histograms.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
