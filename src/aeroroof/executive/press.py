"""The thrust press: a GUIDED attitude/thrust target from the first touch to the fire.

Once the tooltip switch first closes in an approach, the executive stops flying position
targets into the roof and sends instead the attitude and thrust of the static balance
(:mod:`aeroroof.guidance.contact_balance`) for a push of ``normal_force_N`` on the roof inside
the friction cone (:class:`~aeroroof.executive.press_config.PressConfig`). ArduCopter flies it
in GUIDED's Angle sub-mode (SET_ATTITUDE_TARGET with GUID_OPTIONS bit 3, thrust as thrust):
the position controller does not run, so no position or acceleration integrator winds up
against the deck, and the push is set by the thrust rather than by a growing position error,
so the switch stays closed from the first touch (no bounce and re-press). The rate loop still
runs and its integrator takes the tip force's moment about the centre of mass.

The thrust is a throttle: ArduPilot's linearised thrust fraction, scaled from the vehicle's
learned hover throttle (MOT_THST_HOVER, which a ground station reads in flight), read once per
approach before the tip touches (at the start of the slow final approach): ArduCopter keeps
learning it while level and not climbing, so in contact it drifts towards the pressing
throttle and a value read then gives too little push (lab, seed 2, 0 deg: the switch opened).
The balance uses the believed mission (mass, roof pose,
thrust-axis tilt), never the simulator's truth. Anything that ends the attempt (a fire, a
slip, the window's close) returns to position targets (the retract), which restarts
ArduCopter's position controller from the present lean and throttle.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.executive.press_config import PressConfig
from aeroroof.guidance.contact_balance import (
    GRAVITY_M_S2,
    PressBalance,
    press_balance,
    press_force_R,
    throttle_for_thrust,
    thrust_axis_G,
    thrust_for_normal_force,
)
from aeroroof.interfaces import AttitudeTarget, Setpoint, VehicleState

__all__ = ["ThrustPress", "hover_throttle_reader"]


class ThrustPress:
    """Makes the thrust press's setpoints for one mission.

    One press per approach: :meth:`start` engages it at the touch, :meth:`setpoint`
    gives its targets, :meth:`end` ends it. Before the touch :meth:`slow_setpoint` slows the
    final approach (position targets).

    Parameters
    ----------
    config
        Force, friction margin, engagement and ramp.
    mission
        The believed mission (vehicle mass, roof pose and slope, thrust-axis tilt).
    hover_throttle
        Reads the vehicle's learned hover throttle (MOT_THST_HOVER, 0..1).

    Attributes
    ----------
    balance : PressBalance or None
        The balance of the press under way (None between presses).
    """

    def __init__(
        self, config: PressConfig, mission: MissionConfig, hover_throttle: Callable[[], float]
    ) -> None:
        self.config = config
        self.mass_kg = mission.vehicle.mass_kg
        self.weight_G = np.array([0.0, 0.0, mission.vehicle.mass_kg * GRAVITY_M_S2])
        self.R_R2G = np.asarray(mission.roof.T_R2G().R, float)
        self.force_R = press_force_R(
            config.normal_force_N, mission.roof.alpha, config.tangential_ratio
        )
        self.tilt = math.radians(mission.sim.airframe.thrust_axis_tilt_deg)
        self._hover_throttle = hover_throttle
        self._hover: float | None = None
        self._t0 = 0.0
        self._rp0 = (0.0, 0.0)
        self.balance: PressBalance | None = None
        self._slow: tuple[np.ndarray, float] | None = None
        self._hover_pre: float | None = None

    def slow_setpoint(self, sp: Setpoint, t: float, n_G: np.ndarray) -> Setpoint:
        """Return the final approach's setpoint at ``t`` (s).

        It moves at ``slow_speed_m_s`` along the roof normal ``n_G`` (into the roof) from the
        plan's setpoint ``sp`` at the first call of this approach.
        """
        if self._slow is None:
            self._slow = (np.array(sp.p_G, float), t)
            self._hover_pre = float(self._hover_throttle())
        p0, t0 = self._slow
        v = self.config.slow_speed_m_s * np.asarray(n_G, float)
        return Setpoint(p_G=p0 + v * (t - t0), v_G=v, yaw=sp.yaw)

    def start(self, t: float, st: VehicleState, yaw: float) -> None:
        """Engage a press at ``t`` (s) at heading ``yaw`` (rad).

        Solves the balance, reads the hover throttle once and starts the lean from the
        estimated attitude ``st``.
        """
        self.balance = press_balance(self.mass_kg, self.R_R2G, self.force_R, yaw, self.tilt)
        pre = self._hover_pre
        self._hover = float(self._hover_throttle()) if pre is None else pre
        self._t0 = t
        self._rp0 = (float(st.euler[2]), float(st.euler[1]))

    def end(self) -> None:
        """End the press (fire or failed attempt)."""
        self._hover = None
        self.balance = None
        self._slow = None
        self._hover_pre = None

    @property
    def slow_started(self) -> float | None:
        """When the slow final approach of this approach began (s); None before."""
        return None if self._slow is None else self._slow[1]

    @property
    def active(self) -> bool:
        """Whether a press is under way."""
        return self._hover is not None

    def setpoint(self, t: float, st: VehicleState) -> Setpoint:
        """Return the press's attitude/thrust target at ``t`` (s) (``p_G``: where it is now).

        Along a smoothstep over ``ramp_s`` the attitude goes from the engagement's to the
        balance's and the push rises to ``normal_force_N``: the thrust at the commanded
        attitude is the one that pushes that share on the roof at rest
        (:func:`thrust_for_normal_force`).
        """
        b, hover = self.balance, self._hover
        assert b is not None and hover is not None
        ramp = self.config.ramp_s
        x = 1.0 if ramp <= 0.0 else min(max((t - self._t0) / ramp, 0.0), 1.0)
        s = x * x * (3.0 - 2.0 * x)
        roll = self._rp0[0] + s * (b.roll - self._rp0[0])
        pitch = self._rp0[1] + s * (b.pitch - self._rp0[1])
        t_G = thrust_axis_G(roll, pitch, b.yaw, self.tilt)
        T = thrust_for_normal_force(self.mass_kg, self.R_R2G[:, 2], t_G, self.config.normal_force_N)
        thr = throttle_for_thrust(T * float(-t_G[2]), float(self.weight_G[2]), hover)
        if not 0.0 < thr < 1.0:
            raise ValueError(f"press throttle {thr:.3f} outside (0, 1) (hover {hover:.3f})")
        att = AttitudeTarget(roll, pitch, b.yaw, thr)
        return Setpoint(p_G=np.array(st.p_G, float), yaw=b.yaw, attitude=att)


def hover_throttle_reader(autopilot: object) -> Callable[[], float]:
    """Return the autopilot's reader of its learned hover throttle (MOT_THST_HOVER, 0..1).

    Raises
    ------
    ValueError
        When the autopilot cannot report it (the thrust press needs it).
    """
    read = getattr(autopilot, "hover_throttle", None)
    if not callable(read):
        raise ValueError(
            "executive.press.mode thrust: the autopilot does not report its hover throttle "
            f"(MOT_THST_HOVER); {type(autopilot).__name__} has no hover_throttle()"
        )
    return read
