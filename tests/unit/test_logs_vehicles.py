"""Readers on logs of other vehicles and firmware: mode names by vehicle, ArduPilot 3.3
``TimeMS`` DataFlash, and estimates that are only partly valid (kept out of the path)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from pymavlink import mavutil

from aeroroof.analysis.logs import LogError, read_flight_log
from aeroroof.analysis.logs.modes import (
    COPTER_MODES,
    PLANE_MODES,
    ROVER_MODES,
    SUB_MODES,
    Vehicle,
    ardupilot_mode_name,
    vehicle_from_banner,
)
from support import writers
from support.writers import write_dataflash_bin, write_tlog, write_ulog

T0_S = 12.0
DT_S = 0.05


def _flight(span_s: float = 20.0) -> dict[str, np.ndarray]:
    t = np.round(T0_S + np.arange(0, span_s, DT_S), 3)
    s = t - T0_S
    tel = {"t": t, "est_x": 2 * np.cos(0.3 * s), "est_y": 2 * np.sin(0.3 * s),
           "est_z": -1.0 - 0.05 * s, "est_vx": -0.6 * np.sin(0.3 * s),
           "est_vy": 0.6 * np.cos(0.3 * s), "est_vz": np.full_like(s, -0.05),
           "est_roll": 0.05 * np.sin(s), "est_pitch": np.full_like(s, -0.03),
           "est_yaw": np.angle(np.exp(1j * (0.3 * s + 1.2)))}  # fmt: skip
    return tel


def _xml_enum(name: str) -> dict[int, str]:
    import xml.etree.ElementTree as ET

    import pymavlink

    path = Path(pymavlink.__file__).parent / "dialects" / "v20" / "ardupilotmega.xml"
    enum = next(e for e in ET.parse(path).getroot().iter("enum") if e.get("name") == name)
    prefix = name + "_"
    return {int(x.get("value")): x.get("name").removeprefix(prefix) for x in enum.iter("entry")}


ALIASES = {"FLY_BY_WIRE_A": "FBWA", "FLY_BY_WIRE_B": "FBWB", "INITIALIZING": "INITIALISING",
           "MOTORDETECT": "MOTOR_DETECT"}  # fmt: skip


def test_mode_tables_are_ardupilots_enums() -> None:
    """The numbers and names of MAVLink's ardupilotmega.xml COPTER_MODE, PLANE_MODE,
    ROVER_MODE and SUB_MODE, plus the modes of old releases only; pymavlink agrees."""
    tables = {"COPTER_MODE": (COPTER_MODES, {8, 10}), "PLANE_MODE": (PLANE_MODES, set()),
              "ROVER_MODE": (ROVER_MODES, {2}), "SUB_MODE": (SUB_MODES, set())}  # fmt: skip
    for enum, (ours, old_only) in tables.items():
        xml = _xml_enum(enum)
        assert set(ours) == set(xml) | old_only, enum
        for num, name in xml.items():
            assert ours[num] == ALIASES.get(name, name), (enum, num)
    assert mavutil.mode_mapping_acm[8] == COPTER_MODES[8] == "POSITION"
    assert mavutil.mode_mapping_rover[2] == ROVER_MODES[2] == "LEARNING"
    assert ardupilot_mode_name(None, 5) == "MODE_5"
    assert ardupilot_mode_name(Vehicle.PLANE, 9) == "MODE_9"  # no Plane mode 9


@pytest.mark.parametrize(
    ("banner", "vehicle"),
    [("ArduCopter V4.5.7 (2a3dc4b7)", Vehicle.COPTER), ("ArduPlane V4.4.0 (f00)", Vehicle.PLANE),
     ("ArduRover V4.2.3", Vehicle.ROVER), ("ArduSub V4.1.2", Vehicle.SUB),
     ("APM:Copter V3.3.3 (d6b3e6a2)", Vehicle.COPTER), ("APM:Plane V3.5.2", Vehicle.PLANE),
     ("ArduHeli V3.2", Vehicle.COPTER), ("PreArm: GPS not healthy", None)],
)  # fmt: skip
def test_vehicle_from_banner(banner: str, vehicle: Vehicle | None) -> None:
    assert vehicle_from_banner(banner) is vehicle


@pytest.mark.parametrize(
    ("banner", "modes", "names"),
    [
        ("ArduPlane V4.5.7 (2a3dc4b7)", [5, 10, 19, 21], ["FBWA", "AUTO", "QLOITER", "QRTL"]),
        ("ArduRover V4.5.7 (2a3dc4b7)", [4, 15, 11], ["HOLD", "GUIDED", "RTL"]),
        ("ArduSub V4.1.2 (a1b2c3d4)", [19, 2, 21], ["MANUAL", "ALT_HOLD", "SURFTRAK"]),
        ("ArduCopter V4.5.7 (2a3dc4b7)", [4, 9], ["GUIDED", "LAND"]),
    ],
)
def test_dataflash_modes_follow_the_vehicle(
    tmp_path: Path, banner: str, modes: list[int], names: list[str]
) -> None:
    when = [(T0_S + 2.0 * i, m) for i, m in enumerate(modes)]
    log = read_flight_log(write_dataflash_bin(tmp_path / "v.bin", _flight(), when, banner))
    assert [e["mode"] for e in log.events] == names
    assert log.meta["vehicle"] == vehicle_from_banner(banner).value


def test_dataflash_vehicle_from_ver_record(tmp_path: Path) -> None:
    """ArduPilot 4.1+ also logs VER; BU is the build type (3 = Plane)."""
    p = write_dataflash_bin(tmp_path / "v.bin", _flight(), [(T0_S, 5)], banner=None)
    fmt, cols = "QBHBBBBIZHBBII", "TimeUS,BT,BST,Maj,Min,Pat,FWT,GH,FWS,APJ,BU,FV,IMI,ICI"
    body = struct.pack("<QBHBBBBI64sHBBII", 1000, 3, 0, 4, 5, 7, 0, 0x2A3DC4B7, b"", 9, 3, 0,
                       0, 0)  # fmt: skip
    data = p.read_bytes()
    first_rec = data.index(writers.DF_HEAD + bytes([0x40]), 100)  # after the FMT records
    ver = writers._df_fmt_record(0x50, "VER", fmt, cols) + writers.DF_HEAD + b"\x50" + body
    p.write_bytes(data[:first_rec] + ver + data[first_rec:])
    log = read_flight_log(p)
    assert log.events[0]["mode"] == "FBWA" and log.meta["vehicle"] == "plane"


def test_dataflash_without_banner_names_modes_by_number(tmp_path: Path) -> None:
    p = write_dataflash_bin(tmp_path / "v.bin", _flight(), [(T0_S, 5)], banner=None)
    log = read_flight_log(p)
    assert log.events[0]["mode"] == "MODE_5"
    assert any("vehicle unknown" in n for n in log.notes)


@pytest.mark.parametrize(
    ("mav_type", "mode", "name"),
    [(1, 5, "FBWA"), (10, 4, "HOLD"), (12, 19, "MANUAL"), (2, 4, "GUIDED")],
)
def test_tlog_modes_follow_the_heartbeat_type(
    tmp_path: Path, mav_type: int, mode: int, name: str
) -> None:
    p = write_tlog(tmp_path / "v.tlog", _flight(5.0), [(T0_S, mode)], mav_type=mav_type)
    assert read_flight_log(p).events[0]["mode"] == name


@pytest.mark.parametrize("strict", [True, False])
def test_dataflash_before_3_4_with_time_ms(tmp_path: Path, strict: bool) -> None:
    """ArduCopter 3.3: EKF1 and MODE carry TimeMS; read, not called corrupt."""
    tel = _flight()
    p = write_dataflash_bin(tmp_path / "old.bin", tel, [(T0_S, 4), (T0_S + 15.0, 9)],
                            banner="APM:Copter V3.3.3 (d6b3e6a2)", old=True)  # fmt: skip
    log = read_flight_log(p, strict=strict)
    assert log.meta["estimate"] == "EKF1"
    np.testing.assert_allclose(log.telemetry["t"], tel["t"], atol=1e-9)
    for k in ("est_x", "est_y", "est_z", "est_vx"):
        np.testing.assert_allclose(log.telemetry[k], tel[k], atol=1e-6, err_msg=k)
    np.testing.assert_allclose(log.telemetry["est_roll"], tel["est_roll"], atol=np.radians(0.01))
    assert [(e["t"], e["mode"]) for e in log.events] == [(T0_S, "GUIDED"), (T0_S + 15.0, "LAND")]


def test_px4_partly_invalid_positions_are_kept_out(tmp_path: Path) -> None:
    tel = _flight()
    n = len(tel["t"])
    xy = np.arange(n) >= 100  # no horizontal solution for the first 5 s
    log = read_flight_log(write_ulog(tmp_path / "p.ulg", tel, [(T0_S, 14)], {"xy_valid": xy}))
    assert np.isnan(log.telemetry["est_x"][:100]).all()
    np.testing.assert_allclose(log.telemetry["est_x"][100:], tel["est_x"][100:], atol=1e-6)
    assert np.isfinite(log.telemetry["est_z"]).all()
    (note,) = [n for n in log.notes if "xy_valid" in n]
    assert "100 of 400 samples" in note and "t = 12.00-16.95 s" in note


def test_ardupilot_flying_before_its_origin_is_kept_out(tmp_path: Path) -> None:
    """No origin for the first 8 s (PN = PE = 0 while moving), then a GPS origin."""
    tel = _flight()
    tel["est_x"][:160] = 0.0
    tel["est_y"][:160] = 0.0
    log = read_flight_log(write_dataflash_bin(tmp_path / "a.bin", tel, origin=False))
    assert np.isnan(log.telemetry["est_x"][:160]).all()
    assert np.isfinite(log.telemetry["est_x"][161:]).all()
    (note,) = [n for n in log.notes if "XKF1.PN, PE" in n]
    assert "no ORGN" in note and "kept out of the path" in note


def test_standing_still_at_the_origin_is_a_flight(tmp_path: Path) -> None:
    """On the ground at (0, 0) with velocity noise: not a missing solution."""
    tel = _flight()
    rng = np.random.default_rng(1)
    tel["est_x"][:100] = tel["est_y"][:100] = 0.0
    tel["est_vx"][:100], tel["est_vy"][:100] = rng.normal(0, 0.02, (2, 100))
    log = read_flight_log(write_dataflash_bin(tmp_path / "g.bin", tel))
    assert np.isfinite(log.telemetry["est_x"]).all()
    assert not [n for n in log.notes if "position" in n and "targets" not in n]


def test_ten_minutes_on_the_ground_is_not_a_missing_solution(tmp_path: Path) -> None:
    """Position held to 0.1 mm, velocity noise 3 cm/s at 10 Hz for 10 min: 36 m of summed
    speed, but the velocity takes the vehicle nowhere, so the position is believed."""
    t = np.round(T0_S + np.arange(0.0, 600.0, 0.1), 3)
    rng = np.random.default_rng(3)
    tel = {k: np.zeros_like(t) for k in ("est_x", "est_y", "est_z", "est_vz", "est_roll",
                                         "est_pitch", "est_yaw")}  # fmt: skip
    tel["t"] = t
    tel["est_vx"], tel["est_vy"] = rng.normal(0.0, 0.03, (2, len(t)))
    log = read_flight_log(write_dataflash_bin(tmp_path / "g.bin", tel))
    assert np.isfinite(log.telemetry["est_x"]).all()


def test_tlog_ekf_status_without_position_is_kept_out(tmp_path: Path) -> None:
    tel = _flight()
    flags = np.where(np.arange(len(tel["t"])) < 60, 1 | 2 | 4, 1 | 2 | 4 | 8 | 16)
    log = read_flight_log(write_tlog(tmp_path / "e.tlog", tel, ekf_flags=flags))
    assert np.isnan(log.telemetry["est_y"][:60]).all()
    assert np.isfinite(log.telemetry["est_y"][60:]).all()
    assert any("EKF_STATUS_REPORT.flags" in n and "60 of 400" in n for n in log.notes)


def test_one_valid_sample_is_not_enough(tmp_path: Path) -> None:
    tel = _flight()
    xy = np.zeros(len(tel["t"]), bool)
    xy[5] = True
    with pytest.raises(LogError, match=r"p\.ulg: vehicle_local_position\.xy_valid is 0"):
        read_flight_log(write_ulog(tmp_path / "p.ulg", tel, [], {"xy_valid": xy}))


def test_dataflash_records_without_time_take_the_boot_time_before_them(tmp_path: Path) -> None:
    """ArduCopter 3.2: MODE carries no time, GPS carries the GPS time of week as TimeMS and
    the boot time as T; a mode change is placed at the boot time of the record before it."""
    fmt, head = writers._df_fmt_record, writers.DF_HEAD
    out = bytearray(fmt(0x80, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns"))
    out += fmt(0x40, "EKF1", "IccCffffffccc", "TimeMS,Roll,Pitch,Yaw,VN,VE,VD,PN,PE,PD,GX,GY,GZ")
    out += fmt(0x41, "GPS", "BIHBcLLeeEefI",
               "Status,TimeMS,Week,NSats,HDop,Lat,Lng,RelAlt,Alt,Spd,GCrs,VZ,T")  # fmt: skip
    out += fmt(0x42, "MODE", "MB", "Mode,ModeNum")
    out += fmt(0x43, "MSG", "Z", "Message")
    out += head + b"\x43" + struct.pack("<64s", b"APM:Copter V3.2.1 (36b405fb)")
    for k in range(40):
        ms = 5000 + 100 * k
        out += head + b"\x40" + struct.pack("<IhhHffffffhhh", ms, 0, 0, 0, 0.1, 0, 0,
                                            0.1 * k * 0.1, 0, -1, 0, 0, 0)  # fmt: skip
        if k == 20:  # GPS time of week 345600 s, then the mode change: at boot time 7.05 s
            out += head + b"\x41" + struct.pack("<BIHBhiiiiIifI", 3, 345_600_000, 2200, 9, 90,
                                                0, 0, 0, 0, 0, 0, 0.0, 7050)  # fmt: skip
            out += head + b"\x42" + struct.pack("<BB", 4, 4)
    p = tmp_path / "ac32.bin"
    p.write_bytes(bytes(out))
    log = read_flight_log(p)
    assert [(e["t"], e["mode"]) for e in log.events] == [(7.05, "GUIDED")]
    assert log.telemetry["t"][0] == 5.0 and log.meta["estimate"] == "EKF1"
