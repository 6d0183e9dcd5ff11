"""A kinematic stand-in vehicle for exercising MAVLink links quickly (NOT the simulator).

:class:`KinematicVehicle` implements ``Autopilot``: a point mass that follows the GUIDED target
with a first-order lag (``p' = v_sp + (p_sp - p) / tau``) at the plan's hover attitude; BRAKE
and LOITER hold the position where they were entered, LAND descends at ``land_speed_m_s`` and
disarms on the ground, RTL climbs to ``rtl_alt_m``, returns above home, then lands. The deck
is rigid: over its outline the vehicle is stopped where the uncompressed tip is the tool's
full travel into the deck (the tool bottomed out), its velocity into the deck removed; no
force is modelled, so the press holds wherever the setpoint lies beyond the deck.
:class:`KinematicNailer` implements ``Nailer`` against the mission's roof plane: the switch
reads pressed while the uncompressed tip is at least ``switch_fraction`` of the tool's travel
into the deck, and a fire happens
after the relay has been closed with the switch pressed for the tool's ``fire_hold_s``.
Used by ``aeroroof sitl --vehicle kinematic`` and the link tests; the physics live in
:mod:`aeroroof.sim`.
"""

from __future__ import annotations

import numpy as np

from aeroroof.geometry.rotations import euler_zyx_from_matrix
from aeroroof.guidance.plan import MissionPlan
from aeroroof.interfaces import FireEvent, FlightMode, Setpoint, VehicleState

__all__ = ["KinematicNailer", "KinematicVehicle"]

STEP_HZ = 400.0
"""Integration rate (Hz), ArduPilot's main loop."""
TRACK_TAU_S = 0.2
"""First-order tracking time constant (s)."""
LAND_SPEED_M_S = 0.5
"""Descent speed in LAND (m/s)."""
RTL_ALT_M = 3.0
"""RTL climbs to this height above home first (m)."""
RTL_SPEED_M_S = 1.0
"""RTL horizontal and climb speed (m/s)."""
ARRIVE_TOL_M = 0.05
"""Close enough to an RTL waypoint (m)."""
LANDED_TOL_M = 2e-3
"""Within this height of the ground the vehicle is landed (m)."""
BATTERY_DRAIN_PER_S = 1.0 / 720.0
"""Battery use while armed (fraction per second: 12 minutes of hover)."""
_CLOCK_EPS = 1e-9


class KinematicVehicle:
    """First-order point mass with ArduPilot-like modes (implements ``Autopilot``).

    Parameters
    ----------
    plan
        Gives the take-off point (home, on the ground) and the hover attitude.
    """

    def __init__(self, plan: MissionPlan) -> None:
        g = plan.mission.guidance
        self.home_G = np.asarray(g.takeoff_G_m, float)
        self.ground_z = float(self.home_G[2])
        self.p = self.home_G.copy()
        self.v = np.zeros(3)
        self.euler = np.array(euler_zyx_from_matrix(plan.R_V2G), float)
        self.t = 0.0
        self.dt = 1.0 / STEP_HZ
        self.mode = FlightMode.STABILIZE
        self.armed = False
        self.battery = 1.0
        self._sp: Setpoint | None = None
        self._hold = self.p.copy()
        self._rtl_leg = 0
        m = plan.mission
        self._T_G2R = plan.T_R2G.inverse()
        self._n_G = np.asarray(plan.T_R2G.R[:, 2], float)  # z_R, into the deck
        self._tip_G = np.asarray(plan.R_V2G, float) @ np.asarray(plan.p_tip_V, float)
        self._deck = (m.roof.deck_length_m, m.roof.deck_width_m)
        self._travel = m.tool.travel_m

    # -------------------------------------------------------------------- Autopilot
    def time_s(self) -> float:
        """Return the vehicle clock (s), in whole steps of 1 / :data:`STEP_HZ`."""
        return self.t

    def wait_until(self, t_s: float) -> None:
        """Integrate at :data:`STEP_HZ` until the clock reaches ``t_s`` (s)."""
        while self.t + _CLOCK_EPS < t_s:
            self._step()

    def state(self) -> VehicleState:
        """Return the exact state (no estimator: the position is always healthy, no body rates)."""
        return VehicleState(
            t=self.t,
            p_G=self.p.copy(),
            v_G=self.v.copy(),
            euler=self.euler.copy(),
            omega_V=np.zeros(3),
            armed=self.armed,
            landed=self.landed,
            position_healthy=True,
            battery_fraction=self.battery,
            mode=self.mode,
        )

    def arm(self) -> bool:
        """Arm in GUIDED, LOITER or STABILIZE (no other checks); True when armed."""
        if self.mode not in (FlightMode.GUIDED, FlightMode.LOITER, FlightMode.STABILIZE):
            return False
        self.armed = True
        return True

    def disarm(self) -> None:
        """Disarm and drop the GUIDED target."""
        self.armed = False
        self._sp = None

    def set_mode(self, mode: FlightMode) -> bool:
        """Enter ``mode`` (always accepted); BRAKE, LOITER and GUIDED hold the current position."""
        if mode in (FlightMode.BRAKE, FlightMode.LOITER, FlightMode.GUIDED):
            self._hold = self.p.copy()
        if mode is FlightMode.RTL:
            self._rtl_leg = 0
        if mode is FlightMode.GUIDED:
            self._sp = Setpoint(self.p.copy())
        self.mode = mode
        return True

    def takeoff(self, altitude_m: float) -> bool:
        """Climb to ``altitude_m`` (m) above home when armed in GUIDED; True when accepted."""
        if not self.armed or self.mode is not FlightMode.GUIDED:
            return False
        self._sp = Setpoint(self.home_G - np.array([0.0, 0.0, altitude_m]))
        return True

    def send_setpoint(self, sp: Setpoint) -> None:
        """Follow ``sp`` while in GUIDED (ignored in other modes)."""
        if self.mode is FlightMode.GUIDED:
            self._sp = sp

    # -------------------------------------------------------------------- dynamics
    @property
    def landed(self) -> bool:
        """Within :data:`LANDED_TOL_M` (m) of the ground."""
        return bool(self.p[2] >= self.ground_z - LANDED_TOL_M)

    def _target(self) -> tuple[np.ndarray, np.ndarray]:
        zero = np.zeros(3)
        if self.mode is FlightMode.GUIDED and self._sp is not None:
            return np.asarray(self._sp.p_G, float), np.asarray(self._sp.v_G, float)
        if self.mode is FlightMode.LAND:
            down = np.array([0.0, 0.0, LAND_SPEED_M_S])
            return np.array([self.p[0], self.p[1], self.ground_z]), down
        if self.mode is FlightMode.RTL:
            return self._rtl_target(), zero
        return self._hold, zero

    def _rtl_target(self) -> np.ndarray:
        up_z = self.ground_z - RTL_ALT_M
        legs = (
            np.array([self.p[0], self.p[1], min(self.p[2], up_z)]),
            np.array([self.home_G[0], self.home_G[1], min(self.p[2], up_z)]),
        )
        while self._rtl_leg < len(legs) and np.linalg.norm(legs[self._rtl_leg] - self.p) < (
            ARRIVE_TOL_M
        ):
            self._rtl_leg += 1
        if self._rtl_leg >= len(legs):
            self.mode = FlightMode.LAND
            return np.array([self.p[0], self.p[1], self.ground_z])
        return legs[self._rtl_leg]

    def _step(self) -> None:
        dt = self.dt
        self.t = round((self.t + dt) * STEP_HZ) / STEP_HZ
        if not self.armed:
            self.v = np.zeros(3)
            return
        self.battery = max(self.battery - BATTERY_DRAIN_PER_S * dt, 0.0)
        p_sp, v_sp = self._target()
        v = v_sp + (p_sp - self.p) / TRACK_TAU_S
        if self.mode is FlightMode.RTL:
            speed = float(np.linalg.norm(v))
            if speed > RTL_SPEED_M_S:
                v *= RTL_SPEED_M_S / speed
        self.v = v
        self.p = self.p + v * dt
        if self.p[2] > self.ground_z:
            self.p[2] = self.ground_z
            self.v[2] = 0.0
        self._stop_at_deck()
        if self.mode is FlightMode.LAND and self.landed:
            self.armed = False

    def _stop_at_deck(self) -> None:
        """Keep the uncompressed tip at most the tool's travel into the deck (over the outline)."""
        r = self._T_G2R @ (self.p + self._tip_G)
        on_deck = 0.0 <= r[0] <= self._deck[0] and 0.0 <= r[1] <= self._deck[1]
        excess = float(r[2]) - self._travel
        if on_deck and excess > 0.0:
            self.p = self.p - excess * self._n_G
            into = float(self.v @ self._n_G)
            if into > 0.0:
                self.v = self.v - into * self._n_G


class KinematicNailer:
    """Roof-plane contact, switch and hold-to-fire for :class:`KinematicVehicle` (``Nailer``)."""

    def __init__(self, vehicle: KinematicVehicle, plan: MissionPlan) -> None:
        self.vehicle = vehicle
        m = plan.mission
        self._T_G2R = plan.T_R2G.inverse()
        self._tip_V = plan.p_tip_V
        self._R_V2G = plan.R_V2G
        self._deck = (m.roof.deck_length_m, m.roof.deck_width_m)
        self._switch_at = m.tool.travel_m * m.tool.switch_fraction
        self._hold_s = m.tool.fire_hold_s
        self._relay = False
        self._pressed_since: float | None = None
        self._fired_this_press = False
        self._fires: list[FireEvent] = []
        self.fire_points_R: list[np.ndarray] = []
        """Tip position in R at each fire (m)."""

    def tip_R(self) -> np.ndarray:
        """Uncompressed tooltip in R (m)."""
        return self._T_G2R @ (self.vehicle.p + self._R_V2G @ self._tip_V)

    def switch_pressed(self) -> bool:
        """Tell whether the tip is on the deck and at least the switch point into it."""
        r = self.tip_R()
        on_deck = 0.0 <= r[0] <= self._deck[0] and 0.0 <= r[1] <= self._deck[1]
        return bool(on_deck and r[2] >= self._switch_at)

    def set_relay(self, closed: bool) -> None:
        """Close (True) or open (False) the trigger relay."""
        self._relay = bool(closed)

    def relay_closed(self) -> bool:
        """Return the commanded relay state."""
        return self._relay

    def poll_fired(self) -> list[FireEvent]:
        """Advance the fire logic to the vehicle's clock and return new fires."""
        t = self.vehicle.time_s()
        if self._relay and self.switch_pressed():
            if self._pressed_since is None:
                self._pressed_since = t
            if not self._fired_this_press and t - self._pressed_since >= self._hold_s - (
                _CLOCK_EPS
            ):
                self._fired_this_press = True
                self._fires.append(FireEvent(t))
                self.fire_points_R.append(self.tip_R())
        else:
            self._pressed_since = None
            if not self.switch_pressed():
                self._fired_this_press = False
        out, self._fires = self._fires, []
        return out
