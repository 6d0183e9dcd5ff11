"""Motive CSV: the Y-up to NED conversion, rigid body choice, bad files, time alignment."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from aeroroof.analysis.logs import LogError, read_flight_log, read_motive_csv
from aeroroof.analysis.logs.motive import ned_from_motive_matrix
from support.writers import write_motive_csv, write_tlog

HEADER = (
    "Format Version,1.23,Take Name,T1,Capture Frame Rate,120.000000,Export Frame Rate,"
    "120.000000,Rotation Type,Quaternion,Length Units,{units},Coordinate Space,Global\n"
    "\n"
    ",Type" + ",Rigid Body" * 8 + "\n"
    ",Name,octo,octo,octo,octo,octo,octo,octo,octo\n"
    ",ID,1,1,1,1,1,1,1,1\n"
    ",,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error\n"
    "Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,\n"
)


def _write(path: Path, rows: list[str], units: str = "Meters") -> Path:
    path.write_text(HEADER.format(units=units) + "\n".join(rows) + "\n")
    return path


def test_known_pose_converts_to_ned_exactly(tmp_path: Path) -> None:
    """Motive (Y up): 1 m along +X, 2 m up, 3 m along +Z is N 1, E 3, D -2; a 90 deg turn
    about Motive's up axis (+Y) turns +X towards -Z, i.e. North towards West: yaw -90 deg."""
    s = math.sqrt(0.5)
    rows = [f"0,0.0,0,{s:.12f},0,{s:.12f},1,2,3,0.0001",
            f"1,0.5,0,{s:.12f},0,{s:.12f},1,2,3,0.0001"]  # fmt: skip
    tr = read_motive_csv(_write(tmp_path / "a.csv", rows))
    np.testing.assert_allclose(tr.p_G, [[1, 3, -2], [1, 3, -2]], atol=1e-12)
    np.testing.assert_allclose(tr.ypr[0], [-math.pi / 2, 0, 0], atol=1e-9)
    np.testing.assert_allclose(tr.v_G, 0.0, atol=1e-12)
    assert tr.body == "octo"


def test_millimetres_and_untracked_frames(tmp_path: Path) -> None:
    rows = ["0,0.0,0,0,0,1,1000,-500,250,0", "1,0.01,,,,,,,,", "2,0.02,0,0,0,1,1010,-500,250,0"]
    tr = read_motive_csv(_write(tmp_path / "mm.csv", rows, units="Millimeters"))
    np.testing.assert_allclose(tr.p_G[0], [1.0, 0.25, 0.5], atol=1e-12)
    np.testing.assert_allclose(tr.t, [0.0, 0.02])  # the untracked frame is dropped
    np.testing.assert_allclose(tr.v_G[0], [0.5, 0, 0], atol=1e-9)  # 10 mm in 20 ms


def test_z_up_export() -> None:
    M = ned_from_motive_matrix("Z")
    np.testing.assert_allclose(M @ [1, 2, 3], [1, -2, -3])
    assert np.linalg.det(M) == pytest.approx(1.0)
    assert np.linalg.det(ned_from_motive_matrix("Y")) == pytest.approx(1.0)


def test_round_trip_through_writer_and_body_choice(tmp_path: Path) -> None:
    t = np.arange(0, 2, 1 / 120)
    p = np.column_stack([np.sin(t), np.cos(t), -1 - 0.1 * t])
    ypr = np.column_stack([0.4 * np.sin(t) + 2.9, 0.05 * t, -0.03 * t])  # yaw crosses pi
    path = write_motive_csv(tmp_path / "m.csv", t, p, ypr, body="octo", extra_body="deck")
    tr = read_motive_csv(path, "octo")
    np.testing.assert_allclose(tr.p_G, p, atol=1e-8)
    d = np.angle(np.exp(1j * (tr.ypr - ypr)))
    assert np.abs(d).max() < 1e-8
    deck = read_motive_csv(path, "deck")
    np.testing.assert_allclose(deck.p_G[0], [1.0, 2.0, 0.0])  # Motive (1, 0, 2) -> NED
    with pytest.raises(LogError, match="several rigid bodies \\(deck, octo\\)"):
        read_motive_csv(path)
    with pytest.raises(LogError, match="no rigid body named 'drone'; the export has deck, octo"):
        read_motive_csv(path, "drone")


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", "empty file"),
        ("time,x,y,z\n0,1,2,3\n", "not a Motive CSV export"),
        (HEADER.format(units="Meters").replace("Frame,Time", "Frm,Tm"), "no 'Frame,Time"),
        (HEADER.format(units="Feet"), "Length Units 'Feet'"),
        (HEADER.format(units="Meters").replace("Quaternion", "XYZ"), "Rotation Type is 'XYZ'"),
        (HEADER.format(units="Meters") + "0,0.0,0,0,0,1,1,2\n", "line 8 has 8 cells"),
        (HEADER.format(units="Meters") + "0,0.0,0,0,0,1,1,2,x,0\n", "line 8: non-numeric"),
        (HEADER.format(units="Meters") + "0,0.0,0,0,0,1,1,2,3,0\n", "tracked in 1 frames"),
    ],
)
def test_bad_motive_files(tmp_path: Path, text: str, match: str) -> None:
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(LogError, match=match) as err:
        read_motive_csv(p)
    assert str(err.value).startswith(str(p))


def test_binary_file_as_motive_csv(tmp_path: Path) -> None:
    p = tmp_path / "bin.csv"
    p.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(LogError, match="not"):
        read_motive_csv(p)


def _mocap_and_log(tmp_path: Path, offset: float) -> tuple[Path, Path, np.ndarray]:
    t_m = np.arange(0, 40, 1 / 120)
    p = np.column_stack(
        [np.sin(0.3 * t_m), 0.5 * np.cos(0.2 * t_m), -1.5 - 0.3 * np.sin(0.5 * t_m)]
    )
    ypr = np.column_stack([0.3 * np.sin(0.1 * t_m), 0.05 * np.sin(t_m), 0.02 * np.cos(t_m)])
    mocap = write_motive_csv(tmp_path / "m.csv", t_m, p, ypr, body="octo")
    t_log = np.round(np.arange(offset + 3, offset + 35, 0.05), 3)
    tel = {"t": t_log}
    for k, name in enumerate("xyz"):
        # the estimate sits 5 cm off the mocap path (EKF origin not at the mocap origin)
        tel[f"est_{name}"] = np.interp(t_log - offset, t_m, p[:, k]) + 0.05
    for name in ("vx", "vy", "vz", "roll", "pitch", "yaw"):
        tel[f"est_{name}"] = np.zeros_like(t_log)
    log = write_tlog(tmp_path / "f.tlog", tel)
    return log, mocap, t_log - offset


def test_time_alignment_is_found(tmp_path: Path) -> None:
    true_offset = 123.456
    log, mocap, t_mocap = _mocap_and_log(tmp_path, true_offset)
    fl = read_flight_log(log, mocap=mocap, mocap_body="octo")
    assert fl.meta["mocap_time_offset_s"] == pytest.approx(true_offset, abs=1e-3)
    assert fl.meta["mocap_align_rms_m"] < 1e-3
    shift = [float(v) for v in str(fl.meta["mocap_translation_m"]).split(",")]
    np.testing.assert_allclose(shift, 0.05, atol=1e-4)
    expect_x = np.sin(0.3 * t_mocap)
    assert np.nanmax(np.abs(fl.telemetry["x"] - expect_x)) < 1e-3
    assert np.nanmax(np.abs(fl.telemetry["vx"] - 0.3 * np.cos(0.3 * t_mocap))) < 1e-3


def test_given_offset_is_used(tmp_path: Path) -> None:
    log, mocap, t_mocap = _mocap_and_log(tmp_path, 10.0)
    fl = read_flight_log(log, mocap=mocap, mocap_body="octo", mocap_offset_s=10.0)
    assert fl.meta["mocap_align"] == "given"
    assert np.nanmax(np.abs(fl.telemetry["y"] - 0.5 * np.cos(0.2 * t_mocap))) < 1e-6
    with pytest.raises(LogError, match="no mocap frame overlaps"):
        read_flight_log(log, mocap=mocap, mocap_body="octo", mocap_offset_s=-500.0)
