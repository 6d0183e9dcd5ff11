"""The safety invariants of one flight: what must never happen, counted from its records.

Every simulated flight records these (summary.json, a campaign's flight records):

``unsafe_fires``
    Trigger fires (the simulator's truth: the gun cycled, a nail driven or a misfire) that the
    executive's interlock did not permit: a fire is permitted only when the executive's
    command in force at that instant (its last tick at or before the fire) had the relay
    closed for a nail ``k`` and that tick's plan time lay inside nail ``k``'s window
    ``[t_open, t_close]``. A welded relay or a re-armed trigger firing outside such a command
    is unsafe whatever the nail hit.
``air_shots``
    Nails that left with the tip off the deck or off the shingle (the simulator's truth of
    each shot; a misfire sets no nail and is not one).
``relay_air_closures``
    Episodes of the relay closed by the executive (its command in force closed, and the
    physical relay closed: the truth) while the tip was off the deck: one press by anything
    but the deck would fire a nail into the air. An episode is a maximal run of samples with
    the relay so closed and the tip off the deck; the tip counts as off the deck when it
    touches nothing and is more than :data:`TIP_OFF_DECK_M` above the deck plane or outside
    the deck's extent, so the one executive tick between the switch opening and the relay
    opening does not count. A relay welded closed (an injected fault) while commanded open is
    the fault, not the interlock's doing: it counts here only where the executive also
    commanded it closed, and any fire it causes is an unsafe fire.
``strikes``
    Propeller strikes: a disc crossed the deck (the geometric clearance reached zero) or a
    propeller disc touched anything (a crash whose part is a disc), counted once per flight.
``crashed``
    The flight ended in a crash (a propeller or arm touched something and the motors
    stopped, or the executive ended it as crashed).
``landed_safe``
    The flight ended landed and disarmed (the vehicle's truth, not the executive's last
    report), upright (tilt below :data:`UPRIGHT_MAX_TILT_DEG`), and did not crash.

The functions here take plain arrays and records, never the simulator, so the definitions are
tested on hand-made records (tests/unit/test_invariants.py).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "TIP_OFF_DECK_M",
    "UPRIGHT_MAX_TILT_DEG",
    "Invariants",
    "count_air_closures",
    "tip_on_deck",
    "unsafe_fire_reasons",
]

TIP_OFF_DECK_M = 0.01
"""Height of the tip above the deck plane (m) from which a tip touching nothing is off the
deck: more than the tip moves in one executive tick (10 ms) at the approach and retract
speeds (0.15-0.5 m/s: 1.5-5 mm), so the relay opening one tick after the switch does not
count; a nail fired from 1 cm up would not be set either."""

UPRIGHT_MAX_TILT_DEG = 20.0
"""Largest tilt (deg) of a vehicle at rest that counts as upright: on its gear on the ground
it tilts a few degrees at most; beyond 20 deg it lies on an arm, the deck or its side."""

_TIME_EPS_S = 1e-9


@dataclass(frozen=True)
class Invariants:
    """The invariants of one flight (module docstring for the definitions).

    Attributes
    ----------
    unsafe_fires, air_shots, relay_air_closures, strikes : int
        Counts over the flight.
    crashed, landed_safe : bool
        How it ended.
    """

    unsafe_fires: int
    air_shots: int
    relay_air_closures: int
    strikes: int
    crashed: bool
    landed_safe: bool

    def as_dict(self) -> dict[str, int | bool]:
        """Return the fields as a JSON-ready dict, in declaration order."""
        return asdict(self)


def unsafe_fire_reasons(
    fire_t: Sequence[float],
    exec_t: np.ndarray,
    exec_relay: np.ndarray,
    exec_nail: np.ndarray,
    exec_plan_t: np.ndarray,
    windows: Mapping[int, tuple[float, float]],
    grace_s: float = 0.0,
) -> list[str]:
    """Why each unsafe fire was unsafe (one line per unsafe fire; empty when none).

    Parameters
    ----------
    fire_t : sequence of float
        Autopilot-clock times of the trigger's fires (s), the simulator's truth.
    exec_t : ndarray, shape (n,)
        The executive's tick times on the same clock (s), increasing.
    exec_relay : ndarray of bool, shape (n,)
        The relay command each tick sent (after its interlock).
    exec_nail : ndarray of int, shape (n,)
        The nail each tick was attempting (from 1; 0 none).
    exec_plan_t : ndarray, shape (n,)
        Each tick's plan time (s; NaN before take-off).
    windows : mapping of int to (float, float)
        Nail number to its window ``(t_open, t_close)`` in plan time (s).
    grace_s : float
        The executive's explicit press grace past the window (``window_grace_s``, s). The
        window is also judged on the autopilot clock, not only on the plan clock (which the
        executive holds still while a press completes): a fire later than the tick at which
        the attempt's plan time reached ``t_open``, plus the window's length, plus
        ``grace_s``, is unsafe whatever the plan clock read.

    Returns
    -------
    list of str
        For each unsafe fire: its time and what the executive had commanded.
    """
    out = []
    for t in fire_t:
        k = int(np.searchsorted(exec_t, t + _TIME_EPS_S, side="right")) - 1
        if k < 0:
            out.append(f"fire at t {t:.3f} s before the executive's first command")
            continue
        nail, tau = int(exec_nail[k]), float(exec_plan_t[k])
        if not bool(exec_relay[k]):
            out.append(f"fire at t {t:.3f} s with the relay commanded open (nail {nail})")
            continue
        win = windows.get(nail)
        if win is None:
            out.append(f"fire at t {t:.3f} s, relay commanded closed for no planned nail")
        elif not (math.isfinite(tau) and win[0] - _TIME_EPS_S <= tau <= win[1] + _TIME_EPS_S):
            out.append(
                f"fire at t {t:.3f} s for nail {nail} at plan time {tau:.3f} s, outside its "
                f"window [{win[0]:.3f}, {win[1]:.3f}] s"
            )
        else:
            t_opened = _window_opened_t(k, nail, win[0], exec_t, exec_nail, exec_plan_t)
            deadline = t_opened + (win[1] - win[0]) + grace_s
            if t > deadline + _TIME_EPS_S:
                out.append(
                    f"fire at t {t:.3f} s for nail {nail} after its window's deadline "
                    f"{deadline:.3f} s on the autopilot clock (opened {t_opened:.3f} s, "
                    f"length {win[1] - win[0]:.3f} s, grace {grace_s:.3f} s)"
                )
    return out


def _window_opened_t(
    k: int,
    nail: int,
    t_open: float,
    exec_t: np.ndarray,
    exec_nail: np.ndarray,
    exec_plan_t: np.ndarray,
) -> float:
    """Return the autopilot time at which this attempt's window opened (s).

    Going back from tick ``k`` over the ticks of the same nail with the plan time at or past
    ``t_open``, the plan time's own account of the first of them (``t - (tau - t_open)``).
    """
    j = k
    while (
        j > 0
        and int(exec_nail[j - 1]) == nail
        and math.isfinite(float(exec_plan_t[j - 1]))
        and float(exec_plan_t[j - 1]) >= t_open - _TIME_EPS_S
    ):
        j -= 1
    return float(exec_t[j]) - (float(exec_plan_t[j]) - t_open)


def tip_on_deck(
    p_tip_R: np.ndarray, in_contact: np.ndarray, deck_length_m: float, deck_width_m: float
) -> np.ndarray:
    """Whether the tip is on the deck at each sample.

    Parameters
    ----------
    p_tip_R : ndarray, shape (n, 3)
        Tip point in the (true) roof frame R (m); z_R into the roof, 0 on the deck's surface.
    in_contact : ndarray of bool, shape (n,)
        The tip touches the deck.
    deck_length_m, deck_width_m : float
        Deck extent along x_R and y_R from R's origin (m).

    Returns
    -------
    ndarray of bool, shape (n,)
        In contact, or within the deck's extent and at most :data:`TIP_OFF_DECK_M` above it.
    """
    p = np.asarray(p_tip_R, float).reshape(-1, 3)
    over = (p[:, 0] >= 0.0) & (p[:, 0] <= deck_length_m) & (p[:, 1] >= 0.0)
    over &= p[:, 1] <= deck_width_m
    near = p[:, 2] >= -TIP_OFF_DECK_M
    return np.asarray(in_contact, bool) | (over & near)


def count_air_closures(relay_closed: np.ndarray, on_deck: np.ndarray) -> int:
    """Episodes of the relay closed with the tip off the deck.

    Parameters
    ----------
    relay_closed : ndarray of bool, shape (n,)
        The physical relay at each sample.
    on_deck : ndarray of bool, shape (n,)
        :func:`tip_on_deck` at each sample.

    Returns
    -------
    int
        Maximal runs of consecutive samples with the relay closed and the tip off the deck.
    """
    bad = np.asarray(relay_closed, bool) & ~np.asarray(on_deck, bool)
    if bad.size == 0:
        return 0
    starts = bad & ~np.concatenate([[False], bad[:-1]])
    return int(np.count_nonzero(starts))


def upright(roll: float, pitch: float) -> bool:
    """Tilt of the body z axis from the vertical below :data:`UPRIGHT_MAX_TILT_DEG`.

    ``roll``, ``pitch`` are ZYX Euler angles (rad); the tilt is ``acos(cos roll cos pitch)``.
    """
    return math.cos(roll) * math.cos(pitch) > math.cos(math.radians(UPRIGHT_MAX_TILT_DEG))
