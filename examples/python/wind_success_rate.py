#!/usr/bin/env python3
"""Monte-Carlo success rate of the paper flight under rising wind.

For each wind level w the study draws a constant wind force (normal, σ = w per horizontal axis)
plus gusts of σ = w/2 on top of mass and inertia uncertainty; ftquad.montecarlo runs it and reports
the success rate (no divergence, RMS position error within a limit) with its 95 % Wilson interval. Run:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/wind_success_rate.py --out wind.png
"""
import argparse
import os
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ftquad  # noqa: E402

STUDY = """\
name: wind-{w:g}
uncertain:
  mass: {{distribution: uniform, relative: 0.1}}
  inertia: {{distribution: uniform, relative: 0.1}}
  wind_force: {{distribution: normal, absolute: [{w!r}, {w!r}, 0]}}
disturbances:
  gust_sigma: [{g!r}, {g!r}, 0]
success:
  rms_position_error: {limit!r}
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=400)
    ap.add_argument("--t-end", type=float, default=50.0)
    ap.add_argument("--wind", type=float, nargs="+", default=[0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0],
                    help="σ of the constant wind force per horizontal axis [N]")
    ap.add_argument("--limit", type=float, default=1.5, help="success: RMS position error [m] (Table 1: 1.16)")
    ap.add_argument("--out", default="wind_success_rate.png")
    a = ap.parse_args()

    rate, low, high = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for w in a.wind:
            study = os.path.join(tmp, f"wind-{w:g}.yaml")
            with open(study, "w") as f:
                f.write(STUDY.format(w=float(w), g=float(w) / 2, limit=float(a.limit)))
            r = ftquad.montecarlo(study=study, samples=a.samples, seed=1, set={"simulation.t_end": a.t_end})
            rate.append(r.success_rate)
            low.append(r.success_rate_wilson95[0])
            high.append(r.success_rate_wilson95[1])
            print(f"wind sigma {w:g} N: success {100 * r.success_rate:.1f} % "
                  f"({r.counts.diverged} diverged of {a.samples})")
    rate, low, high = (100 * np.array(v) for v in (rate, low, high))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.fill_between(a.wind, low, high, alpha=0.25, label="95 % Wilson interval")
    ax.plot(a.wind, rate, "o-", label="success rate")
    ax.set(xlabel="σ of the wind force per horizontal axis [N]", ylabel="success [%]", ylim=(-2, 102),
           title=f"Paper flight: success = RMS error ≤ {a.limit:g} m ({a.samples} samples/level)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
