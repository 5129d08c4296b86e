#!/usr/bin/python3
"""Figures of the paper's Section IV (Figs 2-8) from ftquad trajectory.csv files.

usage: paper_figures.py OUT_DIR LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Each RUN_DIR holds trajectory.csv and summary.json written by `ftquad simulate`. Writes to OUT_DIR:
  fig2_path3d.png       3-D path of each run (one panel each) with the desired one
  fig3_5_position.png   x, y, z against desired (Figs 5, 4, 3)
  fig6_8_attitude.png   roll, pitch, yaw against their commands (Figs 8, 7, 6)
  errors.png            position error norm and attitude error norm against time
A diverged run is drawn up to its divergence time, which is marked.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(run_dir):
    with open(os.path.join(run_dir, "trajectory.csv")) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0].keys()} if rows else {}
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    return cols, summary


def main():
    out = sys.argv[1]
    runs = []
    for arg in sys.argv[2:]:
        label, path = arg.split("=", 1)
        cols, summary = load(path)
        runs.append((label, cols, summary))
    os.makedirs(out, exist_ok=True)
    ref = max(runs, key=lambda r: len(r[1]["t"]))[1]  # longest run carries the desired signals
    styles = ["-", "--", ":", "-."]

    # one 3-D panel per run, each with the desired path, so a diverging run does not squash the rest
    fig = plt.figure(figsize=(6.5 * len(runs), 6))
    for i, (label, c, s) in enumerate(runs):
        ax = fig.add_subplot(1, len(runs), i + 1, projection="3d")
        ax.plot(ref["xd"], ref["yd"], ref["zd"], "k-", lw=2.5, alpha=0.35, label="desired")
        ax.plot(c["x"], c["y"], c["z"], "-", lw=1.2, color=f"C{i}", label=label)
        title = label
        if s["status"] == "diverged":
            ax.scatter([c["x"][-1]], [c["y"][-1]], [c["z"][-1]], marker="x", s=60, color="red",
                       label=f"diverged at {s['diverged_at']:.2f} s")
            title += f" (diverged at {s['diverged_at']:.2f} s)"
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        ax.set_title(title)
        ax.legend(loc="upper left", fontsize=8)
    fig.suptitle("Tracking situation (Fig. 2)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig2_path3d.png"), dpi=110)
    plt.close(fig)

    for fname, keys, dkeys, names, unit, title in [
        ("fig3_5_position.png", ["x", "y", "z"], ["xd", "yd", "zd"], ["x", "y", "z"], "m",
         "Position against desired (Figs 5, 4, 3)"),
        ("fig6_8_attitude.png", ["phi", "theta", "psi"], ["phid", "thetad", "psid"],
         ["roll", "pitch", "yaw"], "rad", "Attitude against command (Figs 8, 7, 6)"),
    ]:
        fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
        for ax, k, dk, name in zip(axes, keys, dkeys, names):
            ax.plot(ref["t"], ref[dk], "k-", lw=2.5, alpha=0.35, label=f"{name} desired")
            for i, (label, c, s) in enumerate(runs):
                ax.plot(c["t"], c[k], styles[i % 4], lw=1.0, label=f"{name} {label}")
                if s["status"] == "diverged":
                    ax.axvline(s["diverged_at"], color="red", lw=0.8, ls=":")
            ax.set_ylabel(f"{name} [{unit}]")
            ax.grid(alpha=0.3)
            ax.legend(loc="best", fontsize=8)
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(os.path.join(out, fname), dpi=120)
        plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, (label, c, s) in enumerate(runs):
        ep = [((c["x"][j] - c["xd"][j]) ** 2 + (c["y"][j] - c["yd"][j]) ** 2 +
               (c["z"][j] - c["zd"][j]) ** 2) ** 0.5 for j in range(len(c["t"]))]
        ea = [((c["phi"][j] - c["phid"][j]) ** 2 + (c["theta"][j] - c["thetad"][j]) ** 2) ** 0.5
              for j in range(len(c["t"]))]
        axes[0].semilogy(c["t"], [max(e, 1e-6) for e in ep], styles[i % 4], label=label)
        axes[1].semilogy(c["t"], [max(e, 1e-8) for e in ea], styles[i % 4], label=label)
        if s["status"] == "diverged":
            for ax in axes:
                ax.axvline(s["diverged_at"], color="red", lw=0.8, ls=":")
    axes[0].set_ylabel("‖ξ1‖ [m]")
    axes[1].set_ylabel("‖(φ−φd, θ−θd)‖ [rad]")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle("Tracking errors")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "errors.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
