#!/usr/bin/env python3
"""RMS position error of the paper flight over a grid of the position gains λ11 × λ21.

One simulate_batch call flies every grid point (TBB threads, the GIL released); diverged points
are hatched. Run from the repository root after building:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/gain_sweep_heatmap.py --out sweep.png
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ftquad  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=24, help="grid points per axis")
    ap.add_argument("--t-end", type=float, default=50.0, help="flight length [s]")
    ap.add_argument("--out", default="gain_sweep_heatmap.png")
    a = ap.parse_args()

    base = ftquad.Scenario.paper().override({"simulation.t_end": a.t_end})
    lambda11 = np.geomspace(2.0, 100.0, a.n)
    lambda21 = np.geomspace(2.0, 100.0, a.n)
    b = ftquad.simulate_batch(base, grid={"gains.lambda11": lambda11, "gains.lambda21": lambda21})
    rms = np.where(b.diverged, np.nan, b.metrics.rms_position_error)  # rows: λ11, columns: λ21

    fig, ax = plt.subplots(figsize=(6.4, 5))
    mesh = ax.pcolormesh(lambda21, lambda11, rms, shading="nearest", norm=matplotlib.colors.LogNorm(),
                         cmap="viridis")
    if b.diverged.any():
        ax.contourf(lambda21, lambda11, b.diverged.astype(float), levels=[0.5, 1.5], hatches=["xx"],
                    colors="none")
    ax.plot(21, 21, "r*", ms=12, label="Table 1")
    ax.set(xscale="log", yscale="log", xlabel=r"$\lambda_{21}$", ylabel=r"$\lambda_{11}$",
           title=f"RMS position error, paper flight ({a.t_end:g} s), {b.diverged.sum()} diverged")
    fig.colorbar(mesh, label="RMS position error [m]")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    best = np.unravel_index(np.nanargmin(rms), rms.shape)
    print(f"{rms.size} flights; best RMS {rms[best]:.4g} m at lambda11 = {lambda11[best[0]]:.3g}, "
          f"lambda21 = {lambda21[best[1]]:.3g}; wrote {a.out}")


if __name__ == "__main__":
    main()
