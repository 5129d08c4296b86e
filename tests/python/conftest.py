"""Shared fixtures of the Python tests: the ftquad command next to the module, and a runner."""
import json
import os
import subprocess
import sys

import pytest

import ftquad  # noqa: F401  (PYTHONPATH points at the build tree; see tests/python/CMakeLists.txt)

SOURCE_DIR = os.environ.get("FTQ_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
DATA = os.path.join(os.path.dirname(__file__), "data")


@pytest.fixture(scope="session")
def ftquad_bin():
    path = os.environ.get("FTQUAD_BIN")
    if not path or not os.path.exists(path):
        pytest.skip("FTQUAD_BIN (the ftquad command) is not set")
    return path


@pytest.fixture
def run_cmd(ftquad_bin):
    """Runs `ftquad ARGS...`; returns the CompletedProcess (text)."""

    def run(*args, check=True):
        p = subprocess.run([ftquad_bin, *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"ftquad {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p

    return run


def command_error(proc, command):
    """The message of a bad-input run: stderr minus 'ftquad COMMAND: ' and the newline."""
    assert proc.returncode == 2, proc.stderr
    prefix = f"ftquad {command}: "
    assert proc.stderr.startswith(prefix), proc.stderr
    return proc.stderr[len(prefix):].rstrip("\n")


def read_json(path):
    with open(path) as f:
        return json.load(f)


def read_csv(path):
    """header list and rows of cells, as written."""
    with open(path) as f:
        lines = f.read().splitlines()
    return lines[0].split(","), [line.split(",") for line in lines[1:]]
