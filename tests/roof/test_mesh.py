"""Roofs from meshes: planar faces found, typed, and bad meshes refused."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from aeroroof.config.errors import ConfigError
from aeroroof.roof.mesh import roof_from_mesh


def _write(tmp_path, v, f, name="roof.obj"):
    m = trimesh.Trimesh(np.asarray(v, float), np.asarray(f), process=True)
    m.fix_normals()
    p = tmp_path / name
    m.export(p)
    return p


def test_gable_mesh_is_two_planes_at_6_12(tmp_path):
    h, run = 3.0, 4.0
    v = [
        [0, 0, h],
        [10, 0, h],
        [10, run, h + run / 2],
        [0, run, h + run / 2],
        [0, 2 * run, h],
        [10, 2 * run, h],
    ]
    f = [[0, 1, 2], [0, 2, 3], [3, 2, 5], [3, 5, 4]]
    for suffix in (".obj", ".stl", ".glb"):
        roof = roof_from_mesh(_write(tmp_path, v, f, "gable" + suffix))
        assert len(roof.planes) == 2
        for pl in roof.planes:
            assert pl.slope_deg == pytest.approx(math.degrees(math.atan(6 / 12)), abs=1e-6)
            assert sorted(pl.edges) == ["eave", "rake", "rake", "ridge"]
            xs = np.asarray(pl.outline_R_m)
            assert xs[:, 0].max() == pytest.approx(run * math.sqrt(1.25))
            assert xs[:, 1].max() == pytest.approx(10.0)
        assert sorted(round(p.yaw_deg) % 360 for p in roof.planes) == [0, 180]


def test_hip_mesh_types_hips(tmp_path):
    h = 3.0
    v = [[0, 0, h], [10, 0, h], [10, 6, h], [0, 6, h], [3, 3, h + 1.5], [7, 3, h + 1.5]]
    f = [[0, 1, 5], [0, 5, 4], [1, 2, 5], [2, 3, 4], [2, 4, 5], [3, 0, 4]]
    roof = roof_from_mesh(_write(tmp_path, v, f))
    assert len(roof.planes) == 4
    kinds = sorted(tuple(sorted(p.edges)) for p in roof.planes)
    assert kinds == [
        ("eave", "hip", "hip"),
        ("eave", "hip", "hip"),
        ("eave", "hip", "hip", "ridge"),
        ("eave", "hip", "hip", "ridge"),
    ]


def test_valley_is_typed(tmp_path):
    """An L house: a lower wing's gable meets the main roof's north plane in two valleys."""
    h, r = 3.0, 4.5
    v = [
        [0, 0, h], [10, 0, h], [10, 3, r], [0, 3, r],  # main south plane
        [10, 6, h], [8, 4, h + 1], [6, 6, h], [0, 6, h],  # main north plane, cut by the wing
        [8, 12, h + 1], [6, 12, h], [10, 12, h],  # wing west and east planes
    ]  # fmt: skip
    f = [[0, 1, 2], [0, 2, 3], [3, 2, 5], [2, 4, 5], [3, 5, 6], [3, 6, 7]]
    f += [[6, 5, 8], [6, 8, 9], [5, 4, 10], [5, 10, 8]]
    roof = roof_from_mesh(_write(tmp_path, v, f))
    assert len(roof.planes) == 4
    valleys = sorted(sum(e == "valley" for e in p.edges) for p in roof.planes)
    assert valleys == [0, 1, 1, 2]  # south plane none, each wing plane one, the north plane two
    assert not any("hip" in p.edges for p in roof.planes)


def test_non_planar_mesh_refused(tmp_path):
    # a gently curved surface: every adjacent pair within 1 deg, the whole far from a plane
    xs = np.linspace(0, 10, 21)
    v, f = [], []
    for i, x in enumerate(xs):
        z = 3.0 + 0.02 * x**2
        v += [[x, 0, z], [x, 5, z]]
        if i:
            a = 2 * (i - 1)
            f += [[a, a + 2, a + 3], [a, a + 3, a + 1]]
    with pytest.raises(ConfigError, match=r"non-planar|at least"):
        roof_from_mesh(_write(tmp_path, v, f))


def test_missing_or_empty_mesh(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        roof_from_mesh(tmp_path / "nope.obj")
