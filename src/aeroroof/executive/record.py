"""What a run of the executive leaves behind: transitions, fires and per-tick telemetry.

:class:`TelemetryRecorder` collects one row per tick; :class:`ExecutiveResult` exposes it as
flat column arrays (:meth:`ExecutiveResult.telemetry_columns`, for ``telemetry.parquet``)
and the transitions and fires as JSON-ready dicts (:meth:`ExecutiveResult.events`, for
``events.jsonl``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, TypedDict

import numpy as np

from aeroroof.executive.states import ExitReason, FireSource, MissionState, Reason, Transition
from aeroroof.interfaces import FireEvent, Setpoint, VehicleState

__all__ = [
    "NO_NAIL",
    "TELEMETRY_COLUMNS",
    "EventType",
    "ExecutiveEvent",
    "ExecutiveResult",
    "FireEventDict",
    "NailFire",
    "NailerFireEventDict",
    "TelemetryRecorder",
    "TransitionEventDict",
]

NO_NAIL = 0
"""Value of the ``nail`` column when no nail is concerned (nails count from 1)."""

TELEMETRY_COLUMNS = (
    "t",
    "plan_t",
    "state",
    "nail",
    "sp_valid",
    "sp_x",
    "sp_y",
    "sp_z",
    "sp_vx",
    "sp_vy",
    "sp_vz",
    "sp_ax",
    "sp_ay",
    "sp_az",
    "sp_yaw",
    "est_x",
    "est_y",
    "est_z",
    "est_vx",
    "est_vy",
    "est_vz",
    "est_roll",
    "est_pitch",
    "est_yaw",
    "est_healthy",
    "battery",
    "armed",
    "landed",
    "relay",
    "switch",
    "inhibit",
)
"""Telemetry columns, in order. Positions in G, NED (m); velocities (m/s); accelerations
(m/s^2); angles (rad); ``t`` the autopilot clock and ``plan_t`` the plan time ``t - t_offset``
(s, NaN before take-off); ``state`` and ``inhibit`` enum values (str); ``nail`` from 1, 0 for
none; ``sp_*`` NaN when no setpoint was sent that tick (``sp_valid`` False); ``relay`` the
command after the interlock, ``switch`` the switch reading."""

_FLOAT_COLUMNS = frozenset(TELEMETRY_COLUMNS) - {
    "state",
    "inhibit",
    "nail",
    "sp_valid",
    "est_healthy",
    "armed",
    "landed",
    "relay",
    "switch",
}
_BOOL_COLUMNS = frozenset({"sp_valid", "est_healthy", "armed", "landed", "relay", "switch"})


class EventType(StrEnum):
    """The ``type`` of an event in events.jsonl (and of :meth:`ExecutiveResult.events`)."""

    TRANSITION = "transition"
    """A change of state (:class:`~aeroroof.executive.states.Transition`)."""
    FIRE = "fire"
    """A nail the executive counted as fired (:class:`NailFire`)."""
    NAILER_FIRE = "nailer_fire"
    """A fire the nailer reported (:class:`~aeroroof.interfaces.FireEvent`)."""
    LINK = "link"
    """Not the executive's: an event of the MAVLink link, merged into the run record by
    ``aeroroof fly`` (:class:`aeroroof.flight.events.LinkEventKind` gives its ``kind``)."""
    CRASH = "crash"
    """Not the executive's: the simulator's record of the propeller or arm contact that ended
    a simulated flight (:func:`aeroroof.flight.events.crash_row`)."""


class TransitionEventDict(TypedDict):
    """A transition as :meth:`ExecutiveResult.events` gives it (state and reason values)."""

    t: float
    type: EventType
    nail: int | None
    from_state: str
    to_state: str
    reason: str
    detail: str


class FireEventDict(TypedDict):
    """A counted fire as :meth:`ExecutiveResult.events` gives it (``p_est_G`` G, NED, m)."""

    t: float
    type: EventType
    nail: int
    press_s: float
    attempt: int
    source: str
    p_est_G: list[float]


class NailerFireEventDict(TypedDict):
    """A fire the nailer reported, as :meth:`ExecutiveResult.events` gives it."""

    t: float
    type: EventType
    nail: int | None


ExecutiveEvent = TransitionEventDict | FireEventDict | NailerFireEventDict
"""One JSON-ready event of :meth:`ExecutiveResult.events`."""


@dataclass(frozen=True)
class NailFire:
    """A nail the executive counted as fired.

    Attributes
    ----------
    nail : int
        Nail index from 1.
    t : float
        Autopilot clock at the count (s).
    press_s : float
        Continuous press with the relay closed at the count (s).
    attempt : int
        Which approach of this nail (from 1).
    source : FireSource
        How the fire was learnt.
    p_est_G : ndarray, shape (3,)
        Estimated vehicle position at the fire, G, NED (m).
    """

    nail: int
    t: float
    press_s: float
    attempt: int
    source: FireSource
    p_est_G: np.ndarray


class TelemetryRecorder:
    """Collects one telemetry row per executive tick."""

    def __init__(self) -> None:
        self._rows: list[tuple[Any, ...]] = []

    def __len__(self) -> int:
        """Rows recorded so far."""
        return len(self._rows)

    def add(
        self,
        t: float,
        plan_t: float,
        state: MissionState,
        nail: int | None,
        sp: Setpoint | None,
        est: VehicleState,
        relay: bool,
        switch: bool,
        inhibit: str,
    ) -> None:
        """Append the row of one tick (units as in :data:`TELEMETRY_COLUMNS`)."""
        if sp is None:
            sp_p = sp_v = sp_a = (np.nan, np.nan, np.nan)
            sp_yaw = np.nan
        else:
            sp_p, sp_v, sp_a, sp_yaw = tuple(sp.p_G), tuple(sp.v_G), tuple(sp.a_G), sp.yaw
        # tolist gives the same Python floats as float() of each element, in one call
        yaw, pitch, roll = np.asarray(est.euler, dtype=float).tolist()
        self._rows.append(
            (
                t,
                plan_t,
                state.value,
                NO_NAIL if nail is None else nail,
                sp is not None,
                *sp_p,
                *sp_v,
                *sp_a,
                sp_yaw,
                *np.asarray(est.p_G, dtype=float).tolist(),
                *np.asarray(est.v_G, dtype=float).tolist(),
                roll,
                pitch,
                yaw,
                bool(est.position_healthy),
                float(est.battery_fraction),
                bool(est.armed),
                bool(est.landed),
                bool(relay),
                bool(switch),
                inhibit,
            )
        )

    def columns(self) -> dict[str, np.ndarray]:
        """Return the rows as flat column arrays.

        Returns
        -------
        dict of str to ndarray, each shape (n,)
            Keyed by :data:`TELEMETRY_COLUMNS` (which gives each column's unit, frame and
            kind), one entry per row.
        """
        n = len(self._rows)
        cols = list(zip(*self._rows, strict=True)) if n else [() for _ in TELEMETRY_COLUMNS]
        out: dict[str, np.ndarray] = {}
        for name, values in zip(TELEMETRY_COLUMNS, cols, strict=True):
            if name in _FLOAT_COLUMNS:
                out[name] = np.asarray(values, dtype=float)
            elif name in _BOOL_COLUMNS:
                out[name] = np.asarray(values, dtype=bool)
            elif name == "nail":
                out[name] = np.asarray(values, dtype=np.int64)
            else:
                out[name] = np.asarray(values, dtype=str)
        return out


@dataclass(frozen=True)
class ExecutiveResult:
    """Outcome of :meth:`NailingExecutive.run`.

    Attributes
    ----------
    transitions : tuple[Transition, ...]
        Every change of state, in order.
    final_state : MissionState
        State at the end of the run.
    exit_reason : ExitReason
        How the run ended.
    abort_reason : Reason | None
        The first fault that left nominal flight (or the failure), None for a nominal run;
        after a gust hold that ended calm the mission may still be DONE.
    fires : tuple[NailFire, ...]
        Nails counted as fired, in order.
    nailer_fires : tuple[FireEvent, ...]
        Fire events the nailer reported (``nail`` filled in with the armed nail).
    skipped : tuple[int, ...]
        Nails given up (no contact or slip with the SKIP policy, or attempts exhausted).
    attempts : dict[int, int]
        Approaches flown per nail.
    nail_count : int
        Planned nails.
    t_start, t_end : float
        Autopilot clock at the first and last tick (s).
    landed, armed : bool
        The autopilot's last report.
    """

    transitions: tuple[Transition, ...]
    final_state: MissionState
    exit_reason: ExitReason
    abort_reason: Reason | None
    fires: tuple[NailFire, ...]
    nailer_fires: tuple[FireEvent, ...]
    skipped: tuple[int, ...]
    attempts: dict[int, int]
    nail_count: int
    t_start: float
    t_end: float
    landed: bool
    armed: bool
    _columns: dict[str, np.ndarray] = field(repr=False, default_factory=dict)
    fire_confirmed: dict[int, bool] = field(default_factory=dict)
    """Nail -> whether the nailer's report confirmed its fire (only with a nailer that
    reports fires; a nail still waiting at the end is absent)."""

    @property
    def nails_fired(self) -> tuple[int, ...]:
        """Fired nails, in firing order."""
        return tuple(f.nail for f in self.fires)

    @property
    def flight_time_s(self) -> float:
        """From the first to the last tick (s)."""
        return self.t_end - self.t_start

    def states_visited(self) -> tuple[MissionState, ...]:
        """Return the states entered: the first state, then each transition's target."""
        if not self.transitions:
            return (self.final_state,)
        seq = [self.transitions[0].from_state]
        seq += [tr.to_state for tr in self.transitions if tr.to_state is not tr.from_state]
        return tuple(seq)

    def reasons(self) -> tuple[Reason, ...]:
        """Reasons of all transitions, in order."""
        return tuple(tr.reason for tr in self.transitions)

    def telemetry_columns(self) -> dict[str, np.ndarray]:
        """Return the per-tick telemetry as flat columns (copies).

        Returns
        -------
        dict of str to ndarray, each shape (n,)
            Keyed by :data:`TELEMETRY_COLUMNS` (which gives each column's unit, frame and
            kind), one entry per executive tick.
        """
        return {k: v.copy() for k, v in self._columns.items()}

    def events(self) -> list[ExecutiveEvent]:
        """Transitions and fires as JSON-serialisable dicts, ordered by time.

        Every event has ``t`` (s), ``type`` (an :class:`EventType`: ``"transition"``,
        ``"fire"`` or ``"nailer_fire"``) and ``nail`` (int or None). Transitions add
        ``from_state``, ``to_state``, ``reason`` and ``detail``; fires add ``press_s`` (s),
        ``attempt``, ``source`` and ``p_est_G`` (list of 3 floats, G, NED, m).
        """
        out: list[tuple[float, int, ExecutiveEvent]] = []
        for k, tr in enumerate(self.transitions):
            out.append(
                (
                    tr.t,
                    k,
                    {
                        "t": float(tr.t),
                        "type": EventType.TRANSITION,
                        "nail": tr.nail,
                        "from_state": tr.from_state.value,
                        "to_state": tr.to_state.value,
                        "reason": tr.reason.value,
                        "detail": tr.detail,
                    },
                )
            )
        base = len(out)
        for k, f in enumerate(self.fires):
            out.append(
                (
                    f.t,
                    base + k,
                    {
                        "t": float(f.t),
                        "type": EventType.FIRE,
                        "nail": int(f.nail),
                        "press_s": float(f.press_s),
                        "attempt": int(f.attempt),
                        "source": f.source.value,
                        "p_est_G": [float(x) for x in f.p_est_G],
                    },
                )
            )
        base = len(out)
        for k, ev in enumerate(self.nailer_fires):
            row: NailerFireEventDict = {
                "t": float(ev.t),
                "type": EventType.NAILER_FIRE,
                "nail": ev.nail,
            }
            out.append((ev.t, base + k, row))
        out.sort(key=lambda e: (e[0], e[1]))
        return [e[2] for e in out]
