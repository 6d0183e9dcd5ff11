"""Log readers on files the tests write in each format, and on damaged copies of them."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from aeroroof.analysis.logs import LogError, LogFormat, read_flight_log
from support.writers import write_dataflash_bin, write_tlog, write_ulog

FLOAT32_TOL = 1e-6  # m, m/s: values below 8 in magnitude stored as float32
CENTIDEG_RAD = math.radians(0.005)  # DataFlash angles are int16 centidegrees: half a step
SAMPLE_DT_S = 0.05
T0_S = 12.0  # the autopilot booted 12 s before the first sample


def _flight() -> dict[str, np.ndarray]:
    """A 20 s climb-and-circle at 20 Hz with position targets leading the estimate."""
    t = np.round(T0_S + np.arange(0, 20, SAMPLE_DT_S), 3)
    s = t - T0_S
    tel = {"t": t}
    tel["est_x"], tel["est_y"] = 2.0 * np.cos(0.3 * s), 2.0 * np.sin(0.3 * s)
    tel["est_z"] = -1.0 - 0.05 * s
    tel["est_vx"], tel["est_vy"] = -0.6 * np.sin(0.3 * s), 0.6 * np.cos(0.3 * s)
    tel["est_vz"] = np.full_like(s, -0.05)
    tel["est_roll"], tel["est_pitch"] = 0.05 * np.sin(s), -0.035 + 0.01 * np.cos(s)
    tel["est_yaw"] = np.angle(np.exp(1j * (0.3 * s + 1.2)))  # crosses +-pi
    for k in ("x", "y", "z", "vx", "vy", "vz"):
        tel[f"sp_{k}"] = tel[f"est_{k}"] + 0.01
    tel["sp_ax"], tel["sp_ay"] = -0.18 * np.cos(0.3 * s), -0.18 * np.sin(0.3 * s)
    tel["sp_az"] = np.zeros_like(s)
    tel["sp_yaw"] = tel["est_yaw"].copy()
    return tel


WRITERS = {
    ".bin": (write_dataflash_bin, [(T0_S, 4), (T0_S + 15.0, 9)], ["GUIDED", "LAND"]),
    ".tlog": (write_tlog, [(T0_S, 4), (T0_S + 15.0, 9)], ["GUIDED", "LAND"]),
    ".ulg": (write_ulog, [(T0_S, 14), (T0_S + 15.0, 18)], ["OFFBOARD", "AUTO_LAND"]),
}
FORMATS = {".bin": LogFormat.DATAFLASH, ".tlog": LogFormat.TLOG, ".ulg": LogFormat.ULOG}


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("logs")
    tel = _flight()
    out = {}
    for suffix, (writer, modes, _) in WRITERS.items():
        out[suffix] = writer(d / f"flight{suffix}", tel, modes)
    return out


@pytest.mark.parametrize("suffix", list(WRITERS))
def test_read_back_equals_written(logs: dict[str, Path], suffix: str) -> None:
    tel = _flight()
    log = read_flight_log(logs[suffix])
    got = log.telemetry
    assert log.format is FORMATS[suffix]
    np.testing.assert_allclose(got["t"], tel["t"], atol=1e-9)
    for k in ("est_x", "est_y", "est_z", "est_vx", "est_vy", "est_vz"):
        np.testing.assert_allclose(got[k], tel[k], atol=FLOAT32_TOL, rtol=0, err_msg=k)
    ang_tol = CENTIDEG_RAD + 1e-9 if suffix == ".bin" else FLOAT32_TOL
    for k in ("est_roll", "est_pitch", "est_yaw"):
        d = np.angle(np.exp(1j * (got[k] - tel[k])))
        assert np.max(np.abs(d)) <= ang_tol, k
    sp_keys = ["sp_x", "sp_y", "sp_z", "sp_vx", "sp_vy", "sp_vz", "sp_ax", "sp_ay", "sp_az"]
    if suffix != ".bin":  # DataFlash PSCx carry no yaw target
        sp_keys.append("sp_yaw")
    for k in sp_keys:
        np.testing.assert_allclose(got[k], tel[k], atol=FLOAT32_TOL, rtol=0, err_msg=k)
    assert log.has_setpoints
    assert not log.notes


@pytest.mark.parametrize("suffix", list(WRITERS))
def test_mode_changes_are_events(logs: dict[str, Path], suffix: str) -> None:
    log = read_flight_log(logs[suffix])
    modes = [(e["t"], e["mode"]) for e in log.events if e["kind"] == "mode"]
    names = WRITERS[suffix][2]
    assert [m for _, m in modes] == names
    assert modes[0][0] == pytest.approx(T0_S, abs=1e-6)
    # the tlog has a heartbeat a second, so the change shows at the next heartbeat
    assert modes[1][0] == pytest.approx(T0_S + 15.0, abs=1.0 if suffix == ".tlog" else 1e-6)


def _damaged(good: bytes, how: str) -> bytes:
    rng = np.random.default_rng(7)
    mid = len(good) // 2
    return {
        "empty": b"",
        "random": rng.bytes(4096),
        "cut_in_middle": good[: mid + 5],
        "cut_last_bytes": good[:-3],
        "garbage_inside": good[:mid] + rng.bytes(GARBAGE_LEN) + good[mid + GARBAGE_LEN :],
        "zeros": bytes(len(good)),
    }[how]


GARBAGE_LEN = 120  # longer than any message written, so it always hits a header
DAMAGES = ["empty", "random", "cut_in_middle", "cut_last_bytes", "garbage_inside", "zeros"]


@pytest.mark.parametrize("suffix", list(WRITERS))
@pytest.mark.parametrize("how", DAMAGES)
def test_damaged_log_is_a_clear_error(
    logs: dict[str, Path], tmp_path: Path, suffix: str, how: str, capfd: pytest.CaptureFixture
) -> None:
    bad = tmp_path / f"{how}{suffix}"
    bad.write_bytes(_damaged(logs[suffix].read_bytes(), how))
    with pytest.raises(LogError) as err:
        read_flight_log(bad)
    msg = str(err.value)
    assert msg.startswith(str(bad)), msg
    assert "\n" not in msg and len(msg) < 400
    expect = {"empty": "empty", "cut_in_middle": "cut", "cut_last_bytes": "cut"}.get(how)
    if expect:
        assert expect in msg, msg
    out = capfd.readouterr()
    assert out.out == "" and out.err == "", "parsers must not print"


@pytest.mark.parametrize("suffix", list(WRITERS))
def test_lenient_reads_a_cut_log_up_to_the_cut(
    logs: dict[str, Path], tmp_path: Path, suffix: str
) -> None:
    good = logs[suffix].read_bytes()
    bad = tmp_path / f"cut{suffix}"
    bad.write_bytes(good[: len(good) // 2 + 5])
    log = read_flight_log(bad, strict=False)
    n = len(log.telemetry["t"])
    full = len(_flight()["t"])
    assert full * 0.4 < n < full * 0.6
    assert any("cut" in note for note in log.notes)
    np.testing.assert_allclose(log.telemetry["est_x"], _flight()["est_x"][:n], atol=FLOAT32_TOL)


def test_unknown_suffix_and_missing_file(tmp_path: Path) -> None:
    p = tmp_path / "flight.log"
    p.write_text("x")
    with pytest.raises(LogError, match=r"flight\.log: unknown log type '\.log'"):
        read_flight_log(p)
    with pytest.raises(LogError, match="not found"):
        read_flight_log(tmp_path / "nothing.bin")


def test_tlog_without_position_names_what_it_has(tmp_path: Path) -> None:
    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    hb = mavlink.MAVLink_heartbeat_message(14, 3, 0, 0, 4, 3).pack(mav)
    p = tmp_path / "hb.tlog"
    p.write_bytes(b"".join(int(i * 1e6).to_bytes(8, "big") + hb for i in range(3)))
    with pytest.raises(LogError, match=r"no LOCAL_POSITION_NED.*HEARTBEAT"):
        read_flight_log(p)


def test_random_bytes_with_a_log_suffix_never_traceback(tmp_path: Path) -> None:
    for seed in range(20):
        data = np.random.default_rng(seed).bytes(int(np.random.default_rng(seed).integers(1, 3000)))
        for suffix in WRITERS:
            p = tmp_path / f"r{seed}{suffix}"
            p.write_bytes(data)
            with pytest.raises(LogError):
                read_flight_log(p)


def test_dataflash_older_psc_messages(tmp_path: Path) -> None:
    """ArduCopter 4.0/4.1 logs: PSC (N, E) and PSCZ (positive up) instead of PSCN/E/D."""
    import struct

    from support import writers

    fmt = writers._df_fmt_record
    head = writers.DF_HEAD
    out = bytearray(fmt(0x80, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns"))
    out += fmt(0x40, "XKF1", "QBccCfffffffccce",
               "TimeUS,C,Roll,Pitch,Yaw,VN,VE,VD,dPD,PN,PE,PD,GX,GY,GZ,OH")  # fmt: skip
    out += fmt(0x45, "PSC", "Qffffffffffff", "TimeUS,TPX,TPY,PX,PY,TVX,TVY,VX,VY,TAX,TAY,AX,AY")
    out += fmt(0x46, "PSCZ", "Qfffffffff", "TimeUS,TPZ,PZ,DVZ,TVZ,VZ,DAZ,TAZ,AZ,ThO")
    for k in range(10):
        us = 1_000_000 + k * 100_000
        xkf1 = (us, 0, 0, 0, 0, 0, 0, 0, 0, 1.0, 2.0, -3.0, 0, 0, 0, 0)
        out += head + bytes([0x40]) + struct.pack("<QBhhHfffffffhhhI", *xkf1)
        out += head + bytes([0x45]) + struct.pack("<Q12f", us, 1.5, 2.5, 1, 2, 0.1, 0.2, 0, 0,
                                                  0.01, 0.02, 0, 0)  # fmt: skip
        out += head + bytes([0x46]) + struct.pack("<Q9f", us, 3.5, 3, 0, 0.3, 0, 0, 0.03, 0, 0.5)
    p = tmp_path / "old.bin"
    p.write_bytes(bytes(out))
    tel = read_flight_log(p).telemetry
    np.testing.assert_allclose(tel["sp_x"], 1.5)
    np.testing.assert_allclose(tel["sp_y"], 2.5)
    np.testing.assert_allclose(tel["sp_z"], -3.5)  # 3.5 m up is -3.5 m down
    np.testing.assert_allclose(tel["sp_vz"], -0.3, rtol=1e-6)
    np.testing.assert_allclose(tel["sp_az"], -0.03, rtol=1e-6)
    np.testing.assert_allclose(tel["est_z"], -3.0)


def test_os_level_output_is_silenced(tmp_path: Path, capfd: pytest.CaptureFixture) -> None:
    """pymavlink's compiled indexer prints 'bad header' from C; none of it may reach the user."""
    p = tmp_path / "junk.bin"
    p.write_bytes(os.urandom(2000))
    with pytest.raises(LogError, match="no DataFlash messages"):
        read_flight_log(p)
    assert capfd.readouterr().err == ""
