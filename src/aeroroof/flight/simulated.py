"""A simulated flight, end to end: plan -> executive over the MuJoCo world -> run record.

:func:`simulate_mission` flies a mission with the nailing executive (through
:func:`~aeroroof.flight.execute.run_executive`) against
:class:`aeroroof.sim.backend.SimAutopilot` / :class:`~aeroroof.sim.backend.SimNailer`,
injects the requested faults, records the true state and the tool next to the executive's own
telemetry and returns a :class:`~aeroroof.flight.record.RunRecord` with its
:class:`~aeroroof.flight.record.SimTruth`; :func:`~aeroroof.flight.record.write_run` writes it.
This is the only module of :mod:`aeroroof.flight` that imports the simulator (and MuJoCo).

Belief and truth (:mod:`aeroroof.sim.truth`): the plan is made from the mission file (the
belief); the world flies the true vehicle and scene it draws from the seed, and records each
nail in the TRUE roof frame. A nail is good or bad relative to the real shingle, which may lie
off where it was believed to be. So each hit is mapped into the believed roof frame keeping
its place on the real shingle, ``p_reported_R = T_S2R_believed (T_S2R_true)^-1 p_true_R``
(:func:`~aeroroof.sim.truth.believed_from_true_R`; shingle frames at the butt-left corner, in
their roof frames), and the unchanged analysis (:func:`~aeroroof.analysis.errors.nail_results`
against the believed nail points and shingle lines) then measures each error relative to the
real shingle: a nail at the real shingle's nail point scores zero, and a shingle laid 5 mm up
the slope from where it was believed, hit at the believed point, scores 5 mm low. The
telemetry's tool columns (``tip_xr`` ...) stay in the true roof frame.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from aeroroof.analysis.errors import NailHitR, nail_results, on_shingle
from aeroroof.autopilot_proxy import AutopilotProxy
from aeroroof.config.gain_files import read_press
from aeroroof.config.loader import ConfigError
from aeroroof.config.models import MissionConfig
from aeroroof.config.sim import BUNDLED_GAIN_SETS, GainSet, WindConfig
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.press_config import PressConfig
from aeroroof.executive.record import ExecutiveResult
from aeroroof.flight.execute import run_executive
from aeroroof.flight.faults import Fault
from aeroroof.flight.invariants import tip_on_deck
from aeroroof.flight.invariants_sim import flight_invariants
from aeroroof.flight.localised import localised_autopilot
from aeroroof.flight.pilot import pilot_mode, pilot_switches
from aeroroof.flight.record import Backend, RunRecord, SimTruth
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.interfaces import Autopilot, FlightMode, Nailer
from aeroroof.sim.backend import SimAutopilot, SimNailer
from aeroroof.sim.fault_schedule import TimedFault, inject_faults, link_faults_of
from aeroroof.sim.ground_link import GroundLinkAutopilot, LinkFaults
from aeroroof.sim.records import NailHit
from aeroroof.sim.rtl import stopping_offset
from aeroroof.sim.script_nailer import ScriptLinkNailer
from aeroroof.sim.truth import believed_from_true_R
from aeroroof.sim.world import SimWorld
from aeroroof.units import CM_PER_M

__all__ = ["TRUTH_COLUMNS", "simulate_mission", "with_gain_set_press"]

TRUTH_COLUMNS = (
    "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw",
    "tip_compression", "tip_fx_r", "tip_fy_r", "tip_fz_r", "tip_xr", "tip_yr", "tip_zr",
    "tip_contact", "prop_clearance",
)  # fmt: skip
"""Columns the simulator adds to the executive's telemetry (truth, tool, clearance)."""

_CLOCK_MATCH_S = 1e-9
"""A truth sample at most this much after a telemetry row's time still matches it (s)."""


class _RecordingAutopilot(AutopilotProxy):
    """Delegates to a :class:`SimAutopilot` and samples the world's truth after each wait.

    With ``full`` every sample keeps the truth row of :data:`TRUTH_COLUMNS` (merged into the
    telemetry); without, only what the invariants need: the physical relay and, where it is
    closed, whether the tip is on the deck (a campaign flight writes no telemetry, and the
    full row costs a sixth of a short flight's CPU).
    """

    def __init__(
        self,
        inner: Autopilot,
        world: SimWorld,
        timed: Sequence[TimedFault],
        progress: Callable[[float], None] | None,
        full: bool = True,
        pilot: Sequence[tuple[float, FlightMode]] = (),
    ) -> None:
        super().__init__(inner)
        self._world, self._progress = world, progress
        self._pending = sorted(timed, key=lambda f: f.t_s, reverse=True)
        self._pilot = sorted(pilot, reverse=True)
        self._full = full
        roof = world.true_mission.roof
        self._deck = (roof.deck_length_m, roof.deck_width_m)
        tg = world.true_mission.targets
        # a house of several planes: the tip is judged on the deck the world's readouts use
        # at each sample (aeroroof.sim.active_plane)
        self._per_sample_deck = tg is not None and len(tg.planes) > 1
        self.rows: list[tuple[float, ...]] = []
        self.times: list[float] = []
        self.relay_phys: list[bool] = []
        self.on_deck: list[bool] = []
        self._record()

    def _record(self) -> None:
        w = self._world
        closed = w.nailgun.relay_closed
        self.times.append(w.t)
        self.relay_phys.append(closed)
        if not self._full or self._per_sample_deck:
            on = True  # only read where the relay is closed
            if closed:
                p = w.readout.p_tip_R.reshape(1, 3)
                on = bool(
                    tip_on_deck(p, np.array([w.readout.tip_in_contact]), *self._deck_now())[0]
                )
            self.on_deck.append(on)
            if not self._full:
                return
        s = w.readout.true_state()
        yaw, pitch, roll = (float(a) for a in s.euler)
        f, p = w.readout.tip_force_R, w.readout.p_tip_R
        self.rows.append(
            (
                *(float(v) for v in s.p_G),
                *(float(v) for v in s.v_G),
                roll,
                pitch,
                yaw,
                float(w.readout.tip_compression_m),
                *(float(v) for v in f),
                *(float(v) for v in p),
                float(w.readout.tip_in_contact),
                float(w.readout.prop_clearance_m),
            )
        )

    def _deck_now(self) -> tuple[float, float]:
        """Extent (x_R, y_R) of the deck the world's readouts use now (m)."""
        if not self._per_sample_deck:
            return self._deck
        return self._world.readout.deck_extent_m

    def tip_on_deck(self) -> np.ndarray:
        """Whether the tip was on the deck at each sample (``on_deck``, or from the rows)."""
        if not self._full or self._per_sample_deck:
            return np.asarray(self.on_deck, bool)
        rows = np.asarray(self.rows, float).reshape(-1, len(TRUTH_COLUMNS))
        ix = {name: i for i, name in enumerate(TRUTH_COLUMNS)}
        p = rows[:, [ix["tip_xr"], ix["tip_yr"], ix["tip_zr"]]]
        return tip_on_deck(p, rows[:, ix["tip_contact"]] > 0.5, *self._deck)

    def _landing_point(self) -> np.ndarray:
        """Where a LAND taken now comes down, as the pilot judges it (true state, G, m).

        The vehicle's position, or, where the simulated LAND holds the stopping point
        (``sim.rtl.hold_stopping_point``, as ArduCopter's), that point: a pilot who sees the
        vehicle moving towards the deck does not land it there.
        """
        w = self._world
        st = w.readout.true_state()
        p = np.array(st.p_G, float)
        if w.mission.sim.rtl.hold_stopping_point:
            g = w.gains
            p[:2] += stopping_offset(
                np.asarray(st.v_G, float)[:2], g.PSC_POSXY_P, g.WPNAV_ACCEL / CM_PER_M,
                g.WPNAV_SPEED / CM_PER_M,
            )  # fmt: skip
        return p

    # -- Autopilot protocol (the rest, hover_throttle included: AutopilotProxy) ----------
    def wait_until(self, t_s: float) -> None:
        while self._pending and self._pending[-1].t_s <= t_s:
            self._pending.pop().apply()
        while self._pilot and self._pilot[-1][0] <= t_s:
            # As from the radio: the autopilot takes the mode, nobody asked the executive;
            # a pilot next to the roof takes RTL (climb first) rather than LAND over the deck.
            mode = self._pilot.pop()[1]
            self._inner.set_mode(pilot_mode(mode, self._landing_point(), self._world.true_mission))
        self._inner.wait_until(t_s)
        self._record()
        if self._progress is not None:
            self._progress(self._world.t)


def _merge_truth(exec_cols: dict[str, np.ndarray], times: np.ndarray, rows: np.ndarray) -> None:
    """Add truth columns to the executive's telemetry, matched on the autopilot clock."""
    t = exec_cols["t"]
    k = np.clip(np.searchsorted(times, t - _CLOCK_MATCH_S), 0, len(times) - 1)
    for j, name in enumerate(TRUTH_COLUMNS):
        exec_cols[name] = rows[k, j]
    exec_cols["tip_contact"] = exec_cols["tip_contact"] > 0.5


def _attributed(world: SimWorld, result: ExecutiveResult) -> list[tuple[int | None, NailHit]]:
    """Pair every shot of the world with its nail (its label, else the nearest fire's; None)."""
    out: list[tuple[int | None, NailHit]] = []
    fires = sorted(result.nailer_fires, key=lambda e: e.t)
    for h in world.nailgun.nails:
        nail = h.nail
        if nail is None and fires:
            nail = min(fires, key=lambda e: abs(e.t - h.t)).nail
        out.append((None if nail is None else int(nail), h))
    return out


def _nails_hit(
    world: SimWorld, result: ExecutiveResult, mission: MissionConfig
) -> tuple[list[NailHitR], list[int]]:
    """Where the world saw nails go, each attributed to its nail (else the nearest fire).

    The points are relative to the real shingle, written in the believed R (module docstring).
    Returns the good hits and the air shots: the nails of the fires with the tip off the deck
    or off the (real) shingle (one entry per such fire; -1 where no nail could be attributed).
    A misfire set no nail: that nail counts as not deployed (and is no air shot).
    """
    hits, air = [], []
    per_nail = None if mission.targets is None else mission.targets.nail_shingles()
    for nail, h in _attributed(world, result):
        if h.misfire:
            continue
        # a sortie: the nail's own shingle (each laid with the drawn error about its corner)
        target = None if per_nail is None or nail is None else per_nail[nail - 1]
        origin = None if target is None else target.origin_R_m
        p_R = believed_from_true_R(world.mission, world.truth, h.p_R, origin)
        x_R, y_R = float(p_R[0]), float(p_R[1])
        if not (h.in_contact and on_shingle(x_R, y_R, target or mission.shingle)):
            air.append(-1 if nail is None else nail)
        elif nail is not None:
            hits.append(NailHitR(nail, float(h.t), x_R, y_R))
    return hits, air


def _targets(plan: MissionPlan, targets_R: np.ndarray | None) -> np.ndarray:
    """Where the nails should go, shape (N, 2) in R (m)."""
    targets = (
        np.asarray(targets_R, float)[:, :2]
        if targets_R is not None
        else np.array([w.p_nail_R[:2] for w in plan.windows])
    )
    if len(targets) != plan.nail_count:
        raise ConfigError(
            f"targets_R: got {len(targets)} points for {plan.nail_count} planned nails"
        )
    return targets


def with_gain_set_press(config: ExecutiveConfig | None, gain_set: str) -> ExecutiveConfig | None:
    """Return the executive config with the press a gain set carries (``press:`` in its file).

    The gain set's press applies when the config's press is the default one (the paper's
    press along the plan); an explicit press in the config wins.
    """
    press = read_press(gain_set)
    if press is None:
        return config
    base = config or ExecutiveConfig()
    if base.press != PressConfig():
        return base
    return base.model_copy(update={"press": press})


def _gain_set(gains: GainSet | str) -> GainSet:
    try:
        return GainSet(gains)
    except ValueError:
        raise ConfigError(
            f"gains: got {gains!r}: expected one of {', '.join(BUNDLED_GAIN_SETS)}"
        ) from None


def simulate_mission(
    mission: MissionConfig,
    seed: int = 0,
    gains: GainSet | str = GainSet.SET2,
    wind: WindConfig | None = None,
    exec_config: ExecutiveConfig | None = None,
    faults: Sequence[Fault] = (),
    progress: Callable[[float], None] | None = None,
    max_time_s: float | None = None,
    targets_R: np.ndarray | None = None,
    link_faults: LinkFaults | None = None,
    truth_telemetry: bool = True,
    vision_stats: dict[str, float] | None = None,
) -> RunRecord:
    """Fly ``mission`` in simulation with the nailing executive.

    Parameters
    ----------
    mission
        The mission; its plan is made here.
    seed
        Seeds sensor noise and turbulence: the same seed gives the same run.
    gains
        Controller gain set (a :class:`~aeroroof.config.sim.GainSet` or its value).
    wind
        Wind condition; None: the mission's own ``sim.wind`` (its world's wind).
    exec_config
        Executive limits (defaults when None).
    faults
        Faults to inject.
    progress
        Called with the sim time (s) after every executive tick.
    max_time_s
        Give up after this sim time (s); default
        :data:`~aeroroof.flight.execute.MAX_TIME_FACTOR` x planned duration.
    targets_R
        Where the nails should go, shape (N, 2) in R (m), when the commanded nail points of
        the mission differ from them (a bias-corrected test); errors are measured against
        these. Default: the mission's nail points.
    link_faults
        Link outages, a time the ground process dies and the vehicle's GCS failsafe
        (:class:`~aeroroof.sim.ground_link.LinkFaults`); None: those of the ``link_loss``
        and ``ground_killed`` faults among ``faults``, or a perfect link, no failsafe, when
        there are none.
    truth_telemetry
        Add the truth columns (:data:`TRUTH_COLUMNS`) to the telemetry; False (a campaign
        flight, which writes no telemetry) samples only what the invariants need.
    vision_stats
        With ``sim.localisation`` vision or both, filled with the camera's frames, fixes,
        fixes used and the last aim offset (m); untouched otherwise.

    Returns
    -------
    RunRecord
        With ``backend`` sim and the :class:`~aeroroof.flight.record.SimTruth` section.
    """
    gain_set = _gain_set(gains)
    exec_config = with_gain_set_press(exec_config, gain_set.value)
    plan = plan_mission(mission)
    wind = mission.sim.wind if wind is None else wind
    world = SimWorld(mission, seed=seed, gains=gain_set, wind=wind)
    timed = inject_faults(world, faults)
    if link_faults is None:
        link_faults = link_faults_of(faults, mission.sim.rtl.fs_gcs_timeout_s)
    vehicle = SimAutopilot(world)
    link = GroundLinkAutopilot(vehicle, link_faults) if link_faults is not None else None
    pilot = pilot_switches(faults)
    ap = _RecordingAutopilot(link or vehicle, world, timed, progress, truth_telemetry, pilot)
    physical = SimNailer(world, hold_s=mission.tool.fire_hold_s)
    nailer: Nailer = physical
    if mission.sim.command.vehicle_script or link is not None:
        # The relay is the script's (a faulty link needs the protocol to mean anything).
        nailer = ScriptLinkNailer(vehicle, physical, link, mission.tool.fire_hold_s)
    loc = localised_autopilot(ap, world, mission, plan, seed)
    try:
        result = run_executive(plan, loc.autopilot, nailer, exec_config, max_time_s, loc.reaim)
    finally:
        loc.close()
    if vision_stats is not None:
        vision_stats.update(loc.stats)
    cols = result.telemetry_columns()
    if truth_telemetry:
        _merge_truth(cols, np.asarray(ap.times), np.asarray(ap.rows))
    hits, air = _nails_hit(world, result, mission)
    final = world.readout.true_state()
    invariants, unsafe = flight_invariants(
        world,
        plan,
        result,
        cols,
        (ap.times, ap.relay_phys, ap.tip_on_deck()),
        (float(final.euler[2]), float(final.euler[1])),
        len(air),
        (exec_config or ExecutiveConfig()).window_grace_s,
    )
    lines = None if mission.targets is None else mission.nail_lines_x_m()
    nails = nail_results(_targets(plan, targets_R), hits, mission.shingle, air, lines)
    truth = SimTruth(
        seed=seed,
        gains=gain_set,
        wind=wind,
        faults=tuple(faults),
        min_prop_clearance_m=float(world.readout.min_prop_clearance_m),
        prop_strike=bool(world.readout.prop_strike),
        truth=world.truth.as_dict(),
        misfires=tuple(n for n, h in _attributed(world, result) if h.misfire and n is not None),
        crash=world.crash,
        air_shots=len(air),
        invariants=invariants,
        unsafe_fire_reasons=tuple(unsafe),
    )
    return RunRecord(
        mission=mission,
        plan=plan,
        result=result,
        telemetry=cols,
        nails=nails,
        backend=Backend.SIM,
        sim=truth,
    )
