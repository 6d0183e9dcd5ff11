"""Every script in examples/ runs headless and prints what it promises."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).parents[2] / "examples").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(script, tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    r = subprocess.run(
        [sys.executable, str(script)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
        env=env,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip(), "an example should print its result"


def test_plan_slopes_reaches_every_nail():
    r = subprocess.run(
        [sys.executable, str(EXAMPLES[0].with_name("plan_slopes.py"))],
        capture_output=True,
        text=True,
        timeout=120,
    )
    lines = r.stdout.strip().splitlines()
    assert len(lines) == 4
    for line in lines:
        assert "tip in R = [ 0.2429  0.1778" in line
