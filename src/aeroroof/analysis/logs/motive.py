"""OptiTrack Motive CSV exports: one rigid body's pose, converted to NED, aligned to a log.

Layout read (Motive CSV format versions 1.2x and 1.3x, "Header Information" on)::

    Format Version,1.23,Take Name,...,Rotation Type,Quaternion,Length Units,Meters,...
    <blank>
    ,Type,Rigid Body,Rigid Body,...,Marker,...
    ,Name,octo,octo,...
    ,ID,1,1,...
    ,Parent,...            (only in newer versions)
    ,,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error,...
    Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,,...
    0,0.000000,...

Only the columns of the chosen rigid body (``Type`` = ``Rigid Body``, ``Name`` = the body)
are used: rotation quaternion X, Y, Z, W (scalar last) and position X, Y, Z. Frames where the
body was not tracked (empty cells) are dropped. ``Length Units`` Millimeters/Centimeters are
scaled to metres.

Frames. Motive's world is right-handed and Y-up by default: X and Z span the ground plane
(Z along the calibration square's long leg), Y points up. We take Motive +X as North, so with
Down = -Y right-handedness gives East = +Z::

    p_NED = M p_motive,   M = [[1, 0, 0], [0, 0, 1], [0, -1, 0]]

For a Z-up export (Motive's "Up Axis: Z" option) X stays North, Z up gives Down = -Z and
East = -Y: ``M = diag(1, -1, -1)``. The rigid body's local axes are Motive's axes at the
moment the body was created, so a body created with the vehicle level and its nose along
Motive +X has the same M between its local axes and FRD, and the body's attitude in NED is
``R_FRD2NED = M R_motive M^T`` with ``R_motive`` the rotation of the exported quaternion.
Set the Motive ground-plane origin at the take-off point (the ground frame G of the mission),
or give the roof pose in the mission in these mocap axes.

Velocities are not exported by Motive: they are central differences of the positions.

Time alignment. Motive's ``Time (Seconds)`` starts at the take; the autopilot's clock starts
at boot. ``t_log = t_mocap + offset``: the offset is either given, or estimated as the one
that best superposes the motion-capture path on the autopilot's estimated path up to a
constant translation (least squares over a coarse then a fine grid of offsets, refined by a
parabola through the best three). This works because on the paper's setup the estimate
follows the motion capture (ExternalNav); the residual RMS is reported so that a poor fit
is visible.

An alignment is only accepted when it rests on enough data and the two paths match:

- the overlap of the take and the log at the offset spans at least
  :data:`MIN_ALIGN_SPAN_S` (5 s) with at least :data:`MIN_ALIGN_SAMPLES` (50) estimate
  samples in it, so that a fit through a couple of samples (always near zero) is not taken;
- the estimate moves: its RMS distance from its mean over the overlap is at least
  :data:`MIN_ALIGN_MOTION_M` (0.1 m), else there is nothing to align on (a hover) and the
  offset must be given;
- the residual RMS is at most :data:`MAX_ALIGN_RESIDUAL_RATIO` (0.25) of that motion and the
  correlation of the two centred paths is at least :data:`MIN_ALIGN_CORRELATION` (0.9); an
  unrelated take, another rigid body or a take in other axes fails both.

A given offset needs the same overlap (span and samples), not the match.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aeroroof.analysis.logs.model import LogError, check_file
from aeroroof.geometry.rotations import euler_zyx_from_matrix, matrix_from_quat, quat_wxyz_from_xyzw
from aeroroof.units import CM_PER_M, MM_PER_M

__all__ = [
    "MocapTrack",
    "align_mocap",
    "mocap_columns",
    "ned_from_motive_matrix",
    "read_motive_csv",
]

_UNIT_TO_M = {"meters": 1.0, "centimeters": 1.0 / CM_PER_M, "millimeters": 1.0 / MM_PER_M}
"""Metres per Motive ``Length Units`` (lower case)."""
_HEADER_ROWS = ("type", "name", "id", "parent")
MIN_FRAMES = 2
"""Fewest tracked frames a usable rigid body needs (velocities are differences)."""
COARSE_STEP_S = 0.25
"""Grid step of the first offset search (s)."""
FINE_STEP_S = 0.005
"""Grid step of the refined offset search (s)."""
COARSE_RATE_HZ = 10.0
"""Rate the estimate is thinned to for the coarse search (Hz)."""
MIN_OVERLAP = 0.5
"""Smallest overlap of the two time spans, as a fraction of the shorter, for an offset."""
ALIGN_WARN_RMS_M = 0.05
"""Residual RMS (m) above which the automatic time alignment is reported as poor."""
MIN_ALIGN_SPAN_S = 5.0
"""Shortest overlap (s) of the take and the log that an alignment may rest on."""
MIN_ALIGN_SAMPLES = 50
"""Fewest estimate samples in the overlap that an alignment may rest on."""
MIN_ALIGN_MOTION_M = 0.1
"""Smallest RMS motion (m) of the estimate about its mean over the overlap to align on."""
MAX_ALIGN_RESIDUAL_RATIO = 0.25
"""Largest residual RMS, as a fraction of the estimate's RMS motion, of a matching take."""
MIN_ALIGN_CORRELATION = 0.9
"""Smallest correlation of the centred estimate and mocap paths of a matching take."""


def ned_from_motive_matrix(up_axis: str = "Y") -> np.ndarray:
    """M with ``p_NED = M p_motive`` for a Motive export with ``up_axis`` 'Y' or 'Z' (3, 3)."""
    if up_axis.upper() == "Y":
        return np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    if up_axis.upper() == "Z":
        return np.diag([1.0, -1.0, -1.0])
    raise LogError(f"mocap up axis: got {up_axis!r}: expected 'Y' (Motive default) or 'Z'")


@dataclass(frozen=True)
class MocapTrack:
    """A rigid body's pose from motion capture, in NED.

    Attributes
    ----------
    t
        Motive take time (s), shape (N,).
    p_G
        Position, NED (m), shape (N, 3).
    v_G
        Velocity by central differences, NED (m/s), shape (N, 3).
    ypr
        ZYX Euler angles (yaw, pitch, roll) of FRD in NED (rad), shape (N, 3).
    body
        The rigid body's name; ``source`` the CSV file.
    """

    t: np.ndarray
    p_G: np.ndarray
    v_G: np.ndarray
    ypr: np.ndarray
    body: str
    source: Path


def _rows(path: Path) -> list[list[str]]:
    try:
        with path.open(newline="", encoding="utf-8-sig") as f:
            return list(csv.reader(f))
    except UnicodeDecodeError as err:
        raise LogError(
            f"{path}: not a text CSV (byte {err.start} is not UTF-8): expected a Motive export"
        ) from None
    except csv.Error as err:
        raise LogError(f"{path}: malformed CSV: {err}") from None
    except OSError as err:
        raise LogError(f"{path}: cannot read: {err.strerror}") from None


def read_motive_csv(path: Path, body: str | None = None, up_axis: str = "Y") -> MocapTrack:
    """Read one rigid body of an OptiTrack Motive CSV export (layout in the module docstring).

    Parameters
    ----------
    path
        The CSV file.
    body
        Rigid body name; None takes the only rigid body (an error when there are several).
    up_axis
        'Y' (Motive's default) or 'Z', the export's up axis.
    """
    path = Path(path)
    check_file(path, "Motive CSV")
    rows = _rows(path)
    M = ned_from_motive_matrix(up_axis)
    if not rows or not rows[0] or rows[0][0].strip() != "Format Version":
        first = ",".join(rows[0])[:60] if rows else ""
        raise LogError(
            f"{path}: not a Motive CSV export: the first line should start with "
            f"'Format Version', got {first!r}"
        )
    meta = {rows[0][i].strip(): rows[0][i + 1].strip() for i in range(0, len(rows[0]) - 1, 2)}
    rot_type = meta.get("Rotation Type", "Quaternion")
    if rot_type.lower() != "quaternion":
        raise LogError(
            f"{path}: Rotation Type is {rot_type!r}: export with Rotation Type 'Quaternion'"
        )
    units = meta.get("Length Units", "Meters")
    if units.lower() not in _UNIT_TO_M:
        raise LogError(
            f"{path}: Length Units {units!r}: expected one of Meters, Centimeters, Millimeters"
        )
    scale = _UNIT_TO_M[units.lower()]
    axis_row = next(
        (i for i, r in enumerate(rows[:20])
         if len(r) >= 2 and r[0].strip() == "Frame" and r[1].strip().startswith("Time")),
        None,
    )  # fmt: skip
    if axis_row is None:
        raise LogError(
            f"{path}: no 'Frame,Time (Seconds),...' column header in the first 20 lines: "
            "export with Header Information on"
        )
    labels = {}
    for r in rows[1:axis_row]:
        if len(r) >= 2 and r[1].strip().lower() in _HEADER_ROWS and not r[0].strip():
            labels[r[1].strip().lower()] = r
        elif len(r) >= 3 and not r[0].strip() and not r[1].strip():
            labels["component"] = r
    missing = [k for k in ("type", "name", "component") if k not in labels]
    if missing:
        raise LogError(
            f"{path}: header rows missing: {', '.join(missing)} (expected ',Type,...', "
            "',Name,...' and ',,Rotation,...,Position,...' above the Frame row)"
        )
    types, names, comps, axes = labels["type"], labels["name"], labels["component"], rows[axis_row]
    ncol = len(axes)
    bodies = sorted({names[j] for j in range(2, min(ncol, len(types), len(names)))
                     if types[j].strip() == "Rigid Body"})  # fmt: skip
    if not bodies:
        raise LogError(f"{path}: no rigid body columns (Type 'Rigid Body') in the export")
    if body is None:
        if len(bodies) > 1:
            raise LogError(
                f"{path}: several rigid bodies ({', '.join(bodies)}): choose one by name"
            )
        body = bodies[0]
    if body not in bodies:
        raise LogError(f"{path}: no rigid body named {body!r}; the export has {', '.join(bodies)}")
    idx: dict[tuple[str, str], int] = {}
    for j in range(2, min(ncol, len(types), len(names), len(comps))):
        if types[j].strip() == "Rigid Body" and names[j] == body:
            idx.setdefault((comps[j].strip(), axes[j].strip()), j)
    need = [("Rotation", a) for a in "XYZW"] + [("Position", a) for a in "XYZ"]
    lack = [f"{c} {a}" for c, a in need if (c, a) not in idx]
    if lack:
        raise LogError(f"{path}: rigid body {body!r} lacks columns {', '.join(lack)}")
    cols = [1] + [idx[k] for k in need]
    data = []
    for lineno, r in enumerate(rows[axis_row + 1 :], start=axis_row + 2):
        if not any(c.strip() for c in r):
            continue
        if len(r) <= max(cols):
            raise LogError(
                f"{path}: line {lineno} has {len(r)} cells, expected at least {max(cols) + 1} "
                "(file cut short?)"
            )
        cells = [r[c].strip() for c in cols]
        if any(not c for c in cells[1:]):
            continue  # body not tracked in this frame
        try:
            data.append([float(c) for c in cells])
        except ValueError:
            raise LogError(f"{path}: line {lineno}: non-numeric value in {cells}") from None
    if len(data) < MIN_FRAMES:
        raise LogError(
            f"{path}: rigid body {body!r} tracked in {len(data)} frames, need at least {MIN_FRAMES}"
        )
    a = np.asarray(data)
    t = a[:, 0]
    if np.any(np.diff(t) <= 0):
        k = int(np.flatnonzero(np.diff(t) <= 0)[0])
        raise LogError(f"{path}: time does not increase at frame {k + 1} ({t[k]} -> {t[k + 1]} s)")
    q_xyzw, p_m = a[:, 1:5], a[:, 5:8] * scale
    norms = np.linalg.norm(q_xyzw, axis=1)
    if np.any(norms < 0.5):
        raise LogError(f"{path}: rigid body {body!r} has zero-length quaternions")
    R_motive = matrix_from_quat(quat_wxyz_from_xyzw(q_xyzw))
    R_ned = M @ R_motive @ M.T
    p_G = p_m @ M.T
    v_G = np.gradient(p_G, t, axis=0)
    ypr = np.column_stack(euler_zyx_from_matrix(R_ned))
    return MocapTrack(t=t, p_G=p_G, v_G=v_G, ypr=ypr, body=body, source=path)


def _misfit(t_est: np.ndarray, p_est: np.ndarray, track: MocapTrack, offset: float) -> float:
    """Translation-free RMS distance (m) between the estimate and the shifted mocap path."""
    tm = track.t + offset
    inside = (t_est >= tm[0]) & (t_est <= tm[-1])
    if inside.sum() < MIN_FRAMES or np.ptp(t_est[inside]) < MIN_ALIGN_SPAN_S:
        return np.inf
    te = t_est[inside]
    pm = np.column_stack([np.interp(te, tm, track.p_G[:, k]) for k in range(3)])
    d = p_est[inside] - pm
    d -= d.mean(axis=0)
    return float(np.sqrt((d**2).sum(axis=1).mean()))


def align_mocap(
    t_est: np.ndarray, p_est: np.ndarray, track: MocapTrack
) -> tuple[float, float, np.ndarray]:
    """Estimate the offset (s) with ``t_log = t_mocap + offset`` (see module docstring).

    Parameters
    ----------
    t_est
        Estimate times on the autopilot clock (s), shape (N,).
    p_est
        Estimated positions, NED (m), shape (N, 3); rows with NaN are ignored.

    Returns
    -------
    offset, rms, translation
        The offset (s), the residual RMS at it (m) and the mean ``p_est - p_mocap`` (m, (3,)).

    Raises
    ------
    LogError
        The take or the log spans less than :data:`MIN_ALIGN_SPAN_S`, no offset gives that
        overlap with :data:`MIN_ALIGN_SAMPLES` samples, the estimate moves less than
        :data:`MIN_ALIGN_MOTION_M`, or the paths do not match (residual above
        :data:`MAX_ALIGN_RESIDUAL_RATIO` of the motion or correlation below
        :data:`MIN_ALIGN_CORRELATION`); the message says what was found.
    """
    ok = np.all(np.isfinite(p_est), axis=1)
    t_est, p_est = np.asarray(t_est, float)[ok], np.asarray(p_est, float)[ok]
    if len(t_est) < MIN_FRAMES:
        raise LogError(f"{track.source}: the log has no estimated positions to align mocap to")
    span_e, span_m = t_est[-1] - t_est[0], track.t[-1] - track.t[0]
    for what, span, n in (("mocap take", span_m, len(track.t)), ("log's estimate", span_e,
                                                                   len(t_est))):  # fmt: skip
        if span < MIN_ALIGN_SPAN_S:
            raise LogError(
                f"{track.source}: the {what} spans {span:.2f} s ({n} samples): a time "
                f"alignment needs an overlap of at least {MIN_ALIGN_SPAN_S:g} s and "
                f"{MIN_ALIGN_SAMPLES} samples"
            )
    need = MIN_OVERLAP * min(span_e, span_m)
    lo = t_est[0] - track.t[-1] + need
    hi = t_est[-1] - track.t[0] - need
    if hi < lo:
        lo = hi = t_est[0] - track.t[0]
    step = max(1, round(1.0 / (COARSE_RATE_HZ * max(np.median(np.diff(t_est)), 1e-9))))
    te_c, pe_c = t_est[::step], p_est[::step]
    grid = np.arange(lo, hi + COARSE_STEP_S, COARSE_STEP_S)
    cost = np.array([_misfit(te_c, pe_c, track, o) for o in grid])
    if not np.isfinite(cost).any():
        raise LogError(
            f"{track.source}: no time offset overlaps the take ({span_m:.1f} s) and the log "
            f"({span_e:.1f} s) by {MIN_ALIGN_SPAN_S:g} s or more: cannot align"
        )
    best = float(grid[int(np.argmin(cost))])
    fine = np.arange(best - COARSE_STEP_S, best + COARSE_STEP_S + FINE_STEP_S, FINE_STEP_S)
    cost = np.array([_misfit(t_est, p_est, track, o) for o in fine])
    k = int(np.argmin(cost))
    offset = float(fine[k])
    if 0 < k < len(fine) - 1 and np.all(np.isfinite(cost[k - 1 : k + 2])):
        c0, c1, c2 = cost[k - 1 : k + 2]
        den = c0 - 2 * c1 + c2
        if den > 0:
            offset += 0.5 * FINE_STEP_S * (c0 - c2) / den
    rms = _misfit(t_est, p_est, track, offset)
    tm = track.t + offset
    inside = (t_est >= tm[0]) & (t_est <= tm[-1])
    pm = np.column_stack([np.interp(t_est[inside], tm, track.p_G[:, j]) for j in range(3)])
    translation = (p_est[inside] - pm).mean(axis=0)
    _check_match(track, t_est[inside], p_est[inside], pm, offset, rms)
    return offset, rms, translation


def _check_match(
    track: MocapTrack, te: np.ndarray, pe: np.ndarray, pm: np.ndarray, offset: float, rms: float
) -> None:
    """:class:`LogError` unless the aligned paths overlap enough and match (module docstring)."""
    found = (
        f"after the best shift of {offset:.3f} s the take and the log overlap for "
        f"{np.ptp(te) if len(te) else 0.0:.2f} s ({len(te)} estimate samples)"
    )
    if len(te) < MIN_ALIGN_SAMPLES or np.ptp(te) < MIN_ALIGN_SPAN_S:
        raise LogError(
            f"{track.source}: {found}; an alignment needs at least {MIN_ALIGN_SPAN_S:g} s and "
            f"{MIN_ALIGN_SAMPLES} samples"
        )
    ce, cm = pe - pe.mean(axis=0), pm - pm.mean(axis=0)
    motion = float(np.sqrt((ce**2).sum(axis=1).mean()))
    if motion < MIN_ALIGN_MOTION_M:
        raise LogError(
            f"{track.source}: {found}, in which the estimate moves {motion:.3f} m RMS (less "
            f"than {MIN_ALIGN_MOTION_M:g} m): too little motion to find the time offset; give "
            "it with --mocap-offset"
        )
    den = float(np.sqrt((ce**2).sum() * (cm**2).sum()))
    corr = float((ce * cm).sum() / den) if den > 0 else 0.0
    ratio = rms / motion
    if ratio > MAX_ALIGN_RESIDUAL_RATIO or corr < MIN_ALIGN_CORRELATION:
        raise LogError(
            f"{track.source}: rigid body {track.body!r} does not match the log: {found}, with "
            f"a residual of {rms:.3f} m RMS against {motion:.3f} m RMS motion (ratio "
            f"{ratio:.2f}, at most {MAX_ALIGN_RESIDUAL_RATIO:g}) and a correlation of "
            f"{corr:.2f} (at least {MIN_ALIGN_CORRELATION:g}): another flight, body or axes? "
            "(if the take is right but in other axes than the estimate, give --mocap-offset)"
        )


def mocap_columns(t_log: np.ndarray, track: MocapTrack, offset: float) -> dict[str, np.ndarray]:
    """Resample the mocap track to the flown-state columns on the log's time base.

    Linear interpolation of the mocap track shifted by ``offset`` (``t_log = t_mocap +
    offset``); angles through unwrapping; NaN outside the mocap span.

    Parameters
    ----------
    t_log : ndarray, shape (N,)
        The log's sample times (s).
    track : MocapTrack
        The motion-capture track (G frame, NED).
    offset : float
        Clock offset ``t_log - t_mocap`` (s).

    Returns
    -------
    dict of str to ndarray, shape (N,)
        ``x, y, z`` (m), ``vx, vy, vz`` (m/s) in G and ``roll, pitch, yaw`` (rad).
    """
    from aeroroof.analysis.logs.model import Interp, Stream, resample

    cols = {
        "x": track.p_G[:, 0], "y": track.p_G[:, 1], "z": track.p_G[:, 2],
        "vx": track.v_G[:, 0], "vy": track.v_G[:, 1], "vz": track.v_G[:, 2],
        "yaw": track.ypr[:, 0], "pitch": track.ypr[:, 1], "roll": track.ypr[:, 2],
    }  # fmt: skip
    return resample(t_log, Stream(track.t + offset, cols), Interp.LINEAR)
