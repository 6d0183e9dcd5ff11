"""Data containers of the simulator (crazyflow's ``sim/data.py``): no behaviour here.

The record layouts (:data:`PARAMS_DTYPE`, :data:`STATE_DTYPE`, their sizes and codes), a fired
nail (:class:`NailHit`) and one world's shared handles (:class:`WorldCore`). The records are
filled from a mission by :mod:`aeroroof.sim.record_fill`.

The numba tick works on two structured numpy records per world: ``params`` (constants: rates,
airframe, gains in SI, roof pose) and ``state`` (everything that evolves: estimator, controller
integrators and filters, motors, land detector, battery, wind, nailgun, clearance). Field
names are the contract between :mod:`aeroroof.sim.functional` and the Python side
(:mod:`aeroroof.sim.world`, :mod:`~aeroroof.sim.readout`, :mod:`~aeroroof.sim.faults`,
:mod:`~aeroroof.sim.nailgun`), which share one world's records through a :class:`WorldCore`.
Vectors are in G (NED) or V (FRD) as their names say.

Static types: a numba function receives one element of these arrays (``params[0]``) and reads
its fields as attributes (``P.dt``, ``S.p_hat``); numba checks each field name and type when
it compiles the function. Numpy's stubs type the element as :class:`numpy.void`, which has
no fields, and the field lists live in the dtypes, so :data:`ParamsRecord` and
:data:`StateRecord` are aliases of ``Any`` that name which dtype a numba parameter expects:
the fields are checked by numba at JIT, not by the type checker. Python code holds the same
element as a :class:`numpy.void` and reads it by subscript (``P["dt"]``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, TypeAlias

import mujoco
import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.config.sim_gains import GainsConfig
from aeroroof.interfaces import FlightMode
from aeroroof.sim.gains import si_gains
from aeroroof.sim.model import SimModel
from aeroroof.sim.rotor_records import ROTOR_PARAMS_FIELDS, ROTOR_STATE_FIELDS
from aeroroof.sim.sensing_records import SENSING_PARAMS_FIELDS, SENSING_STATE_FIELDS

__all__ = [
    "NOISE_COLUMNS",
    "MOCAP_BUFFER",
    "PARAMS_DTYPE",
    "STATE_DTYPE",
    "SETPOINT_SIZE",
    "NailHit",
    "ParamsRecord",
    "StateRecord",
    "WorldCore",
]

#: Gaussian draws per controller tick: gyro (3), accel (3), mocap position (3), turbulence
#: (5: Dryden u, v (2 states), w (2 states)), mocap heading (1).
NOISE_COLUMNS = 15
#: Ring buffer length (ticks) for motion-capture latency; the latency must fit in it.
MOCAP_BUFFER = 64
#: Setpoint vector: p_G (3), v_G (3), a_G (3), yaw.
SETPOINT_SIZE = 10
ROTORS = 8
#: Nailer draws kept per kind (fires, switch transitions); refilled at each fire, the
#: transitions between fires wrap around (:mod:`aeroroof.sim.nailer_setup`).
NAILER_DRAWS = 128
#: Most bounce pairs (open-close) per switch transition.
BOUNCE_PAIRS_MAX = 4
#: ``turb_model`` codes of the numba tick.
TURB_GAUSS_MARKOV = 0
TURB_DRYDEN = 1
#: ``turb_sigma`` when the intensity follows the mean wind (``turbulence_std_m_s: null``).
TURB_SIGMA_FROM_WIND = -1.0

#: A :data:`PARAMS_DTYPE` record as a numba function receives it (fields read as attributes,
#: checked by numba at JIT, not statically; see the module docstring).
ParamsRecord: TypeAlias = Any
#: A :data:`STATE_DTYPE` record as a numba function receives it (fields read and written as
#: attributes, checked by numba at JIT, not statically; see the module docstring).
StateRecord: TypeAlias = Any

_GAIN_FIELDS = tuple(si_gains(GainsConfig()).keys())

PARAMS_DTYPE = np.dtype(
    [
        ("dt", "f8"),
        ("pos_div", "i8"),
        ("mocap_div", "i8"),
        ("mocap_delay", "i8"),
        ("mass", "f8"),
        ("weight", "f8"),
        ("t_max", "f8"),
        ("expo_phys", "f8"),
        ("u0_phys", "f8"),
        ("u1_phys", "f8"),
        ("rotor_V", "f8", (ROTORS, 3)),
        ("roll_f", "f8", (ROTORS,)),
        ("pitch_f", "f8", (ROTORS,)),
        ("yaw_f", "f8", (ROTORS,)),
        ("rotor_down_V", "f8", (3,)),
        ("prop_radius", "f8"),
        ("ground_z", "f8"),
        ("ge_on", "f8"),
        ("ge_max", "f8"),
        ("drag_quad", "f8"),
        ("drag_lin", "f8"),
        ("wind_mean", "f8", (3,)),
        ("turb_model", "i8"),
        ("turb_sigma", "f8"),
        ("turb_tau", "f8"),
        ("turb_v_min", "f8"),
        ("noise_on", "f8"),
        ("mocap_sigma", "f8"),
        ("gyro_sigma", "f8"),
        ("accel_sigma", "f8"),
        ("est_kp", "f8"),
        ("est_kv", "f8"),
        ("mocap_h", "f8"),
        ("mocap_yaw_sigma", "f8"),
        ("att_kp", "f8"),
        ("att_ki", "f8"),
        ("accel_bias_k", "f8"),
        ("mocap_timeout", "f8"),
        ("land_trigger", "f8"),
        ("land_thr_ratio", "f8"),
        ("land_speed_max", "f8"),
        ("endurance", "f8"),
        ("hover_learn_tc", "f8"),
        ("R_G2R", "f8", (3, 3)),
        ("t_R2G", "f8", (3,)),
        ("deck_len", "f8"),
        ("deck_wid", "f8"),
        ("tool_q", "i8"),
        ("switch_q", "f8"),
        ("hold_s", "f8"),
    ]
    + [(name, "f8") for name in _GAIN_FIELDS]
    # --- rotor --- (sim.rotors: aeroroof.sim.rotor_records)
    + ROTOR_PARAMS_FIELDS
    # --- sensing ---
    + SENSING_PARAMS_FIELDS
    # --- nailer --- (aeroroof.sim.nailer; filled by aeroroof.sim.nailer_setup)
    + [
        ("sw_q_off", "f8"),  # switch release compression (m), <= switch_q
        ("rearm_s", "f8"),  # seen switch open this long re-arms the trigger (s)
        ("bounce_s", "f8"),  # contact bounce time after a transition (s)
        ("delay_median", "f8"),  # drive delay median (s); 0: the nail leaves on the fire tick
        ("delay_sigma", "f8"),  # std of ln(delay) (-)
        ("misfire_p", "f8"),  # per-shot misfire probability (-)
        ("misfire_recoil", "f8"),  # misfire recoil as a fraction of J (-)
        ("recoil_F", "f8"),  # recoil actuator force during the stroke (N); 0: no recoil
        ("recoil_ticks", "i8"),  # stroke length (ticks)
        ("recoil_act", "i8"),  # actuator index of the recoil force (-1: none)
    ]
)

STATE_DTYPE = np.dtype(
    [
        ("tick", "i8"),
        ("t", "f8"),
        ("armed", "i8"),
        ("spool", "i8"),
        ("landed", "i8"),
        ("land_timer", "f8"),
        # truth, converted from MuJoCo at the start of each tick
        ("p", "f8", (3,)),
        ("v", "f8", (3,)),
        ("q", "f8", (4,)),
        ("w", "f8", (3,)),
        ("v_prev", "f8", (3,)),
        # estimator
        ("p_hat", "f8", (3,)),
        ("v_hat", "f8", (3,)),
        ("a_meas", "f8", (3,)),
        ("gyro_f", "f8", (3,)),
        ("q_hat", "f8", (4,)),  # attitude estimate q_V2G (complementary filter)
        ("bg_hat", "f8", (3,)),  # gyro bias estimate (rad/s, V)
        ("ba_hat_z", "f8"),  # accelerometer bias estimate along z_V (m/s^2)
        ("att_corr", "f8", (3,)),  # correction rate held between mocap updates (rad/s, V)
        ("b_g", "f8", (3,)),  # true gyro bias (rad/s, V), drawn per seed
        ("b_a", "f8", (3,)),  # true accelerometer bias (m/s^2, V), drawn per seed
        ("mocap_t", "f8"),
        ("healthy", "i8"),
        ("buf_true", "f8", (MOCAP_BUFFER, 3)),
        ("buf_hat", "f8", (MOCAP_BUFFER, 3)),
        # position controller
        ("vxy_ef", "f8", (2,)),
        ("vxy_ef_prev", "f8", (2,)),
        ("vxy_df", "f8", (2,)),
        ("vxy_i", "f8", (2,)),
        ("accz_ef", "f8"),
        ("accz_i", "f8"),
        ("thr_hover", "f8"),
        ("roll_cmd", "f8"),
        ("pitch_cmd", "f8"),
        ("throttle", "f8"),
        ("a_cmd", "f8", (3,)),
        # attitude and rate controllers
        ("rpy_tgt", "f8", (3,)),  # shaped attitude target (roll, pitch, yaw), rad
        ("rpy_rate_tgt", "f8", (3,)),  # its Euler rates, rad/s
        ("rate_tgt", "f8", (3,)),
        ("rate_ef", "f8", (3,)),
        ("rate_ef_prev", "f8", (3,)),
        ("rate_df", "f8", (3,)),
        ("rate_i", "f8", (3,)),
        ("rpy_out", "f8", (3,)),
        # motors
        ("actuator", "f8", (ROTORS,)),
        ("thrust_cmd", "f8", (ROTORS,)),
        ("ge_gain", "f8", (ROTORS,)),  # ground-effect thrust gain of each rotor (-)
        # environment
        ("battery", "f8"),
        ("turb", "f8", (3,)),  # turbulence velocity (m/s, G)
        ("turb_x", "f8", (5,)),  # unit-variance shaping-filter states: u, v1, v2, w1, w2
        ("wind", "f8", (3,)),
        ("f_aero", "f8", (3,)),
        # propeller clearance
        ("clearance", "f8"),
        ("min_clearance", "f8"),
        ("strike", "i8"),
        # nailgun (sequential trigger)
        ("relay", "i8"),
        ("switch_stuck", "i8"),
        ("switch", "i8"),
        ("press_t0", "f8"),
        ("fire_ready", "i8"),
        # scratch vectors of the tick (views into the record: no allocation per tick)
        ("scratch3", "f8", (10, 3)),
        ("scratch4", "f8", (4, 4)),
        ("scratch33", "f8", (2, 3, 3)),
        # --- rotor --- (sim.rotors: aeroroof.sim.rotor_records)
        *ROTOR_STATE_FIELDS,
        # --- sensing ---
        *SENSING_STATE_FIELDS,
        # --- nailer --- (aeroroof.sim.nailer)
        ("sw_phys", "i8"),  # physical contact state (hysteresis), 1 pressed
        ("sw_t0", "f8"),  # time of its last transition (s)
        ("sw_row", "i8"),  # row of nl_bounce drawn for that transition
        ("open_t0", "f8"),  # seen switch open since (s); -1: pressed
        ("fire_now", "i8"),  # the trigger fired this tick
        ("shot_now", "i8"),  # a nail (or a misfire) left this tick
        ("shot_pending", "i8"),  # a fire waits for its drive delay
        ("shot_t", "f8"),  # when it leaves (s)
        ("shot_misfire", "i8"),  # that shot is a misfire
        ("recoil_left", "i8"),  # recoil ticks still to apply
        ("recoil_scale", "f8"),  # recoil fraction of this shot (-)
        ("nl_z", "f8", (NAILER_DRAWS,)),  # standard normal per fire (delay)
        ("nl_u", "f8", (NAILER_DRAWS,)),  # uniform per fire (misfire)
        ("nl_shot_i", "i8"),
        ("nl_bounce", "f8", (NAILER_DRAWS, 1 + 2 * BOUNCE_PAIRS_MAX)),  # per transition
        ("nl_bounce_i", "i8"),
        # --- crash ---
        ("crashed", "i8"),  # 1 once a propeller or arm touched something (sim.crash.end_flight)
        # --- sched --- (GUIDED attitude/thrust targets: aeroroof.sim.guided_attitude)
        ("att_mode", "i8"),  # 0 position targets, 1 attitude + thrust, 2 that target timed out
        ("att_prev", "i8"),  # att_mode of the previous tick (re-init on leaving)
        ("att_rpy", "f8", (3,)),  # SET_ATTITUDE_TARGET roll, pitch, yaw (rad)
        ("att_thrust", "f8"),  # its thrust (throttle 0..1, GUID_OPTIONS bit 3: thrust)
    ]
)


@dataclass(frozen=True)
class NailHit:
    """A nail fired by the simulated nailgun.

    Attributes
    ----------
    t : float
        Sim time of the fire (s).
    nail : int | None
        Nail index the relay was closed for (from 1), if known.
    p_R : ndarray, shape (3,)
        Tooltip contact point in R at the fire (m); z_R is about 0 when on the deck.
    in_contact : bool
        The tooltip touched the roof deck (False: a nail into the air).
    misfire : bool
        The gun cycled without setting a nail (the fire event happened all the same).
    """

    t: float
    nail: int | None
    p_R: np.ndarray
    in_contact: bool
    misfire: bool = False


@dataclass(eq=False)
class WorldCore:
    """What one world's stepping, readouts, faults and nailgun share; no behaviour.

    :class:`aeroroof.sim.world.SimWorld` creates it, advances ``data`` and the records and
    keeps ``t``; the other pieces read and write through it.

    Attributes
    ----------
    mission : MissionConfig
        The world's TRUE mission (:func:`aeroroof.sim.truth.true_mission`): the vehicle and
        scene as they are, which the physics and the readouts use.
    sim_model : SimModel
        Compiled model and its indices.
    data : mujoco.MjData
        MuJoCo state (W, B frames; convert with :mod:`aeroroof.sim.frames`).
    params : ndarray, shape (1,) of :data:`PARAMS_DTYPE`
        Constants of the tick.
    state : ndarray, shape (1,) of :data:`STATE_DTYPE`
        Evolving state of the tick.
    t : float
        Sim time at the end of the last tick (s).
    mode : FlightMode
        Flight mode the autopilot reports (set by :class:`aeroroof.sim.backend.SimAutopilot`).
    """

    mission: MissionConfig
    sim_model: SimModel
    data: mujoco.MjData
    params: np.ndarray
    state: np.ndarray
    t: float = 0.0
    mode: FlightMode = FlightMode.GUIDED

    @property
    def P(self) -> np.void:
        """The constant record ``params[0]`` (a view)."""
        return self.params[0]

    @property
    def S(self) -> np.void:
        """The state record ``state[0]`` (a view)."""
        return self.state[0]
