"""Benchmark of the onboard camera's shingle detection (issue 16, item 4, per frame).

Renders views of the target shingle at slopes 0-45 deg, distances 0.5-1.5 m, in each
lighting case (sun_high, sun_low, overcast), with the default camera (OV9281-class, 1280x800,
lens distortion, motion blur up to 0.5 m/s, shot and read noise), in the roof scene (the
target among its courses below and its left neighbours, dark-on-dark edges; ``--scene lone``:
alone on the deck), runs the classical detector (given a believed pose off the truth by
``PRIOR_SIGMA_M`` along the roof, a GNSS-grade prediction: it picks the target among the
shingles found), the edge tracker (``tracked``: a prediction off by a few mm and 0.3 deg, as
after a fix) and the AprilTag detector on each, and prints per case and per distance the
detection rate, the pose error against truth (the error of the middle of the nail line in C,
mm, and the rotation error, deg), render ms and detection ms per frame (OpenCV on one
thread). The last line::

    detect_rate= pose_err_mm_1m= detect_ms= render_ms=

is the classical mode's: detection rate over all views, the 95th percentile of the pose error
of the views at 1.0 m, the median detection time per frame (CPU time of this process, OpenCV
on one thread: a busy shared machine stretches wall time, not CPU time) and the median render
time (wall: the renderer's threads run outside this thread).

    PYTHONPATH=src python bench/vision.py [--count N] [--seed S] [--binning B] [--scene S]

N views per (slope, lighting) pair, cycling through the distances. Targets of the issue:
pose error <= 5 mm at 1 m, detection <= 50 ms per frame on one core.
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict

import numpy as np

from aeroroof.config.loader import load_mission
from aeroroof.config.vision_scene import VisionSceneConfig
from aeroroof.vision.camera import CameraConfig
from aeroroof.vision.dataset import DISTANCES_M, SLOPES_DEG
from aeroroof.vision.detect import detect_shingle, detect_tags
from aeroroof.vision.render import CameraRenderer
from aeroroof.vision.scene import Lighting
from aeroroof.vision.shingle import shingle_model
from aeroroof.vision.views import sample_view

P95 = 95.0
#: The classical mode's believed pose: off the truth along the roof by this (1 sigma, m); the
#: tracked mode's: by this (m, per axis) and this rotation (rad, per axis).
PRIOR_SIGMA_M = 0.1
TRACK_PRIOR_SIGMA_M = 0.005
TRACK_PRIOR_SIGMA_RAD = 0.005
#: Generator tag of the priors (not the views').
PRIOR_RNG_TAG = 16_004


def _med(x: np.ndarray | list) -> float:
    return float(np.median(x)) if len(x) else float("nan")


def _p95(x: np.ndarray | list) -> float:
    return float(np.percentile(x, P95)) if len(x) else float("nan")


def _errors(det, view, sm) -> tuple[float, float]:
    c_true = view.R_S2C @ sm.centre_S + view.t_S2C
    c_est = det.pose.R_M2C @ sm.centre_S + det.pose.t_M2C
    dR = det.pose.R_M2C @ view.R_S2C.T
    ang = np.degrees(np.arccos(np.clip((np.trace(dR) - 1) / 2, -1.0, 1.0)))
    return float(np.linalg.norm(c_est - c_true) * 1e3), float(ang)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=5, help="views per (slope, lighting)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--binning", type=int, default=1)
    ap.add_argument("--scene", choices=("roof", "lone"), default="roof")
    ap.add_argument(
        "--fixed-exposure", action="store_true", help="AEC off: the nominal 2 ms at unit gain"
    )
    args = ap.parse_args()
    import cv2

    cv2.setNumThreads(1)
    cam = CameraConfig(auto_exposure=not args.fixed_exposure)
    cam = cam if args.binning == 1 else cam.binned(args.binning)
    rows = defaultdict(list)  # (mode, key) -> list of (ok, err_mm, err_deg)
    render_ms, detect_ms, detect_wall_ms = [], [], []
    reasons = defaultdict(int)
    i = 0
    for slope in SLOPES_DEG:
        mission = load_mission(slope_deg=slope)
        sm = shingle_model(mission.shingle)
        scene = VisionSceneConfig(kind=args.scene)
        with CameraRenderer(mission, cam, tags=True, scene=scene, seed=args.seed) as r:
            for light in Lighting:
                r.set_lighting(light)
                for k in range(args.count):
                    d = DISTANCES_M[k % len(DISTANCES_M)]
                    view = sample_view(mission, cam, d, np.random.default_rng(args.seed + i))
                    t0 = time.perf_counter()
                    img = r.render(view.R_C2G, view.p_C_G, view.v_C_G, d, seed=args.seed + i)
                    render_ms.append((time.perf_counter() - t0) * 1e3)
                    prng = np.random.default_rng([args.seed + i, PRIOR_RNG_TAG])
                    off = view.R_S2C @ np.r_[prng.normal(0, PRIOR_SIGMA_M, 2), 0.0]
                    prior = (view.R_S2C, view.t_S2C + off)
                    dR, _ = cv2.Rodrigues(prng.normal(0, TRACK_PRIOR_SIGMA_RAD, 3))
                    good = (dR @ view.R_S2C, view.t_S2C + prng.normal(0, TRACK_PRIOR_SIGMA_M, 3))
                    for mode, fn in (
                        ("classical", lambda im, c, m, p=prior: detect_shingle(im, c, m, p)),
                        ("tracked", lambda im, c, m, p=good: detect_shingle(im, c, m, p, True)),
                        ("tags", detect_tags),
                    ):
                        t0, c0 = time.perf_counter(), time.process_time()
                        det = fn(img, cam, sm)
                        if mode == "classical":
                            detect_ms.append((time.process_time() - c0) * 1e3)
                            detect_wall_ms.append((time.perf_counter() - t0) * 1e3)
                        res = (det.ok, *(_errors(det, view, sm) if det.ok else (np.nan,) * 2))
                        if not det.ok:
                            reasons[(mode, det.reason.name)] += 1
                        for key in (light.value, f"{d:.2f}m", f"{slope:.0f}deg", "all"):
                            rows[(mode, key)].append(res)
                    i += 1
    keys = [c.value for c in Lighting] + [f"{d:.2f}m" for d in DISTANCES_M]
    keys += [f"{s:.0f}deg" for s in SLOPES_DEG] + ["all"]
    print(f"camera {cam.width_px}x{cam.height_px}, f {cam.f_px:.0f} px, {i} views")
    print(f"{'mode':10s} {'case':9s} {'n':>4s} {'rate':>6s} {'err_mm_med':>10s} "
          f"{'err_mm_p95':>10s} {'deg_med':>8s} {'deg_p95':>8s}")  # fmt: skip
    for mode in ("classical", "tracked", "tags"):
        for key in keys:
            a = np.array(rows[(mode, key)], float)
            if a.size == 0:
                continue
            ok = a[:, 0] > 0
            e, g = a[ok, 1], a[ok, 2]
            print(f"{mode:10s} {key:9s} {len(a):4d} {ok.mean():6.2f} {_med(e):10.2f} "
                  f"{_p95(e):10.2f} {_med(g):8.3f} {_p95(g):8.3f}")  # fmt: skip
    print("no fix:", dict(reasons))
    a = np.array(rows[("classical", "1.00m")], float).reshape(-1, 3)  # none with --count < 3
    e1 = a[a[:, 0] > 0, 1]
    rate = np.mean(np.array(rows[("classical", "all")], float)[:, 0])
    err = float(np.percentile(e1, P95)) if len(e1) else float("nan")
    print(f"render_ms median {np.median(render_ms):.0f} (wall); detect_ms (CPU, one thread) "
          f"median {np.median(detect_ms):.1f} p95 {np.percentile(detect_ms, P95):.1f}; wall "
          f"median {_med(detect_wall_ms):.1f} p95 {_p95(detect_wall_ms):.1f}")  # fmt: skip
    print(
        f"detect_rate={rate:.3f} pose_err_mm_1m={err:.2f} "
        f"detect_ms={np.median(detect_ms):.1f} render_ms={np.median(render_ms):.0f}"
    )


if __name__ == "__main__":
    main()
