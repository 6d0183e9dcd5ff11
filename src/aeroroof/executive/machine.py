"""The executive's mission state and its history: the state, the nail, every transition.

:class:`MissionMachine` is the one place the executive's :class:`MissionState` changes; the
step logic of :mod:`aeroroof.executive.executive`, :mod:`aeroroof.executive.nailing` and
:mod:`aeroroof.executive.aborts` shares it, so a transition always carries the clock of the
tick under way and the nail it concerns.
"""

from __future__ import annotations

from aeroroof.executive.states import ExitReason, MissionState, Reason, Transition

__all__ = ["MissionMachine"]


class MissionMachine:
    """Mission state of a run, the nail under way and the record of transitions.

    Attributes
    ----------
    state : MissionState
        Current state (PREFLIGHT at the start).
    t : float
        Autopilot clock of the tick under way (s).
    t_enter : float | None
        Clock at which ``state`` was entered (s), None before the first tick.
    nail : int | None
        Nail the current state concerns, None between nails.
    nailing_enabled : bool
        False once a fault other than a gust has ended nailing for the run.
    abort_reason : Reason | None
        The first fault that left nominal flight (or the reason a run failed on the ground).
    failure_exit : ExitReason | None
        Exit reason of a run that ended in FAILED.
    transitions : list[Transition]
        Every change of state, in order.
    """

    def __init__(self) -> None:
        self.state = MissionState.PREFLIGHT
        self.t = 0.0
        self.t_enter: float | None = None
        self.nail: int | None = None
        self.nailing_enabled = True
        self.abort_reason: Reason | None = None
        self.failure_exit: ExitReason | None = None
        self.transitions: list[Transition] = []

    def transition(self, to: MissionState, reason: Reason, detail: str = "") -> None:
        """Enter ``to`` at the clock ``t``; recorded with the current nail."""
        self.transitions.append(Transition(self.t, self.state, to, reason, self.nail, detail))
        self.state = to
        self.t_enter = self.t

    def note_abort(self, reason: Reason) -> None:
        """Remember ``reason`` as the abort reason unless an earlier fault already is."""
        if self.abort_reason is None:
            self.abort_reason = reason

    def fail(self, reason: Reason, exit_reason: ExitReason, detail: str) -> None:
        """End a run that never left the ground: FAILED with ``exit_reason``."""
        self.abort_reason = reason
        self.failure_exit = exit_reason
        self.transition(MissionState.FAILED, reason, detail)
