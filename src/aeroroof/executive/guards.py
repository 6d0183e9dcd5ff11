"""What the executive believes about the deck, and the geometry that keeps the rotors off it.

Propeller-disc clearance, the no-go volume below and behind the deck (the geofence), and the
prediction both are checked on.

Everything here comes from the mission file (the operator's belief) and the autopilot's
estimate, never from the simulator's truth: the roof pose ``T_R2G`` and deck outline, the
rotor hubs on a ring of ``vehicle.arm_radius_m`` (ArduPilot's octo-X layout, first rotor at
22.5 deg) and ``vehicle.prop_radius_m``. The disc clearance is the distance of the point of
a rotor disc reaching furthest towards the roof (+z_R) from the deck's top face (z_R = 0),
or, off the outline, from its nearest edge; negative when the disc cuts the deck. This is the
same definition as the simulator's (:mod:`aeroroof.sim.clearance`), computed independently,
from the belief.

Frames: G = NED ground, V = FRD vehicle, R = roof (x_R up the slope, y_R along the eave,
z_R into the roof).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from aeroroof.config.reach import FIRST_ROTOR_DEG
from aeroroof.executive.disc_deck import disc_deck_clearance, warm_up_disc_deck
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.plan import MissionPlan

__all__ = ["BelievedDeck", "hubs_G", "predict_pose"]


@dataclass(frozen=True)
class BelievedDeck:
    """The deck and the rotor discs as the mission file describes them.

    Attributes
    ----------
    R_G2R : ndarray, shape (3, 3)
        Rotation G to R.
    t_R2G : ndarray, shape (3,)
        Roof origin (lower-left deck corner) in G (m).
    length_m, width_m : float
        Deck extent along x_R (up the slope) and y_R (along the eave) (m).
    hubs_V : ndarray, shape (n, 3)
        Rotor hubs in V (m).
    prop_radius_m : float
        Propeller radius (m).
    """

    R_G2R: np.ndarray
    t_R2G: np.ndarray
    length_m: float
    width_m: float
    hubs_V: np.ndarray
    prop_radius_m: float

    @classmethod
    def from_plan(cls, plan: MissionPlan, plane: int | None = None) -> BelievedDeck:
        """Build the believed deck and rotors of ``plan``'s mission.

        ``plane``: the index of a multi-plane plan's plane (:attr:`MissionPlan.planes`) to
        build the deck of; None: the mission's ``roof`` (the first nail's plane).
        """
        m = plan.mission
        if plane is not None and plan.multi:
            pl = plan.planes[plane]
            n = m.vehicle.rotor_count
            ang = np.radians(FIRST_ROTOR_DEG + 360.0 / n * np.arange(n))
            arm = m.vehicle.arm_radius_m
            hubs = np.stack([arm * np.cos(ang), arm * np.sin(ang), np.zeros(n)], axis=1)
            return cls(
                np.asarray(pl.T_R2G.R, float).T.copy(),
                np.asarray(pl.T_R2G.t, float).copy(),
                float(pl.length_m),
                float(pl.width_m),
                hubs,
                float(m.vehicle.prop_radius_m),
            )
        n = m.vehicle.rotor_count
        ang = np.radians(FIRST_ROTOR_DEG + 360.0 / n * np.arange(n))
        arm = m.vehicle.arm_radius_m
        hubs = np.stack([arm * np.cos(ang), arm * np.sin(ang), np.zeros(n)], axis=1)
        warm_up_disc_deck()
        return cls(
            np.asarray(plan.T_R2G.R, float).T.copy(),
            np.asarray(plan.T_R2G.t, float).copy(),
            float(m.roof.deck_length_m),
            float(m.roof.deck_width_m),
            hubs,
            float(m.vehicle.prop_radius_m),
        )

    @cached_property
    def span_m(self) -> float:
        """Largest distance of a rotor-disc point from the vehicle origin (m)."""
        return float(np.max(np.linalg.norm(self.hubs_V, axis=1))) + self.prop_radius_m

    def to_R(self, p_G: np.ndarray) -> np.ndarray:
        """Points in G (m), shape (..., 3), to R (m), same shape."""
        return (np.asarray(p_G, float) - self.t_R2G) @ self.R_G2R.T

    def disc_clearance(self, p_G: np.ndarray, R_V2G: np.ndarray) -> float:
        """Smallest rotor-disc clearance to the deck (m) for the vehicle at ``p_G``, ``R_V2G``.

        Parameters
        ----------
        p_G : ndarray, shape (3,)
            Vehicle origin in G (m).
        R_V2G : ndarray, shape (3, 3)
            Attitude, V to G.

        Returns
        -------
        float
            The exact clearance (m, :func:`~aeroroof.executive.disc_deck.disc_deck_clearance`)
            when positive; negative when a disc reaches behind the deck's plane over the
            outline; about 0 when an edge of the deck cuts a disc.
        """
        n_R = self.R_G2R @ np.asarray(R_V2G, float)[:, 2]  # disc normal in R
        c_R = self.to_R(hubs_G(p_G, R_V2G, self.hubs_V))
        return disc_deck_clearance(c_R, n_R, self.prop_radius_m, self.length_m, self.width_m)

    def in_no_go(self, p_G: np.ndarray, depth_m: float, margin_m: float) -> bool:
        """Whether any of the points ``p_G`` (m, shape (k, 3) or (3,)) is in the no-go volume.

        The volume lies behind the deck's plane (z_R > ``depth_m``) over the outline widened
        by ``margin_m`` on every side: below and behind the deck, the space under the eave
        (x_R < 0) included.
        """
        q = np.atleast_2d(self.to_R(p_G))
        inside = (
            (q[:, 2] > depth_m)
            & (q[:, 0] > -margin_m)
            & (q[:, 0] < self.length_m + margin_m)
            & (q[:, 1] > -margin_m)
            & (q[:, 1] < self.width_m + margin_m)
        )
        return bool(inside.any())  # the method: np.any's dispatch is most of the cost here


def hubs_G(p_G: np.ndarray, R_V2G: np.ndarray, hubs_V: np.ndarray) -> np.ndarray:
    """Rotor hubs in G (m), shape (n, 3), for the vehicle at ``p_G`` (m, G) with ``R_V2G``."""
    return np.asarray(p_G, float) + np.asarray(hubs_V, float) @ np.asarray(R_V2G, float).T


def predict_pose(
    p_G: np.ndarray, v_G: np.ndarray, euler: np.ndarray, horizon_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Vehicle origin ``horizon_s`` ahead at constant velocity, and the attitude now.

    Parameters
    ----------
    p_G, v_G : ndarray, shape (3,)
        Estimated position (m) and velocity (m/s) in G.
    euler : ndarray, shape (3,)
        Estimated ZYX (yaw, pitch, roll) (rad).
    horizon_s : float
        Look-ahead (s), >= 0.

    Returns
    -------
    p_G : ndarray, shape (3,)
        Predicted origin in G (m).
    R_V2G : ndarray, shape (3, 3)
        Attitude V to G (held constant over the horizon).
    """
    yaw, pitch, roll = (float(a) for a in euler)
    p = np.asarray(p_G, float) + horizon_s * np.asarray(v_G, float)
    return p, matrix_from_euler_zyx(yaw, pitch, roll)
