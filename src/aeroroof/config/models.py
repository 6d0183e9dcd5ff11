"""Mission file schema: frozen, validated models.

A mission file (YAML) has the sections ``vehicle``, ``tool``, ``roof``, ``shingle`` and
``guidance``. Field names carry their unit (``mass_kg``, ``slope_deg``, ``v_f_m_s``); lengths
are metres and times seconds, angles are degrees in the file only and are read through the
radian properties (``RoofConfig.alpha``, ``ToolConfig.delta``). Unknown fields are errors.
"""

from __future__ import annotations

import math
from enum import Enum

import numpy as np
from pydantic import Field, SerializerFunctionWrapHandler, model_serializer, model_validator

from aeroroof.config.base import Frozen, Vec2, Vec3
from aeroroof.config.sim import SimConfig
from aeroroof.config.targets import MissionTargets, PlaneFrame
from aeroroof.geometry import roof as roof_geometry
from aeroroof.geometry.transforms import Transform

__all__ = [
    "check_sortie_localisation",
    "Frozen",
    "GuidanceConfig",
    "MissionConfig",
    "NailPattern",
    "RoofConfig",
    "ShingleConfig",
    "ToolConfig",
    "VehicleConfig",
]


class VehicleConfig(Frozen):
    """The multirotor as the planner sees it (the paper's DJI S1000 with nailgun)."""

    mass_kg: float = Field(9.2, gt=0.0, le=100.0, description="total take-off mass m (kg)")
    hover_roll_deg: float = Field(
        0.0, ge=-30.0, le=30.0, description="roll phi_V assumed at the nailing point (deg)"
    )
    hover_pitch_deg: float = Field(
        -2.0, ge=-30.0, le=30.0, description="pitch theta_V assumed at the nailing point (deg)"
    )
    arm_radius_m: float = Field(
        0.5225, gt=0.0, le=3.0, description="rotor-axis distance from the centre (m)"
    )
    prop_radius_m: float = Field(0.19, gt=0.0, le=1.0, description="propeller radius (m)")
    rotor_count: int = Field(8, ge=8, le=8, description="rotors (octo-X only)")
    landed_height_m: float = Field(
        0.70,
        gt=0.0,
        le=3.0,
        description="height of the vehicle origin (rotor-plane centre) above ground when landed",
    )

    @property
    def hover_roll(self) -> float:
        """Planning roll phi_V (rad)."""
        return math.radians(self.hover_roll_deg)

    @property
    def hover_pitch(self) -> float:
        """Planning pitch theta_V (rad)."""
        return math.radians(self.hover_pitch_deg)


class ToolConfig(Frozen):
    """The nailgun on its mount (paper Fig. 'Tooltip position in vehicle frame')."""

    w_m: float = Field(0.10, ge=-1.0, le=1.0, description="offset normal to the tool axis (m)")
    l_m: float = Field(0.45, gt=0.0, le=2.0, description="offset along the tool axis (m)")
    h_m: float = Field(
        0.15, ge=-1.0, le=2.0, description="mount pivot below the rotor plane, along z_V (m)"
    )
    mount_angle_deg: float | None = Field(
        None,
        ge=0.0,
        lt=90.0,
        description="mount angle delta about y_V (deg); null means delta = alpha",
    )
    spring_k_N_m: float = Field(3500.0, gt=0.0, description="tooltip spring constant k (N/m)")
    travel_m: float = Field(0.007, gt=0.0, le=0.1, description="tooltip compression travel c (m)")
    switch_fraction: float = Field(
        0.9, gt=0.0, le=1.0, description="fraction of travel at which the limit switch closes"
    )
    fire_hold_s: float = Field(
        0.5, gt=0.0, le=5.0, description="press held with the trigger closed before a fire (s)"
    )
    mass_kg: float = Field(3.0, gt=0.0, le=50.0, description="nailgun mass, part of the total (kg)")

    def delta(self, alpha: float) -> float:
        """Mount angle delta (rad) for a roof of slope ``alpha`` (rad)."""
        return alpha if self.mount_angle_deg is None else math.radians(self.mount_angle_deg)

    @property
    def follows_slope(self) -> bool:
        """True when delta = alpha (no fixed mount angle)."""
        return self.mount_angle_deg is None


class RoofConfig(Frozen):
    """Pose of the roof frame R in the ground frame G, and the deck size.

    R's origin is the lower-left corner of the deck seen from the vehicle side; x_R points up
    the slope, y_R along the eave, z_R into the roof; ``R_R2G = Rz(yaw) Ry(slope) Rx(roll)``.
    """

    corner_G_m: Vec3 = Field(
        [2.0, -0.6096, -0.8], description="deck lower-left corner in G, NED (m)"
    )
    yaw_deg: float = Field(0.0, ge=-180.0, le=180.0, description="roof yaw psi_R (deg)")
    slope_deg: float = Field(30.0, ge=0.0, lt=90.0, description="roof slope alpha (deg)")
    roll_deg: float = Field(0.0, ge=-45.0, le=45.0, description="roof roll phi_R (deg)")
    deck_length_m: float = Field(
        0.6096, gt=0.0, le=20.0, description="deck extent up the slope, along x_R (m)"
    )
    deck_width_m: float = Field(
        1.2192, gt=0.0, le=50.0, description="deck extent along the eave, along y_R (m)"
    )
    deck_thickness_m: float = Field(0.019, gt=0.0, le=0.2, description="deck thickness (m)")

    @property
    def alpha(self) -> float:
        """Slope alpha = theta_R (rad)."""
        return math.radians(self.slope_deg)

    @property
    def psi(self) -> float:
        """Roof yaw psi_R (rad)."""
        return math.radians(self.yaw_deg)

    @property
    def phi(self) -> float:
        """Roof roll phi_R (rad)."""
        return math.radians(self.roll_deg)

    def T_R2G(self) -> Transform:
        """Transform from the roof frame R to G (:func:`aeroroof.geometry.roof.T_R2G_from_roof`).

        Returns
        -------
        Transform
            ``T_R2G`` with ``R = Rz(psi) Ry(alpha) Rx(phi)`` and ``t = corner_G_m`` (m).
        """
        return roof_geometry.T_R2G_from_roof(self.corner_G_m, self.psi, self.alpha, self.phi)


class NailPattern(str, Enum):
    """How nail points are chosen on the shingle."""

    FOUR_NAIL = "four_nail"
    SIX_NAIL = "six_nail"
    EXPLICIT = "explicit"


class ShingleConfig(Frozen):
    """A three-tab strip shingle on the deck and its nail points (all in R, metres).

    The butt (lower edge) of the shingle is at ``x_R = origin_R_m[0]``, its left end at
    ``y_R = origin_R_m[1]``. The shingle line is the top of the cutouts (butt + exposure); the
    tar line is the lower edge of the sealing strip, ``band_m`` above the shingle line.
    """

    length_m: float = Field(0.9144, gt=0.0, le=3.0, description="length along the eave (m)")
    height_m: float = Field(0.3048, gt=0.0, le=1.0, description="height up the slope (m)")
    exposure_m: float = Field(0.127, gt=0.0, le=0.5, description="exposure = cutout depth (m)")
    tabs: int = Field(3, ge=1, le=6, description="number of tabs")
    cutout_width_m: float = Field(0.0127, ge=0.0, le=0.05, description="cutout width (m)")
    origin_R_m: Vec2 = Field(
        [0.10, 0.1524], description="butt-left corner of the shingle on the deck, (x_R, y_R) (m)"
    )
    nail_pattern: NailPattern = Field(NailPattern.FOUR_NAIL, description="nail layout")
    end_offset_m: float = Field(
        0.0254, gt=0.0, le=0.2, description="end nails' distance from each end (m)"
    )
    nail_above_cutouts_m: float = Field(
        0.0159, ge=0.0, le=0.2, description="nail line above the top of the cutouts (m)"
    )
    six_nail_cutout_offset_m: float = Field(
        0.0254, gt=0.0, le=0.15, description="six-nail: nails this far either side of a cutout"
    )
    band_m: float = Field(
        0.03, gt=0.0, le=0.2, description="shingle line to tar line (sealing strip) height (m)"
    )
    nail_points_R_m: list[Vec2] | None = Field(
        None, description="explicit nail points (x_R, y_R) (m), for nail_pattern: explicit"
    )

    @model_validator(mode="after")
    def _check_pattern(self) -> ShingleConfig:
        if self.nail_pattern is NailPattern.EXPLICIT and not self.nail_points_R_m:
            raise ValueError("nail_pattern 'explicit' needs a non-empty nail_points_R_m list")
        if self.nail_pattern is not NailPattern.EXPLICIT and self.nail_points_R_m:
            raise ValueError(
                f"nail_points_R_m is only used with nail_pattern 'explicit', "
                f"got nail_pattern '{self.nail_pattern.value}'"
            )
        if self.exposure_m >= self.height_m:
            raise ValueError(
                f"exposure_m must be less than height_m ({self.height_m}), got {self.exposure_m}"
            )
        if 2 * self.end_offset_m >= self.length_m:
            raise ValueError(
                f"end_offset_m must be less than half of length_m ({self.length_m / 2}), "
                f"got {self.end_offset_m}"
            )
        return self

    @property
    def shingle_line_x_m(self) -> float:
        """x_R of the shingle line (top of the cutouts) (m)."""
        return self.origin_R_m[0] + self.exposure_m

    @property
    def tar_line_x_m(self) -> float:
        """x_R of the tar line (lower edge of the sealing strip) (m)."""
        return self.shingle_line_x_m + self.band_m

    def cutout_y_m(self) -> list[float]:
        """y_R of the cutout centres (:func:`aeroroof.geometry.roof.cutout_y_R`).

        Returns
        -------
        list of float
            The ``tabs - 1`` cutout centres (m).
        """
        return roof_geometry.cutout_y_R(self.origin_R_m[1], self.length_m, self.tabs)

    def nail_points_R(self) -> np.ndarray:
        """Nail points ``r_n,i^R`` on the roof surface (z_R = 0) by ``nail_pattern``.

        Four-nail: one nail ``end_offset_m`` from each end and one in line with each cutout,
        all on the nail line ``nail_above_cutouts_m`` above the top of the cutouts. Six-nail:
        the end nails plus one nail ``six_nail_cutout_offset_m`` either side of each cutout.
        Explicit: ``nail_points_R_m``. See :func:`aeroroof.geometry.roof.nail_points_R`.

        Returns
        -------
        ndarray, shape (N, 3)
            Nail points in R (m), ordered along +y_R from the left end (explicit: as given).
        """
        if self.nail_pattern is NailPattern.EXPLICIT:
            return roof_geometry.surface_points_R(self.nail_points_R_m or [])
        offsets = (
            roof_geometry.FOUR_NAIL_OFFSETS_M
            if self.nail_pattern is NailPattern.FOUR_NAIL
            else roof_geometry.six_nail_offsets_m(self.six_nail_cutout_offset_m)
        )
        return roof_geometry.nail_points_R(
            self.origin_R_m,
            self.length_m,
            self.exposure_m,
            self.tabs,
            self.end_offset_m,
            self.nail_above_cutouts_m,
            offsets,
        )


class GuidanceConfig(Frozen):
    """Guidance parameters (paper section 'Guidance'; defaults are the paper's)."""

    v_f_m_s: float = Field(0.15, gt=0.0, le=2.0, description="nailing approach velocity v_f (m/s)")
    a_max_m_s2: float = Field(
        0.10, gt=0.0, le=5.0, description="approach acceleration limit a_max (m/s^2)"
    )
    d_s_m: float = Field(1.0, gt=0.0, le=5.0, description="safety distance d_s above a nail (m)")
    d_b_m: float = Field(0.24, ge=0.0, le=2.0, description="beyond distance d_b into the roof (m)")
    transfer_v_max_m_s: float = Field(
        0.5, gt=0.0, le=10.0, description="peak speed of quintic transfers (m/s)"
    )
    transfer_a_max_m_s2: float = Field(
        0.3, gt=0.0, le=10.0, description="peak acceleration of quintic transfers (m/s^2)"
    )
    land_v_max_m_s: float = Field(
        0.3, gt=0.0, le=5.0, description="peak speed of take-off and landing (m/s)"
    )
    min_segment_s: float = Field(1.0, gt=0.0, le=60.0, description="shortest quintic (s)")
    hold_s: float = Field(
        2.0, ge=0.0, le=60.0, description="hover at each safety point before an approach (s)"
    )
    waypoint_hold_s: float = Field(2.0, ge=0.0, le=60.0, description="hover at the hold waypoint")
    takeoff_G_m: Vec3 = Field([0.0, 0.0, 0.0], description="take-off point on the ground, NED (m)")
    hold_waypoint_G_m: Vec3 = Field(
        [0.0, 0.0, -2.5], description="hold waypoint of the vehicle after take-off, NED (m)"
    )
    window_lead_m: float = Field(
        0.05,
        gt=0.0,
        le=1.0,
        description="a nail window opens when the planned tip is this far from the surface (m)",
    )

    @model_validator(mode="after")
    def _check_approach(self) -> GuidanceConfig:
        s1 = 0.75 * self.v_f_m_s**2 / self.a_max_m_s2  # s_1(t_1) = v_f t_1 / 2
        if s1 > self.d_s_m:
            raise ValueError(
                f"d_s_m must be at least the acceleration distance s1(t1) = 3 v_f^2 / (4 a_max)"
                f" = {s1:.4g} m so that v_f is reached before the nail; got {self.d_s_m}"
            )
        return self


class MissionConfig(Frozen):
    """A whole nailing mission."""

    name: str = Field("paper-default", min_length=1, description="mission name")
    vehicle: VehicleConfig = VehicleConfig()
    tool: ToolConfig = ToolConfig()
    roof: RoofConfig = RoofConfig()
    shingle: ShingleConfig = ShingleConfig()
    guidance: GuidanceConfig = GuidanceConfig()
    sim: SimConfig = SimConfig()
    targets: MissionTargets | None = Field(
        None,
        description="multi-shingle, multi-plane missions (a sortie file): the planes and the "
        "shingles in flight order (aeroroof.config.targets); null: the one shingle of `shingle` "
        "on the deck of `roof`",
    )

    @model_serializer(mode="wrap")
    def _drop_no_targets(self, handler: SerializerFunctionWrapHandler) -> dict:
        # a one-shingle mission dumps as it did before targets existed (config hashes, files)
        data = handler(self)
        if isinstance(data, dict) and data.get("targets", 0) is None:
            del data["targets"]
        return data

    @model_validator(mode="after")
    def _check_layout(self) -> MissionConfig:
        if self.targets is not None:
            check_sortie_localisation(self.sim.localisation.mode.value)
            return self._check_targets(self.targets)
        s, r = self.shingle, self.roof
        x0, y0 = s.origin_R_m
        if (
            x0 < 0
            or y0 < 0
            or x0 + s.height_m > r.deck_length_m
            or y0 + s.length_m > r.deck_width_m
        ):
            raise ValueError(
                f"shingle.origin_R_m: got {s.origin_R_m}; with size {s.height_m} x "
                f"{s.length_m} m the shingle must lie on the deck "
                f"[0, {r.deck_length_m}] x [0, {r.deck_width_m}] m"
            )
        for i, p in enumerate(s.nail_points_R(), start=1):
            if not (x0 <= p[0] <= x0 + s.height_m and y0 <= p[1] <= y0 + s.length_m):
                raise ValueError(
                    f"shingle nail points: nail {i} at (x_R, y_R) = ({p[0]:.4g}, {p[1]:.4g}) m "
                    f"is off the shingle [{x0:.4g}, {x0 + s.height_m:.4g}] x "
                    f"[{y0:.4g}, {y0 + s.length_m:.4g}] m"
                )
        if self.vehicle.mass_kg <= self.tool.mass_kg:
            raise ValueError(
                f"vehicle.mass_kg: got {self.vehicle.mass_kg} (total mass): must exceed "
                f"tool.mass_kg ({self.tool.mass_kg})"
            )
        return self

    def _check_targets(self, tg: MissionTargets) -> MissionConfig:
        r = self.roof
        problem = tg.roof_problem(
            (list(r.corner_G_m), r.yaw_deg, r.slope_deg, r.roll_deg),
            (r.deck_length_m, r.deck_width_m),
            self.tool.follows_slope,
        )
        if problem is not None:
            raise ValueError(problem)
        if self.vehicle.mass_kg <= self.tool.mass_kg:
            raise ValueError(
                f"vehicle.mass_kg: got {self.vehicle.mass_kg} (total mass): must exceed "
                f"tool.mass_kg ({self.tool.mass_kg})"
            )
        return self

    @property
    def delta(self) -> float:
        """Mount angle delta (rad) for this roof."""
        return self.tool.delta(self.roof.alpha)

    def nail_points_R(self) -> np.ndarray:
        """Every nail point of the mission in flight order, each in the R of its plane.

        Returns
        -------
        ndarray, shape (N, 3)
            ``shingle.nail_points_R()`` for a one-shingle mission, else the targets' (m).
        """
        if self.targets is None:
            return self.shingle.nail_points_R()
        return self.targets.nail_points_R()

    def plane_frames(self) -> list[PlaneFrame]:
        """Return the deck planes: ``[roof]`` for a one-shingle mission, else every target plane.

        Returns
        -------
        list of PlaneFrame
            In the order of ``targets.planes`` (index 0 is ``roof`` for a one-shingle mission).
        """
        if self.targets is None:
            r = self.roof
            return [PlaneFrame("roof", r.T_R2G(), r.deck_length_m, r.deck_width_m, r.psi)]
        return [
            PlaneFrame(p.id, p.T_R2G(), p.length_m, p.width_m, p.psi) for p in self.targets.planes
        ]

    def nail_planes(self) -> list[int]:
        """Index into :meth:`plane_frames` of each nail's plane, in flight order (length N)."""
        if self.targets is None:
            return [0] * len(self.shingle.nail_points_R())
        return self.targets.nail_planes()

    def nail_lines_x_m(self) -> list[tuple[float, float]]:
        """Return the shingle line and tar line (x_R, m) that judge each nail, in flight order.

        Returns
        -------
        list of (float, float)
            One ``(shingle_line_x_m, tar_line_x_m)`` per nail: the ``shingle`` section's for
            a one-shingle mission; for targets, measured from each target's own butt with the
            ``shingle`` template's exposure and band; a starter strip (no tabs, no
            cutouts) has no shingle line, and its band is ``band_m`` centred on its planned
            nail line.
        """
        s = self.shingle
        if self.targets is None:
            return [(s.shingle_line_x_m, s.tar_line_x_m)] * len(s.nail_points_R())
        return self.targets.nail_lines_x_m(s.exposure_m, s.band_m)


def check_sortie_localisation(mode: str, what: str = "sim.localisation.mode") -> None:
    """Refuse a camera localisation for a sortie (a mission with ``targets``).

    The in-flight camera (:mod:`aeroroof.vision.in_flight`) renders one shingle on one deck;
    a sortie's planes and shingles are not in its scene, so its fixes would be of a shingle
    that is not there.

    Raises
    ------
    ValueError
        ``mode`` is not ``mocap``.
    """
    if mode != "mocap":
        raise ValueError(
            f"{what}: got {mode!r} for a sortie file: sorties fly with mocap only (the "
            "camera's scene models one shingle on one deck)"
        )
