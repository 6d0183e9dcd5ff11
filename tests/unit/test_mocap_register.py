"""Deck registration: synthetic corners of a known roof pose (plus marker noise) -> the pose.

The bounds come from the noise: with corner noise sigma per axis, a rigid fit of four corners
has an angle error about the slope axis of about sigma / L (two corners at each end of a lever
of length L about the centroid: sum of squared arms L^2), and a corner error of about sigma;
the tests allow 5 times that (one draw in millions beyond it for a Gaussian).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from aeroroof.cli import main
from aeroroof.config.loader import load_mission
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.mocap.frames import R_W2G, MocapAxes
from aeroroof.mocap.register import CORNERS, check_fit, corners_R, fit_deck

SIGMA_M = 0.001
"""Marker noise per axis (m): a conservative 1 mm (Vicon's static error is 0.15 mm, realism.md)."""
L, W = 0.6096, 1.2192


def _corners_G(corner, yaw, slope, roll, rng=None, sigma=0.0):
    R = matrix_from_euler_zyx(math.radians(yaw), math.radians(slope), math.radians(roll))
    p = corners_R(L, W) @ R.T + np.asarray(corner)
    if rng is not None:
        p = p + rng.normal(0.0, sigma, p.shape)
    return p


@pytest.mark.parametrize("seed", range(8))
def test_recovers_a_known_pose_within_the_noise_bound(seed: int) -> None:
    rng = np.random.default_rng([seed, 1201])
    truth = dict(corner=(2.1, -0.5, -0.9), yaw=float(rng.uniform(-40, 40)),
                 slope=float(rng.uniform(0, 45)), roll=float(rng.uniform(-5, 5)))  # fmt: skip
    fit = fit_deck(_corners_G(**truth, rng=rng, sigma=SIGMA_M), L, W)
    angle_bound_deg = math.degrees(5 * SIGMA_M / L)
    # yaw is about the vertical, with the eave (W, the longer side) as its lever at 0 slope
    assert fit.slope_deg == pytest.approx(truth["slope"], abs=angle_bound_deg)
    assert fit.roll_deg == pytest.approx(truth["roll"], abs=math.degrees(5 * SIGMA_M / W) * 2)
    assert fit.yaw_deg == pytest.approx(
        truth["yaw"], abs=angle_bound_deg / math.cos(math.radians(45))
    )
    assert np.linalg.norm(fit.corner_G_m - truth["corner"]) <= 5 * SIGMA_M * math.sqrt(3)
    assert np.all(fit.corner_residuals_m <= 5 * SIGMA_M * math.sqrt(3))
    check_fit(fit, 0.005, 0.010, "test")


def test_exact_corners_give_exact_pose_and_zero_residuals() -> None:
    fit = fit_deck(_corners_G((1, 2, -3), 20.0, 30.0, 2.0), L, W)
    assert (fit.yaw_deg, fit.slope_deg, fit.roll_deg) == pytest.approx((20, 30, 2), abs=1e-9)
    assert fit.plane_residual_m == pytest.approx(0.0, abs=1e-12)
    assert np.max(fit.corner_residuals_m) == pytest.approx(0.0, abs=1e-12)


def _write_markers(path, p_G, axes=MocapAxes.ZUP):
    p_W = p_G @ R_W2G[axes]  # p_W = C^T p_G
    path.write_text(
        "name,x,y,z\n"
        + "".join(f"{n},{x},{y},{z}\n" for n, (x, y, z) in zip(CORNERS, p_W, strict=True))
    )


def test_cli_writes_the_roof_pose_into_the_mission(tmp_path) -> None:
    markers = tmp_path / "corners.csv"
    _write_markers(markers, _corners_G((2.0, -0.6, -0.8), 5.0, 25.0, 0.0))
    mission = tmp_path / "m.yaml"
    assert main(["init", str(mission)]) == 0
    out = tmp_path / "registered.yaml"
    rc = main(["register", "--markers", str(markers), "--mission", str(mission), "-o", str(out)])
    assert rc == 0
    roof = load_mission(out).roof
    assert (roof.yaw_deg, roof.slope_deg, roof.roll_deg) == pytest.approx((5, 25, 0), abs=1e-3)
    assert list(roof.corner_G_m) == pytest.approx([2.0, -0.6, -0.8], abs=1e-5)
    assert yaml.safe_load(out.read_text())["roof"]["deck_width_m"] == pytest.approx(W)


@pytest.mark.parametrize(
    ("warp", "needle"),
    [
        ("plane", "not planar"),
        ("size", "deck size"),
    ],
)
def test_cli_refuses_non_planar_or_wrong_size_decks(tmp_path, capsys, warp, needle) -> None:
    p = _corners_G((2.0, -0.6, -0.8), 0.0, 30.0, 0.0)
    if warp == "plane":  # one corner 4 cm off the plane: 10 mm from the best plane of four
        p[3] += 0.04 * np.array([math.sin(math.radians(30)), 0, math.cos(math.radians(30))])
    else:  # a deck 8 cm longer up the slope than the mission's
        up = np.array([math.cos(math.radians(30)), 0, -math.sin(math.radians(30))])
        p[2:] += 0.08 * up
    markers = tmp_path / "corners.csv"
    _write_markers(markers, p)
    mission = tmp_path / "m.yaml"
    main(["init", str(mission)])
    rc = main(["register", "--markers", str(markers), "--mission", str(mission)])
    out = capsys.readouterr()
    text = out.out + out.err
    assert rc == 2 and needle in text and "limit" in text and "Traceback" not in text


def test_yup_markers_match_zup_markers(tmp_path) -> None:
    p_G = _corners_G((2.0, -0.6, -0.8), -10.0, 35.0, 1.0)
    a, b = tmp_path / "z.csv", tmp_path / "y.csv"
    _write_markers(a, p_G, MocapAxes.ZUP)
    _write_markers(b, p_G, MocapAxes.YUP)
    from aeroroof.mocap.register import read_markers

    assert read_markers(a, MocapAxes.ZUP) == pytest.approx(p_G, abs=1e-12)
    assert read_markers(b, MocapAxes.YUP) == pytest.approx(p_G, abs=1e-12)
