"""Faults injected into a simulated flight (what the executive must detect and survive).

These are the simulator's inputs; how the executive detects a fault in flight and what it
does about it is :mod:`aeroroof.executive.faults`.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from aeroroof.config.loader import ConfigError

__all__ = ["Fault", "FaultKind"]


class FaultKind(StrEnum):
    """What a :class:`Fault` does; the values are the ``kind`` in summary.json's ``faults``."""

    STUCK_SWITCH = "stuck_switch"
    """The limit switch reads pressed from power-on (``t_s`` must be 0)."""
    ESTIMATE_LOSS = "estimate_loss"
    """Motion capture is lost at ``t_s`` for ``duration_s``."""
    GUST = "gust"
    """A gust of ``v_G`` (m/s, G, NED) from ``t_s`` for ``duration_s``."""
    LOW_BATTERY = "low_battery"
    """The charge is set to ``value`` (0..1) at ``t_s``."""
    # --- exec --- (pilot override; injected by aeroroof.flight.simulated)
    PILOT_MODE_CHANGE = "pilot_mode_change"
    """At ``t_s`` a pilot on the radio switches the autopilot to ``mode`` (a
    :class:`~aeroroof.interfaces.FlightMode` value: LOITER, BRAKE, LAND, RTL); with
    ``duration_s`` > 0 the pilot then switches to LAND that much later (and lands)."""
    # --- rel --- (reliability campaign faults; injected by aeroroof.flight.simulated)
    MOCAP_DROPOUT = "mocap_dropout"
    """From ``t_s`` for ``duration_s`` each motion-capture frame is lost with probability
    ``value`` (0..1): a burst of dropouts (consecutive lost frames merge into one gap)."""
    MOCAP_JITTER = "mocap_jitter"
    """From ``t_s`` for ``duration_s`` every frame arrives late by up to ``value`` (s): the
    estimator sees no new frame until it arrives (the arrival intervals jitter)."""
    SWITCH_BOUNCE = "switch_bounce"
    """From ``t_s`` the limit switch chatters for ``value`` (s) after each transition (worn
    contacts), longer than the trigger's debounce."""
    RELAY_STUCK_CLOSED = "relay_stuck_closed"
    """From ``t_s`` the trigger relay is physically closed whatever is commanded (welded
    contacts)."""
    MISFIRE = "misfire"
    """From ``t_s`` every shot misfires: the gun cycles on relay and press, no nail is set."""
    MOTOR_LOST = "motor_lost"
    """Motor ``motor`` (1..8, motor order) stops at ``t_s``: no thrust, no torque after."""
    LINK_LOSS = "link_loss"
    """From ``t_s`` for ``duration_s`` nothing from the ground reaches the vehicle and the
    ground's state reads go stale (the vehicle's GCS failsafe, RTL after 5 s, may act)."""
    GROUND_KILLED = "ground_killed"
    """The ground process dies at ``t_s``: nothing from it arrives after (GCS failsafe)."""


@dataclass(frozen=True)
class Fault:
    """A fault injected into the simulated world at sim time ``t_s`` (s).

    Attributes
    ----------
    kind : FaultKind
        What happens (a value such as ``"gust"`` is converted; anything else is a
        :class:`~aeroroof.config.loader.ConfigError`).
    t_s : float
        Sim time at which it starts (s).
    duration_s : float
        How long it lasts (s), for ``estimate_loss`` and ``gust``.
    v_G : tuple of 3 float
        Gust wind velocity in G, NED (m/s), for ``gust``.
    value : float
        Battery charge (0..1) for ``low_battery``; the loss probability (0..1) for
        ``mocap_dropout``; the largest delay (s) for ``mocap_jitter``; the bounce time (s) for
        ``switch_bounce``.
    mode : str
        The flight mode the pilot selects for ``pilot_mode_change`` ("" otherwise).
    motor : int
        The motor (1..8, motor order) for ``motor_lost``; 0 otherwise.
    """

    kind: FaultKind
    t_s: float = 0.0
    duration_s: float = 0.0
    v_G: tuple[float, float, float] = (0.0, 0.0, 0.0)
    value: float = 0.0
    mode: str = ""
    motor: int = 0

    def __post_init__(self) -> None:
        """Convert ``kind`` to a :class:`FaultKind`; ConfigError naming the allowed kinds."""
        try:
            kind = FaultKind(self.kind)
        except ValueError:
            raise ConfigError(
                f"fault kind: got {self.kind!r}: expected one of {', '.join(FaultKind)}"
            ) from None
        object.__setattr__(self, "kind", kind)
