#!/usr/bin/env python3
"""Comparison of the robustness experiment's runs: OUT/runs.txt -> OUT/compare.png.

runs.txt lists "study gains scenario dir" per line (written by experiments/robustness/run). Left:
success rate with its 95 % Wilson interval per run; middle and right: the empirical cumulative
distribution of RMS and maximum position error over all samples of each run, a diverged sample
counting as an infinite error (so a curve levels off at the fraction that completed); the x axis is
logarithmic and spans the 1st to 99th percentiles of the runs with at least 20 completed samples. Usage: robustness_compare.py OUT
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir):
    runs = [line.split() for line in open(os.path.join(out_dir, "runs.txt")) if line.strip()]
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    labels, rates, errs = [], [], []
    limits = {}
    for study, gains, _, run_dir in runs:
        report = json.load(open(os.path.join(run_dir, "report.json")))
        label = f"{study.replace('paper_', '')} / {gains}"
        lo, hi = report["success_rate_wilson95"]
        rate = report["success_rate"]
        labels.append(label)
        rates.append(100 * rate)
        errs.append([100 * (rate - lo), 100 * (hi - rate)])
        rows = list(csv.DictReader(open(os.path.join(run_dir, "samples.csv"))))
        for ax, key in ((axes[1], "rms_position_error"), (axes[2], "max_position_error")):
            values = sorted(float(r[key]) for r in rows if r["status"] == "ok" and r[key] != "")
            n = len(rows)
            if values:
                ax.step(values, [(k + 1) / n for k in range(len(values))], where="post", lw=1.5,
                        label=f"{label} ({len(values)} of {n} completed)")
                if len(values) >= 20:  # a handful of survivors would stretch the axis
                    limits.setdefault(key, []).append(
                        (values[int(0.01 * len(values))], values[int(0.99 * len(values))]))
    axes[0].barh(range(len(labels)), rates, xerr=list(zip(*errs)) if errs else None,
                 color="#4c72b0", capsize=4)
    axes[0].set_yticks(range(len(labels)), labels)
    axes[0].set_xlim(0, 100)
    axes[0].set_xlabel("success rate [%] (95 % Wilson interval)")
    for i, r in enumerate(rates):
        axes[0].text(2 if r > 50 else r + 2, i, f"{r:.1f} %", va="center",
                     color="white" if r > 50 else "black")
    for ax, key, label in ((axes[1], "rms_position_error", "RMS position error [m]"),
                           (axes[2], "max_position_error", "max position error [m]")):
        ax.set_xlabel(label)
        ax.set_ylabel("fraction of samples with a smaller error")
        ax.set_ylim(0, 1.02)
        if key in limits:
            lo, hi = min(l for l, _ in limits[key]), max(h for _, h in limits[key])
            ax.set_xscale("log")  # runs differ by orders of magnitude in their tails
            ax.set_xlim(lo / 1.05, hi * 1.05)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Paper flight under uncertainty: success and tracking error per study and gains")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "compare.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
