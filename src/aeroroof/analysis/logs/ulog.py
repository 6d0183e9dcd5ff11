"""PX4 ULog files (``.ulg``), read with pyulog.

Read:

- the estimate from ``vehicle_local_position`` (``x, y, z`` NED m, ``vx, vy, vz`` m/s), with
  the samples its ``xy_valid``, ``z_valid``, ``v_xy_valid``, ``v_z_valid`` flags mark invalid
  set to NaN (all invalid: refused, see :mod:`aeroroof.analysis.logs.validity`), and
  ``vehicle_attitude`` (``q[0..3]`` = w, x, y, z, body FRD to NED) as ZYX Euler angles;
- setpoints from ``trajectory_setpoint`` (PX4 1.14+: ``position[3]``, ``velocity[3]``,
  ``acceleration[3]``, ``yaw``) or the older ``vehicle_local_position_setpoint`` (``x, y, z,
  vx, vy, vz, acceleration[3], yaw``); PX4 writes NaN for unused fields, kept as NaN;
- navigation-state changes from ``vehicle_status.nav_state`` as mode events.

Time is the ``timestamp`` field (us since boot) in seconds. The message framing is checked
here before pyulog parses the file, because pyulog stops quietly at a message cut short.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from aeroroof.analysis.logs.model import (
    FlightLog,
    Interp,
    LogError,
    LogFormat,
    ModeEvent,
    Stream,
    assemble,
    check_file,
    quiet,
)
from aeroroof.analysis.logs.validity import apply_valid_flags, frozen_position
from aeroroof.geometry.rotations import euler_zyx_from_quat
from aeroroof.units import S_PER_US

__all__ = ["NAV_STATE_NAMES", "read_ulog"]

ULOG_MAGIC = b"ULog\x01\x12\x35"
ULOG_HEADER_LEN = 16
MSG_HEADER_LEN = 3
NAV_STATE_NAMES = {
    0: "MANUAL", 1: "ALTCTL", 2: "POSCTL", 3: "AUTO_MISSION", 4: "AUTO_LOITER", 5: "AUTO_RTL",
    6: "POSITION_SLOW", 8: "ALTITUDE_CRUISE", 10: "ACRO", 12: "DESCEND", 13: "TERMINATION",
    14: "OFFBOARD", 15: "STAB",
    17: "AUTO_TAKEOFF", 18: "AUTO_LAND", 19: "AUTO_FOLLOW_TARGET", 20: "AUTO_PRECLAND",
    21: "ORBIT", 22: "AUTO_VTOL_TAKEOFF",
    **{22 + k: f"EXTERNAL{k}" for k in range(1, 9)},
}  # fmt: skip
"""PX4 ``vehicle_status.nav_state`` values (PX4 1.13+ numbering; 6 POSITION_SLOW, 8
ALTITUDE_CRUISE and 23-30 EXTERNAL1-8 in the releases that added them)."""
VALID_FLAGS = {"xy_valid": ("est_x", "est_y"), "z_valid": ("est_z",),
               "v_xy_valid": ("est_vx", "est_vy"), "v_z_valid": ("est_vz",)}  # fmt: skip
"""``vehicle_local_position`` validity flags and the estimate columns each one covers."""


def _check_framing(path: Path, data: bytes) -> None:
    """Walk the ULog messages; :class:`LogError` at a bad header or a message cut short."""
    if len(data) < ULOG_HEADER_LEN or data[: len(ULOG_MAGIC)] != ULOG_MAGIC:
        raise LogError(
            f"{path}: not a ULog file: expected the 'ULog' magic bytes "
            f"{ULOG_MAGIC!r} at the start, got {bytes(data[: len(ULOG_MAGIC)])!r}"
        )
    pos, size = ULOG_HEADER_LEN, len(data)
    while pos < size:
        if size - pos < MSG_HEADER_LEN:
            raise LogError(f"{path}: corrupt ULog: file cut in a message header at byte {pos}")
        msg_size, msg_type = struct.unpack_from("<HB", data, pos)
        if msg_type == 0 or not chr(msg_type).isalpha():
            raise LogError(
                f"{path}: corrupt ULog: byte {pos}: invalid message type 0x{msg_type:02x}"
            )
        end = pos + MSG_HEADER_LEN + msg_size
        if end > size:
            raise LogError(
                f"{path}: corrupt ULog: file cut in the middle of a '{chr(msg_type)}' message "
                f"at byte {pos} ({size - pos} of {msg_size + MSG_HEADER_LEN} bytes present)"
            )
        pos = end


def _dataset(ulog, name: str):
    for d in ulog.data_list:
        if d.name == name and d.multi_id == 0:
            return d.data
    return None


def read_ulog(path: Path, strict: bool = True) -> FlightLog:
    """Read a PX4 ``.ulg`` into a :class:`FlightLog` (see the module docstring).

    Parameters
    ----------
    strict
        True: a message cut short, an invalid message header or data pyulog flags as corrupt
        raises :class:`LogError`; False: pyulog reads what it can and the problem is a note.
    """
    from pyulog import ULog
    from pyulog.exceptions import ULogException

    path = Path(path)
    check_file(path, "ULog file")
    try:
        data = path.read_bytes()
    except OSError as err:
        raise LogError(f"{path}: cannot read: {err.strerror}") from None
    notes: list[str] = []
    try:
        _check_framing(path, data)
    except LogError as err:
        if strict or not data.startswith(ULOG_MAGIC):
            raise
        notes.append(str(err).removeprefix(f"{path}: "))
    with quiet() as printed:
        try:
            ulog = ULog(str(path))
        except ULogException as err:
            raise LogError(f"{path}: not a readable ULog file: {err}") from None
        # pyulog raises these from struct/index/format parsing of damaged definitions
        except (struct.error, IndexError, KeyError, ValueError, UnicodeDecodeError) as err:
            raise LogError(f"{path}: corrupt ULog definitions: {err}") from None
    if ulog.file_corruption:
        said = printed.getvalue().strip().splitlines()
        why = said[0] if said else "pyulog detected corrupt data"
        if strict:
            raise LogError(f"{path}: corrupt ULog: {why}")
        notes.append(why)
    pos = _dataset(ulog, "vehicle_local_position")
    if pos is None:
        topics = sorted({d.name for d in ulog.data_list})
        raise LogError(
            f"{path}: no vehicle_local_position data (topics: {', '.join(topics) or 'none'})"
        )
    t_pos = pos["timestamp"] * S_PER_US
    cols = {"est_x": pos["x"], "est_y": pos["y"], "est_z": pos["z"],
            "est_vx": pos["vx"], "est_vy": pos["vy"], "est_vz": pos["vz"]}  # fmt: skip
    flags = [(f"vehicle_local_position.{flag} is 0 (invalid)", pos[flag] != 0, names)
             for flag, names in VALID_FLAGS.items() if flag in pos]  # fmt: skip
    cols = apply_valid_flags(path, t_pos, cols, flags, notes)
    est = frozen_position(
        path, Stream(t_pos, cols), "vehicle_local_position.x, y", "although xy_valid is set", notes
    )
    others: list[tuple[Stream, Interp]] = []
    att = _dataset(ulog, "vehicle_attitude")
    if att is not None:
        q = np.column_stack([att[f"q[{i}]"] for i in range(4)]).astype(float)
        # q is a stack (N, 4), so the angles are arrays of shape (N,); asarray says so to ty
        yaw, pitch, roll = (np.asarray(a) for a in euler_zyx_from_quat(q))
        others.append((Stream(att["timestamp"] * S_PER_US,
                              {"est_roll": roll, "est_pitch": pitch, "est_yaw": yaw}),
                       Interp.LINEAR))  # fmt: skip
    else:
        notes.append("no vehicle_attitude: no est_roll/pitch/yaw")
    sp = _setpoints(ulog)
    if sp is not None:
        others.append((sp, Interp.HOLD))
    else:
        notes.append("no trajectory_setpoint or vehicle_local_position_setpoint: no sp_*")
    tel = assemble(path, est, others, "vehicle_local_position samples")
    events: list[ModeEvent] = []
    status = _dataset(ulog, "vehicle_status")
    if status is not None:
        last = None
        for ts, nav in zip(status["timestamp"], status["nav_state"], strict=True):
            if nav != last:
                events.append({"t": float(ts) * S_PER_US, "kind": "mode",
                               "mode": NAV_STATE_NAMES.get(int(nav), f"NAV_STATE_{int(nav)}"),
                               "mode_num": int(nav)})  # fmt: skip
                last = nav
    meta = {"topics": ",".join(sorted({d.name for d in ulog.data_list}))}
    return FlightLog(path, LogFormat.ULOG, tel, tuple(events), tuple(notes), meta)


def _setpoints(ulog) -> Stream | None:
    ts = _dataset(ulog, "trajectory_setpoint")
    if ts is not None:
        cols = {f"sp_{k}": ts[f"{field}[{i}]"] for field, ks in
                (("position", "xyz"), ("velocity", ("vx", "vy", "vz")),
                 ("acceleration", ("ax", "ay", "az"))) for i, k in enumerate(ks)}  # fmt: skip
        cols["sp_yaw"] = ts["yaw"]
        return Stream(ts["timestamp"] * S_PER_US, cols)
    old = _dataset(ulog, "vehicle_local_position_setpoint")
    if old is not None:
        cols = {f"sp_{k}": old[k] for k in ("x", "y", "z", "vx", "vy", "vz", "yaw")}
        cols.update({f"sp_a{a}": old[f"acceleration[{i}]"] for i, a in enumerate("xyz")})
        return Stream(old["timestamp"] * S_PER_US, cols)
    return None
