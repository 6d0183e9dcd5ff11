"""Simulator parameters: airframe, loop rates, sensors, wind, contact, battery, gain set.

The ``sim:`` section of a mission file. Everything is SI (field names carry the unit). The
gains themselves are not here: ``sim.gains`` names a gain set (:class:`GainSet`, or a YAML
path), loaded into :class:`aeroroof.config.sim_gains.GainsConfig` (ArduPilot parameter names
and units) by :mod:`aeroroof.sim.gains`.

Values marked ESTIMATE follow ``reference/vehicle.md`` (DJI S1000 with the paper's nailgun).
"""

from __future__ import annotations

from enum import Enum, StrEnum

from pydantic import Field, model_validator

from aeroroof.config.base import Frozen, Vec3
from aeroroof.config.sim_command import CommandConfig
from aeroroof.config.sim_compliance import ComplianceConfig
from aeroroof.config.sim_crash import CrashConfig
from aeroroof.config.sim_localisation import LocalisationConfig
from aeroroof.config.sim_nailer import NailerConfig
from aeroroof.config.sim_rotor import RotorsConfig
from aeroroof.config.sim_rtl import RtlConfig
from aeroroof.config.sim_sensing import SensingConfig
from aeroroof.config.sim_truth import TruthSpreadConfig
from aeroroof.config.worlds import SOURCES, World

__all__ = [
    "BUNDLED_GAIN_SETS",
    "GainSet",
    "TurbulenceModel",
    "AirframeConfig",
    "RatesConfig",
    "SensorConfig",
    "WindConfig",
    "GroundEffectConfig",
    "ContactConfig",
    "BatteryConfig",
    "LandDetectConfig",
    "SimConfig",
]


class GainSet(StrEnum):
    """Gain sets shipped in ``aeroroof/sim/data``.

    One ``<value>.yaml`` each, its header says how it was made; the values are what
    ``--gains``, campaign files and summary.json spell.
    """

    SET1 = "set1"
    """ArduPilot Copter's defaults."""
    SET2 = "set2"
    """Tuned for this airframe with its tool (the default)."""
    STEEP = "steep"
    """set2 with the position-loop integrators rebalanced so the press leans into steep
    (45 deg) roofs."""
    AEROROOF = "aeroroof"
    """set2's gains with the thrust press: one configuration for every slope (issue 13)."""


BUNDLED_GAIN_SETS: tuple[str, ...] = tuple(g.value for g in GainSet)
"""The values of :class:`GainSet` as plain strings (CLI choices, messages)."""


class AirframeConfig(Frozen):
    """Rigid body, rotors and landing gear of the simulated vehicle (mass: ``vehicle.mass_kg``)."""

    inertia_kg_m2: Vec3 = Field(
        [0.60, 0.65, 0.50], description="principal inertia (Ixx, Iyy, Izz) about the CoM, FRD"
    )
    com_V_m: Vec3 = Field(
        [0.02, 0.0, 0.10],
        description="centre of mass in V, FRD (m): nailgun and battery hang below the rotors",
    )
    rotor_thrust_max_N: float = Field(
        27.5, gt=0.0, le=500.0, description="static thrust of one rotor at full actuator (N)"
    )
    rotor_torque_ratio_m: float = Field(
        0.015, ge=0.0, le=0.1, description="rotor drag torque / thrust (m)"
    )
    motor_time_constant_s: float = Field(
        0.06, gt=0.0, le=1.0, description="first-order motor-propeller thrust lag (s)"
    )
    thrust_expo: float = Field(
        0.65, ge=0.0, le=1.0, description="physical thrust curve T/Tmax = (1-e) x + e x^2"
    )
    actuator_zero_thrust: float = Field(
        0.15, ge=0.0, lt=1.0, description="actuator fraction where thrust starts (ESC range low)"
    )
    actuator_full_thrust: float = Field(
        0.95, gt=0.0, le=1.0, description="actuator fraction of full thrust (ESC range high)"
    )
    thrust_axis_tilt_deg: float = Field(
        2.0,
        ge=-15.0,
        le=15.0,
        description="all rotor axes tilted about y_V so the thrust leans aft; the vehicle then "
        "hovers nose-down by this angle (the paper's measured -2 deg hover pitch)",
    )
    thrust_axis_roll_deg: float = Field(
        0.0,
        ge=-15.0,
        le=15.0,
        description="all rotor axes then tilted about x_V so the thrust leans to the right "
        "(+y_V); the vehicle then hovers rolled left by this angle (0: the paper reports no "
        "hover roll; drawn by sim.truth)",
    )
    gear_half_span_m: float = Field(
        0.25, gt=0.0, le=2.0, description="landing-gear feet at (+-s, +-s) in V (m)"
    )
    foot_radius_m: float = Field(0.02, gt=0.0, le=0.2, description="landing-gear foot radius (m)")
    tip_mass_kg: float = Field(
        0.05, gt=0.0, le=1.0, description="moving nose piece of the nailgun (m), part of the total"
    )
    tip_radius_m: float = Field(0.005, gt=0.0, le=0.05, description="tooltip sphere radius (m)")
    tip_damping_N_s_m: float = Field(
        8.0, ge=0.0, le=1000.0, description="viscous damping of the tooltip slide (N s/m)"
    )
    drag_area_m2: float = Field(
        0.15, ge=0.0, le=10.0, description="quadratic drag C_d A of the airframe (m^2)"
    )
    linear_drag_N_s_m: float = Field(
        0.4, ge=0.0, le=100.0, description="rotor induced (linear) drag per airspeed (N s/m)"
    )

    @model_validator(mode="after")
    def _check_range(self) -> AirframeConfig:
        if self.actuator_full_thrust <= self.actuator_zero_thrust:
            raise ValueError(
                f"actuator_full_thrust ({self.actuator_full_thrust}) must exceed "
                f"actuator_zero_thrust ({self.actuator_zero_thrust})"
            )
        return self


class RatesConfig(Frozen):
    """Loop rates; each must divide the one above it (commands are held between ticks)."""

    physics_hz: float = Field(1200.0, ge=1000.0, le=20000.0, description="MuJoCo step rate (Hz)")
    rate_ctrl_hz: float = Field(
        400.0, ge=50.0, le=2000.0, description="main loop: attitude/rate control and mixer (Hz)"
    )
    pos_ctrl_hz: float = Field(400.0, ge=10.0, le=2000.0, description="position control (Hz)")
    mocap_hz: float = Field(100.0, ge=1.0, le=1000.0, description="motion-capture rate (Hz)")

    @model_validator(mode="after")
    def _check_divisible(self) -> RatesConfig:
        for name, hi, lo in (
            ("physics_hz / rate_ctrl_hz", self.physics_hz, self.rate_ctrl_hz),
            ("rate_ctrl_hz / pos_ctrl_hz", self.rate_ctrl_hz, self.pos_ctrl_hz),
            ("rate_ctrl_hz / mocap_hz", self.rate_ctrl_hz, self.mocap_hz),
        ):
            ratio = hi / lo
            if ratio < 1.0 or abs(ratio - round(ratio)) > 1e-9:
                raise ValueError(f"{name} must be a whole number >= 1, got {ratio:.6g}")
        return self

    @property
    def substeps(self) -> int:
        """Physics steps per controller tick."""
        return round(self.physics_hz / self.rate_ctrl_hz)


class SensorConfig(Frozen):
    """Motion capture, IMU and the position estimator."""

    noise_enabled: bool = Field(True, description="add sensor noise (seeded)")
    mocap_position_noise_m: float = Field(
        0.001, ge=0.0, le=0.1, description="motion-capture position noise, 1 sigma per axis (m)"
    )
    mocap_latency_s: float = Field(
        0.0075, ge=0.0, le=0.5, description="motion-capture latency (s), rounded to ticks"
    )
    mocap_timeout_s: float = Field(
        0.2, gt=0.0, le=5.0, description="estimate unhealthy when mocap is older than this (s)"
    )
    gyro_noise_rad_s: float = Field(0.003, ge=0.0, le=1.0, description="gyro noise, 1 sigma")
    accel_noise_m_s2: float = Field(0.05, ge=0.0, le=10.0, description="accel noise, 1 sigma")
    estimator_bandwidth_rad_s: float = Field(
        6.0, gt=0.0, le=100.0, description="position/velocity observer natural frequency (rad/s)"
    )
    gyro_bias_rad_s: float = Field(
        0.003,
        ge=0.0,
        le=0.2,
        description="gyro turn-on bias, 1 sigma per axis (rad/s, V); drawn once per seed and "
        "held constant (MEMS gyros of flight controllers: ~0.1-0.5 deg/s)",
    )
    accel_bias_m_s2: float = Field(
        0.05,
        ge=0.0,
        le=2.0,
        description="accelerometer bias after calibration, 1 sigma per axis (m/s^2, V); drawn "
        "once per seed and held constant",
    )
    mocap_yaw_noise_rad: float = Field(
        0.002, ge=0.0, le=0.5, description="motion-capture heading noise, 1 sigma (rad)"
    )
    attitude_kp_rad_s: float = Field(
        1.0,
        gt=0.0,
        le=10.0,
        description="complementary filter: proportional correction rate of the attitude "
        "estimate towards the accelerometer tilt and the mocap heading (1/s); well below the "
        "position observer's bandwidth, whose innovation it uses",
    )
    attitude_ki_rad_s2: float = Field(
        0.25,
        ge=0.0,
        le=10.0,
        description="complementary filter: gyro-bias integral gain (1/s^2); with kp 1/s the "
        "bias loop is critically damped (kp^2 = 4 ki)",
    )
    accel_bias_gain_1_s: float = Field(
        0.2,
        ge=0.0,
        le=10.0,
        description="estimator: rate of the z_V accelerometer-bias estimate (1/s), ~5 s",
    )


class TurbulenceModel(str, Enum):
    """Continuous turbulence model of :class:`WindConfig`."""

    DRYDEN = "dryden"
    """MIL-F-8785C / MIL-HDBK-1797 Dryden, low-altitude form (u first, v and w second order)."""
    GAUSS_MARKOV = "gauss_markov"
    """First-order Gauss-Markov per G axis with ``turbulence_time_constant_s`` (legacy)."""


class WindConfig(Frozen):
    """Mean wind, continuous turbulence and (through the world's API) discrete gusts, in G.

    Dryden (the default): scale lengths from the altitude h above the ground (clamped to the
    model's 10 ft floor): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (h in ft);
    intensities sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 with
    sigma_w = 0.1 W_20, W_20 the mean wind speed at 20 ft (6 m), taken as the norm of
    ``mean_G_m_s`` (MIL-F-8785C, light turbulence), unless ``turbulence_std_m_s`` fixes
    sigma_u. The frozen field is carried past the vehicle at the mean wind speed, no slower
    than ``dryden_speed_min_m_s``.
    """

    mean_G_m_s: Vec3 = Field(
        [0.0, 0.0, 0.0], description="mean wind velocity in G, NED (m/s); its norm is W_20"
    )
    turbulence_model: TurbulenceModel = Field(
        TurbulenceModel.DRYDEN, description="dryden (MIL-F-8785C) or gauss_markov (legacy)"
    )
    turbulence_std_m_s: float | None = Field(
        None,
        ge=0.0,
        le=20.0,
        description="Dryden: horizontal intensity sigma_u = sigma_v (m/s), sigma_w follows the "
        "altitude ratio; null: from the mean wind (sigma_w = 0.1 W_20). Gauss-Markov: 1 sigma "
        "per axis (null: 0)",
    )
    turbulence_time_constant_s: float = Field(
        2.0, gt=0.0, le=100.0, description="Gauss-Markov correlation time (s); unused by Dryden"
    )
    dryden_speed_min_m_s: float = Field(
        1.0,
        gt=0.0,
        le=50.0,
        description="Dryden: the turbulence is advected past the vehicle at the mean wind speed, "
        "but no slower than this (m/s), so a calm hover keeps finite time scales L / V",
    )
    air_density_kg_m3: float = Field(1.225, gt=0.0, le=2.0, description="air density (kg/m^3)")


class GroundEffectConfig(Frozen):
    """Ground effect per rotor, Cheeseman & Bennett (1955), ARC R&M 3021.

    T / T_inf = 1 / (1 - (R / 4 z)^2), z the distance from the rotor along its axis to the
    surface below it: the roof deck where the axis meets the deck, else the ground; the
    nearer surface (the stronger effect) wins. Derived from a method-of-images source model
    for a single rotor over an infinite plane parallel to the disc; it agrees with
    measurements for z / R >~ 0.5 and diverges at z = R / 4, so the gain is capped
    (``max_gain``); a sloped deck and the neighbouring rotors are outside its assumptions.
    """

    enabled: bool = Field(True, description="apply ground effect")
    max_gain: float = Field(1.3, ge=1.0, le=2.0, description="cap on the thrust gain")


class ContactConfig(Frozen):
    """Tooltip contact with the roof deck and the ground."""

    friction_mu: float = Field(
        0.7, ge=0.0, le=3.0, description="tooltip-on-shingle Coulomb friction coefficient"
    )
    ground_friction_mu: float = Field(1.0, ge=0.0, le=3.0, description="feet on the ground")
    solref_time_constant_s: float = Field(
        0.004,
        gt=0.0,
        le=0.1,
        description="MuJoCo contact time constant (s); fixed so results do not depend on the "
        "physics rate (needs >= 2 physics steps)",
    )


class BatteryConfig(Frozen):
    """Energy-counting battery: drains with (thrust / hover thrust)^1.5."""

    initial_fraction: float = Field(1.0, ge=0.0, le=1.0, description="charge at start, 0..1")
    hover_endurance_s: float = Field(
        720.0, gt=0.0, le=36000.0, description="hover time from full to empty (s)"
    )
    arming_min_fraction: float = Field(
        0.3, ge=0.0, le=1.0, description="arming check: refuse to arm below this charge"
    )


class LandDetectConfig(Frozen):
    """ArduPilot-style land detector (LAND_DETECTOR_TRIGGER_SEC and friends)."""

    trigger_s: float = Field(1.0, gt=0.0, le=10.0, description="conditions held this long (s)")
    throttle_ratio: float = Field(
        0.25, gt=0.0, le=1.0, description="throttle below this fraction of hover throttle"
    )
    speed_max_m_s: float = Field(0.3, gt=0.0, le=5.0, description="speed below this (m/s)")


class SimConfig(Frozen):
    """All simulator parameters (the ``sim:`` section of a mission file)."""

    gains: str = Field(
        "set2",
        min_length=1,
        description=(
            "bundled gain set (set1 = ArduPilot defaults, set2 = tuned, steep = for 45 deg "
            "roofs) or a YAML path"
        ),
    )
    airframe: AirframeConfig = AirframeConfig()
    rates: RatesConfig = RatesConfig()
    sensors: SensorConfig = SensorConfig()
    wind: WindConfig = WindConfig()
    ground_effect: GroundEffectConfig = GroundEffectConfig()
    contact: ContactConfig = ContactConfig()
    battery: BatteryConfig = BatteryConfig()
    land_detect: LandDetectConfig = LandDetectConfig()
    # --- truth ---
    truth: TruthSpreadConfig = Field(
        TruthSpreadConfig(),
        description="spreads of the true vehicle and scene around this mission file "
        "(uniform half-widths, all 0: the true world is the believed one)",
    )
    rotors: RotorsConfig = Field(
        RotorsConfig(),
        description="rotor and power model: curve (today's, default) or motor "
        "(config/sim_rotor.py)",
    )
    # --- sensing ---
    sensing: SensingConfig = SensingConfig()
    # --- command ---
    command: CommandConfig = CommandConfig()
    # --- nailer ---
    nailer: NailerConfig = NailerConfig()
    compliance: ComplianceConfig = ComplianceConfig()
    # --- crash ---
    crash: CrashConfig = CrashConfig()
    # --- rtl ---
    rtl: RtlConfig = Field(
        RtlConfig(),
        description="the simulated vehicle's RTL: ArduCopter's (RTL_ALT, RTL_CLIMB_MIN, "
        "RTL_CONE_SLOPE, RTL_LOIT_TIME; config/sim_rtl.py) or, off, the ideal world's "
        "simplified one",
    )
    # --- fusion ---
    localisation: LocalisationConfig = Field(
        LocalisationConfig(),
        description="what localises the final approach: mocap (default, today's flight), "
        "vision (GNSS-grade estimate + onboard camera) or both (config/sim_localisation.py)",
    )
    # --- worlds ---
    world: World = Field(
        World.IDEAL,
        description="the world preset whose fragments were merged under this mission "
        "(aeroroof.config.worlds; set by the loader, ideal = the model defaults)",
    )
    world_sources: tuple[str, ...] = Field(
        (),
        description="the world's fragments (error sources) merged, in merge order; set by the "
        "loader, fewer than the world has when aeroroof budget leaves one out",
    )

    @model_validator(mode="after")
    def _check_sources(self) -> SimConfig:
        unknown = [s for s in self.world_sources if s not in SOURCES]
        if unknown:
            raise ValueError(
                f"sim.world_sources: got {unknown}: expected names among {', '.join(SOURCES)}"
            )
        return self
