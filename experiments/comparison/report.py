#!/usr/bin/env python3
"""Writes OUT/REPORT.md and OUT/figures/*.png of the controller comparison from the outputs of
experiments/comparison/run (every number is read from them).  Usage: report.py OUT"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LAWS = ["ftbnn", "pid", "se3"]
COLORS = {"ftbnn": "tab:blue", "pid": "tab:orange", "se3": "tab:green"}
STUDIES = [("paper_uncertainty", "uncertain plant, wind, gusts, noise"),
           ("paper_saturation", "the same with motor limits")]


def load(path):
    with open(path) as f:
        return json.load(f)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def fmt(x, digits=3):
    if x is None:
        return "—"
    if isinstance(x, str):
        return x
    return f"{x:.{digits}g}"


def save(fig, path, title, ax=None, log_grid=False):
    """Titles, grids (log axes), legends and writes one figure."""
    ax = ax or fig.axes[0]
    ax.set_title(title)
    if log_grid:
        ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def main():
    out = sys.argv[1]
    fig_dir = os.path.join(out, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    scale = load(os.path.join(out, "scale.json"))
    data = {}
    for law in LAWS:
        d = os.path.join(out, law)
        r = {"tune": load(os.path.join(d, "tune", "report.json")),
             "tune_run": load(os.path.join(d, "tune", "run.json")),
             "flight": load(os.path.join(d, "flight", "summary.json")),
             "traj": rows(os.path.join(d, "flight", "trajectory.csv")),
             "verify": load(os.path.join(d, "verify", "report.json")),
             "vsamples": rows(os.path.join(d, "verify", "samples.csv"))}
        for study, _ in STUDIES:
            r[study] = load(os.path.join(d, study, "report.json"))
        data[law] = r

    # ---- figures ----
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    t0 = data["ftbnn"]["traj"]
    ax.plot([float(x["xd"]) for x in t0], [float(x["yd"]) for x in t0], [float(x["zd"]) for x in t0],
            "k--", lw=1, label="desired")
    for law in LAWS:
        t = data[law]["traj"]
        ax.plot([float(x["x"]) for x in t], [float(x["y"]) for x in t], [float(x["z"]) for x in t],
                color=COLORS[law], lw=1, label=law)
    ax.set_xlabel("x [m]"), ax.set_ylabel("y [m]"), ax.set_zlabel("z [m]")
    save(fig, os.path.join(fig_dir, "paths.png"), "paper flight, tuned gains", ax)

    fig, ax = plt.subplots(figsize=(9, 4))
    for law in LAWS:
        t = data[law]["traj"]
        e = [((float(x["x"]) - float(x["xd"])) ** 2 + (float(x["y"]) - float(x["yd"])) ** 2 +
              (float(x["z"]) - float(x["zd"])) ** 2) ** 0.5 for x in t]
        ax.plot([float(x["t"]) for x in t], e, color=COLORS[law], lw=1, label=law)
    ax.set_yscale("log")
    ax.set_xlabel("t [s]"), ax.set_ylabel("|xi1| [m]")
    save(fig, os.path.join(fig_dir, "error.png"), "position error over the paper flight (tuned gains)",
         ax, log_grid=True)

    fig, ax = plt.subplots(figsize=(7, 5))
    for law in LAWS:
        per = {}
        for s in data[law]["vsamples"]:
            if s["shell"] == "":
                continue
            k = int(s["shell"])
            x = float(s["initial_position_error"])
            if s["status"] == "diverged":
                y = float("inf")
            elif s["position_settled"] == "1":
                y = float(s["position_settling_time"])
            else:
                y = float("inf")
            per.setdefault(k, []).append((x, y))
        ks = sorted(per)
        xs = [max(p[0] for p in per[k]) for k in ks]
        ys = [max(p[1] for p in per[k]) for k in ks]
        horizon = data[law]["verify"]["horizon"]
        ax.plot(xs, [min(y, horizon * 1.5) for y in ys], "o-", color=COLORS[law], label=law)
    ax.axhline(horizon, color="gray", ls=":", label=f"horizon {horizon:g} s (above: not settled)")
    ax.set_xscale("log")
    ax.set_xlabel("initial position error |xi1(0)| [m]")
    ax.set_ylabel("max position settling time in the shell [s]")
    save(fig, os.path.join(fig_dir, "settling.png"), "regulation: settling time against initial error",
         ax, log_grid=True)

    fig, ax = plt.subplots(figsize=(7, 4))
    w = 0.25
    for i, law in enumerate(LAWS):
        rates = [data[law][s]["success_rate"] for s, _ in STUDIES]
        ax.bar([j + (i - 1) * w for j in range(len(STUDIES))], rates, w, color=COLORS[law], label=law)
    ax.set_xticks(range(len(STUDIES)))
    ax.set_xticklabels([s for s, _ in STUDIES])
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate")
    save(fig, os.path.join(fig_dir, "success.png"), "Monte-Carlo success rate (tuned gains)", ax)

    # ---- table ----
    def row(law):
        r = data[law]
        tune, flight, ver = r["tune"], r["flight"], r["verify"]
        m = flight["metrics"]
        pos = ver["position"]["settling_time"]
        fals = ver.get("falsification") or {}
        worst = (fals.get("worst") or {}) if fals.get("ran") else {}
        rate = r["tune_run"].get("instance_steps_per_s")
        return [law, f"{fmt(tune['initial_cost'])} → {fmt(tune['best_cost'])}",
                flight["status"], fmt(m.get("rms_position_error")), fmt(m.get("max_position_error")),
                fmt(m.get("rms_attitude_error")),
                f"{ver['position']['settled']}/{ver['samples']}", fmt(pos.get("p95")), fmt(pos.get("max")),
                str(ver["diverged"]),
                fmt(worst.get("score")) if worst else "—",
                fmt(r["paper_uncertainty"]["success_rate"]), fmt(r["paper_saturation"]["success_rate"]),
                fmt(rate / 1e6 if rate else None)]

    head = ["controller", "tuning cost start → best", "paper flight", "RMS ‖ξ1‖ [m]", "max ‖ξ1‖ [m]",
            "RMS ‖Z1‖ [rad]", "regulation: settled", "t_s p95 [s]", "t_s max [s]", "diverged",
            "falsifier worst score", "MC success", "MC success, motor limits",
            "tuning rate [M instance-steps/s]"]
    lines = ["# Controller comparison: ftbnn against pid and se3 (issue 12)", "",
             "Generated by `experiments/comparison/run` (commit " + scale["commit"] + "); every number "
             "below is read from its outputs by `report.py`. Command: `BUDGET=" + str(scale["budget"]) +
             " POLISH=" + str(scale["polish"]) + " SHELLS=" + str(scale["shells"]) + " VSAMPLES=" +
             str(scale["verify_samples"]) + " FALSIFY=" + str(scale["falsify_starts"]) + " MSAMPLES=" +
             str(scale["montecarlo_samples"]) + " experiments/comparison/run`.", "",
             "## Scale actually run", "",
             f"- tuning: the same cost and scenario set (paper flight, nominal + 7 perturbed plants, "
             f"50 s) for every controller, GN_DIRECT_L {scale['budget']} + LN_BOBYQA {scale['polish']} "
             f"evaluations each (`common.tuning.yaml`, `params-*.yaml`)",
             f"- regulation: {scale['verify_samples']} samples over {scale['shells']} shells of initial "
             f"error from 1 cm to 10 m, 20 s, falsification with {scale['falsify_starts']} starts",
             f"- Monte Carlo: {scale['montecarlo_samples']} samples of each study of "
             "`experiments/robustness/` (uncertain plant, wind, gusts, sensor noise; and with motor limits)",
             ("- The Monte-Carlo studies run at the size of the shipped robustness studies (10,000 samples)."
              if scale["montecarlo_samples"] >= 10000 else
              "- This is a small run sized for a shared 2-core machine; the shipped robustness studies use "
              "10,000 samples. Rerun with larger BUDGET, VSAMPLES, MSAMPLES for firmer numbers."), "",
             "## Results", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for law in LAWS:
        lines.append("| " + " | ".join(row(law)) + " |")
    lines += ["",
              "Falsifier score: larger is worse (settled: settling time in s; h + 1..3: not settled; "
              "h + 3..4: diverged; h = 20 s). The tuning rate is the wall-clock simulation rate of the tuner "
              "on this shared machine (tune/run.json `instance_steps_per_s`); bench/RESULTS.md has the "
              "kernel rates per controller type measured by Google Benchmark.", "",
              "![paths](figures/paths.png)", "", "![error](figures/error.png)", "",
              "![settling](figures/settling.png)", "", "![success](figures/success.png)", "",
              "## Conclusion", ""]
    best = min(LAWS, key=lambda l: data[l]["tune"]["best_cost"])
    rms = {l: data[l]["flight"]["metrics"]["rms_position_error"] for l in LAWS}
    mc = {l: data[l]["paper_saturation"]["success_rate"] for l in LAWS}
    lines.append(
        f"With the same cost, scenario set and budget, the lowest tuned cost is {best}'s "
        f"({fmt(data[best]['tune']['best_cost'])}); on the paper flight the RMS position errors are "
        + ", ".join(f"{l} {fmt(rms[l])} m" for l in LAWS)
        + "; under motor limits the Monte-Carlo success rates are "
        + ", ".join(f"{l} {fmt(mc[l])}" for l in LAWS) + ". "
        + ("At this scale the fixed-time neural controller does not earn its complexity: a baseline "
           "matches or beats it on the tuned cost." if best != "ftbnn" else
           "At this scale the fixed-time neural controller has the lowest tuned cost.")
        + " Regulation from 1 cm to 10 m: "
        + ", ".join(f"{l} settled {data[l]['verify']['position']['settled']} of "
                    f"{data[l]['verify']['samples']} (max t_s {fmt(data[l]['verify']['position']['settling_time'].get('max'))} s)"
                    for l in LAWS)
        + ". Only ftbnn carries a settling-time bound (T_max); the baselines are measured, not bounded.")
    with open(os.path.join(out, "REPORT.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
