"""A campaign's ``faults:`` axis: one fault per flight (or none), sampled from the seed.

The axis is a list of entries, each a fault kind (or ``none``) with a weight and parameter
ranges; per flight one entry is drawn by weight and its parameters uniformly within their
ranges. The draw is a pure function of the flight's seed and the axis itself
(``default_rng([seed, FAULT_AXIS_TAG, <hash of the axis>])``): a rerun, another worker
count or another flight count draws the same fault for the same seed, so the flight id
(condition, test, seed) still names one flight.

Example (YAML)::

    faults:
      - kind: none
        weight: 2
      - kind: motor_lost
        t_s: [4.0, 8.0]
        motor: [1, 8]
      - kind: gust
        t_s: [3.0, 9.0]
        duration_s: [1.0, 3.0]
        speed_m_s: [7.0, 12.0]     # horizontal, from a uniform direction

A range is ``[low, high]`` or one number. ``speed_m_s`` is only for ``gust`` (its ``v_G``),
``motor`` only for ``motor_lost``; ``t_s`` of a ``stuck_switch`` must be 0.
"""

from __future__ import annotations

import hashlib
import json
import math
from typing import Any

import numpy as np
from pydantic import Field, model_validator

from aeroroof.config.base import Frozen
from aeroroof.flight.faults import Fault, FaultKind

__all__ = ["FAULT_AXIS_TAG", "NO_FAULT", "FaultEntry", "fault_label", "sample_fault"]

FAULT_AXIS_TAG = 120_602
"""Fixed tag of the fault axis's generator."""

NO_FAULT = "none"
"""The entry (and the recorded kind) of a flight without a fault."""

Range = list[float] | float


def _bounds(r: Range | list[int] | int | None, name: str, kind: str) -> tuple[float, float] | None:
    if r is None:
        return None
    lo, hi = (float(r), float(r)) if isinstance(r, int | float) else (None, None)
    if lo is None:
        if not isinstance(r, list) or len(r) != 2:
            raise ValueError(f"faults[{kind}].{name}: got {r!r}: expected [low, high] or a number")
        lo, hi = float(r[0]), float(r[1])
    assert hi is not None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ValueError(f"faults[{kind}].{name}: got {r!r}: need finite low <= high")
    return lo, hi


class FaultEntry(Frozen):
    """One entry of the ``faults:`` axis."""

    kind: str = Field(
        ..., description=f"a fault kind ({', '.join(FaultKind)}) or '{NO_FAULT}' (no fault)"
    )
    weight: float = Field(1.0, gt=0.0, le=1e6, description="relative probability (-)")
    t_s: Range = Field(0.0, description="start time range (s, sim time)")
    duration_s: Range = Field(0.0, description="duration range (s), for bursts, losses, gusts")
    value: Range = Field(
        0.0,
        description="value range: battery fraction (low_battery), loss probability "
        "(mocap_dropout), largest delay in s (mocap_jitter), bounce time in s (switch_bounce)",
    )
    speed_m_s: Range | None = Field(
        None, description="gust: horizontal speed range (m/s) from a uniform direction"
    )
    motor: list[int] | int | None = Field(
        None, description="motor_lost: motor number range [low, high] (1..8, motor order)"
    )
    mode: list[str] | None = Field(
        None,
        description="pilot_mode_change: the modes the pilot may select, one drawn uniformly "
        "(FlightMode values, e.g. [LOITER, BRAKE, LAND, RTL])",
    )

    @model_validator(mode="after")
    def _check(self) -> FaultEntry:
        if self.kind != NO_FAULT and self.kind not in list(FaultKind):
            raise ValueError(
                f"faults kind: got {self.kind!r}: expected one of {', '.join(FaultKind)}, "
                f"{NO_FAULT}"
            )
        for name in ("t_s", "duration_s", "value", "speed_m_s"):
            b = _bounds(getattr(self, name), name, self.kind)
            if b is not None and b[0] < 0.0:
                raise ValueError(f"faults[{self.kind}].{name}: got {b[0]}: must be >= 0")
        if (self.speed_m_s is not None) != (self.kind == FaultKind.GUST):
            raise ValueError(f"faults[{self.kind}]: speed_m_s is for (and required by) gust")
        if (self.motor is not None) != (self.kind == FaultKind.MOTOR_LOST):
            raise ValueError(f"faults[{self.kind}]: motor is for (and required by) motor_lost")
        if (self.mode is not None) != (self.kind == FaultKind.PILOT_MODE_CHANGE):
            raise ValueError(
                f"faults[{self.kind}]: mode is for (and required by) pilot_mode_change"
            )
        if self.mode is not None:
            from aeroroof.flight.pilot import PILOT_MODES

            allowed = [x.value for x in PILOT_MODES]
            bad = [m for m in self.mode if m not in allowed]
            if not self.mode or bad:
                raise ValueError(
                    f"faults[pilot_mode_change].mode: got {self.mode!r}: give one or more of "
                    f"{', '.join(allowed)} (the modes a pilot takes from the radio)"
                )
        if self.kind == FaultKind.LOW_BATTERY:
            b = _bounds(self.value, "value", self.kind)
            if b is None or not 0.0 <= b[0] <= b[1] <= 1.0:
                raise ValueError(
                    f"faults[low_battery].value: got {self.value!r}: a charge fraction "
                    "range within [0, 1]"
                )
        timed = (FaultKind.ESTIMATE_LOSS, FaultKind.LINK_LOSS, FaultKind.GUST)
        if self.kind in timed:
            b = _bounds(self.duration_s, "duration_s", self.kind)
            if b is None or not b[1] > 0.0:
                raise ValueError(
                    f"faults[{self.kind}].duration_s: got {self.duration_s!r}: "
                    "must be > 0 s (how long it lasts)"
                )
        if self.motor is not None:
            lo, hi = _bounds(self.motor, "motor", self.kind) or (0.0, 0.0)
            if not (1 <= lo <= hi <= 8 and lo == int(lo) and hi == int(hi)):
                raise ValueError(f"faults[motor_lost].motor: got {self.motor!r}: need 1..8")
        if self.kind == FaultKind.STUCK_SWITCH and _bounds(self.t_s, "t_s", self.kind) != (0, 0):
            raise ValueError("faults[stuck_switch].t_s: must be 0 (stuck from power-on)")
        return self


def _axis_int(axis: list[FaultEntry]) -> int:
    text = json.dumps([e.model_dump(mode="json") for e in axis], sort_keys=True)
    return int(hashlib.sha256(text.encode()).hexdigest()[:15], 16)


def _uniform(rng: np.random.Generator, r: Range | None, kind: str, name: str) -> float:
    b = _bounds(r, name, kind)
    assert b is not None
    # one draw whatever the range, so the sequence of draws does not depend on the ranges
    u = float(rng.random())
    return b[0] + (b[1] - b[0]) * u


def sample_fault(axis: list[FaultEntry], seed: int) -> Fault | None:
    """Draw the fault of the flight with ``seed`` (None: no fault).

    Parameters
    ----------
    axis : list of FaultEntry
        The campaign's ``faults:`` (empty: no faults).
    seed : int
        The flight's seed.

    Returns
    -------
    Fault or None
        The drawn fault.
    """
    if not axis:
        return None
    rng = np.random.default_rng([seed, FAULT_AXIS_TAG, _axis_int(axis)])
    w = np.array([e.weight for e in axis], float)
    entry = axis[int(rng.choice(len(axis), p=w / w.sum()))]
    draws = {
        n: _uniform(rng, getattr(entry, n), entry.kind, n) for n in ("t_s", "duration_s", "value")
    }
    speed = 0.0 if entry.speed_m_s is None else _uniform(rng, entry.speed_m_s, entry.kind, "speed")
    heading = 2.0 * math.pi * float(rng.random())
    motor = 0
    if entry.motor is not None:
        lo, hi = _bounds(entry.motor, "motor", entry.kind) or (0.0, 0.0)
        motor = int(rng.integers(int(lo), int(hi) + 1))
    mode = "" if not entry.mode else entry.mode[int(rng.integers(len(entry.mode)))]
    if entry.kind == NO_FAULT:
        return None
    v_G = (
        (speed * math.cos(heading), speed * math.sin(heading), 0.0)
        if entry.kind == FaultKind.GUST
        else (0.0, 0.0, 0.0)
    )
    return Fault(
        kind=FaultKind(entry.kind),
        t_s=draws["t_s"],
        duration_s=draws["duration_s"],
        v_G=v_G,
        value=draws["value"],
        mode=mode,
        motor=motor,
    )


def fault_label(f: dict[str, Any] | None) -> str:
    """One line for a fault as a flight record holds it (``asdict(Fault)``; None: none)."""
    if f is None:
        return NO_FAULT
    kind = str(f["kind"])
    parts = [f"t {f['t_s']:.2f} s"]
    if f.get("duration_s"):
        parts.append(f"for {f['duration_s']:.2f} s")
    if kind == FaultKind.GUST:
        parts.append(f"{math.hypot(f['v_G'][0], f['v_G'][1]):.1f} m/s")
    if kind == FaultKind.MOTOR_LOST:
        parts.append(f"motor {f['motor']}")
    if kind == FaultKind.PILOT_MODE_CHANGE:
        parts.append(f"mode {f['mode']}")
    if kind in (FaultKind.LOW_BATTERY, FaultKind.MOCAP_DROPOUT, FaultKind.MOCAP_JITTER,
                FaultKind.SWITCH_BOUNCE):  # fmt: skip
        parts.append(f"value {f['value']:.3g}")
    return f"{kind} ({', '.join(parts)})"
