"""A simulated flight, end to end: plan -> executive over the MuJoCo world -> run directory.

:func:`simulate_mission` flies the bundled or a given mission with the nailing executive
against :class:`aeroroof.sim.backend.SimAutopilot` / :class:`SimNailer`, recording the true
state and the tool next to the executive's own telemetry. :func:`write_run` writes the run
directory (telemetry.parquet, events.jsonl, nails.csv, summary.json, mission.yaml, plan.json,
plots) that ``aeroroof report`` and the campaign tools read.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from aeroroof import __version__
from aeroroof.analysis.errors import NailHitR, NailResult, nail_results, summarize_errors
from aeroroof.config.loader import ConfigError
from aeroroof.config.models import MissionConfig
from aeroroof.config.sim import WindConfig
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.record import ExecutiveResult
from aeroroof.executive.states import MissionState
from aeroroof.guidance.export import plan_to_dict
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.interfaces import FlightMode, Setpoint, VehicleState

if TYPE_CHECKING:  # the simulator is imported where it flies, so write_run needs only the core
    from aeroroof.sim.backend import SimAutopilot
    from aeroroof.sim.world import SimWorld

__all__ = [
    "WIND_PRESETS",
    "Fault",
    "SimRun",
    "parse_wind",
    "simulate_mission",
    "write_run",
    "summary_of",
]

WIND_PRESETS: dict[str, WindConfig] = {
    "calm": WindConfig(),
    # Outdoor netted facility on a breezy day: 2.5 m/s mean from the north-west, gusty.
    "windy": WindConfig(
        mean_G_m_s=[-2.5 * math.cos(math.radians(315.0)), -2.5 * math.sin(math.radians(315.0)), 0],
        turbulence_std_m_s=0.7,
    ),
}
"""Named wind conditions for ``--wind``."""

TRUTH_COLUMNS = (
    "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw",
    "tip_compression", "tip_fx_r", "tip_fy_r", "tip_fz_r", "tip_xr", "tip_yr", "tip_zr",
    "tip_contact", "prop_clearance",
)  # fmt: skip
"""Columns the simulator adds to the executive's telemetry (truth, tool, clearance)."""

MAX_TIME_FACTOR = 3.0
"""A run is stopped after this many times the planned duration (plus retries) at most."""


def parse_wind(spec: str | None) -> WindConfig:
    """``calm``, ``windy`` or ``SPEED_M_S[,FROM_DEG[,TURB_M_S]]`` (wind blowing from FROM_DEG,
    clockwise from north, as weather reports give it) to a :class:`WindConfig`."""
    if spec is None:
        return WIND_PRESETS["calm"]
    if spec in WIND_PRESETS:
        return WIND_PRESETS[spec]
    parts = spec.split(",")
    try:
        nums = [float(p) for p in parts]
    except ValueError:
        nums = []
    if not 1 <= len(nums) <= 3 or nums[0] < 0 or (len(nums) == 3 and nums[2] < 0):
        raise ConfigError(
            f"--wind: got {spec!r}: expected 'calm', 'windy' or SPEED_M_S[,FROM_DEG[,TURB_M_S]] "
            "with SPEED >= 0 and TURB >= 0"
        )
    speed, from_deg = nums[0], (nums[1] if len(nums) > 1 else 0.0)
    turb = nums[2] if len(nums) > 2 else 0.0
    to = math.radians(from_deg + 180.0)  # the air moves towards the opposite direction
    return WindConfig(
        mean_G_m_s=[speed * math.cos(to), speed * math.sin(to), 0.0], turbulence_std_m_s=turb
    )


@dataclass(frozen=True)
class Fault:
    """A fault injected into the simulated world at sim time ``t_s`` (s).

    ``kind``: ``stuck_switch`` (limit switch reads pressed from t_s), ``estimate_loss``
    (motion capture lost for ``duration_s``), ``gust`` (wind of ``v_G`` m/s for
    ``duration_s``), ``low_battery`` (charge set to ``value`` at t_s).
    """

    kind: str
    t_s: float = 0.0
    duration_s: float = 0.0
    v_G: tuple[float, float, float] = (0.0, 0.0, 0.0)
    value: float = 0.0


class _RecordingAutopilot:
    """Delegates to a :class:`SimAutopilot` and samples the world's truth after each wait."""

    def __init__(
        self,
        inner: SimAutopilot,
        world: SimWorld,
        faults: Sequence[Fault],
        progress: Callable[[float], None] | None,
    ) -> None:
        self._inner, self._world, self._progress = inner, world, progress
        self._pending = sorted(
            (f for f in faults if f.kind == "low_battery"), key=lambda f: f.t_s, reverse=True
        )
        self.rows: list[tuple[float, ...]] = []
        self.times: list[float] = []
        self._record()

    def _record(self) -> None:
        w = self._world
        s = w.true_state()
        yaw, pitch, roll = (float(a) for a in s.euler)
        f, p = w.tip_force_R, w.p_tip_R
        self.times.append(w.t)
        self.rows.append(
            (
                *(float(v) for v in s.p_G),
                *(float(v) for v in s.v_G),
                roll,
                pitch,
                yaw,
                float(w.tip_compression_m),
                *(float(v) for v in f),
                *(float(v) for v in p),
                float(w.tip_in_contact),
                float(w.prop_clearance_m),
            )
        )

    # -- Autopilot protocol --------------------------------------------------------------
    def time_s(self) -> float:
        return self._inner.time_s()

    def wait_until(self, t_s: float) -> None:
        while self._pending and self._pending[-1].t_s <= t_s:
            self._world.set_battery_fraction(self._pending.pop().value)
        self._inner.wait_until(t_s)
        self._record()
        if self._progress is not None:
            self._progress(self._world.t)

    def state(self) -> VehicleState:
        return self._inner.state()

    def arm(self) -> bool:
        return self._inner.arm()

    def disarm(self) -> None:
        self._inner.disarm()

    def set_mode(self, mode: FlightMode) -> bool:
        return self._inner.set_mode(mode)

    def takeoff(self, altitude_m: float) -> bool:
        return self._inner.takeoff(altitude_m)

    def send_setpoint(self, sp: Setpoint) -> None:
        self._inner.send_setpoint(sp)


@dataclass
class SimRun:
    """Everything a flight produced, simulated or (with the simulator-only fields None) real.

    ``extra`` adds or overrides summary.json fields (a real flight's ``backend``, link URL,
    ...); ``extra_events`` are JSON-ready events (with ``t``) merged into events.jsonl.
    """

    mission: MissionConfig
    plan: MissionPlan
    result: ExecutiveResult
    telemetry: dict[str, np.ndarray]
    nails: list[NailResult]
    seed: int | None
    gains: str | None
    wind: WindConfig | None
    min_prop_clearance_m: float | None
    prop_strike: bool | None
    faults: tuple[Fault, ...] = ()
    extra: dict[str, Any] = field(default_factory=dict)
    extra_events: list[dict[str, Any]] = field(default_factory=list)

    @property
    def summary(self) -> dict[str, Any]:
        """summary.json contents."""
        return summary_of(self)


def _merge_truth(exec_cols: dict[str, np.ndarray], times: np.ndarray, rows: np.ndarray) -> None:
    """Add truth columns to the executive's telemetry, matched on the autopilot clock."""
    t = exec_cols["t"]
    k = np.clip(np.searchsorted(times, t - 1e-9), 0, len(times) - 1)
    for j, name in enumerate(TRUTH_COLUMNS):
        exec_cols[name] = rows[k, j]
    exec_cols["tip_contact"] = exec_cols["tip_contact"] > 0.5


def simulate_mission(
    mission: MissionConfig,
    seed: int = 0,
    gains: str = "set2",
    wind: WindConfig | None = None,
    exec_config: ExecutiveConfig | None = None,
    faults: Sequence[Fault] = (),
    progress: Callable[[float], None] | None = None,
    max_time_s: float | None = None,
    targets_R: np.ndarray | None = None,
) -> SimRun:
    """Fly ``mission`` in simulation with the nailing executive.

    Parameters
    ----------
    mission
        The mission; its plan is made here.
    seed
        Seeds sensor noise and turbulence: the same seed gives the same run.
    gains
        Controller gain set (``set1`` ArduPilot defaults, ``set2`` tuned).
    wind
        Wind condition (calm when None).
    exec_config
        Executive limits (defaults when None).
    faults
        Faults to inject.
    progress
        Called with the sim time (s) after every executive tick.
    max_time_s
        Give up after this sim time (s); default :data:`MAX_TIME_FACTOR` x planned duration.
    targets_R
        Where the nails should go, shape (N, 2) in R (m), when the commanded nail points of
        the mission differ from them (a bias-corrected test); errors are measured against
        these. Default: the mission's nail points.
    """
    from aeroroof.sim.backend import SimAutopilot, SimNailer
    from aeroroof.sim.world import SimWorld

    plan = plan_mission(mission)
    wind = wind or WIND_PRESETS["calm"]
    world = SimWorld(mission, seed=seed, gains=gains, wind=wind)
    for f in faults:
        if f.kind == "stuck_switch":
            if f.t_s > 0:
                raise ConfigError(
                    "stuck_switch faults start at t_s = 0 (switch stuck from power-on)"
                )
            world.inject_switch_stuck(True)
        elif f.kind == "estimate_loss":
            world.inject_estimate_loss(f.t_s, f.duration_s)
        elif f.kind == "gust":
            world.inject_gust(f.t_s, f.duration_s, np.asarray(f.v_G, float))
        elif f.kind != "low_battery":
            raise ConfigError(f"fault kind: got {f.kind!r}: expected stuck_switch, estimate_loss, "
                              "gust or low_battery")  # fmt: skip
    ap = _RecordingAutopilot(SimAutopilot(world), world, faults, progress)
    nailer = SimNailer(world, hold_s=mission.tool.fire_hold_s)
    cfg = exec_config or ExecutiveConfig()
    execu = NailingExecutive(plan, ap, nailer, cfg)
    limit = max_time_s if max_time_s is not None else MAX_TIME_FACTOR * plan.duration
    result = execu.run(limit)
    cols = result.telemetry_columns()
    _merge_truth(cols, np.asarray(ap.times), np.asarray(ap.rows))

    hits = []
    fires = sorted(result.nailer_fires, key=lambda e: e.t)
    for h in world.nails:
        nail = h.nail
        if nail is None and fires:
            nail = min(fires, key=lambda e: abs(e.t - h.t)).nail
        if nail is not None:
            hits.append(NailHitR(int(nail), float(h.t), float(h.p_R[0]), float(h.p_R[1])))
    targets = (
        np.asarray(targets_R, float)[:, :2]
        if targets_R is not None
        else np.array([w.p_nail_R[:2] for w in plan.windows])
    )
    if len(targets) != plan.nail_count:
        raise ConfigError(
            f"targets_R: got {len(targets)} points for {plan.nail_count} planned nails"
        )
    nails = nail_results(targets, hits, mission.shingle)
    return SimRun(
        mission=mission,
        plan=plan,
        result=result,
        telemetry=cols,
        nails=nails,
        seed=seed,
        gains=gains,
        wind=wind,
        min_prop_clearance_m=float(world.min_prop_clearance_m),
        prop_strike=bool(world.prop_strike),
        faults=tuple(faults),
    )


def summary_of(run: SimRun) -> dict[str, Any]:
    """The run's summary (summary.json): counts, errors, times, final state, provenance."""
    res = run.result
    attempted = sum(1 for n, k in res.attempts.items() if k > 0)
    deployed = sum(1 for n in run.nails if n.fired)
    t_first = next((tr.t for tr in res.transitions if tr.to_state is MissionState.APPROACH), None)
    t_ret = next((tr.t for tr in res.transitions if tr.to_state is MissionState.RETURN), res.t_end)
    per_nail = (
        (t_ret - (t_first - run.mission.guidance.hold_s)) / attempted
        if attempted and t_first is not None
        else math.nan
    )
    errs = summarize_errors(run.nails)
    return {
        "aeroroof_version": __version__,
        "mission": run.mission.name,
        "slope_deg": run.mission.roof.slope_deg,
        "seed": run.seed,
        "gains": run.gains,
        "wind": None if run.wind is None else run.wind.model_dump(mode="json"),
        "faults": [f.__dict__ for f in run.faults],
        "nails_planned": run.plan.nail_count,
        "nails_attempted": attempted,
        "nails_deployed": deployed,
        "nails_in_band": sum(1 for n in run.nails if n.in_band),
        "final_state": res.final_state.value,
        "exit_reason": res.exit_reason.value,
        "abort_reason": None if res.abort_reason is None else res.abort_reason.value,
        "landed": res.landed,
        "armed": res.armed,
        "flight_time_s": res.flight_time_s,
        "time_per_nail_s": per_nail,
        "planned_duration_s": run.plan.duration,
        "min_prop_clearance_m": run.min_prop_clearance_m,
        "prop_strike": run.prop_strike,
        "backend": "sim",
        **errs,
        **run.extra,
    }


def write_run(run: SimRun, out: Path, plots: bool = True) -> dict[str, Path]:
    """Write the run directory; returns the paths written by name."""
    from aeroroof.analysis.rundir import (
        json_ready,
        write_events_jsonl,
        write_nails_csv,
        write_telemetry_parquet,
    )

    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "telemetry": out / "telemetry.parquet",
        "events": out / "events.jsonl",
        "nails": out / "nails.csv",
        "summary": out / "summary.json",
        "mission": out / "mission.yaml",
        "plan": out / "plan.json",
    }
    write_telemetry_parquet(run.telemetry, paths["telemetry"])
    events = [{**e, "kind": e.get("type", "event")} for e in run.result.events()]
    events = sorted(events + list(run.extra_events), key=lambda e: e["t"])  # stable
    write_events_jsonl(events, paths["events"])
    write_nails_csv(run.nails, paths["nails"])
    paths["summary"].write_text(json.dumps(json_ready(summary_of(run)), indent=2) + "\n")
    paths["mission"].write_text(
        yaml.safe_dump(run.mission.model_dump(mode="json"), sort_keys=False)
    )
    paths["plan"].write_text(json.dumps(json_ready(plan_to_dict(run.plan)), indent=1) + "\n")
    if plots:
        from aeroroof.analysis.flight_plots import (
            plot_nails_on_shingle,
            plot_path_3d,
            plot_tracking,
        )

        how = "flown" if run.seed is None else f"gains {run.gains}, seed {run.seed}"
        title = f"{run.mission.name}: slope {run.mission.roof.slope_deg:g} deg, {how}"
        paths["tracking"] = out / "tracking.png"
        plot_tracking(run.telemetry, paths["tracking"], title=title)
        paths["nails_plot"] = out / "nails.png"
        plot_nails_on_shingle(run.mission, run.nails, paths["nails_plot"], title=title)
        paths["path3d"] = out / "path3d.png"
        plot_path_3d(run.mission, run.telemetry, paths["path3d"], run.nails)
    return paths
