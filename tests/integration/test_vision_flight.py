"""Vision in the closed loop: never a press without a fresh camera fix (issue 16, item 3).

The flight is the bundled mission in the ``lab`` world with ``--localisation vision`` (a
GNSS-grade estimate). The camera is replaced by a perfect one made from the world's truth (no
rendering: the test's own reference of the shingle's pose in C), blinded on purpose: for
nail 2 it never gives a fix, for nail 3 it stops after a few. The invariants: wherever the
relay is commanded closed and at every fire, the last fix the executive used is younger than
``max_fix_age_s``; a nail without fixes is never fired, its give-up is logged (``no_fix``
for a hold that waited ``no_fix_wait_s``, ``no_fresh_fix`` for an approach whose fix grew
stale); the nails the camera sees are fired, in the band, despite the GNSS drift. (The real
camera's renders in the loop are measured by bench/vision_flight.py, not here: CPU.)
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config.loader import load_mission
from aeroroof.config.sim_localisation import LocalisationConfig
from aeroroof.executive.reaim import ReaimedAutopilot
from aeroroof.flight import localised as localised_mod
from aeroroof.flight import simulated
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.sim.gnss import GnssAutopilot
from aeroroof.vision.in_flight import CameraFix, flight_camera
from aeroroof.vision.shingle import shingle_model

pytestmark = pytest.mark.slow

SEED = 50_007  # no tuning used it
#: Fixes of nail 3 given before the camera goes blind.
NAIL3_FIXES = 8
PIXEL_COV = np.diag([1e-6, 1e-6, 1e-6, 1e-7, 1e-7, 1e-7])


class TruthCamera:
    """A perfect camera from the world's truth, blind as the test says (module doc)."""

    def __init__(self, world, mission, cfg) -> None:
        self.world, self.cfg = world, cfg
        self.cam = flight_camera(mission, cfg)
        self.origin_S_R = shingle_model(world.true_mission.shingle).origin_R
        self.wanted = False
        self.reaim: ReaimedAutopilot | None = None
        self._next = -np.inf
        self._pending: list[CameraFix] = []
        self.given: dict[int, int] = {}

    def _fix(self, t: float) -> CameraFix:
        nail = self.reaim.nail if self.reaim is not None else None
        t_av = t + self.cfg.latency_s
        n3 = self.given.get(3, 0)
        if nail == 2 or (nail == 3 and n3 >= NAIL3_FIXES):
            return CameraFix(t, t_av, False, "blinded by the test")
        if nail is not None:
            self.given[nail] = self.given.get(nail, 0) + 1
        st = self.world.readout.true_state()
        R_V2G = matrix_from_euler_zyx(*(float(a) for a in st.euler))
        R_C2G = R_V2G @ self.cam.R_C2V()
        p_C_G = np.asarray(st.p_G) + R_V2G @ np.asarray(self.cam.mount_pos_V_m)
        T = self.world.true_mission.roof.T_R2G()
        R_S2G = np.asarray(T.R, float)
        t_S_G = np.asarray(T @ self.origin_S_R, float)
        return CameraFix(t, t_av, True, "", R_C2G.T @ R_S2G, R_C2G.T @ (t_S_G - p_C_G), PIXEL_COV)

    def poll(self, t: float) -> list[CameraFix]:
        if self.wanted and t >= self._next - 1e-9:
            self._pending.append(self._fix(t))
            self._next = t + 1.0 / self.cfg.fix_rate_hz
        ready = [f for f in self._pending if f.t_available <= t + 1e-9]
        self._pending = [f for f in self._pending if f.t_available > t + 1e-9]
        return ready


def _fly_blinded(monkeypatch):
    holder: dict = {}

    def fake(ap, world, mission, plan, seed):
        loc = mission.sim.localisation
        inner = GnssAutopilot(ap, loc.gnss, seed)
        cam = TruthCamera(world, mission, loc.vision)
        origin = shingle_model(mission.shingle).origin_R
        reaim = ReaimedAutopilot(
            inner, cam, loc.vision,
            {w.nail: np.asarray(w.p_nail_R) - origin for w in plan.windows},
            {w.nail: np.asarray(w.p_nail_G) for w in plan.windows},
            cam.cam.R_C2V(), np.asarray(cam.cam.mount_pos_V_m), np.asarray(plan.p_tip_V),
        )  # fmt: skip
        cam.reaim = reaim
        holder["reaim"], holder["gnss"] = reaim, inner
        return localised_mod.Localised(reaim, reaim, None)

    monkeypatch.setattr(simulated, "localised_autopilot", fake)
    m = load_mission(slope_deg=30.0, world="lab")
    loc = LocalisationConfig.model_validate({"mode": "vision"})
    m = m.model_copy(update={"sim": m.sim.model_copy(update={"localisation": loc})})
    run = simulated.simulate_mission(m, seed=SEED)
    return run, holder["reaim"], holder["gnss"], loc.vision


def _last_used_before(log, t: float) -> float:
    used = [e[0] for e in log if e[2] and e[0] <= t]
    return max(used) if used else -np.inf


def test_no_press_without_a_fresh_fix(monkeypatch) -> None:
    run, reaim, gnss, cfg = _fly_blinded(monkeypatch)
    tel = run.telemetry
    closed = np.asarray(tel["relay"], bool)
    assert closed.any(), "the seen nails must close the relay"
    for t in np.asarray(tel["t"], float)[closed]:
        assert t - _last_used_before(reaim.log, t) <= cfg.max_fix_age_s + 1e-9
    for f in run.result.fires:
        assert f.t - _last_used_before(reaim.log, f.t) <= cfg.max_fix_age_s + 1e-9
    fired = {n.nail for n in run.nails if n.fired}
    assert 2 not in fired and 3 not in fired
    why = {(tr.nail, tr.reason.value) for tr in run.result.transitions}
    assert (2, "no_fix") in why
    assert (3, "no_fresh_fix") in why
    # the nails the camera sees go in the band, though the estimate drifted against the roof
    assert float(np.linalg.norm(gnss.offset_G[:2])) > 0.01
    for n in run.nails:
        if n.nail in (1, 4):
            assert n.fired and n.in_band, n
    assert run.sim is not None and run.sim.air_shots == 0
    assert run.result.landed
