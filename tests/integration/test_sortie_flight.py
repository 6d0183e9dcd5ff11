"""Sortie files flown: `simulate` in MuJoCo, a `campaign` of one, `fly` against `aeroroof sitl`.

A two-shingle sortie (the first two shingles of the bundled gable house's first sortie, 8 nails
on its south plane) in the lab world. Judged by the safety invariants (no strike, no crash, no
air shot, landed disarmed) and by the nails per shingle against the sortie file itself.
"""

from __future__ import annotations

import csv
import json
import math
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

import aeroroof
from aeroroof.cli import main
from support.sorties import across_planes, plan_builtin, spanning_sortie, trimmed

SEED = 771_203  # a seed no tuning looked at
FLY_SPEEDUP = 10.0
FLY_TIMEOUT_S = 240.0


@pytest.fixture(scope="module")
def two_shingles(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("sortie")
    plan_builtin("gable-house", d / "roof")
    return trimmed(d / "roof" / "sortie_001.yaml", d / "two.yaml", 2)


def _expected(path: Path) -> dict[int, int]:
    """Shingle number to its nail count, from the sortie file."""
    raw = yaml.safe_load(path.read_text())
    return {s["number"]: len(s["nails"]) for s in raw["shingles"]}


def _nails_csv(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


@pytest.mark.slow
def test_simulate_flies_a_two_shingle_sortie_safely(two_shingles, tmp_path, capsys):
    out = tmp_path / "run"
    code = main(
        ["simulate", str(two_shingles), "--world", "lab", "--seed", str(SEED), "-o", str(out)]
    )
    printed = capsys.readouterr().out
    assert code == 0
    assert "nails per shingle" in printed
    summary = json.loads((out / "summary.json").read_text())
    assert summary["strikes"] == 0 and summary["crash"] is None
    assert summary["air_shots"] == 0 and summary["landed_safe"]
    assert summary["min_prop_clearance_m"] > 0.05
    expected = _expected(two_shingles)
    rows = {r["shingle"]: r for r in summary["shingles"]}
    assert {k: r["planned"] for k, r in rows.items()} == expected
    # every nail tried; a lab press may be skipped (the drawn deck pose error grows with the
    # distance from the corner on a 16 m plane), a placed nail is on its own shingle
    assert summary["nails_attempted"] == sum(expected.values())
    assert sum(r["placed"] for r in rows.values()) == summary["nails_deployed"]
    assert sum(r["in_band"] for r in rows.values()) == summary["nails_in_band"]
    nails = _nails_csv(out / "nails.csv")
    assert list(nails[0])[-2:] == ["shingle", "plane"]
    per = {}
    for n in nails:
        per[int(n["shingle"])] = per.get(int(n["shingle"]), 0) + 1
        assert n["plane"] == "south"
    assert per == expected


@pytest.mark.slow
def test_simulate_flies_over_the_ridge_to_the_other_plane(tmp_path, capsys):
    """Two shingles on either side of the gable's ridge: nail, climb over, turn, nail."""
    roof = plan_builtin("gable-house", tmp_path / "roof")
    path = across_planes(spanning_sortie(roof), tmp_path / "ridge.yaml")
    raw = yaml.safe_load(path.read_text())
    assert [s["plane"] for s in raw["shingles"]] == ["south", "north"]
    out = tmp_path / "run"
    code = main(["simulate", str(path), "--world", "lab", "--seed", str(SEED + 2), "-o", str(out)])
    capsys.readouterr()
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["strikes"] == 0 and summary["crash"] is None
    assert summary["air_shots"] == 0 and summary["landed_safe"]
    assert summary["nails_attempted"] == raw["estimate"]["nails"]
    rows = {r["plane"]: r for r in summary["shingles"]}
    assert set(rows) == {"south", "north"}
    assert sum(r["placed"] for r in rows.values()) == summary["nails_deployed"]
    nails = _nails_csv(out / "nails.csv")
    assert [n["plane"] for n in nails] == [s["plane"] for s in raw["shingles"] for _ in s["nails"]]
    # the vehicle turned to face the north plane (yaw 180 deg) for its nails
    tel = pd.read_parquet(out / "telemetry.parquet")
    north = tel[tel["nail"] > len(raw["shingles"][0]["nails"])]
    north = north[north["state"].isin(["contact", "fired"])]
    assert len(north) > 0
    assert (abs(abs(north["yaw"]) - math.pi) < math.radians(5)).all()


@pytest.mark.slow
def test_campaign_flies_a_sortie_mission(two_shingles, tmp_path):
    raw = yaml.safe_load(two_shingles.read_text())
    camp = tmp_path / "c.yaml"
    camp.write_text(
        yaml.safe_dump(
            {
                "name": "sortie-one",
                "description": "one flight of a two-shingle sortie",
                "mission": str(two_shingles),
                "matrix": {"slope_deg": [raw["planes"][0]["slope_deg"]], "gains": ["set2"]},
                "seeds": [SEED + 1],
            }
        )
    )
    out = tmp_path / "camp"
    assert main(["campaign", str(camp), "-o", str(out), "--workers", "1"]) == 0
    text = (out / "reliability.md").read_text()
    assert "unsafe_fires=0" in text and "strikes=0" in text and "crashed=0" in text
    nails = pd.read_parquet(out / "results" / "nails.parquet")
    assert list(nails["shingle"]) == [s["number"] for s in raw["shingles"] for _ in s["nails"]]
    assert set(nails["plane"]) == {"south"}


def test_campaign_slope_axis_must_be_the_sortie_plane(two_shingles, tmp_path, capsys):
    camp = tmp_path / "c.yaml"
    camp.write_text(
        yaml.safe_dump({"name": "x", "mission": str(two_shingles), "matrix": {"slope_deg": [30]}})
    )
    assert main(["campaign", str(camp), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "matrix.slope_deg" in err and "26.5651" in err


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.slow
def test_fly_a_sortie_against_the_kinematic_sitl(two_shingles, tmp_path):
    """`aeroroof fly SORTIE` over real UDP to `aeroroof sitl SORTIE --vehicle kinematic`."""
    port = _free_udp_port()
    # this test's aeroroof first on the path (the commands run in a temporary folder)
    src = str(Path(aeroroof.__file__).resolve().parents[1])
    path = os.pathsep.join(p for p in (src, os.environ.get("PYTHONPATH", "")) if p)
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": path}
    cli = "import sys; from aeroroof.cli import main; sys.exit(main(sys.argv[1:]))"
    sitl = subprocess.Popen(
        [sys.executable, "-c", cli, "sitl", str(two_shingles), "--vehicle", "kinematic",
         "--mavlink", f"udpin:127.0.0.1:{port}", "--speedup", str(FLY_SPEEDUP),
         "--duration", "600"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=tmp_path, env=env,
    )  # fmt: skip
    try:
        time.sleep(0.5)
        fly = subprocess.run(
            [sys.executable, "-c", cli, "fly", str(two_shingles), "--connect",
             f"udpout:127.0.0.1:{port}", "-o", "fly"],
            capture_output=True, text=True, cwd=tmp_path, env=env, timeout=FLY_TIMEOUT_S,
        )  # fmt: skip
    finally:
        sitl.terminate()
        sitl_out, _ = sitl.communicate(timeout=30)
    assert fly.returncode == 0, fly.stderr + sitl_out
    n = sum(_expected(two_shingles).values())
    assert f"{n}/{n} nails, final state done" in fly.stdout
    summary = json.loads((tmp_path / "fly" / "summary.json").read_text())
    # the kinematic stand-in puts the tip on each target: every nail in its own shingle's band
    assert {r["shingle"]: r["in_band"] for r in summary["shingles"]} == _expected(two_shingles)
    nails = _nails_csv(tmp_path / "fly" / "nails.csv")
    assert [int(n["shingle"]) for n in nails] == [
        k for k, c in _expected(two_shingles).items() for _ in range(c)
    ]
