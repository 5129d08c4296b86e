"""bound, verify, montecarlo and tune against the commands: the same report.json, the same CSV."""
import os

import numpy as np
import pytest

import ftquad
from conftest import DATA, command_error, read_csv, read_json

STUDY = os.path.join(DATA, "small.study.yaml")
TUNING = os.path.join(DATA, "small.tuning.yaml")


def assert_columns_equal_csv(columns, csv):
    header, rows = csv
    assert list(columns) == header
    for k, name in enumerate(header):
        col = columns[name]
        cells = [r[k] for r in rows]
        if col.dtype.kind in "iu":
            assert [int(c) for c in cells] == col.tolist(), name
        elif col.dtype.kind == "f":
            expected = np.array([float(c) if c else np.nan for c in cells])
            assert np.array_equal(col, expected, equal_nan=True), name
        else:
            assert col.tolist() == cells, name


def test_bound_equals_command(run_cmd):
    import json

    expected = json.loads(run_cmd("bound", "--json", "--set", "gains.mu=1.2").stdout)
    assert ftquad.bound(set="gains.mu=1.2").to_dict() == expected
    b = ftquad.bound(ftquad.Scenario.paper())
    assert b.position.T_max == pytest.approx(4388.8, abs=0.1) or b.attitude.T_max == pytest.approx(4388.8, abs=0.1)


def test_bound_errors_are_the_command_messages(run_cmd):
    expected = command_error(run_cmd("bound", "--eta", "1.5", check=False), "bound")
    with pytest.raises(ValueError) as e:
        ftquad.bound(eta=1.5)
    assert str(e.value) == expected
    expected = command_error(run_cmd("bound", "--set", "gains.nu=1.2", check=False), "bound")
    with pytest.raises(ftquad.ConfigError) as e:
        ftquad.bound(set="gains.nu=1.2")
    assert str(e.value) == expected


VERIFY_FLAGS = dict(samples=24, seed=5, falsify=1, lyapunov_runs=1, threads=2)
VERIFY_SET = ["simulation.t_end=4"]
VERIFY_OPTIONS = ["falsification.evaluations=12"]


def test_verify_equals_command(run_cmd, tmp_path):
    run_cmd("verify", "--out", tmp_path, "--samples", 24, "--seed", 5, "--falsify", 1, "--lyapunov-runs", 1,
            "--threads", 2, "--no-plots", "--set", VERIFY_SET[0], "--option", VERIFY_OPTIONS[0])
    r = ftquad.verify(set=VERIFY_SET, options=VERIFY_OPTIONS, **VERIFY_FLAGS)
    assert r.to_dict() == read_json(tmp_path / "report.json")
    assert_columns_equal_csv(r.per_sample, read_csv(tmp_path / "samples.csv"))
    assert r.worst_scenario.to_yaml() == (tmp_path / "worst_scenario.yaml").read_text()
    assert {"monte_carlo_s", "falsification_s", "lyapunov_s"} <= set(r.timing.to_dict()) <= set(
        read_json(tmp_path / "run.json"))


def test_verify_bad_option_is_the_command_message(run_cmd, tmp_path):
    expected = command_error(run_cmd("verify", "--out", tmp_path, "--samples", 0, check=False), "verify")
    with pytest.raises(ValueError) as e:
        ftquad.verify(samples=0)
    assert str(e.value) == expected


def test_verify_rule_across_scenario_and_options_names_the_options_line(run_cmd, tmp_path):
    """A rule of VerifyProblem::Make (not of the options alone) is placed in the options file, as the command does."""
    config = tmp_path / "att.yaml"
    config.write_text("sampling: {attitude: 1.6}\n")
    expected = command_error(run_cmd("verify", "--config", config, "--out", tmp_path / "out", check=False), "verify")
    assert expected.startswith(f"{config}:1: sampling.attitude = 1.6")
    with pytest.raises(ftquad.ConfigError) as e:
        ftquad.verify(config=str(config))
    assert str(e.value) == expected


def test_montecarlo_equals_command(run_cmd, tmp_path):
    run_cmd("montecarlo", "--study", STUDY, "--out", tmp_path, "--no-plots", "--threads", 2,
            "--set", "simulation.t_end=3")
    r = ftquad.montecarlo(study=STUDY, set=["simulation.t_end=3"], threads=2)
    assert r.to_dict() == read_json(tmp_path / "report.json")
    assert_columns_equal_csv(r.per_sample, read_csv(tmp_path / "samples.csv"))
    assert 0 <= r.success_rate <= 1


def test_montecarlo_samples_and_seed_override(run_cmd, tmp_path):
    # the study's rule, naming the flag, for both (issue 9: no separate check of the command's)
    expected = command_error(run_cmd("montecarlo", "--study", STUDY, "--out", tmp_path, "--samples", 0,
                                     check=False), "montecarlo")
    assert expected == "--samples: samples = 0 violates samples >= 1"
    with pytest.raises(ftquad.ConfigError) as e:
        ftquad.montecarlo(study=STUDY, samples=0)
    assert str(e.value) == expected
    r = ftquad.montecarlo(study=STUDY, samples=5, seed=9, set="simulation.t_end=1")
    assert len(r.per_sample["index"]) == 5


def test_per_sample_false_is_the_same_report_without_columns(tmp_path, monkeypatch):
    """per_sample=False leaves the columns out and nothing else; the records stream through an
    anonymous temporary file in TMPDIR that takes no name there."""
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    kw = dict(study=STUDY, set=["simulation.t_end=1"], threads=2)
    full, lean = ftquad.montecarlo(**kw), ftquad.montecarlo(per_sample=False, **kw)
    assert "per_sample" in full and "per_sample" not in lean and "per_sample" not in lean.keys()
    with pytest.raises(AttributeError):
        lean.per_sample
    assert lean.to_dict() == full.to_dict()
    assert len(full.per_sample["index"]) == full.counts.samples == 23

    full = ftquad.verify(set=VERIFY_SET, options=VERIFY_OPTIONS, **VERIFY_FLAGS)
    lean = ftquad.verify(set=VERIFY_SET, options=VERIFY_OPTIONS, per_sample=False, **VERIFY_FLAGS)
    assert "per_sample" not in lean and lean.to_dict() == full.to_dict()
    assert lean.worst_scenario.to_yaml() == full.worst_scenario.to_yaml()
    assert set(lean.timing.to_dict()) == set(full.timing.to_dict())
    assert list(tmp_path.iterdir()) == []


def test_per_sample_columns_have_the_csv_types():
    r = ftquad.verify(samples=12, shells=3, set="simulation.t_end=2", falsify=0, lyapunov_runs=0)
    c = r.per_sample
    assert c["index"].dtype == np.int64 and c["index"].tolist() == list(range(12))
    assert c["shell"].dtype == np.int64 and c["shell"].tolist() == [i % 3 for i in range(12)]
    assert c["dx"].dtype == np.float64 and c["status"].dtype.kind == "U"
    assert c["position_settled"].dtype == np.int64
    box = ftquad.verify(samples=4, set="simulation.t_end=1", falsify=0, lyapunov_runs=0).per_sample
    assert box["shell"].dtype == np.float64 and np.isnan(box["shell"]).all()  # empty cells


def test_a_missing_temp_directory_is_an_error_naming_it(tmp_path, monkeypatch):
    missing = tmp_path / "missing"
    monkeypatch.setenv("TMPDIR", str(missing))
    with pytest.raises(RuntimeError, match=str(missing)):
        ftquad.montecarlo(study=STUDY, samples=2, set="simulation.t_end=1")


def test_tune_equals_command(run_cmd, tmp_path):
    run_cmd("tune", "--tuning", TUNING, "--out", tmp_path / "cmd", "--set", "simulation.t_end=2")
    seen = []
    r = ftquad.tune(TUNING, out=tmp_path / "py", set="simulation.t_end=2", callback=seen.append)
    expected = read_json(tmp_path / "cmd" / "report.json")
    got = r.to_dict()
    for record in got["best_instances"]:  # each replay names its own run's best.yaml
        record["replay"]["command"] = record["replay"]["command"].replace(str(tmp_path / "py"), str(tmp_path / "cmd"))
    assert got == expected  # timings are in run.json
    assert (tmp_path / "py" / "best.yaml").read_text() == (tmp_path / "cmd" / "best.yaml").read_text()
    assert set(r.timing.to_dict()) == set(read_json(tmp_path / "cmd" / "run.json"))
    assert (tmp_path / "py" / "history.csv").read_text().count("\n") == expected["evaluations"] + 1
    assert len(seen) == r.objective_calls
    assert seen[0].stage == "initial" and seen[0].cost == r.initial_cost
    assert min(p.cost for p in seen) == r.best_cost
    assert r.best_scenario["gains.lambda11"] == r.best_gains.lambda11


def test_tune_instance_replays_alone(run_cmd, tmp_path):
    """Every best_instances record names the command that flies its instance alone; it gives the same record."""
    import shlex

    run_cmd("tune", "--tuning", TUNING, "--out", tmp_path / "run", "--set", "simulation.t_end=2")
    records = read_json(tmp_path / "run" / "report.json")["best_instances"]
    assert [rec["instance"] for rec in records] == list(range(2))  # the two-plant set
    for rec in records:
        words = shlex.split(rec["replay"]["command"].replace("DIR", str(tmp_path / f"replay{rec['instance']}")))
        assert words[:2] == ["ftquad", "tune"] and rec["replay"]["index"] == rec["instance"]
        run_cmd(*words[1:])
        alone = read_json(tmp_path / f"replay{rec['instance']}" / "summary.json")
        for key in ("status", "diverged_at", "cause", "metrics", "label", "replay"):
            assert alone[key] == rec[key], key
    bad = run_cmd("tune", "--tuning", TUNING, "--out", tmp_path / "bad", "--replay", "2", check=False)
    assert command_error(bad, "tune") == "--replay: replay = 2 violates 0 <= replay < 2 (the instances of the scenario set)"


def test_tune_callback_stops_early(tmp_path):
    calls = []

    def stop_after_three(p):
        calls.append(p.evaluations)
        return len(calls) < 3

    r = ftquad.tune(TUNING, out=tmp_path, set="simulation.t_end=2", callback=stop_after_three)
    assert r.interrupted and r.stop_reason == "interrupted"
    assert len(calls) == 3  # no callback after the stop
    # a DIRECT stage journals the points of its batch already simulated, then stops
    full = ftquad.tune(TUNING, out=tmp_path / "full", set="simulation.t_end=2")
    assert 3 <= r.evaluations < full.evaluations


def test_tune_callback_exception_is_raised(tmp_path):
    def boom(p):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        ftquad.tune(TUNING, out=tmp_path, set="simulation.t_end=2", callback=boom)


def test_tune_bad_file_is_the_command_message(run_cmd, tmp_path):
    expected = command_error(run_cmd("tune", "--tuning", TUNING, "--out", tmp_path, "--tuning-set",
                                     "cost.divergence_penalty=-1", check=False), "tune")
    with pytest.raises(ftquad.ConfigError) as e:
        ftquad.tune(TUNING, out=tmp_path, tuning_set="cost.divergence_penalty=-1")
    assert str(e.value) == expected
