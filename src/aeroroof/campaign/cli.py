"""``aeroroof campaign``: run a campaign and write its tables, statistics and plots."""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
from rich.table import Table

from aeroroof.cliargs import (
    LOCALISATION_HELP,
    WORLD_HELP,
    localisation_mode,
    nonnegative_int,
    world_name,
)
from aeroroof.config.loader import ConfigError
from aeroroof.units import CM_PER_M

if TYPE_CHECKING:
    from aeroroof.campaign.records import FlightRecord

__all__ = ["add_campaign_parser", "finish_campaign"]


def add_campaign_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``aeroroof campaign``."""
    p = sub.add_parser(
        "campaign",
        help="run many simulated flights (an experiment design) and analyse them",
        description=(
            "Run a campaign: the full matrix of its conditions (slope, gain set, wind, mount "
            "angle, guidance overrides) times its seeds, flown as single tests or with the "
            "paper's bias correction (first test, then the nail setpoints shifted by the mean "
            "vertical error, then a second test; more iterations make it run-to-run). Flights "
            "run in a local process pool on all cores, or on Ray with --ray. Rerunning with the "
            "same DIR continues a campaign that was stopped (only the same campaign: its hash "
            "must match); a campaign with a condition that cannot be flown writes nothing. "
            "Writes DIR/results/{flights,nails,summaries}.parquet, DIR/group_stats.csv and plots "
            "in DIR/plots/."
        ),
    )
    p.add_argument("campaign", nargs="?", type=Path, help="campaign YAML file")
    p.add_argument(
        "--builtin",
        metavar="NAME",
        help="a bundled campaign: smoke (8 flights), paper-test-sets or reliability (short "
        "fault-injected flights and their safety invariants)",
    )
    p.add_argument("-o", "--output", type=Path, required=True, metavar="DIR", help="campaign dir")
    p.add_argument(
        "--flights",
        type=_flight_count,
        metavar="N",
        help="fly exactly N flights (seeds 0..N-1) instead of the campaign's 'flights:' count "
        "(campaigns with one, e.g. --builtin reliability: default 10000)",
    )
    p.add_argument("--workers", type=nonnegative_int, help="worker processes (default: all cores)")
    p.add_argument(
        "--world",
        type=world_name,
        action="append",
        metavar="WORLD",
        help=f"{WORLD_HELP}; replaces the campaign's matrix.world axis (give it more than once "
        "for several worlds; default: the campaign file's axis, which defaults to lab)",
    )
    p.add_argument(
        "--localisation",
        type=localisation_mode,
        action="append",
        metavar="MODE",
        help=f"{LOCALISATION_HELP}; replaces the campaign's matrix.localisation axis (give it "
        "more than once for several; default: the campaign file's axis, which defaults to mocap)",
    )
    p.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="run on Ray: 'local' starts a local cluster, else the address of a running one",
    )
    p.set_defaults(func=_cmd_campaign)


def _flight_count(text: str) -> int:
    """Parse ``--flights``: a whole number >= 1."""
    n = nonnegative_int(text)
    if n < 1:
        raise argparse.ArgumentTypeError(f"got {n}: must be at least 1")
    return n


def _cmd_campaign(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.campaign.runner import run_campaign
    from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path, load_campaign

    if (args.campaign is None) == (args.builtin is None):
        raise ConfigError("give a campaign file or --builtin NAME (exactly one)")
    if args.builtin is not None:
        spec = builtin_campaign(args.builtin)
        mission_path = builtin_mission_path(spec)
    else:
        spec, mission_path = load_campaign(args.campaign)
    flights = getattr(args, "flights", None)
    if flights is not None:
        if spec.flights is None:
            raise ConfigError(
                f"--flights: got {flights}: campaign '{spec.name}' has no 'flights:' count "
                "(it crosses its matrix with its seeds); set repetitions in its file instead"
            )
        spec = spec.model_copy(update={"flights": flights})
    if args.world:
        worlds = list(dict.fromkeys(args.world))  # in the order given, once each
        matrix = spec.matrix.model_copy(update={"world": worlds})
        spec = spec.model_copy(update={"matrix": matrix})
    localisation = getattr(args, "localisation", None)
    if localisation:
        modes = list(dict.fromkeys(localisation))
        matrix = spec.matrix.model_copy(update={"localisation": modes})
        spec = spec.model_copy(update={"matrix": matrix})
    if any(m != "mocap" for m in spec.matrix.localisation) and _is_sortie(mission_path):
        modes = ", ".join(str(m) for m in spec.matrix.localisation)
        raise ConfigError(
            f"localisation: got {modes} for the sortie file {mission_path}: sorties fly with "
            "mocap only (the camera's scene models one shingle on one deck)"
        )
    backend = "local pool" if args.ray is None else f"Ray ({args.ray})"
    console.print(
        f"campaign '{spec.name}': {spec.flight_count} flights "
        f"({len(spec.conditions())} conditions x {len(spec.seed_list)} seeds x "
        f"{spec.stages} tests) on {backend}"
    )
    with Progress(
        TextColumn("[bold]flights"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=console,
    ) as bar:
        task = bar.add_task("flights", total=spec.flight_count)

        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        records = run_campaign(spec, args.output, mission_path, args.workers, args.ray, progress)
    finish_campaign(records, args.output, console)
    return 0


def _is_sortie(mission_path: Any) -> bool:
    """Whether the campaign's mission file is a sortie (a mission with ``targets``)."""
    from aeroroof.config.loader import load_mission

    return mission_path is not None and load_mission(mission_path).targets is not None


def _unsafe_cell(r: Any) -> str:
    """Safety violations of a group, red when any (air shots a, crashes c)."""
    n = r["safety_violations"]
    if not math.isfinite(n) or n == 0:
        return "0"
    return f"[red]{int(n)} (a {int(r['air_shots'])}, c {int(r['crashes'])})[/red]"


def finish_campaign(
    records: Mapping[str, FlightRecord], out: Path, console: Console | None = None
) -> None:
    """Tables, statistics, plots, the report and the summary table of a finished campaign.

    Parameters
    ----------
    records : mapping of str to FlightRecord
        Every flight's record by flight id (:func:`aeroroof.campaign.runner.run_campaign`).
    out : Path
        The campaign folder: ``results/``, ``group_stats.csv``, ``plots/`` and
        ``report.html`` are written there.
    console : Console, optional
        Where the summary table goes; None prints nothing.
    """
    from aeroroof.campaign.analysis import group_stats
    from aeroroof.campaign.store import ResultTable, tables_from_records, write_tables

    tables = tables_from_records(records)
    paths = write_tables(tables, out)
    stats = group_stats(tables[ResultTable.NAILS], summaries=tables[ResultTable.SUMMARIES])
    stats.to_csv(out / "group_stats.csv", index=False)
    from aeroroof.campaign.reliability import reliability_line, write_reliability
    from aeroroof.campaign.report import write_campaign_report

    reliability = write_reliability(records, out)  # before the report, which shows it
    report = write_campaign_report(out)  # also draws the plots into out/plots
    plots = sorted((out / "plots").glob("*.png"))
    if console is None:
        return
    t = Table(title="per condition and test (errors in cm, fired nails)")
    t.add_column("condition", no_wrap=True)
    for col in ("test", "flights", "deployed", "in band", "e_h med", "e_v med", "e_v bias",
                "e_v IQR", "unsafe"):  # fmt: skip
        t.add_column(col, justify="right", no_wrap=True)
    labels = tables[ResultTable.FLIGHTS].groupby("condition_key")["condition"].first()

    def cm(x: float) -> str:
        return "" if not math.isfinite(x) else f"{x * CM_PER_M:+.1f}"

    for _, r in stats.iterrows():
        t.add_row(
            labels[r["condition_key"]], str(r["stage"]),
            str(r["flights"]), f"{r['deployment_rate']:.0%}", f"{r['within_band_rate']:.0%}",
            cm(r["e_h_median"]), cm(r["e_v_median"]), cm(r["e_v_bias"]), cm(r["e_v_iqr"]),
            _unsafe_cell(r),
        )  # fmt: skip
    console.print(t)
    console.print("unsafe: safety violations (air shots a, crashes c) per condition and test")
    console.print("tables: " + ", ".join(str(p) for p in paths.values()))
    console.print("plots: " + ", ".join(str(p) for p in plots))
    console.print(f"report: {report}")
    console.print(f"safety ({out / 'reliability.md'}): {reliability_line(reliability)}")
