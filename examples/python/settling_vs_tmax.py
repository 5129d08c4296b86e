#!/usr/bin/env python3
"""Measured position settling times against the fixed-time bound T_max of Lemma 4.

For gain sets with rising μ (ν = 1/μ) and two adaptation gains β (both enter T_max), ftquad.verify
flies regulation runs from random initial errors and measures when the position error settles
(‖ξ1‖ ≤ 5 cm for good); its report carries the position subsystem's T_max. The plot shows, per gain
set, the median, 95th percentile and worst settling time of the runs that settled within the
horizon against T_max, the fraction that settled beside each point: the claim is that no point
lies above the diagonal. (The attitude subsystem rarely settles to 0.02 rad within the horizon:
its error chatters, see experiments/verify/REPORT.md.) Run:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/settling_vs_tmax.py --out settling.png
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ftquad  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=100, help="initial conditions per gain set")
    ap.add_argument("--t-end", type=float, default=30.0, help="horizon of each run [s]")
    ap.add_argument("--mu", type=float, nargs="+", default=[1.05, 1.2, 1.4, 1.67])
    ap.add_argument("--beta", type=float, nargs="+", default=[7.0, 30.0], help="β_att = β_pos")
    ap.add_argument("--out", default="settling_vs_tmax.png")
    a = ap.parse_args()

    fig, ax = plt.subplots(figsize=(6.4, 5))
    points = []
    for beta, marker in zip(a.beta, "os^vD"):
        rows = []
        for mu in a.mu:
            gains = {"gains.mu": mu, "gains.nu": 1.0 / mu, "gains.beta_att": beta, "gains.beta_pos": beta,
                     "simulation.t_end": a.t_end}
            r = ftquad.verify(set=gains, samples=a.samples, seed=1, falsify=0, lyapunov_runs=0)
            pos = r.position
            print(f"beta {beta:g}, mu {mu:g}: position T_max {pos.T_max:.4g} s, {pos.settled}/{r.samples} "
                  f"settled, worst {pos.settling_time.max} s, {pos.violations} violations")
            if pos.settling_time.count == 0:
                continue
            st = pos.settling_time
            rows.append((pos.T_max, st.p50, st.p95, st.max))
            ax.annotate(f"{pos.settled}/{r.samples}", (pos.T_max, st.max), fontsize=7,
                        textcoords="offset points", xytext=(4, 4))
        if rows:
            t, p50, p95, worst = np.array(sorted(rows)).T
            line, = ax.plot(t, worst, marker + "-", label=f"worst, β = {beta:g}")
            ax.plot(t, p95, marker + "--", color=line.get_color(), mfc="none", label=f"p95, β = {beta:g}")
            ax.plot(t, p50, marker + ":", color=line.get_color(), mfc="none", label=f"median, β = {beta:g}")
            points += [*t, *p50, *worst]
    if points:
        diag = np.geomspace(min(points), max(points), 10)
        ax.plot(diag, diag, "k--", lw=1, label="settling = T_max")
    ax.axhline(a.t_end, color="grey", lw=0.8, ls="-.", label="horizon")
    ax.set(xscale="log", yscale="log", xlabel="T_max of Lemma 4, position subsystem [s]", ylabel="position settling time [s]",
           title=f"Regulation from random starts, {a.samples} per gain set")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
