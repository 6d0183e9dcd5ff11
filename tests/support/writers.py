"""Write small flight logs in each format the readers understand, from flat columns.

Test support, not part of the installed package. pymavlink and pyulog read these formats but
give no simple way to write a whole log from arrays, so these writers exist to make test logs
(and to check a reader against a known answer): what goes in is the flat telemetry naming of
:mod:`aeroroof.analysis.logs.model` (``t`` in s on the autopilot's clock, ``est_*`` and
``sp_*`` NED, SI units, radians), and the files follow the formats as the autopilots write
them:

- DataFlash ``.bin`` (ArduPilot): ``FMT`` records (type 0x80) describing ``MSG`` (the
  firmware banner), ``ORGN``, ``XKF1``, ``PSCN``, ``PSCE``, ``PSCD`` and ``MODE`` with
  ArduPilot 4.2+ field layouts, or (``old=True``) ``MSG``, ``EKF1`` and ``MODE`` with the
  ``TimeMS`` layouts of ArduPilot 3.3, packed with :class:`pymavlink.DFReader.DFFormat`'s
  struct formats;
- MAVLink ``.tlog``: each packet prefixed by its 8-byte big-endian UNIX time in microseconds,
  packets encoded with pymavlink's ArduPilot dialect (HEARTBEAT, LOCAL_POSITION_NED, ATTITUDE,
  POSITION_TARGET_LOCAL_NED, optionally EKF_STATUS_REPORT);
- ULog ``.ulg`` (PX4), by the published format: header magic and version, flag bits,
  ``F`` format, ``A`` add-logged and ``D`` data messages for ``vehicle_local_position``,
  ``vehicle_attitude``, ``trajectory_setpoint`` and ``vehicle_status``;
- OptiTrack Motive CSV (format version 1.23 layout, Y up, metres) for one rigid body.
"""

from __future__ import annotations

import struct
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from aeroroof.analysis.logs.motive import ned_from_motive_matrix
from aeroroof.geometry.rotations import (
    matrix_from_euler_zyx,
    quat_from_euler_zyx,
    quat_from_matrix,
    quat_xyzw_from_wxyz,
)
from aeroroof.units import CDEG_PER_DEG, MS_PER_S, US_PER_S

__all__ = [
    "write_dataflash_bin",
    "write_motive_csv",
    "write_tlog",
    "write_ulog",
]

Columns = Mapping[str, np.ndarray]
DF_HEAD = b"\xa3\x95"
DF_FMT_TYPE = 0x80
TLOG_BOOT_UNIX_S = 1_700_000_000
"""UNIX time (s) of the autopilot's boot in written tlogs."""
TLOG_EPOCH_US = round(TLOG_BOOT_UNIX_S * US_PER_S)
"""The same in microseconds (an int: packed as the 8-byte tlog timestamp)."""
MAV_FRAME_LOCAL_NED = 1
IGNORE_YAW_RATE_MASK = 0x0800
"""POSITION_TARGET type_mask: position, velocity, acceleration and yaw used, yaw rate ignored."""
HEARTBEAT_PERIOD_S = 1.0
MAV_TYPE_OCTOROTOR = 14
MAV_AUTOPILOT_ARDUPILOTMEGA = 3
MAV_MODE_FLAG_CUSTOM_MODE_ENABLED = 1
MAV_MODE_FLAG_SAFETY_ARMED = 128


def _col(tel: Columns, name: str) -> np.ndarray:
    """A column as float64, NaN where the telemetry lacks it."""
    n = len(tel["t"])
    return np.asarray(tel[name], float) if name in tel else np.full(n, np.nan)


# --------------------------------------------------------------------------- DataFlash

_DF_DEFS = (
    # (type id, name, DataFlash format chars, columns) as ArduCopter 4.2+ logs them
    (0x40, "XKF1", "QBccCfffffffccce", "TimeUS,C,Roll,Pitch,Yaw,VN,VE,VD,dPD,PN,PE,PD,GX,GY,GZ,OH"),
    (0x41, "PSCN", "Qffffffff", "TimeUS,TPN,PN,DVN,TVN,VN,DAN,TAN,AN"),
    (0x42, "PSCE", "Qffffffff", "TimeUS,TPE,PE,DVE,TVE,VE,DAE,TAE,AE"),
    (0x43, "PSCD", "Qffffffff", "TimeUS,TPD,PD,DVD,TVD,VD,DAD,TAD,AD"),
    (0x44, "MODE", "QMBB", "TimeUS,Mode,ModeNum,Rsn"),
    (0x45, "MSG", "QZ", "TimeUS,Message"),
    (0x46, "ORGN", "QBLLe", "TimeUS,Type,Lat,Lng,Alt"),
)
_DF_DEFS_OLD = (
    # ArduCopter 3.3 layouts: time in ms since boot
    (0x40, "EKF1", "IccCffffffccc", "TimeMS,Roll,Pitch,Yaw,VN,VE,VD,PN,PE,PD,GX,GY,GZ"),
    (0x44, "MODE", "IMB", "TimeMS,Mode,ModeNum"),
    (0x45, "MSG", "Z", "Message"),
)
COPTER_BANNER = "ArduCopter V4.5.7 (2a3dc4b7)"
"""The firmware banner a DataFlash log starts with (MSG); Plane: ``ArduPlane V4.5.7 (...)``."""


def _df_struct(fmt_chars: str) -> struct.Struct:
    from pymavlink.DFReader import FORMAT_TO_STRUCT

    return struct.Struct("<" + "".join(FORMAT_TO_STRUCT[c][0] for c in fmt_chars))


def _df_fmt_record(type_id: int, name: str, fmt_chars: str, columns: str) -> bytes:
    body = _df_struct("BBnNZ").pack(
        type_id,
        len(DF_HEAD) + 1 + _df_struct(fmt_chars).size,
        name.encode("ascii"),
        fmt_chars.encode("ascii"),
        columns.encode("ascii"),
    )
    return DF_HEAD + bytes([DF_FMT_TYPE]) + body


def write_dataflash_bin(
    path: Path,
    tel: Columns,
    modes: Sequence[tuple[float, int]] = (),
    banner: str | None = COPTER_BANNER,
    origin: bool = True,
    old: bool = False,
) -> Path:
    """Write an ArduPilot DataFlash log of the estimate, the setpoints and mode changes.

    Parameters
    ----------
    path
        The ``.bin`` file to write.
    tel
        Flat columns: ``t`` (s since boot), ``est_x..est_vz`` (NED m, m/s), ``est_roll``,
        ``est_pitch``, ``est_yaw`` (rad); optional ``sp_*`` (NED m, m/s, m/s^2). One ``XKF1``
        (core 0) and, with setpoints, one ``PSCN/PSCE/PSCD`` record per sample.
    modes
        ``(t, mode number)`` pairs written as ``MODE`` records.
    banner
        The firmware banner written as the first ``MSG`` (None: no banner).
    origin
        Write an ``ORGN`` record (the EKF origin was set).
    old
        ArduPilot 3.3 layouts: ``EKF1`` and ``MODE`` with ``TimeMS``, no setpoints.
    """
    defs = _DF_DEFS_OLD if old else _df_defs()
    structs = {name: _df_struct(f) for _, name, f, _ in defs}
    ids = {name: tid for tid, name, _, _ in defs}
    out = bytearray(_df_fmt_record(DF_FMT_TYPE, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns"))
    for d in defs:
        out += _df_fmt_record(*d)

    def rec(name: str, *values: float | bytes) -> bytes:
        return DF_HEAD + bytes([ids[name]]) + structs[name].pack(*values)

    t0_us = round(float(tel["t"][0]) * US_PER_S) if len(tel["t"]) else 0
    if banner is not None:
        text = banner.encode("ascii")
        out += rec("MSG", text) if old else rec("MSG", t0_us, text)
    if origin and not old:
        out += rec("ORGN", t0_us, 0, -353632620, 1491652370, 58400)

    t = np.asarray(tel["t"], float)
    est = {k: _col(tel, f"est_{k}") for k in ("x", "y", "z", "vx", "vy", "vz")}
    roll, pitch, yaw = (np.degrees(_col(tel, f"est_{a}")) for a in ("roll", "pitch", "yaw"))
    has_sp = "sp_x" in tel and not old
    sp = {k: _col(tel, f"sp_{k}") for k in ("x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az")}
    mode_iter = sorted(modes)
    mi = 0

    def mode(tm: float, num: int) -> bytes:
        if old:
            return rec("MODE", round(tm * MS_PER_S), num, num)
        return rec("MODE", round(tm * US_PER_S), num, num, 0)

    for i, ti in enumerate(t):
        us = round(ti * US_PER_S)
        while mi < len(mode_iter) and mode_iter[mi][0] <= ti:
            out += mode(*mode_iter[mi])
            mi += 1
        if old:
            out += rec(
                "EKF1", round(ti * MS_PER_S),
                round(roll[i] * CDEG_PER_DEG), round(pitch[i] * CDEG_PER_DEG),
                round((yaw[i] % 360.0) * CDEG_PER_DEG),
                est["vx"][i], est["vy"][i], est["vz"][i], est["x"][i], est["y"][i], est["z"][i],
                0, 0, 0,
            )  # fmt: skip
            continue
        out += rec(
            "XKF1", us, 0,
            round(roll[i] * CDEG_PER_DEG), round(pitch[i] * CDEG_PER_DEG),
            round((yaw[i] % 360.0) * CDEG_PER_DEG),
            est["vx"][i], est["vy"][i], est["vz"][i], 0.0,
            est["x"][i], est["y"][i], est["z"][i], 0, 0, 0, 0,
        )  # fmt: skip
        if has_sp:
            for axis, (p, v, a) in zip("NED", (("x", "vx", "ax"), ("y", "vy", "ay"),
                                               ("z", "vz", "az")), strict=True):  # fmt: skip
                out += rec(f"PSC{axis}", us, sp[p][i], est[p][i], sp[v][i], sp[v][i],
                           est[v][i], sp[a][i], sp[a][i], 0.0)  # fmt: skip
    for tm, num in mode_iter[mi:]:
        out += mode(tm, num)
    Path(path).write_bytes(bytes(out))
    return Path(path)


def _df_defs() -> tuple[tuple[int, str, str, str], ...]:
    return _DF_DEFS


# --------------------------------------------------------------------------- tlog


def write_tlog(
    path: Path,
    tel: Columns,
    modes: Sequence[tuple[float, int]] = (),
    mav_type: int = MAV_TYPE_OCTOROTOR,
    ekf_flags: np.ndarray | None = None,
) -> Path:
    """Write a MAVLink 2 telemetry log as a ground station records it.

    Per telemetry sample: LOCAL_POSITION_NED and ATTITUDE (``time_boot_ms`` from ``t``) and,
    with setpoints, POSITION_TARGET_LOCAL_NED in MAV_FRAME_LOCAL_NED; a HEARTBEAT from the
    vehicle every second carrying the ArduCopter mode in force (``modes``: ``(t, mode number)``
    pairs, the first one from the start). Each packet is prefixed by its UNIX time (us,
    big-endian), the boot being at :data:`TLOG_EPOCH_US`. ``mav_type`` is the HEARTBEAT's
    MAV_TYPE (1 fixed wing, 10 ground rover, 12 submarine); ``ekf_flags`` (per sample) are
    sent as EKF_STATUS_REPORT ``flags`` before each LOCAL_POSITION_NED.
    """
    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    t = np.asarray(tel["t"], float)
    est = {k: _col(tel, f"est_{k}") for k in EST_BASE}
    sp = {k: _col(tel, f"sp_{k}") for k in SP_BASE}
    has_sp = "sp_x" in tel
    modes_sorted = sorted(modes)
    out = bytearray()

    def put(ti: float, msg: object) -> None:
        out.extend(struct.pack(">Q", TLOG_EPOCH_US + round(ti * US_PER_S)))
        out.extend(msg.pack(mav))  # type: ignore[attr-defined]

    def mode_at(ti: float) -> int:
        current = modes_sorted[0][1] if modes_sorted else 0
        for tm, num in modes_sorted:
            if tm <= ti:
                current = num
        return current

    next_hb = t[0] if len(t) else 0.0
    for i, ti in enumerate(t):
        if ti >= next_hb:
            put(ti, mavlink.MAVLink_heartbeat_message(
                mav_type, MAV_AUTOPILOT_ARDUPILOTMEGA,
                MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | MAV_MODE_FLAG_SAFETY_ARMED,
                mode_at(ti), 4, 3))  # fmt: skip
            next_hb += HEARTBEAT_PERIOD_S
        ms = round(ti * MS_PER_S)
        pos = [est[k][i] for k in ("x", "y", "z", "vx", "vy", "vz")]
        if ekf_flags is not None:
            put(ti, mavlink.MAVLink_ekf_status_report_message(int(ekf_flags[i]), *[0.1] * 5, 0))
        put(ti, mavlink.MAVLink_local_position_ned_message(ms, *pos))
        put(ti, mavlink.MAVLink_attitude_message(
            ms, est["roll"][i], est["pitch"][i], est["yaw"][i], 0.0, 0.0, 0.0))  # fmt: skip
        if has_sp:
            put(ti, mavlink.MAVLink_position_target_local_ned_message(
                ms, MAV_FRAME_LOCAL_NED, IGNORE_YAW_RATE_MASK,
                sp["x"][i], sp["y"][i], sp["z"][i], sp["vx"][i], sp["vy"][i], sp["vz"][i],
                sp["ax"][i], sp["ay"][i], sp["az"][i], sp["yaw"][i], 0.0))  # fmt: skip
    Path(path).write_bytes(bytes(out))
    return Path(path)


EST_BASE = ("x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw")
SP_BASE = ("x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "yaw")


# --------------------------------------------------------------------------- ULog

ULOG_MAGIC = b"ULog\x01\x12\x35"
ULOG_VERSION = 1
_ULOG_FORMATS = {
    "vehicle_local_position": (
        "uint64_t timestamp;float x;float y;float z;float vx;float vy;float vz;float heading;"
        "bool xy_valid;bool z_valid;bool v_xy_valid;bool v_z_valid;"
    ),
    "vehicle_attitude": "uint64_t timestamp;float[4] q;",
    "trajectory_setpoint": (
        "uint64_t timestamp;float[3] position;float[3] velocity;float[3] acceleration;"
        "float yaw;float yawspeed;"
    ),
    "vehicle_status": "uint64_t timestamp;uint8_t nav_state;uint8_t arming_state;",
}
_ULOG_STRUCTS = {
    "vehicle_local_position": struct.Struct("<Q7f4B"),
    "vehicle_attitude": struct.Struct("<Q4f"),
    "trajectory_setpoint": struct.Struct("<Q11f"),
    "vehicle_status": struct.Struct("<QBB"),
}


def _ulog_msg(kind: str, payload: bytes) -> bytes:
    return struct.pack("<HB", len(payload), ord(kind)) + payload


ULOG_VALID_FLAGS = ("xy_valid", "z_valid", "v_xy_valid", "v_z_valid")


def write_ulog(
    path: Path,
    tel: Columns,
    nav_states: Sequence[tuple[float, int]] = (),
    valid: Mapping[str, np.ndarray] | None = None,
) -> Path:
    """Write a PX4 ULog file by the ULog specification (version 1).

    ``vehicle_local_position`` (with the validity flags of ``valid``, flag name -> bool per
    sample, the others 1) and ``vehicle_attitude`` (quaternion w, x, y, z, body FRD to
    NED) per sample, ``trajectory_setpoint`` when ``sp_*`` are given, and ``vehicle_status``
    with ``nav_state`` at each ``(t, nav_state)`` change. Timestamps in us from ``t``.
    """
    t = np.asarray(tel["t"], float)
    est = {k: _col(tel, f"est_{k}") for k in EST_BASE}
    sp = {k: _col(tel, f"sp_{k}") for k in SP_BASE}
    flags = {f: np.ones(len(t), bool) for f in ULOG_VALID_FLAGS} | dict(valid or {})
    out = bytearray(ULOG_MAGIC + bytes([ULOG_VERSION]) + struct.pack("<Q", 0))
    out += _ulog_msg("B", bytes(16) + struct.pack("<3Q", 0, 0, 0))
    out += _ulog_msg("I", _ulog_info("char[3] sys_name", b"PX4"))
    for name, fields in _ULOG_FORMATS.items():
        out += _ulog_msg("F", f"{name}:{fields}".encode("ascii"))
    topics = ["vehicle_local_position", "vehicle_attitude", "vehicle_status"]
    if "sp_x" in tel:
        topics.append("trajectory_setpoint")
    msg_id = {name: i for i, name in enumerate(topics)}
    for name, i in msg_id.items():
        out += _ulog_msg("A", struct.pack("<BH", 0, i) + name.encode("ascii"))

    def data(name: str, *values: float) -> None:
        out.extend(
            _ulog_msg("D", struct.pack("<H", msg_id[name]) + _ULOG_STRUCTS[name].pack(*values))
        )

    states = sorted(nav_states)
    si = 0
    for i, ti in enumerate(t):
        us = round(ti * US_PER_S)
        while si < len(states) and states[si][0] <= ti:
            data("vehicle_status", round(states[si][0] * US_PER_S), states[si][1], 2)
            si += 1
        data("vehicle_local_position", us, est["x"][i], est["y"][i], est["z"][i],
             est["vx"][i], est["vy"][i], est["vz"][i], est["yaw"][i],
             *(int(flags[f][i]) for f in ULOG_VALID_FLAGS))  # fmt: skip
        q = quat_from_euler_zyx(est["yaw"][i], est["pitch"][i], est["roll"][i])
        data("vehicle_attitude", us, *q)
        if "trajectory_setpoint" in msg_id:
            data("trajectory_setpoint", us, sp["x"][i], sp["y"][i], sp["z"][i],
                 sp["vx"][i], sp["vy"][i], sp["vz"][i], sp["ax"][i], sp["ay"][i], sp["az"][i],
                 sp["yaw"][i], 0.0)  # fmt: skip
    Path(path).write_bytes(bytes(out))
    return Path(path)


def _ulog_info(key: str, value: bytes) -> bytes:
    k = key.encode("ascii")
    return bytes([len(k)]) + k + value


# --------------------------------------------------------------------------- Motive CSV

MOTIVE_FORMAT_VERSION = "1.23"


def write_motive_csv(
    path: Path,
    t_s: np.ndarray,
    p_G: np.ndarray,
    euler_zyx: np.ndarray,
    body: str = "octo",
    rate_hz: float = 120.0,
    extra_body: str | None = "deck",
) -> Path:
    """Write a Motive CSV export (Y up, metres, quaternions X, Y, Z, W) of one rigid body.

    Parameters
    ----------
    t_s
        Motive's take time of each frame (s), shape (N,).
    p_G
        Positions, NED (m), shape (N, 3); written in Motive's Y-up axes.
    euler_zyx
        Attitude (yaw, pitch, roll) of the body FRD frame in NED (rad), shape (N, 3).
    body
        The rigid body's name.
    rate_hz
        Frame rate written in the metadata line (Hz).
    extra_body
        A second, static rigid body written before ``body`` (so a reader must pick by name),
        or None.
    """
    M = ned_from_motive_matrix("Y")  # p_NED = M p_motive, so p_motive = M.T p_NED
    t_s = np.asarray(t_s, float)
    n = len(t_s)
    bodies = ([extra_body] if extra_body else []) + [body]
    meta = (
        f"Format Version,{MOTIVE_FORMAT_VERSION},Take Name,aeroroof synthetic,"
        f"Capture Frame Rate,{rate_hz:.6f},Export Frame Rate,{rate_hz:.6f},"
        f"Capture Start Time,2019-06-01 10.00.00.000 AM,Total Frames in Take,{n},"
        f"Total Exported Frames,{n},Rotation Type,Quaternion,Length Units,Meters,"
        "Coordinate Space,Global"
    )
    per = 8  # rotation X Y Z W, position X Y Z, mean marker error
    head = [",Type", ",Name", ",ID", ",Parent", ","]
    for k, b in enumerate(bodies):
        head[0] += ",Rigid Body" * per
        head[1] += f",{b}" * per
        head[2] += f",{k + 1}" * per
        head[3] += ",Root" * per
        head[4] += ",Rotation" * 4 + ",Position" * 3 + ",Mean Marker Error"
    cols = "Frame,Time (Seconds)" + "".join(",X,Y,Z,W,X,Y,Z," for _ in bodies)
    lines = [meta, "", *head, cols]
    for i in range(n):
        row = [str(i), f"{t_s[i]:.6f}"]
        for b in bodies:
            if b == body:
                R_FRD2NED = matrix_from_euler_zyx(*euler_zyx[i])
                R_motive = M.T @ R_FRD2NED @ M
                q = quat_xyzw_from_wxyz(quat_from_matrix(R_motive))
                p = M.T @ np.asarray(p_G[i], float)
            else:
                q, p = np.array([0.0, 0.0, 0.0, 1.0]), np.array([1.0, 0.0, 2.0])
            row += [f"{v:.9f}" for v in q] + [f"{v:.9f}" for v in p] + ["0.000150"]
        lines.append(",".join(row))
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)
