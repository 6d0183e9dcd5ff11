"""No fire without room for the recoil: the press's rotor-clearance gate.

The nail's drive kicks the tool back along its axis (about 1 N s: realism.md sec. 4, the drive
energy and driver mass of worlds/*/nailer.yaml), off the vehicle's centre of mass, so the
vehicle pitches after each fire before the attitude loop catches it; the tip's contact force,
which the loops were balancing, goes with it. On a steep roof the uphill rotor discs pass a
few centimetres from the deck's top edge while the tip is pressed, and the press's own push
tilts them closer as it goes on. Tuning seed 24399 (45 deg, outdoor, windy): disc clearance
3.8 cm at the fire, 1.4 cm and a disc on the deck's top edge 0.16 s later. The abort the
prop-clearance monitor set off 0.02 s after the fire changed nothing before the strike (the
same 1.43 cm minimum with the setpoint stepped along the normal, 0.1 m along it or
horizontally): no setpoint acts within that time, so the room has to be there before the fire.

:func:`fire_clearance` therefore ends a press, while the tip is pressed and before the tool
fires, when the believed rotor clearance (from the estimate) is forecast under ``margin_m`` at
the instant the tool would fire: the clearance now, the clearance ``horizon_s`` ahead at the
estimated velocity (as the prop-clearance monitor predicts), and the clearance now carried on
to the fire at its mean rate of fall since the press began (the push tilts the vehicle
steadily: 6.1 to 3.8 cm over the 0.5 s press on seed 24399). ``margin_m`` is the monitor's 2 cm
plus the 2.4 cm the fire took on seed 24399, rounded up. The attempt then fails like a slip
(the lift, a retract along the checked path, retry or skip). Like the slip forecast it acts
only while the release can still beat the tool (``slip_forecast.release_s``): ended later, a
press with a welded relay would fire with the relay commanded open (tuning seed 24048: the
gate at 0.46 s into the press did just that); past that point only the prop-clearance
monitor acts.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from aeroroof.config.base import Frozen
from aeroroof.executive.guards import BelievedDeck, predict_pose
from aeroroof.executive.slip_forecast import past_no_return
from aeroroof.interfaces import VehicleState

__all__ = ["FireClearanceConfig", "fire_clearance", "press_clearance"]


class FireClearanceConfig(Frozen):
    """The press's rotor-clearance gate (``executive.fire_clearance``)."""

    margin_m: float | None = Field(
        0.05,
        gt=0.0,
        le=1.0,
        description="while the tip is pressed, a believed rotor-disc clearance to the deck "
        "under this (m) ends the press before the tool fires: the prop-clearance monitor's "
        "0.02 m plus the 0.024 m that a fire's recoil took from the uphill disc on tuning "
        "seed 24399 (45 deg), rounded up; null: off",
    )
    horizon_s: float = Field(
        0.25,
        ge=0.0,
        le=5.0,
        description="the clearance is also predicted this far ahead at the estimated "
        "velocity (s), as the prop-clearance monitor does (its clearance_horizon_s default)",
    )


def fire_clearance(
    est: VehicleState,
    deck: BelievedDeck | None,
    press: tuple[float, float, float | None],
    release_s: float,
    config: FireClearanceConfig,
) -> str | None:
    """Describe a press with too little rotor clearance for a fire (None: enough, or off).

    Parameters
    ----------
    est : VehicleState
        The autopilot's estimate (position, velocity, attitude in G).
    deck : BelievedDeck or None
        The believed deck and rotors; None: no gate (no deck is believed).
    press : (float, float, float or None)
        Time since the ground saw the switch close (s), the tool's hold time (s), and the
        believed clearance when the press began (m; None: not known, no rate).
    release_s : float
        Time an abort needs to take the tip off the deck (s): later than the hold less this,
        the gate says nothing.
    config : FireClearanceConfig
        Margin and horizon.

    Returns
    -------
    str or None
        Why the press ends, or None.
    """
    pressed_s, hold_s, clear0 = press
    if config.margin_m is None or deck is None or not est.position_healthy:
        return None
    if past_no_return(pressed_s, hold_s, release_s):
        return None  # only the prop-clearance monitor acts
    left = hold_s - pressed_s
    p0, v0 = np.asarray(est.p_G, float), np.asarray(est.v_G, float)
    now = deck.disc_clearance(*predict_pose(p0, v0, est.euler, 0.0))
    ahead = deck.disc_clearance(*predict_pose(p0, v0, est.euler, config.horizon_s))
    rate = 0.0 if clear0 is None or pressed_s <= 0.0 else min(0.0, (now - clear0) / pressed_s)
    at_fire = now + rate * left
    d, where = min((now, "now"), (ahead, f"in {config.horizon_s:.2f} s"), (at_fire, "at the fire"))
    if d >= config.margin_m:
        return None
    return (
        f"believed disc clearance {d:.3f} m {where} < {config.margin_m} m while pressed "
        f"({pressed_s:.3f} s of {hold_s:.3f} s): no room for the fire's recoil"
    )


def press_clearance(est: VehicleState, deck: BelievedDeck | None) -> float | None:
    """Return the believed rotor clearance (m) at the estimate (kept at a press's start)."""
    if deck is None or not est.position_healthy:
        return None
    return deck.disc_clearance(*predict_pose(est.p_G, est.v_G, est.euler, 0.0))
