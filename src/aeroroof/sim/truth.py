"""Belief and truth: the true vehicle and scene drawn from the seed around the mission file.

The mission file is what the operator believes. :func:`draw_truth` draws the world the
simulator actually flies from the seed and ``sim.truth``
(:class:`~aeroroof.config.sim_truth.TruthSpreadConfig`, uniform half-widths), and
:func:`true_mission` writes it as the mission the physics is built from. The controller,
estimator, executive and planner keep the believed mission; they never see a :class:`Truth`
(``aeroroof.guidance`` and ``aeroroof.executive`` do not import this module).

The draw uses its own generator, ``np.random.default_rng([seed, TRUTH_RNG_TAG])``, never the
world's noise stream, and nothing at all is drawn when every spread is 0: then the true
world is the believed one, object for object, and every run stays bit for bit as it was.
Every quantity is drawn in a fixed order whatever its spread, so switching one spread off
(``aeroroof budget``) leaves the draws of the others unchanged.

Hover pitch: what makes the vehicle hover nose-down
----------------------------------------------------
The paper measured a hover pitch of -2 deg and attributes it to the nailgun's weight
imbalance. In a static hover under position hold (v = 0, a = 0, calm air) the rigid body
balances forces and moments about its centre of mass c. With the eight thrusts T_i along
unit axes n_i (V) at hubs r_i:

- force: ``R_V2G sum_i T_i n_i + m g e_z = 0``;
- moment about c: ``sum_i (r_i - c) x T_i n_i + (drag torques) = 0``.

If every axis is ``n_i = -z_V`` the force balance alone fixes the attitude: ``R_V2G z_V`` is
vertical, roll = pitch = 0, whatever c is. The moment balance is met by unequal thrusts
(thrust-weighted hub centre at c), which the rate loop's integrators (ATC_RAT_*_I) find
within a second or two. So a CoM offset alone is trimmed out at a level attitude: on a real
copter it shows as unequal motor outputs (RCOU), not as a pitch. An accelerometer
level-calibration error (AHRS_TRIM) does not tilt the vehicle either: the external position
loop (motion capture) drives the true net force to zero, so the true attitude stays level
and only the attitude *estimate* carries the trim error (a sensing error, not modelled here).
What does tilt the true vehicle is a common tilt of the rotor axes: with
``n_i = (-sin tau, 0, -cos tau)`` the force balance gives pitch = -tau, held by the position
controller's velocity integrator. On an S1000 the motors sit on mounts clamped to the folding
arm tubes, and a tube turned in its clamp or hinge tilts its rotor; the mean of the eight is
the aggregate tilt tau. This is the cause implemented as truth: the true tilt is
``sim.airframe.thrust_axis_tilt_deg`` (the believed cause of the believed -2 deg) plus a
uniform spread (``sim.truth.thrust_axis_tilt_deg``), and the true hover pitch follows from
it. The same mounts tilt the axes sideways: ``sim.airframe.thrust_axis_roll_deg`` (believed
0, the paper reports no hover roll) with its own spread; with both, ``n = Rx(r) Ry(tau)
(-z_V)`` and the vehicle hovers at pitch -tau, roll -r. The weight imbalance is drawn too
(``sim.truth.com_V_m``): it moves the thrust-weighted hub centre to
``x = c_x - c_z tan(tau) / cos(r)``, ``y = c_y + c_z tan(r)`` but leaves the attitude alone.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.transforms import Transform

__all__ = [
    "SPREAD_DECK_EXTENT_M",
    "TRUTH_RNG_TAG",
    "Truth",
    "believed_from_true_R",
    "deck_angle_scale",
    "draw_truth",
    "true_mission",
]

#: Second word of the truth generator's seed (``"tr"`` in ASCII): a stream of its own.
TRUTH_RNG_TAG = 0x7472

SPREAD_DECK_EXTENT_M = 1.2192
"""The deck the ``deck_*`` angle spreads describe (m): the lab's 4 ft plywood deck, set out by
hand (``deck_yaw_deg`` 1 deg is 21 mm at its far end). A larger plane (a house's, in a sortie)
is set out and measured to the same positional tolerance at its edges, not to the same angle:
its angle half-widths are the spread's times this over its larger extent
(:func:`deck_angle_scale`), so that the far edge errs by what the lab deck's does. Without
that, 1 deg of yaw about a 16 m plane's corner put its far shingles 28 cm off the belief
(the lab world's sorties pressed 13 cm off the believed face there and skipped the nails)."""


def deck_angle_scale(length_m: float, width_m: float) -> float:
    """Return the factor on the ``deck_*`` angle half-widths for a plane of this extent.

    Parameters
    ----------
    length_m, width_m : float
        The plane's extent along x_R and y_R (m).

    Returns
    -------
    float
        ``min(1, SPREAD_DECK_EXTENT_M / max(length_m, width_m))``: exactly 1 for the lab deck
        and anything smaller (their draws are unchanged).
    """
    extent = max(float(length_m), float(width_m))
    return 1.0 if extent <= SPREAD_DECK_EXTENT_M else SPREAD_DECK_EXTENT_M / extent


ROTORS = 8


@dataclass(frozen=True)
class Truth:
    """The drawn true values of one world (absolute values; ``*_scale``: 1.0 = nominal).

    Attributes
    ----------
    tool_w_m, tool_l_m, tool_h_m : float
        True tool offsets w, l, h (m).
    tool_mount_angle_deg : float
        True mount angle delta (deg).
    com_V_m : tuple of 3 float
        True centre of mass of the vehicle body in V, FRD (m).
    mass_kg : float
        True total take-off mass (kg).
    inertia_kg_m2 : tuple of 3 float
        True principal inertia (Ixx, Iyy, Izz) (kg m^2).
    thrust_axis_tilt_deg : float
        True aggregate rotor-axis tilt about y_V (deg); the vehicle hovers at pitch -tilt.
    thrust_axis_roll_deg : float
        True aggregate rotor-axis tilt about x_V (deg); the vehicle hovers at roll -roll.
    motor_kt_scale, motor_kq_scale, motor_tau_scale : tuple of 8 float
        Per motor (motor-number order): thrust coefficient, drag-torque coefficient and time
        constant relative to nominal (-).
    batt_r_scale : float
        Battery internal resistance relative to nominal (-).
    friction_mu : float
        True tip-on-shingle friction coefficient (-).
    roof_corner_G_m : tuple of 3 float
        True deck corner in G, NED (m).
    roof_yaw_deg, roof_slope_deg, roof_roll_deg : float
        True deck pose (deg).
    shingle_origin_R_m : tuple of 2 float
        True butt-left corner of the shingle in the true R, (x_R, y_R) (m).
    shingle_rotation_deg : float
        True rotation of the shingle about z_R around its butt-left corner (deg).
    """

    tool_w_m: float
    tool_l_m: float
    tool_h_m: float
    tool_mount_angle_deg: float
    com_V_m: tuple[float, ...]
    mass_kg: float
    inertia_kg_m2: tuple[float, ...]
    thrust_axis_tilt_deg: float
    thrust_axis_roll_deg: float
    motor_kt_scale: tuple[float, ...]
    motor_kq_scale: tuple[float, ...]
    motor_tau_scale: tuple[float, ...]
    batt_r_scale: float
    friction_mu: float
    roof_corner_G_m: tuple[float, ...]
    roof_yaw_deg: float
    roof_slope_deg: float
    roof_roll_deg: float
    shingle_origin_R_m: tuple[float, ...]
    shingle_rotation_deg: float

    def as_dict(self) -> dict[str, Any]:
        """Return the values as JSON-ready plain types (tuples as lists)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}


def _believed_delta_deg(mission: MissionConfig) -> float:
    """Return the believed mount angle (deg): the fixed one, or the believed slope."""
    m = mission.tool.mount_angle_deg
    return mission.roof.slope_deg if m is None else m


def _nominal(mission: MissionConfig) -> Truth:
    """Truth equal to the belief (no draw)."""
    v, t, af, r = mission.vehicle, mission.tool, mission.sim.airframe, mission.roof
    ones = (1.0,) * ROTORS
    return Truth(
        tool_w_m=t.w_m,
        tool_l_m=t.l_m,
        tool_h_m=t.h_m,
        tool_mount_angle_deg=_believed_delta_deg(mission),
        com_V_m=tuple(af.com_V_m),
        mass_kg=v.mass_kg,
        inertia_kg_m2=tuple(af.inertia_kg_m2),
        thrust_axis_tilt_deg=af.thrust_axis_tilt_deg,
        thrust_axis_roll_deg=af.thrust_axis_roll_deg,
        motor_kt_scale=ones,
        motor_kq_scale=ones,
        motor_tau_scale=ones,
        batt_r_scale=1.0,
        friction_mu=mission.sim.contact.friction_mu,
        roof_corner_G_m=tuple(r.corner_G_m),
        roof_yaw_deg=r.yaw_deg,
        roof_slope_deg=r.slope_deg,
        roof_roll_deg=r.roll_deg,
        shingle_origin_R_m=tuple(mission.shingle.origin_R_m),
        shingle_rotation_deg=0.0,
    )


def _floats(a: np.ndarray) -> tuple[float, ...]:
    return tuple(float(x) for x in a)


def draw_truth(mission: MissionConfig, seed: int) -> Truth:
    """Draw the true vehicle and scene of seed ``seed`` around the believed ``mission``.

    Parameters
    ----------
    mission : MissionConfig
        The believed mission; ``mission.sim.truth`` gives the spreads (uniform half-widths).
    seed : int
        The world's seed (>= 0); the draw uses ``default_rng([seed, TRUTH_RNG_TAG])``.

    Returns
    -------
    Truth
        The drawn values; equal to the belief, with nothing drawn, when every spread is 0.

    Raises
    ------
    ValueError
        If a drawn value is unphysical (friction below 0, a total mass not above the tool's,
        an inertia no rigid body has).
    """
    spread = mission.sim.truth
    base = _nominal(mission)
    if spread.is_zero:
        return base
    rng = np.random.default_rng([seed, TRUTH_RNG_TAG])

    def u(n: int | None = None) -> np.ndarray:
        return rng.uniform(-1.0, 1.0, n)

    # fixed draw order (the docstring of this module says why)
    e_tool = u(4) * [spread.tool_w_m, spread.tool_l_m, spread.tool_h_m, spread.tool_mount_angle_deg]
    e_com = u(3) * np.asarray(spread.com_V_m)
    e_mass = float(u()) * spread.mass_rel
    e_inertia = u(3) * spread.inertia_rel
    e_tilt = float(u()) * spread.thrust_axis_tilt_deg
    e_roll = float(u()) * spread.thrust_axis_roll_deg
    kt = 1.0 + u(ROTORS) * spread.motor_kt_rel
    kq = 1.0 + u(ROTORS) * spread.motor_kq_rel
    tau = 1.0 + u(ROTORS) * spread.motor_tau_rel
    batt = 1.0 + float(u()) * spread.batt_r_rel
    e_mu = float(u()) * spread.friction_mu
    e_corner = u(3) * np.asarray(spread.deck_corner_m)
    e_pose = u(3) * [spread.deck_yaw_deg, spread.deck_slope_deg, spread.deck_roll_deg]
    scale = deck_angle_scale(mission.roof.deck_length_m, mission.roof.deck_width_m)
    if scale != 1.0:  # a plane larger than the lab deck (SPREAD_DECK_EXTENT_M)
        e_pose = e_pose * scale
    e_origin = u(2) * np.asarray(spread.shingle_origin_m)
    e_rot = float(u()) * spread.shingle_rotation_deg

    truth = Truth(
        tool_w_m=base.tool_w_m + float(e_tool[0]),
        tool_l_m=base.tool_l_m + float(e_tool[1]),
        tool_h_m=base.tool_h_m + float(e_tool[2]),
        tool_mount_angle_deg=base.tool_mount_angle_deg + float(e_tool[3]),
        com_V_m=_floats(np.asarray(base.com_V_m) + e_com),
        mass_kg=base.mass_kg * (1.0 + e_mass),
        inertia_kg_m2=_floats(np.asarray(base.inertia_kg_m2) * (1.0 + e_inertia)),
        thrust_axis_tilt_deg=base.thrust_axis_tilt_deg + e_tilt,
        thrust_axis_roll_deg=base.thrust_axis_roll_deg + e_roll,
        motor_kt_scale=_floats(kt),
        motor_kq_scale=_floats(kq),
        motor_tau_scale=_floats(tau),
        batt_r_scale=batt,
        friction_mu=base.friction_mu + e_mu,
        roof_corner_G_m=_floats(np.asarray(base.roof_corner_G_m) + e_corner),
        roof_yaw_deg=base.roof_yaw_deg + float(e_pose[0]),
        roof_slope_deg=base.roof_slope_deg + float(e_pose[1]),
        roof_roll_deg=base.roof_roll_deg + float(e_pose[2]),
        shingle_origin_R_m=_floats(np.asarray(base.shingle_origin_R_m) + e_origin),
        shingle_rotation_deg=e_rot,
    )
    if truth.friction_mu < 0.0:
        raise ValueError(
            f"sim.truth.friction_mu: the drawn friction {truth.friction_mu:.4g} is below 0 "
            f"(sim.contact.friction_mu {base.friction_mu} - spread {spread.friction_mu})"
        )
    carried = max(mission.tool.mass_kg, mission.sim.airframe.tip_mass_kg)
    if truth.mass_kg <= carried:
        raise ValueError(
            f"sim.truth.mass_rel: the drawn total mass {truth.mass_kg:.4g} kg is not above the "
            f"tool's {carried} kg (vehicle.mass_kg {base.mass_kg} kg, spread {spread.mass_rel})"
        )
    i = sorted(truth.inertia_kg_m2)
    if i[0] + i[1] < i[2]:
        raise ValueError(
            f"sim.truth.inertia_rel: the drawn inertia {truth.inertia_kg_m2} kg m^2 breaks the "
            "triangle inequality of a rigid body (the two smaller must sum to the largest)"
        )
    return truth


def true_mission(mission: MissionConfig, truth: Truth) -> MissionConfig:
    """Build the mission the physics is made from: ``mission`` with the values of ``truth``.

    The true mount angle is pinned (``tool.mount_angle_deg``) whenever it differs from the
    true slope: a mount that follows the slope was set to the *believed* slope. The shingle's
    true rotation has no field in the mission (the physics has no shingle body): it lives in
    ``truth`` and is used when the nails are scored (:func:`believed_from_true_R`).

    Parameters
    ----------
    mission : MissionConfig
        The believed mission.
    truth : Truth
        Drawn values (:func:`draw_truth`).

    Returns
    -------
    MissionConfig
        The true mission (``mission`` itself when ``truth`` is the belief); built with
        ``model_copy``, so a drawn value just outside a believed field's range (a mount
        angle of -0.3 deg on a flat roof) is kept as drawn.
    """
    if truth == _nominal(mission):
        return mission
    t = truth
    mount = (
        None
        if (mission.tool.follows_slope and t.tool_mount_angle_deg == t.roof_slope_deg)
        else t.tool_mount_angle_deg
    )
    sim = mission.sim
    return mission.model_copy(
        update={
            "vehicle": mission.vehicle.model_copy(update={"mass_kg": t.mass_kg}),
            "tool": mission.tool.model_copy(
                update={
                    "w_m": t.tool_w_m,
                    "l_m": t.tool_l_m,
                    "h_m": t.tool_h_m,
                    "mount_angle_deg": mount,
                }
            ),
            "roof": mission.roof.model_copy(
                update={
                    "corner_G_m": list(t.roof_corner_G_m),
                    "yaw_deg": t.roof_yaw_deg,
                    "slope_deg": t.roof_slope_deg,
                    "roll_deg": t.roof_roll_deg,
                }
            ),
            "shingle": mission.shingle.model_copy(
                update={"origin_R_m": list(t.shingle_origin_R_m)}
            ),
            "sim": sim.model_copy(
                update={
                    "airframe": sim.airframe.model_copy(
                        update={
                            "com_V_m": list(t.com_V_m),
                            "inertia_kg_m2": list(t.inertia_kg_m2),
                            "thrust_axis_tilt_deg": t.thrust_axis_tilt_deg,
                            "thrust_axis_roll_deg": t.thrust_axis_roll_deg,
                        }
                    ),
                    "contact": sim.contact.model_copy(update={"friction_mu": t.friction_mu}),
                }
            ),
        }
    )


def _T_shingle2R(origin_R: tuple[float, ...] | list[float], rotation_deg: float) -> Transform:
    """Shingle frame (origin at its butt-left corner, rotated about z_R) to R."""
    c, s = np.cos(np.radians(rotation_deg)), np.sin(np.radians(rotation_deg))
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return Transform(R, np.array([origin_R[0], origin_R[1], 0.0]))


def believed_from_true_R(
    mission: MissionConfig,
    truth: Truth,
    p_true_R: np.ndarray,
    origin_R: list[float] | None = None,
) -> np.ndarray:
    """Map a point of the true roof frame to the believed one, keeping its place on the shingle.

    ``p_believed_R = T_S2R_believed (T_S2R_true)^-1 p_true_R``: the point's coordinates
    relative to the *real* shingle, written in the believed roof frame relative to the
    believed shingle. A nail scored in the believed frame against the believed nail points
    and shingle lines is so judged against where it went on the real shingle.

    Parameters
    ----------
    mission : MissionConfig
        The believed mission (its ``shingle.origin_R_m``).
    truth : Truth
        The drawn values (the true shingle origin and rotation).
    p_true_R : ndarray, shape (3,)
        A point in the true roof frame R (m).
    origin_R : list of float, optional
        The believed butt-left corner of the point's shingle for a mission of several shingles
        (``targets``): that shingle is displaced by the drawn error of the ``shingle``
        section's origin and turned by the drawn rotation about its own corner (every shingle
        of a sortie laid with the same error: a limitation). None: ``mission.shingle``.

    Returns
    -------
    ndarray, shape (3,)
        The point in the believed R (m); ``p_true_R`` itself when the shingle is as believed.
    """
    p = np.asarray(p_true_R, float)
    if truth.shingle_rotation_deg == 0.0 and tuple(truth.shingle_origin_R_m) == tuple(
        mission.shingle.origin_R_m
    ):
        return p
    if origin_R is None:
        T_true = _T_shingle2R(truth.shingle_origin_R_m, truth.shingle_rotation_deg)
        T_bel = _T_shingle2R(mission.shingle.origin_R_m, 0.0)
        return T_bel @ (T_true.inverse() @ p)
    e = np.asarray(truth.shingle_origin_R_m, float) - np.asarray(mission.shingle.origin_R_m, float)
    T_true = _T_shingle2R(list(np.asarray(origin_R, float) + e), truth.shingle_rotation_deg)
    T_bel = _T_shingle2R(origin_R, 0.0)
    return T_bel @ (T_true.inverse() @ p)
