"""Pilot override: the autopilot reports a flight mode the executive did not command.

A pilot on the radio switching the flight-mode channel (to LOITER, STABILIZE, ...), or the
autopilot's own failsafe, changes the mode without the executive. The executive must then
never fight it: relay open, nailing disabled, no more setpoints and no mode commands
(ArduPilot ignores GUIDED targets outside GUIDED, but a mode command would take the vehicle
back from the pilot). :class:`ModeRecorder` stands between the executive's parts and the
autopilot and remembers every mode they commanded; :meth:`ModeRecorder.overridden` says
whether a reported mode is one of them.
"""

from __future__ import annotations

from aeroroof.interfaces import Autopilot, FlightMode, Setpoint, VehicleState

__all__ = ["ModeRecorder"]


class ModeRecorder:
    """An :class:`~aeroroof.interfaces.Autopilot` that remembers the modes it was asked for.

    GUIDED counts as commanded from the start: the executive arms only in GUIDED (it asks for
    it when the vehicle is in another mode, :class:`~aeroroof.executive.ground.GroundSteps`).

    Parameters
    ----------
    inner
        The autopilot every call goes to.
    """

    def __init__(self, inner: Autopilot) -> None:
        self.inner = inner
        self.commanded: set[FlightMode] = {FlightMode.GUIDED}

    def overridden(self, mode: FlightMode, land_expected: bool = False) -> bool:
        """Whether the reported ``mode`` is one nobody of the executive commanded.

        ``land_expected``: the executive is about to command LAND itself (its estimate-loss
        hold), so the autopilot's EKF failsafe LAND agrees with it and is not an override.
        """
        if land_expected and mode is FlightMode.LAND:
            return False
        return mode not in self.commanded

    # -- Autopilot protocol --------------------------------------------------------------
    def time_s(self) -> float:
        """Autopilot clock (s)."""
        return self.inner.time_s()

    def wait_until(self, t_s: float) -> None:
        """Wait until the autopilot clock reaches ``t_s`` (s)."""
        self.inner.wait_until(t_s)

    def state(self) -> VehicleState:
        """Latest vehicle state."""
        return self.inner.state()

    def arm(self) -> bool:
        """Arm; True if accepted."""
        return self.inner.arm()

    def disarm(self) -> None:
        """Disarm."""
        self.inner.disarm()

    def set_mode(self, mode: FlightMode) -> bool:
        """Command ``mode`` (remembered as commanded); True if accepted."""
        self.commanded.add(mode)
        return self.inner.set_mode(mode)

    def takeoff(self, altitude_m: float) -> bool:
        """Take off to ``altitude_m`` (m); True if accepted."""
        return self.inner.takeoff(altitude_m)

    def send_setpoint(self, sp: Setpoint) -> None:
        """Send a GUIDED setpoint."""
        self.inner.send_setpoint(sp)
