"""`aeroroof analyze`: a real-flight log (+ mocap, + measured nails) into a run directory."""

from __future__ import annotations

import argparse
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
from rich.console import Console

from aeroroof.analysis.analyze import add_analyze_parser, analyze_flight
from aeroroof.analysis.rundir import read_run_dir
from aeroroof.config.loader import ConfigError, load_mission
from aeroroof.guidance.plan import plan_mission
from aeroroof.report import add_report_parser
from support.lagged_flight import write_lagged_flight

OFFSET_S = 40.0  # the autopilot booted 40 s before the Motive take started
RATE_HZ = 20.0


@pytest.fixture(scope="module")
def flight(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The planned 30 deg mission 'flown' with a 0.2 s lag, logged by PX4 and by Motive."""
    d = tmp_path_factory.mktemp("flight")
    mission = load_mission(None, 30.0)
    plan = plan_mission(mission)
    log, mocap = write_lagged_flight(d, plan, 100.0, RATE_HZ, OFFSET_S)
    p = mission.shingle.nail_points_R()
    measured = d / "measured.csv"
    measured.write_text(
        "nail,x_a,y_a\n"
        f"1,{p[0][0] - 0.010:.4f},{p[0][1] + 0.005:.4f}\n"
        f"2,{p[1][0] + 0.002:.4f},{p[1][1]:.4f}\n"
        "3,,\n"
        f"4,{p[3][0] - 0.030:.4f},{p[3][1] - 0.004:.4f}\n"
    )
    return {"log": log, "mocap": mocap, "nails": measured, "dir": d}


def test_analyze_writes_a_run_directory_with_errors(
    flight: dict[str, Path], tmp_path: Path
) -> None:
    mission = load_mission(None, 30.0)
    out = tmp_path / "out"
    summary = analyze_flight(flight["log"], out, flight["mocap"], flight["nails"], mission,
                             mocap_body="octo")  # fmt: skip
    for f in ("telemetry.parquet", "events.jsonl", "nails.csv", "summary.json", "mission.yaml",
              "plan.json", "tracking.png", "nails.png", "path3d.png", "report.html"):  # fmt: skip
        assert (out / f).is_file(), f
    assert summary["nails_attempted"] == 4 and summary["nails_deployed"] == 3
    assert summary["final_state"] == "AUTO_LAND"
    assert summary["mocap_time_offset_s"] == pytest.approx(OFFSET_S, abs=0.01)
    run = read_run_dir(out)
    e = {n.nail: n for n in run.nails}
    assert e[1].e_v == pytest.approx(0.010, abs=1e-9) and e[1].e_h == pytest.approx(
        -0.005, abs=1e-9
    )
    assert e[2].e_v == pytest.approx(-0.002, abs=1e-9)
    assert not e[3].fired
    assert e[4].above_shingle_line is False  # 3 cm low is below the shingle line
    assert summary["e_v_mean"] == pytest.approx((0.010 - 0.002 + 0.030) / 3, abs=1e-9)
    # the mocap path, shifted onto the log clock, lies on the estimate (both lag 0.2 s)
    tel = run.telemetry
    d = np.hypot(tel["x"] - tel["est_x"], tel["z"] - tel["est_z"])
    assert np.nanmax(d) < 0.01
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == 3 and not re.search(r"https?://", html)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="aeroroof")
    sub = p.add_subparsers(dest="command")
    add_analyze_parser(sub)
    add_report_parser(sub)
    return p


def test_cli_handlers(flight: dict[str, Path], tmp_path: Path) -> None:
    console = Console(file=io.StringIO(), width=120)
    args = _parser().parse_args(["analyze", str(flight["log"]), "--slope", "30", "-o",
                                 str(tmp_path / "a")])  # fmt: skip
    assert args.func(args, console) == 0
    summary = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert summary["nails_attempted"] is None and summary["has_mocap"] is False
    assert (tmp_path / "a" / "tracking.png").is_file()
    assert not (tmp_path / "a" / "report.html").exists()  # no nails measured, no report
    args = _parser().parse_args(["analyze", str(flight["log"]), "--nails", str(flight["nails"]),
                                 "--slope", "30", "-o", str(tmp_path / "b")])  # fmt: skip
    assert args.func(args, console) == 0
    args = _parser().parse_args(["report", str(tmp_path / "b"), "-o", str(tmp_path / "r.html")])
    assert args.func(args, console) == 0 and (tmp_path / "r.html").is_file()


@pytest.mark.parametrize(
    ("extra", "content", "match"),
    [
        (["--nails", "{bad}"], "nail,x,y\n1,0,0\n", "lacks x_a, y_a"),
        (["--nails", "{bad}"], "nail,x_a,y_a\n1,0.2,\n", "give both x_a and y_a"),
        (["--nails", "{bad}"], "nail,x_a,y_a\n9,0.2,0.3\n", "nail 9 is not in the mission"),
        (["--mocap", "{bad}"], "Frame,Time\n", "not a Motive CSV export"),
        (["--mocap", "{mocap}", "--mocap-body", "drone"], "", "no rigid body named 'drone'"),
        (["--mission", "{bad}"], "roof: [", "malformed YAML"),
    ],
)
def test_bad_input_is_a_config_error(
    flight: dict[str, Path], tmp_path: Path, extra: list[str], content: str, match: str
) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text(content)
    argv = ["analyze", str(flight["log"]), "-o", str(tmp_path / "o")]
    argv += [a.format(bad=bad, mocap=flight["mocap"]) for a in extra]
    args = _parser().parse_args(argv)
    with pytest.raises(ConfigError, match=match):
        args.func(args, Console(file=io.StringIO()))


def test_cut_log_is_refused_then_read_leniently(flight: dict[str, Path], tmp_path: Path) -> None:
    cut = tmp_path / "cut.ulg"
    data = flight["log"].read_bytes()
    cut.write_bytes(data[: int(len(data) * 0.7)])
    args = _parser().parse_args(["analyze", str(cut), "-o", str(tmp_path / "o")])
    console = Console(file=io.StringIO())
    with pytest.raises(ConfigError, match=r"cut\.ulg: corrupt ULog: file cut in the middle"):
        args.func(args, console)
    args = _parser().parse_args(["analyze", str(cut), "--lenient", "-o", str(tmp_path / "o")])
    assert args.func(args, console) == 0
    notes = json.loads((tmp_path / "o" / "summary.json").read_text())["notes"]
    assert any("cut" in n for n in notes)
