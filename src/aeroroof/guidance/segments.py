"""Typed trajectory segments: polynomial pieces of the vehicle position in G."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property

import numpy as np

from aeroroof.guidance.profile import ConstantVelocityProfile
from aeroroof.guidance.quintic import poly_eval, quintic_duration, solve_quintic

__all__ = ["Piece", "Segment", "SegmentKind", "hold_segment", "line_segment", "quintic_segment"]


class SegmentKind(str, Enum):
    """What a segment is for; the values are the ``segment`` column of trajectory.csv."""

    TAKEOFF = "takeoff"
    HOLD = "hold"
    TRANSFER = "transfer"
    APPROACH = "approach"
    RETRACT = "retract"
    RETURN = "return"
    LAND = "land"


@dataclass(frozen=True)
class Piece:
    """One polynomial piece of the vehicle position.

    Attributes
    ----------
    t_start, t_end : float
        Mission times (s).
    coeffs : ndarray, shape (6, 3)
        Coefficients of the position in G (m) in the local time ``t - t_start``.
    """

    t_start: float
    t_end: float
    coeffs: np.ndarray

    def eval(self, t: float, order: int = 0) -> np.ndarray:
        """Position (order 0), velocity (1) or acceleration (2) in G at mission time ``t``.

        Parameters
        ----------
        t : float
            Mission time (s).
        order : int
            0: position (m), 1: velocity (m/s), 2: acceleration (m/s^2).

        Returns
        -------
        ndarray, shape (3,)
            The vector in G.
        """
        if not (isinstance(t, float) and 0 <= order <= 2 and self.coeffs.ndim == 2):
            return poly_eval(self.coeffs, t - self.t_start, order)
        # One time (every executive tick): Horner on Python floats with the derivative's
        # coefficients made once per piece; the same operations in the same order as
        # poly_eval's, so bit-identical, without its per-call array temporaries.
        x = float(t) - float(self.t_start)
        out = [0.0] * self.coeffs.shape[1]
        for row in self._rows_by_order[order]:
            out = [o * x + r for o, r in zip(out, row, strict=True)]
        return np.array(out, dtype=float)

    @cached_property
    def _rows_by_order(self) -> tuple[tuple[tuple[float, ...], ...], ...]:
        """Coefficient rows, highest power first, of the value and its first two derivatives."""
        c = np.asarray(self.coeffs, dtype=float)
        out = []
        for _ in range(3):
            out.append(tuple(tuple(row) for row in c[::-1].tolist()))
            c = c[1:] * np.arange(1, c.shape[0])[:, None]
        return tuple(out)


@dataclass(frozen=True)
class Segment:
    """A typed part of the mission; its pieces tile ``[t_start, t_end]``."""

    kind: SegmentKind
    pieces: tuple[Piece, ...]
    nail: int | None = None
    profile: ConstantVelocityProfile | None = field(default=None, compare=False)

    @property
    def t_start(self) -> float:
        """Start time (s)."""
        return self.pieces[0].t_start

    @property
    def t_end(self) -> float:
        """End time (s)."""
        return self.pieces[-1].t_end

    @property
    def duration(self) -> float:
        """Duration (s)."""
        return self.t_end - self.t_start

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration in G at mission time ``t`` (s).

        Returns
        -------
        p, v, a : ndarray, shape (3,)
            Position (m), velocity (m/s) and acceleration (m/s^2) in G; after the end, the
            last piece's polynomial continued.
        """
        piece = self.pieces[-1]
        for pc in self.pieces:
            if t <= pc.t_end:
                piece = pc
                break
        return piece.eval(t, 0), piece.eval(t, 1), piece.eval(t, 2)

    def boundary(self) -> dict[str, list[float] | float]:
        """Boundary conditions and duration, for plan.json."""
        p0, v0, a0 = self.state(self.t_start)
        pf, vf, af = self.state(self.t_end)
        return {
            "t_start": self.t_start,
            "t_end": self.t_end,
            "duration": self.duration,
            "p0": p0.tolist(),
            "v0": v0.tolist(),
            "a0": a0.tolist(),
            "pf": pf.tolist(),
            "vf": vf.tolist(),
            "af": af.tolist(),
        }


def quintic_segment(
    kind: SegmentKind,
    t0: float,
    p0: np.ndarray,
    pf: np.ndarray,
    v_max: float,
    a_max: float,
    t_min: float,
    nail: int | None = None,
    v0: np.ndarray | None = None,
    a0: np.ndarray | None = None,
) -> Segment:
    """Build a quintic from ``(p0, v0, a0)`` at ``t0`` to rest at ``pf``, within the limits.

    The duration follows :func:`aeroroof.guidance.quintic.quintic_duration`.

    Parameters
    ----------
    kind : SegmentKind
        What the segment is for.
    t0 : float
        Start time (s).
    p0, pf : ndarray, shape (3,)
        Start and end positions of the vehicle in G (m).
    v_max : float
        Speed limit (m/s).
    a_max : float
        Acceleration limit (m/s^2).
    t_min : float
        Shortest duration (s).
    nail : int, optional
        The nail (from 1) the segment belongs to.
    v0, a0 : ndarray, shape (3,), optional
        Velocity (m/s) and acceleration (m/s^2) in G at the start; zero (rest) by default.

    Returns
    -------
    Segment
        One quintic piece from ``t0``, ending at rest at ``pf``.
    """
    z = np.zeros(3)
    v0 = z if v0 is None else np.asarray(v0, float)
    a0 = z if a0 is None else np.asarray(a0, float)
    T = quintic_duration(p0, v0, a0, pf, z, z, v_max, a_max, t_min)
    c = solve_quintic(0.0, T, p0, v0, a0, pf, z, z)
    return Segment(kind, (Piece(t0, t0 + T, c),), nail)


def hold_segment(t0: float, p: np.ndarray, duration: float) -> Segment:
    """Build a hover at ``p`` from ``t0`` for ``duration``.

    Parameters
    ----------
    t0 : float
        Start time (s).
    p : ndarray, shape (3,)
        Vehicle position in G (m).
    duration : float
        Hold time (s).

    Returns
    -------
    Segment
        A :attr:`SegmentKind.HOLD` segment with one constant piece.
    """
    c = np.zeros((6, 3))
    c[0] = p
    return Segment(SegmentKind.HOLD, (Piece(t0, t0 + duration, c),))


def line_segment(
    kind: SegmentKind,
    t0: float,
    p_a: np.ndarray,
    p_b: np.ndarray,
    profile_v_f: float,
    profile_a_max: float,
    nail: int | None = None,
) -> Segment:
    """Project the constant-velocity-from-rest profile on the line from ``p_a`` to ``p_b``.

    ``r(t) = (p_b - p_a) / |p_b - p_a| s(t) + p_a`` (paper eq. for the 3D projection).

    Parameters
    ----------
    kind : SegmentKind
        What the segment is for (the approach).
    t0 : float
        Start time (s).
    p_a, p_b : ndarray, shape (3,)
        Start and end positions of the vehicle in G (m), distinct.
    profile_v_f : float
        Cruise (nailing) speed v_f (m/s).
    profile_a_max : float
        Peak acceleration of the profile (m/s^2).
    nail : int, optional
        The nail (from 1) the segment belongs to.

    Returns
    -------
    Segment
        The acceleration piece and, when the line is longer than ``s1(t1)``, the cruise piece,
        with the profile attached.
    """
    p_a, p_b = np.asarray(p_a, float), np.asarray(p_b, float)
    dist = float(np.linalg.norm(p_b - p_a))
    prof = ConstantVelocityProfile(profile_v_f, profile_a_max, dist)
    u = (p_b - p_a) / dist
    pieces = []
    for ts, te, cs in prof.pieces():
        c = np.outer(cs, u)
        c[0] += p_a
        pieces.append(Piece(t0 + ts, t0 + te, c))
    return Segment(kind, tuple(pieces), nail, prof)
