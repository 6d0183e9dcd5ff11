"""Simulator backend of the executive: an ``Autopilot`` and a ``Nailer`` over one world.

:class:`SimAutopilot` implements the ``Autopilot`` Protocol and :class:`SimNailer` the
``Nailer`` Protocol, both over one :class:`SimWorld`.

Modes follow ArduCopter: GUIDED follows the last setpoint; BRAKE and LOITER hold the position
where they were entered; LAND descends at LAND_SPEED holding x/y and disarms once the land
detector triggers; RTL climbs to the hold altitude, flies above the take-off point and lands
(with ``sim.rtl.enabled``: ArduCopter's RTL of :mod:`aeroroof.sim.rtl`, RTL_ALT and all).
As in ArduPilot (FS_EKF_ACTION = 1) an unhealthy position estimate for FS_EKF_DELAY_S switches
to LAND.

With ``sim.command.enabled`` the GUIDED setpoints travel over a simulated MAVLink link
(:mod:`aeroroof.sim.command_path`): they reach the vehicle at the stream rate, late and
jittered, and are advanced every controller tick as ArduCopter advances GUIDED targets (with
GUID_TIMEOUT); the executive reads the state delayed by the downlink. The on-board modes
(take-off climb, BRAKE, LOITER, LAND, RTL) are unaffected.

A setpoint with an ``attitude`` is a SET_ATTITUDE_TARGET (GUID_OPTIONS bit 3, thrust as
thrust): GUIDED flies it in its Angle sub-mode (:mod:`aeroroof.sim.guided_attitude`) until a
position target arrives or a mode change; without a newer one for GUID_TIMEOUT
(``sim.command.guid_timeout_s``, counted from its arrival) the vehicle levels and holds zero
climb rate, as ArduCopter does.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from aeroroof.guidance.guided_target import AdvancingTarget, GuidedTarget
from aeroroof.interfaces import AttitudeTarget, FireEvent, FlightMode, Setpoint, VehicleState
from aeroroof.sim.command_path import CommandLink
from aeroroof.sim.gains import CM_PER_M
from aeroroof.sim.guided_attitude import ATT_OFF, ATT_THRUST, ATT_TIMED_OUT
from aeroroof.sim.ramp import LineRamp
from aeroroof.sim.rtl import RtlFlight, RtlPhase, stopping_offset
from aeroroof.sim.world import SimWorld

__all__ = ["SimAutopilot", "SimNailer", "FS_EKF_DELAY_S"]

#: Seconds of unhealthy estimate before the EKF failsafe lands (ArduPilot: about 1 s).
FS_EKF_DELAY_S = 1.0
#: Clock comparisons tolerate this much rounding (s).
TIME_EPS_S = 1e-9
#: RTL: horizontal arrival tolerance before the final descent (m).
RTL_ARRIVE_M = 0.05

_Target = Callable[[float], Setpoint]

_LANDING_MODES = (FlightMode.LAND, FlightMode.RTL)
"""Modes that disarm once landed (looked up once, not every controller tick)."""


class SimAutopilot:
    """ArduPilot-like autopilot over a :class:`SimWorld` (implements ``Autopilot``).

    Parameters
    ----------
    world
        The simulated vehicle and scene.
    ekf_failsafe
        Land after FS_EKF_DELAY_S of unhealthy estimate.
    command_path
        Put the simulated MAVLink link between the executive and the vehicle; None: as
        ``sim.command.enabled`` says. The SITL server passes False (its link is real).

    Attributes
    ----------
    command_link : CommandLink or None
        The simulated link when it is on (its ``uplink.log`` lists every message).
    """

    def __init__(
        self, world: SimWorld, ekf_failsafe: bool = True, command_path: bool | None = None
    ) -> None:
        self.world = world
        self.ekf_failsafe = ekf_failsafe
        cmd = world.mission.sim.command
        on = cmd.enabled if command_path is None else command_path
        self.command_link = (
            CommandLink(cmd, world.seed, world.readout.estimated_state()) if on else None
        )
        self._cmd: AdvancingTarget | None = None
        self._cmd_row = np.zeros(10)
        self._mode = FlightMode.GUIDED
        world.mode = self._mode
        self._guided: Setpoint | None = None
        self._target: _Target | None = None
        self._unhealthy_since: float | None = None
        self._rtl_phase = 0
        self._rtl_ramp: LineRamp | None = None
        self._rtl: RtlFlight | None = None
        self._land: _Target | None = None
        self._att: AttitudeTarget | None = None
        self._att_t = -np.inf
        self._att_written = ATT_OFF
        """The GUIDED attitude target in force (None: position targets) and its arrival (s)."""
        self._att_timeout_s: float | None = None
        """GUID_TIMEOUT of attitude targets (s) set by :meth:`set_attitude_timeout`."""
        self.tick_hooks: list[Callable[[float], None]] = []
        """Called with the sim time after every controller tick (the vehicle script, the GCS
        failsafe of :mod:`aeroroof.sim.ground_link`); empty by default."""

    # ------------------------------------------------------------------ clock
    def time_s(self) -> float:
        """Sim time (s)."""
        return self.world.t

    def wait_until(self, t_s: float) -> None:
        """Step the world at the controller rate until its clock reaches ``t_s``."""
        w = self.world
        while w.t < t_s - TIME_EPS_S:
            self._tick()
        w.check_stable()  # once per executive tick: a diverged world ends the run

    def _tick(self) -> None:
        w = self.world
        sp: Setpoint | None
        if self.command_link is not None:
            self._step_linked(self.command_link)
        else:
            if self._target is not None:
                sp = self._target(w.t)
            else:
                sp = self._guided
            self._apply_attitude(self._target is None and self._mode is FlightMode.GUIDED)
            w.step(sp)
        if self.ekf_failsafe and w.armed:
            self._check_ekf()
        if self._mode in _LANDING_MODES and w.armed and w.landed:
            if self._mode is FlightMode.LAND or self._rtl_landing():
                w.disarm()
        for hook in self.tick_hooks:
            hook(w.t)

    def _step_linked(self, link: CommandLink) -> None:
        """One tick with the link: take the arrivals, advance the GUIDED target, step."""
        w = self.world
        t = w.t
        for msg in link.uplink.arrivals(t):
            if self._mode is FlightMode.GUIDED:  # ArduCopter ignores targets in other modes
                if msg.sp.attitude is not None:
                    self._att, self._att_t = msg.sp.attitude, t
                else:
                    self._att = None
                    self._cmd = AdvancingTarget(link.target_of(msg, t), link.cfg.guid_timeout_s)
                self._target = None  # a GUIDED target ends a take-off climb
        self._apply_attitude(self._target is None and self._mode is FlightMode.GUIDED)
        if self._target is not None:
            w.step(self._target(t))
        elif self._mode is FlightMode.GUIDED and self._cmd is not None:
            self._cmd.row_at(t, self._cmd_row)
            w.step_array(self._cmd_row)
        else:
            w.step(self._guided)
        down = link.downlink
        if down is not None and down.due(w.t):
            down.sample(w.t, w.readout.estimated_state())

    def _apply_attitude(self, guided: bool) -> None:
        """Write this tick's Angle sub-mode (or position targets) into the world."""
        att = self._att if guided else None
        if att is None:
            if self._att_written != ATT_OFF:
                self.world.set_attitude_target(None, ATT_OFF)
                self._att_written = ATT_OFF
            return
        timeout = self._att_timeout_s
        if timeout is None:
            timeout = self.world.mission.sim.command.guid_timeout_s
        late = self.world.t - self._att_t > timeout + TIME_EPS_S
        self._att_written = ATT_TIMED_OUT if late else ATT_THRUST
        self.world.set_attitude_target(att, self._att_written)

    def _hold_target(self, sp: Setpoint) -> AdvancingTarget:
        """Make a position-only GUIDED target (held indefinitely, no GUID_TIMEOUT effect)."""
        g = GuidedTarget(
            np.array(sp.p_G, float), np.zeros(3), np.zeros(3), float(sp.yaw), self.world.t
        )
        return AdvancingTarget(g, self.world.mission.sim.command.guid_timeout_s)

    def _check_ekf(self) -> None:
        S = self.world
        if S.readout.position_healthy:
            self._unhealthy_since = None
            return
        if self._unhealthy_since is None:
            self._unhealthy_since = S.t
        elif S.t - self._unhealthy_since >= FS_EKF_DELAY_S and self._mode is not FlightMode.LAND:
            self.set_mode(FlightMode.LAND)

    # ------------------------------------------------------------------ state, arming
    def state(self) -> VehicleState:
        """Estimated state (what ArduPilot's EKF reports), as the link delivers it when on."""
        link = self.command_link
        if link is None or link.downlink is None:
            return self.world.readout.estimated_state()
        # the delayed kinematics with the current flags: the estimate is not built for them
        return link.downlink.state_with(self.world.t, *self.world.readout.estimate_flags())

    def arm(self) -> bool:
        """Arm when landed, the estimate is healthy and the battery above the threshold."""
        return self.world.arm()

    def disarm(self) -> None:
        """Disarm (motors off)."""
        self.world.disarm()

    @property
    def mode(self) -> FlightMode:
        """Current flight mode."""
        return self._mode

    # ------------------------------------------------------------------ modes
    def _hold_here(self) -> Setpoint:
        st = self.world.readout.estimated_state()
        return Setpoint(p_G=st.p_G.copy(), yaw=float(st.euler[0]))

    def set_mode(self, mode: FlightMode) -> bool:
        """Change mode; STABILIZE (manual) is refused."""
        w = self.world
        if mode is FlightMode.STABILIZE:
            return False
        self._target = None
        if mode is not FlightMode.GUIDED or self._mode is not FlightMode.GUIDED:
            self._att = None  # a mode change ends the Angle sub-mode
        if mode is FlightMode.GUIDED:
            if self._guided is None or (
                self._guided.attitude is not None and self._mode is not FlightMode.GUIDED
            ):
                self._guided = self._hold_here()
            linked = self.command_link is not None
            if linked and (self._mode is not FlightMode.GUIDED or self._cmd is None):
                # ArduCopter enters GUIDED holding where it is (pos_control_start).
                self._cmd = self._hold_target(self._hold_here())
        elif mode in (FlightMode.BRAKE, FlightMode.LOITER):
            self._guided = self._hold_here()
            if mode is FlightMode.LOITER and w.mission.sim.rtl.hold_stopping_point:
                # AC_Loiter::init_target: the stopping point (as LAND, _land_target)
                self._guided.p_G[:2] += self._stopping_offset()
        elif mode is FlightMode.LAND:
            self._target = self._land_target()
        elif mode is FlightMode.RTL:
            self._rtl_phase = 0
            self._rtl_ramp = None
            self._target = self._rtl_target
            if w.mission.sim.rtl.enabled:
                self._rtl = self._ardu_rtl()
                self._target = self._rtl.target
        self._mode = mode
        w.mode = mode
        return True

    def _stopping_offset(self) -> np.ndarray:
        """AC_PosControl's stopping point from the estimate, less the position (m), shape (2,)."""
        w = self.world
        g = w.gains
        v = np.asarray(w.readout.estimated_state().v_G, float)[:2]
        return stopping_offset(v, g.PSC_POSXY_P, g.WPNAV_ACCEL / CM_PER_M, g.WPNAV_SPEED / CM_PER_M)

    def _land_target(self) -> _Target:
        w = self.world
        hold = self._hold_here()
        xy = hold.p_G[:2].copy()
        if w.mission.sim.rtl.hold_stopping_point:
            xy = xy + self._stopping_offset()
        yaw = hold.yaw
        speed = w.gains.LAND_SPEED / CM_PER_M

        def target(t: float) -> Setpoint:
            # Velocity control in z as ArduPilot's LAND: the position target follows the estimate.
            z = float(w.readout.p_est_G[2])
            return Setpoint(
                p_G=np.array([xy[0], xy[1], z]), v_G=np.array([0.0, 0.0, speed]), yaw=yaw
            )

        return target

    def _rtl_landing(self) -> bool:
        """Whether RTL has reached its final descent (the land detector may disarm)."""
        if self.world.mission.sim.rtl.enabled:
            return self._rtl is not None and self._rtl.phase is RtlPhase.LAND
        return self._rtl_phase == 2

    def _ardu_rtl(self) -> RtlFlight:
        """ArduCopter's RTL from the estimate (``sim.rtl``, :mod:`aeroroof.sim.rtl`).

        Home is where the vehicle armed: resting on its gear above the take-off point.
        """
        w = self.world
        g = w.gains
        home = w.readout.takeoff_G - np.array([0.0, 0.0, w.mission.vehicle.landed_height_m])
        return RtlFlight(
            w.readout.p_est_G,
            home,
            w.readout.yaw0,
            w.mission.sim.rtl,
            (g.WPNAV_SPEED_UP / CM_PER_M, g.WPNAV_ACCEL_Z / CM_PER_M),
            (g.WPNAV_SPEED / CM_PER_M, g.WPNAV_ACCEL / CM_PER_M),
            self._land_target,
            w.t,
        )

    def _rtl_target(self, t: float) -> Setpoint:
        w = self.world
        g = w.gains
        est = w.readout.p_est_G
        yaw = w.readout.yaw0
        if self._rtl_ramp is None:
            p0 = np.array(est)
            z_rtl = min(float(p0[2]), float(w.readout.takeoff_G[2] - w.readout.hold_altitude_m))
            climb = np.array([p0[0], p0[1], z_rtl])
            self._rtl_ramp = LineRamp(
                p0, climb, g.WPNAV_SPEED_UP / CM_PER_M, g.WPNAV_ACCEL_Z / CM_PER_M, t
            )
        ramp = self._rtl_ramp
        if t >= ramp.t_end and self._rtl_phase == 0:
            home = np.array([w.readout.takeoff_G[0], w.readout.takeoff_G[1], ramp.p1[2]])
            self._rtl_ramp = LineRamp(
                ramp.p1, home, g.WPNAV_SPEED / CM_PER_M, g.WPNAV_ACCEL / CM_PER_M, t
            )
            self._rtl_phase = 1
            ramp = self._rtl_ramp
        if self._rtl_phase == 1 and t >= ramp.t_end:
            d = np.linalg.norm(np.asarray(est[:2]) - ramp.p1[:2])
            if d <= RTL_ARRIVE_M or t >= ramp.t_end + FS_EKF_DELAY_S:
                self._rtl_phase = 2
                self._land = self._land_target()
        if self._rtl_phase == 2 and self._land is not None:
            return self._land(t)
        p, v, a = ramp.at(t)
        return Setpoint(p_G=p, v_G=v, a_G=a, yaw=yaw)

    def takeoff(self, altitude_m: float) -> bool:
        """Climb to ``altitude_m`` above the take-off point in GUIDED (armed, landed)."""
        w = self.world
        if not w.armed or self._mode is not FlightMode.GUIDED or altitude_m <= 0.0:
            return False
        g = w.gains
        p0 = w.readout.p_est_G
        p1 = np.array([p0[0], p0[1], float(w.readout.takeoff_G[2]) - altitude_m])
        ramp = LineRamp(p0, p1, g.WPNAV_SPEED_UP / CM_PER_M, g.WPNAV_ACCEL_Z / CM_PER_M, w.t)
        yaw = w.readout.yaw0
        self._guided = Setpoint(p_G=p1, yaw=yaw)
        if self.command_link is not None:  # held after the climb until a target arrives
            self._cmd = self._hold_target(self._guided)

        def target(t: float) -> Setpoint:
            if t >= ramp.t_end:
                self._target = None
            p, v, a = ramp.at(t)
            return Setpoint(p_G=p, v_G=v, a_G=a, yaw=yaw)

        self._target = target
        return True

    def set_attitude_timeout(self, timeout_s: float | None) -> None:
        """Time attitude targets out after ``timeout_s`` (s) from their arrival.

        For a vehicle that owns GUID_TIMEOUT as a parameter (``aeroroof sitl``); None: the
        mission's ``sim.command.guid_timeout_s``.
        """
        self._att_timeout_s = timeout_s

    def hover_throttle(self) -> float:
        """Return the learned hover throttle (MOT_THST_HOVER, thrust fraction 0..1).

        What a PARAM_REQUEST_READ reads in flight: ArduCopter updates the parameter while it
        learns (MOT_HOVER_LEARN 1 or 2).
        """
        return self.world.readout.hover_throttle

    def send_setpoint(self, sp: Setpoint) -> None:
        """GUIDED target (held until the next); ignored in other modes, as ArduPilot does.

        With the link on the ground station streams it; the vehicle applies it on arrival.
        """
        if self.command_link is not None:
            self.command_link.uplink.give(sp, self.world.t)
            return
        if self._mode is FlightMode.GUIDED:
            self._guided = sp
            self._target = None
            self._att = sp.attitude
            self._att_t = self.world.t


class SimNailer:
    """The nailgun's relay and limit switch on a :class:`SimWorld` (implements ``Nailer``).

    The world models the sequential trigger: with the relay closed and the switch pressed
    together for ``hold_s`` it fires once (``world.nailgun.fire``) and re-arms after the switch
    releases. ``nail`` labels the fires (the executive may set it before closing the relay).
    """

    def __init__(self, world: SimWorld, hold_s: float | None = None) -> None:
        self.world = world
        world.nailgun.set_fire_hold(world.mission.tool.fire_hold_s if hold_s is None else hold_s)
        self.nail: int | None = None

    def switch_pressed(self) -> bool:
        """Limit switch (including an injected stuck fault)."""
        return self.world.nailgun.switch_pressed

    def set_relay(self, closed: bool) -> None:
        """Close or open the trigger relay."""
        self.world.nailgun.set_relay(closed, self.nail)

    def relay_closed(self) -> bool:
        """Commanded relay state."""
        return self.world.nailgun.relay_closed

    def poll_fired(self) -> list[FireEvent]:
        """Return the fires since the last poll (the sequential trigger's, in order)."""
        return self.world.nailgun.pop_fire_events()
