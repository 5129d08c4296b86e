"""Scenarios: the built-in one, files, --set overrides with the command's messages, YAML."""
import os
import pickle

import pytest

import ftquad
from conftest import SOURCE_DIR, command_error

SCENARIOS = os.path.join(SOURCE_DIR, "experiments", "scenarios")


def test_paper_scenario_is_table1():
    s = ftquad.Scenario.paper()
    assert s.name == "paper"
    assert s["gains.mu"] == 1.01
    assert s["gains.rho11"] == [21.0, 21.0, 21.0]
    assert s.to_dict()["controller"]["safeguard"] is True


def test_yaml_round_trip_keeps_every_bit():
    s = ftquad.Scenario.paper().override({"gains.mu": 1.0 + 2.0**-40, "initial.position": [0.1, 0.2, 0.3]})
    back = ftquad.Scenario.from_yaml(s.to_yaml())
    assert back == s
    assert back["gains.mu"] == 1.0 + 2.0**-40
    assert pickle.loads(pickle.dumps(s)) == s


def test_override_forms_agree():
    base = ftquad.Scenario.paper()
    a = base.override("gains.rho11=[20,21,22]")
    b = base.override(["gains.rho11=[20, 21, 22]"])
    c = base.override({"gains.rho11": [20, 21, 22]})
    assert a == b == c
    assert a["gains.rho11"] == [20.0, 21.0, 22.0]
    assert base["gains.rho11"] == [21.0, 21.0, 21.0]  # a value: the original is unchanged
    assert base.override({"controller.safeguard": False})["controller.safeguard"] is False


def test_load_matches_file():
    s = ftquad.Scenario.load(os.path.join(SCENARIOS, "helix.yaml"), set="simulation.t_end=2")
    assert s["trajectory.type"] == "helix"
    assert s["simulation.t_end"] == 2.0


@pytest.mark.parametrize(
    "assignment",
    ["gains.mu=0.9", "gains.rho11=[1,2]", "gains.nosuch=1", "plant.mass=heavy", "gains.mu"],
)
def test_bad_override_raises_the_command_message(run_cmd, tmp_path, assignment):
    expected = command_error(run_cmd("simulate", "--out", tmp_path, "--set", assignment, check=False), "simulate")
    with pytest.raises(ftquad.ConfigError) as e:
        ftquad.Scenario.paper().override(assignment)
    assert str(e.value) == expected
    assert isinstance(e.value, ValueError)
    with pytest.raises(ValueError) as e2:
        ftquad.simulate(set=assignment)
    assert str(e2.value) == expected


def test_bad_file_raises_the_command_message(run_cmd, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("gains:\n  mu: 0.5\n")
    expected = command_error(run_cmd("simulate", "--scenario", bad, "--out", tmp_path, check=False), "simulate")
    with pytest.raises(ftquad.ConfigError) as e:
        ftquad.Scenario.load(bad)
    assert str(e.value) == expected
    assert ":2:" in expected  # file:line
    missing = tmp_path / "missing.yaml"
    expected = command_error(run_cmd("simulate", "--scenario", missing, "--out", tmp_path, check=False), "simulate")
    with pytest.raises(ftquad.ConfigError) as e:
        ftquad.simulate(str(missing))
    assert str(e.value) == expected
