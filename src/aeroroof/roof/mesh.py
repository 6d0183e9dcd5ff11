"""A roof from a mesh (``.obj``, ``.stl``, ``.glb``) through trimesh: planar faces found and typed.

The mesh is in metres with z up, x east and y north (the usual CAD and glTF-as-exported-z-up
convention); G is NED with its origin at the mesh origin (``N = y, E = x, D = -z``), the ground
at z = 0. Steps:

1. keep the faces that look up (slope below ``max_face_slope_deg``; walls and soffits go);
2. group adjacent faces whose normals differ by less than ``angle_tol_deg`` (a connected
   component is one candidate plane), fit its plane (area-weighted normal) and refuse it when a
   vertex is farther than ``plane_tol_m`` from the fit (a non-planar face) or when its area is
   below ``min_plane_area_m2`` (a curved or broken region split into slivers);
3. each plane gets the frame of a mission's roof: yaw from the up-slope direction, slope from
   the normal, R's origin at the lower-left of its outline (the union of its triangles in R);
4. edges are typed: along y_R at the bottom: eave; along y_R at the top: ridge; sloped and
   shared with another plane: hip when that plane falls away below this one (convex), valley
   when it rises above it; sloped and not shared: rake.

Take-off sites are not in a mesh: one site ``site_offset_m`` south of the roof's footprint, on
the ground. The roof then goes through the checks of :func:`aeroroof.roof.loader.check_roof`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from aeroroof.config.errors import ConfigError
from aeroroof.geometry.roof import R_R2G_from_roof

__all__ = ["roof_from_mesh"]

_PROBE_M = 0.05
"""Step into the neighbouring plane across a shared edge to tell a hip from a valley (m)."""


def _load(path: Path) -> Any:
    import trimesh

    if not path.is_file():
        raise ConfigError(f"{path}: mesh file not found")
    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as err:  # trimesh raises many types for a bad file
        raise ConfigError(f"{path}: cannot read the mesh: {err}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ConfigError(f"{path}: no triangles in the mesh: expected a roof surface")
    return mesh


def _components(n_faces: int, adjacency: np.ndarray, keep: np.ndarray) -> list[np.ndarray]:
    """Find the connected components of the faces ``keep`` over ``adjacency`` pairs (union-find)."""
    parent = np.arange(n_faces)

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = int(parent[a])
        return a

    for a, b in adjacency:
        ra, rb = find(int(a)), find(int(b))
        if ra != rb:
            parent[ra] = rb
    roots: dict[int, list[int]] = {}
    for f in np.flatnonzero(keep):
        roots.setdefault(find(int(f)), []).append(int(f))
    return [np.array(v) for v in roots.values()]


def roof_from_mesh(
    path: Path,
    angle_tol_deg: float = 1.0,
    plane_tol_m: float = 0.01,
    min_plane_area_m2: float = 0.5,
    max_face_slope_deg: float = 85.0,
    site_offset_m: float = 5.0,
) -> Any:
    """Read a mesh and build a checked roof (module docstring).

    Parameters
    ----------
    path : Path
        ``.obj``, ``.stl`` or ``.glb`` file (m, z up).
    angle_tol_deg : float
        Adjacent faces within this normal angle are one plane (deg).
    plane_tol_m : float
        Largest vertex distance from a plane's fit (m).
    min_plane_area_m2 : float
        Smallest plane (m^2).
    max_face_slope_deg : float
        Steeper faces are walls, not roof (deg).
    site_offset_m : float
        The take-off site this far south of the footprint (m).

    Returns
    -------
    RoofFile
        The roof, checked.
    """
    from shapely import Polygon, union_all

    from aeroroof.roof.checks import check_roof
    from aeroroof.roof.schema import RoofFile

    mesh = _load(path)
    enu = np.asarray(mesh.vertices, float)
    v_G = np.column_stack([enu[:, 1], enu[:, 0], -enu[:, 2]])
    faces = np.asarray(mesh.faces)
    tri = v_G[faces]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area2 = np.linalg.norm(cross, axis=1)
    ok = area2 > 1e-12
    # trimesh's outward face normals (ENU), in NED.
    n_enu = np.asarray(mesh.face_normals, float)
    normal = np.column_stack([n_enu[:, 1], n_enu[:, 0], -n_enu[:, 2]])
    up = ok & (-normal[:, 2] > math.cos(math.radians(max_face_slope_deg)))
    adj = np.asarray(mesh.face_adjacency)
    if len(adj):
        cosang = np.einsum("ij,ij->i", normal[adj[:, 0]], normal[adj[:, 1]])
        adj = adj[(cosang >= math.cos(math.radians(angle_tol_deg))) & up[adj[:, 0]] & up[adj[:, 1]]]
    comps = _components(len(faces), adj, up)
    if not comps:
        raise ConfigError(f"{path}: no face looks up (slope below {max_face_slope_deg:g} deg)")
    planes: list[dict[str, Any]] = []
    frames = []
    for c in comps:
        area = 0.5 * float(area2[c].sum())
        n = (normal[c] * area2[c, None]).sum(axis=0)
        n /= np.linalg.norm(n)
        centroid = tri[c].reshape(-1, 3).mean(axis=0)
        dist = np.abs((tri[c].reshape(-1, 3) - centroid) @ n)
        where = f"{path}: face group of {len(c)} triangles near G {centroid.round(2).tolist()}"
        if dist.max() > plane_tol_m:
            raise ConfigError(
                f"{where}: non-planar: a vertex is {dist.max():.3f} m from its best plane: "
                f"expected at most {plane_tol_m:g} m (split curved faces into planes)"
            )
        if area < min_plane_area_m2:
            raise ConfigError(
                f"{where}: {area:.3f} m^2: expected planes of at least {min_plane_area_m2:g} "
                "m^2 (a curved or broken region?)"
            )
        slope = math.acos(min(1.0, -n[2]))
        h = -n[:2]
        yaw = math.atan2(h[1], h[0]) if np.linalg.norm(h) > 1e-9 else 0.0
        R = R_R2G_from_roof(yaw, slope, 0.0)
        xy = ((tri[c].reshape(-1, 3) - centroid) @ R)[:, :2].reshape(-1, 3, 2)
        outline = union_all([Polygon(t) for t in xy]).simplify(1e-4)
        if outline.geom_type != "Polygon":
            raise ConfigError(f"{where}: its triangles do not form one polygon")
        ring = np.asarray(outline.exterior.coords)[:-1]
        lo = ring.min(axis=0)
        corner = centroid + R @ np.array([lo[0], lo[1], 0.0])
        planes.append(
            {
                "id": f"plane-{len(planes) + 1}",
                "pitch_deg": math.degrees(slope),
                "corner_G_m": corner.tolist(),
                "yaw_deg": math.degrees(yaw),
                "outline_R_m": (ring - lo).tolist(),
            }
        )
        frames.append((R, corner, centroid))
    for k, pl in enumerate(planes):
        pl["edges"] = _edge_types(k, planes, frames, plane_tol_m)
    fp = v_G[faces[np.concatenate(comps)].ravel()]
    site = [float(fp[:, 0].min() - site_offset_m), float(fp[:, 1].mean()), 0.0]
    roof = RoofFile.model_validate(
        {"name": Path(path).stem, "takeoff_sites_G_m": [site], "planes": planes}
    )
    return check_roof(roof, str(path))


def _edge_types(k: int, planes: list[dict[str, Any]], frames: list[Any], tol: float) -> list[str]:
    """Type plane ``k``'s outline edges (module docstring, step 4)."""
    from shapely import Point, Polygon

    R, corner, _ = frames[k]
    ring = np.asarray(planes[k]["outline_R_m"], float)
    xmin = ring[:, 0].min()
    others = []
    for j, pl in enumerate(planes):
        if j == k:
            continue
        Rj, cj, _ = frames[j]
        rj = np.asarray(pl["outline_R_m"], float)
        pts = cj + np.column_stack([rj, np.zeros(len(rj))]) @ Rj.T
        others.append((pts, (Rj, cj, Polygon(rj))))
    types = []
    for i in range(len(ring)):
        a, b = ring[i], ring[(i + 1) % len(ring)]
        mid_G = corner + R @ np.array([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, 0.0])
        horizontal = abs(b[0] - a[0]) <= tol
        shared = None
        for pts, other in others:
            segs = np.stack([pts, np.roll(pts, -1, axis=0)], axis=1)
            d = segs[:, 1] - segs[:, 0]
            t = np.clip(
                np.einsum("ij,ij->i", mid_G - segs[:, 0], d) / np.einsum("ij,ij->i", d, d), 0, 1
            )
            if np.min(np.linalg.norm(segs[:, 0] + t[:, None] * d - mid_G, axis=1)) <= tol:
                shared = other
                break
        if horizontal:
            types.append("eave" if abs(a[0] - xmin) <= tol else "ridge")
        elif shared is None:
            types.append("rake")
        else:
            # Step a little into the other plane, across the shared edge: below this plane's
            # surface (+z_R, into the roof) the roof folds away (hip), above it folds up (valley).
            Rj, cj, poly_j = shared
            d = R @ np.array([b[0] - a[0], b[1] - a[1], 0.0])
            w = np.cross(Rj[:, 2], d)
            w *= _PROBE_M / np.linalg.norm(w)
            q = Rj.T @ (mid_G + w - cj)
            if not poly_j.contains(Point(q[0], q[1])):
                w = -w
            types.append("hip" if float(w @ R[:, 2]) > 0.0 else "valley")
    return types
