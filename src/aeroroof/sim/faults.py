"""Fault injection into one world.

The faults are a stuck limit switch, motion-capture loss windows, gusts and a drained
battery. Faults change the truth (or the nailgun's switch) the next tick sees; the vehicle
only learns of them through its sensors.

Loss windows and gusts are tables the numba tick reads each tick (:attr:`FaultInjector.losses`,
:attr:`FaultInjector.gusts`); the switch and battery faults write the state record directly.
"""

from __future__ import annotations

from enum import Enum

import numpy as np

from aeroroof.sim.environment import GUST_ONE_MINUS_COSINE, GUST_RAMP
from aeroroof.sim.records import WorldCore

__all__ = ["FaultInjector", "GustShape", "GUST_COLUMNS"]

#: Columns of a gust row: t0 (s), duration (s), peak v_G (3, m/s), shape code.
GUST_COLUMNS = 6


class GustShape(str, Enum):
    """Time profile of an injected gust."""

    RAMP = "ramp"
    ONE_MINUS_COSINE = "1-cosine"


class FaultInjector:
    """Injects faults into one world.

    Parameters
    ----------
    core : WorldCore
        The world's shared records; the switch and battery faults write its state record.

    Attributes
    ----------
    gusts : ndarray, shape (n, 6)
        Injected gusts, rows ``(t0 (s), duration (s), v_G (3, m/s, NED), shape code)``.
    losses : ndarray, shape (m, 2)
        Motion-capture loss windows, rows ``(t_start, t_end)`` (s).
    """

    def __init__(self, core: WorldCore) -> None:
        self._S = core.state[0]
        self.gusts = np.zeros((0, GUST_COLUMNS))
        self.losses = np.zeros((0, 2))

    def inject_switch_stuck(self, pressed: bool = True) -> None:
        """Stick the limit switch at ``pressed``, whatever the tooltip does.

        Parameters
        ----------
        pressed : bool
            The reading the switch is stuck at.
        """
        self._S["switch_stuck"] = int(bool(pressed))

    def clear_switch_fault(self) -> None:
        """Undo :meth:`inject_switch_stuck`: the switch follows the tooltip again."""
        self._S["switch_stuck"] = -1

    def inject_estimate_loss(self, t_start: float, duration: float) -> None:
        """No motion capture during ``[t_start, t_start + duration)``.

        Parameters
        ----------
        t_start : float
            Sim time the loss starts (s).
        duration : float
            Length of the loss (s), >= 0.
        """
        if duration < 0.0:
            raise ValueError(f"duration must be >= 0 s, got {duration}")
        self.losses = np.vstack([self.losses, [t_start, t_start + duration]])

    def inject_gust(
        self,
        t_start: float,
        duration: float,
        v_G: np.ndarray,
        shape: GustShape = GustShape.RAMP,
    ) -> None:
        """Add a gust of peak ``v_G`` over ``[t_start, t_start + duration]``.

        ``shape`` RAMP: 0.5 s ramps (a quarter of the duration for short gusts) around a
        plateau; ONE_MINUS_COSINE: the discrete gust ``v_G (1 - cos(2 pi t' / duration)) / 2``.

        Parameters
        ----------
        t_start : float
            Sim time the gust starts (s).
        duration : float
            Length of the gust (s), > 0.
        v_G : ndarray, shape (3,)
            Peak gust velocity in G, NED (m/s), added to the wind.
        shape : GustShape
            Time profile.
        """
        v = np.asarray(v_G, dtype=float).reshape(3)
        if duration <= 0.0:
            raise ValueError(f"duration must be > 0 s, got {duration}")
        code = (
            GUST_ONE_MINUS_COSINE if GustShape(shape) is GustShape.ONE_MINUS_COSINE else GUST_RAMP
        )
        row = [t_start, duration, v[0], v[1], v[2], float(code)]
        self.gusts = np.vstack([self.gusts, row])

    def set_battery_fraction(self, fraction: float) -> None:
        """Set the remaining battery (a sudden drain or a swap).

        Parameters
        ----------
        fraction : float
            Remaining capacity, 0..1.
        """
        if not 0.0 <= fraction <= 1.0:
            raise ValueError(f"battery fraction must be in [0, 1], got {fraction}")
        self._S["battery"] = fraction
