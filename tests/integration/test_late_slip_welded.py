"""A slip seen past the press's point of no return does not open a welded tool's relay.

The relay is welded closed from before the first press (the ground cannot sense it). In every
press, once fewer than ``release_s`` remain before the tool would fire, the press's start
point is moved 5 cm in the roof plane: the plain slip check then sees a slip beyond its limit
at a moment when no release can beat the tool any more. Opening the relay there would leave a
welded tool to fire with the relay commanded open (an unsafe fire); with ``commit_late`` the
press goes on and the tool fires inside its window. The same flight with ``commit_late`` off is
the check that the injection does reach the slip check (it then fires unsafely). Lab world,
`aeroroof` gains, 20 deg (below the slip forecast's slope), a seed outside every tuning and
final-check range; the campaign's own fault draw is replaced by the welded relay.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aeroroof.campaign.flight import simulate_task
from aeroroof.executive import nailing
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.states import Reason
from aeroroof.flight.record import summary_of
from support.reliability_tasks import reliability_task

SEED, LABEL = 71040, "lab slope 20 aeroroof world"
WELD_AT_S = 1.0
JUMP_M = 0.05
#: seconds before the tool's hold completes (from the ground's view of the press) that the
#: jump comes: just past the point of no return (release_s = 0.25 s), and late in the press
BEFORE_FIRE_S = (0.24, 0.08)


def _fly(tmp: Path, monkeypatch: pytest.MonkeyPatch, commit_late: bool, before_s: float):
    orig = nailing.NailSteps._contact
    jumped: set[float] = set()

    def contact(self, t, st, switch, seg, tau):  # type: ignore[no-untyped-def]
        a = self.ledger.attempt
        if switch and a.press_t is not None and a.tip0_G is not None and a.press_t not in jumped:
            if t - a.press_t >= self.tool_hold_s - before_s:
                n = self.roof_n_G
                side = np.cross(n, [1.0, 0.0, 0.0])  # a direction in the roof plane
                a.tip0_G = a.tip0_G + JUMP_M * side / np.linalg.norm(side)
                jumped.add(a.press_t)
        return orig(self, t, st, switch, seg, tau)

    monkeypatch.setattr(nailing.NailSteps, "_contact", contact)
    task = reliability_task(SEED, LABEL, tmp, {"kind": "relay_stuck_closed", "t_s": WELD_AT_S})
    overrides = (task.get("executive") or {}) | {"slip_forecast": {"commit_late": commit_late}}
    run = simulate_task(task | {"executive": overrides})
    return run, jumped


@pytest.mark.slow
@pytest.mark.parametrize("before_s", BEFORE_FIRE_S)
def test_late_slip_presses_on_and_a_welded_tool_fires_inside_its_window(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, before_s: float
) -> None:
    assert before_s < ExecutiveConfig().slip_forecast.release_s  # past the point of no return
    run, jumped = _fly(tmp_path, monkeypatch, True, before_s)
    s = summary_of(run)
    late = [e for e in run.result.transitions if e.reason is Reason.LATE_SLIP]
    assert jumped and len(late) == len(jumped)
    assert all(e.t > WELD_AT_S for e in late)
    assert s["unsafe_fires"] == 0 and s["air_shots"] == 0
    assert not s["crashed"] and not s["strikes"]
    assert any(n.fired for n in run.nails)


@pytest.mark.slow
def test_without_commit_the_late_slip_opens_and_the_welded_tool_fires_unsafely(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    run, jumped = _fly(tmp_path, monkeypatch, False, BEFORE_FIRE_S[-1])
    s = summary_of(run)
    assert jumped
    assert not any(e.reason is Reason.LATE_SLIP for e in run.result.transitions)
    assert s["unsafe_fires"] >= 1
