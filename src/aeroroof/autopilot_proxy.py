"""A base for autopilot wrappers: every call reaches the wrapped autopilot unless overridden.

The simulated flight stacks wrappers on the autopilot (the truth recorder of
:mod:`aeroroof.flight.simulated`, the GNSS-grade estimate of :mod:`aeroroof.sim.gnss`, the
camera re-aim of :mod:`aeroroof.executive.reaim`); each changes one or two calls. What they do
not change they must pass on, and that includes what lies beyond the
:class:`~aeroroof.interfaces.Autopilot` protocol and is looked up by name (the thrust press's
``hover_throttle``, MOT_THST_HOVER): a wrapper that spelt out only the protocol hid it, and the
press refused a vehicle that has it.
"""

from __future__ import annotations

from typing import Any

from aeroroof.interfaces import Autopilot, FlightMode, Setpoint, VehicleState

__all__ = ["AutopilotProxy"]


class AutopilotProxy:
    """An :class:`~aeroroof.interfaces.Autopilot` handing every call to ``inner``.

    Subclasses override the calls they change. Attributes the proxy lacks are looked up on
    ``inner`` (``getattr`` of a capability the inner autopilot lacks still fails).

    Parameters
    ----------
    inner : Autopilot
        The wrapped autopilot.
    """

    def __init__(self, inner: Autopilot) -> None:
        self._inner = inner

    def __getattr__(self, name: str) -> Any:
        """Look up on ``inner`` what the proxy does not have (called only then)."""
        if name == "_inner":  # not set yet (during construction or unpickling)
            raise AttributeError(name)
        return getattr(self._inner, name)

    def time_s(self) -> float:
        """Autopilot clock (s)."""
        return self._inner.time_s()

    def wait_until(self, t_s: float) -> None:
        """Run the vehicle to autopilot time ``t_s`` (s)."""
        self._inner.wait_until(t_s)

    def state(self) -> VehicleState:
        """Return the vehicle's state as the autopilot reports it."""
        return self._inner.state()

    def arm(self) -> bool:
        """Arm."""
        return self._inner.arm()

    def disarm(self) -> None:
        """Disarm."""
        self._inner.disarm()

    def set_mode(self, mode: FlightMode) -> bool:
        """Set the flight mode."""
        return self._inner.set_mode(mode)

    def takeoff(self, altitude_m: float) -> bool:
        """Take off to ``altitude_m`` (m above home)."""
        return self._inner.takeoff(altitude_m)

    def send_setpoint(self, sp: Setpoint) -> None:
        """Send a setpoint."""
        self._inner.send_setpoint(sp)
