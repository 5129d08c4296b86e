#!/usr/bin/env python3
"""Comparison of the robustness experiment's runs: OUT/runs.txt -> OUT/compare.png.

runs.txt lists "study gains scenario dir" per line (written by experiments/robustness/run). Left:
success rate with its 95 % Wilson interval per run; middle and right: the distributions of RMS and
maximum position error over the completed samples of each run. Usage: robustness_compare.py OUT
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
    for study, gains, _, run_dir in runs:
        report = json.load(open(os.path.join(run_dir, "report.json")))
        label = f"{study.replace('paper_', '')} / {gains}"
        lo, hi = report["success_rate_wilson95"]
        rate = report["success_rate"]
        labels.append(label)
        rates.append(100 * rate)
        errs.append([100 * (rate - lo), 100 * (hi - rate)])
        rows = [r for r in csv.DictReader(open(os.path.join(run_dir, "samples.csv")))
                if r["status"] == "ok"]
        for ax, key in ((axes[1], "rms_position_error"), (axes[2], "max_position_error")):
            values = [float(r[key]) for r in rows]
            if values:
                ax.hist(values, bins=60, histtype="step", lw=1.5,
                        label=f"{label} ({len(values)} completed)")
    axes[0].barh(range(len(labels)), rates, xerr=list(zip(*errs)) if errs else None,
                 color="#4c72b0", capsize=4)
    axes[0].set_yticks(range(len(labels)), labels)
    axes[0].set_xlim(0, 100)
    axes[0].set_xlabel("success rate [%] (95 % Wilson interval)")
    for i, r in enumerate(rates):
        axes[0].text(min(r + 2, 80), i, f"{r:.1f} %", va="center")
    axes[1].set_xlabel("RMS position error [m]")
    axes[2].set_xlabel("max position error [m]")
    for ax in axes[1:]:
        ax.set_ylabel("samples")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.suptitle("Paper flight under uncertainty: success and tracking error per study and gains")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "compare.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
