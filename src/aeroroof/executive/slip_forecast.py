"""Abort a sliding press while the tool can still be stopped: the slip forecast.

The tool fires once its tip has been pressed with the trigger held for its hold time
(``tool.fire_hold_s``, 0.5 s). Opening the relay stops it at once, unless the relay is welded
closed, which the ground cannot sense; then only the tip leaving the deck stops it, and that
takes the vehicle a while: from the retract's first setpoint to the switch opening, 0.19 s
with the retract from the estimated state and 0.17 s even with a 0.3 m setpoint step away
(tuning seed 24218, 45 deg outdoor; the tip is on its hard stop and the vehicle needs about
0.1 s before the contact force even starts to fall). So a press aborted later than the hold
less that delay fires a welded tool with the relay commanded open (an unsafe fire, seed
24218: slip detected 0.34 s into the press, fire at 0.50 s).

The slip check of CONTACT (``slip_limit_m``) waits for the drift to reach the limit; on a
steep roof the tip slides at a steady 5-7 cm/s from the first touch and reaches 2 cm only
past that point of no return. :func:`slip_forecast` extrapolates the drift at its mean rate
since the press began to the instant the tool would fire and says to abort now, while the
release can still beat the tool, when that forecast passes the limit. Past the point of no
return it says nothing.

Past that point opening the relay no longer stops a welded tool either, so the plain slip
check lets the press go on (``commit_late``, :func:`past_no_return`): the tool fires where the
tip now is, a nail placed off its point but inside a window, instead of a fire with the relay
commanded open. Tuning seed 41304 (20 deg, lab, relay welded): slips of 2.0 and 2.1 cm seen
0.47 s and 0.37 s into two presses opened the relay 13 ms and 0.12 s before the welded tool
fired, twice. What makes a fire unsafe still ends such a press: the interlock's tip-on-face
gate (the tip leaving the deck's face or straying from the nail) and tilt limit, and the
prop-clearance monitor.

The retract must also take the tip off quickly: a path from the estimated state, or a step
away along the roof normal, first tilts the vehicle to move sideways, and the tilt swings the
tool (below the centre of mass) into the deck, so the tip stays on its stop (seed 24205 at
20 deg: still pressed 0.4 s after the abort). A climb needs no tilt: an attempt that ends
with the tip pressed first steps the setpoint up ``lift_m`` (a translation with a component
away from the deck's plane, so no point of the vehicle comes nearer the deck) and retracts
from there along the checked path.
"""

from __future__ import annotations

from pydantic import Field

from aeroroof.config.base import Frozen

__all__ = ["SlipForecastConfig", "past_no_return", "slip_forecast"]


class SlipForecastConfig(Frozen):
    """The slip forecast, and the lift after a press that ends unfired.

    ``executive.slip_forecast``.
    """

    enabled: bool = Field(
        True,
        description="forecast the tip's drift at the tool's fire and abort a press that would "
        "slide past slip_limit_m while the release can still beat the tool; false: only the "
        "plain slip check",
    )
    min_slope_deg: float = Field(
        40.0,
        ge=0.0,
        le=90.0,
        description="the forecast applies on roofs at least this steep (deg): on a 20 deg "
        "roof the estimated tip moves 5 mm in the first 0.1 s of a press whose tip does not "
        "move (the compliant mount flexes as the vehicle leans: tuning seed 24205), the same "
        "as a tip that slides at 45 deg (24218), and the forecast cost 26 of 60 nails at "
        "20 deg (15 of 60 from 0.2 s into the press) on tuning seeds 24000-24599; at 45 deg "
        "the tip slides and the forecast cost no nail there",
    )
    release_s: float = Field(
        0.25,
        ge=0.0,
        le=5.0,
        description="time from an abort to the tooltip switch opening that the forecast "
        "reserves (s): 0.17-0.19 s measured from the retract's first setpoint to the switch "
        "opening on tuning seed 24218 (45 deg, tip on its hard stop), plus the switch "
        "report's delay (the tool's hold started before the ground saw the press) and margin",
    )
    lift_m: float | None = Field(
        0.1,
        gt=0.0,
        le=1.0,
        description="an attempt that ends with the tip pressed first steps the setpoint up this "
        "far (m, a climb: thrust alone, no tilt) and retracts from there: to move sideways "
        "the vehicle tilts, which swings the tool below its centre of mass into the deck; "
        "measured from the abort to the switch opening: 0.22-0.23 s with the lift against "
        "over 0.4 s without (tuning seed 24205, 20 deg), 0.16 s against 0.19 s (24218, 45 "
        "deg); null: retract from the estimated state",
    )
    commit_late: bool = Field(
        True,
        description="a slip beyond slip_limit_m seen past the point of no return (less than "
        "release_s before the tool fires) no longer ends the press: opening the relay then "
        "cannot stop a welded tool, which would fire with the relay commanded open (tuning "
        "seed 41304, 20 deg); the tip-on-face gate, the tilt limit and the prop-clearance "
        "monitor still end it; false: the plain slip check ends every press",
    )
    min_press_s: float = Field(
        0.1,
        gt=0.0,
        le=5.0,
        description="the forecast starts this long into the press (s): before, the mean drift "
        "rate over a few ticks is the estimate's noise and the press's first settling "
        "(0.1 s: the forecast aborts on a drift above slip_limit_m * 0.1 / fire_hold_s, 4 mm)",
    )


def past_no_return(pressed_s: float, tool_hold_s: float, release_s: float) -> bool:
    """Whether a press is past its point of no return: an abort could not beat the tool.

    Parameters
    ----------
    pressed_s : float
        Time since the ground saw the switch close (s).
    tool_hold_s : float
        The tool's hold time (s).
    release_s : float
        Time an abort needs to take the tip off the deck (s), ``SlipForecastConfig.release_s``.

    Returns
    -------
    bool
        True when fewer than ``release_s`` remain before the tool would fire.
    """
    return tool_hold_s - pressed_s < release_s


def slip_forecast(
    slip_m: float,
    pressed_s: float,
    tool_hold_s: float,
    limit_m: float,
    config: SlipForecastConfig,
    slope_deg: float = 90.0,
) -> str | None:
    """Describe a forecast slip that calls for an abort now (None: no abort).

    Parameters
    ----------
    slip_m : float
        Drift of the estimated tip in the roof plane since the press began (m).
    pressed_s : float
        Time since the ground saw the switch close (s).
    tool_hold_s : float
        The tool's hold time: pressed with the trigger held this long, it fires (s).
    limit_m : float
        The slip limit (m), ``slip_limit_m``.
    config : SlipForecastConfig
        When the forecast applies.
    slope_deg : float
        The roof's slope (deg); below ``config.min_slope_deg`` no forecast.

    Returns
    -------
    str or None
        Why the press is aborted, or None.
    """
    if not config.enabled or slope_deg < config.min_slope_deg or pressed_s < config.min_press_s:
        return None
    if past_no_return(pressed_s, tool_hold_s, config.release_s):
        return None  # an abort now could not beat the tool
    left = tool_hold_s - pressed_s
    forecast = slip_m + slip_m / pressed_s * left
    if forecast <= limit_m:
        return None
    return (
        f"tip drift {slip_m:.4f} m in {pressed_s:.3f} s of press, forecast {forecast:.4f} m at "
        f"the tool's fire {tool_hold_s:.3f} s > {limit_m} m; aborted while the release "
        f"({config.release_s} s) can still beat the tool"
    )
