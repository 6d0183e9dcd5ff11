"""SimWorld: one simulated flight (MuJoCo physics + ArduPilot-style controller).

The world is stepped per controller tick, and armed or disarmed. Sensors, wind and faults are
seeded and deterministic.

The world owns the MuJoCo model and data and the tick's records (a
:class:`~aeroroof.sim.records.WorldCore`) and advances them. Three views share that core:
:attr:`SimWorld.readout` (:class:`~aeroroof.sim.readout.WorldReadout`: truth, estimate,
tooltip, clearance, battery), :attr:`SimWorld.faults`
(:class:`~aeroroof.sim.faults.FaultInjector`) and :attr:`SimWorld.nailgun`
(:class:`~aeroroof.sim.nailgun.Nailgun`: relay, switch, fires, nails).
"""

from __future__ import annotations

import mujoco
import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.config.sim import WindConfig
from aeroroof.config.sim_gains import GainsConfig
from aeroroof.flight.crash import CrashRecord
from aeroroof.interfaces import AttitudeTarget, FlightMode, Setpoint
from aeroroof.sim.active_plane import ActivePlane
from aeroroof.sim.crash import CrashMonitor
from aeroroof.sim.faults import FaultInjector
from aeroroof.sim.frames import ned_from_mj
from aeroroof.sim.gains import load_gains
from aeroroof.sim.model import build_model
from aeroroof.sim.nailgun import Nailgun
from aeroroof.sim.readout import WorldReadout
from aeroroof.sim.record_fill import make_params, make_state
from aeroroof.sim.records import NOISE_COLUMNS, SETPOINT_SIZE, WorldCore
from aeroroof.sim.rotor import TRUTH_SCALE_FIELDS
from aeroroof.sim.sensing_setup import init_sensing_state
from aeroroof.sim.stability import SimulationUnstableError, instability
from aeroroof.sim.stepper import advance, tick_and_step
from aeroroof.sim.truth import Truth, draw_truth, true_mission
from aeroroof.sim.truth_house import true_house

__all__ = ["SimWorld", "NOISE_BLOCK_TICKS"]

#: Noise is drawn in blocks of this many ticks (one Generator call per block).
NOISE_BLOCK_TICKS = 1024


class SimWorld:
    """A mission's world: the vehicle landed and disarmed at the take-off point, the roof deck.

    Belief and truth (:mod:`aeroroof.sim.truth`): ``mission`` is what the operator believes.
    The world draws the true vehicle and scene from ``seed`` and ``mission.sim.truth``
    (:attr:`truth`, :attr:`true_mission`) and builds the MuJoCo model and the physics of the
    tick from the true mission; the controller, estimator and executive are configured from
    the believed one. Readouts of the tool against the roof use the true roof.

    Parameters
    ----------
    mission : MissionConfig
        The believed mission; its ``sim`` section gives the simulator parameters.
    seed : int
        Seed of all sensor noise and turbulence, and of the true world's draw.
    gains : str or GainsConfig or None
        Bundled gain set name (``"set1"``, ``"set2"``), a YAML path, a :class:`GainsConfig`, or
        None for ``mission.sim.gains``.
    wind : WindConfig or None
        Overrides ``mission.sim.wind``.
    physics_hz : float or None
        Overrides ``mission.sim.rates.physics_hz`` (a multiple of the controller rate).

    Attributes
    ----------
    mission : MissionConfig
        The believed mission (as given).
    truth : Truth
        The drawn true values (the belief itself when ``sim.truth`` is all 0).
    true_mission : MissionConfig
        The mission the physics is built from (``mission`` itself when nothing was drawn).
    readout : WorldReadout
        Read-only state: truth, estimate, tooltip against the roof, clearance, battery.
    faults : FaultInjector
        Stuck switch, motion-capture loss, gusts, battery.
    nailgun : Nailgun
        Trigger relay, limit switch, fire events and the nails fired.
    crash : CrashRecord or None
        The crash that stopped the motors (``sim.crash.end_flight``), None while none.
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
        self.truth: Truth = draw_truth(mission, seed)
        # --- multi --- the other planes of a house drawn from their own generator
        self.true_mission = true_house(true_mission(mission, self.truth), seed)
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
        true = self.true_mission
        self.sim_model = build_model(true, self.physics_hz)
        self.model = self.sim_model.model
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.seed = seed
        self._rng = np.random.default_rng(seed)
        sens = self.true_mission.sim.sensors
        bias_on = float(sens.noise_enabled)
        gyro_bias = bias_on * sens.gyro_bias_rad_s * self._rng.standard_normal(3)
        accel_bias = bias_on * sens.accel_bias_m_s2 * self._rng.standard_normal(3)
        self._noise = self._rng.standard_normal((NOISE_BLOCK_TICKS, NOISE_COLUMNS))
        self._row = 0
        self._params = make_params(mission, self.sim_model, self.gains, true)
        for name in TRUTH_SCALE_FIELDS:  # the drawn motors and pack (1.0: nominal)
            self._params[0][name] = getattr(self.truth, name)
        p0 = ned_from_mj(self.data.qpos[:3])
        yaw0 = true.roof.psi  # placed facing the deck, aligned with motion capture
        self._state = make_state(
            self._params,
            p0,
            yaw0,
            true.sim.battery.initial_fraction,
            gyro_bias,
            accel_bias,
        )
        init_sensing_state(self._state, self._params, mission, seed)  # --- sensing ---
        self._S = self._state[0]
        # Views of the flags read every tick: indexing a (1,) view is several times cheaper
        # than a field of the record (``self._S[name]``); both read the same memory.
        self._armed_v = self._state["armed"]
        self._spool_v = self._state["spool"]
        self._landed_v = self._state["landed"]
        self._sp = np.zeros(SETPOINT_SIZE)
        self._sp[:3] = p0
        self._sp[9] = yaw0
        self._sp_obj: Setpoint | None = None
        vehicle = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "vehicle")
        self._qpos, self._qvel = self.data.qpos, self.data.qvel
        self._ctrl = self.data.ctrl
        self._xfrc = self.data.xfrc_applied[vehicle]
        self._m_addr = int(self.model._address)
        self._d_addr = int(self.data._address)
        self._tick_count = 0
        self._core = WorldCore(true, self.sim_model, self.data, self._params, self._state)
        self.readout = WorldReadout(self._core)
        self.faults = FaultInjector(self._core)
        self.nailgun = Nailgun(
            self._core, self.readout, seed, relay_stuck=lambda: self.faults.relay_stuck_closed
        )
        self._crash_monitor = CrashMonitor(self._core) if mission.sim.crash.end_flight else None
        self.crash: CrashRecord | None = None
        tg = mission.targets
        self._active = (  # --- multi --- a house of several planes: the deck nearest the tip
            ActivePlane(self._core, lambda: self.readout.p_tip_G)
            if tg is not None and len(tg.planes) > 1
            else None
        )

    @property
    def t(self) -> float:
        """Sim time at the end of the last tick (s)."""
        return self._core.t

    @property
    def mode(self) -> FlightMode:
        """Flight mode the autopilot reports in the world's states."""
        return self._core.mode

    @mode.setter
    def mode(self, mode: FlightMode) -> None:
        self._core.mode = mode

    # ------------------------------------------------------------------ stepping
    def step(self, setpoint: Setpoint | None = None) -> None:
        """Advance exactly one controller tick (1 / ctrl_hz s).

        The setpoint is held until the next call; None keeps the last one. The first setpoint
        after arming starts the controller (before it the motors idle at MOT_SPIN_ARM);
        disarmed, the motors are off.
        """
        if setpoint is not None:
            if setpoint is not self._sp_obj:
                self._set_setpoint(setpoint)
            if self._armed_v[0]:
                self._spool_v[0] = 1
        if self._row == NOISE_BLOCK_TICKS:
            self._refill_noise()
        faults = self.faults
        fired = tick_and_step(
            self._params,
            self._state,
            self._qpos,
            self._qvel,
            self._sp,
            self._noise,
            self._row,
            faults.gusts,
            faults.losses,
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
        self._core.t = self._tick_count / self.ctrl_hz
        if self._active is not None:
            self._active.update()
        if self._crash_monitor is not None and self.crash is None:
            self._check_crash()

    def check_stable(self) -> None:
        """Raise :class:`~aeroroof.sim.stability.SimulationUnstableError` if the state diverged.

        Cheap (reads the state, changes nothing); called once per executive tick.

        Raises
        ------
        SimulationUnstableError
            Non-finite or exploding state; the message gives the reason and the sim time.
        """
        reason = instability(self.data, self._qvel, self._qpos)
        if reason is not None:
            raise SimulationUnstableError(
                f"the simulation became unstable at t = {self.t:.3f} s: {reason}; no run was "
                "recorded (the inputs, e.g. wind, stiffness or gains, are beyond what it can "
                "integrate)"
            )

    def _check_crash(self) -> None:
        """Stop the motors and keep the record if a propeller or arm touched something."""
        assert self._crash_monitor is not None
        crash = self._crash_monitor.check()
        if crash is not None:
            self.crash = crash
            self._S["crashed"] = 1
            self.disarm()

    def _refill_noise(self) -> None:
        if self._row == NOISE_BLOCK_TICKS:
            self._noise = self._rng.standard_normal((NOISE_BLOCK_TICKS, NOISE_COLUMNS))
            self._row = 0

    def _record_fire(self) -> None:
        """Record the nail of a fired tick on the pre-physics state, then step the physics."""
        self.nailgun.record_fire()
        mujoco.mj_step(self.model, self.data, self._substeps)

    def run_block(self, sps: np.ndarray, relay: np.ndarray | None = None) -> None:
        """Advance ``len(sps)`` ticks in compiled code, with the GIL released.

        Gives exactly the result of :meth:`step_array` (and ``nailgun.set_relay``) tick by
        tick, except that with ``sim.crash.end_flight`` a crash is looked for once, at the
        block's end (:meth:`step` looks every tick).

        Parameters
        ----------
        sps : ndarray, shape (n, 10)
            Setpoint rows: p_G (m), v_G (m/s), a_G (m/s^2) in G (NED), yaw (rad).
        relay : ndarray of int, shape (n,), or None
            Per tick: the nail number with the relay closed, 0 open, -1 unchanged (None:
            unchanged throughout).

        Raises
        ------
        ValueError
            If ``sps`` is not (n, 10) or ``relay`` not (n,).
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
        gun, faults = self.nailgun, self.faults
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
                faults.gusts,
                faults.losses,
                self._ctrl,
                self._xfrc,
                self._m_addr,
                self._d_addr,
                self._substeps,
            )
            for j in range(k, k + done):  # relay labels as set_relay would have kept them
                if relay[j] > 0:
                    gun.relay_nail = int(relay[j])
                elif relay[j] == 0:
                    gun.relay_nail = None
            self._row += done
            self._tick_count += done - 1 if fired else done
            self._core.t = self._tick_count / self.ctrl_hz
            if fired:
                self._record_fire()
                self._tick_count += 1
                self._core.t = self._tick_count / self.ctrl_hz
            k += done
        if n:
            self._sp[:] = sps[-1]
            self._sp_obj = None
        if self._active is not None:  # a block of a multi-plane house: chosen at its end
            self._active.update()
        # once per block: a scripted flight's crash shows at the block's end
        if self._crash_monitor is not None and self.crash is None:
            self._check_crash()

    def step_array(self, sp: np.ndarray) -> None:
        """Run :meth:`step` with the setpoint as an array.

        ``sp`` (10,) holds p_G (m), v_G (m/s), a_G (m/s^2) in G (NED) and yaw (rad).

        The fast path for scripted flights; the array is copied.
        """
        self._sp[:] = sp
        self._sp_obj = None
        if self._armed_v[0]:
            self._spool_v[0] = 1
        self.step(None)

    def run_for(self, duration_s: float, setpoint: Setpoint | None = None) -> None:
        """Step for ``duration_s`` (s) holding ``setpoint`` (None: the last one)."""
        n = round(duration_s * self.ctrl_hz)
        for _ in range(n):
            self.step(setpoint)
            setpoint = None

    def set_attitude_target(self, att: AttitudeTarget | None, mode: int) -> None:
        """Put GUIDED in its Angle sub-mode with ``att``, or back to position targets.

        ``mode`` > 0 (:mod:`aeroroof.sim.guided_attitude`) with ``att`` (rad, throttle 0..1);
        ``att`` None (or ``mode`` 0): position targets.

        The autopilot model (:class:`aeroroof.sim.backend.SimAutopilot`) decides the mode and
        the GUID_TIMEOUT; the setpoint of :meth:`step` is ignored while ``mode`` > 0.
        """
        S = self._S
        S["att_mode"] = mode if att is not None else 0
        if att is not None:
            S["att_rpy"][:] = (att.roll, att.pitch, att.yaw)
            S["att_thrust"] = att.thrust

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
        return bool(self._armed_v[0])

    @property
    def landed(self) -> bool:
        """The land detector's state (on the ground with low throttle, or disarmed)."""
        return bool(self._landed_v[0])

    def arming_failure(self) -> str | None:
        """Why :meth:`arm` would refuse now, or None."""
        S = self._S
        if S["crashed"]:
            return "crashed"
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

    # ------------------------------------------------------------------ gains
    def set_gains(self, gains: GainsConfig) -> None:
        """Use ``gains`` from the next tick on (a live PARAM_SET), keeping the fire hold time.

        The drawn rotor and pack truth (:data:`aeroroof.sim.rotor.TRUTH_SCALE_FIELDS`) is kept.

        Parameters
        ----------
        gains : GainsConfig
            The new gain set (ArduPilot units).
        """
        new = make_params(self.mission, self.sim_model, gains, self.true_mission)
        new[0]["hold_s"] = self._params[0]["hold_s"]
        for name in TRUTH_SCALE_FIELDS:  # the drawn vehicle stays the same vehicle
            new[0][name] = self._params[0][name]
        self._params[0] = new[0]
        self.gains = gains

    def __repr__(self) -> str:
        """Summarise the world: sim time, armed and landed flags, seed."""
        return (
            f"SimWorld(t={self.t:.3f} s, armed={self.armed}, landed={self.landed}, "
            f"seed={self.seed})"
        )
