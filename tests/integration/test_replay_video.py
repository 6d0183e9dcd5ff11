"""`aeroroof replay --video`: frames of a recorded flight, checked against the record.

Small renders (160x120, 320x240) of a 4 s run directory with a known path
(:mod:`support.replay_runs`): the pictures are checked against where the record says the
vehicle and the nails are, projected with the camera's own pose and field of view (a pinhole
model written out in the test, not the renderer's).
"""

from __future__ import annotations

import math
from pathlib import Path

import av
import numpy as np
import pytest

from aeroroof.replay.cameras import CameraName, camera_extrinsics
from aeroroof.replay.frames import FrameRenderer
from aeroroof.replay.track import ReplayTrack, read_track
from aeroroof.replay.video import VideoOptions, frame_times, write_video
from aeroroof.sim.frames import mj_from_ned
from support.replay_runs import FIRE_T, write_hover_run

W, H = 160, 120


@pytest.fixture(scope="module")
def track(tmp_path_factory: pytest.TempPathFactory) -> ReplayTrack:
    return read_track(write_hover_run(tmp_path_factory.mktemp("hover")))


def _pinhole(view: object, fovy_deg: float, w: int, h: int, p_W: np.ndarray) -> np.ndarray:
    """Pixel (u right, v down) of a point seen by a camera at pos looking along -z_C."""
    pos, R_C2W = camera_extrinsics(view)  # type: ignore[arg-type]
    x, y, z = R_C2W.T @ (np.asarray(p_W) - pos)
    f = (h / 2) / math.tan(math.radians(fovy_deg) / 2)
    return np.array([w / 2 + f * x / -z, h / 2 - f * y / -z])


def test_frames_are_not_blank_and_change_when_the_vehicle_moves(track: ReplayTrack) -> None:
    with FrameRenderer(track, CameraName.CHASE, W, H, overlay=False) as fr:
        a, b = fr.frame(2.0).astype(float), fr.frame(3.5).astype(float)
        still = fr.frame(0.5).astype(float), fr.frame(0.9).astype(float)
    assert a.shape == (H, W, 3)
    assert a.std() > 10.0 and b.std() > 10.0  # not one flat colour
    # the chase camera follows: the vehicle stays, the scene behind it shifts
    assert np.abs(a - b).mean() > 2.0
    # nothing moves while hovering before the fire: the same picture
    assert np.array_equal(still[0], still[1])


def test_side_camera_sees_the_vehicle_where_the_record_puts_it(track: ReplayTrack) -> None:
    """The vehicle's pixel centroid follows the projection of the recorded position."""
    times = (2.0, 2.5, 3.0, 3.5)
    cents, projs = [], []
    with FrameRenderer(track, CameraName.SIDE, W, H, overlay=False) as fr:
        fovy = float(fr.rm.model.vis.global_.fovy)
        for t in times:
            seg = fr.segmentation(t)
            v, u = np.nonzero(np.isin(seg, fr.rm.vehicle_geoms))
            assert u.size > 50, f"vehicle not seen at t={t}"
            assert 0 < u.min() and u.max() < W - 1, "vehicle cut by the frame: test geometry"
            pose = fr.pose(t)
            cents.append([u.mean(), v.mean()])
            projs.append(_pinhole(fr.view(CameraName.SIDE, pose), fovy, W, H,
                                  mj_from_ned(pose.p_G)))  # fmt: skip
    cents, projs = np.array(cents), np.array(projs)
    d_c, d_p = cents[-1] - cents[0], projs[-1] - projs[0]
    assert np.linalg.norm(d_p) > 20.0  # the motion is large in the picture
    cos = d_c @ d_p / (np.linalg.norm(d_c) * np.linalg.norm(d_p))
    assert cos > math.cos(math.radians(10.0))
    assert 0.85 < np.linalg.norm(d_c) / np.linalg.norm(d_p) < 1.15
    # the centroid is the frame's middle, where the projected origin is (tool and props
    # around it shift it by a few pixels)
    assert np.max(np.linalg.norm(cents - projs, axis=1)) < 0.05 * W


def test_nail_appears_at_its_recorded_point_only_after_its_fire_time(track: ReplayTrack) -> None:
    w, h = 320, 240
    with FrameRenderer(track, CameraName.TOOL, w, h, overlay=False) as fr:
        before = fr.frame(FIRE_T - 0.1).astype(int)
        early = fr.frame(0.2).astype(int)
        after = fr.frame(FIRE_T + 0.5).astype(int)  # the press force ended at FIRE_T + 0.2
        pose = fr.pose(FIRE_T + 0.5)
        nail_W = fr.rm.roof_to_world(track.nails[0].p_R)
        uv = _pinhole(fr.view(CameraName.TOOL, pose), float(fr.rm.model.vis.global_.fovy), w, h,
                      nail_W)  # fmt: skip
    assert np.array_equal(before, early)  # no nail yet, nothing else changed
    changed = np.abs(after - before).sum(axis=-1) > 30
    v, u = np.nonzero(changed)
    assert 3 < u.size < 0.01 * w * h  # a small mark
    assert np.hypot(u.mean() - uv[0], v.mean() - uv[1]) < 3.0


@pytest.mark.parametrize("camera", [CameraName.CHASE, CameraName.ALL])
def test_mp4_decodes_with_duration_times_fps_over_speed_frames(
    track: ReplayTrack, tmp_path: Path, camera: CameraName
) -> None:
    opts = VideoOptions(camera=camera, fps=5.0, width=96, height=64, speed=2.0)
    out = tmp_path / "v.mp4"
    n = write_video(track, out, opts)
    with av.open(str(out)) as c:
        s = c.streams.video[0]
        frames = [f for f in c.decode(s)]
        assert (s.codec_context.name, s.width, s.height) == ("h264", 96, 64)
        assert float(s.average_rate) == pytest.approx(5.0)
    expected = track.duration * opts.fps / opts.speed  # 4 s * 5 fps / 2 = 10
    assert abs(len(frames) - expected) <= 1 and len(frames) == n
    assert frames[0].to_ndarray(format="rgb24").std() > 10.0


def test_frame_times_cover_the_flight_at_speed_over_fps() -> None:
    ts = frame_times(10.0, 3.0, 30.0, 1.5)
    assert ts.size == 61 and ts[0] == 10.0 and ts[-1] == pytest.approx(13.0)
    assert np.allclose(np.diff(ts), 1.5 / 30.0)


OSMESA = any(Path(d, "libOSMesa.so.8").exists() or Path(d, "libOSMesa.so.6").exists()
             for d in ("/usr/lib/x86_64-linux-gnu", "/usr/lib64", "/usr/lib"))  # fmt: skip


@pytest.mark.skipif(not OSMESA, reason="libosmesa6 not installed")
def test_osmesa_draws_the_same_picture_as_egl(track: ReplayTrack, tmp_path: Path) -> None:
    """MUJOCO_GL chooses the context (checked at import, so in a fresh process)."""
    import os
    import subprocess
    import sys

    code = (
        "import sys, numpy as np\n"
        "from aeroroof.replay.frames import FrameRenderer\n"
        "from aeroroof.replay.track import read_track\n"
        f"fr = FrameRenderer(read_track({str(track.path)!r}), 'side', {W}, {H}, overlay=False)\n"
        f"np.save({str(tmp_path / 'f.npy')!r}, fr.frame(3.0)); print(fr.backend)\n"
    )
    env = dict(os.environ, MUJOCO_GL="osmesa")
    env.pop("PYOPENGL_PLATFORM", None)  # set to 'egl' in this process by mujoco.egl
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       timeout=120)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "osmesa"
    other = np.load(tmp_path / "f.npy").astype(int)
    with FrameRenderer(track, CameraName.SIDE, W, H, overlay=False) as fr:
        here = fr.frame(3.0).astype(int)
    # both rasterise on the CPU with Mesa: the same picture up to rounding at a few edges
    assert np.mean(np.abs(other - here).sum(axis=-1) > 30) < 0.01


def test_caption_states_time_state_nail_and_force(track: ReplayTrack) -> None:
    from aeroroof.replay.overlay import caption_lines

    before = caption_lines(track, track.at(FIRE_T - 0.5))
    press = caption_lines(track, track.at(FIRE_T + 0.1))
    assert before[0].split() == ["t", "0.50", "s", "CONTACT", "nail", "0/4"]
    assert press[0].split() == ["t", "1.10", "s", "FIRED", "nail", "1/4"]
    assert press[1].startswith("|F|  30.0 N") and "pose: truth" in press[1]
