"""Scripted flights without the executive.

A scripted flight follows a mission plan open loop, closes the relay inside the nail windows
and logs at a chosen rate. Used by tests, the benchmark and the batch.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aeroroof.geometry.rotations import euler_zyx_from_quat
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.sim.frames import ned_from_mj, ned_quat_from_mj
from aeroroof.sim.records import SETPOINT_SIZE, NailHit
from aeroroof.sim.world import SimWorld

__all__ = ["FlightLog", "plan_setpoints", "fly_plan"]


@dataclass
class FlightLog:
    """Samples of a flight at ``log_hz``.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sim time (s).
    p_ref, p_true, p_est : ndarray, shape (n, 3)
        Planned, true and estimated vehicle position in G (m).
    euler : ndarray, shape (n, 3)
        True attitude (yaw, pitch, roll) (rad).
    compression : ndarray, shape (n,)
        Tooltip compression (m).
    segment : ndarray, shape (n,)
        Plan segment index.
    nails : list of NailHit
        Nails fired.
    """

    t: np.ndarray
    p_ref: np.ndarray
    p_true: np.ndarray
    p_est: np.ndarray
    euler: np.ndarray
    compression: np.ndarray
    segment: np.ndarray
    nails: list[NailHit] = field(default_factory=list)
    min_prop_clearance_m: float = float("inf")
    prop_strike: bool = False


def plan_setpoints(plan: MissionPlan, ctrl_hz: float, t_end: float | None = None) -> np.ndarray:
    """Sample the plan at every controller tick from t = 0.

    Parameters
    ----------
    plan : MissionPlan
        Plan to sample.
    ctrl_hz : float
        Controller rate (Hz).
    t_end : float or None
        End of the samples (s, exclusive); None: the plan's duration.

    Returns
    -------
    ndarray, shape (n, 10)
        One setpoint row per tick: p_G (m), v_G (m/s), a_G (m/s^2) in G (NED), yaw (rad).
    """
    t_end = plan.duration if t_end is None else t_end
    t = np.arange(round(t_end * ctrl_hz)) / ctrl_hz
    s = plan.sample(t)
    out = np.empty((t.size, SETPOINT_SIZE))
    out[:, 0:3], out[:, 3:6], out[:, 6:9], out[:, 9] = s.p, s.v, s.a, s.yaw
    return out


def fly_plan(
    world: SimWorld,
    plan: MissionPlan | None = None,
    t_end: float | None = None,
    log_hz: float = 50.0,
    use_relay: bool = True,
) -> FlightLog:
    """Arm and follow ``plan`` (default: the world's mission plan) from t = 0 to ``t_end``.

    The relay is closed (labelled with the nail) while a nail window is open, so the
    sequential trigger fires once the switch has been held ``fire_hold_s``. The world must be
    fresh (t = 0).
    """
    if world.t != 0.0:
        raise ValueError(f"fly_plan needs a fresh world at t = 0, got t = {world.t} s")
    plan = plan_mission(world.mission) if plan is None else plan
    sps = plan_setpoints(plan, world.ctrl_hz, t_end)
    seg = plan.sample(np.arange(sps.shape[0]) / world.ctrl_hz).segment_index
    if not world.arm():
        raise RuntimeError(f"arming refused: {world.arming_failure()}")
    every = max(1, round(world.ctrl_hz / log_hz))
    n_log = (sps.shape[0] + every - 1) // every
    log = FlightLog(
        t=np.empty(n_log),
        p_ref=np.empty((n_log, 3)),
        p_true=np.empty((n_log, 3)),
        p_est=np.empty((n_log, 3)),
        euler=np.empty((n_log, 3)),
        compression=np.empty(n_log),
        segment=np.empty(n_log, dtype=int),
    )
    ticks = np.arange(sps.shape[0])
    relay = np.zeros(sps.shape[0], dtype=np.int64)
    for win in plan.windows:
        inside = (ticks / world.ctrl_hz >= win.t_open) & (ticks / world.ctrl_hz <= win.t_close)
        relay[inside] = win.nail
    if not use_relay:
        relay[:] = -1
    # blocks of `every` ticks in compiled code, logging before each block; the samples are
    # raw MuJoCo state copies, converted once at the end (cheap inside the loop, where other
    # threads' flights wait for the GIL)
    qpos = world.data.qpos
    q_mj = np.empty((n_log, 4))
    p_mj = np.empty((n_log, 3))
    for j, k in enumerate(range(0, sps.shape[0], every)):
        log.t[j] = world.t
        p_mj[j] = qpos[0:3]
        q_mj[j] = qpos[3:7]
        log.p_est[j] = world.readout.p_est_G
        log.compression[j] = world.readout.tip_compression_m
        world.run_block(sps[k : k + every], relay[k : k + every])
    log.p_ref[:] = sps[::every, 0:3]
    log.segment[:] = seg[::every]
    log.p_true[:] = ned_from_mj(p_mj)
    for j in range(n_log):
        log.euler[j] = euler_zyx_from_quat(ned_quat_from_mj(q_mj[j]))
    log.nails = list(world.nailgun.nails)
    log.min_prop_clearance_m = world.readout.min_prop_clearance_m
    log.prop_strike = world.readout.prop_strike
    return log
