"""Fault injection into one world.

The faults are a stuck limit switch, motion-capture loss windows, gusts and a drained
battery; and, for the reliability campaign, a lost motor, a relay stuck closed, misfires and
a bouncing switch (:mod:`aeroroof.sim.fault_schedule` applies them). Faults change the truth
(or the nailgun's switch) the next tick sees; the vehicle only learns of them through its
sensors.

Loss windows and gusts are tables the numba tick reads each tick (:attr:`FaultInjector.losses`,
:attr:`FaultInjector.gusts`); the switch and battery faults write the state record directly.
"""

from __future__ import annotations

from enum import Enum

import numpy as np

from aeroroof.sim.environment import GUST_ONE_MINUS_COSINE, GUST_RAMP
from aeroroof.sim.records import WorldCore
from aeroroof.sim.rotor import ROTOR_MOTOR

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
        self._P = core.params[0]
        self.relay_stuck_closed = False
        """The trigger relay is welded closed (:meth:`stick_relay_closed`); the nailgun reads it."""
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

    # --- rel --- (the reliability campaign's faults)
    def lose_motor(self, motor: int) -> None:
        """Stop motor ``motor`` (1..8, motor order) now: no thrust and no drag torque after.

        Needs the omega model (``sim.rotors.model: motor``): the motor's thrust and torque
        coefficients are zeroed (``motor_kt_scale``, ``motor_kq_scale`` of the params record),
        so its rotor makes no force whatever the ESC commands, as a burnt ESC or a shed
        propeller. The controller is not told: it sees the vehicle's response only.

        Raises
        ------
        ValueError
            The world has the thrust-curve rotor model, or no such motor.
        """
        n = self._P["motor_kt_scale"].shape[0]
        if int(self._P["rotor_model"]) != ROTOR_MOTOR:
            raise ValueError("a lost motor needs sim.rotors.model: motor (the lab/outdoor worlds)")
        if not 1 <= motor <= n:
            raise ValueError(f"motor must be in 1..{n}, got {motor}")
        self._P["motor_kt_scale"][motor - 1] = 0.0
        self._P["motor_kq_scale"][motor - 1] = 0.0

    def stick_relay_closed(self) -> None:
        """Weld the trigger relay closed now: physically closed whatever is commanded after."""
        self.relay_stuck_closed = True
        self._S["relay"] = 1

    def force_misfires(self) -> None:
        """Every shot from now on misfires (the gun cycles, sets no nail)."""
        self._P["misfire_p"] = 2.0  # above every uniform draw in [0, 1)

    def bounce_switch(self, bounce_s: float, rng: np.random.Generator) -> None:
        """Make the limit switch chatter for ``bounce_s`` after each transition from now on.

        The trigger's debounce (``rearm_s``, the tool's) is kept, so a chatter longer than
        it can re-arm the trigger within one press. The bounce rows of the state record are
        redrawn from ``rng`` (the fault's own generator): per transition the most pairs
        the record holds, at sorted uniform offsets in (0, bounce_s).

        Parameters
        ----------
        bounce_s : float
            Chatter time after a transition (s), > 0.
        rng : numpy.random.Generator
            The fault's generator.
        """
        if not bounce_s > 0.0:
            raise ValueError(f"bounce_s must be > 0 s, got {bounce_s}")
        rows = np.array(self._S["nl_bounce"])
        k = rows.shape[1] - 1
        offs = np.sort(rng.random((rows.shape[0], k)) * bounce_s, axis=1)
        cur = int(self._S["sw_row"])
        for i in range(rows.shape[0]):
            if i != cur:  # the transition under way keeps its chatter
                rows[i, 0] = k
                rows[i, 1:] = offs[i]
        self._S["nl_bounce"] = rows
        self._P["bounce_s"] = bounce_s
