"""Read-only view of one world.

It shows the truth from the physics, the controller's estimate and outputs, the tooltip
against the roof, propeller clearance, battery, and the mission's fixed frames. Nothing here
changes the world; every array returned is a copy.

Truth readouts (``true_state``, ``p_tip_R``, ``tip_force_R``, ``imu_bias``, ...) are what the
simulator knows and the vehicle does not; ``estimated_state`` and the controller outputs are
what the vehicle believes and commands. MuJoCo's frames are converted with
:mod:`aeroroof.sim.frames` at this boundary. The roof frame R of the readouts (``p_tip_R``,
``tip_force_R``, ``R_R2G``, the clearance) is the TRUE deck's, as the world drew it around the
mission file (:mod:`aeroroof.sim.truth`); the planner's R is the believed one.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from aeroroof.geometry.rotations import euler_zyx_from_quat, matrix_from_quat
from aeroroof.interfaces import FlightMode, VehicleState
from aeroroof.sim.frames import frd_from_mj_body, ned_from_mj, ned_quat_from_mj
from aeroroof.sim.records import WorldCore
from aeroroof.sim.rotor import ROTOR_MOTOR

__all__ = ["ImuBias", "WorldReadout"]


class ImuBias(NamedTuple):
    """The IMU's true constant biases, drawn per seed.

    Attributes
    ----------
    gyro_rad_s : ndarray, shape (3,)
        Gyro bias in V (rad/s).
    accel_m_s2 : ndarray, shape (3,)
        Accelerometer bias in V (m/s^2).
    """

    gyro_rad_s: np.ndarray
    accel_m_s2: np.ndarray


_ESTIMATE_FIELDS = (
    "q_hat", "p_hat", "v_hat", "gyro_f", "armed", "landed", "healthy", "battery", "crashed"
)  # fmt: skip
"""State fields :meth:`WorldReadout.estimated_state` reads, in its unpacking order."""


class WorldReadout:
    """Readouts of one world's state (see the module docstring).

    Parameters
    ----------
    core : WorldCore
        The world's shared records and MuJoCo data; read, never written.
    """

    def __init__(self, core: WorldCore) -> None:
        self._core = core
        self._P = core.params[0]
        self._S = core.state[0]
        # (1,)-views of the fields the estimate reads every executive tick: cheaper to index
        # than the record's fields, the same memory
        st = core.state
        self._est_v = tuple(st[name] for name in _ESTIMATE_FIELDS)
        self._healthy_v = st["healthy"]
        self._qpos, self._qvel = core.data.qpos, core.data.qvel
        self._force6 = np.zeros(6)

    # ------------------------------------------------------------------ vehicle
    def true_state(self) -> VehicleState:
        """Read the true vehicle state now, from the physics.

        Returns
        -------
        VehicleState
            Position (m) and velocity (m/s) in G, ZYX Euler angles (rad), body rates in V
            (rad/s); ``position_healthy`` is always True (the truth needs no estimate).
        """
        c = self._core
        q = ned_quat_from_mj(self._qpos[3:7])
        yaw, pitch, roll = euler_zyx_from_quat(q)
        S = self._S
        return VehicleState(
            t=c.t,
            p_G=ned_from_mj(self._qpos[0:3]),
            v_G=ned_from_mj(self._qvel[0:3]),
            euler=np.array([yaw, pitch, roll]),
            omega_V=frd_from_mj_body(self._qvel[3:6]),
            armed=bool(S["armed"]),
            landed=bool(S["landed"]),
            position_healthy=True,
            battery_fraction=float(S["battery"]),
            mode=c.mode,
            crashed=bool(S["crashed"]),
        )

    def estimated_state(self) -> VehicleState:
        """Read the controller's estimate (motion capture + IMU) at the last tick.

        Returns
        -------
        VehicleState
            Estimated position (m, G), velocity (m/s, G), attitude (rad), filtered gyro rates
            (rad/s, V), and the estimate's health.
        """
        c = self._core
        q, p, v, gyro, armed, landed, healthy, battery, crashed = self._est_v
        yaw, pitch, roll = euler_zyx_from_quat(q[0])
        return VehicleState(
            t=c.t,
            p_G=np.array(p[0]),
            v_G=np.array(v[0]),
            euler=np.array([yaw, pitch, roll]),
            omega_V=np.array(gyro[0]),
            armed=bool(armed[0]),
            landed=bool(landed[0]),
            position_healthy=bool(healthy[0]),
            battery_fraction=float(battery[0]),
            mode=c.mode,
            crashed=bool(crashed[0]),
        )

    def estimate_flags(self) -> tuple[bool, bool, bool, float, FlightMode, bool]:
        """Read the flags of :meth:`estimated_state`, without its kinematics.

        Returns
        -------
        tuple
            ``(armed, landed, position_healthy, battery_fraction, mode, crashed)``.
        """
        _, _, _, _, armed, landed, healthy, battery, crashed = self._est_v
        return (
            bool(armed[0]),
            bool(landed[0]),
            bool(healthy[0]),
            float(battery[0]),
            self._core.mode,
            bool(crashed[0]),
        )

    @property
    def p_est_G(self) -> np.ndarray:
        """Estimated position at the last tick (m, G), shape (3,)."""
        return np.array(self._S["p_hat"])

    @property
    def position_healthy(self) -> bool:
        """Motion capture fresh (the estimate is usable)."""
        return bool(self._healthy_v[0])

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
        """Current (lagged) thrust of each rotor (N), shape (8,), motor-number order.

        With ``sim.rotors.model: motor`` the thrust of the omega model at the last tick.
        """
        if self._P["rotor_model"] == ROTOR_MOTOR:
            return np.array(self._S["rotor_T"])
        return np.array(self._core.data.act)

    @property
    def _motor_model(self) -> bool:
        return bool(self._P["rotor_model"] == ROTOR_MOTOR)

    @property
    def rotor_speed_rad_s(self) -> np.ndarray:
        """True rotor speeds omega (rad/s), shape (8,), motor order; NaN with the curve model."""
        if not self._motor_model:
            return np.full(len(self._S["rotor_w"]), np.nan)
        return np.array(self._S["rotor_w"])

    @property
    def battery_voltage_V(self) -> float:
        """True pack terminal voltage (V) at the last tick; NaN with the curve model."""
        return float(self._S["batt_v"]) if self._motor_model else float("nan")

    @property
    def battery_current_A(self) -> float:
        """True pack current (A) at the last tick; NaN with the curve model."""
        return float(self._S["batt_i"]) if self._motor_model else float("nan")

    @property
    def lift_max(self) -> float:
        """The controller's battery-compensation lift_max (-); 1 when compensation is off."""
        return float(self._S["lift_max"]) if self._P["vc_on"] > 0.0 else 1.0

    @property
    def rotor_ground_effect_gain(self) -> np.ndarray:
        """Ground-effect thrust gain of each rotor at the last tick (-), shape (8,), motor order.

        1 far from any surface, up to ``ground_effect.max_gain`` near the deck or the ground.
        """
        return np.array(self._S["ge_gain"])

    @property
    def wind_G(self) -> np.ndarray:
        """Wind velocity at the vehicle (m/s, G) at the last tick, shape (3,)."""
        return np.array(self._S["wind"])

    @property
    def imu_bias(self) -> ImuBias:
        """True IMU biases (gyro, accelerometer) in V, each shape (3,)."""
        return ImuBias(np.array(self._S["b_g"]), np.array(self._S["b_a"]))

    @property
    def gyro_bias_estimate(self) -> np.ndarray:
        """The attitude filter's gyro-bias estimate (rad/s, V), shape (3,)."""
        return np.array(self._S["bg_hat"])

    @property
    def battery_fraction(self) -> float:
        """Remaining battery, 0..1."""
        return float(self._S["battery"])

    # ------------------------------------------------------------------ tool and roof
    @property
    def tip_compression_m(self) -> float:
        """Tooltip compression (m), 0..travel."""
        q = float(self._qpos[self._P["tool_q"]])
        return min(max(q, 0.0), self._core.mission.tool.travel_m)

    def _tip_deck_contacts(self) -> list[int]:
        sm = self._core.sim_model
        tip, deck = sm.tip_geom, sm.deck_geom
        d = self._core.data
        out = []
        if len(sm.deck_geoms) > 1:  # a house of several planes: the tip on any of its decks
            decks = set(sm.deck_geoms)
            for i in range(d.ncon):
                c = d.contact[i]
                g1, g2 = int(c.geom1), int(c.geom2)
                if (g1 == tip and g2 in decks) or (g2 == tip and g1 in decks):
                    out.append(i)
            return out
        for i in range(d.ncon):
            c = d.contact[i]
            if {int(c.geom1), int(c.geom2)} == {tip, deck}:
                out.append(i)
        return out

    @property
    def tip_force_R(self) -> np.ndarray:
        """Force of the tip ON the roof in R (N), shape (3,); z_R > 0 when pressing in."""
        core = self._core
        f_W = np.zeros(3)
        tip = core.sim_model.tip_geom
        for i in self._tip_deck_contacts():
            c = core.data.contact[i]
            mujoco.mj_contactForce(core.sim_model.model, core.data, i, self._force6)
            frame = np.asarray(c.frame).reshape(3, 3)
            # The contact force acts on geom2 along +normal (normal from geom1 to geom2).
            f_on_geom2 = frame.T @ self._force6[:3]
            f_W += f_on_geom2 if int(c.geom2) != tip else -f_on_geom2
        return self._P["R_G2R"] @ ned_from_mj(f_W)

    @property
    def tip_in_contact(self) -> bool:
        """The tooltip touches the roof deck."""
        return bool(self._tip_deck_contacts())

    @property
    def p_tip_G(self) -> np.ndarray:
        """Tooltip contact point in G (m), shape (3,).

        The front of the tip sphere along the tool axis.
        """
        core = self._core
        sm = core.sim_model
        centre = ned_from_mj(core.data.xpos[sm.tip_body])
        # the compliant tool turns on its mount: its axis is the tip body's (same as the
        # vehicle's on a rigid mount, read from the free joint as before)
        q_mj = core.data.xquat[sm.tip_body] if sm.tool_body >= 0 else self._qpos[3:7]
        q = ned_quat_from_mj(q_mj)
        axis_G = matrix_from_quat(q) @ sm.tool_axis_V
        return centre + core.mission.sim.airframe.tip_radius_m * axis_G

    @property
    def p_tip_R(self) -> np.ndarray:
        """Tooltip contact point in R (m), shape (3,)."""
        P = self._P
        return P["R_G2R"] @ (self.p_tip_G - P["t_R2G"])

    @property
    def deck_extent_m(self) -> tuple[float, float]:
        """Extent (x_R, y_R) of the deck of the readouts' R (m): the active plane's in a house."""
        return (float(self._P["deck_len"]), float(self._P["deck_wid"]))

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

    # ------------------------------------------------------------------ fixed frames
    @property
    def T_R2G_t(self) -> np.ndarray:
        """Roof frame origin (the deck's lower-left corner) in G (m), shape (3,)."""
        return np.array(self._P["t_R2G"])

    @property
    def R_R2G(self) -> np.ndarray:
        """Roof frame rotation R_R2G, shape (3, 3)."""
        return self._P["R_G2R"].T.copy()

    @property
    def takeoff_G(self) -> np.ndarray:
        """Take-off point on the ground (m, G), shape (3,)."""
        return np.asarray(self._core.mission.guidance.takeoff_G_m, dtype=float)

    @property
    def hold_altitude_m(self) -> float:
        """Altitude of the mission's hold waypoint above the take-off point (m)."""
        g = self._core.mission.guidance
        return float(g.takeoff_G_m[2] - g.hold_waypoint_G_m[2])

    @property
    def yaw0(self) -> float:
        """Initial heading = roof yaw (rad)."""
        return self._core.mission.roof.psi
