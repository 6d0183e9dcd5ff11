"""Fire confirmation (issue 12 item 2): with a nailer that reports fires, every fire the
interlock counts is confirmed by the report for its nail, or logged unconfirmed after
``fire_confirm_timeout_s``; nails.csv gains ``fire_confirmed`` and summary.json counts
``fires_unconfirmed``."""

from __future__ import annotations

import csv

from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.ledger import NailLedger
from aeroroof.executive.states import Reason
from aeroroof.guidance.plan import plan_mission
from aeroroof.interfaces import FireEvent
from aeroroof.sim.backend import SimAutopilot, SimNailer
from aeroroof.sim.world import SimWorld


def test_ledger_confirms_a_report_before_or_within_the_timeout_only() -> None:
    book = NailLedger((1, 2, 3))
    book.reported.add(1)
    book.await_confirmation(1, 10.0)  # reported before the count
    book.await_confirmation(2, 10.0)
    book.await_confirmation(3, 10.0)
    assert book.unconfirmed_now(9.0) == []
    book.reported.add(2)  # arrives within the timeout
    assert book.unconfirmed_now(9.5) == []
    assert book.unconfirmed_now(10.01) == [3]
    assert book.confirmed == {1: True, 2: True, 3: False}


class _SilentNailer(SimNailer):
    """A nailer that says it reports fires but never does (a lost report, a dead gun)."""

    reports_fires = True

    def poll_fired(self) -> list[FireEvent]:
        super().poll_fired()
        return []


def _fly(nailer_cls: type[SimNailer]) -> tuple[NailingExecutive, SimNailer]:
    m = load_mission(slope_deg=30.0, world="ideal")
    world = SimWorld(m, seed=2, gains="set2")
    nailer = nailer_cls(world, hold_s=m.tool.fire_hold_s)
    ex = NailingExecutive(plan_mission(m), SimAutopilot(world), nailer, ExecutiveConfig())
    ex.run(31.0)  # the first nail fires at about 29.8 s, its report comes within 0.5 s
    return ex, nailer


def test_silent_nailer_fires_are_unconfirmed_and_logged(tmp_path) -> None:
    ex, _ = _fly(_SilentNailer)
    r = ex.result()
    counted = {f.nail for f in r.fires}
    assert counted and r.fire_confirmed == dict.fromkeys(counted, False)
    logged = [tr.nail for tr in r.transitions if tr.reason is Reason.FIRE_UNCONFIRMED]
    assert sorted(logged) == sorted(counted)


def test_reporting_nailer_confirms_every_counted_fire() -> None:
    ex, _ = _fly(SimNailer)
    r = ex.result()
    assert r.fires and all(r.fire_confirmed[f.nail] for f in r.fires)
    assert not any(tr.reason is Reason.FIRE_UNCONFIRMED for tr in r.transitions)


def test_nails_csv_has_the_fire_confirmed_column(tmp_path) -> None:
    from aeroroof.analysis.errors import NailResult
    from aeroroof.analysis.rundir import write_nails_csv

    rows = [
        NailResult(1, 0.1, 0.2, True),
        NailResult(2, 0.3, 0.2, True),
        NailResult(3, 0.5, 0.2, False),
    ]
    p = write_nails_csv(rows, tmp_path / "nails.csv", {1: True, 2: False})
    got = list(csv.DictReader(p.open()))
    assert [g["fire_confirmed"] for g in got] == ["true", "false", ""]
