"""The exact rotor-disc to deck clearance (aeroroof.executive.disc_deck) against closed forms
and against a brute-force minimum over a dense polar grid of each disc (an independent
computation of the same definition: the signed distance of disc points to the deck prism)."""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.executive.disc_deck import disc_deck_clearance

L, W, R = 0.6096, 1.2192, 0.1905  # the lab deck (2 x 4 ft) and a 15 in propeller


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def brute(c: np.ndarray, n: np.ndarray, r: float) -> float:
    e1 = _unit(np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0]))
    e2 = np.cross(n, e1)
    rr = np.linspace(0.0, r, 160)[:, None]
    aa = np.linspace(0.0, 2 * np.pi, 1200, endpoint=False)[None, :]
    best = np.inf
    for ci in np.atleast_2d(c):
        p = ci + (rr * np.cos(aa))[..., None] * e1 + (rr * np.sin(aa))[..., None] * e2
        x, y, z = p[..., 0], p[..., 1], p[..., 2]
        dx, dy = np.clip(x, 0, L) - x, np.clip(y, 0, W) - y
        over = (dx == 0) & (dy == 0)
        off = np.sqrt(dx * dx + dy * dy + np.minimum(z, 0) ** 2)
        best = min(best, float(np.min(np.where(over, -z, off))))
    return best


def test_closed_forms() -> None:
    up = np.array([0.0, 0.0, -1.0])  # disc parallel to the deck (normal out of the roof)
    # over the deck at 7 cm
    assert disc_deck_clearance(np.array([[0.3, 0.6, -0.07]]), up, R, L, W) == pytest.approx(
        0.07, abs=1e-12
    )
    # tilted by a over the deck: the lowest rim point is r sin(a) deeper than the centre
    a = np.radians(30.0)
    n = np.array([np.sin(a), 0.0, -np.cos(a)])
    got = disc_deck_clearance(np.array([[0.3, 0.6, -0.15]]), n, R, L, W)
    assert got == pytest.approx(0.15 - R * np.sin(a), abs=1e-12)
    # parallel, beyond the top edge x = L by g, at height h: the edge is the closest point
    g, h = 0.05, 0.04
    got = disc_deck_clearance(np.array([[L + R + g, 0.6, -h]]), up, R, L, W)
    assert got == pytest.approx(np.hypot(g, h), abs=5e-4)
    # a disc in a plane normal to the deck across the side y = 0: it reaches behind the
    # plane over the outline by r - 5 cm
    got = disc_deck_clearance(np.array([[0.3, 0.0, -0.05]]), _unit([0.0, 1.0, 0.0]), R, L, W)
    assert got == pytest.approx(-(R - 0.05), abs=1e-12)


def test_matches_brute_force_over_random_poses() -> None:
    rng = np.random.default_rng(20261216)
    worst = 0.0
    for _ in range(120):
        n = _unit(rng.normal(size=3))
        c = rng.uniform([-0.3, -0.3, -0.35], [L + 0.3, W + 0.3, 0.05], size=(1, 3))
        got = disc_deck_clearance(c, n, R, L, W, near_m=10.0)
        ref = brute(c, n, R)
        if ref >= 0.0:
            worst = max(worst, abs(got - ref))
            if ref < 0.3:  # the default pruning is exact below near_m = 0.3 m
                worst = max(worst, abs(disc_deck_clearance(c, n, R, L, W) - ref))
        else:  # a disc into the prism never reads clear
            assert got < 1e-3
    assert worst < 1e-3


def test_uphill_disc_across_the_top_edge_of_a_45_deg_deck() -> None:
    """The strike the deepest-point approximation missed: a level vehicle at a 45 deg deck,
    its uphill disc hanging over the deck's top edge. In R the disc normal is tilted 45 deg,
    and the disc's face passes closer to the edge than any rim point over the deck."""
    n = np.array([np.sin(np.pi / 4), 0.0, -np.cos(np.pi / 4)])
    c = np.array([[L + 0.05, 0.6, -0.12]])
    got = disc_deck_clearance(c, n, R, L, W)
    assert got == pytest.approx(brute(c, n, R), abs=1e-3)
    # the rim's deepest point lies off the deck, beyond the edge: its distance is larger
    deep = c[0] + R * np.array([np.cos(np.pi / 4), 0.0, np.sin(np.pi / 4)])
    deep_off = np.hypot(deep[0] - L, min(deep[2], 0.0))
    assert got < deep_off - 0.01


def test_the_pure_python_fallback_runs_the_same_loops(monkeypatch) -> None:
    """Without numba (a companion computer without the sim extra) the same code runs in
    Python, both loops: it must give the brute-force answer too."""
    from aeroroof.executive import disc_deck

    monkeypatch.setattr(disc_deck, "_edge_search", disc_deck._edge_search_py)
    n = np.array([np.sin(np.pi / 4), 0.0, -np.cos(np.pi / 4)])
    c = np.array([[L + 0.05, 0.6, -0.12], [0.3, 0.6, -0.3]])
    ref = brute(c, n, R)
    pairs = [  # the fallback (numpy), and the loops numba compiles, run in Python
        (disc_deck._clearance_np, disc_deck._edges_np),
        (disc_deck._clearance_py, disc_deck._edges_py),
    ]
    for rim, edges in pairs:
        monkeypatch.setattr(disc_deck, "_clearance", rim)
        monkeypatch.setattr(disc_deck, "_edges", edges)
        assert disc_deck.disc_deck_clearance(c, n, R, L, W) == pytest.approx(ref, abs=1e-3)
