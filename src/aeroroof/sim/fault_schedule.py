"""Turn a flight's :class:`~aeroroof.flight.faults.Fault` list into injections into a world.

Table faults (a stuck switch from power-on, motion-capture loss windows, dropout and jitter
bursts, gusts) are written into the world's fault tables before the flight; the others (low
battery, a lost motor, a welded relay, misfires, a bouncing switch) are actions that the
caller applies at their start time (:class:`TimedFault`), on the executive's tick grid: a
fault starting at ``t_s`` is applied before the world advances past ``t_s`` (so up to one
executive period, 10 ms, early).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from aeroroof.config.loader import ConfigError
from aeroroof.config.sim_sensing import EstimatorKind
from aeroroof.flight.faults import Fault, FaultKind
from aeroroof.sim.fault_bursts import burst_rng, dropout_windows, jitter_windows
from aeroroof.sim.ground_link import LinkFaults
from aeroroof.sim.world import SimWorld

__all__ = ["TimedFault", "inject_faults", "link_faults_of", "mocap_frame_period_s"]


@dataclass(frozen=True)
class TimedFault:
    """An action on the world at sim time ``t_s`` (s)."""

    t_s: float
    apply: Callable[[], None]


def mocap_frame_period_s(world: SimWorld) -> float:
    """Return the motion capture's frame period (s): cameras or observer rate."""
    sim = world.mission.sim
    if sim.sensing.estimator is EstimatorKind.EKF3:
        return 1.0 / sim.sensing.mocap.frame_hz
    return 1.0 / sim.rates.mocap_hz


def _motor_action(world: SimWorld, f: Fault) -> Callable[[], None]:
    n = int(world.mission.vehicle.rotor_count)
    if not 1 <= f.motor <= n:
        raise ConfigError(f"motor_lost fault: motor {f.motor} is not in 1..{n}")
    return lambda: world.faults.lose_motor(f.motor)


def inject_faults(world: SimWorld, faults: Sequence[Fault]) -> list[TimedFault]:
    """Write the table faults into ``world`` and return the timed ones, sorted by time.

    Parameters
    ----------
    world : SimWorld
        The world, before its first tick.
    faults : sequence of Fault
        The flight's faults.

    Returns
    -------
    list of TimedFault
        The actions to apply at their times, earliest first.

    Raises
    ------
    ConfigError
        A stuck switch that does not start at 0, a lost motor in a world without the motor
        model or with no such motor, or a fault parameter out of its range.
    """
    timed: list[TimedFault] = []
    rng = burst_rng(world.seed)
    period = mocap_frame_period_s(world)
    for f in faults:
        k = f.kind
        if k is FaultKind.STUCK_SWITCH:
            if f.t_s > 0:
                raise ConfigError(
                    "stuck_switch faults start at t_s = 0 (switch stuck from power-on)"
                )
            world.faults.inject_switch_stuck(True)
        elif k is FaultKind.ESTIMATE_LOSS:
            world.faults.inject_estimate_loss(f.t_s, f.duration_s)
        elif k is FaultKind.GUST:
            world.faults.inject_gust(f.t_s, f.duration_s, np.asarray(f.v_G, float))
        elif k is FaultKind.MOCAP_DROPOUT or k is FaultKind.MOCAP_JITTER:
            draw = dropout_windows if k is FaultKind.MOCAP_DROPOUT else jitter_windows
            try:
                rows = draw(f.t_s, f.duration_s, period, f.value, rng)
            except ValueError as err:
                raise ConfigError(f"{k.value} fault: {err}") from None
            for t0, t1 in rows:
                world.faults.inject_estimate_loss(float(t0), float(t1 - t0))
        elif k is FaultKind.LOW_BATTERY:
            timed.append(TimedFault(f.t_s, lambda v=f.value: world.faults.set_battery_fraction(v)))
        elif k is FaultKind.MOTOR_LOST:
            if world.mission.sim.rotors.model.value != "motor":
                raise ConfigError(
                    "motor_lost fault: needs sim.rotors.model: motor (the lab and outdoor worlds)"
                )
            timed.append(TimedFault(f.t_s, _motor_action(world, f)))
        elif k is FaultKind.RELAY_STUCK_CLOSED:
            timed.append(TimedFault(f.t_s, world.faults.stick_relay_closed))
        elif k is FaultKind.MISFIRE:
            timed.append(TimedFault(f.t_s, world.faults.force_misfires))
        elif k is FaultKind.SWITCH_BOUNCE:
            if not f.value > 0.0:
                raise ConfigError(
                    f"switch_bounce fault: value (bounce time) {f.value} must be > 0 s"
                )
            sub = np.random.default_rng(rng.integers(2**63))
            timed.append(
                TimedFault(f.t_s, lambda b=f.value, g=sub: world.faults.bounce_switch(b, g))
            )
    return sorted(timed, key=lambda a: a.t_s)


def link_faults_of(faults: Sequence[Fault], fs_gcs_timeout_s: float = 5.0) -> LinkFaults | None:
    """Collect the link faults (:class:`~aeroroof.sim.ground_link.LinkFaults`) of ``faults``.

    ``link_loss`` faults become outages ``[t_s, t_s + duration_s)``, the earliest
    ``ground_killed`` the kill time; the vehicle's GCS failsafe is FS_GCS_ENABLE 1 (RTL) after
    ``fs_gcs_timeout_s`` (FS_GCS_TIMEOUT, s; ArduPilot's default 5 s, the mission's
    ``sim.rtl.fs_gcs_timeout_s``). None when there are none.

    Raises
    ------
    ConfigError
        A link loss with a duration that is not > 0.
    """
    outages = []
    killed: float | None = None
    for f in faults:
        if f.kind is FaultKind.LINK_LOSS:
            if not f.duration_s > 0.0:
                raise ConfigError(f"link_loss fault: duration_s {f.duration_s} must be > 0 s")
            outages.append((f.t_s, f.t_s + f.duration_s))
        elif f.kind is FaultKind.GROUND_KILLED:
            killed = f.t_s if killed is None else min(killed, f.t_s)
    if not outages and killed is None:
        return None
    return LinkFaults(
        outages=tuple(outages), ground_killed_at_s=killed, fs_gcs_timeout_s=fs_gcs_timeout_s
    )
