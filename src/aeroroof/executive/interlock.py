"""The nailgun interlock: when the trigger relay may be closed, and when a nail counts as fired.

The paper's nailer fires only after its own sequence (tip pressed, trigger, held about 0.5 s);
the relay adds a second, software layer. The rule, evaluated every executive tick:

The relay may be closed only if **all** hold:

- nailing is enabled (not disabled after a stuck switch or an abort);
- the executive is in APPROACH or CONTACT of a nail i;
- the plan time is inside nail i's window ``[t_open, t_close]``;
- nail i has not fired;
- the position estimate is healthy;
- the tilt is within the limit;
- the tooltip switch is pressed;
- the estimated tip is on the believed deck face at the nail (:mod:`aeroroof.executive.
  tip_face`; True when the executive does not check it).

Otherwise it opens at once (the same tick). A nail counts as fired when the relay has been
closed for that nail, with the switch pressed, over consecutive updates spanning at least the
hold time; any break (one update not permitted) restarts the count. At the fire the relay
opens and the nail is not armed again (unless the executive re-presses a fire the vehicle did
not confirm: :meth:`Interlock.rearm`).

Where the nailer reports the vehicle's relay (the vehicle script's NAILRLY, through
``MavlinkNailer.relay_reported_closed``; ``relay_reported`` not None), the count runs only over
consecutive updates at which the vehicle reports the relay closed for this press: an update with
the relay commanded closed and reported open (not yet closed, or opened by the vehicle: its
enable timed out while the ground stalled, its hold ran out) restarts it, and the relay stays
commanded closed (the command is gated exactly as above). The rule restarts rather than pauses
because the tool's sequential trigger and the script's NAIL_FIRE_T both need one unbroken closure:
summed pieces would count a fire the vehicle never made. Without a relay report the count is
the ground's own, as before.

The rule is a pure function, :func:`interlock_step`, over an immutable
:class:`InterlockMemory`; :class:`Interlock` wraps it for the executive.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import Enum

from aeroroof.executive.states import NAILING_STATES, MissionState

__all__ = [
    "Interlock",
    "InterlockDecision",
    "InterlockInputs",
    "InterlockLimits",
    "InterlockMemory",
    "RelayInhibit",
    "interlock_step",
]


class RelayInhibit(str, Enum):
    """Why the relay is open (the first failed condition, in the order checked)."""

    NONE = "none"
    CLOCK_NOT_MONOTONIC = "clock_not_monotonic"
    NAILING_DISABLED = "nailing_disabled"
    NOT_NAILING_STATE = "not_nailing_state"
    NO_NAIL = "no_nail"
    OUTSIDE_WINDOW = "outside_window"
    ALREADY_FIRED = "already_fired"
    ESTIMATE_UNHEALTHY = "estimate_unhealthy"
    EXCESSIVE_TILT = "excessive_tilt"
    SWITCH_OPEN = "switch_open"
    # --- safe ---
    TIP_OFF_FACE = "tip_off_face"
    """The estimated tip is not on the believed deck face at the nail (an edge, the air)."""


@dataclass(frozen=True)
class InterlockLimits:
    """Limits of the interlock.

    Attributes
    ----------
    hold_s : float
        Continuous press with the relay closed that counts as a fire (s), > 0.
    max_tilt : float
        Tilt limit (rad).
    """

    hold_s: float
    max_tilt: float

    def __post_init__(self) -> None:
        """Check that both limits are positive."""
        if not self.hold_s > 0.0:
            raise ValueError(f"InterlockLimits.hold_s must be > 0 s, got {self.hold_s}")
        if not self.max_tilt > 0.0:
            raise ValueError(f"InterlockLimits.max_tilt must be > 0 rad, got {self.max_tilt}")


@dataclass(frozen=True)
class InterlockInputs:
    """What the interlock sees at one update.

    Attributes
    ----------
    t : float
        Autopilot clock (s); must not decrease.
    state : MissionState
        Executive state after this tick's transitions.
    nail : int | None
        Nail the executive is working on (from 1).
    switch_pressed : bool
        Tooltip limit switch.
    tilt : float
        Estimated tilt, angle between body z and ground z (rad).
    estimate_healthy : bool
        Position estimate valid.
    in_window : bool
        Plan time inside ``nail``'s window ``[t_open, t_close]``.
    window_deadline_t : float
        Autopilot clock (s) after which the window is closed whatever ``in_window`` says: the
        deadline fixed when the window opened (nominal length plus an explicit grace); +inf
        when none was fixed.
    nail_fired : bool
        The nail is known to have fired by other means (the nailer reported it).
    nailing_enabled : bool
        False once nailing is disabled (stuck switch, abort).
    tip_on_face : bool
        The estimated tip is on the believed deck face at the nail
        (:func:`aeroroof.executive.tip_face.tip_on_face`); True when not checked.
    relay_reported : bool | None
        The vehicle reports the relay closed for the press under way (True), or not (False);
        None: the nailer has no relay report (the ground's own count, module doc).
    """

    t: float
    state: MissionState
    nail: int | None
    switch_pressed: bool
    tilt: float
    estimate_healthy: bool
    in_window: bool
    nail_fired: bool = False
    window_deadline_t: float = float("inf")
    nailing_enabled: bool = True
    tip_on_face: bool = True
    # --- fireconf ---
    relay_reported: bool | None = None


@dataclass(frozen=True)
class InterlockMemory:
    """What the interlock remembers between updates.

    Attributes
    ----------
    relay_closed : bool
        Relay command of the last update.
    press_nail : int | None
        Nail of the press under way (relay closed), if any.
    press_start_t : float | None
        Clock at the first update of that press's count (s); None while the relay is commanded
        closed and the vehicle does not report it closed (``relay_reported`` False).
    last_t : float | None
        Clock of the last update (s).
    fired : frozenset[int]
        Nails counted as fired.
    """

    relay_closed: bool = False
    press_nail: int | None = None
    press_start_t: float | None = None
    last_t: float | None = None
    fired: frozenset[int] = frozenset()


@dataclass(frozen=True)
class InterlockDecision:
    """Result of one update.

    Attributes
    ----------
    relay_closed : bool
        Relay command until the next update.
    inhibit : RelayInhibit
        Why it is open (NONE when closed).
    fired_nail : int | None
        The nail counted as fired at this update, if any.
    press_held_s : float
        Continuous press with the relay closed so far, or at the fire (s).
    """

    relay_closed: bool
    inhibit: RelayInhibit
    fired_nail: int | None = None
    press_held_s: float = 0.0


def _inhibit(limits: InterlockLimits, memory: InterlockMemory, u: InterlockInputs) -> RelayInhibit:
    if memory.last_t is not None and not u.t >= memory.last_t:
        return RelayInhibit.CLOCK_NOT_MONOTONIC
    if not u.nailing_enabled:
        return RelayInhibit.NAILING_DISABLED
    if u.state not in NAILING_STATES:
        return RelayInhibit.NOT_NAILING_STATE
    if u.nail is None:
        return RelayInhibit.NO_NAIL
    # Written so that a NaN deadline inhibits.
    if not u.in_window or not u.t <= u.window_deadline_t:
        return RelayInhibit.OUTSIDE_WINDOW
    if u.nail_fired or u.nail in memory.fired:
        return RelayInhibit.ALREADY_FIRED
    if not u.estimate_healthy:
        return RelayInhibit.ESTIMATE_UNHEALTHY
    # Written so that a NaN tilt inhibits.
    if not u.tilt <= limits.max_tilt:
        return RelayInhibit.EXCESSIVE_TILT
    if not u.switch_pressed:
        return RelayInhibit.SWITCH_OPEN
    # After the switch: an approaching tip is off the face until it touches, and reads as
    # SWITCH_OPEN there as before.
    if not u.tip_on_face:
        return RelayInhibit.TIP_OFF_FACE
    return RelayInhibit.NONE


def interlock_step(
    limits: InterlockLimits, memory: InterlockMemory, inputs: InterlockInputs
) -> tuple[InterlockMemory, InterlockDecision]:
    """One interlock update (pure).

    Parameters
    ----------
    limits
        Hold time and tilt limit.
    memory
        State after the previous update (``InterlockMemory()`` at the start).
    inputs
        This update's readings.

    Returns
    -------
    (InterlockMemory, InterlockDecision)
        The memory for the next update and the relay command with its reason.
    """
    # A backwards clock keeps the old last_t so that the next update is judged against it.
    last_t = inputs.t if memory.last_t is None else max(memory.last_t, inputs.t)
    inhibit = _inhibit(limits, memory, inputs)
    if inhibit is not RelayInhibit.NONE:
        opened = replace(
            memory, relay_closed=False, press_nail=None, press_start_t=None, last_t=last_t
        )
        return opened, InterlockDecision(False, inhibit)
    if inputs.relay_reported is False:
        # Commanded closed, not (or no longer) closed on the vehicle: no count (module doc).
        waiting = replace(
            memory, relay_closed=True, press_nail=inputs.nail, press_start_t=None, last_t=last_t
        )
        return waiting, InterlockDecision(True, RelayInhibit.NONE, None, 0.0)
    continuing = (
        memory.relay_closed
        and memory.press_nail == inputs.nail
        and memory.press_start_t is not None
    )
    start = memory.press_start_t if continuing and memory.press_start_t is not None else inputs.t
    held = inputs.t - start
    if held >= limits.hold_s:
        assert inputs.nail is not None  # checked by _inhibit
        fired = replace(
            memory,
            relay_closed=False,
            press_nail=None,
            press_start_t=None,
            last_t=last_t,
            fired=memory.fired | {inputs.nail},
        )
        return fired, InterlockDecision(False, RelayInhibit.ALREADY_FIRED, inputs.nail, held)
    closed = replace(
        memory, relay_closed=True, press_nail=inputs.nail, press_start_t=start, last_t=last_t
    )
    return closed, InterlockDecision(True, RelayInhibit.NONE, None, held)


class Interlock:
    """Stateful wrapper of :func:`interlock_step` used by the executive.

    Parameters
    ----------
    hold_s : float
        Press time that counts as a fire (s).
    max_tilt : float
        Tilt limit (rad).
    """

    def __init__(self, hold_s: float, max_tilt: float) -> None:
        self.limits = InterlockLimits(hold_s, max_tilt)
        self.memory = InterlockMemory()
        self.last = InterlockDecision(False, RelayInhibit.NOT_NAILING_STATE)

    def update(self, inputs: InterlockInputs) -> bool:
        """Apply one update; returns the relay command (True = closed)."""
        self.memory, self.last = interlock_step(self.limits, self.memory, inputs)
        return self.last.relay_closed

    def rearm(self, nail: int) -> None:
        """Let ``nail`` be pressed again: its counted fire was not confirmed by the vehicle.

        Only the executive's re-press of an unconfirmed fire calls it; the press goes through
        the same window and gates as the first (the vehicle script still refuses an ENABLE
        for a nail it fired).
        """
        self.memory = replace(self.memory, fired=self.memory.fired - {nail})

    @property
    def fired_nails(self) -> frozenset[int]:
        """Nails counted as fired so far."""
        return self.memory.fired
