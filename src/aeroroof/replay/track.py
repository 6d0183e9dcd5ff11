"""A run directory read into a frozen replay track: what the renderers and writers draw.

Any run directory replays: ``simulate`` (the vehicle from the simulator's truth, the true scene
the world drew: :func:`aeroroof.sim.truth.true_mission`), ``fly`` and ``analyze`` (motion
capture when the directory has it, the columns ``x, y, z, roll, pitch, yaw``, else the
autopilot's estimate ``est_*``; the roof and shingle from the mission file). Without the
simulator installed (the lean core, which can still write the MCAP) a simulated run's scene is
its mission file's: the world's drawn truth needs :mod:`aeroroof.sim` to rebuild. Rows whose
pose is not finite (a log's gaps) are dropped, and of rows with the same time the first is
kept; between rows the pose is interpolated linearly (yaw unwrapped), the state and the force
are held from the last row.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from aeroroof.analysis.rundir import RunData, RunDirError, read_run_dir
from aeroroof.config.models import MissionConfig
from aeroroof.extras import SIM_MODULES
from aeroroof.geometry.rotations import matrix_from_euler_zyx

__all__ = ["PoseSource", "ReplayEvent", "ReplayNail", "ReplayPose", "ReplayTrack", "read_track"]

POSE_COLUMNS = ("x", "y", "z", "roll", "pitch", "yaw")
"""Flown-state columns: the simulator's truth, or motion capture for a real flight."""


class PoseSource:
    """Where the replayed vehicle pose comes from (the track's ``pose_source``)."""

    TRUTH = "truth"
    MOCAP = "mocap"
    ESTIMATE = "estimate"


@dataclass(frozen=True)
class ReplayNail:
    """A nail of the run: where it is drawn (R, m) and from when (s).

    Attributes
    ----------
    nail : int
        Nail number (from 1).
    p_R : ndarray, shape (3,)
        Where it went in, on the roof surface (z_R = 0), in the roof frame drawn (m).
    t_fire : float
        Time it was driven (s, the telemetry's clock); a fired nail of a directory that has
        no fire time is drawn from the last sample on; ``inf`` for a nail not fired.
    """

    nail: int
    p_R: np.ndarray
    t_fire: float


@dataclass(frozen=True)
class ReplayEvent:
    """One line of events.jsonl for the replay's log: time (s), kind, one-line text."""

    t: float
    kind: str
    text: str


@dataclass(frozen=True)
class ReplayPose:
    """The recorded flight at one instant (see :meth:`ReplayTrack.at`).

    Attributes
    ----------
    t : float
        Time (s).
    p_G : ndarray, shape (3,)
        Vehicle position (rotor-plane centre) in G, NED (m).
    R_V2G : ndarray, shape (3, 3)
        Vehicle attitude.
    tip_compression : float
        Tooltip slide compression (m, >= 0).
    f_tip_R : ndarray, shape (3,)
        Force of the tip on the roof in R (N); zeros when not recorded.
    state : str
        Executive state (or flight mode) name; '' when not recorded.
    nail : int
        Nails driven so far.
    """

    t: float
    p_G: np.ndarray
    R_V2G: np.ndarray
    tip_compression: float
    f_tip_R: np.ndarray
    state: str
    nail: int


def _cols(tel: dict[str, np.ndarray], names: tuple[str, ...], n: int) -> np.ndarray:
    """Columns stacked as float, shape (n, len(names)); NaN where a column is missing."""
    out = np.full((n, len(names)), np.nan)
    for k, c in enumerate(names):
        if c in tel:
            out[:, k] = np.asarray(tel[c], float)
    return out


@dataclass(frozen=True)
class ReplayTrack:
    """A recorded flight, ready to replay (the module docstring says what is drawn from where).

    Attributes
    ----------
    path : Path
        The run directory.
    mission : MissionConfig
        The scene drawn: the true mission for a simulated run, else the mission file's.
    pose_source : str
        :class:`PoseSource` value.
    t : ndarray, shape (N,)
        Sample times (s), increasing.
    p_G : ndarray, shape (N, 3)
        Vehicle position in G, NED (m).
    ypr : ndarray, shape (N, 3)
        Yaw (unwrapped), pitch, roll (rad).
    setpoint_G, estimate_G, truth_G : ndarray, shape (N, 3)
        Position setpoint, autopilot estimate and truth/mocap in G (m); NaN where absent.
    tip_compression : ndarray, shape (N,)
        Tool slide compression (m); zeros when not recorded.
    f_tip_R : ndarray, shape (N, 3)
        Force of the tip on the roof in R (N); zeros when not recorded.
    state : ndarray of str, shape (N,)
        State names ('' when not recorded).
    nails : tuple of ReplayNail
        The nails of the run.
    events : tuple of ReplayEvent
        events.jsonl.
    backend : str
        summary.json's ``backend`` ('sim', 'mavlink'; 'log' for ``analyze``).
    """

    path: Path
    mission: MissionConfig
    pose_source: str
    t: np.ndarray
    p_G: np.ndarray
    ypr: np.ndarray
    setpoint_G: np.ndarray
    estimate_G: np.ndarray
    truth_G: np.ndarray
    tip_compression: np.ndarray
    f_tip_R: np.ndarray
    state: np.ndarray
    nails: tuple[ReplayNail, ...]
    events: tuple[ReplayEvent, ...]
    backend: str

    @property
    def t0(self) -> float:
        """First sample time (s)."""
        return float(self.t[0])

    @property
    def duration(self) -> float:
        """Last minus first sample time (s)."""
        return float(self.t[-1] - self.t[0])

    def nails_driven(self, t: float) -> int:
        """Count the nails driven at time ``t`` (s)."""
        return sum(1 for n in self.nails if n.t_fire <= t)

    def at(self, t: float) -> ReplayPose:
        """Sample the pose at time ``t`` (s): position and attitude interpolated, the rest held.

        Parameters
        ----------
        t : float
            Time (s), clipped to the recorded span.

        Returns
        -------
        ReplayPose
            The vehicle and tool at ``t``.
        """
        tt = float(np.clip(t, self.t[0], self.t[-1]))
        p = np.array([np.interp(tt, self.t, self.p_G[:, k]) for k in range(3)])
        yaw, pitch, roll = (float(np.interp(tt, self.t, self.ypr[:, k])) for k in range(3))
        i = int(np.searchsorted(self.t, tt, side="right")) - 1
        i = min(max(i, 0), len(self.t) - 1)
        comp = float(np.interp(tt, self.t, self.tip_compression))
        return ReplayPose(
            t=tt,
            p_G=p,
            R_V2G=matrix_from_euler_zyx(yaw, pitch, roll),
            tip_compression=comp,
            f_tip_R=self.f_tip_R[i].copy(),
            state=str(self.state[i]),
            nail=self.nails_driven(tt),
        )


def _event_text(e: dict[str, Any]) -> str:
    if e.get("kind") == "transition":
        return f"{e.get('from_state')} -> {e.get('to_state')} ({e.get('reason')})"
    skip = {"t", "kind", "type"}
    rest = ", ".join(f"{k}={v}" for k, v in e.items() if k not in skip and v not in (None, ""))
    return f"{e.get('kind')}: {rest}" if rest else str(e.get("kind"))


def _scene_mission(run: RunData) -> tuple[MissionConfig, Any]:
    """Choose the scene's mission and the simulator's truth (None for a real flight)."""
    truth = run.summary.get("truth")
    if run.summary.get("backend") != "sim" or not isinstance(truth, dict):
        return run.mission, None
    try:
        from aeroroof.sim.truth import Truth, true_mission
    except ModuleNotFoundError as err:  # the lean core (no simulator): the mission's scene
        if err.name is None or err.name.partition(".")[0] not in SIM_MODULES:
            raise
        return run.mission, None

    try:
        fields: dict[str, Any] = {
            k: tuple(v) if isinstance(v, list) else v for k, v in truth.items()
        }
        tr = Truth(**fields)
    except TypeError as err:
        raise RunDirError(f"{run.path / 'summary.json'}: 'truth' is not usable: {err}") from None
    return true_mission(run.mission, tr), tr


def _nail_R(run: RunData, truth: Any, x: float, y: float) -> np.ndarray:
    """Put a reported nail point (believed R) on the drawn shingle: the inverse of the scoring map.

    nails.csv reports a simulated hit in the believed roof frame, keeping its place on the real
    shingle (:func:`aeroroof.sim.truth.believed_from_true_R`); the scene is the true one, so
    the point goes back: ``p_true_R = T_S2R_true (T_S2R_believed)^-1 p_believed_R``.
    """
    p = np.array([x, y, 0.0])
    if truth is None:
        return p
    ob = np.asarray(run.mission.shingle.origin_R_m, float)
    ot = np.asarray(truth.shingle_origin_R_m, float)
    a = np.radians(truth.shingle_rotation_deg)
    c, s = np.cos(a), np.sin(a)
    d = p[:2] - ob
    return np.array([ot[0] + c * d[0] - s * d[1], ot[1] + s * d[0] + c * d[1], 0.0])


def track_from_run(run: RunData) -> ReplayTrack:
    """Build the replay track of a run directory read by :func:`read_run_dir`.

    Raises
    ------
    RunDirError
        When the telemetry has no usable pose (no finite ``x..yaw`` nor ``est_*`` rows).
    """
    tel = run.telemetry
    n = len(tel["t"])
    t = np.asarray(tel["t"], float)
    flown = _cols(tel, POSE_COLUMNS, n)
    est = _cols(tel, tuple(f"est_{c}" for c in POSE_COLUMNS), n)
    if np.isfinite(flown).all(axis=1).any():
        source = PoseSource.TRUTH if run.summary.get("backend") == "sim" else PoseSource.MOCAP
        pose = flown
    else:
        source, pose = PoseSource.ESTIMATE, est
    ok = np.isfinite(pose).all(axis=1) & np.isfinite(t)
    if ok.sum() < 2:
        raise RunDirError(
            f"{run.path / 'telemetry.parquet'}: no flight to replay: needs at least 2 rows with "
            f"finite x, y, z, roll, pitch, yaw (or est_x ... est_yaw), got {int(ok.sum())}"
        )
    dt = np.diff(t[ok])
    if np.any(dt < 0.0):
        i = int(np.flatnonzero(dt < 0.0)[0])
        raise RunDirError(
            f"{run.path / 'telemetry.parquet'}: column 't' goes back in time at row {i + 1} "
            f"({t[ok][i]!r} -> {t[ok][i + 1]!r} s); a replay needs increasing times"
        )
    # a log may repeat a time stamp (two messages in one tick): the first row of each is drawn
    rows = np.flatnonzero(ok)
    ok[rows[1:][dt == 0.0]] = False
    mission, truth = _scene_mission(run)
    t_end = float(t[ok][-1])
    nails = tuple(
        ReplayNail(
            nail=r.nail,
            p_R=_nail_R(
                run,
                truth,
                r.x_a if r.x_a is not None else r.x_d,
                r.y_a if r.y_a is not None else r.y_d,
            ),
            t_fire=(r.t_fire if r.t_fire is not None else t_end) if r.fired else float("inf"),
        )
        for r in run.nails
    )
    state = (
        np.asarray([str(s) for s in tel["state"]], dtype=object)
        if "state" in tel
        else np.full(n, "", dtype=object)
    )
    comp = np.nan_to_num(_cols(tel, ("tip_compression",), n)[:, 0])
    force = np.nan_to_num(_cols(tel, ("tip_fx_r", "tip_fy_r", "tip_fz_r"), n))
    ypr = pose[ok][:, [5, 4, 3]]
    ypr[:, 0] = np.unwrap(ypr[:, 0])
    return ReplayTrack(
        path=run.path,
        mission=mission,
        pose_source=source,
        t=t[ok],
        p_G=pose[ok][:, :3],
        ypr=ypr,
        setpoint_G=_cols(tel, ("sp_x", "sp_y", "sp_z"), n)[ok],
        estimate_G=est[ok][:, :3],
        truth_G=flown[ok][:, :3],
        tip_compression=comp[ok],
        f_tip_R=force[ok],
        state=state[ok],
        nails=nails,
        events=tuple(
            ReplayEvent(float(e["t"]), str(e["kind"]), _event_text(e)) for e in run.events
        ),
        backend=str(run.summary.get("backend") or "log"),
    )


def read_track(path: Path) -> ReplayTrack:
    """Read a run directory (``simulate``, ``fly`` or ``analyze``) into a :class:`ReplayTrack`.

    Raises
    ------
    RunDirError
        When ``path`` is not a run directory or has nothing to replay; the message names it.
    """
    return track_from_run(read_run_dir(Path(path)))
