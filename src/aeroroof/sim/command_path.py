"""The simulated MAVLink link between the executive and the autopilot in GUIDED.

:class:`SetpointUplink` is the ground station and the uplink: the executive hands it setpoints
(at its own rate); at ``stream_hz`` slots, each late by an exponential send jitter, it sends
the latest one as a SET_POSITION_TARGET_LOCAL_NED stamped with the executive tick it was made
for (time_boot_ms, whole ms). Each message is lost with ``loss_probability`` or arrives after a
latency drawn from a shifted gamma distribution; the link is a FIFO, so a message never arrives
before the one sent ahead of it (a late one delays those behind it: 802.11 retries and a serial
UART are head-of-line blocking). The vehicle (:class:`~aeroroof.sim.backend.SimAutopilot`)
takes the arrivals at its controller ticks and turns them into GUIDED targets
(:func:`target_of`) that it advances every tick as ArduCopter does
(:mod:`aeroroof.guidance.guided_target`).

:class:`TelemetryDownlink` is the way back: at ``telemetry_hz`` (on the vehicle's tick grid)
a snapshot of the estimate (LOCAL_POSITION_NED and ATTITUDE) leaves with its own latency, and
the executive sees the newest that has arrived.

All randomness comes from ``np.random.default_rng([seed, COMMAND_RNG_TAG])`` (split into one
stream per direction), never from the world's noise block, and only when the link is on.
Parameters: :class:`~aeroroof.config.sim_command.CommandConfig`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, fields

import numpy as np

from aeroroof.config.sim_command import CommandConfig, TargetTime
from aeroroof.guidance.guided_target import GuidedTarget, reference_time
from aeroroof.interfaces import FlightMode, Setpoint, VehicleState
from aeroroof.units import MS_PER_S

_STATE_FIELDS = (
    "t", "p_G", "v_G", "euler", "omega_V", "armed", "landed", "position_healthy",
    "battery_fraction", "mode", "crashed",
)  # fmt: skip
"""The fields :meth:`TelemetryDownlink.state` builds a VehicleState from, in order."""
if tuple(f.name for f in fields(VehicleState)) != _STATE_FIELDS:  # a new field must be passed on
    raise ImportError("VehicleState's fields changed: update TelemetryDownlink.state")

__all__ = [
    "COMMAND_RNG_TAG",
    "CommandLink",
    "LatencyModel",
    "SetpointMessage",
    "SetpointUplink",
    "TelemetryDownlink",
    "target_of",
]

COMMAND_RNG_TAG = 0x636D
"""Second word of the link's seed sequence ``[seed, tag]`` ("cm", command)."""
_TIME_EPS_S = 1e-9
"""Clock comparisons tolerate this much rounding (s)."""


_GAMMA_SHAPE_NORMAL = 1e4
"""Above this shape the gamma is drawn as its normal limit (skewness 2 / sqrt(k) < 0.02, the
floor over 100 sigma away, so never crossed); numpy's gamma overflows for huge shapes."""


class LatencyModel:
    """One-way latency (s): ``min + Gamma(k, theta)`` with the configured mean and std.

    ``k = ((mean - min) / std)^2`` and ``theta = std^2 / (mean - min)``; with std = 0 the
    latency is the mean.
    """

    def __init__(self, cfg: CommandConfig, rng: np.random.Generator) -> None:
        self.rng = rng
        self.min_s = cfg.latency_min_s
        self.mean_s = cfg.latency_mean_s
        self.std_s = cfg.latency_std_s
        excess = cfg.latency_mean_s - cfg.latency_min_s
        ratio = excess / self.std_s if self.std_s > 0.0 else math.inf
        self.shape = ratio * ratio if ratio < math.sqrt(_GAMMA_SHAPE_NORMAL) else math.inf
        self.scale = self.std_s / ratio if math.isfinite(self.shape) else 0.0
        self.loss = cfg.loss_probability

    def draw(self) -> float:
        """One latency (s); NaN when the message is lost."""
        if self.loss > 0.0 and self.rng.random() < self.loss:
            return math.nan
        if self.std_s == 0.0:
            return self.mean_s
        if not math.isfinite(self.shape):
            return self.mean_s + self.std_s * float(self.rng.standard_normal())
        return self.min_s + float(self.rng.gamma(self.shape, self.scale))


@dataclass(frozen=True, slots=True)
class SetpointMessage:
    """One SET_POSITION_TARGET_LOCAL_NED on the simulated link.

    Attributes
    ----------
    sp : Setpoint
        The target (p, v, a in G, NED; yaw).
    t_stamp : float
        Its time_boot_ms (s, whole ms): the executive tick it was made for.
    t_send : float
        When the ground station sent it (s, vehicle clock).
    t_arrive : float
        When it reached the vehicle (s); NaN when lost.
    """

    sp: Setpoint
    t_stamp: float
    t_send: float
    t_arrive: float


class SetpointUplink:
    """The ground station's setpoint stream and the uplink (see the module docstring).

    Parameters
    ----------
    cfg
        Link parameters.
    rng
        Draws the send jitter, losses and latencies.

    Attributes
    ----------
    log : list of SetpointMessage
        Every message sent, lost ones included, in send order.
    """

    def __init__(self, cfg: CommandConfig, rng: np.random.Generator) -> None:
        self.period_s = 1.0 / cfg.stream_hz
        self.jitter_s = cfg.send_jitter_s
        self.latency = LatencyModel(cfg, rng)
        self.rng = rng
        self.log: list[SetpointMessage] = []
        self._queue: deque[SetpointMessage] = deque()
        self._latest: Setpoint | None = None
        self._latest_t = -math.inf
        self._sent_t = -math.inf
        self._t0 = math.nan
        self._slot = 0
        self._next_send = math.inf
        self._last_send = -math.inf
        self._last_arrive = -math.inf

    def give(self, sp: Setpoint, t: float) -> None:
        """Take the executive's setpoint for its tick at ``t`` (s); the first starts the stream."""
        self._send_until(t, inclusive=False)  # slots before t still carry the previous one
        if self._latest is None:
            self._t0 = t
            self._schedule()
        self._latest, self._latest_t = sp, t

    def arrivals(self, t: float) -> list[SetpointMessage]:
        """Messages that have reached the vehicle by its tick at ``t`` (s), in arrival order."""
        if self._next_send <= t + _TIME_EPS_S:
            self._send_until(t, inclusive=True)
        q = self._queue
        if not q or q[0].t_arrive > t + _TIME_EPS_S:
            return []
        out = []
        while q and q[0].t_arrive <= t + _TIME_EPS_S:
            out.append(q.popleft())
        return out

    def _schedule(self) -> None:
        late = float(self.rng.exponential(self.jitter_s)) if self.jitter_s > 0.0 else 0.0
        nominal = self._t0 + self._slot * self.period_s
        self._next_send = max(nominal + late, self._last_send)
        self._slot += 1

    def _send_until(self, t: float, inclusive: bool) -> None:
        edge = t + _TIME_EPS_S if inclusive else t - _TIME_EPS_S
        while self._next_send <= edge:
            t_send = self._next_send
            if self._latest is not None and self._latest_t > self._sent_t:
                self._send(self._latest, self._latest_t, t_send)
            self._last_send = t_send
            self._schedule()

    def _send(self, sp: Setpoint, t_sp: float, t_send: float) -> None:
        lat = self.latency.draw()
        t_arrive = math.nan if math.isnan(lat) else max(t_send + lat, self._last_arrive)
        stamp = round(t_sp * MS_PER_S) / MS_PER_S
        msg = SetpointMessage(sp, stamp, t_send, t_arrive)
        self.log.append(msg)
        self._sent_t = t_sp
        if not math.isnan(t_arrive):
            self._last_arrive = t_arrive
            self._queue.append(msg)


def target_of(
    msg: SetpointMessage, t: float, guid_timeout_s: float, target_time: TargetTime
) -> GuidedTarget:
    """Make the GUIDED target of ``msg`` as the vehicle handles it at its tick ``t`` (s).

    ``target_time`` says whether it is advanced from ``t`` (ArduCopter) or from the message's
    stamp (the aeroroof SITL vehicle, :func:`~aeroroof.guidance.guided_target.reference_time`).
    """
    sp = msg.sp
    t_ref = (
        t if target_time is TargetTime.ARRIVAL else reference_time(msg.t_stamp, t, guid_timeout_s)
    )
    return GuidedTarget(
        np.array(sp.p_G, float),
        np.array(sp.v_G, float),
        np.array(sp.a_G, float),
        float(sp.yaw),
        t_ref,
    )


class TelemetryDownlink:
    """LOCAL_POSITION_NED / ATTITUDE from the vehicle to the executive, delayed.

    Parameters
    ----------
    cfg
        Link parameters (``telemetry_hz`` and the latency model).
    rng
        Draws the latencies and losses.
    first
        The estimate at the start; the executive sees it until the first message arrives.
    """

    def __init__(self, cfg: CommandConfig, rng: np.random.Generator, first: VehicleState) -> None:
        self.period_s = 1.0 / cfg.telemetry_hz
        self.latency = LatencyModel(cfg, rng)
        self._queue: deque[tuple[float, VehicleState]] = deque()
        self._seen = first
        self._t0 = first.t
        self._k = 1
        self._next_sample = first.t + self.period_s
        self._last_arrive = -math.inf

    def due(self, t: float) -> bool:
        """Whether a telemetry slot has come by the end of the vehicle tick at ``t`` (s)."""
        return t >= self._next_sample - _TIME_EPS_S

    def sample(self, t: float, estimate: VehicleState) -> None:
        """Send ``estimate`` (the vehicle's at ``t``, s) in the slot that is :meth:`due`.

        The slots lie on the grid ``first.t + k / telemetry_hz``; each is sent at the first
        vehicle tick at or after it (ArduPilot sends streams from its main loop).
        """
        while self._next_sample <= t + _TIME_EPS_S:
            self._k += 1
            self._next_sample = self._t0 + self._k * self.period_s
        lat = self.latency.draw()
        if math.isnan(lat):
            return
        self._last_arrive = max(t + lat, self._last_arrive)
        self._queue.append((self._last_arrive, estimate))

    def state(self, t: float, current: VehicleState) -> VehicleState:
        """Return what the executive sees at ``t`` (s): newest arrived kinematics, current flags.

        Position, velocity, attitude and rates (and their time ``t``) come from the newest
        message that has arrived; armed, landed, health, battery and mode from ``current``
        (HEARTBEAT, SYS_STATUS and EKF status are not delayed here).
        """
        c = current
        return self.state_with(
            t, c.armed, c.landed, c.position_healthy, c.battery_fraction, c.mode, c.crashed
        )

    def state_with(
        self,
        t: float,
        armed: bool,
        landed: bool,
        position_healthy: bool,
        battery_fraction: float,
        mode: FlightMode,
        crashed: bool,
    ) -> VehicleState:
        """:meth:`state` with the current flags given one by one (no estimate to build).

        Parameters
        ----------
        t : float
            Vehicle time (s).
        armed, landed, position_healthy, battery_fraction, mode, crashed
            The vehicle's flags now (as in :class:`~aeroroof.interfaces.VehicleState`).
        """
        q = self._queue
        while q and q[0][0] <= t + _TIME_EPS_S:
            self._seen = q.popleft()[1]
        s = self._seen
        # what dataclasses.replace(current, t=..., ...) builds, without its field walk
        return VehicleState(
            t=s.t,
            p_G=s.p_G,
            v_G=s.v_G,
            euler=s.euler,
            omega_V=s.omega_V,
            armed=armed,
            landed=landed,
            position_healthy=position_healthy,
            battery_fraction=battery_fraction,
            mode=mode,
            crashed=crashed,
        )


class CommandLink:
    """Both directions of the simulated link, seeded from the world's seed.

    Parameters
    ----------
    cfg
        Link parameters.
    seed
        The world's seed; the link draws from ``default_rng([seed, COMMAND_RNG_TAG])``.
    first
        The vehicle's estimate at the start (for the telemetry downlink).

    Attributes
    ----------
    uplink : SetpointUplink
    downlink : TelemetryDownlink or None
        None when ``cfg.telemetry`` is off.
    """

    def __init__(self, cfg: CommandConfig, seed: int, first: VehicleState) -> None:
        self.cfg = cfg
        up, down = np.random.default_rng([seed, COMMAND_RNG_TAG]).spawn(2)
        self.uplink = SetpointUplink(cfg, up)
        self.downlink = TelemetryDownlink(cfg, down, first) if cfg.telemetry else None

    def target_of(self, msg: SetpointMessage, t: float) -> GuidedTarget:
        """Make the GUIDED target of ``msg`` handled at the vehicle tick ``t`` (s)."""
        return target_of(msg, t, self.cfg.guid_timeout_s, self.cfg.target_time)
