"""Simulated nailgun: its sequential trigger and its record of the nails fired.

The trigger is a numba step (:func:`nailgun_step`): relay closed and tooltip switch pressed
together for ``fire_hold_s`` fires once; it re-arms only after the switch releases.
:class:`Nailgun` holds the world's relay, switch and record of the nails fired.
"""

from __future__ import annotations

from numba import njit

from aeroroof.interfaces import FireEvent
from aeroroof.sim.readout import WorldReadout
from aeroroof.sim.records import NailHit, ParamsRecord, StateRecord, WorldCore

__all__ = ["Nailgun", "nailgun_step"]

#: Tolerance on the hold time so a hold of exactly N ticks fires on tick N (s).
HOLD_EPS_S = 1e-9


@njit(cache=True, nogil=True)
def nailgun_step(P: ParamsRecord, S: StateRecord, compression_m: float) -> bool:
    """Update the switch and trigger state at ``S.t``.

    Parameters
    ----------
    P : ParamsRecord
        Constants: ``switch_q`` (m), the compression that presses the switch, and ``hold_s``
        (s), how long relay and switch must be held together.
    S : StateRecord
        State: reads ``t``, ``relay``, ``switch_stuck``; writes ``switch``, ``press_t0``,
        ``fire_ready``.
    compression_m : float
        Tooltip compression now (m, >= 0).

    Returns
    -------
    bool
        True when the gun fires now.
    """
    if S.switch_stuck >= 0:
        S.switch = S.switch_stuck
    else:
        S.switch = 1 if compression_m >= P.switch_q else 0
    if S.switch == 0:
        S.fire_ready = 1
        S.press_t0 = -1.0
        return False
    if S.relay == 0 or S.fire_ready == 0:
        S.press_t0 = -1.0
        return False
    if S.press_t0 < 0.0:
        S.press_t0 = S.t
    if S.t - S.press_t0 >= P.hold_s - HOLD_EPS_S:
        S.fire_ready = 0
        S.press_t0 = -1.0
        return True
    return False


class Nailgun:
    """The nailgun of one world: trigger relay, limit switch, fires and nails.

    The trigger itself runs in the tick (:func:`nailgun_step`); when it fires, the world calls
    :meth:`record_fire` on the state the fire saw.

    Parameters
    ----------
    core : WorldCore
        The world's shared records (relay state, hold time, clock).
    readout : WorldReadout
        Where a nail lands (tooltip point in R, contact with the deck).

    Attributes
    ----------
    nails : list of NailHit
        Every nail fired, in order (into the air too).
    relay_nail : int or None
        Nail number that labels the fires the closed relay causes.
    """

    def __init__(self, core: WorldCore, readout: WorldReadout) -> None:
        self._core = core
        self._P = core.params[0]
        self._S = core.state[0]
        self._readout = readout
        self.nails: list[NailHit] = []
        self.relay_nail: int | None = None
        self._fire_events: list[FireEvent] = []

    def set_relay(self, closed: bool, nail: int | None = None) -> None:
        """Close or open the trigger relay.

        Parameters
        ----------
        closed : bool
            Relay closed (the trigger may fire once the switch is held).
        nail : int or None
            Labels the fires it causes (from 1).
        """
        self._S["relay"] = int(bool(closed))
        self.relay_nail = nail

    @property
    def relay_closed(self) -> bool:
        """Trigger relay state."""
        return bool(self._S["relay"])

    @property
    def switch_pressed(self) -> bool:
        """Limit switch: compression >= switch_fraction * travel, or an injected stuck fault."""
        stuck = int(self._S["switch_stuck"])
        if stuck >= 0:
            return bool(stuck)
        return self._readout.tip_compression_m >= self._P["switch_q"]

    def set_fire_hold(self, hold_s: float) -> None:
        """Time the relay and switch must be held together before a fire.

        Parameters
        ----------
        hold_s : float
            Hold time (s), > 0.
        """
        if not hold_s > 0.0:
            raise ValueError(f"hold_s must be > 0 s, got {hold_s}")
        self._P["hold_s"] = hold_s

    def pop_fire_events(self) -> list[FireEvent]:
        """Return the sequential trigger's fires since the last call and forget them."""
        out, self._fire_events = self._fire_events, []
        return out

    def fire(self, nail: int | None = None) -> NailHit | None:
        """Record a nail at the tooltip now.

        Parameters
        ----------
        nail : int or None
            Nail number of the hit.

        Returns
        -------
        NailHit or None
            The hit, or None when the tip is off the roof; a nail fired into the air is
            recorded too (``in_contact`` False).
        """
        ro = self._readout
        hit = NailHit(t=self._core.t, nail=nail, p_R=ro.p_tip_R, in_contact=ro.tip_in_contact)
        self.nails.append(hit)
        return hit if hit.in_contact else None

    def record_fire(self) -> None:
        """Record the nail and the fire event at the clock now (the trigger fired this tick)."""
        self.fire(self.relay_nail)
        self._fire_events.append(FireEvent(self._core.t, self.relay_nail))
