"""Per-nail press statistics of a simulated run: bounces and tip force from touch to fire.

For each nail that fired, the samples from the first switch closure of the approach that fired
(the approach is traced back through the executive's APPROACH/CONTACT states) to the fire:
how often the switch opened (bounces: a release and re-press before the fire) and the true
normal tip force's range (N, the simulator's ``tip_fz_r``). Used by the press tests and
``scripts/press_survey.py`` (issue 13 item 5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroroof.flight.record import RunRecord

__all__ = ["PressStats", "press_stats", "press_windows"]

_NAILING = ("approach", "contact")
_REPORT_LEAD_S = 0.2
"""Longest the executive's press may end before the nail leaves (s): the tool's drive delay
(median 40 ms, all but ~1e-4 under 0.1 s: worlds/lab/nailer.yaml) with margin."""


@dataclass(frozen=True)
class PressStats:
    """One fired nail's press.

    ``bounces`` (switch openings), force min and max (N), ``touch_to_fire_s`` (s from the
    first closure to the fire).
    """

    nail: int
    bounces: int
    force_min_N: float
    force_max_N: float
    touch_to_fire_s: float


def press_windows(run: RunRecord) -> list[tuple[int, np.ndarray, np.ndarray, np.ndarray]]:
    """(nail, t, switch, normal force) from each fired approach's first closure to its fire.

    Raises
    ------
    ValueError
        The run has no truth telemetry (``tip_fz_r``), or a nail fired without a closure.
    """
    c = run.telemetry
    if "tip_fz_r" not in c:
        raise ValueError("the run has no truth telemetry (tip_fz_r)")
    t = np.asarray(c["t"], float)
    sw = np.asarray(c["switch"], bool)
    fn = np.asarray(c["tip_fz_r"], float)
    state = np.asarray(c["state"]).astype(str)
    out = []
    for n in run.nails:
        if not n.fired or n.t_fire is None:
            continue
        k_fire = int(np.searchsorted(t, n.t_fire, side="right")) - 1
        k = k_fire
        # The vehicle's fire report can end the press (FIRED, RETRACT) a few ticks before the
        # nail leaves the tool (its drive delay): step back to the press first.
        while k > 0 and state[k] not in _NAILING and t[k_fire] - t[k] < _REPORT_LEAD_S:
            k -= 1
        while k > 0 and state[k - 1] in _NAILING:
            k -= 1
        closed = np.flatnonzero(sw[k : k_fire + 1])
        if closed.size == 0:
            raise ValueError(f"nail {n.nail} fired with no switch closure in its approach")
        k0 = k + int(closed[0])
        sl = slice(k0, k_fire + 1)
        out.append((n.nail, t[sl], sw[sl], fn[sl]))
    return out


def press_stats(run: RunRecord) -> list[PressStats]:
    """:class:`PressStats` of each fired nail (see :func:`press_windows`)."""
    res = []
    for nail, t, sw, fn in press_windows(run):
        opens = int(np.sum(np.diff(sw.astype(int)) == -1))
        res.append(PressStats(nail, opens, float(fn.min()), float(fn.max()), float(t[-1] - t[0])))
    return res
