"""simulate and simulate_batch against `ftquad simulate`: the same JSON and CSV, bit for bit."""
import os

import numpy as np
import pytest

import ftquad
from conftest import SOURCE_DIR, read_csv, read_json

SHORT = ["simulation.t_end=4"]


def command_run(run_cmd, out, *args):
    run_cmd("simulate", "--out", out, *args)
    return read_json(out / "summary.json"), read_csv(out / "trajectory.csv")


def assert_trajectory_equals_csv(traj, csv):
    header, rows = csv
    assert list(traj.dtype.names) == header
    assert len(traj) == len(rows)
    for k, name in enumerate(header):
        column = np.array([float(r[k]) for r in rows])
        assert np.array_equal(traj[name], column), name  # round-trip cells: exact


def test_simulate_equals_command(run_cmd, tmp_path):
    summary, csv = command_run(run_cmd, tmp_path, "--set", SHORT[0])
    r = ftquad.simulate(set=SHORT)
    assert r.to_dict() == summary
    assert r.status == "ok" and r.diverged_at is None and r.cause is None
    assert r.metrics.rms_position_error == summary["metrics"]["rms_position_error"]
    assert_trajectory_equals_csv(r.trajectory, csv)


def test_diverged_run_equals_command(run_cmd, tmp_path):
    path = os.path.join(SOURCE_DIR, "experiments", "scenarios", "hover.yaml")
    args = ["simulation.t_end=3", "initial.velocity=[6, 0, 0]", "simulation.max_position_error=1.5"]
    summary, csv = command_run(run_cmd, tmp_path, "--scenario", path, *sum([["--set", a] for a in args], []))
    r = ftquad.simulate(path, set=args)
    assert r.to_dict() == summary
    assert_trajectory_equals_csv(r.trajectory, csv)
    assert summary["status"] == "diverged"
    assert r.diverged_at > 0 and r.cause


def test_batch_grid_equals_single_runs():
    base = ftquad.Scenario.paper().override(SHORT)
    rho = [15.0, 21.0]
    lam = [10.0, 21.0, 30.0]
    b = ftquad.simulate_batch(base, grid={"gains.rho11": rho, "gains.lambda11": lam}, record=[4])
    assert b.shape == (2, 3)
    assert b.metrics.rms_position_error.shape == (2, 3)
    assert b.final_state.shape == (2, 3, 24)
    for i, r_ in enumerate(rho):
        for j, l_ in enumerate(lam):
            one = ftquad.simulate(base, set={"gains.rho11": r_, "gains.lambda11": l_}, record=(i * 3 + j == 4))
            for name, value in one.to_dict()["metrics"].items():
                if value is None:  # a settling time of an error that did not settle
                    assert np.isnan(b.metrics[name][i, j]), name
                else:
                    assert b.metrics[name][i, j] == value, name
            assert b.status[i, j] == one.status
            assert b.scenarios[i * 3 + j] == one.scenario_object
            assert list(b.final_state[i, j]) == one.final_state
            if i * 3 + j == 4:
                assert np.array_equal(b.trajectories[4], one.trajectory)
            else:
                assert b.trajectories[i * 3 + j] is None


def test_batch_of_a_list_groups_by_simulation_section():
    paper = ftquad.Scenario.paper()
    scenarios = [paper.override("simulation.t_end=2"), paper.override("simulation.t_end=3"),
                 paper.override(["simulation.t_end=2", "gains.mu=1.2"]),
                 ftquad.Scenario.load(os.path.join(SOURCE_DIR, "experiments", "scenarios", "helix.yaml"),
                                      set="simulation.t_end=2")]
    b = ftquad.simulate_batch(scenarios)
    assert b.shape == (4,)
    for k, s in enumerate(scenarios):
        assert b.metrics.duration[k] == s["simulation.t_end"]
        assert b.metrics.ise_position[k] == ftquad.simulate(s, record=False).metrics.ise_position


def test_batch_overrides_and_divergence_arrays():
    base = ftquad.Scenario.paper().override(SHORT)
    b = ftquad.simulate_batch(base, overrides=[{}, "simulation.max_position_error=0.001", {"gains.mu": 1.1}])
    assert list(b.diverged) == [False, True, False]
    assert np.isnan(b.diverged_at[0]) and b.diverged_at[1] >= 0
    assert b.cause[1] == "position_error" and b.cause[0] == "" and b.cause_text[1]
    assert b.metrics.position_settled.dtype == bool


def test_batch_bad_override_names_the_set():
    with pytest.raises(ftquad.ConfigError) as e:
        ftquad.simulate_batch(ftquad.Scenario.paper(), grid={"gains.mu": [1.1, 0.5]})
    assert str(e.value).startswith("--set gains.mu: ")
    with pytest.raises(ValueError):
        ftquad.simulate_batch([ftquad.Scenario.paper()], grid={"gains.mu": [1.1]})
