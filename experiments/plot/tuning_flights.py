#!/usr/bin/python3
"""Two flights of the same scenario side by side: Table 1's gains against tuned gains.

usage: tuning_flights.py TABLE1_DIR TUNED_DIR OUT.png [LABEL1 LABEL2]

Each DIR is an `ftquad simulate --out DIR` directory (trajectory.csv, summary.json).
Panels: the 3-D path with the desired one; the position error norm against time; x, y, z against
time; thrust U1 and tilt against time.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(d):
    rows = list(csv.DictReader(open(os.path.join(d, "trajectory.csv"))))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]}
    summary = json.load(open(os.path.join(d, "summary.json")))
    return cols, summary


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    a_dir, b_dir, out = sys.argv[1:4]
    labels = sys.argv[4:6] if len(sys.argv) >= 6 else ["Table 1", "tuned"]
    flights = [load(a_dir), load(b_dir)]
    colours = ["tab:red", "tab:blue"]
    fig = plt.figure(figsize=(12, 8.5))
    ax3 = fig.add_subplot(2, 2, 1, projection="3d")
    ref = flights[0][0]
    ax3.plot(ref["xd"], ref["yd"], ref["zd"], "k--", lw=1, label="desired")
    for (c, s), col, lab in zip(flights, colours, labels):
        ax3.plot(c["x"], c["y"], c["z"], color=col, lw=1, label=lab)
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.set_title("path")
    ax3.legend(fontsize=8)

    ax = fig.add_subplot(2, 2, 2)
    for (c, s), col, lab in zip(flights, colours, labels):
        e = [math.sqrt((x - xd) ** 2 + (y - yd) ** 2 + (z - zd) ** 2)
             for x, y, z, xd, yd, zd in zip(c["x"], c["y"], c["z"], c["xd"], c["yd"], c["zd"])]
        m = s["metrics"]
        status = s["status"] if s["status"] == "ok" else f"diverged at {s['diverged_at']:.2f} s"
        ax.plot(c["t"], e, color=col, lw=1,
                label=f"{lab}: RMS {m['rms_position_error']:.3f} m, max {m['max_position_error']:.2f} m ({status})")
    ax.set_yscale("log")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|position error| [m]")
    ax.set_title("position error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)

    ax = fig.add_subplot(2, 2, 3)
    for k, ls in (("x", "-"), ("y", ":"), ("z", "-.")):
        ax.plot(ref["t"], ref[k + "d"], color="black", ls=ls, lw=0.8)
        for (c, s), col in zip(flights, colours):
            ax.plot(c["t"], c[k], color=col, ls=ls, lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("x (solid), y (dotted), z (dash-dot) [m]")
    ax.set_title("position (black: desired)")
    ax.grid(True, alpha=0.3)

    ax = fig.add_subplot(2, 2, 4)
    for (c, s), col, lab in zip(flights, colours, labels):
        ax.plot(c["t"], c["U1"], color=col, lw=0.8, label=f"{lab} U1")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("thrust U1 [N]")
    ax.grid(True, alpha=0.3)
    ax2 = ax.twinx()
    for (c, s), col in zip(flights, colours):
        tilt = [math.degrees(math.acos(max(-1.0, min(1.0, math.cos(p) * math.cos(q)))))
                for p, q in zip(c["phi"], c["theta"])]
        ax2.plot(c["t"], tilt, color=col, lw=0.6, ls=":", alpha=0.8)
    ax2.set_ylabel("tilt [deg] (dotted)")
    ax.set_title("thrust and tilt")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
