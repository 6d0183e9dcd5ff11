"""Re-aiming the executive from camera fixes (issue 16, item 3): the aim gate and its frame.

:class:`ReaimedAutopilot` sits between the executive and the autopilot. It keeps the nail
point seen by the camera in the autopilot's frame (:mod:`aeroroof.vision.fusion`, from each
fix and the autopilot's estimated pose at the fix's exposure, looked up in a short history of
the estimate) and the aim offset ``a = p_nail_G(seen) - p_nail_G(planned)`` of the nail being
worked on (:class:`~aeroroof.vision.fusion.AimFilter`). The executive works in the frame of
its plan, anchored to the shingle seen: it is told the estimate minus the applied aim, and
every setpoint it sends is moved by plus the applied aim. So the plan's approach, its nail
window, the interlock's tip-on-face gate, the slip checks and the believed-deck guards all
hold against the shingle as seen, and nothing else in the executive changes. The applied aim
follows the fused one at most ``aim_slew_m_s`` (a step would look like a gust to the tracking
monitor).

The gate (:class:`AimGate`, asked by the executive): an approach starts only when the last
fix used is younger than ``max_fix_age_s`` and the applied aim is within ``converge_tol_m``
of the fused one (:meth:`ReaimedAutopilot.ready`); an approach or press whose last fix grows
older than ``max_fix_age_s`` ends (:meth:`ReaimedAutopilot.fresh`); a hold waits at most
``no_fix_wait_s`` for it (:attr:`ReaimedAutopilot.wait_limit_s`), then the nail is skipped.
The executive tells it each tick what it is doing (:meth:`ReaimedAutopilot.note_state`):
frames are asked for in HOLD, APPROACH and CONTACT only.
"""

from __future__ import annotations

from collections import deque
from dataclasses import replace
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from aeroroof.autopilot_proxy import AutopilotProxy
from aeroroof.config.sim_localisation import VisionFixConfig
from aeroroof.executive.states import MissionState
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.interfaces import Autopilot, Setpoint, VehicleState
from aeroroof.vision.fusion import (
    AimFilter,
    attitude_cov,
    nail_points_C,
    nail_points_G,
    nail_points_V,
)

if TYPE_CHECKING:
    from aeroroof.vision.in_flight import CameraFix

__all__ = ["AimGate", "FixSource", "ReaimedAutopilot"]

S = MissionState

#: States in which the executive asks for camera frames.
CAMERA_STATES = frozenset({S.HOLD, S.APPROACH, S.CONTACT})
#: Estimates kept to look up the pose at a fix's exposure (s of history).
HISTORY_S = 2.0
#: The prediction is good enough to track the edges while the last fix used (of any nail:
#: the next nail's aim starts from the last one's) is at most this old (s): the estimate's
#: drift, ~4 mm/s, stays within the tracker's gate (aeroroof.vision.detect.TRACK_GATE_M).
TRACK_MAX_AGE_S = 10.0
#: Spread added when a nail's aim starts from the previous nail's (1 sigma, m).
NEW_NAIL_SIGMA_M = 0.02


class FixSource(Protocol):
    """Where camera fixes come from (:class:`aeroroof.vision.in_flight.FlightCamera`)."""

    wanted: bool

    def poll(self, t: float) -> list[CameraFix]:
        """Return the fixes available by ``t`` (s)."""
        ...


@runtime_checkable
class PriorSource(Protocol):
    """A fix source that takes the target's predicted pose in C (``R_S2C``, ``t_S2C``)."""

    prior: tuple[np.ndarray, np.ndarray] | None
    prior_good: bool


class AimGate(Protocol):
    """What the executive asks before and while pressing (module doc)."""

    wait_limit_s: float

    def note_state(self, t: float, state: MissionState, nail: int | None) -> None:
        """Tell the gate the state and the nail being worked on (or next) at ``t``."""
        ...

    def ready(self, t: float) -> bool:
        """Whether an approach may start at ``t``."""
        ...

    def fresh(self, t: float) -> bool:
        """Whether the last fix used is fresh at ``t``."""
        ...

    def describe(self, t: float) -> str:
        """Why the gate is closed, for the event log."""
        ...


class ReaimedAutopilot(AutopilotProxy):
    """The executive's autopilot with its aim re-anchored to the shingle seen (module doc).

    Parameters
    ----------
    inner : Autopilot
        The autopilot.
    source : FixSource
        The camera's fixes.
    cfg : VisionFixConfig
        Freshness, waits, slew, gates.
    nails_S : dict[int, ndarray]
        Nail -> nail point in S (m), shape (3,) (believed shingle geometry).
    nails_G : dict[int, ndarray]
        Nail -> planned nail point in G (m), shape (3,).
    R_C2V, mount_V : ndarray, shapes (3, 3), (3,)
        The camera's calibrated mount.
    p_tip_V : ndarray, shape (3,)
        The tooltip in V (m): a fix's attitude error counts over the lever from it.
    T_S2G : (R_S2G (3, 3), origin (3,)), optional
        The believed shingle's pose in G (the plan's frame): with it, each estimate sets the
        source's ``prior`` (the target's predicted pose in C, re-aimed by the fused aim), so
        the camera tells the target from its neighbours.
    """

    def __init__(
        self,
        inner: Autopilot,
        source: FixSource,
        cfg: VisionFixConfig,
        nails_S: dict[int, np.ndarray],
        nails_G: dict[int, np.ndarray],
        R_C2V: np.ndarray,
        mount_V: np.ndarray,
        p_tip_V: np.ndarray,
        T_S2G: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> None:
        super().__init__(inner)
        self.T_S2G = T_S2G
        self.p_tip_V = np.asarray(p_tip_V, float)
        self.source = source
        self.cfg = cfg
        self.wait_limit_s = cfg.no_fix_wait_s
        self.nails_S = nails_S
        self.nails_G = nails_G
        self.R_C2V = np.asarray(R_C2V, float)
        self.mount_V = np.asarray(mount_V, float)
        self.applied = np.zeros(3)
        self.filters: dict[int, AimFilter] = {}
        self.nail: int | None = None
        self.last_fix_t = -np.inf
        self.last_any_fix_t = -np.inf  # of any nail: the next nail's aim starts from it
        self._t_applied = float(inner.time_s())
        self._history: deque[tuple[float, np.ndarray, np.ndarray]] = deque()
        self.log: list[tuple[float, int, bool, str]] = []
        """Per fix received: exposure time, nail, used, why not (empty when used)."""

    # -- gate ----------------------------------------------------------------------------
    def note_state(self, t: float, state: MissionState, nail: int | None) -> None:
        """Track the nail worked on; ask for frames in HOLD, APPROACH and CONTACT."""
        self.source.wanted = state in CAMERA_STATES and nail is not None
        if nail is not None and nail != self.nail and nail in self.nails_S:
            f = AimFilter(self.cfg.drift_m_rt_s, self.cfg.gate_m)
            if self.nail is not None and self.nail in self.filters:
                f.seed_from(self.filters[self.nail], NEW_NAIL_SIGMA_M)
            self.filters[nail] = f
            self.nail = nail
            self.last_fix_t = -np.inf  # a fix of the new nail is needed

    def _target(self) -> np.ndarray | None:
        f = self.filters.get(self.nail) if self.nail is not None else None
        return None if f is None or f.x is None else f.x

    def fresh(self, t: float) -> bool:
        """Whether the last fix used is younger than ``max_fix_age_s`` at ``t``."""
        return t - self.last_fix_t <= self.cfg.max_fix_age_s

    def ready(self, t: float) -> bool:
        """Tell whether a fresh fix of this nail is in and the applied aim has converged."""
        x = self._target()
        return (
            self.fresh(t)
            and x is not None
            and float(np.linalg.norm(x - self.applied)) <= self.cfg.converge_tol_m
        )

    def describe(self, t: float) -> str:
        """Why the gate is closed."""
        x = self._target()
        age = t - self.last_fix_t
        if not np.isfinite(age):
            return "no camera fix of this nail yet"
        if age > self.cfg.max_fix_age_s:
            return f"last camera fix {age:.2f} s old > {self.cfg.max_fix_age_s} s"
        if x is not None:
            return f"aim converging: {float(np.linalg.norm(x - self.applied)):.3f} m to go"
        return "no aim"

    # -- fusion --------------------------------------------------------------------------
    def _pose_at(self, t: float) -> tuple[np.ndarray, np.ndarray] | None:
        """Return the estimate (position (3,), R_V2G (3, 3)) nearest exposure ``t``, or None."""
        best = None
        for tk, p, R in self._history:
            if best is None or abs(tk - t) < abs(best[0] - t):
                best = (tk, p, R)
        if best is None or abs(best[0] - t) > 0.5 * self.cfg.latency_s + 0.05:
            return None
        return best[1], best[2]

    def _use(self, fix: CameraFix) -> str:
        """Fuse ``fix`` into the current nail's aim; returns why not (empty when used)."""
        if self.nail is None or self.nail not in self.filters:
            return "no nail"
        if not fix.ok or fix.R_S2C is None or fix.t_S2C is None or fix.cov is None:
            return fix.reason or "no fix"
        pose = self._pose_at(fix.t_exposure)
        if pose is None:
            return "no estimate at the exposure"
        p_C, cov_C = nail_points_C(fix.R_S2C, fix.t_S2C, fix.cov, self.nails_S[self.nail])
        p_V, cov_V = nail_points_V(p_C, cov_C, self.R_C2V, self.mount_V)
        cov_V = cov_V + attitude_cov(p_V[0] - self.p_tip_V, self.cfg.attitude_sigma_rad)
        p_G, cov_G = nail_points_G(p_V, cov_V, pose[0], pose[1])
        sigma = float(np.sqrt(np.max(np.linalg.eigvalsh(cov_G[0]))))
        if sigma > self.cfg.max_sigma_m:
            return f"nail point sigma {sigma:.4f} m > {self.cfg.max_sigma_m} m"
        z = p_G[0] - self.nails_G[self.nail]
        if not self.filters[self.nail].update(fix.t_exposure, z, cov_G[0]):
            return "outlier"
        self.last_fix_t = max(self.last_fix_t, fix.t_exposure)
        self.last_any_fix_t = max(self.last_any_fix_t, fix.t_exposure)
        return ""

    def _slew(self, t: float) -> None:
        dt = max(t - self._t_applied, 0.0)
        self._t_applied = t
        x = self._target()
        if x is None:
            return
        d = x - self.applied
        n = float(np.linalg.norm(d))
        step = self.cfg.aim_slew_m_s * dt
        self.applied = x.copy() if n <= step else self.applied + d * (step / n)

    # -- Autopilot protocol (the rest: AutopilotProxy) ----------------------------------
    def wait_until(self, t_s: float) -> None:
        """Run to ``t_s``; take the fixes that arrived; slew the applied aim."""
        self._inner.wait_until(t_s)
        t = float(self._inner.time_s())
        for fix in self.source.poll(t):
            why = self._use(fix)
            self.log.append((fix.t_exposure, self.nail or 0, not why, why))
        self._slew(t)

    def state(self) -> VehicleState:
        """Return the estimate in the plan's frame (minus the applied aim); keep it for look-ups."""
        st = self._inner.state()
        t = float(st.t)
        p = np.asarray(st.p_G, float)
        yaw, pitch, roll = (float(a) for a in st.euler)
        self._history.append((t, p.copy(), matrix_from_euler_zyx(yaw, pitch, roll)))
        while self._history and self._history[0][0] < t - HISTORY_S:
            self._history.popleft()
        self._predict(p, self._history[-1][2])
        return replace(st, p_G=p - self.applied)

    def _predict(self, p_G: np.ndarray, R_V2G: np.ndarray) -> None:
        """Set the source's prior: the believed shingle, moved by the fused aim, seen from C."""
        if self.T_S2G is None or not isinstance(self.source, PriorSource):
            return
        x = self._target()
        R_S2G, o_G = self.T_S2G
        o = np.asarray(o_G, float) + (self.applied if x is None else x)
        R_C2G = R_V2G @ self.R_C2V
        p_C = p_G + R_V2G @ self.mount_V
        self.source.prior = (R_C2G.T @ np.asarray(R_S2G, float), R_C2G.T @ (o - p_C))
        t = self._history[-1][0]
        self.source.prior_good = x is not None and t - self.last_any_fix_t <= TRACK_MAX_AGE_S

    def send_setpoint(self, sp: Setpoint) -> None:
        """Move the target by the applied aim into the autopilot's frame."""
        # replace(), not a new Setpoint: an attitude/thrust target (the thrust press) rides along
        self._inner.send_setpoint(replace(sp, p_G=np.asarray(sp.p_G, float) + self.applied))
