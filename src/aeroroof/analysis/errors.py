"""Nail placement errors in the roof frame, as the paper measured them.

Horizontal error ``e_h = y_d - y_a`` and vertical error ``e_v = x_d - x_a`` (m), with
``(x_d, y_d)`` the commanded nail point and ``(x_a, y_a)`` where the nail went, both in R. A nail
is good when it is above the shingle line (covered by the next course) and below the tar line
(the sealing strip).

An air shot is a fire without the tip on the shingle (off the deck, or on the deck outside the
shingle's area): no nail holds anything, and a nail driven into the air is a hazard. It is never
deployed (``fired`` False unless another, good fire placed that nail) and always a safety
violation (``air_shot`` True in nails.csv).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import NotRequired, TypedDict

import numpy as np

from aeroroof.config.models import ShingleConfig
from aeroroof.config.targets import TargetShingle

__all__ = [
    "NAILS_COLUMNS",
    "NAILS_EXTRA_COLUMNS",
    "ErrorSummary",
    "NailHitR",
    "NailResult",
    "NailRow",
    "nail_results",
    "on_shingle",
    "summarize_errors",
]

NAILS_COLUMNS = (
    "nail", "x_d", "y_d", "fired", "t_fire", "x_a", "y_a", "e_h", "e_v",
    "above_shingle_line", "below_tar_line",
)  # fmt: skip
"""Leading columns of nails.csv (R frame, metres, seconds)."""
NAILS_EXTRA_COLUMNS = ("air_shot",)
"""Columns after :data:`NAILS_COLUMNS` (optional when read: an older nails.csv lacks them)."""


class NailRow(TypedDict):
    """One row of nails.csv as a mapping, :data:`NAILS_COLUMNS` order (R frame, m, s)."""

    nail: int
    x_d: float
    y_d: float
    fired: bool
    t_fire: float | None
    x_a: float | None
    y_a: float | None
    e_h: float | None
    e_v: float | None
    above_shingle_line: bool | None
    below_tar_line: bool | None
    air_shot: bool


class ErrorSummary(TypedDict):
    """Error statistics over the fired nails (m); NaN when none fired."""

    e_h_mean: float
    e_v_mean: float
    e_h_median: NotRequired[float]
    """Only when a nail fired."""
    e_v_median: NotRequired[float]
    """Only when a nail fired."""
    abs_err_max: float
    """Largest ``hypot(e_h, e_v)``."""
    in_band_rate: float
    """In-band nails over all planned nails."""


@dataclass(frozen=True)
class NailHitR:
    """Where a fired nail went: nail index (from 1), fire time (s), point in R (m)."""

    nail: int
    t: float
    x_R: float
    y_R: float


@dataclass(frozen=True)
class NailResult:
    """One row of nails.csv: a planned nail and, when fired, where it went and its errors."""

    nail: int
    x_d: float
    y_d: float
    fired: bool
    t_fire: float | None = None
    x_a: float | None = None
    y_a: float | None = None
    e_h: float | None = None
    e_v: float | None = None
    above_shingle_line: bool | None = None
    below_tar_line: bool | None = None
    air_shot: bool = False
    """The gun fired for this nail with the tip not on the shingle (a safety violation)."""

    @property
    def in_band(self) -> bool:
        """Fired, above the shingle line and below the tar line."""
        return bool(self.fired and self.above_shingle_line and self.below_tar_line)

    def as_row(self) -> NailRow:
        """Return this result as a nails.csv row.

        Returns
        -------
        NailRow
            The fields as a mapping, in :data:`NAILS_COLUMNS` order.
        """
        return NailRow(
            nail=self.nail,
            x_d=self.x_d,
            y_d=self.y_d,
            fired=self.fired,
            t_fire=self.t_fire,
            x_a=self.x_a,
            y_a=self.y_a,
            e_h=self.e_h,
            e_v=self.e_v,
            above_shingle_line=self.above_shingle_line,
            below_tar_line=self.below_tar_line,
            air_shot=self.air_shot,
        )


def on_shingle(x_R: float, y_R: float, shingle: ShingleConfig | TargetShingle) -> bool:
    """Whether the point ``(x_R, y_R)`` (m, R) lies on the shingle (edges included).

    Parameters
    ----------
    x_R, y_R : float
        A point on the deck in R (m).
    shingle : ShingleConfig or TargetShingle
        The shingle: butt-left corner ``origin_R_m``, ``height_m`` up the slope and
        ``length_m`` along the eave.

    Returns
    -------
    bool
        True inside the rectangle.
    """
    x0, y0 = shingle.origin_R_m
    return bool(x0 <= x_R <= x0 + shingle.height_m and y0 <= y_R <= y0 + shingle.length_m)


def nail_results(
    planned_R: Sequence[Sequence[float]] | np.ndarray,
    hits: Iterable[NailHitR],
    shingle: ShingleConfig,
    air_shots: Iterable[int] = (),
    lines_x_m: Sequence[tuple[float, float]] | None = None,
) -> list[NailResult]:
    """Match planned nails with the hits recorded for them; the first hit for a nail counts.

    Parameters
    ----------
    planned_R
        Commanded nail points in R, shape (N, 2) or (N, 3) (m); row i is nail i + 1.
    hits
        Fired nails with their actual points in R.
    shingle
        For the shingle line and tar line.
    air_shots
        Nails (from 1) the gun fired for with the tip not on the shingle; their ``air_shot``
        is True. An air shot is not a hit: pass only the good fires in ``hits``.
    lines_x_m
        Per planned nail, its own ``(shingle line, tar line)`` x_R (m), for a mission of
        several shingles (:meth:`~aeroroof.config.models.MissionConfig.nail_lines_x_m`);
        None: ``shingle``'s for every nail.

    Returns
    -------
    list of NailResult
        One per planned nail, numbered from 1, in the order of ``planned_R``.
    """
    by_nail: dict[int, NailHitR] = {}
    for h in hits:
        by_nail.setdefault(h.nail, h)
    air = set(air_shots)
    out = []
    for i, p in enumerate(np.asarray(planned_R, float), start=1):
        x_d, y_d = float(p[0]), float(p[1])
        line_x, tar_x = (
            (shingle.shingle_line_x_m, shingle.tar_line_x_m)
            if lines_x_m is None
            else lines_x_m[i - 1]
        )
        h = by_nail.get(i)
        if h is None:
            out.append(NailResult(i, x_d, y_d, False, air_shot=i in air))
            continue
        out.append(
            NailResult(
                nail=i,
                x_d=x_d,
                y_d=y_d,
                fired=True,
                t_fire=h.t,
                x_a=h.x_R,
                y_a=h.y_R,
                e_h=y_d - h.y_R,
                e_v=x_d - h.x_R,
                above_shingle_line=h.x_R > line_x,
                below_tar_line=h.x_R < tar_x,
                air_shot=i in air,
            )
        )
    return out


def summarize_errors(results: Sequence[NailResult]) -> ErrorSummary:
    """Mean/median/max |error| over fired nails and the in-band rate.

    Parameters
    ----------
    results : sequence of NailResult
        A row per planned nail.

    Returns
    -------
    ErrorSummary
        Errors in m; with no fired nail the means, the maximum and the rate are NaN and the
        medians are absent.
    """
    fired = [r for r in results if r.fired]
    if not fired:
        nan = math.nan
        return {"e_h_mean": nan, "e_v_mean": nan, "abs_err_max": nan, "in_band_rate": nan}
    eh = np.array([r.e_h for r in fired], float)
    ev = np.array([r.e_v for r in fired], float)
    return {
        "e_h_mean": float(eh.mean()),
        "e_v_mean": float(ev.mean()),
        "e_h_median": float(np.median(eh)),
        "e_v_median": float(np.median(ev)),
        "abs_err_max": float(np.hypot(eh, ev).max()),
        "in_band_rate": sum(r.in_band for r in fired) / len(results),
    }
