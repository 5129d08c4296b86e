#!/usr/bin/env python3
"""Sensitivity chart of a Monte-Carlo study: DIR/report.json -> DIR/sensitivity.png.

A heat map of Spearman's rank correlation between every uncertain parameter (columns) and every
metric plus the failure indicator (rows); blank cells have no correlation (a constant column or
metric). Values beyond 3 null standard deviations (1/sqrt(n-1)) are bold; smaller ones appear by
chance. Usage: robustness_sensitivity.py DIR [FIGURE_DIR]
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir, fig_dir=None):
    report = json.load(open(os.path.join(out_dir, "report.json")))
    sens = report["sensitivity"]
    params = sens["parameters"]
    rows = sens["metrics"]
    if not params:
        fig, ax = plt.subplots(figsize=(6, 2))
        ax.text(0.5, 0.5, "no uncertain parameter", ha="center", va="center")
        ax.axis("off")
        fig.savefig(os.path.join(fig_dir or out_dir, "sensitivity.png"), dpi=110)
        return
    grid = [[sens["rho"][m][p] for p in params] for m in rows]
    values = [[math.nan if v is None else v for v in row] for row in grid]
    fig, ax = plt.subplots(figsize=(1.0 * len(params) + 4, 0.42 * len(rows) + 2))
    im = ax.imshow(values, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax.set_xticks(range(len(params)), params, rotation=40, ha="right")
    ax.set_yticks(range(len(rows)), rows)
    for i, row in enumerate(grid):
        noise = 3 * (sens["null_sd_all"] if rows[i] == "failure" else sens["null_sd_completed"])
        for j, v in enumerate(row):
            if v is None:
                continue
            ax.text(j, i, f"{v:+.2f}", ha="center", va="center", fontsize=8,
                    fontweight="bold" if abs(v) >= noise else "normal",
                    color="white" if abs(v) > 0.6 else "black")
    fig.colorbar(im, ax=ax, label="Spearman rank correlation")
    ax.set_title(f"{report['study']['name']}: sensitivity of each metric to each parameter "
                 f"({report['counts']['completed']} completed samples)")
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir or out_dir, "sensitivity.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
