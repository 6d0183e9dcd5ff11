"""Benchmark: frames per second of ``aeroroof replay --video`` at 640x480 (render + encode).

The flight is the bundled 30 deg mission's plan flown exactly (the vehicle on its planned
path, the nails at their planned points and contact times): what is drawn is a real mission's
scene, without flying it first. Each configuration runs in its own process (Mesa reads
``LP_NUM_THREADS`` when it loads), writes an MP4 of ``--frames`` frames through the replay's
own writer (:func:`aeroroof.replay.video.write_video`, chase camera, overlay on) and times
the frames after ``--warmup`` (the GL context, the model and the encoder's start excluded).
The first configuration is the replay's default (the one the target is for); the others each
change one thing: shadows, reflections, no skybox, 4x multisampling, a 1920x1080 offscreen
buffer, llvmpipe threads 1 / 2, x264 presets ultrafast / medium, the ``all`` camera.

``render_only`` times the frames without the encoder. Each configuration runs ``--repeat``
times, interleaved, and reports its median (the machine is shared).

Target on the 2-core machine: >= 20 fps. Last line: ``fps=<default configuration, median>``.
Run: ``python bench/render_speed.py [--frames N] [--repeat N] [--only NAME]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CONFIGS: dict[str, tuple[dict[str, object], dict[str, str]]] = {
    # name: (overrides of the default quality / camera / preset, environment)
    "default": ({}, {}),
    "shadows": ({"shadows": True}, {}),
    "reflections": ({"reflections": True}, {}),
    "no_skybox": ({"skybox": False}, {}),
    "msaa4": ({"multisamples": 4}, {}),
    "buffer_1080p": ({"buffer_px": [1920, 1080]}, {}),
    "lp_threads_1": ({}, {"LP_NUM_THREADS": "1"}),
    "lp_threads_2": ({}, {"LP_NUM_THREADS": "2"}),
    "x264_ultrafast": ({"preset": "ultrafast"}, {}),
    "x264_medium": ({"preset": "medium"}, {}),
    "camera_all": ({"camera": "all"}, {}),
    "render_only": ({"encode": False}, {}),
}


def _planned_track() -> object:
    """The bundled mission's plan as a replay track (module docstring)."""
    import numpy as np

    from aeroroof.config.loader import load_mission
    from aeroroof.guidance.plan import plan_mission
    from aeroroof.replay.track import PoseSource, ReplayNail, ReplayTrack

    mission = load_mission(None, 30.0, "ideal")
    plan = plan_mission(mission)
    t = np.arange(0.0, plan.duration, 0.01)
    s = plan.sample(t)
    n = t.size
    ypr = np.column_stack([s.yaw, np.zeros(n), np.zeros(n)])
    nails = tuple(ReplayNail(w.nail, np.asarray(w.p_nail_R, float), w.t_contact)
                  for w in plan.windows)  # fmt: skip
    state = np.array(["flight"] * n, dtype=object)
    return ReplayTrack(Path("."), mission, PoseSource.TRUTH, t, s.p, ypr, s.p, s.p, s.p,
                       np.zeros(n), np.zeros((n, 3)), state, nails, (), "sim")  # fmt: skip


def _child(name: str, frames: int, warmup: int) -> None:
    from aeroroof.replay.cameras import CameraName
    from aeroroof.replay.quality import RenderQuality
    from aeroroof.replay.video import X264_PRESET, VideoOptions, write_video

    over = dict(CONFIGS[name][0])
    encode = bool(over.pop("encode", True))
    camera = CameraName(str(over.pop("camera", "chase")))
    preset = str(over.pop("preset", X264_PRESET))
    if "buffer_px" in over:
        over["buffer_px"] = tuple(over["buffer_px"])  # type: ignore[arg-type]
    quality = RenderQuality(**over)  # type: ignore[arg-type]
    track = _planned_track()
    t0 = float(track.t0)  # type: ignore[attr-defined]
    # frames spread over the mission (take-off, approaches, contact, landing), not one pose
    import numpy as np

    times = np.linspace(t0, t0 + track.duration, warmup + frames)  # type: ignore[attr-defined]
    stamps: list[float] = []
    if not encode:  # the frames alone: pose, draw, read back, overlay
        from aeroroof.replay.frames import FrameRenderer

        with FrameRenderer(track, camera, 640, 480, quality=quality) as fr:  # type: ignore[arg-type]
            for t in times:
                fr.frame(float(t))
                stamps.append(time.perf_counter())
        print(json.dumps({"name": name, "fps": frames / (stamps[-1] - stamps[warmup - 1])}))
        return
    with tempfile.TemporaryDirectory() as d:
        write_video(track, Path(d) / "b.mp4", VideoOptions(camera=camera), times=times,  # type: ignore[arg-type]
                    progress=lambda k, n: stamps.append(time.perf_counter()),
                    quality=quality, preset=preset)  # fmt: skip
    fps = frames / (stamps[-1] - stamps[warmup - 1])
    print(json.dumps({"name": name, "fps": fps}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=150, help="frames timed per configuration")
    ap.add_argument("--warmup", type=int, default=10, help="frames before the timing starts")
    ap.add_argument("--only", choices=sorted(CONFIGS), help="run one configuration")
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs per configuration, interleaved; the median is reported")  # fmt: skip
    ap.add_argument("--child", choices=sorted(CONFIGS), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        _child(args.child, args.frames, args.warmup)
        return
    names = [args.only] if args.only else list(CONFIGS)
    gl = os.environ.get("MUJOCO_GL", "(unset: egl)")
    print(f"machine: {platform.machine()}, {os.cpu_count()} cpus, python "
          f"{platform.python_version()}, MUJOCO_GL={gl}")  # fmt: skip
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    runs: dict[str, list[float]] = {n: [] for n in names}
    for _ in range(args.repeat):  # interleaved, so a busy spell on the machine hits all alike
        for name in names:
            env = dict(os.environ, **CONFIGS[name][1])
            cmd = [sys.executable, __file__, "--child", name, "--frames", str(args.frames),
                   "--warmup", str(args.warmup)]  # fmt: skip
            out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
            runs[name].append(json.loads(out.strip().splitlines()[-1])["fps"])
    results = {n: statistics.median(v) for n, v in runs.items()}
    for name in names:
        fps = results[name]
        spread = " ".join(f"{x:.1f}" for x in runs[name])
        print(
            f"{name:16s} {fps:7.1f} fps  ({fps / results[names[0]]:.2f}x {names[0]}; runs {spread})"
        )
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(f"fps={results[names[0]]:.1f}")


if __name__ == "__main__":
    main()
