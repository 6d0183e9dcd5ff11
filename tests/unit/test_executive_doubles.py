"""Test doubles for the executive: a kinematic vehicle, a roof plane and a nailer.

NOT a simulator. This module holds no tests (its name only follows the test-file pattern of
the executive's files); the executive's tests import it. The vehicle is a first-order point
mass that follows the setpoint (``p' = v_sp + (p_sp - p) / tau``) with the plan's hover
attitude; the roof is the deck rectangle of the mission: the tooltip compresses into it up to
the tool's travel and is stopped there (a rigid stop), the switch closes at
``switch_fraction`` of the travel (compression = penetration). The nailer fires once per
press after the relay has been closed with the switch pressed for ``hold_s``. Faults are
injected on the clock (:class:`Faults`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from aeroroof.geometry.rotations import euler_zyx_from_matrix
from aeroroof.guidance.plan import MissionPlan
from aeroroof.interfaces import FireEvent, FlightMode, Setpoint, VehicleState

PHYSICS_HZ = 200.0
"""Double's integration rate (Hz)."""
TRACK_TAU_S = 0.2
"""First-order tracking time constant of the kinematic vehicle (s)."""
LAND_MODE_SPEED_M_S = 0.5
"""Descent speed in LAND mode (m/s)."""
LANDED_TOL_M = 2e-3
"""Within this of the ground the vehicle is landed (m)."""
LANDED_SPEED_M_S = 0.05
"""Below this speed on the ground the vehicle is landed (m/s)."""
CLOCK_EPS = 1e-9
"""Clock comparison tolerance (s)."""


@dataclass
class Faults:
    """Fault injection schedule on the double's clock (s); None = never."""

    stuck_switch_from: float | None = None
    estimate_lost_from: float | None = None
    estimate_lost_until: float = math.inf
    link_lost_from: float | None = None
    link_lost_until: float = math.inf
    tilt_from: float | None = None
    tilt_until: float = math.inf
    tilt_rad: float = math.radians(25.0)
    gust_from: float | None = None
    gust_until: float = math.inf
    gust_velocity_G: tuple[float, float, float] = (0.0, 1.5, 0.0)
    battery_drain_per_s: float = 0.0
    battery_start: float = 1.0
    roof_offset_m: float = 0.0
    """The physical roof is this far (m) along +z_R from where the plan believes it is."""
    slip_velocity_R: tuple[float, float] = (0.0, 0.0)
    """In-plane velocity (x_R, y_R) of the vehicle while the tip is pressed (m/s)."""
    slip_from: float = 0.0
    slip_until: float = math.inf
    switch_dropout_every_s: float | None = None
    """While pressed, the switch reads open for one physics step this often (s)."""
    arm_refused: bool = False
    fire_hold_s: float | None = None
    """Nailer hold time (s); None: the mission tool's."""

    def active(self, start: float | None, t: float, until: float = math.inf) -> bool:
        return start is not None and start - CLOCK_EPS <= t < until


@dataclass
class RelayLog:
    """What the nailer saw: relay commands with the clock."""

    closed_at: list[float] = field(default_factory=list)


class KinematicWorld:
    """The double's world: vehicle, roof, switch and nailer on one clock."""

    def __init__(self, plan: MissionPlan, faults: Faults | None = None) -> None:
        self.plan = plan
        self.faults = Faults() if faults is None else faults
        m = plan.mission
        self.dt = 1.0 / PHYSICS_HZ
        self.n = 0
        self.p = np.array(plan.segments[0].state(plan.segments[0].t_start)[0], float)
        self.v = np.zeros(3)
        self.ground_z = float(self.p[2])
        self.sp = Setpoint(self.p.copy())
        self.armed = False
        self.mode = FlightMode.STABILIZE
        self.battery = self.faults.battery_start
        self.R_V2G = plan.R_V2G
        self.p_tip_V = plan.p_tip_V
        self.T_R2G = plan.T_R2G
        self.T_G2R = plan.T_R2G.inverse()
        self.n_G = plan.T_R2G.R[:, 2]
        self.deck = (m.roof.deck_length_m, m.roof.deck_width_m)
        self.travel = m.tool.travel_m
        self.switch_at = m.tool.switch_fraction * m.tool.travel_m
        self.compression = 0.0
        self.relay = False
        self.press_s = 0.0
        self.fired_this_press = False
        self.hold_s = (
            m.tool.fire_hold_s if self.faults.fire_hold_s is None else self.faults.fire_hold_s
        )
        self.fire_events: list[FireEvent] = []
        self.all_fires: list[float] = []
        self.relay_log = RelayLog()
        self.last_state: VehicleState | None = None

    @property
    def t(self) -> float:
        return self.n * self.dt

    def tip_R(self, p: np.ndarray) -> np.ndarray:
        """Tooltip in R (m) for vehicle position p (G), hover attitude."""
        return self.T_G2R @ (p + self.R_V2G @ self.p_tip_V)

    def _on_deck(self, tip_R: np.ndarray) -> bool:
        return 0.0 <= tip_R[0] <= self.deck[0] and 0.0 <= tip_R[1] <= self.deck[1]

    def switch(self) -> bool:
        f = self.faults
        if f.active(f.stuck_switch_from, self.t):
            return True
        pressed = self.compression >= self.switch_at
        if pressed and f.switch_dropout_every_s is not None:
            period = round(f.switch_dropout_every_s / self.dt)
            if self.n % period == 0:
                return False
        return pressed

    def step(self) -> None:
        f = self.faults
        t = self.t
        if self.armed:
            if self.mode is FlightMode.LAND:
                v_cmd = np.array([0.0, 0.0, LAND_MODE_SPEED_M_S])
            else:
                v_cmd = self.sp.v_G + (self.sp.p_G - self.p) / TRACK_TAU_S
            if f.active(f.gust_from, t, f.gust_until):
                v_cmd = v_cmd + np.asarray(f.gust_velocity_G)
            p_new = self.p + v_cmd * self.dt
            tip = self.tip_R(p_new)
            depth = tip[2] - f.roof_offset_m
            if self._on_deck(tip) and depth > self.travel:
                p_new = p_new - (depth - self.travel) * self.n_G
                depth = self.travel
            slipping = f.active(f.slip_from, t, f.slip_until)
            if slipping and self._on_deck(tip) and depth >= self.switch_at:
                vx, vy = f.slip_velocity_R
                p_new = p_new + self.T_R2G.rotate(np.array([vx, vy, 0.0])) * self.dt
            p_new[2] = min(p_new[2], self.ground_z)
            self.v = (p_new - self.p) / self.dt
            self.p = p_new
            self.compression = (
                float(np.clip(depth, 0.0, self.travel)) if self._on_deck(tip) else 0.0
            )
        else:
            self.v = np.zeros(3)
        self.battery = max(0.0, self.battery - f.battery_drain_per_s * self.dt)
        self.n += 1
        # The nailer: one fire per press, after hold_s with the relay closed.
        if self.relay and self.switch():
            self.press_s += self.dt
            if self.press_s >= self.hold_s - CLOCK_EPS and not self.fired_this_press:
                self.fired_this_press = True
                self.fire_events.append(FireEvent(self.t))
                self.all_fires.append(self.t)
        else:
            self.press_s = 0.0
            if not self.switch():
                self.fired_this_press = False

    @property
    def landed(self) -> bool:
        return (
            self.p[2] >= self.ground_z - LANDED_TOL_M
            and float(np.linalg.norm(self.v)) < LANDED_SPEED_M_S
        )


class KinematicAutopilot:
    """Autopilot Protocol over :class:`KinematicWorld`."""

    def __init__(self, world: KinematicWorld) -> None:
        self.world = world
        self.setpoints: list[tuple[float, Setpoint]] = []
        self.modes: list[FlightMode] = []

    def time_s(self) -> float:
        return self.world.t

    def wait_until(self, t_s: float) -> None:
        n_target = math.ceil(t_s / self.world.dt - CLOCK_EPS)
        while self.world.n < n_target:
            self.world.step()

    def state(self) -> VehicleState:
        w, f = self.world, self.world.faults
        if f.active(f.link_lost_from, w.t, f.link_lost_until) and w.last_state is not None:
            return w.last_state
        yaw, pitch, roll = euler_zyx_from_matrix(w.R_V2G)
        if f.active(f.tilt_from, w.t, f.tilt_until):
            roll += f.tilt_rad
        st = VehicleState(
            t=w.t,
            p_G=w.p.copy(),
            v_G=w.v.copy(),
            euler=np.array([yaw, pitch, roll]),
            omega_V=np.zeros(3),
            armed=w.armed,
            landed=w.landed,
            position_healthy=not f.active(f.estimate_lost_from, w.t, f.estimate_lost_until),
            battery_fraction=w.battery,
            mode=w.mode,
        )
        w.last_state = st
        return st

    def arm(self) -> bool:
        if self.world.faults.arm_refused:
            return False
        self.world.armed = True
        return True

    def disarm(self) -> None:
        self.world.armed = False

    def set_mode(self, mode: FlightMode) -> bool:
        self.world.mode = mode
        self.modes.append(mode)
        return True

    def takeoff(self, altitude_m: float) -> bool:
        return self.world.armed and altitude_m > 0.0

    def send_setpoint(self, sp: Setpoint) -> None:
        self.setpoints.append((self.world.t, sp))
        if self.world.mode is FlightMode.GUIDED:
            self.world.sp = sp


class KinematicNailer:
    """Nailer Protocol over :class:`KinematicWorld`."""

    def __init__(self, world: KinematicWorld) -> None:
        self.world = world

    def switch_pressed(self) -> bool:
        return self.world.switch()

    def set_relay(self, closed: bool) -> None:
        if closed:
            self.world.relay_log.closed_at.append(self.world.t)
        self.world.relay = bool(closed)

    def relay_closed(self) -> bool:
        return self.world.relay

    def poll_fired(self) -> list[FireEvent]:
        out, self.world.fire_events = self.world.fire_events, []
        return out


def make_double(
    plan: MissionPlan, faults: Faults | None = None
) -> tuple[KinematicWorld, KinematicAutopilot, KinematicNailer]:
    """World, autopilot and nailer sharing one clock."""
    w = KinematicWorld(plan, faults)
    return w, KinematicAutopilot(w), KinematicNailer(w)
