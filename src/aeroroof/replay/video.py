"""The replay video: frame times, and H.264 MP4 (PyAV's libx264) from the frame renderer.

Frame ``k`` shows the flight at ``t0 + k * speed / fps`` for ``k = 0 .. floor(duration * fps /
speed)``: one frame per ``1/fps`` s of video, ``speed`` s of flight per s of video. The MP4 is
H.264 in yuv420p (what browsers play inline), constant frame rate ``fps``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from aeroroof.replay.cameras import CameraName
from aeroroof.replay.deps import require
from aeroroof.replay.frames import FrameRenderer
from aeroroof.replay.quality import RenderQuality
from aeroroof.replay.track import ReplayTrack

__all__ = ["VideoOptions", "frame_times", "write_video"]

#: x264 preset (speed against size: ``veryfast`` encodes 640x480 at several hundred fps on
#: one core, so rendering, not encoding, bounds the replay; see bench/render_speed.py) and
#: constant rate factor (23: x264's default quality).
X264_PRESET = "veryfast"
X264_CRF = 23


@dataclass(frozen=True)
class VideoOptions:
    """What ``--camera``, ``--fps``, ``--size`` and ``--speed`` set.

    Attributes
    ----------
    camera : CameraName
        Camera (default chase).
    fps : float
        Frames per second of video (default 30).
    width, height : int
        Frame size (pixels, default 640 x 480).
    speed : float
        Seconds of flight per second of video (default 1: real time).
    """

    camera: CameraName = CameraName.CHASE
    fps: float = 30.0
    width: int = 640
    height: int = 480
    speed: float = 1.0


def frame_times(t0: float, duration: float, fps: float, speed: float) -> np.ndarray:
    """Flight times (s) of the video's frames, shape (floor(duration * fps / speed) + 1,)."""
    n = math.floor(duration * fps / speed + 1e-9) + 1
    return t0 + np.arange(n) * (speed / fps)


def write_video(
    track: ReplayTrack,
    out: Path,
    opts: VideoOptions,
    progress: Callable[[int, int], None] | None = None,
    times: np.ndarray | None = None,
    quality: RenderQuality | None = None,
    preset: str = X264_PRESET,
) -> int:
    """Render ``track`` and write it as an H.264 MP4 to ``out``.

    Parameters
    ----------
    track : ReplayTrack
        The flight.
    out : Path
        The .mp4 to write (written next to it as a partial file, then renamed).
    opts : VideoOptions
        Camera, frame rate, size and speed.
    progress : callable, optional
        Called with (frames done, frames total) after each frame.
    times : ndarray, optional
        Flight times of the frames (s); default :func:`frame_times` of the whole flight.
    quality : RenderQuality, optional
        Rendering switches (default: the replay's).
    preset : str
        x264 preset (default :data:`X264_PRESET`).

    Returns
    -------
    int
        Frames written.
    """
    av = require("av", "replay", "the replay video")
    ts = frame_times(track.t0, track.duration, opts.fps, opts.speed) if times is None else times
    out = Path(out)
    tmp = out.with_name(f".{out.name}.partial")
    rate = Fraction(opts.fps).limit_denominator(1001)
    with FrameRenderer(track, opts.camera, opts.width, opts.height, quality=quality) as fr:
        container = av.open(str(tmp), mode="w", format="mp4")
        try:
            stream = container.add_stream("libx264", rate=rate)
            stream.width, stream.height = opts.width, opts.height
            stream.pix_fmt = "yuv420p"
            stream.options = {"preset": preset, "crf": str(X264_CRF)}
            for k, t in enumerate(ts):
                frame = av.VideoFrame.from_ndarray(fr.frame(float(t)), format="rgb24")
                for packet in stream.encode(frame):
                    container.mux(packet)
                if progress is not None:
                    progress(k + 1, len(ts))
            for packet in stream.encode():
                container.mux(packet)
        except BaseException:
            container.close()
            tmp.unlink(missing_ok=True)
            raise
        container.close()
    tmp.replace(out)
    return len(ts)
