"""Simulated nailgun: its relay, limit switch, fires and record of the nails fired.

The mechanics run in the tick (:func:`aeroroof.sim.nailer.nailer_step`): the sequential
trigger (relay closed and tooltip switch pressed together for ``fire_hold_s`` fires once; it
re-arms only after the switch releases), the switch's hysteresis and bounce, the drive delay
after which the nail leaves, misfires and recoil. :class:`Nailgun` holds the world's relay,
reads the switch as the trigger sees it, and records fires and nails.
"""

from __future__ import annotations

from collections.abc import Callable

from aeroroof.interfaces import FireEvent
from aeroroof.sim.nailer import switch_physical, switch_seen
from aeroroof.sim.nailer_setup import NailerDraws
from aeroroof.sim.readout import WorldReadout
from aeroroof.sim.records import NailHit, WorldCore

__all__ = ["Nailgun"]


class Nailgun:
    """The nailgun of one world: trigger relay, limit switch, fires and nails.

    The trigger itself runs in the tick (:func:`aeroroof.sim.nailer.nailer_step`); when it
    fires or a nail leaves, the world calls :meth:`record_fire` on the state the tick saw.

    Parameters
    ----------
    core : WorldCore
        The world's shared records (relay state, hold time, clock).
    readout : WorldReadout
        Where a nail lands (tooltip point in R, contact with the deck).
    seed : int
        The world's seed (the nailer's own generator, :class:`NailerDraws`).
    relay_stuck : callable, optional
        Says whether the relay is welded closed (an injected fault): then it stays closed
        whatever :meth:`set_relay` commands.

    Attributes
    ----------
    nails : list of NailHit
        Every shot, in order (into the air and misfires too), at the instant the nail left.
    relay_nail : int or None
        Nail number that labels the fires the closed relay causes.
    """

    def __init__(
        self,
        core: WorldCore,
        readout: WorldReadout,
        seed: int = 0,
        relay_stuck: Callable[[], bool] | None = None,
    ) -> None:
        self._core = core
        self._relay_stuck = relay_stuck
        self._P = core.params[0]
        self._S = core.state[0]
        self._readout = readout
        self.nails: list[NailHit] = []
        self.relay_nail: int | None = None
        self._fire_events: list[FireEvent] = []
        self.fire_times: list[float] = []
        """Sim time of every trigger fire (s), misfires included: the truth of the fires."""
        self._shot_nail: int | None = None
        self._draws = NailerDraws(core.mission.sim.nailer, seed)
        self._draws.refill(self._S)

    def set_relay(self, closed: bool, nail: int | None = None) -> None:
        """Close or open the trigger relay.

        Parameters
        ----------
        closed : bool
            Relay closed (the trigger may fire once the switch is held).
        nail : int or None
            Labels the fires it causes (from 1).
        """
        stuck = self._relay_stuck is not None and self._relay_stuck()
        self._S["relay"] = 1 if stuck else int(bool(closed))  # a welded relay stays closed
        self.relay_nail = nail

    @property
    def relay_closed(self) -> bool:
        """Trigger relay state (physical: closed when welded, whatever was commanded)."""
        return bool(self._S["relay"])

    @property
    def switch_at_last_tick(self) -> bool:
        """Seen switch as the last tick's nailer step left it (a stuck fault included).

        What a GPIO sampled then reads; cheap, unlike :attr:`switch_pressed`.
        """
        return bool(self._S["switch"])

    @property
    def switch_pressed(self) -> bool:
        """Limit switch as the trigger sees it now, or an injected stuck fault.

        Pressed at compression >= switch_fraction * travel, released below that minus the
        hysteresis; within the bounce time of a transition, the contact's chatter.
        """
        S, P = self._S, self._P
        stuck = int(S["switch_stuck"])
        if stuck >= 0:
            return bool(stuck)
        c = self._readout.tip_compression_m
        phys = switch_physical(float(P["switch_q"]), float(P["sw_q_off"]), int(S["sw_phys"]), c)
        if phys != int(S["sw_phys"]):
            return bool(phys)  # a transition starts now: the contact has just made or broken
        t = self._core.t
        bounce = float(P["bounce_s"])
        if bounce <= 0.0 or t - float(S["sw_t0"]) >= bounce:
            # switch_seen's first case, without a call into numba with records from Python
            # (~50 us a call, a sixth of a short flight's CPU)
            return bool(S["sw_phys"])
        return bool(switch_seen(P, S, t))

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

    def fire(self, nail: int | None = None, misfire: bool = False) -> NailHit | None:
        """Record a nail at the tooltip now.

        Parameters
        ----------
        nail : int or None
            Nail number of the hit.
        misfire : bool
            The gun cycled without setting a nail.

        Returns
        -------
        NailHit or None
            The hit, or None when the tip is off the roof or the shot misfired; a nail fired
            into the air and a misfire are recorded too (``in_contact``, ``misfire``).
        """
        ro = self._readout
        hit = NailHit(
            t=self._core.t,
            nail=nail,
            p_R=ro.p_tip_R,
            in_contact=ro.tip_in_contact,
            misfire=misfire,
        )
        self.nails.append(hit)
        return hit if hit.in_contact and not misfire else None

    def record_fire(self) -> None:
        """Record what this tick did: the trigger's fire event, and the nail that left.

        With no drive delay both happen on the fire tick; with one, the nail (where the tip
        is when it leaves, or a misfire) comes on a later tick, labelled with the fire's nail.
        """
        S = self._S
        if S["fire_now"]:
            self._fire_events.append(FireEvent(self._core.t, self.relay_nail))
            self.fire_times.append(self._core.t)
            self._shot_nail = self.relay_nail
        if S["shot_now"]:
            self.fire(self._shot_nail, misfire=bool(S["shot_misfire"]))
        self._draws.refill(S)
