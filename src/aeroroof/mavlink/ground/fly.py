"""``aeroroof fly``: the nailing executive over MAVLink, recorded like ``aeroroof simulate``.

:func:`fly_mission` connects (:class:`~aeroroof.mavlink.gcs.MavlinkAutopilot`), picks the
nailer (relay through the autopilot, :class:`~aeroroof.mavlink.nailer.MavlinkNailer`, or on
the companion computer's GPIO, :class:`~aeroroof.hw.gpio_nailer.GpioNailer`), runs the
executive and returns a :class:`FlyRun`. :func:`write_fly_run` writes the same run directory
as ``aeroroof simulate`` (through :func:`aeroroof.runs.write_run`) plus the link's ``.tlog``
and its link events.

Where a nail went is not measured in flight: it is the estimated tooltip at the fire (vehicle
position and attitude from the autopilot's estimate, the tool geometry of the plan), projected
into the roof frame.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any

import numpy as np

from aeroroof.analysis.errors import NailHitR, NailResult, nail_results
from aeroroof.config.models import MissionConfig
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.record import ExecutiveResult
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.interfaces import Nailer
from aeroroof.mavlink.ground.autopilot import LinkEvent, MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.link.signing import SigningKey
from aeroroof.mavlink.link.url import LinkUrl

__all__ = ["FlyRun", "RelayKind", "fly_mission", "nail_hits_from_estimate", "write_fly_run"]

LINK_FIRE_HOLD_MARGIN_S = 0.3
"""Least time the relay is held beyond the tool's hold over a link (s, vehicle clock): the relay
command and the switch reading cross the link with latency, so the executive's count of the
press leads the nailgun's own by up to the round trip; without a margin a loaded link can end
the press before the gun's 0.5 s are complete (seen at 10x speed-up on a busy 2-core machine)."""
LINK_LATENCY_BUDGET_WALL_S = 0.05
"""Link round trip (wall s) the margin covers; on a vehicle clock running N x real time (a
simulator) that is N times as long in vehicle time, so the margin grows with the clock rate."""
RATE_WAIT_S = 2.0
"""Wall time to wait after connecting for the vehicle clock rate to be measured (s)."""
RATE_POLL_S = 0.05
"""Poll period while waiting for the clock rate (s, wall)."""


def link_fire_margin(ap: MavlinkAutopilot) -> float:
    """Relay hold margin (s, vehicle clock) for this link: the larger of
    :data:`LINK_FIRE_HOLD_MARGIN_S` and the clock rate times :data:`LINK_LATENCY_BUDGET_WALL_S`."""
    deadline = time.monotonic() + RATE_WAIT_S
    rate, known = ap.clock_rate()
    while not known and time.monotonic() < deadline:
        time.sleep(RATE_POLL_S)
        rate, known = ap.clock_rate()
    return max(LINK_FIRE_HOLD_MARGIN_S, rate * LINK_LATENCY_BUDGET_WALL_S)


TLOG_NAME = "link.tlog"
"""The link's record in the run directory."""
MAX_TIME_FACTOR = 3.0
"""Stop the executive after this many planned durations at most."""


class RelayKind(str, Enum):
    """Who drives the nailgun's trigger relay."""

    MAVLINK = "mavlink"
    """The autopilot (MAV_CMD_DO_SET_RELAY); the switch comes back as NAILSW."""
    GPIO = "gpio"
    """The companion computer's GPIO (libgpiod)."""


@dataclass
class FlyRun:
    """A flight over MAVLink: the executive's result and what the link recorded."""

    mission: MissionConfig
    plan: MissionPlan
    result: ExecutiveResult
    nails: list[NailResult]
    link_events: list[LinkEvent]
    url: str
    tlog_path: Path | None
    relay: RelayKind
    signed: bool
    extra: dict[str, Any] = field(default_factory=dict)


def nail_hits_from_estimate(result: ExecutiveResult, plan: MissionPlan) -> list[NailHitR]:
    """Estimated tooltip in R at each counted fire (m), from the telemetry row of the fire."""
    cols = result.telemetry_columns()
    t = cols["t"]
    T_G2R = plan.T_R2G.inverse()
    hits = []
    for f in result.fires:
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
) -> FlyRun:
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
        Executive time limit on the vehicle clock (s); default 3 x the planned duration.
    """
    plan = plan_mission(mission)
    ap = MavlinkAutopilot(url, gcs, signing_key, tlog_path).connect()
    try:
        if relay is RelayKind.GPIO:
            if gpio_nailer is None:
                raise ValueError("relay gpio needs a gpio_nailer")
            nailer: Nailer = gpio_nailer
            ap.on_link_lost(lambda: gpio_nailer.set_relay(False))
        else:
            nailer = MavlinkNailer(ap)
        cfg = exec_config or ExecutiveConfig(fire_hold_margin_s=link_fire_margin(ap))
        execu = NailingExecutive(plan, ap, nailer, cfg)
        limit = max_time_s if max_time_s is not None else MAX_TIME_FACTOR * plan.duration
        result = execu.run(limit)
    finally:
        ap.close()
    targets = np.array([w.p_nail_R[:2] for w in plan.windows])
    nails = nail_results(targets, nail_hits_from_estimate(result, plan), mission.shingle)
    return FlyRun(
        mission=mission,
        plan=plan,
        result=result,
        nails=nails,
        link_events=list(ap.events),
        url=str(ap.url),
        tlog_path=ap.tlog.path if ap.tlog is not None else None,
        relay=relay,
        signed=signing_key is not None,
    )


def write_fly_run(run: FlyRun, out: Path, plots: bool = True) -> dict[str, Path]:
    """Write the run directory of ``aeroroof simulate`` for a flight, plus the link records.

    The simulator-only summary fields (seed, gains, wind, propeller clearance) are null; the
    summary adds ``backend``, ``connect``, ``relay``, ``signed`` and ``tlog``; events.jsonl
    adds the link events (``type`` ``link``, vehicle clock ``t``).
    """
    from aeroroof.runs import SimRun, write_run

    link_events = [
        {"t": e.vehicle_s, "type": "link", "kind": e.kind, "nail": None, **asdict(e)}
        for e in run.link_events
    ]
    as_run = SimRun(
        mission=run.mission,
        plan=run.plan,
        result=run.result,
        telemetry=run.result.telemetry_columns(),
        nails=run.nails,
        seed=None,
        gains=None,
        wind=None,
        min_prop_clearance_m=None,
        prop_strike=None,
        extra={
            "backend": "mavlink",
            "connect": run.url,
            "relay": run.relay.value,
            "signed": run.signed,
            "tlog": TLOG_NAME if run.tlog_path is not None else None,
        },
        extra_events=link_events,
    )
    paths = write_run(as_run, out, plots=plots)
    if run.tlog_path is not None:
        paths["tlog"] = run.tlog_path
    return paths
