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
        Battery charge (0..1) for ``low_battery``.
    mode : str
        The flight mode the pilot selects for ``pilot_mode_change`` ("" otherwise).
    """

    kind: FaultKind
    t_s: float = 0.0
    duration_s: float = 0.0
    v_G: tuple[float, float, float] = (0.0, 0.0, 0.0)
    value: float = 0.0
    mode: str = ""

    def __post_init__(self) -> None:
        """Convert ``kind`` to a :class:`FaultKind`; ConfigError naming the allowed kinds."""
        try:
            kind = FaultKind(self.kind)
        except ValueError:
            raise ConfigError(
                f"fault kind: got {self.kind!r}: expected one of {', '.join(FaultKind)}"
            ) from None
        object.__setattr__(self, "kind", kind)
