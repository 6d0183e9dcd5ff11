"""Motion-capture burst patterns of the reliability faults, as loss windows.

A dropout burst and a jitter burst are both drawn as motion-capture loss windows (rows
``(t_start, t_end)`` (s) of :attr:`aeroroof.sim.faults.FaultInjector.losses`, the table the
tick reads), so neither needs new code in the tick:

- **dropout** (``mocap_dropout``): each frame slot of the burst is lost with probability
  ``p``; consecutive lost slots merge into one window. Vicon Tracker drops and re-boots an
  object within a frame or a few (realism.md sec. 1); a burst is many such drops close
  together (markers occluded by the deck, a camera bumped).
- **jitter** (``mocap_jitter``): each frame arrives late by ``d ~ U(0, max_delay)``; until
  it arrives the estimator keeps the last pose, i.e. the slot's capture is lost for ``d``
  after it. The late frame carries the pose of its arrival, not of its capture (the latency
  stamp is not modelled): the estimator sees irregular frame intervals, which is what a
  congested Wi-Fi link between the mocap PC and the companion does (realism.md sec. 1).

The draws come from the fault's own generator (:func:`burst_rng`), never from a world's
noise, so a world without these faults draws exactly what it drew before.
"""

from __future__ import annotations

import numpy as np

__all__ = ["BURST_SEED_TAG", "burst_rng", "dropout_windows", "jitter_windows"]

BURST_SEED_TAG = 120_601
"""Fixed tag of the reliability faults' generator, ``default_rng([seed, tag])``."""


def burst_rng(seed: int) -> np.random.Generator:
    """Return the reliability faults' generator for a world's ``seed``."""
    return np.random.default_rng([seed, BURST_SEED_TAG])


def _slots(t0: float, duration: float, period: float) -> np.ndarray:
    if not period > 0.0:
        raise ValueError(f"frame period must be > 0 s, got {period}")
    if duration < 0.0:
        raise ValueError(f"duration must be >= 0 s, got {duration}")
    n = int(np.floor(duration / period + 1e-9))
    return t0 + period * np.arange(n)


def dropout_windows(
    t0: float, duration: float, period: float, p: float, rng: np.random.Generator
) -> np.ndarray:
    """Loss windows of a dropout burst.

    Parameters
    ----------
    t0, duration : float
        Start and length of the burst (s).
    period : float
        Frame period of the motion capture (s).
    p : float
        Probability that a frame slot is lost (0..1).
    rng : numpy.random.Generator
        The fault's generator.

    Returns
    -------
    ndarray, shape (m, 2)
        Windows ``(t_start, t_end)`` (s), each one or more whole slots, disjoint and sorted.
    """
    if not 0.0 <= p <= 1.0:
        raise ValueError(f"loss probability must be in [0, 1], got {p}")
    slots = _slots(t0, duration, period)
    lost = rng.random(slots.shape[0]) < p
    rows: list[list[float]] = []
    for t, gone in zip(slots, lost, strict=True):
        if not gone:
            continue
        if rows and abs(rows[-1][1] - t) < 1e-9 * max(1.0, abs(t)):
            rows[-1][1] = t + period
        else:
            rows.append([float(t), float(t + period)])
    return np.array(rows, dtype=float).reshape(-1, 2)


def jitter_windows(
    t0: float, duration: float, period: float, max_delay: float, rng: np.random.Generator
) -> np.ndarray:
    """Loss windows of a jitter burst: frame slot ``k`` is lost for ``U(0, max_delay)``.

    Parameters
    ----------
    t0, duration : float
        Start and length of the burst (s).
    period : float
        Frame period of the motion capture (s).
    max_delay : float
        Largest arrival delay of a frame (s), >= 0.
    rng : numpy.random.Generator
        The fault's generator.

    Returns
    -------
    ndarray, shape (m, 2)
        Windows ``(t_k, t_k + d_k)`` (s), one per slot, sorted by start.
    """
    if max_delay < 0.0:
        raise ValueError(f"max_delay must be >= 0 s, got {max_delay}")
    slots = _slots(t0, duration, period)
    d = rng.random(slots.shape[0]) * max_delay
    return np.column_stack([slots, slots + d]).reshape(-1, 2)
