#!/usr/bin/env python3
"""REPORT.md of the verifier experiment from experiments/verify/out/ (written by ./run).

Every number in the report is read from the outputs of `ftquad bound` and `ftquad verify`; the
sentences that judge them are conditional on those numbers. Usage: make_report.py OUT_DIR QUICK
"""
import csv
import json
import os
import sys

CASES = [
    ("table1", "Table 1 gains (mu = 1.01, nu = 0.99)", "regulation_table1.yaml"),
    ("mu53", "mu = 5/3, nu = 3/5 (other gains Table 1)", "regulation_mu53.yaml"),
    ("separated", "control: Table 1 attitude gains, position gains 2/1/4/1", "regulation_separated.yaml"),
]
CONSTANTS = ["a_mu", "c0", "a_nu", "d0", "rho_h", "rho_l", "rho_h_tilde", "T_max"]


def load(out, name):
    d = os.path.join(out, name)
    if not os.path.exists(os.path.join(d, "report.json")):
        return None
    rep = json.load(open(os.path.join(d, "report.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "samples.csv"))))
    wall = json.load(open(os.path.join(out, name + ".wall.json")))
    return rep, rows, wall


def g(x, digits=4):
    return "–" if x is None else f"{x:.{digits}g}"


def pct(k, n):
    return "–" if n == 0 else f"{100.0 * k / n:.1f} %"


def stats_line(st):
    if st["count"] == 0:
        return "none settled"
    return (f"max {g(st['max'])} s, mean {g(st['mean'])} s, p50 {g(st['p50'])} s, "
            f"p95 {g(st['p95'])} s, p99 {g(st['p99'])} s (n = {st['count']})")


def bound_table(out):
    lines = ["| constant | " + " | ".join(f"{label.split(' (')[0]} att. | pos." for _, label, _ in CASES) + " |",
             "|---|" + "---|---|" * len(CASES)]
    bounds = []
    for key, _, _ in CASES:
        path = os.path.join(out, key + "-box.bound.json")
        bounds.append(json.load(open(path)) if os.path.exists(path) else None)
    for c in CONSTANTS:
        cells = []
        for b in bounds:
            cells += ["–", "–"] if b is None else [g(b["attitude"][c], 6), g(b["position"][c], 6)]
        lines.append(f"| {c} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def box_section(label, data):
    rep, rows, wall = data
    n = rep["samples"]
    conclusive = n - rep["inconclusive"]
    out = [f"#### {label}: box of offsets, {n} samples, horizon {g(rep['horizon'])} s",
           "",
           f"Command: `{wall['command']}` — wall time {g(wall['wall_s'], 3)} s on {wall['nproc']} cores "
           f"(Monte Carlo {g(rep['timing']['monte_carlo_s'], 3)} s, falsification "
           f"{g(rep['timing']['falsification_s'], 3)} s, Lyapunov check {g(rep['timing']['lyapunov_s'], 3)} s).",
           "",
           f"| | count |", "|---|---|",
           f"| settled (both subsystems) | {rep['settled']} ({pct(rep['settled'], n)}) |",
           f"| not settled within the horizon | {rep['not_settled']} ({pct(rep['not_settled'], n)}) |",
           f"| diverged | {rep['diverged']} ({pct(rep['diverged'], n)}) {rep['divergence_causes'] or ''} |",
           f"| verdict holds / violation / inconclusive | {rep['holds']} / {rep['violations']} / {rep['inconclusive']} |",
           "",
           f"- position (T_max {g(rep['position']['T_max'], 6)} s, ‖ξ1‖ ≤ {rep['tolerances']['position']} m): "
           f"{rep['position']['settled']} settled — {stats_line(rep['position']['settling_time'])}",
           f"- attitude (T_max {g(rep['attitude']['T_max'], 6)} s, ‖Z1‖ ≤ {rep['tolerances']['attitude']} rad): "
           f"{rep['attitude']['settled']} settled — {stats_line(rep['attitude']['settling_time'])}",
           f"- both: {stats_line(rep['settling_time'])}",
           f"- P(violation), one-sided Clopper–Pearson at {rep['confidence']}: "
           + (f"≤ {g(rep['violation_upper_bound'])} and ≥ {g(rep['violation_lower_bound'])} over the "
              f"{conclusive} conclusive samples" if conclusive else "no conclusive sample (the horizon is shorter than T_max)")
           + f"; ≤ {g(rep['violation_upper_bound_conservative'])} counting the inconclusive ones as violations. "
             f"{rep['samples_needed']} violation-free samples would certify P ≤ {rep['epsilon']}.",
           ]
    w = rep["worst"]
    if w:
        out.append(f"- worst sample: index {w['index']} ({w['status']}, score {g(w['score'])}), "
                   f"|ξ1(0)| = {g(w['initial_position_error'])} m; replay: "
                   f"`ftquad verify ... --replay {w['index']} --out DIR` or `ftquad simulate --scenario "
                   f"out/<case>/worst_scenario.yaml`.")
    f = rep.get("falsification")
    if f and f["ran"]:
        best = f["worst"]
        out.append(f"- falsification ({f['algorithm']} over {len(f['dimensions'])} offsets, {f['simulations']} "
                   f"simulations from the {len(f['runs'])} worst samples): worst score {g(best['score'])} "
                   f"({best['status']}) against the Monte-Carlo worst {g(w['score'])}.")
    ly = rep.get("lyapunov")
    if ly and ly["ran"]:
        for sub in ["position", "attitude"]:
            s = ly[sub]
            ideal = s["ideal"]
            out.append(
                f"- Lyapunov, {sub}: fitted θ = [{', '.join(g(t, 3) for t in s['theta'])}], δ̄ = {g(s['delta_bar'])}, "
                f"C = {g(s['C'])}, residual radius (in V) {g(s['residual_radius'])}; samples outside the residual "
                f"set: {s['tracking']['outside_residual_set']} of {s['tracking']['points']}"
                + (" (the check with the fitted C is vacuous)" if s["tracking"]["vacuous"] else
                   f", of which {s['tracking']['violations']} violate (41)")
                + f". Against the decay alone (C = 0): V̇ > −ρ̃_h V^μ − ρ_l V^ν at "
                  f"{ideal['violations']} of {ideal['points']} instants ({pct(ideal['violations'], ideal['points'])}).")
        errs = [r["controller_state_error"] for r in ly["runs"]]
        out.append(f"- controller-state reconstruction error (max over the {len(errs)} runs): {g(max(errs), 2)}.")
    out.append("")
    out.append(f"![settling vs initial error](out/{rows and ''}{{}}/settling_vs_initial_error.png)")
    return out


def shell_section(label, name, data):
    rep, rows, wall = data
    out = [f"#### {label}: shells of initial position error, {rep['samples']} samples, horizon {g(rep['horizon'])} s",
           "",
           f"Command: `{wall['command']}` — wall time {g(wall['wall_s'], 3)} s.",
           "",
           "| ‖ξ1(0)‖ [m] | n | position settled | max t_s,pos [s] | attitude settled | max t_s,att [s] | diverged |",
           "|---|---|---|---|---|---|---|"]
    shells = {}
    for r in rows:
        shells.setdefault(int(r["shell"]), []).append(r)
    for k in sorted(shells):
        rs = shells[k]
        radius = max(float(r["initial_position_error"]) for r in rs)
        pos = [float(r["position_settling_time"]) for r in rs if r["position_settled"] == "1"]
        att = [float(r["attitude_settling_time"]) for r in rs if r["attitude_settled"] == "1"]
        div = sum(1 for r in rs if r["status"] == "diverged")
        out.append(f"| {g(radius, 3)} | {len(rs)} | {pct(len(pos), len(rs))} | {g(max(pos)) if pos else '–'} | "
                   f"{pct(len(att), len(rs))} | {g(max(att)) if att else '–'} | {div} |")
    out += ["", f"![settling vs initial error](out/{name}/settling_vs_initial_error.png)", ""]
    return out


def main(out, quick):
    lines = ["# Verifier experiment: T_max of Lemma 4 against measured settling times", "",
             "Generated by `experiments/verify/run` from the outputs in `experiments/verify/out/`; every number "
             "below is read from `report.json`, `samples.csv` and `ftquad bound --json`."
             + (" **Quick mode: a tenth of the samples.**" if quick == "1" else ""), "",
             "Problem: regulation to the origin (trajectory `setpoint`), settling per SPEC §6 measured by the core "
             "at every RK4 step (dt = 1 ms, so settling times are resolved to 1 ms), tolerances ‖ξ1‖ ≤ 0.05 m and "
             "‖Z1‖ ≤ 0.02 rad. Box: uniform offsets Δp ∈ ±1 m, Δv ∈ ±0.5 m/s, ΔΘ ∈ ±0.3 rad, ΔΩ ∈ ±0.5 rad/s. "
             "Shells: Sobol directions, ‖Δp‖ on 21 sizes from 1 cm to 100 m, nothing else offset.", "",
             "## T_max and every constant (SPEC §5, η = 0.5)", "", bound_table(out), ""]
    findings = []
    for key, label, _ in CASES:
        box = load(out, key + "-box")
        sh = load(out, key + "-shells")
        if box is None and sh is None:
            continue
        lines += [f"## {label}", ""]
        if box:
            sec = box_section(label, box)
            sec[-1] = f"![settling vs initial error](out/{key}-box/settling_vs_initial_error.png) " \
                      f"![histogram](out/{key}-box/settling_hist.png)"
            lines += sec + [""]
        if sh:
            lines += shell_section(label, key + "-shells", sh)
        for data, kind in [(box, "box"), (sh, "shells")]:
            if data is None:
                continue
            rep = data[0]
            n = rep["samples"]
            tmax = max(rep["position"]["T_max"], rep["attitude"]["T_max"])
            mx = rep["settling_time"]["max"]
            findings.append(
                f"- {label}, {kind}: {rep['settled']} of {n} samples settled in both subsystems "
                f"({pct(rep['settled'], n)}), {rep['diverged']} diverged; "
                + (f"the slowest settled sample took {g(mx)} s against T_max = {g(tmax, 5)} s"
                   if mx is not None else "no sample settled in both subsystems")
                + (f"; {rep['violations']} conclusive violations of the fixed-time claim" if rep['violations']
                   else "; no conclusive violation")
                + (f", {rep['inconclusive']} inconclusive (horizon {g(rep['horizon'])} s < T_max)" if rep['inconclusive'] else "")
                + ".")
    lines += ["## What holds and what does not", ""] + findings + [""]
    t1 = load(out, "table1-box")
    if t1:
        wall = t1[2]
        lines += ["## Timing", "",
                  f"The Table 1 box case (10,000 samples unless quick): `{wall['command']}` took {g(wall['wall_s'], 3)} s wall on "
                  f"{wall['nproc']} cores, of which the Monte Carlo itself {g(t1[0]['timing']['monte_carlo_s'], 3)} s "
                  f"({g(t1[0]['samples'] * t1[0]['horizon'] / t1[0]['timing']['monte_carlo_s'], 4)} simulated seconds "
                  f"per wall second).", ""]
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "0")
