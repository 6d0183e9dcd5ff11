"""SimWorld: one simulated flight (MuJoCo physics + ArduPilot-style controller), stepped per
controller tick. Sensors, wind and faults are seeded and deterministic."""

from __future__ import annotations

from enum import Enum

import mujoco
import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.config.sim import GainsConfig, WindConfig
from aeroroof.geometry.rotations import euler_zyx_from_quat, matrix_from_quat
from aeroroof.interfaces import FireEvent, FlightMode, Setpoint, VehicleState
from aeroroof.sim.environment import GUST_ONE_MINUS_COSINE, GUST_RAMP
from aeroroof.sim.frames import frd_from_mj_body, ned_from_mj, ned_quat_from_mj
from aeroroof.sim.gains import load_gains
from aeroroof.sim.model import build_model
from aeroroof.sim.records import (
    NOISE_COLUMNS,
    SETPOINT_SIZE,
    NailHit,
    make_params,
    make_state,
)
from aeroroof.sim.stepper import advance, tick_and_step

__all__ = ["SimWorld", "GustShape", "NOISE_BLOCK_TICKS"]

#: Noise is drawn in blocks of this many ticks (one Generator call per block).
NOISE_BLOCK_TICKS = 1024
#: Columns of a gust row: t0 (s), duration (s), peak v_G (3, m/s), shape code.
GUST_COLUMNS = 6


class GustShape(str, Enum):
    """Time profile of an injected gust."""

    RAMP = "ramp"
    ONE_MINUS_COSINE = "1-cosine"


#: A contact counts as touching when its force along the normal exceeds this (N).
CONTACT_FORCE_MIN_N = 1e-6


class SimWorld:
    """A mission's world: the vehicle landed and disarmed at the take-off point, the roof deck.

    Parameters
    ----------
    mission : MissionConfig
        Mission; its ``sim`` section gives the simulator parameters.
    seed : int
        Seed of all sensor noise and turbulence.
    gains : str or GainsConfig or None
        Bundled gain set name (``"set1"``, ``"set2"``), a YAML path, a :class:`GainsConfig`, or
        None for ``mission.sim.gains``.
    wind : WindConfig or None
        Overrides ``mission.sim.wind``.
    physics_hz : float or None
        Overrides ``mission.sim.rates.physics_hz`` (a multiple of the controller rate).
    """

    def __init__(
        self,
        mission: MissionConfig,
        seed: int = 0,
        gains: str | GainsConfig | None = "set2",
        wind: WindConfig | None = None,
        physics_hz: float | None = None,
    ) -> None:
        if wind is not None:
            mission = mission.model_copy(
                update={"sim": mission.sim.model_copy(update={"wind": wind})}
            )
        self.mission = mission
        rates = mission.sim.rates
        self.ctrl_hz = float(rates.rate_ctrl_hz)
        self.physics_hz = float(rates.physics_hz if physics_hz is None else physics_hz)
        ratio = self.physics_hz / self.ctrl_hz
        if ratio < 1.0 or abs(ratio - round(ratio)) > 1e-9:
            raise ValueError(
                f"physics_hz must be a whole multiple of rate_ctrl_hz ({self.ctrl_hz:g} Hz), "
                f"got {self.physics_hz:g} Hz"
            )
        self._substeps = round(ratio)
        if gains is None:
            gains = mission.sim.gains
        self.gains = gains if isinstance(gains, GainsConfig) else load_gains(gains)
        self.sim_model = build_model(mission, self.physics_hz)
        self.model = self.sim_model.model
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.seed = seed
        self._rng = np.random.default_rng(seed)
        sens = mission.sim.sensors
        bias_on = float(sens.noise_enabled)
        gyro_bias = bias_on * sens.gyro_bias_rad_s * self._rng.standard_normal(3)
        accel_bias = bias_on * sens.accel_bias_m_s2 * self._rng.standard_normal(3)
        self._noise = self._rng.standard_normal((NOISE_BLOCK_TICKS, NOISE_COLUMNS))
        self._row = 0
        self._params = make_params(mission, self.sim_model, self.gains)
        p0 = ned_from_mj(self.data.qpos[:3])
        self._yaw0 = mission.roof.psi
        self._state = make_state(
            self._params,
            p0,
            self._yaw0,
            mission.sim.battery.initial_fraction,
            gyro_bias,
            accel_bias,
        )
        self._S = self._state[0]
        self._sp = np.zeros(SETPOINT_SIZE)
        self._sp[:3] = p0
        self._sp[9] = self._yaw0
        self._sp_obj: Setpoint | None = None
        self._gusts = np.zeros((0, GUST_COLUMNS))
        self._losses = np.zeros((0, 2))
        vehicle = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "vehicle")
        self._qpos, self._qvel = self.data.qpos, self.data.qvel
        self._ctrl = self.data.ctrl
        self._xfrc = self.data.xfrc_applied[vehicle]
        self._m_addr = int(self.model._address)
        self._d_addr = int(self.data._address)
        self._tick_count = 0
        self.t = 0.0
        self.mode = FlightMode.GUIDED
        self.relay_nail: int | None = None
        self.nails: list[NailHit] = []
        self._fire_events: list[FireEvent] = []
        self._force6 = np.zeros(6)

    # ------------------------------------------------------------------ stepping
    def step(self, setpoint: Setpoint | None = None) -> None:
        """Advance exactly one controller tick (1 / ctrl_hz s).

        The setpoint is held until the next call; None keeps the last one. The first setpoint
        after arming starts the controller (before it the motors idle at MOT_SPIN_ARM);
        disarmed, the motors are off.
        """
        S = self._S
        if setpoint is not None:
            if setpoint is not self._sp_obj:
                self._set_setpoint(setpoint)
            if S["armed"]:
                S["spool"] = 1
        self._refill_noise()
        fired = tick_and_step(
            self._params,
            self._state,
            self._qpos,
            self._qvel,
            self._sp,
            self._noise,
            self._row,
            self._gusts,
            self._losses,
            self._ctrl,
            self._xfrc,
            self._m_addr,
            self._d_addr,
            self._substeps,
        )
        self._row += 1
        if fired:
            self._record_fire()
        self._tick_count += 1
        self.t = self._tick_count / self.ctrl_hz

    def _refill_noise(self) -> None:
        if self._row == NOISE_BLOCK_TICKS:
            self._noise = self._rng.standard_normal((NOISE_BLOCK_TICKS, NOISE_COLUMNS))
            self._row = 0

    def _record_fire(self) -> None:
        """The tick fired: record the nail on the pre-physics state, then step the physics."""
        self.fire(self.relay_nail)
        self._fire_events.append(FireEvent(self.t, self.relay_nail))
        mujoco.mj_step(self.model, self.data, self._substeps)

    def run_block(self, sps: np.ndarray, relay: np.ndarray | None = None) -> None:
        """Advance ``len(sps)`` ticks in compiled code (the GIL released): setpoint rows
        ``sps`` (n, 10) of p_G, v_G, a_G (NED) and yaw, and per tick ``relay`` (n,) int: the
        nail number with the relay closed, 0 open, -1 unchanged (None: unchanged).

        Gives exactly the result of :meth:`step_array` (and :meth:`set_relay`) tick by tick.
        """
        sps = np.ascontiguousarray(sps, dtype=float)
        n = sps.shape[0]
        if sps.ndim != 2 or sps.shape[1] != SETPOINT_SIZE:
            raise ValueError(f"sps must have shape (n, {SETPOINT_SIZE}), got {sps.shape}")
        if relay is None:
            relay = np.full(n, -1, dtype=np.int64)
        relay = np.ascontiguousarray(relay, dtype=np.int64)
        if relay.shape != (n,):
            raise ValueError(f"relay must have shape ({n},), got {relay.shape}")
        k = 0
        while k < n:
            self._refill_noise()
            done, fired = advance(
                self._params,
                self._state,
                self._qpos,
                self._qvel,
                sps[k:],
                relay[k:],
                self._noise,
                self._row,
                self._gusts,
                self._losses,
                self._ctrl,
                self._xfrc,
                self._m_addr,
                self._d_addr,
                self._substeps,
            )
            for j in range(k, k + done):  # relay labels as set_relay would have kept them
                if relay[j] > 0:
                    self.relay_nail = int(relay[j])
                elif relay[j] == 0:
                    self.relay_nail = None
            self._row += done
            self._tick_count += done - 1 if fired else done
            self.t = self._tick_count / self.ctrl_hz
            if fired:
                self._record_fire()
                self._tick_count += 1
                self.t = self._tick_count / self.ctrl_hz
            k += done
        if n:
            self._sp[:] = sps[-1]
            self._sp_obj = None

    def step_array(self, sp: np.ndarray) -> None:
        """:meth:`step` with the setpoint as an array (10,): p_G, v_G, a_G (NED), yaw.

        The fast path for scripted flights; the array is copied.
        """
        self._sp[:] = sp
        self._sp_obj = None
        if self._S["armed"]:
            self._S["spool"] = 1
        self.step(None)

    def run_for(self, duration_s: float, setpoint: Setpoint | None = None) -> None:
        """Step for ``duration_s`` (s) holding ``setpoint`` (None: the last one)."""
        n = round(duration_s * self.ctrl_hz)
        for _ in range(n):
            self.step(setpoint)
            setpoint = None

    def _set_setpoint(self, sp: Setpoint) -> None:
        self._sp[0:3] = sp.p_G
        self._sp[3:6] = sp.v_G
        self._sp[6:9] = sp.a_G
        self._sp[9] = sp.yaw
        self._sp_obj = sp

    # ------------------------------------------------------------------ arming
    @property
    def armed(self) -> bool:
        """Motors armed."""
        return bool(self._S["armed"])

    @property
    def landed(self) -> bool:
        """The land detector's state (on the ground with low throttle, or disarmed)."""
        return bool(self._S["landed"])

    def arming_failure(self) -> str | None:
        """Why :meth:`arm` would refuse now, or None."""
        S = self._S
        if not S["landed"]:
            return "not landed"
        if not S["healthy"]:
            return "position estimate unhealthy"
        if S["battery"] <= self.mission.sim.battery.arming_min_fraction:
            return (
                f"battery {S['battery']:.2f} at or below "
                f"{self.mission.sim.battery.arming_min_fraction:.2f}"
            )
        return None

    def arm(self) -> bool:
        """Arm (motors to ground idle) if landed, the estimate is healthy and the battery ok."""
        if self._S["armed"]:
            return True
        if self.arming_failure() is not None:
            return False
        self._S["armed"] = 1
        self._S["spool"] = 0
        return True

    def disarm(self) -> None:
        """Disarm: motors off at once."""
        self._S["armed"] = 0
        self._S["spool"] = 0

    # ------------------------------------------------------------------ state
    def true_state(self) -> VehicleState:
        """The true vehicle state now, from the physics."""
        q = ned_quat_from_mj(self._qpos[3:7])
        yaw, pitch, roll = euler_zyx_from_quat(q)
        S = self._S
        return VehicleState(
            t=self.t,
            p_G=ned_from_mj(self._qpos[0:3]),
            v_G=ned_from_mj(self._qvel[0:3]),
            euler=np.array([yaw, pitch, roll]),
            omega_V=frd_from_mj_body(self._qvel[3:6]),
            armed=bool(S["armed"]),
            landed=bool(S["landed"]),
            position_healthy=True,
            battery_fraction=float(S["battery"]),
            mode=self.mode,
        )

    def estimated_state(self) -> VehicleState:
        """The controller's estimate (motion capture + IMU) at the last tick."""
        S = self._S
        yaw, pitch, roll = euler_zyx_from_quat(S["q_hat"])
        return VehicleState(
            t=self.t,
            p_G=np.array(S["p_hat"]),
            v_G=np.array(S["v_hat"]),
            euler=np.array([yaw, pitch, roll]),
            omega_V=np.array(S["gyro_f"]),
            armed=bool(S["armed"]),
            landed=bool(S["landed"]),
            position_healthy=bool(S["healthy"]),
            battery_fraction=float(S["battery"]),
            mode=self.mode,
        )

    @property
    def p_est_G(self) -> np.ndarray:
        """Estimated position at the last tick (m, G), shape (3,) (a copy)."""
        return np.array(self._S["p_hat"])

    @property
    def position_healthy(self) -> bool:
        """Motion capture fresh (the estimate is usable)."""
        return bool(self._S["healthy"])

    @property
    def throttle(self) -> float:
        """Collective throttle (thrust fraction 0..1) the controller commanded last tick."""
        return float(self._S["throttle"])

    @property
    def hover_throttle(self) -> float:
        """Learned hover throttle (MOT_THST_HOVER), thrust fraction 0..1."""
        return float(self._S["thr_hover"])

    @property
    def rotor_thrust_N(self) -> np.ndarray:
        """Current (lagged) thrust of each rotor (N), shape (8,), motor-number order."""
        return np.array(self.data.act)

    @property
    def rotor_ground_effect_gain(self) -> np.ndarray:
        """Ground-effect thrust gain of each rotor at the last tick (-), shape (8,), motor
        order: 1 far from any surface, up to ``ground_effect.max_gain`` near the deck/ground."""
        return np.array(self._S["ge_gain"])

    @property
    def wind_G(self) -> np.ndarray:
        """Wind velocity at the vehicle (m/s, G) at the last tick, shape (3,)."""
        return np.array(self._S["wind"])

    # ------------------------------------------------------------------ tool and roof
    @property
    def tip_compression_m(self) -> float:
        """Tooltip compression (m), 0..travel."""
        q = float(self._qpos[self._params[0]["tool_q"]])
        return min(max(q, 0.0), self.mission.tool.travel_m)

    @property
    def switch_pressed(self) -> bool:
        """Limit switch: compression >= switch_fraction * travel, or an injected stuck fault."""
        stuck = int(self._S["switch_stuck"])
        if stuck >= 0:
            return bool(stuck)
        return self.tip_compression_m >= self._params[0]["switch_q"]

    def _tip_deck_contacts(self) -> list[int]:
        tip, deck = self.sim_model.tip_geom, self.sim_model.deck_geom
        d = self.data
        out = []
        for i in range(d.ncon):
            c = d.contact[i]
            if {int(c.geom1), int(c.geom2)} == {tip, deck}:
                out.append(i)
        return out

    @property
    def tip_force_R(self) -> np.ndarray:
        """Force of the tip ON the roof in R (N), shape (3,); z_R > 0 when pressing in."""
        f_W = np.zeros(3)
        tip = self.sim_model.tip_geom
        for i in self._tip_deck_contacts():
            c = self.data.contact[i]
            mujoco.mj_contactForce(self.model, self.data, i, self._force6)
            frame = np.asarray(c.frame).reshape(3, 3)
            # The contact force acts on geom2 along +normal (normal from geom1 to geom2).
            f_on_geom2 = frame.T @ self._force6[:3]
            f_W += f_on_geom2 if int(c.geom2) != tip else -f_on_geom2
        R_G2R = self._params[0]["R_G2R"]
        return R_G2R @ ned_from_mj(f_W)

    @property
    def tip_in_contact(self) -> bool:
        """The tooltip touches the roof deck."""
        return bool(self._tip_deck_contacts())

    @property
    def p_tip_G(self) -> np.ndarray:
        """Tooltip contact point (front of the tip sphere along the tool axis) in G (m)."""
        sm = self.sim_model
        centre = ned_from_mj(self.data.xpos[sm.tip_body])
        q = ned_quat_from_mj(self._qpos[3:7])
        axis_G = matrix_from_quat(q) @ sm.tool_axis_V
        return centre + self.mission.sim.airframe.tip_radius_m * axis_G

    @property
    def p_tip_R(self) -> np.ndarray:
        """Tooltip contact point in R (m), shape (3,)."""
        P = self._params[0]
        return P["R_G2R"] @ (self.p_tip_G - P["t_R2G"])

    @property
    def T_R2G_t(self) -> np.ndarray:
        """Roof frame origin (the deck's lower-left corner) in G (m), shape (3,)."""
        return np.array(self._params[0]["t_R2G"])

    @property
    def R_R2G(self) -> np.ndarray:
        """Roof frame rotation R_R2G, shape (3, 3)."""
        return self._params[0]["R_G2R"].T.copy()

    @property
    def prop_clearance_m(self) -> float:
        """Propeller-disc to deck clearance at the last tick (m); negative: cutting the deck."""
        return float(self._S["clearance"])

    @property
    def min_prop_clearance_m(self) -> float:
        """Minimum of :attr:`prop_clearance_m` over the run (m)."""
        return float(self._S["min_clearance"])

    @property
    def prop_strike(self) -> bool:
        """A propeller disc touched the deck during the run."""
        return bool(self._S["strike"])

    @property
    def battery_fraction(self) -> float:
        """Remaining battery, 0..1."""
        return float(self._S["battery"])

    # ------------------------------------------------------------------ nailgun
    def set_relay(self, closed: bool, nail: int | None = None) -> None:
        """Close or open the trigger relay; ``nail`` labels the fires it causes."""
        self._S["relay"] = int(bool(closed))
        self.relay_nail = nail

    @property
    def relay_closed(self) -> bool:
        """Trigger relay state."""
        return bool(self._S["relay"])

    def set_fire_hold(self, hold_s: float) -> None:
        """Time the relay and switch must be held together before a fire (s)."""
        if not hold_s > 0.0:
            raise ValueError(f"hold_s must be > 0 s, got {hold_s}")
        self._params[0]["hold_s"] = hold_s

    def pop_fire_events(self) -> list[FireEvent]:
        """Fires of the sequential trigger since the last call."""
        out, self._fire_events = self._fire_events, []
        return out

    def fire(self, nail: int | None = None) -> NailHit | None:
        """Record a nail at the tooltip now; returns it, or None when the tip is off the roof.

        A nail fired into the air is recorded too (``in_contact`` False).
        """
        hit = NailHit(t=self.t, nail=nail, p_R=self.p_tip_R, in_contact=self.tip_in_contact)
        self.nails.append(hit)
        return hit if hit.in_contact else None

    # ------------------------------------------------------------------ faults
    def inject_switch_stuck(self, pressed: bool = True) -> None:
        """The limit switch reads ``pressed`` whatever the tooltip does."""
        self._S["switch_stuck"] = int(bool(pressed))

    def clear_switch_fault(self) -> None:
        """Undo :meth:`inject_switch_stuck`."""
        self._S["switch_stuck"] = -1

    def inject_estimate_loss(self, t_start: float, duration: float) -> None:
        """No motion capture during ``[t_start, t_start + duration)`` (s)."""
        if duration < 0.0:
            raise ValueError(f"duration must be >= 0 s, got {duration}")
        self._losses = np.vstack([self._losses, [t_start, t_start + duration]])

    def inject_gust(
        self,
        t_start: float,
        duration: float,
        v_G: np.ndarray,
        shape: GustShape = GustShape.RAMP,
    ) -> None:
        """Add a gust of peak ``v_G`` (m/s, NED) over ``[t_start, t_start + duration]`` (s).

        ``shape`` RAMP: 0.5 s ramps (a quarter of the duration for short gusts) around a
        plateau; ONE_MINUS_COSINE: the discrete gust ``v_G (1 - cos(2 pi t' / duration)) / 2``.
        """
        v = np.asarray(v_G, dtype=float).reshape(3)
        if duration <= 0.0:
            raise ValueError(f"duration must be > 0 s, got {duration}")
        code = (
            GUST_ONE_MINUS_COSINE if GustShape(shape) is GustShape.ONE_MINUS_COSINE else GUST_RAMP
        )
        row = [t_start, duration, v[0], v[1], v[2], float(code)]
        self._gusts = np.vstack([self._gusts, row])

    @property
    def imu_bias(self) -> tuple[np.ndarray, np.ndarray]:
        """True IMU biases ``(gyro (rad/s), accel (m/s^2))`` in V, each shape (3,)."""
        return np.array(self._S["b_g"]), np.array(self._S["b_a"])

    @property
    def gyro_bias_estimate(self) -> np.ndarray:
        """The attitude filter's gyro-bias estimate (rad/s, V), shape (3,)."""
        return np.array(self._S["bg_hat"])

    def set_battery_fraction(self, fraction: float) -> None:
        """Set the remaining battery (0..1)."""
        if not 0.0 <= fraction <= 1.0:
            raise ValueError(f"battery fraction must be in [0, 1], got {fraction}")
        self._S["battery"] = fraction

    @property
    def hold_altitude_m(self) -> float:
        """Altitude of the mission's hold waypoint above the take-off point (m)."""
        g = self.mission.guidance
        return float(g.takeoff_G_m[2] - g.hold_waypoint_G_m[2])

    @property
    def takeoff_G(self) -> np.ndarray:
        """Take-off point on the ground (m, G)."""
        return np.asarray(self.mission.guidance.takeoff_G_m, dtype=float)

    @property
    def yaw0(self) -> float:
        """Initial heading = roof yaw (rad)."""
        return self._yaw0

    def __repr__(self) -> str:
        return (
            f"SimWorld(t={self.t:.3f} s, armed={self.armed}, landed={self.landed}, "
            f"seed={self.seed})"
        )
