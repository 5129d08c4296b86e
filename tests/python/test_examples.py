"""The scripts of examples/python run (at small sizes) and write their PNG."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

EXAMPLES = os.path.join(SOURCE_DIR, "examples", "python")

CASES = {
    "gain_sweep_heatmap.py": ["--n", "3", "--t-end", "2"],
    "settling_vs_tmax.py": ["--samples", "6", "--t-end", "6", "--mu", "1.1", "1.5", "--beta", "7"],
    "wind_success_rate.py": ["--samples", "6", "--t-end", "2", "--wind", "0", "1", "3"],
}


@pytest.mark.parametrize("script", sorted(CASES))
def test_example_writes_its_png(tmp_path, script):
    png = tmp_path / (script[:-3] + ".png")
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *CASES[script], "--out", str(png)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {png}" in p.stdout
