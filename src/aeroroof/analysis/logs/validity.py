"""Telling a flight's estimate from an estimate the autopilot had no solution for.

Two ways a log's position is not a flown path:

- the autopilot flags it invalid: PX4's ``vehicle_local_position.xy_valid``, ``z_valid``,
  ``v_xy_valid``, ``v_z_valid``; ArduPilot's EKF_STATUS_REPORT ``flags`` without
  EKF_POS_HORIZ_REL or EKF_POS_HORIZ_ABS, or in constant-position mode
  (:func:`apply_valid_flags`);
- the position never moves while the velocity says the vehicle did: ArduPilot's EKF without
  an origin (no GPS fix and no SET_GPS_GLOBAL_ORIGIN) logs ``PN = PE = 0`` in XKF1/NKF1 while
  VN/VE follow the motion (:func:`frozen_position`).

Samples without a solution are NaN in the telemetry, so they are left out of the path and
the plots, with a note; a log with no valid sample of a quantity is refused with a
:class:`LogError` naming the file, the field and why.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from aeroroof.analysis.logs.model import LogError, Stream

__all__ = [
    "FROZEN_STEP_M",
    "MIN_VALID_SAMPLES",
    "NO_SOLUTION_TRAVEL_M",
    "apply_valid_flags",
    "frozen_position",
]

MIN_VALID_SAMPLES = 2
"""Fewest valid samples of a quantity for a log to be analysed (a path needs two)."""
FROZEN_STEP_M = 1e-4
"""Largest horizontal step between samples (m) of a position that is not being estimated."""
NO_SOLUTION_TRAVEL_M = 1.0
"""Horizontal distance (m) the velocity must take the vehicle from where its position stuck,
over a span where the position moves at most :data:`FROZEN_STEP_M` per sample, for the span
to count as having no position solution. The velocity is integrated as a vector, so the
noise of a vehicle standing still averages out (centimetres over minutes); 1 m is far above
that and far below what the no-origin logs show (metres within seconds)."""


def _span(t: np.ndarray, bad: np.ndarray) -> str:
    tb = t[bad]
    return f"t = {tb[0]:.2f}-{tb[-1]:.2f} s"


def apply_valid_flags(
    source: object,
    t: np.ndarray,
    columns: Mapping[str, np.ndarray],
    flags: Sequence[tuple[str, np.ndarray, tuple[str, ...]]],
    notes: list[str],
) -> dict[str, np.ndarray]:
    """Set the samples of ``columns`` that the autopilot flagged invalid to NaN.

    Parameters
    ----------
    source : Path or str
        The log, for messages.
    t : numpy.ndarray
        Sample times (s), shape (N,).
    columns : Mapping[str, numpy.ndarray]
        Estimate columns, each shape (N,).
    flags : sequence of (str, numpy.ndarray, tuple of str)
        ``(what, valid, names)``: what the log's field says where it is invalid
        (``"vehicle_local_position.xy_valid is 0 (invalid)"``), its per-sample validity
        (bool, shape (N,)) and the columns it covers.
    notes : list of str
        Where a note on partly invalid fields is appended.

    Returns
    -------
    dict
        The columns, NaN where invalid.

    Raises
    ------
    LogError
        A field is valid in fewer than :data:`MIN_VALID_SAMPLES` samples.
    """
    out = {k: np.asarray(v, float).copy() for k, v in columns.items()}
    for what, valid, names in flags:
        valid = np.asarray(valid, bool)
        if valid.sum() < MIN_VALID_SAMPLES:
            many = "all" if not valid.any() else f"{int((~valid).sum())} of"
            raise LogError(
                f"{source}: {what} in {many} {len(valid)} samples: the "
                f"autopilot had no solution for {', '.join(names)}; this is not a flown path"
            )
        bad = ~valid
        if bad.any():
            for name in names:
                out[name][bad] = np.nan
            notes.append(
                f"{what} in {int(bad.sum())} of {len(valid)} samples "
                f"({_span(np.asarray(t, float), bad)}): {', '.join(names)} there are kept out "
                "of the path"
            )
    return out


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """``[start, stop)`` index ranges where ``mask`` is True."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def frozen_position(
    source: object, base: Stream, fields: str, origin_hint: str, notes: list[str]
) -> Stream:
    """Set the horizontal positions of ``base`` that were not estimated to NaN.

    A span counts when the horizontal position moves at most :data:`FROZEN_STEP_M` per sample
    while the horizontal velocity, integrated, takes the vehicle more than
    :data:`NO_SOLUTION_TRAVEL_M` away.

    Parameters
    ----------
    source : Path or str
        The log, for messages.
    base : Stream
        The estimate (``est_x, est_y, est_vx, est_vy``).
    fields : str
        The log's fields of ``est_x, est_y`` (``"XKF1.PN, PE"``), for the message.
    origin_hint : str
        What the log says about its origin (e.g. "no ORGN message"), for the message.
    notes : list of str
        Where a note on a partly frozen estimate is appended.

    Returns
    -------
    Stream
        ``base``, or a copy with ``est_x``, ``est_y`` NaN over the frozen spans.

    Raises
    ------
    LogError
        No horizontal position is left.
    """
    need = ("est_x", "est_y", "est_vx", "est_vy")
    if len(base) < 2 or not all(k in base.columns for k in need):
        return base
    t = base.t
    x, y, vx, vy = (base.columns[k] for k in need)
    step = np.hypot(np.diff(x), np.diff(y))
    still = np.isfinite(step) & (step <= FROZEN_STEP_M)
    speed = np.hypot(vx, vy)
    # displacement the velocity gives over each step (trapezoid); NaN velocity adds nothing
    dn, de = (np.nan_to_num(0.5 * (v[:-1] + v[1:])) * np.diff(t) for v in (vx, vy))
    frozen = np.zeros(len(t), bool)
    found = []
    for a, b in _runs(still):
        # farthest the velocity takes the vehicle from where the position stuck
        dist = float(np.hypot(np.cumsum(dn[a:b]), np.cumsum(de[a:b])).max())
        if dist > NO_SOLUTION_TRAVEL_M:
            frozen[a : b + 1] = True
            found.append((a, b, dist))
    if not found:
        return base
    a, b, dist = max(found, key=lambda f: f[2])
    peak = float(np.nanmax(speed[a : b + 1]))
    what = (
        f"the horizontal position ({fields}) stays at "
        f"({x[a]:.3f}, {y[a]:.3f}) m from t = {t[a]:.2f} to {t[b]:.2f} s while the velocity "
        f"integrates to {dist:.1f} m away (up to {peak:.1f} m/s)"
    )
    left = np.isfinite(x) & np.isfinite(y) & ~frozen
    if left.sum() < 2:
        raise LogError(
            f"{source}: {what}: the estimator had no horizontal position solution "
            f"({origin_hint}); this is not a flown path"
        )
    notes.append(
        f"{what}: no position solution there ({origin_hint}); {int(frozen.sum())} samples "
        "kept out of the path"
    )
    cols = dict(base.columns)
    cols["est_x"] = np.where(frozen, np.nan, x)
    cols["est_y"] = np.where(frozen, np.nan, y)
    return Stream(t, cols)
