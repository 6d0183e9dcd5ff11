"""``aeroroof fly``: the nailing executive over MAVLink, recorded like ``aeroroof simulate``.

:func:`fly_mission` connects
(:class:`~aeroroof.mavlink.ground.autopilot.MavlinkAutopilot`), picks the nailer (relay
through the autopilot, :class:`~aeroroof.mavlink.ground.nailer.MavlinkNailer`, or on the
companion computer's GPIO, :class:`~aeroroof.hw.gpio_nailer.GpioNailer`), runs the
executive (:func:`aeroroof.flight.execute.run_executive`, as ``aeroroof simulate`` does) and
returns a :class:`~aeroroof.flight.record.RunRecord` with the link's section
(:class:`~aeroroof.flight.record.LinkInfo`). :func:`aeroroof.flight.record.write_run` writes
the same run directory as for ``aeroroof simulate``; the simulator's fields are null, the link's
``.tlog`` and its events are added.

Where a nail went is not measured in flight: it is the estimated tooltip at the fire (vehicle
position and attitude from the autopilot's estimate, the tool geometry of the plan), projected
into the roof frame.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from aeroroof.analysis.errors import NailHitR, nail_results
from aeroroof.config.errors import ConfigError
from aeroroof.config.models import MissionConfig
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.press_config import PressConfig
from aeroroof.executive.record import ExecutiveResult
from aeroroof.flight.execute import run_executive
from aeroroof.flight.record import Backend, LinkInfo, RelayKind, RunRecord
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.interfaces import Nailer
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.ground.preflight import (
    PreflightFailedError,
    PreflightOptions,
    measured_clock_rate,
    run_preflight,
)
from aeroroof.mavlink.link.signing import SigningKey
from aeroroof.mavlink.link.url import LinkUrl

__all__ = ["fly_mission", "nail_hits_from_estimate"]

LINK_FIRE_HOLD_MARGIN_S = 0.3
"""Least time the relay is held beyond the tool's hold over a link (s, vehicle clock): the relay
command and the switch reading cross the link with latency, so the executive's count of the
press leads the nailgun's own by up to the round trip; without a margin a loaded link can end
the press before the gun's 0.5 s are complete (seen at 10x speed-up on a busy 2-core machine)."""
LINK_LATENCY_BUDGET_WALL_S = 0.05
"""Link round trip (wall s) the margin covers; on a vehicle clock running N x real time (a
simulator) that is N times as long in vehicle time, so the margin grows with the clock rate."""


def link_fire_margin(ap: MavlinkAutopilot) -> float:
    """Return the relay hold margin for this link (s, vehicle clock).

    It is the larger of :data:`LINK_FIRE_HOLD_MARGIN_S` and the clock rate times
    :data:`LINK_LATENCY_BUDGET_WALL_S`; the rate is waited for up to
    :data:`~aeroroof.mavlink.ground.preflight.RATE_WAIT_S` (s,
    wall) after connecting, and taken as 1 if still not measured.
    """
    rate = measured_clock_rate(ap)
    return max(LINK_FIRE_HOLD_MARGIN_S, rate * LINK_LATENCY_BUDGET_WALL_S)


CLOCK_RATE_TOLERANCE = 0.05
"""A measured vehicle clock rate this much (fraction) above the fastest allowed one is taken
as the fastest: the rate is estimated from a few seconds of telemetry and jitters."""


def _checked_margin(ap: MavlinkAutopilot) -> float:
    margin = link_fire_margin(ap)
    most = ExecutiveConfig.model_fields["fire_hold_margin_s"].metadata
    limit = next(m.le for m in most if getattr(m, "le", None) is not None)
    if margin <= limit * (1.0 + CLOCK_RATE_TOLERANCE):
        return min(margin, limit)  # the measured rate jitters around the vehicle's setting
    rate, _ = ap.clock_rate()
    raise ConfigError(
        f"--connect {ap.url}: the vehicle's clock runs {rate:.3g} x real time, so the relay "
        f"hold margin for the link's latency would be {margin:.3g} s (vehicle time), more "
        f"than the {limit:g} s allowed; run the vehicle at most "
        f"{limit / LINK_LATENCY_BUDGET_WALL_S:.3g} x real time (sitl --speedup)"
    )


def nail_hits_from_estimate(result: ExecutiveResult, plan: MissionPlan) -> list[NailHitR]:
    """Estimated tooltip in R at each counted fire (m), from the telemetry row of the fire."""
    cols = result.telemetry_columns()
    t = cols["t"]
    T_G2R = plan.T_R2G.inverse()
    windows = {w.nail: w for w in plan.windows}
    hits = []
    for f in result.fires:
        if plan.multi and int(f.nail) in windows:  # each nail in the R of its own plane
            T_G2R = plan.planes[windows[int(f.nail)].plane].T_R2G.inverse()
        k = int(np.clip(np.searchsorted(t, f.t), 0, len(t) - 1))
        euler = (cols["est_yaw"][k], cols["est_pitch"][k], cols["est_roll"][k])
        p_G = np.array([cols["est_x"][k], cols["est_y"][k], cols["est_z"][k]])
        tip_R = T_G2R @ (p_G + matrix_from_euler_zyx(*euler) @ plan.p_tip_V)
        hits.append(NailHitR(int(f.nail), float(f.t), float(tip_R[0]), float(tip_R[1])))
    return hits


def fly_mission(
    mission: MissionConfig,
    url: str | LinkUrl,
    gcs: GcsConfig | None = None,
    signing_key: SigningKey | None = None,
    relay: RelayKind = RelayKind.MAVLINK,
    gpio_nailer: Nailer | None = None,
    exec_config: ExecutiveConfig | None = None,
    tlog_path: Path | None = None,
    max_time_s: float | None = None,
    preflight: PreflightOptions | None = None,
    press: PressConfig | None = None,
    camera_stats: dict[str, float] | None = None,
) -> RunRecord:
    """Fly ``mission`` with the executive against the vehicle at ``url``.

    Parameters
    ----------
    mission
        The mission (planned here).
    url
        Vehicle link (``udpout:HOST:PORT``, ``tcp:HOST:PORT``, ``serial:/dev/ttyACM0:115200``).
    gcs
        Link parameters (system id, rates, link-loss policy).
    signing_key
        MAVLink2 signing key (never logged).
    relay
        Who drives the trigger relay; with :attr:`RelayKind.GPIO` pass ``gpio_nailer``.
    gpio_nailer
        The companion computer's nailer (opened by the caller, who also closes it).
    exec_config
        Executive limits; by default the relay is held :func:`link_fire_margin` beyond the
        tool's hold time.
    tlog_path
        Where the link's ``.tlog`` goes.
    max_time_s
        Executive time limit on the vehicle clock (s); default
        :data:`~aeroroof.flight.execute.MAX_TIME_FACTOR` x the planned duration.
    preflight
        The pre-flight checks run after connecting and before the executive may arm
        (:func:`~aeroroof.mavlink.ground.preflight.run_preflight`); default: no gain file, the
        executive's take-off battery, the vehicle script required (its TEST pulse is the
        function test; skipped with the GPIO relay, which is not the script's).
    press
        The press of the gain set flown (``press:`` of its file, as ``aeroroof simulate``
        takes it): with mode thrust the executive presses through SET_ATTITUDE_TARGET
        (:meth:`MavlinkAutopilot.hover_throttle` reads MOT_THST_HOVER); None: the plan's press
        (or ``exec_config``'s).
    camera_stats
        With ``mission.sim.localisation`` vision or both, filled with the pre-flight check's
        fixes and rate (``check_*``) and the flight's (fixes received, with a pose, used, rate;
        :mod:`aeroroof.mavlink.ground.camera_fixes`); untouched otherwise.

    Returns
    -------
    RunRecord
        With ``backend`` mavlink, no simulator section and the link's section; its telemetry
        is the executive's.

    Raises
    ------
    PreflightFailedError
        A pre-flight check failed; the vehicle was not armed.
    ConfigError
        Vision or both asked for and the vehicle's camera fixes do not arrive at the rate
        (:func:`~aeroroof.mavlink.ground.camera_fixes.check_camera_fixes`); not armed.
    """
    plan = plan_mission(mission)
    loc = mission.sim.localisation
    ap = MavlinkAutopilot(url, gcs, signing_key, tlog_path).connect()
    try:
        if relay is RelayKind.GPIO:
            if gpio_nailer is None:
                raise ValueError("relay gpio needs a gpio_nailer")
            nailer: Nailer = gpio_nailer
            ap.on_link_lost(lambda: gpio_nailer.set_relay(False))
        else:
            nailer = MavlinkNailer(ap)
        cfg = exec_config or ExecutiveConfig(fire_hold_margin_s=_checked_margin(ap))
        if press is not None and cfg.press == PressConfig():
            cfg = cfg.model_copy(update={"press": press})  # an explicit press wins
        opts = preflight or PreflightOptions(min_battery_fraction=cfg.takeoff_battery_fraction)
        if loc.uses_gnss:  # a roof has no motion capture: the estimate is the vehicle's EKF
            opts = replace(opts, mocap=False)
        script = nailer if isinstance(nailer, MavlinkNailer) else None
        checks = run_preflight(ap, opts, script)
        if not all(c.passed for c in checks):
            raise PreflightFailedError(checks)
        source = None
        if loc.uses_camera:  # last: a simulated camera's renders slow a sitl's clock
            from aeroroof.mavlink.ground.camera_fixes import LinkFixSource, check_camera_fixes

            source = LinkFixSource(ap, loc.vision)
            checked = check_camera_fixes(ap, source, f"--localisation {loc.mode}")
        if source is None:
            result = run_executive(plan, ap, nailer, cfg, max_time_s)
        else:
            from aeroroof.mavlink.ground.camera_fixes import ground_reaim

            reaim = ground_reaim(ap, source, mission, plan)
            try:
                result = run_executive(plan, reaim, nailer, cfg, max_time_s, reaim)
            finally:
                source.wanted = False
            if camera_stats is not None:
                flown, _ = source.snapshot()
                camera_stats.update({f"check_{k}": v for k, v in checked.items()})
                camera_stats.update(flown)
                camera_stats["used"] = float(sum(1 for e in reaim.log if e[2]))
                camera_stats["aim_m"] = float(np.linalg.norm(reaim.applied))
    finally:
        ap.close()
    targets = np.array([w.p_nail_R[:2] for w in plan.windows])
    lines = None if mission.targets is None else mission.nail_lines_x_m()  # a sortie's own
    nails = nail_results(targets, nail_hits_from_estimate(result, plan), mission.shingle, (), lines)
    link = LinkInfo(
        connect=str(ap.url),
        relay=relay,
        signed=signing_key is not None,
        tlog_path=ap.tlog.path if ap.tlog is not None else None,
        events=tuple(ap.events),
    )
    return RunRecord(
        mission=mission,
        plan=plan,
        result=result,
        telemetry=result.telemetry_columns(),
        nails=nails,
        backend=Backend.MAVLINK,
        link=link,
    )
