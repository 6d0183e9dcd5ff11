"""The vehicle interfaces every layer shares: setpoints, vehicle state, modes and two Protocols.

Every backend (the in-process MuJoCo simulator, MAVLink to ArduPilot or to our simulated
vehicle, the GPIO nailer) implements :class:`Autopilot` and/or :class:`Nailer`. The executive
never reads wall time: it runs on :meth:`Autopilot.time_s`, and advances with
:meth:`Autopilot.wait_until`, so a simulation can run faster than real time.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = [
    "AttitudeTarget",
    "Autopilot",
    "FireEvent",
    "FlightMode",
    "Nailer",
    "Setpoint",
    "VehicleState",
]


class FlightMode(str, Enum):
    """Autopilot modes the executive uses (ArduPilot Copter custom_mode numbers)."""

    STABILIZE = "STABILIZE"
    GUIDED = "GUIDED"
    LOITER = "LOITER"
    RTL = "RTL"
    LAND = "LAND"
    BRAKE = "BRAKE"

    @property
    def ardupilot_number(self) -> int:
        """ArduCopter custom_mode number."""
        return _ARDUPILOT_NUMBERS[self._value_]


_ARDUPILOT_NUMBERS = {"STABILIZE": 0, "GUIDED": 4, "LOITER": 5, "RTL": 6, "LAND": 9, "BRAKE": 17}
"""ArduCopter custom_mode number of each mode (value): one table, not one per call."""


@dataclass(frozen=True)
class AttitudeTarget:
    """A GUIDED attitude and thrust target (SET_ATTITUDE_TARGET with GUID_OPTIONS bit 3).

    ArduCopter flies it in GUIDED's Angle sub-mode: the attitude through the angle controller,
    the thrust as the throttle (with the angle boost), the position controller idle; without a
    new one for GUID_TIMEOUT it levels and holds zero climb rate.

    Attributes
    ----------
    roll, pitch, yaw : float
        Attitude target, ZYX Euler angles of V in G (rad).
    thrust : float
        Throttle, a thrust fraction 0..1 (ArduPilot's linearised throttle).
    """

    roll: float
    pitch: float
    yaw: float
    thrust: float


@dataclass(frozen=True)
class Setpoint:
    """A position/velocity/acceleration/yaw target for the vehicle (GUIDED-mode style).

    Attributes
    ----------
    p_G : ndarray, shape (3,)
        Vehicle position target in G, NED (m).
    v_G : ndarray, shape (3,)
        Velocity feed-forward in G (m/s).
    a_G : ndarray, shape (3,)
        Acceleration feed-forward in G (m/s^2).
    yaw : float
        Heading target psi (rad).
    attitude : AttitudeTarget or None
        When set, the target is this attitude and thrust instead (SET_ATTITUDE_TARGET);
        ``p_G`` etc. then only say where the ground believes the vehicle is held.
    """

    p_G: np.ndarray
    v_G: np.ndarray = field(default_factory=lambda: np.zeros(3))
    a_G: np.ndarray = field(default_factory=lambda: np.zeros(3))
    yaw: float = 0.0
    attitude: AttitudeTarget | None = None


@dataclass(frozen=True)
class VehicleState:
    """The vehicle as an autopilot reports it (its estimate, not the truth).

    Attributes
    ----------
    t : float
        Autopilot clock (s).
    p_G, v_G : ndarray, shape (3,)
        Position (m) and velocity (m/s) in G, NED.
    euler : ndarray, shape (3,)
        Attitude as ZYX Euler angles (yaw, pitch, roll) (rad), ``R_V2G = Rz Ry Rx``.
    omega_V : ndarray, shape (3,)
        Body rates in V, FRD (rad/s).
    armed : bool
        Motors armed.
    landed : bool
        On the ground (autopilot's land detector).
    position_healthy : bool
        The position estimate is valid (e.g. motion capture fresh).
    battery_fraction : float
        Remaining battery capacity, 0..1.
    mode : FlightMode
        Current flight mode.
    crashed : bool
        The autopilot reports a crash and has stopped the motors (the simulator: a propeller
        or arm touched something; ArduPilot's crash check disarms in flight and says
        "Crash: Disarming"). A backend that cannot tell leaves it False.
    """

    t: float
    p_G: np.ndarray
    v_G: np.ndarray
    euler: np.ndarray
    omega_V: np.ndarray
    armed: bool
    landed: bool
    position_healthy: bool
    battery_fraction: float
    mode: FlightMode
    crashed: bool = False

    @property
    def tilt(self) -> float:
        """Angle between the body z axis and the ground z axis (rad)."""
        _, pitch, roll = self.euler
        # min/max clamp as np.clip does (NaN passes through both), without its dispatch
        return float(np.arccos(min(max(np.cos(pitch) * np.cos(roll), -1.0), 1.0)))


@dataclass(frozen=True)
class FireEvent:
    """The nailer fired.

    Attributes
    ----------
    t : float
        Autopilot clock at the fire (s).
    nail : int | None
        Nail index the executive had armed the relay for (from 1), if known.
    """

    t: float
    nail: int | None = None


@runtime_checkable
class Autopilot(Protocol):
    """A flight controller the executive commands."""

    def time_s(self) -> float:
        """Return the autopilot's clock (s)."""
        ...

    def wait_until(self, t_s: float) -> None:
        """Return once the autopilot clock has reached ``t_s`` (a simulator steps to it)."""
        ...

    def state(self) -> VehicleState:
        """Latest estimated state."""
        ...

    def arm(self) -> bool:
        """Arm the motors; True on success (arming checks passed)."""
        ...

    def disarm(self) -> None:
        """Disarm the motors."""
        ...

    def set_mode(self, mode: FlightMode) -> bool:
        """Change flight mode; True when accepted."""
        ...

    def takeoff(self, altitude_m: float) -> bool:
        """Start a take-off to ``altitude_m`` above the take-off point; True when accepted."""
        ...

    def send_setpoint(self, sp: Setpoint) -> None:
        """Send a GUIDED position/velocity/acceleration/yaw target (held until the next)."""
        ...


@runtime_checkable
class Nailer(Protocol):
    """The nailgun's relay (trigger) and tooltip limit switch."""

    def switch_pressed(self) -> bool:
        """Tooltip limit switch state (debounced)."""
        ...

    def set_relay(self, closed: bool) -> None:
        """Close (True) or open (False) the trigger relay."""
        ...

    def relay_closed(self) -> bool:
        """Commanded relay state."""
        ...

    def poll_fired(self) -> list[FireEvent]:
        """Fire events since the last poll (empty when the tool cannot sense a fire)."""
        ...
