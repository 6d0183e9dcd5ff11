"""ArduPilot DataFlash ``.bin`` logs, read with pymavlink's :class:`DFReader_binary`.

Read:

- the estimate from ``XKF1`` (EKF3, core ``C`` = 0), else ``NKF1`` (EKF2), else ``EKF1``
  (EKF of ArduPilot 3.3 and earlier): ``PN, PE, PD`` (m), ``VN, VE, VD`` (m/s), ``Roll,
  Pitch, Yaw`` (deg -> rad, yaw wrapped to (-pi, pi]);
- the position controller's targets from ``PSCN``, ``PSCE``, ``PSCD`` (ArduCopter 4.2+:
  ``TPx`` target position, ``TVx`` target velocity, ``TAx`` target acceleration, NED metres),
  or from the older ``PSC`` (``TPX, TPY, TVX, TVY, TAX, TAY``, NE metres) with ``PSCZ``
  (``TPZ, TVZ, TAZ`` positive up, negated here to NED down);
- mode changes from ``MODE`` (``ModeNum`` named by the mode table of the vehicle the log's
  firmware banner ``MSG`` or ``VER.BU`` names, see :mod:`aeroroof.analysis.logs.modes`);
- whether an EKF origin was set (``ORGN`` records), for the message when the position never
  moves while the velocity does (:func:`aeroroof.analysis.logs.validity.frozen_position`).

Time is ``TimeUS`` (us since boot) in seconds or, in logs of ArduPilot before 3.4 whose
messages carry ``TimeMS`` (ms since boot) instead, ``TimeMS`` in seconds; a record with
neither (``MODE`` of ArduCopter 3.2) takes the time of the record before it. In ``GPS``
records of those releases ``TimeMS`` is the GPS time of week and ``T`` the boot time.

Every message must follow the previous one byte for byte: bytes that are not DataFlash
messages, or a last message cut short, are an error (``strict``) or a note.
"""

from __future__ import annotations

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
from aeroroof.analysis.logs.modes import (
    Vehicle,
    ardupilot_mode_name,
    vehicle_from_banner,
    vehicle_from_build_type,
)
from aeroroof.analysis.logs.validity import frozen_position
from aeroroof.units import S_PER_MS, S_PER_US

__all__ = ["read_dataflash"]

DF_HEAD1, DF_HEAD2 = 0xA3, 0x95
DF_HEADER_LEN = 3
EKF_TYPES = ("XKF1", "NKF1", "EKF1")
PRIMARY_CORE = 0
_SP_NEW = {"PSCN": ("x", "TPN", "TVN", "TAN"), "PSCE": ("y", "TPE", "TVE", "TAE"),
           "PSCD": ("z", "TPD", "TVD", "TAD")}  # fmt: skip


def _time_s(m, last: float) -> float:
    """Boot time of a record (s): ``TimeUS``, else ``TimeMS`` (before 3.4), else ``last``."""
    us = getattr(m, "TimeUS", None)
    if us is not None:
        return float(us) * S_PER_US
    if getattr(m, "Week", None) is not None:
        # GPS of ArduPilot 3.2/3.3: TimeMS is the GPS time of week, T the boot time (ms)
        boot = getattr(m, "T", None)
        return float(boot) * S_PER_MS if boot is not None else last
    ms = getattr(m, "TimeMS", None)
    return float(ms) * S_PER_MS if ms is not None else last


def _open(path: Path):
    from pymavlink import DFReader

    with quiet():
        try:
            return DFReader.DFReader_binary(str(path), zero_time_base=True)
        # DFReader raises bare Exception for an unknown format character in a FMT record,
        # struct.error / IndexError / ValueError on garbage: all mean "not a valid log".
        except Exception as err:
            raise LogError(f"{path}: not a readable DataFlash log: {err}") from None


def read_dataflash(path: Path, strict: bool = True) -> FlightLog:
    """Read an ArduPilot DataFlash ``.bin`` log into a :class:`FlightLog`.

    Parameters
    ----------
    path
        The log.
    strict
        True: bytes between messages or a cut-off last message raise :class:`LogError`.
        False: they are skipped and reported in ``notes``.
    """
    path = Path(path)
    size = check_file(path, "DataFlash log")
    reader = _open(path)
    rows: dict[str, list[list[float]]] = {}
    cols: dict[str, list[str]] = {}
    modes: list[tuple[float, int]] = []
    vehicle: Vehicle | None = None
    n_origin = 0
    t_last = 0.0
    skipped_at: list[tuple[int, int]] = []
    n_msgs = 0
    with quiet():
        try:
            while True:
                start = reader.offset
                m = reader.recv_msg()
                if m is None:
                    break
                n_msgs += 1
                begin = reader.offset - m.fmt.len
                if begin != start:
                    skipped_at.append((start, begin - start))
                name = m.get_type()
                t_last = _time_s(m, t_last)
                if name == "MODE":
                    modes.append((t_last, int(m.ModeNum)))
                elif name == "MSG" and vehicle is None:
                    vehicle = vehicle_from_banner(str(getattr(m, "Message", "")))
                elif name == "VER" and vehicle is None:
                    vehicle = vehicle_from_build_type(int(getattr(m, "BU", 0)))
                elif name == "ORGN":
                    n_origin += 1
                elif name in EKF_TYPES or name in _SP_NEW or name in ("PSC", "PSCZ"):
                    if name in EKF_TYPES and getattr(m, "C", PRIMARY_CORE) != PRIMARY_CORE:
                        continue
                    cols.setdefault(name, ["t", *m.get_fieldnames()])
                    rows.setdefault(name, []).append(
                        [t_last, *(float(getattr(m, c)) for c in cols[name][1:])]
                    )
        except Exception as err:
            raise LogError(
                f"{path}: DataFlash log corrupt near byte {reader.offset}: {err}"
            ) from None
    notes = []
    if n_msgs == 0:
        raise LogError(f"{path}: no DataFlash messages found ({size} bytes): not a .bin log?")
    tail = size - reader.offset
    cut = _cut_message(reader, size)
    problems = []
    if skipped_at:
        off, n = skipped_at[0]
        problems.append(
            f"{sum(k for _, k in skipped_at)} bytes that are not DataFlash messages "
            f"({len(skipped_at)} places, first at byte {off}, {n} bytes)"
        )
    if cut is not None:
        problems.append(cut)
    elif tail > DF_HEADER_LEN - 1:
        problems.append(f"{tail} trailing bytes after the last message")
    if problems and strict:
        raise LogError(f"{path}: corrupt DataFlash log: " + "; ".join(problems))
    notes += problems

    est_type = next((k for k in EKF_TYPES if rows.get(k)), None)
    if est_type is None:
        raise LogError(
            f"{path}: no EKF estimate (XKF1, NKF1 or EKF1 messages) among {n_msgs} messages"
        )
    est = _table(rows[est_type], cols[est_type])
    est_stream = Stream(est["t"], {
        "est_x": est["PN"], "est_y": est["PE"], "est_z": est["PD"],
        "est_vx": est["VN"], "est_vy": est["VE"], "est_vz": est["VD"],
        "est_roll": np.radians(est["Roll"]), "est_pitch": np.radians(est["Pitch"]),
        "est_yaw": np.angle(np.exp(1j * np.radians(est["Yaw"]))),
    })  # fmt: skip
    sp_streams = _setpoint_streams(rows, cols)
    if not sp_streams:
        notes.append("no position-controller targets (PSCN/PSCE/PSCD or PSC/PSCZ): no sp_*")
    hint = ("although the log has an ORGN (EKF origin) record" if n_origin
            else "no ORGN (EKF origin) record in the log")  # fmt: skip
    est_stream = frozen_position(path, est_stream, f"{est_type}.PN, PE", hint, notes)
    tel = assemble(path, est_stream, [(s, Interp.HOLD) for s in sp_streams], f"{est_type} samples")
    if modes and vehicle is None:
        notes.append("no firmware banner (MSG) or VER record: vehicle unknown, modes by number")
    events: list[ModeEvent] = [
        {"t": tm, "kind": "mode", "mode": ardupilot_mode_name(vehicle, num), "mode_num": num}
        for tm, num in modes
    ]
    meta: dict[str, float | str] = {"estimate": est_type, "messages": n_msgs}
    meta["vehicle"] = vehicle.value if vehicle is not None else "unknown"
    return FlightLog(path, LogFormat.DATAFLASH, tel, tuple(events), tuple(notes), meta)


def _cut_message(reader, size: int) -> str | None:
    """Describe a last message cut short, or None when the log ends on a message boundary."""
    off = reader.offset
    data = reader.data_map
    # DFReader leaves its offset just past the header of a message it could not finish.
    hdr = off - DF_HEADER_LEN
    if hdr >= 0 and data[hdr] == DF_HEAD1 and data[hdr + 1] == DF_HEAD2:
        fmt = reader.formats.get(data[hdr + 2])
        if fmt is not None and size - hdr < fmt.len:
            return (
                f"file cut in the middle of a {fmt.name} message at byte {hdr} "
                f"({size - hdr} of {fmt.len} bytes present)"
            )
    return None


def _table(rows: list[list[float]], names: list[str]) -> dict[str, np.ndarray]:
    a = np.asarray(rows, float)
    return {n: a[:, i] for i, n in enumerate(names)}


def _setpoint_streams(
    rows: dict[str, list[list[float]]], cols: dict[str, list[str]]
) -> list[Stream]:
    out = []
    if all(rows.get(k) for k in _SP_NEW):
        for name, (axis, tp, tv, ta) in _SP_NEW.items():
            d = _table(rows[name], cols[name])
            sp = {f"sp_{axis}": d[tp], f"sp_v{axis}": d[tv], f"sp_a{axis}": d[ta]}
            out.append(Stream(d["t"], sp))
    elif rows.get("PSC") and rows.get("PSCZ"):
        d = _table(rows["PSC"], cols["PSC"])
        out.append(Stream(d["t"], {
            "sp_x": d["TPX"], "sp_y": d["TPY"], "sp_vx": d["TVX"], "sp_vy": d["TVY"],
            "sp_ax": d["TAX"], "sp_ay": d["TAY"]}))  # fmt: skip
        z = _table(rows["PSCZ"], cols["PSCZ"])
        # PSCZ is positive up (NEU) in the releases that log PSC.
        out.append(Stream(z["t"],
                          {"sp_z": -z["TPZ"], "sp_vz": -z["TVZ"], "sp_az": -z["TAZ"]}))  # fmt: skip
    return out
