"""MAVLink telemetry logs (``.tlog``, as MAVProxy, Mission Planner and QGC record them).

A tlog is a sequence of records: an 8-byte big-endian UNIX time in microseconds, then one
MAVLink 1 or 2 packet. Records are framed here and each packet is decoded and its CRC checked
with pymavlink's ArduPilot dialect, so a file cut short or with damaged bytes is found at the
byte where it goes wrong.

Read (from the vehicle, the first system that sends LOCAL_POSITION_NED):

- the estimate from LOCAL_POSITION_NED (NED m, m/s) and ATTITUDE (rad), on the vehicle's
  ``time_boot_ms``;
- setpoints from POSITION_TARGET_LOCAL_NED (what the autopilot reports as its target) or,
  when the vehicle sends none, from SET_POSITION_TARGET_LOCAL_NED sent to it (what the
  ground station commanded); only MAV_FRAME_LOCAL_NED (1); fields the ``type_mask`` marks
  as ignored are NaN;
- mode changes from the vehicle's HEARTBEAT ``custom_mode`` (named with pymavlink's mode
  tables for the vehicle type the HEARTBEAT gives: copter, plane, rover, sub; PX4 modes for
  MAV_AUTOPILOT_PX4);
- whether the position had a solution: EKF_STATUS_REPORT ``flags`` (ArduPilot) with neither
  EKF_POS_HORIZ_REL nor EKF_POS_HORIZ_ABS, or with EKF_CONST_POS_MODE, mark the horizontal
  position invalid until the next report; GPS_GLOBAL_ORIGIN tells whether an origin was set
  (see :mod:`aeroroof.analysis.logs.validity`).

Messages without ``time_boot_ms`` (HEARTBEAT, commands sent by the ground station) are put
on the boot clock through the tlog timestamps: ``t_boot = t_tlog - median(t_tlog -
time_boot_ms)`` over the vehicle's position messages.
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
)
from aeroroof.analysis.logs.validity import apply_valid_flags, frozen_position
from aeroroof.units import S_PER_MS, S_PER_US

__all__ = ["read_tlog"]

TIMESTAMP_LEN = 8
MAGIC_V1, MAGIC_V2 = 0xFE, 0xFD
V1_OVERHEAD = 8  # magic, len, seq, sys, comp, msgid + 2 CRC
V2_OVERHEAD = 12  # magic, len, incompat, compat, seq, sys, comp, msgid[3] + 2 CRC
SIGNATURE_LEN = 13
IFLAG_SIGNED = 0x01
MAV_FRAME_LOCAL_NED = 1
MAV_AUTOPILOT_INVALID = 8
MAV_TYPE_GCS = 6
EKF_POS_HORIZ_REL, EKF_POS_HORIZ_ABS, EKF_CONST_POS_MODE = 8, 16, 128
"""EKF_STATUS_FLAGS bits of EKF_STATUS_REPORT."""
# POSITION_TARGET type_mask bits (set = ignore)
_MASK_BITS = {"x": 0, "y": 1, "z": 2, "vx": 3, "vy": 4, "vz": 5, "ax": 6, "ay": 7, "az": 8,
              "yaw": 10}  # fmt: skip
_TARGET_FIELDS = {"x": "x", "y": "y", "z": "z", "vx": "vx", "vy": "vy", "vz": "vz",
                  "ax": "afx", "ay": "afy", "az": "afz", "yaw": "yaw"}  # fmt: skip


def _packet_len(data: bytes, pos: int) -> int | None:
    """Length of the MAVLink packet starting at ``pos``, or None when no start byte is there."""
    magic = data[pos]
    if magic == MAGIC_V2 and pos + 2 < len(data):
        sig = SIGNATURE_LEN if data[pos + 2] & IFLAG_SIGNED else 0
        return V2_OVERHEAD + data[pos + 1] + sig
    if magic == MAGIC_V1 and pos + 1 < len(data):
        return V1_OVERHEAD + data[pos + 1]
    return None


def _records(path: Path, data: bytes, strict: bool) -> tuple[list, list[str]]:
    """Decode the tlog's ``(t_tlog_s, message)`` records, with notes on what was skipped."""
    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    mav = mavlink.MAVLink(None)
    out: list = []
    notes: list[str] = []
    bad: list[tuple[int, str]] = []
    unknown: set[int] = set()
    pos, size = 0, len(data)
    while pos < size:
        if size - pos < TIMESTAMP_LEN + 1:
            problem = f"file cut in a record at byte {pos} ({size - pos} bytes left)"
            if strict:
                raise LogError(f"{path}: corrupt tlog: {problem}")
            notes.append(problem)
            break
        (t_us,) = struct.unpack_from(">Q", data, pos)
        n = _packet_len(data, pos + TIMESTAMP_LEN)
        if n is None:
            why = (f"byte {pos + TIMESTAMP_LEN}: no MAVLink start byte (0xFD/0xFE) after the "
                   f"timestamp, got 0x{data[pos + TIMESTAMP_LEN]:02x}")  # fmt: skip
            if not out and pos == 0:
                raise LogError(f"{path}: not a MAVLink tlog: {why}")
            if strict:
                raise LogError(f"{path}: corrupt tlog: {why}")
            bad.append((pos, why))
            pos += 1
            continue
        end = pos + TIMESTAMP_LEN + n
        if end > size:
            problem = (f"file cut in the middle of a MAVLink packet at byte {pos + TIMESTAMP_LEN}"
                       f" ({size - pos - TIMESTAMP_LEN} of {n} bytes present)")  # fmt: skip
            if strict:
                raise LogError(f"{path}: corrupt tlog: {problem}")
            notes.append(problem)
            break
        try:
            msg = mav.decode(bytearray(data[pos + TIMESTAMP_LEN : end]))
        except mavlink.MAVError as err:
            why = f"byte {pos + TIMESTAMP_LEN}: {err}"
            if strict:
                raise LogError(f"{path}: corrupt tlog: {why}") from None
            bad.append((pos, why))
            pos += 1
            continue
        if isinstance(msg, mavlink.MAVLink_unknown):
            unknown.add(msg.get_msgId())
        else:
            out.append((t_us * S_PER_US, msg))
        pos = end
    if bad:
        notes.append(f"skipped {len(bad)} damaged bytes/packets, first at {bad[0][1]}")
    if unknown:
        notes.append(f"ignored message ids not in the ArduPilot dialect: {sorted(unknown)}")
    return out, notes


def _mode_name(hb) -> str:
    from pymavlink import mavutil

    return mavutil.mode_string_v10(hb)


def read_tlog(path: Path, strict: bool = True) -> FlightLog:
    """Read a MAVLink ``.tlog`` into a :class:`FlightLog` (see the module docstring).

    Parameters
    ----------
    strict
        True: a damaged packet or a file cut short raises :class:`LogError`; False: damaged
        bytes are skipped (resynchronising on the next good packet) and reported in ``notes``.
    """
    path = Path(path)
    check_file(path, "MAVLink tlog")
    try:
        data = path.read_bytes()
    except OSError as err:
        raise LogError(f"{path}: cannot read: {err.strerror}") from None
    records, notes = _records(path, data, strict)
    if not records:
        raise LogError(f"{path}: no MAVLink packets found ({len(data)} bytes): not a tlog?")
    vehicle = next((m.get_srcSystem() for _, m in records
                    if m.get_type() == "LOCAL_POSITION_NED"), None)  # fmt: skip
    if vehicle is None:
        kinds = sorted({m.get_type() for _, m in records})
        raise LogError(
            f"{path}: no LOCAL_POSITION_NED (the vehicle's position estimate) among "
            f"{len(records)} packets ({', '.join(kinds[:8])}{', ...' if len(kinds) > 8 else ''})"
        )
    pos_rows, att_rows, tgt_rows, set_rows, hb, ekf = [], [], [], [], [], []
    n_origin = 0
    lag = []
    for t_log, m in records:
        kind = m.get_type()
        src = m.get_srcSystem()
        if kind == "SET_POSITION_TARGET_LOCAL_NED" and m.target_system in (vehicle, 0):
            set_rows.append((t_log, m))
            continue
        if src != vehicle:
            continue
        if kind == "LOCAL_POSITION_NED":
            pos_rows.append([m.time_boot_ms * S_PER_MS, m.x, m.y, m.z, m.vx, m.vy, m.vz])
            lag.append((t_log, m.time_boot_ms * S_PER_MS))
        elif kind == "ATTITUDE":
            att_rows.append([m.time_boot_ms * S_PER_MS, m.roll, m.pitch, m.yaw])
        elif kind == "POSITION_TARGET_LOCAL_NED":
            tgt_rows.append((m.time_boot_ms * S_PER_MS, m))
        elif kind == "EKF_STATUS_REPORT":
            ekf.append((t_log, int(m.flags)))
        elif kind == "GPS_GLOBAL_ORIGIN":
            n_origin += 1
        elif (
            kind == "HEARTBEAT" and m.autopilot != MAV_AUTOPILOT_INVALID and m.type != MAV_TYPE_GCS
        ):
            hb.append((t_log, m))
    to_boot = _LogToBoot(np.asarray(lag, float))
    p = np.asarray(pos_rows, float)
    est = Stream(p[:, 0], {f"est_{k}": p[:, i + 1]
                           for i, k in enumerate(("x", "y", "z", "vx", "vy", "vz"))})  # fmt: skip
    if ekf:
        flag = _horizontal_flag(est.t, ekf, to_boot)
        est = Stream(est.t, apply_valid_flags(path, est.t, est.columns, [flag], notes))
    hint = ("although the vehicle sent GPS_GLOBAL_ORIGIN" if n_origin
            else "no GPS_GLOBAL_ORIGIN (EKF origin) in the tlog")  # fmt: skip
    est = frozen_position(path, est, "LOCAL_POSITION_NED.x, y", hint, notes)
    others: list[tuple[Stream, Interp]] = []
    if att_rows:
        a = np.asarray(att_rows, float)
        others.append((Stream(a[:, 0], {"est_roll": a[:, 1], "est_pitch": a[:, 2],
                                        "est_yaw": a[:, 3]}), Interp.LINEAR))  # fmt: skip
    else:
        notes.append("no ATTITUDE messages: no est_roll/pitch/yaw")
    if tgt_rows:
        sp, skipped = _targets(tgt_rows)
        source = "POSITION_TARGET_LOCAL_NED"
    else:
        sp, skipped = _targets([(to_boot(t), m) for t, m in set_rows])
        source = "SET_POSITION_TARGET_LOCAL_NED"
    if skipped:
        notes.append(f"{skipped} {source} not in MAV_FRAME_LOCAL_NED ignored")
    if sp is not None:
        others.append((sp, Interp.HOLD))
    else:
        notes.append("no position targets in MAV_FRAME_LOCAL_NED: no sp_*")
    tel = assemble(path, est, others, "LOCAL_POSITION_NED samples")
    events: list[ModeEvent] = []
    last = None
    for t_log, m in hb:
        name = _mode_name(m)
        if name != last:
            events.append({"t": to_boot(t_log), "kind": "mode", "mode": name,
                           "mode_num": int(m.custom_mode)})  # fmt: skip
            last = name
    meta = {
        "packets": len(records),
        "boot_unix_time_s": -to_boot.offset / to_boot.rate,
        "vehicle_clock_rate": to_boot.rate,
        "setpoints": source,
    }
    return FlightLog(path, LogFormat.TLOG, tel, tuple(events), tuple(notes), meta)


def _horizontal_flag(t: np.ndarray, ekf: list[tuple[float, int]], to_boot) -> tuple:
    """``(field, valid, columns)`` for :func:`apply_valid_flags` from EKF_STATUS_REPORTs.

    Each report holds until the next one; the first also holds before it.
    """
    t_rep = np.array([to_boot(tl) for tl, _ in ekf])
    flags = np.array([f for _, f in ekf])
    ok = ((flags & (EKF_POS_HORIZ_REL | EKF_POS_HORIZ_ABS)) != 0) & (
        (flags & EKF_CONST_POS_MODE) == 0
    )
    idx = np.searchsorted(t_rep, t, side="right") - 1
    valid = ok[np.clip(idx, 0, None)]
    what = "EKF_STATUS_REPORT.flags lack EKF_POS_HORIZ_REL/ABS or set EKF_CONST_POS_MODE"
    return (what, valid, ("est_x", "est_y"))


class _LogToBoot:
    """Map the tlog's wall-clock stamps (s) to the vehicle's boot clock (s).

    A least-squares line through (stamp, time_boot_ms) of the vehicle's position messages, so
    a vehicle clock running faster than the wall (a simulator at N x real time) or drifting is
    followed. With one sample (or a constant stamp) the rate is 1 and only the offset is
    fitted.
    """

    def __init__(self, pairs: np.ndarray) -> None:
        t_log, t_boot = pairs[:, 0], pairs[:, 1]
        if len(pairs) >= 2 and np.ptp(t_log) > 0.0:
            self.rate, self.offset = (float(c) for c in np.polyfit(t_log, t_boot, 1))
        else:
            self.rate, self.offset = 1.0, float(np.median(t_boot - t_log))

    def __call__(self, t_log: float) -> float:
        return self.rate * t_log + self.offset


def _targets(rows: list) -> tuple[Stream | None, int]:
    """Setpoint stream from position-target messages ``(t_boot_s, msg)``; count of skipped."""
    ts, cols = [], {f"sp_{k}": [] for k in _TARGET_FIELDS}
    skipped = 0
    for t, m in rows:
        if m.coordinate_frame != MAV_FRAME_LOCAL_NED:
            skipped += 1
            continue
        ts.append(t)
        for k, f in _TARGET_FIELDS.items():
            ignored = m.type_mask & (1 << _MASK_BITS[k])
            cols[f"sp_{k}"].append(np.nan if ignored else float(getattr(m, f)))
    if not ts:
        return None, skipped
    return Stream(np.asarray(ts), {k: np.asarray(v) for k, v in cols.items()}), skipped
