"""`aeroroof analyze` refuses logs that are not flights and mocap takes that do not match.

Each case is a faithful synthetic log (tests/support/writers.py) of something a real autopilot
writes when it has no position solution, or a motion-capture take that cannot be aligned:
the command must exit 2 with one message naming the file and the problem, print no
traceback and leave no output directory.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from aeroroof.analysis.rundir import read_run_dir
from aeroroof.cli import main
from support.writers import write_dataflash_bin, write_motive_csv, write_tlog, write_ulog

T0_S = 30.0  # boot to first sample (s)
DT_S = 0.05
SPAN_S = 30.0
EKF_ATT_VEL = 1 | 2 | 4  # EKF_ATTITUDE | EKF_VELOCITY_HORIZ | EKF_VELOCITY_VERT
EKF_POS_HORIZ_REL, EKF_CONST_POS_MODE = 8, 128


def _flight(**zero: bool) -> dict[str, np.ndarray]:
    """A 30 s figure flown at up to 4 m/s: est_* positions, velocities, attitude."""
    t = np.round(T0_S + np.arange(0.0, SPAN_S, DT_S), 3)
    s = t - T0_S
    w = 0.4
    tel = {"t": t, "est_x": 10 * np.sin(w * s), "est_y": 5 * np.sin(2 * w * s),
           "est_z": -2.0 - 0.02 * s, "est_vx": 10 * w * np.cos(w * s),
           "est_vy": 10 * w * np.cos(2 * w * s), "est_vz": np.full_like(s, -0.02),
           "est_roll": np.zeros_like(s), "est_pitch": np.zeros_like(s),
           "est_yaw": np.zeros_like(s)}  # fmt: skip
    for k, v in zero.items():
        if v:
            tel[k] = np.zeros_like(s)
    return tel


def _no_origin() -> dict[str, np.ndarray]:
    """EKF without an origin: PN = PE = 0 while VN, VE follow the motion (4 m/s)."""
    return _flight(est_x=True, est_y=True)


def _frozen_elsewhere() -> dict[str, np.ndarray]:
    tel = _flight()
    tel["est_x"], tel["est_y"] = np.full_like(tel["t"], 3.2), np.full_like(tel["t"], -1.0)
    return tel


def _mocap(d: Path, t_m: np.ndarray, p: np.ndarray) -> Path:
    ypr = np.zeros((len(t_m), 3))
    return write_motive_csv(d / "take.csv", t_m, p, ypr, body="octo", extra_body=None)


def _mocap_of_flight(d: Path, offset: float, t_lo: float, t_hi: float, rate: float = 100.0,
                     how: str = "same") -> Path:  # fmt: skip
    """A take of the flight from take time t_lo to t_hi, the log clock being t + offset."""
    tel = _flight()
    t_m = np.arange(t_lo, t_hi, 1.0 / rate)
    p = np.column_stack([np.interp(t_m + offset, tel["t"], tel[f"est_{a}"]) for a in "xyz"])
    if how == "swapped":  # the take in other axes: north and east exchanged
        p = p[:, [1, 0, 2]]
    elif how == "unrelated":  # another flight: a slow wander with nothing in common
        rng = np.random.default_rng(7)
        knots = rng.normal(0.0, 3.0, (8, 3))
        tk = np.linspace(t_m[0], t_m[-1], 8)
        p = np.column_stack([np.interp(t_m, tk, knots[:, k]) for k in range(3)])
    elif how == "still":
        p = np.zeros((len(t_m), 3))
    return _mocap(d, t_m, p)


def _ones(n: int) -> np.ndarray:
    return np.ones(n, bool)


Case = Callable[[Path], tuple[Path, list[str]]]
N = int(SPAN_S / DT_S)


def _ulg(valid: dict[str, np.ndarray] | None = None, tel=None) -> Case:
    return lambda d: (write_ulog(d / "px4.ulg", tel if tel is not None else _flight(),
                                 [(T0_S, 14)], valid), [])  # fmt: skip


def _bin(tel_fn: Callable[[], dict], **kw) -> Case:
    return lambda d: (write_dataflash_bin(d / "ap.bin", tel_fn(), [(T0_S, 4)], **kw), [])


def _tlog(tel_fn: Callable[[], dict], flags: int | None = None) -> Case:
    ekf = None if flags is None else np.full(N, flags)
    return lambda d: (write_tlog(d / "ap.tlog", tel_fn(), [(T0_S, 4)], ekf_flags=ekf), [])


def _with_mocap(extra: Callable[[Path], list[str]]) -> Case:
    def make(d: Path) -> tuple[Path, list[str]]:
        log = write_ulog(d / "px4.ulg", _flight(), [(T0_S, 14)])
        return log, extra(d)

    return make


def _take(offset: float, lo: float, hi: float, how: str = "same", rate: float = 100.0,
          given: float | None = None) -> Case:  # fmt: skip
    def extra(d: Path) -> list[str]:
        argv = ["--mocap", str(_mocap_of_flight(d, offset, lo, hi, rate, how))]
        return argv + (["--mocap-offset", str(given)] if given is not None else [])

    return _with_mocap(extra)


def _still_flight() -> dict[str, np.ndarray]:
    tel = _flight()
    for k in ("x", "y", "vx", "vy"):
        tel[f"est_{k}"] = np.zeros_like(tel["t"])
    tel["est_z"], tel["est_vz"] = np.full_like(tel["t"], -2.0), np.zeros_like(tel["t"])
    return tel


def _hover_with_take(d: Path) -> tuple[Path, list[str]]:
    log = write_ulog(d / "px4.ulg", _still_flight(), [(T0_S, 14)])
    take = _mocap(d, np.arange(0.0, 20.0, 0.01), np.tile([0.0, 0.0, -2.0], (2000, 1)))
    return log, ["--mocap", str(take)]


CASES: dict[str, tuple[Case, list[str], list[str]]] = {
    # name: (files, what the message must say, extra argv)
    "px4_xy_invalid": (_ulg({"xy_valid": ~_ones(N)}), ["px4.ulg", "xy_valid is 0", "est_x"], []),
    "px4_z_invalid": (_ulg({"z_valid": ~_ones(N)}), ["px4.ulg", "z_valid is 0", "est_z"], []),
    "px4_v_xy_invalid": (_ulg({"v_xy_valid": ~_ones(N)}), ["px4.ulg", "v_xy_valid"], []),
    "px4_v_z_invalid": (_ulg({"v_z_valid": ~_ones(N)}), ["px4.ulg", "v_z_valid"], []),
    "px4_xy_invalid_lenient": (_ulg({"xy_valid": ~_ones(N)}), ["xy_valid"], ["--lenient"]),
    "px4_frozen_xy": (
        _ulg(tel=_no_origin()),
        ["px4.ulg", "vehicle_local_position.x, y", "no horizontal position solution"],
        [],
    ),
    "ardupilot_no_origin": (
        _bin(_no_origin, origin=False),
        [
            "ap.bin",
            "XKF1.PN, PE",
            "stays at (0.000, 0.000)",
            "no ORGN",
            "integrates to 10.0 m away",
        ],
        [],
    ),
    "ardupilot_no_origin_lenient": (
        _bin(_no_origin, origin=False),
        ["ap.bin", "no ORGN"],
        ["--lenient"],
    ),
    "ardupilot_3_3_no_origin": (
        _bin(_no_origin, old=True),
        ["ap.bin", "EKF1.PN, PE", "no horizontal position"],
        [],
    ),
    "ardupilot_frozen_position": (
        _bin(_frozen_elsewhere),
        ["ap.bin", "stays at (3.200, -1.000)", "although the log has an ORGN"],
        [],
    ),
    "tlog_no_origin": (
        _tlog(_no_origin),
        ["ap.tlog", "LOCAL_POSITION_NED.x, y", "no GPS_GLOBAL_ORIGIN"],
        [],
    ),
    "tlog_ekf_no_horizontal_position": (
        _tlog(_flight, EKF_ATT_VEL),
        ["ap.tlog", "EKF_STATUS_REPORT.flags", "est_x"],
        [],
    ),
    "tlog_ekf_constant_position_mode": (
        _tlog(_flight, EKF_ATT_VEL | EKF_POS_HORIZ_REL | EKF_CONST_POS_MODE),
        ["ap.tlog", "EKF_STATUS_REPORT.flags"],
        [],
    ),
    "mocap_two_frames": (_take(T0_S, 5.0, 5.02), ["take.csv", "spans 0.01 s (2 samples)"], []),
    "mocap_short_take": (
        _take(T0_S, 5.0, 8.0),
        ["take.csv", "spans 2.99 s", "at least 5 s"],
        [],
    ),
    "mocap_unrelated": (
        _take(T0_S, 0.0, 30.0, "unrelated"),
        ["take.csv", "does not match the log", "correlation"],
        [],
    ),
    "mocap_other_axes": (
        _take(T0_S, 0.0, 30.0, "swapped"),
        ["take.csv", "does not match the log", "ratio"],
        [],
    ),
    "mocap_still_take_of_a_flight": (
        _take(T0_S, 0.0, 30.0, "still"),
        ["take.csv", "does not match"],
        [],
    ),
    "mocap_hover": (_hover_with_take, ["take.csv", "too little motion", "--mocap-offset"], []),
    "mocap_given_offset_two_samples": (
        _take(T0_S, 0.0, 30.0, given=T0_S + 29.9),
        ["take.csv", "(2 estimate samples)", "at least 5 s"],
        [],
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_hostile_log_is_refused(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    make, expect, extra = CASES[name]
    log, more = make(tmp_path)
    out = tmp_path / "out"
    rc = main(["analyze", str(log), *more, *extra, "-o", str(out)])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert err.startswith("aeroroof analyze: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for s in expect:
        assert s in err, (s, err)
    assert not out.exists()


def test_partly_invalid_log_is_analysed_with_a_note(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The first 5 s without a horizontal solution: kept out of the path, said in
    summary.json and on the console; report then reads the directory."""
    valid = np.arange(N) >= 100
    log = write_ulog(tmp_path / "px4.ulg", _flight(), [(T0_S, 14)], {"xy_valid": valid})
    out = tmp_path / "out"
    assert main(["analyze", str(log), "-o", str(out)]) == 0
    shown = capsys.readouterr().out
    assert "note: vehicle_local_position.xy_valid is 0 (invalid) in 100 of 600" in shown
    summary = json.loads((out / "summary.json").read_text())
    assert any("kept out of the path" in n for n in summary["notes"])
    tel = read_run_dir(out).telemetry
    assert np.isnan(tel["est_x"][:100]).all() and np.isfinite(tel["est_x"][100:]).all()
    assert main(["report", str(out)]) == 0 and (out / "report.html").is_file()


@pytest.mark.parametrize("mocap", [False, True])
def test_report_reads_what_analyze_writes_without_nails(
    tmp_path: Path, mocap: bool, capsys: pytest.CaptureFixture[str]
) -> None:
    log = write_dataflash_bin(tmp_path / "ap.bin", _flight(), [(T0_S, 4)])
    argv = ["analyze", str(log), "-o", str(tmp_path / "out")]
    if mocap:
        argv += ["--mocap", str(_mocap_of_flight(tmp_path, T0_S, 0.0, 30.0))]
    assert main(argv) == 0
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["vehicle"] == "copter" and summary["has_mocap"] is mocap
    assert main(["report", str(tmp_path / "out"), "-o", str(tmp_path / "r.html")]) == 0
    html = (tmp_path / "r.html").read_text()
    assert "No nail results" in html and html.count("data:image/png;base64,") == 2
    assert capsys.readouterr().err == ""
