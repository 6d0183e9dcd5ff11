"""An air shot (the gun fires with the tip not on the shingle) is never a nail and always a
safety violation: in nails.csv, summary.json, the terminal table, the run report and the
campaign tables and report.

The fire is forced: a world that, at t = 2 s of the take-off climb, records a fire for nail 1
(the nailgun's own record, as a misfire or a stuck trigger would leave it), the tip a metre and
more from anything. The flight is cut after 3 s (timed out), which is enough to score it.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import pandas as pd
import pytest
from rich.console import Console

import aeroroof.flight.simulated as simulated
from aeroroof.analysis.rundir import read_nails_csv, read_run_dir
from aeroroof.campaign.cli import finish_campaign
from aeroroof.campaign.runner import run_campaign
from aeroroof.campaign.spec import load_campaign
from aeroroof.config.loader import load_mission
from aeroroof.flight.record import summary_of, write_run
from aeroroof.flight.summary_table import run_tables
from aeroroof.report import write_report
from aeroroof.sim.world import SimWorld

FIRE_AT_S = 2.0
STOP_S = 3.0


class ForcedFireWorld(SimWorld):
    """A world whose gun fires once for nail 1 at FIRE_AT_S, wherever the tip is."""

    def step(self, setpoint=None) -> None:
        super().step(setpoint)
        if not self.nailgun.nails and self.t >= FIRE_AT_S:
            self.nailgun.fire(1)


@pytest.fixture
def forced(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(simulated, "SimWorld", ForcedFireWorld)
    short = functools.partial(simulated.simulate_mission, max_time_s=STOP_S)
    monkeypatch.setattr(simulated, "simulate_mission", short)


@pytest.fixture
def run(forced):
    return simulated.simulate_mission(load_mission(slope_deg=30.0, world="ideal"), seed=0)


def test_air_shot_is_not_deployed_and_is_a_violation(run) -> None:
    hit = run.result  # the executive never saw a fire: the world only recorded one
    assert hit.fires == ()
    n1 = run.nails[0]
    assert n1.air_shot and not n1.fired and n1.x_a is None and not n1.in_band
    assert not any(n.air_shot for n in run.nails[1:])
    s = summary_of(run)
    assert s["air_shots"] == 1 and s["nails_deployed"] == 0 and s["nails_in_band"] == 0
    assert s["safety_violations"] == 1 and s["crash"] is None
    per, tot = run_tables(s, run.nails)
    cells = list(per.columns[-1].cells)
    assert per.columns[-1].header == "air shot"
    assert "AIR SHOT" in str(cells[0]) and str(cells[1]) == "no"
    rows = dict(zip(tot.columns[0].cells, tot.columns[1].cells, strict=True))
    assert rows["air shots"] == "[red]1[/red]" and rows["safety violations"] == "[red]1[/red]"


def test_air_shot_in_the_run_directory_and_its_report(run, tmp_path: Path) -> None:
    out = tmp_path / "run"
    write_run(run, out, plots=False)
    header, row1 = (out / "nails.csv").read_text().splitlines()[:2]
    # air_shot, then issue 12's fire_confirmed (the simulated nailer reports fires)
    cols, cells = header.split(","), row1.split(",")
    assert cols[-2:] == ["air_shot", "fire_confirmed"] and cells[cols.index("air_shot")] == "true"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["air_shots"] == 1 and summary["safety_violations"] == 1
    back = read_run_dir(out)
    assert back.nails[0].air_shot and not back.nails[0].fired
    html = write_report(out).read_text()
    safety = html[html.index("<h2>Safety") :]
    assert '<tr class="bad"><td class="t">air shots</td><td>1</td>' in safety
    nails = html[html.index("Nails (roof frame R)") :]
    first = nails[nails.index("<tr", nails.index("</th>")) :].split("</tr>")[0]
    assert first.startswith('<tr class="bad">')


def test_older_nails_csv_without_the_column_reads_as_no_air_shot(tmp_path: Path) -> None:
    p = tmp_path / "nails.csv"
    p.write_text(
        "nail,x_d,y_d,fired,t_fire,x_a,y_a,e_h,e_v,above_shingle_line,below_tar_line\n"
        "1,0.2,0.3,false,,,,,,,\n"
    )
    (n,) = read_nails_csv(p)
    assert n.air_shot is False and n.fired is False


CAMPAIGN = """\
name: airshot
matrix:
  slope_deg: [30]
seeds: [0]
"""


def test_air_shot_in_the_campaign_tables_and_report(forced, tmp_path: Path) -> None:
    spec_file = tmp_path / "c.yaml"
    spec_file.write_text(CAMPAIGN)
    spec, mission = load_campaign(spec_file)
    out = tmp_path / "camp"
    records = run_campaign(spec, out, mission, workers=1)
    with (tmp_path / "console.txt").open("w") as f:
        finish_campaign(records, out, Console(file=f, width=200))
    stats = pd.read_csv(out / "group_stats.csv")
    assert stats["air_shots"].tolist() == [1]
    assert stats["safety_violations"].tolist() == [1]
    assert stats["crashes"].tolist() == [0] and stats["nails_deployed"].tolist() == [0]
    nails = pd.read_parquet(out / "results" / "nails.parquet")
    assert nails["air_shot"].tolist() == [True, False, False, False]
    html = (out / "report.html").read_text()
    assert "<th>air_shots</th>" in html and html.count('<tr class="bad">') >= 2
    assert "1 (a 1, c 0)" in (tmp_path / "console.txt").read_text()
