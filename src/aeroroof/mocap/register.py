"""Deck registration: the four deck-corner markers measured by the mocap -> the mission's roof pose.

The markers file names the corners of the deck as the mission defines R (``roof:`` in
:class:`~aeroroof.config.models.RoofConfig`): ``lower_left`` (R's origin, on the eave),
``lower_right`` (along the eave, +y_R), ``upper_left`` (up the slope, +x_R) and ``upper_right``,
in the mocap world frame W (m), as CSV (``name,x,y,z``) or YAML (``name: [x, y, z]``). They are
put into G with the bridge's own rotation (:data:`~aeroroof.mocap.frames.R_W2G`), so the roof
and the vehicle share one frame.

The fit: the deck's corners in R are known from the mission's size,
``(0,0,0), (0,W,0), (L,0,0), (L,W,0)``; the rigid transform ``T_R2G`` that maps them onto the
measured ones in the least-squares sense (Kabsch/Umeyama without scale) gives the corner
(``corner_G_m``) and ``R_R2G = Rz(yaw) Ry(slope) Rx(roll)``, whose ZYX angles are the
mission's ``yaw_deg``, ``slope_deg`` and ``roll_deg``. Two residuals judge the markers: the
largest distance of a marker from the best plane through all four (a warped deck or a marker
off the surface) and the largest corner residual of the rigid fit (a deck of another size, or
mislabelled corners); either above its limit refuses the registration.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aeroroof.config.errors import ConfigError
from aeroroof.config.yamlsafe import read_yaml_file
from aeroroof.geometry.rotations import euler_zyx_from_matrix
from aeroroof.mocap.frames import R_W2G, MocapAxes

__all__ = [
    "CORNERS",
    "DeckFit",
    "fit_deck",
    "read_markers",
]

CORNERS = ("lower_left", "lower_right", "upper_left", "upper_right")
"""Marker names, in the order of :func:`corners_R`."""
_XYZ = 3


@dataclass(frozen=True)
class DeckFit:
    """The fitted roof pose and how well the markers agree with it.

    Attributes
    ----------
    corner_G_m : ndarray, shape (3,)
        R's origin (the lower-left corner) in G, NED (m).
    yaw_deg, slope_deg, roll_deg : float
        ZYX angles of R_R2G (deg).
    plane_residual_m : float
        Largest distance of a marker from the best plane through the four (m).
    corner_residuals_m : ndarray, shape (4,)
        Distance of each measured corner from the fitted one (m), in :data:`CORNERS` order.
    """

    corner_G_m: np.ndarray
    yaw_deg: float
    slope_deg: float
    roll_deg: float
    plane_residual_m: float
    corner_residuals_m: np.ndarray


def corners_R(length_m: float, width_m: float) -> np.ndarray:
    """Return the deck corners in R (m), shape (4, 3), in :data:`CORNERS` order."""
    L, W = length_m, width_m
    return np.array([[0.0, 0.0, 0.0], [0.0, W, 0.0], [L, 0.0, 0.0], [L, W, 0.0]])


def read_markers(path: Path, axes: MocapAxes) -> np.ndarray:
    """Read the four corner markers (W, m) and return them in G, shape (4, 3), CORNERS order.

    Raises
    ------
    ConfigError
        Unreadable file, a missing or unknown corner, a value that is not a finite number.
    """
    where = f"--markers {path}"
    raw: dict[str, list[object]] = {}
    if path.suffix.lower() in (".yaml", ".yml"):
        data = read_yaml_file(path, "markers file")[1]
        if not isinstance(data, dict):
            raise ConfigError(f"{where}: expected a mapping name: [x, y, z]")
        raw = {str(k): v if isinstance(v, list) else [v] for k, v in data.items()}
    else:
        try:
            with path.open(newline="") as f:
                for row in csv.DictReader(f):
                    raw[str(row.get("name"))] = [row.get(c) for c in ("x", "y", "z")]
        except OSError as err:
            raise ConfigError(f"{where}: cannot read: {err.strerror}") from None
        except (csv.Error, UnicodeDecodeError) as err:
            raise ConfigError(f"{where}: not a CSV with columns name,x,y,z ({err})") from None
    unknown = sorted(set(raw) - set(CORNERS))
    missing = [c for c in CORNERS if c not in raw]
    if unknown or missing:
        raise ConfigError(
            f"{where}: got corners {sorted(raw)[:8]}: expected exactly {list(CORNERS)}"
            + (f" (missing {missing})" if missing else "")
        )
    p_W = np.zeros((len(CORNERS), _XYZ))
    for i, name in enumerate(CORNERS):
        values = raw[name]
        try:
            xyz = [float(str(v)) for v in values]
        except ValueError:
            xyz = []
        if len(xyz) != _XYZ or not all(math.isfinite(v) for v in xyz):
            raise ConfigError(f"{where}: {name}: got {values!r:.200}: expected 3 finite numbers")
        p_W[i] = xyz
    return p_W @ R_W2G[axes].T


def fit_deck(p_G: np.ndarray, length_m: float, width_m: float) -> DeckFit:
    """Fit the roof pose to four measured corners (G, m), shape (4, 3), CORNERS order."""
    model = corners_R(length_m, width_m)
    mc, pc = model.mean(axis=0), p_G.mean(axis=0)
    H = (model - mc).T @ (p_G - pc)
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(Vt.T @ U.T))
    R = Vt.T @ np.diag([1.0, 1.0, d]) @ U.T
    t = pc - R @ mc
    fitted = model @ R.T + t
    # Best plane through the markers: its normal is the least singular direction.
    normal = np.linalg.svd(p_G - pc)[2][-1]
    plane = float(np.max(np.abs((p_G - pc) @ normal)))
    yaw, slope, roll = euler_zyx_from_matrix(R)
    return DeckFit(
        corner_G_m=t,
        yaw_deg=math.degrees(yaw),
        slope_deg=math.degrees(slope),
        roll_deg=math.degrees(roll),
        plane_residual_m=plane,
        corner_residuals_m=np.linalg.norm(fitted - p_G, axis=1),
    )


def check_fit(fit: DeckFit, max_plane_m: float, max_corner_m: float, where: str) -> None:
    """Refuse a fit whose residuals exceed their limits, or whose slope is out of range.

    Raises
    ------
    ConfigError
        Naming the residual, its value and the limit.
    """
    if fit.plane_residual_m > max_plane_m:
        raise ConfigError(
            f"{where}: the markers are not planar: a marker is {fit.plane_residual_m * 1e3:.1f} mm "
            f"off the best plane, limit {max_plane_m * 1e3:g} mm (--max-plane-mm)"
        )
    worst = int(np.argmax(fit.corner_residuals_m))
    if fit.corner_residuals_m[worst] > max_corner_m:
        raise ConfigError(
            f"{where}: the markers do not match the mission's deck size: {CORNERS[worst]} is "
            f"{fit.corner_residuals_m[worst] * 1e3:.1f} mm from the fitted corner, limit "
            f"{max_corner_m * 1e3:g} mm (--max-corner-mm); check roof.deck_length_m/width_m "
            "and the corner names"
        )
    if not 0.0 <= fit.slope_deg < 90.0:
        raise ConfigError(
            f"{where}: the markers give a slope of {fit.slope_deg:.1f} deg: expected 0..90 deg "
            "(upper_* corners up the slope from lower_*; check the names and --frame)"
        )
