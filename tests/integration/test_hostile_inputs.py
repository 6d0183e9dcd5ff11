"""Hostile input to every command: exit code 2, one message naming the input and its value,
no traceback, and nothing that looks like a finished output.

The CLI runs in process (``aeroroof.cli.main``); every case fails before any long work (no
flight is flown), so the module runs in seconds.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from aeroroof.cli import main
from aeroroof.config.yamlsafe import MAX_YAML_BYTES

ALIAS_BOMB = (
    'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n'
    + "".join(
        f"{c}: &{c} [{','.join([f'*{p}'] * 9)}]\n"
        for p, c in zip("abcdefgh", "bcdefghi", strict=True)
    )
    + "vehicle:\n  mass_kg: *i\n"
)
"""Billion laughs: 9^9 strings once expanded, a few hundred bytes in the file."""
OTHER_CAMPAIGN = "name: other\nrepetitions: 1\n"
SMALL_CAMPAIGN = "name: hostile\nrepetitions: 1\n"


@dataclass(frozen=True)
class Case:
    """One hostile command line; ``{d}`` in ``argv`` is the test's folder."""

    argv: tuple[str, ...]
    expect: tuple[str, ...]
    files: dict[str, str | bytes] = field(default_factory=dict)
    out: str | None = "out"
    """The output that must not look finished (relative to the folder), or None."""


def c(
    argv: str, *expect: str, files: dict[str, str | bytes] | None = None, out: str | None = "out"
):
    return Case(tuple(argv.split()), expect, files or {}, out)


M = "m.yaml"
CASES: dict[str, Case] = {
    # ----------------------------------------------------------------- init
    "init-dir": c("init {d}", "is a directory", out=None),
    "init-exists": c("init {d}/m.yaml", "already exists", files={M: "x: 1\n"}, out=None),
    "init-no-folder": c("init {d}/no/such/m.yaml", "does not exist", out=None),
    # ----------------------------------------------------------------- plan: options
    "plan-slope-90": c("plan --slope 90 -o {d}/out", "--slope", "90", "less than 90"),
    "plan-slope-nan": c("plan --slope nan -o {d}/out", "--slope", "nan", "finite"),
    "plan-slope-inf": c("plan --slope inf -o {d}/out", "--slope", "inf", "finite"),
    "plan-slope-neg": c("plan --slope -5 -o {d}/out", "--slope", "-5", "greater than or equal"),
    "plan-rate-nan": c("plan --rate-hz nan -o {d}/out", "--rate-hz", "nan", "finite"),
    "plan-rate-low": c("plan --rate-hz 50 -o {d}/out", "--rate-hz", "50", "at least 100"),
    "plan-rate-neg": c("plan --rate-hz -1 -o {d}/out", "--rate-hz", "-1", "positive"),
    "plan-rate-word": c("plan --rate-hz fast -o {d}/out", "--rate-hz", "fast", "number"),
    # ----------------------------------------------------------------- plan: output paths
    "plan-out-is-file": c("plan -o {d}/out", "-o", "not a directory", files={"out": "x"}, out=None),
    "plan-out-not-empty": c(
        "plan -o {d}/o2", "not empty", "--overwrite", files={"o2/old.txt": "x"}, out=None
    ),
    "plan-out-under-file": c(
        "plan -o {d}/f/out", "is a file, not a folder", files={"f": "x"}, out=None
    ),
    "plan-out-root": c("plan -o /", "-o /", "root", out=None),
    "plan-out-dot": c("plan -o {d}/o2/.", "not empty", files={"o2/x": "x"}, out=None),
    # ----------------------------------------------------------------- mission files
    "mission-empty": c(
        "plan {d}/m.yaml -o {d}/out", "m.yaml", "empty mission file", "omit", files={M: ""}
    ),
    "mission-comment-only": c(
        "plan {d}/m.yaml -o {d}/out", "empty mission file", files={M: "# nothing\n"}
    ),
    "mission-missing": c("plan {d}/nope.yaml -o {d}/out", "nope.yaml", "not found"),
    "mission-is-dir": c("plan {d} -o {d}/out", "is a directory, not a mission file"),
    "mission-malformed": c(
        "plan {d}/m.yaml -o {d}/out", "malformed YAML", "line", files={M: "roof: [1,\n"}
    ),
    "mission-list": c("plan {d}/m.yaml -o {d}/out", "mapping", files={M: "- 1\n- 2\n"}),
    "mission-unknown-field": c(
        "plan {d}/m.yaml -o {d}/out",
        "roof.slop_deg",
        "unknown field",
        files={M: "roof:\n  slop_deg: 3\n"},
    ),
    "mission-alias-bomb": c("plan {d}/m.yaml -o {d}/out", "alias", "100000", files={M: ALIAS_BOMB}),
    "mission-recursive-alias": c("plan {d}/m.yaml -o {d}/out", "alias", files={M: "a: &a [*a]\n"}),
    "mission-too-big": c(
        "plan {d}/m.yaml -o {d}/out", "bytes", "1 MiB", files={M: "#" * (MAX_YAML_BYTES + 10)}
    ),
    "mission-deep": c("plan {d}/m.yaml -o {d}/out", "m.yaml", files={M: "[" * 50000}),
    "mission-not-utf8": c(
        "plan {d}/m.yaml -o {d}/out", "cannot read", files={M: b"\xff\xfe\x00roof"}
    ),
    "mission-long-value": c(
        "plan {d}/m.yaml -o {d}/out",
        "roof.slope_deg",
        "chars",
        files={M: "roof:\n  slope_deg: " + "x" * 5000 + "\n"},
    ),
    "corner-nan": c(
        "plan {d}/m.yaml -o {d}/out",
        "roof.corner_G_m",
        "nan",
        "finite",
        files={M: "roof:\n  corner_G_m: [.nan, 0, -0.8]\n"},
    ),
    "corner-inf": c(
        "plan {d}/m.yaml -o {d}/out",
        "roof.corner_G_m",
        "inf",
        "finite",
        files={M: "roof:\n  corner_G_m: [2, .inf, -0.8]\n"},
    ),
    "corner-far": c(
        "plan {d}/m.yaml -o {d}/out",
        "roof deck corner",
        "take-off point",
        "50 m",
        files={M: "roof:\n  corner_G_m: [100000, 0, -0.8]\n"},
    ),
    "hold-nan": c(
        "plan {d}/m.yaml -o {d}/out",
        "guidance.hold_waypoint_G_m",
        "finite",
        files={M: "guidance:\n  hold_waypoint_G_m: [0, 0, .nan]\n"},
    ),
    "hold-far": c(
        "plan {d}/m.yaml -o {d}/out",
        "guidance.hold_waypoint_G_m",
        "30 m",
        files={M: "guidance:\n  hold_waypoint_G_m: [0, 0, -5000]\n"},
    ),
    "spring-inf": c(
        "plan {d}/m.yaml -o {d}/out",
        "tool.spring_k_N_m",
        "inf",
        files={M: "tool:\n  spring_k_N_m: .inf\n"},
    ),
    "spring-stiff": c(
        "plan {d}/m.yaml -o {d}/out",
        "tool.spring_k_N_m",
        "1e+09",
        "non-physical",
        files={M: "tool:\n  spring_k_N_m: 1.0e9\n"},
    ),
    "file-slope-nan": c(
        "plan {d}/m.yaml -o {d}/out",
        "roof.slope_deg",
        "nan",
        files={M: "roof:\n  slope_deg: .nan\n"},
    ),
    "file-slope-steep": c(
        "plan {d}/m.yaml -o {d}/out",
        "roof.slope_deg 70",
        "propellers",
        files={M: "roof:\n  slope_deg: 70\n"},
    ),
    "mass-nan": c(
        "plan {d}/m.yaml -o {d}/out",
        "vehicle.mass_kg",
        "nan",
        files={M: "vehicle:\n  mass_kg: .nan\n"},
    ),
    "gains-inf": c(
        "plan {d}/m.yaml -o {d}/out",
        "sim.rates.physics_hz",
        "inf",
        files={M: "sim:\n  rates:\n    physics_hz: .inf\n"},
    ),
    # ----------------------------------------------------------------- simulate
    "sim-wind-nan": c("simulate --wind nan -o {d}/out", "--wind", "'nan'", "finite"),
    "sim-wind-huge": c("simulate --wind 1e9 -o {d}/out", "--wind", "1e+09", "at most", "ANGLE_MAX"),
    "sim-wind-inf-dir": c("simulate --wind 1,inf,0.5 -o {d}/out", "--wind", "1,inf,0.5", "finite"),
    "sim-wind-word": c("simulate --wind hurricane -o {d}/out", "--wind", "hurricane", "calm"),
    "sim-wind-neg": c("simulate --wind -3 -o {d}/out", "--wind", "-3"),
    "sim-wind-gusty": c("simulate --wind 10,0,5 -o {d}/out", "--wind", "peak wind", "at most"),
    "sim-seed-neg": c("simulate --seed -1 -o {d}/out", "--seed", "-1", ">= 0"),
    "sim-seed-word": c("simulate --seed abc -o {d}/out", "--seed", "abc", "whole number"),
    "sim-slope-89.9": c("simulate --slope 89.9 -o {d}/out", "--slope 89.9", "propellers"),
    "sim-slope-90": c("simulate --slope 90 -o {d}/out", "--slope", "90"),
    "sim-gains": c("simulate --gains turbo -o {d}/out", "--gains", "turbo"),
    "sim-out-is-file": c("simulate -o {d}/out", "not a directory", files={"out": "x"}, out=None),
    "sim-out-unwritable": c(
        "simulate -o {d}/f/out", "-o", "not a folder", files={"f": "x"}, out=None
    ),
    "sim-file-wind": c(
        "simulate {d}/m.yaml -o {d}/out",
        "sim.wind",
        "at most",
        files={M: "sim:\n  wind:\n    mean_G_m_s: [0, 1.0e9, 0]\n"},
    ),
    "sim-spring-inf": c(
        "simulate {d}/m.yaml -o {d}/out",
        "tool.spring_k_N_m",
        "inf",
        files={M: "tool:\n  spring_k_N_m: .inf\n"},
    ),
    "sim-empty-mission": c("simulate {d}/m.yaml -o {d}/out", "empty mission file", files={M: ""}),
    # ----------------------------------------------------------------- worlds
    "sim-world": c("simulate --world mars -o {d}/out", "--world", "'mars'", "ideal, lab, outdoor"),
    "sim-world-empty": c("simulate --world= -o {d}/out", "--world", "''", "ideal, lab, outdoor"),
    "sim-world-file": c(
        "simulate {d}/m.yaml -o {d}/out",
        "sim.world",
        "'moon'",
        "ideal, lab, outdoor",
        files={M: "sim:\n  world: moon\n"},
    ),
    "sim-world-conflict": c(
        "simulate {d}/m.yaml --world lab -o {d}/out",
        "sim.world",
        "'outdoor'",
        "--world outdoor",
        files={M: "sim:\n  world: outdoor\n"},
    ),
    "sim-world-sources": c(
        "simulate {d}/m.yaml -o {d}/out",
        "sim.world_sources",
        "gremlins",
        files={M: "sim:\n  world_sources: [gremlins]\n"},
    ),
    "demo-world": c("demo --world Lab -o {d}/out", "--world", "'Lab'", "ideal, lab, outdoor"),
    "sitl-world": c(
        "sitl --mavlink udpin:127.0.0.1:0 --world indoor", "--world", "indoor", "lab", out=None
    ),
    "physics-world": c("physics-server --world 7", "--world", "'7'", "outdoor", out=None),
    "camp-world": c(
        "campaign {d}/c.yaml -o {d}/out",
        "matrix.world",
        "mars",
        files={"c.yaml": "name: w\nmatrix:\n  world: [lab, mars]\n"},
    ),
    "budget-world": c("budget --world mars -o {d}/out", "--world", "'mars'", "ideal, lab"),
    "budget-ideal": c("budget --world ideal -o {d}/out", "ideal", "no error source"),
    "budget-one-seed": c("budget --seed-list 3 -o {d}/out", "at least 2 seeds"),
    "budget-seeds-zero": c("budget --seeds 0 -o {d}/out", "--seeds", "1..1000"),
    "budget-seeds-both": c("budget --seeds 3 --seed-list 1 2 -o {d}/out", "not allowed with"),
    "budget-resolved": c(
        "budget {d}/m.yaml -o {d}/out",
        "sim.world_sources",
        "resolved",
        files={M: "sim:\n  world: lab\n  world_sources: [wind]\n"},
    ),
    "budget-owned-field": c(
        "budget {d}/m.yaml -o {d}/out",
        "sim.wind.mean_G_m_s (source wind)",
        "leave these fields",
        files={M: "sim:\n  wind:\n    mean_G_m_s: [1.0, 0.0, 0.0]\n"},
    ),
    "budget-slope": c("budget --slope 95 -o {d}/out", "--slope", "95"),
    "budget-out-not-empty": c("budget -o {d}/o2", "not empty", files={"o2/x": "x"}, out=None),
    # ----------------------------------------------------------------- demo
    "demo-seed-neg": c("demo --seed -1 -o {d}/out", "--seed", "-1"),
    "demo-slope-nan": c("demo --slope nan -o {d}/out", "--slope", "nan"),
    "demo-slope-steep": c("demo --slope 80 -o {d}/out", "--slope 80", "propellers"),
    "demo-out-not-empty": c("demo -o {d}/o2", "not empty", files={"o2/x": "x"}, out=None),
    # ----------------------------------------------------------------- campaign
    "camp-wind-garbage": c(
        "campaign {d}/c.yaml -o {d}/out",
        "matrix.wind",
        "garbage",
        files={"c.yaml": "name: x\nmatrix:\n  wind: [garbage]\n"},
    ),
    "camp-wind-huge": c(
        "campaign {d}/c.yaml -o {d}/out",
        "matrix.wind",
        "at most",
        files={"c.yaml": "name: x\nmatrix:\n  wind: ['1e6']\n"},
    ),
    "camp-slope-nan": c(
        "campaign {d}/c.yaml -o {d}/out",
        "matrix.slope_deg",
        "finite",
        files={"c.yaml": "name: x\nmatrix:\n  slope_deg: [.nan]\n"},
    ),
    "camp-slope-steep": c(
        "campaign {d}/c.yaml -o {d}/out",
        "condition 'lab slope 80",
        "propellers",
        files={"c.yaml": "name: x\nmatrix:\n  slope_deg: [30, 80]\n"},
    ),
    "camp-alias-bomb": c("campaign {d}/c.yaml -o {d}/out", "alias", files={"c.yaml": ALIAS_BOMB}),
    "camp-empty": c("campaign {d}/c.yaml -o {d}/out", "empty campaign file", files={"c.yaml": ""}),
    "camp-too-big": c(
        "campaign {d}/c.yaml -o {d}/out", "1 MiB", files={"c.yaml": "#" * (MAX_YAML_BYTES + 1)}
    ),
    "camp-missing": c("campaign {d}/nope.yaml -o {d}/out", "nope.yaml", "not found"),
    "camp-both": c(
        "campaign {d}/c.yaml --builtin smoke -o {d}/out",
        "exactly one",
        files={"c.yaml": SMALL_CAMPAIGN},
    ),
    "camp-builtin": c("campaign --builtin nope -o {d}/out", "--builtin", "nope"),
    "camp-workers": c("campaign --builtin smoke --workers -1 -o {d}/out", "--workers", "-1"),
    "camp-world-option": c(
        "campaign --builtin smoke --world moon -o {d}/out", "--world", "moon", "lab"
    ),
    "camp-hash": c(
        "campaign {d}/c.yaml -o {d}/o2",
        "campaign hash",
        "this campaign's hash",
        files={"c.yaml": SMALL_CAMPAIGN, "o2/campaign.yaml": OTHER_CAMPAIGN},
        out=None,
    ),
    "camp-not-campaign": c(
        "campaign {d}/c.yaml -o {d}/o2",
        "holds no campaign.yaml",
        files={"c.yaml": SMALL_CAMPAIGN, "o2/summary.json": "{}"},
        out=None,
    ),
    "camp-out-file": c(
        "campaign {d}/c.yaml -o {d}/out",
        "not a directory",
        files={"c.yaml": SMALL_CAMPAIGN, "out": "x"},
        out=None,
    ),
    "camp-mission-bad": c(
        "campaign {d}/c.yaml -o {d}/out",
        "roof.corner_G_m",
        files={"c.yaml": "name: x\nmission: m.yaml\n", M: "roof:\n  corner_G_m: [.inf, 0, 0]\n"},
    ),
    "camp-seed-neg": c(
        "campaign {d}/c.yaml -o {d}/out",
        "seeds.0",
        "-1",
        files={"c.yaml": "name: x\nseeds: [-1]\n"},
    ),
    "sitl-gains-file-bomb": c(
        "sitl --mavlink udpin:127.0.0.1:0 --gains {d}/g.yaml",
        "g.yaml",
        "alias",
        files={"g.yaml": ALIAS_BOMB},
        out=None,
    ),
    # ----------------------------------------------------------------- analyze
    "analyze-missing-log": c("analyze {d}/nope.bin -o {d}/out", "nope.bin"),
    "analyze-suffix": c("analyze {d}/log.txt -o {d}/out", "log.txt", files={"log.txt": "hello"}),
    "analyze-out-file": c(
        "analyze {d}/log.bin -o {d}/out",
        "not a directory",
        files={"log.bin": b"\x00", "out": "x"},
        out=None,
    ),
    "analyze-out-not-empty": c(
        "analyze {d}/log.bin -o {d}/o2",
        "not empty",
        "--overwrite",
        files={"log.bin": b"\x00", "o2/nails.csv": "x"},
        out=None,
    ),
    "analyze-offset-nan": c(
        "analyze {d}/log.bin --mocap-offset nan -o {d}/out", "--mocap-offset", "nan"
    ),
    "analyze-slope-nan": c("analyze {d}/log.bin --slope nan -o {d}/out", "--slope", "nan"),
    "analyze-mission-empty": c(
        "analyze {d}/log.bin --mission {d}/m.yaml -o {d}/out",
        "empty mission file",
        files={"log.bin": b"\x00", M: ""},
    ),
    # ----------------------------------------------------------------- report
    "report-o-dir": c(
        "report {d}/run -o {d}", "-o", "is a directory", files={"run/summary.json": "{}"}, out=None
    ),
    "report-missing": c("report {d}/nope", "nope", "not a directory", out=None),
    "report-not-run": c(
        "report {d}/run", "run", files={"run/hello.txt": "x"}, out="run/report.html"
    ),
    "report-bad-budget": c(
        "report {d}/b",
        "budget.json",
        "not a budget.json written by aeroroof budget",
        files={"b/budget.json": '{"world": "lab", "rows": ['},
        out="b/report.html",
    ),
    "report-budget-missing-key": c(
        "report {d}/b",
        "not a budget.json",
        "KeyError",
        files={"b/budget.json": '{"world": "lab"}'},
        out="b/report.html",
    ),
    "report-o-no-folder": c(
        "report {d}/run -o {d}/no/such/r.html",
        "does not exist",
        files={"run/summary.json": "{}"},
        out=None,
    ),
    # ----------------------------------------------------------------- sitl
    "sitl-speedup-nan": c(
        "sitl --mavlink udpin:127.0.0.1:0 --speedup nan", "--speedup", "nan", out=None
    ),
    "sitl-speedup-zero": c(
        "sitl --mavlink udpin:127.0.0.1:0 --speedup 0", "--speedup", "positive", out=None
    ),
    "sitl-speedup-inf": c(
        "sitl --mavlink udpin:127.0.0.1:0 --speedup inf", "--speedup", "inf", out=None
    ),
    "sitl-seed-neg": c("sitl --mavlink udpin:127.0.0.1:0 --seed -1", "--seed", "-1", out=None),
    "sitl-param-nan": c(
        "sitl --mavlink udpin:127.0.0.1:0 --vehicle kinematic --param X=nan",
        "--param",
        "X=nan",
        out=None,
    ),
    "sitl-url": c("sitl --mavlink gopher://x", "gopher://x", out=None),
    "sitl-duration-nan": c(
        "sitl --mavlink udpin:127.0.0.1:0 --duration nan", "--duration", "nan", out=None
    ),
    "sitl-slope-90": c("sitl --mavlink udpin:127.0.0.1:0 --slope 90", "--slope", "90", out=None),
    "sitl-record-not-empty": c(
        "sitl --mavlink udpin:127.0.0.1:0 --vehicle kinematic --record {d}/rec",
        "--record",
        "not empty",
        "--overwrite",
        files={"rec/old.txt": "x"},
        out=None,
    ),
    "sitl-record-is-file": c(
        "sitl --mavlink udpin:127.0.0.1:0 --vehicle kinematic --record {d}/rec",
        "--record",
        "not a directory",
        files={"rec": "x"},
        out=None,
    ),
    # ----------------------------------------------------------------- fly
    "fly-setpoint-nan": c(
        "fly --connect udpout:127.0.0.1:9 --setpoint-hz nan -o {d}/out", "--setpoint-hz", "nan"
    ),
    "fly-url": c("fly --connect nowhere -o {d}/out", "nowhere"),
    "fly-out-file": c(
        "fly --connect udpout:127.0.0.1:9 -o {d}/out",
        "not a directory",
        files={"out": "x"},
        out=None,
    ),
    "fly-max-time-nan": c(
        "fly --connect udpout:127.0.0.1:9 --max-time nan -o {d}/out", "--max-time", "nan"
    ),
    "fly-link-timeout": c(
        "fly --connect udpout:127.0.0.1:9 --link-timeout -1 -o {d}/out", "--link-timeout", "-1"
    ),
    "fly-empty-mission": c(
        "fly {d}/m.yaml --connect udpout:127.0.0.1:9 -o {d}/out",
        "empty mission file",
        files={M: ""},
    ),
    # ----------------------------------------------------------------- physics-server
    "phys-bind": c("physics-server --bind nonsense", "--bind", "nonsense", out=None),
    "phys-port": c("physics-server --bind 127.0.0.1:99999", "--bind", "99999", out=None),
    "phys-alt-nan": c("physics-server --start-altitude nan", "--start-altitude", "nan", out=None),
    "phys-duration": c("physics-server --duration -1", "--duration", "-1", out=None),
    "phys-empty-mission": c(
        "physics-server {d}/m.yaml", "empty mission file", files={M: ""}, out=None
    ),
}


def _setup(tmp_path: Path, case: Case) -> list[str]:
    for name, content in case.files.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
    return [a.replace("{d}", str(tmp_path)) for a in case.argv]


def run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """Exit code and stderr of ``aeroroof ARGV`` run in process."""
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = exc.code if isinstance(exc.code, int) else 2
    return code, capsys.readouterr().err


def _looks_finished(path: Path) -> bool:
    if path.is_file():
        return path.suffix == ".html"
    summary = path / "summary.json"
    if not summary.is_file():
        return False
    try:
        return json.loads(summary.read_text()).get("status") == "complete"
    except ValueError:
        return False


@pytest.mark.parametrize("name", list(CASES))
def test_hostile_input(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    case = CASES[name]
    argv = _setup(tmp_path, case)
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    t0 = time.monotonic()
    code, err = run_cli(argv, capsys)
    elapsed = time.monotonic() - t0
    assert code == 2, err
    assert "Traceback" not in err
    for text in case.expect:
        assert text in err, f"{text!r} not in {err!r}"
    assert len(err) < 2000, "one short message"
    assert elapsed < 10.0, "answered before any long work"
    if case.out is not None:
        out = tmp_path / case.out
        assert not out.exists() or not _looks_finished(out), f"{out} looks finished"
    # Nothing the user had is changed, and no temporary sibling is left behind.
    for p, content in before.items():
        assert p.read_bytes() == content, f"{p} was changed"
    left = [p.name for p in tmp_path.iterdir() if ".partial" in p.name]
    assert not left, left


def test_alias_bomb_answered_fast(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / M).write_text(ALIAS_BOMB)
    t0 = time.monotonic()
    code, err = run_cli(["plan", str(tmp_path / M), "-o", str(tmp_path / "out")], capsys)
    assert code == 2 and time.monotonic() - t0 < 1.0 and len(err) < 500


def test_campaign_that_fails_validation_writes_nothing(tmp_path, capsys) -> None:
    (tmp_path / "c.yaml").write_text("name: x\nmatrix:\n  wind: [garbage]\n")
    code, err = run_cli(["campaign", str(tmp_path / "c.yaml"), "-o", str(tmp_path / "o")], capsys)
    assert code == 2 and "--wind" not in err and not (tmp_path / "o").exists()


def test_failed_fly_keeps_tlog_apart(tmp_path, capsys) -> None:
    out = tmp_path / "fly"
    argv = ["fly", "--connect", "udpout:127.0.0.1:9", "--connect-timeout", "0.3", "-o", str(out)]
    code, err = run_cli(argv, capsys)
    assert code == 2 and "Traceback" not in err and "HEARTBEAT" in err
    failed = tmp_path / "fly.failed"
    assert not out.exists() and str(failed) in err and failed.is_dir()
    assert not (failed / "summary.json").exists()


def test_overwrite_replaces_whole(tmp_path, capsys) -> None:
    out = tmp_path / "p"
    out.mkdir()
    (out / "stale.png").write_text("old")
    code, _ = run_cli(["plan", "--no-plot", "--overwrite", "-o", str(out)], capsys)
    assert code == 0 and not (out / "stale.png").exists() and (out / "plan.json").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p"]


def test_bug_prints_traceback_and_how_to_report(monkeypatch, capsys) -> None:
    import aeroroof.cli as cli

    def boom(args, console):
        raise RuntimeError("boom")

    monkeypatch.setattr(cli, "_cmd_init", boom)
    code, err = run_cli(["init", "x.yaml"], capsys)
    assert code == 1 and "Traceback" in err and "report it" in err


@pytest.mark.parametrize("command", ["plan", "simulate", "sitl", "fly", "physics-server"])
def test_help_says_empty_file_is_an_error(command, capsys) -> None:
    try:
        main([command, "--help"])
    except SystemExit as exc:
        assert exc.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "an empty file is an error" in text


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class _FastClockVehicle:
    """A stand-in vehicle over real UDP whose clock runs ``rate`` x the wall clock exactly.

    It sends HEARTBEAT and LOCAL_POSITION_NED (what ``fly`` waits for on connecting) at 20 Hz
    of wall time with ``time_boot_ms = rate x`` the wall time since it started, so the clock
    rate the ground measures does not depend on how fast a loaded machine can run a simulator
    (a kinematic sitl at 40 x reached less than 21 x beside a parallel test run).
    """

    def __init__(self, port: int, rate: float) -> None:
        from pymavlink import mavutil

        self.rate, self._stop = rate, threading.Event()
        self._conn = mavutil.mavlink_connection(
            f"udpin:127.0.0.1:{port}", source_system=1, source_component=1
        )
        self._thread = threading.Thread(target=self._serve, daemon=True)

    def _serve(self) -> None:
        from pymavlink.dialects.v20 import ardupilotmega as mav

        t0 = time.monotonic()
        while not self._stop.is_set():
            self._conn.recv_match(blocking=False)  # learns the ground's address
            if self._conn.clients:  # udpin answers every address it has heard from
                boot_ms = int(self.rate * (time.monotonic() - t0) * 1000.0)
                m = self._conn.mav
                m.heartbeat_send(
                    mav.MAV_TYPE_OCTOROTOR, mav.MAV_AUTOPILOT_ARDUPILOTMEGA, 0, 4,
                    mav.MAV_STATE_STANDBY,
                )  # fmt: skip
                m.local_position_ned_send(boot_ms, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
            time.sleep(0.05)

    def __enter__(self) -> _FastClockVehicle:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(timeout=5)
        self._conn.close()


def test_fly_against_too_fast_a_vehicle_clock(tmp_path, capsys) -> None:
    """A vehicle at 40 x real time: the relay margin would pass its maximum (was a traceback)."""
    port = _free_udp_port()
    with _FastClockVehicle(port, 40.0):
        out = tmp_path / "fly"
        argv = ["fly", "--connect", f"udpout:127.0.0.1:{port}", "--connect-timeout", "20"]
        code, err = run_cli([*argv, "-o", str(out)], capsys)
    assert code == 2 and "Traceback" not in err, err
    assert "x real time" in err and "sitl --speedup" in err
    assert not out.exists() and (tmp_path / "fly.failed" / "link.tlog").is_file()


def test_real_process_has_no_traceback(tmp_path) -> None:
    """The installed entry point, as a user runs it: exit 2, one line, no traceback."""
    proc = subprocess.run(
        [sys.executable, "-m", "aeroroof.cli", "plan", "--slope", "90", "-o", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "--slope" in proc.stderr and not (tmp_path / "o").exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes anywhere")
def test_unwritable_output_is_refused_before_flying(tmp_path, capsys) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        code, err = run_cli(["simulate", "-o", str(locked / "run")], capsys)
    finally:
        locked.chmod(0o700)
    assert code == 2 and "cannot write there" in err and "Traceback" not in err


def test_analyze_overwrite_leaves_no_stale_files(tmp_path, capsys) -> None:
    """A second analysis replaces the first whole: no nails.csv/png or report.html of the old."""
    import numpy as np

    from aeroroof.config.loader import load_mission
    from aeroroof.guidance.plan import plan_mission
    from support.writers import write_ulog

    plan = plan_mission(load_mission())
    t = np.arange(0.0, plan.duration, 0.1)
    s = plan.sample(t)
    tel = {"t": t, "est_roll": 0 * t, "est_pitch": 0 * t, "est_yaw": s.yaw, "sp_yaw": s.yaw}
    for k, ax in enumerate("xyz"):
        tel[f"est_{ax}"], tel[f"est_v{ax}"] = s.p[:, k], s.v[:, k]
        tel[f"sp_{ax}"], tel[f"sp_v{ax}"], tel[f"sp_a{ax}"] = s.p[:, k], s.v[:, k], s.a[:, k]
    log = write_ulog(tmp_path / "f.ulg", tel, [(0.0, 14), (plan.duration - 5, 18)])
    p = load_mission().shingle.nail_points_R()
    nails = tmp_path / "m.csv"
    nails.write_text("nail,x_a,y_a\n" + "".join(f"{i},{x},{y}\n" for i, (x, y, _) in
                                                 enumerate(p, 1)))  # fmt: skip
    out = tmp_path / "a"
    assert run_cli(["analyze", str(log), "--nails", str(nails), "-o", str(out)], capsys)[0] == 0
    assert (out / "nails.csv").is_file() and (out / "report.html").is_file()
    code, err = run_cli(["analyze", str(log), "-o", str(out)], capsys)
    assert code == 2 and "--overwrite" in err and (out / "nails.csv").is_file()
    assert run_cli(["analyze", str(log), "-o", str(out), "--overwrite"], capsys)[0] == 0
    left = {f.name for f in out.iterdir()}
    assert not left & {"nails.csv", "nails.png", "report.html"}, left
    assert json.loads((out / "summary.json").read_text())["status"] == "complete"
