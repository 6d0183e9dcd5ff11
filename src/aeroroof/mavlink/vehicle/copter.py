"""What the served vehicle does on its own, as ArduPilot Copter: modes, arming, relay, failsafe.

:class:`SitlCopter` holds the vehicle-side state the MAVLink endpoint keeps between ticks (the
latest :class:`VehicleState`, the GUIDED target, the GCS failsafe latch, the fire count, the
event record) and applies Copter's rules to commands: arming checks, mode changes (GUIDED only
with a healthy position), takeoff only armed in GUIDED, and the GCS failsafe (heartbeats from
SYSID_MYGCS missing for FS_GCS_TIMEOUT: RTL or LAND).

The nailer's relay is stock: MAV_CMD_DO_SET_RELAY latches it, and the vehicle itself never
opens it. What owns it is the same ``nail_interlock.lua`` a real ArduPilot runs, through
``lupa`` (:class:`~aeroroof.vehicle_script.host.NailScriptHost`): it closes the relay only
armed, in GUIDED, with the switch pressed and a fresh ENABLE, opens any relay it did not close,
and reports the switch, relay and fires as NAMED_VALUE_FLOAT.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from aeroroof.guidance.guided_target import GuidedTarget, advance_guided
from aeroroof.interfaces import (
    AttitudeTarget,
    Autopilot,
    FlightMode,
    Nailer,
    Setpoint,
    VehicleState,
)
from aeroroof.mavlink.link.ardupilot import (
    ARMABLE_MODES,
    CRASH_STATUSTEXT,
    flight_mode_from_number,
    mavlink2,
)
from aeroroof.mavlink.vehicle.attitude import AttitudeOutcome, attitude_target_from_message
from aeroroof.mavlink.vehicle.config import SitlConfig, SitlEvent
from aeroroof.mavlink.vehicle.guided import guided_target_from_message
from aeroroof.mavlink.vehicle.messages import NailerReport, TelemetryBuilder
from aeroroof.mavlink.vehicle.params import FsGcsAction, HoverParam, ParamStore
from aeroroof.vehicle_script.host import NailScriptHost

__all__ = ["FORCE_MAGIC", "SitlCopter"]

M = mavlink2
FORCE_MAGIC = 21196
"""param2 of MAV_CMD_COMPONENT_ARM_DISARM that skips checks (ArduPilot's magic number)."""
_STATUSTEXT_LEN = 50
"""Length of STATUSTEXT.text (chars)."""


class SitlCopter:
    """Copter's vehicle-side rules around ``autopilot`` and ``nailer``.

    Parameters
    ----------
    autopilot, nailer
        The vehicle.
    params
        Parameter store (ARMING_CHECK, GUID_TIMEOUT, FS_GCS_*, SYSID_MYGCS); the nailer's
        relay instance is the script's NAIL_RELAY.
    config
        Serving parameters (the arming battery threshold).
    broadcast
        Sends a message to every peer (for STATUSTEXT).

    Attributes
    ----------
    st : VehicleState
        The vehicle state at the last tick or command.
    guided : GuidedTarget or None
        The GUIDED position target being followed.
    attitude : AttitudeTarget or None
        The GUIDED attitude/thrust target in force (SET_ATTITUDE_TARGET; Angle sub-mode),
        None while position targets are flown.
    failsafe : bool
        The GCS failsafe has triggered (cleared by arming).
    fires : int
        Nailer fires seen so far.
    events : list of SitlEvent
        What the vehicle did.
    """

    def __init__(
        self,
        autopilot: Autopilot,
        nailer: Nailer,
        params: ParamStore,
        config: SitlConfig,
        broadcast: Callable[[mavlink2.MAVLink_message], None],
    ) -> None:
        self.ap = autopilot
        self.nailer = nailer
        self.params = params
        self.config = config
        self._broadcast = broadcast
        self.guided: GuidedTarget | None = None
        self.attitude: AttitudeTarget | None = None
        self._att_new = False
        self._att_refusal = ""
        self._last_gcs_hb_t: float | None = None
        self.failsafe = False
        self.fires = 0
        self.events: list[SitlEvent] = []
        self.st: VehicleState = autopilot.state()
        self._last_mode = self.st.mode
        self._crash_told = False
        self.script = NailScriptHost(
            nailer,
            0,
            self._named_float,
            self._script_text,
            t0_s=self.st.t,
            autopilot_params=params.get,
            set_mode=lambda number: self.set_mode(number) == M.MAV_RESULT_ACCEPTED,
        )
        params.attach(self.script.params)
        hover = getattr(autopilot, "hover_throttle", None)
        self._flies_attitude = callable(hover)
        if callable(hover):  # the learned hover throttle, live (the kinematic one has none)
            params.attach(HoverParam(hover))

    # ------------------------------------------------------------------ records
    def event(self, kind: str, detail: str = "") -> None:
        """Record an event at the current vehicle time."""
        self.events.append(SitlEvent(self.ap.time_s(), time.monotonic(), kind, detail))

    def statustext(self, severity: int, text: str) -> None:
        """Record ``text`` and send it to every peer as STATUSTEXT."""
        self.event("statustext", text)
        self._broadcast(M.MAVLink_statustext_message(severity, text.encode()[:_STATUSTEXT_LEN]))

    def _named_float(self, name: str, value: float) -> None:
        ms = TelemetryBuilder.boot_ms(self.ap.time_s())  # rounded as every other message
        self._broadcast(M.MAVLink_named_value_float_message(ms, name.encode(), value))

    def _script_text(self, severity: int, text: str) -> None:
        self.statustext(severity, text)

    def report(self) -> NailerReport:
        """Return the nailer's state for RELAY_STATUS."""
        return NailerReport(self.nailer.switch_pressed(), self.nailer.relay_closed(), self.fires)

    def relay_pin(self) -> int:
        """Return the nailer's relay instance: the script's NAIL_RELAY (the one source)."""
        return self.script.relay_instance

    def _guid_timeout_s(self) -> float:
        return float(self.params.get("GUID_TIMEOUT") or 0.0)

    # ------------------------------------------------------------------ the tick
    def hold_guided(self, t: float) -> None:
        """Before a tick at vehicle time ``t`` (s): send the advanced GUIDED target.

        An attitude target is handed over once, when it arrived: the autopilot counts
        GUID_TIMEOUT from then (levelling and holding zero climb rate after it).
        """
        if self.st.mode is not FlightMode.GUIDED:
            return
        att = self.attitude
        if att is not None:
            if self._att_new:
                self._att_new = False
                set_timeout = getattr(self.ap, "set_attitude_timeout", None)
                if callable(set_timeout):  # the timeout runs on the vehicle, from the arrival
                    set_timeout(self._guid_timeout_s())
                self.ap.send_setpoint(Setpoint(p_G=self.st.p_G.copy(), yaw=att.yaw, attitude=att))
            return
        if self.guided is not None:
            self.ap.send_setpoint(advance_guided(self.guided, t, self._guid_timeout_s()))

    def after_tick(self, t: float) -> VehicleState:
        """After a tick ending at vehicle time ``t`` (s): new state, failsafe, relay interlock."""
        for fire in self.nailer.poll_fired():
            self.fires += 1
            self.event("fire", f"nail {fire.nail}" if fire.nail is not None else "")
        self.st = st = self.ap.state()
        if st.mode is not self._last_mode:
            self.event("mode", f"{self._last_mode.value} -> {st.mode.value}")
            if st.mode is not FlightMode.GUIDED:
                self.guided = None
                self.attitude = None
            self._last_mode = st.mode
        self._gcs_failsafe(t, st)
        if st.crashed and not self._crash_told:  # as ArduCopter's crash check says it
            self._crash_told = True
            self.statustext(M.MAV_SEVERITY_EMERGENCY, CRASH_STATUSTEXT)
        was = self.nailer.relay_closed()
        self.script.step(t, st.armed, self._mode_number(), self._last_gcs_hb_t)
        if self.nailer.relay_closed() != was:
            self.event("relay", "closed" if not was else "open")
        return st

    def _mode_number(self) -> int:
        return self.st.mode.ardupilot_number

    def gcs_heartbeat(self, src_system: int) -> None:
        """Note a HEARTBEAT from ``src_system``: it feeds the failsafe when it is SYSID_MYGCS."""
        if src_system == int(self.params.get("SYSID_MYGCS") or 0):
            self._last_gcs_hb_t = self.ap.time_s()

    def _gcs_failsafe(self, t: float, st: VehicleState) -> None:
        action = int(self.params.get("FS_GCS_ENABLE") or 0)
        timeout = float(self.params.get("FS_GCS_TIMEOUT") or 0.0)
        last = self._last_gcs_hb_t
        if self.failsafe or action == FsGcsAction.DISABLED or last is None or not st.armed:
            return
        if t - last <= timeout:
            return
        self.failsafe = True
        self.event("gcs_failsafe", f"no GCS heartbeat for {t - last:.3f} s")
        mode = FlightMode.LAND if action == FsGcsAction.LAND or st.landed else FlightMode.RTL
        if self.ap.set_mode(mode):
            self.event("mode_command", f"failsafe {mode.value}")
        self.statustext(M.MAV_SEVERITY_CRITICAL, f"GCS Failsafe: {mode.value}")

    # ------------------------------------------------------------------ commands
    def position_target(self, msg: mavlink2.MAVLink_set_position_target_local_ned_message) -> None:
        """SET_POSITION_TARGET_LOCAL_NED: follow it when in GUIDED (else ignore it)."""
        target = guided_target_from_message(msg, self.st, self.ap.time_s(), self._guid_timeout_s())
        if target is not None:
            self.guided = target
            if self.attitude is not None:
                self.event("guided", "position targets (the Angle sub-mode ends)")
            self.attitude = None
            self._att_refusal = ""

    def attitude_target(self, msg: mavlink2.MAVLink_set_attitude_target_message) -> None:
        """SET_ATTITUDE_TARGET: GUIDED's Angle sub-mode as ArduCopter (else ignore it).

        What ArduCopter refuses (and what this vehicle does not simulate) holds the position
        instead, said once per reason in a STATUSTEXT; the kinematic stand-in, which has no
        force model, refuses every attitude target that way and keeps its position target.
        """
        if self.st.mode is not FlightMode.GUIDED:
            return
        if not self._flies_attitude:
            self._refuse(
                "the kinematic vehicle flies no attitude/thrust targets (no force model); "
                "use --vehicle sim",
                hold=False,
            )
            return
        d = attitude_target_from_message(msg, int(self.params.get("GUID_OPTIONS") or 0))
        if d.outcome is not AttitudeOutcome.FLY or d.target is None:
            self._refuse(d.reason, hold=True)
            return
        if self.attitude is None:
            self.event("guided", f"attitude target, thrust {d.target.thrust:.3f} (Angle sub-mode)")
        self.attitude = d.target
        self._att_new = True
        self._att_refusal = ""

    def _refuse(self, reason: str, hold: bool) -> None:
        """Ignore an attitude target (``hold``: GUIDED holds its position, as ``init(true)``)."""
        if hold:
            p = self.st.p_G.copy()
            z = np.zeros(3)
            self.guided = GuidedTarget(p, z, z.copy(), float(self.st.euler[0]), self.ap.time_s())
            self.attitude = None
        if reason != self._att_refusal:
            self._att_refusal = reason
            self.statustext(M.MAV_SEVERITY_WARNING, f"SET_ATTITUDE_TARGET refused: {reason}")

    def set_mode(self, number: int) -> int:
        """Change to the Copter custom mode ``number``; the MAV_RESULT."""
        mode = flight_mode_from_number(number)
        if mode is None:
            return M.MAV_RESULT_UNSUPPORTED
        if mode is FlightMode.GUIDED and not self.st.position_healthy:
            return M.MAV_RESULT_FAILED
        ok = self.ap.set_mode(mode)
        if ok:
            self.event("mode_command", mode.value)
            if mode is FlightMode.GUIDED:
                self.guided = None
                self.attitude = None
            self.st = self.ap.state()
        return M.MAV_RESULT_ACCEPTED if ok else M.MAV_RESULT_FAILED

    def arm_checks(self) -> str | None:
        """Why arming is refused (None: the checks pass or ARMING_CHECK is 0)."""
        st = self.st
        if int(self.params.get("ARMING_CHECK") or 0) == 0:
            return None
        if st.mode not in ARMABLE_MODES:
            return f"Arm: mode {st.mode.value} not armable"
        if not st.position_healthy and st.mode is not FlightMode.STABILIZE:
            return "Arm: position estimate unhealthy"
        if st.battery_fraction < self.config.min_battery_fraction:
            return (
                f"Arm: battery {st.battery_fraction:.2f} below {self.config.min_battery_fraction}"
            )
        return None

    def arm_disarm(self, p: list[float]) -> int:
        """MAV_CMD_COMPONENT_ARM_DISARM with params ``p`` (param1..7); the MAV_RESULT."""
        forced = int(p[1]) == FORCE_MAGIC
        if p[0] >= 1.0:
            if self.st.armed:
                return M.MAV_RESULT_ACCEPTED
            why = None if forced else self.arm_checks()
            if why is None and self.ap.arm():
                self.failsafe = False
                self.event("armed")
                self.st = self.ap.state()
                return M.MAV_RESULT_ACCEPTED
            self.statustext(M.MAV_SEVERITY_CRITICAL, why or "Arm: refused by the vehicle")
            return M.MAV_RESULT_FAILED
        if not self.st.landed and not forced:
            self.statustext(M.MAV_SEVERITY_WARNING, "Disarm: vehicle in the air")
            return M.MAV_RESULT_FAILED
        self.ap.disarm()
        self.event("disarmed")
        self.st = self.ap.state()
        return M.MAV_RESULT_ACCEPTED

    def takeoff(self, altitude_m: float) -> int:
        """MAV_CMD_NAV_TAKEOFF to ``altitude_m`` (m), only armed in GUIDED; the MAV_RESULT."""
        if not math.isfinite(altitude_m):
            return M.MAV_RESULT_DENIED
        ok = self.st.armed and self.st.mode is FlightMode.GUIDED and self.ap.takeoff(altitude_m)
        if ok:
            self.event("takeoff", f"{altitude_m:.3f} m")
        return M.MAV_RESULT_ACCEPTED if ok else M.MAV_RESULT_FAILED

    def relay(self, instance: int, closed: bool) -> int:
        """MAV_CMD_DO_SET_RELAY as stock Copter: latch the relay (the script may open it)."""
        was = self.nailer.relay_closed()
        if not self.script.set_relay_command(instance, closed):
            return M.MAV_RESULT_DENIED
        if self.nailer.relay_closed() != was:
            self.event("relay", "closed (DO_SET_RELAY)" if closed else "open (DO_SET_RELAY)")
        return M.MAV_RESULT_ACCEPTED

    def command_long_to_script(self, msg: mavlink2.MAVLink_command_long_message) -> bool:
        """Hand a COMMAND_LONG to the script when it took the command over; True if it did."""
        if not self.script.takes_command(int(msg.command)):
            return False
        p = (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6, msg.param7)
        self.script.command_long(
            tuple(float(x) for x in p),
            int(msg.command),
            msg.get_srcSystem(),
            msg.get_srcComponent(),
            int(msg.target_system),
        )
        return True
