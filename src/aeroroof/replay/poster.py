"""The animated poster: a small GIF of a flight's key moments, for the run report.

:data:`POSTER_FRAMES` frames at :data:`POSTER_FRAME_S` s each (~10 s of GIF): a fifth spread
over the whole flight, the rest shared by the nails driven, each seen from
:data:`NAIL_WINDOW_S` before its fire to :data:`NAIL_AFTER_S` after (the approach, the press,
the nail going in); a flight with no nail driven is spread evenly. The chase camera at
:data:`POSTER_SIZE`, a shared 64-colour palette: well under 2 MB.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from PIL import Image

from aeroroof.replay.cameras import CameraName
from aeroroof.replay.frames import FrameRenderer
from aeroroof.replay.track import ReplayTrack

__all__ = ["POSTER_SIZE", "poster_times", "write_poster"]

POSTER_SIZE = (320, 240)
"""Poster width and height (pixels)."""
POSTER_FRAMES = 100
POSTER_FRAME_S = 0.1
"""Frames in the poster and the time each is shown (s): 10 s."""
OVERVIEW_SHARE = 0.2
"""Share of the frames spread over the whole flight."""
NAIL_WINDOW_S = 1.5
NAIL_AFTER_S = 0.5
"""Each nail is shown from this long before its fire to this long after (s)."""
PALETTE_COLOURS = 64


def poster_times(track: ReplayTrack, frames: int = POSTER_FRAMES) -> np.ndarray:
    """Flight times (s) of the poster's frames (module docstring), increasing, shape (frames,)."""
    t0, t1 = track.t0, float(track.t[-1])
    fires = sorted(n.t_fire for n in track.nails if np.isfinite(n.t_fire))
    if not fires:
        return np.linspace(t0, t1, frames)
    n_over = max(2, round(OVERVIEW_SHARE * frames))
    per_nail = (frames - n_over) // len(fires)
    ts = list(np.linspace(t0, t1, n_over + (frames - n_over) - per_nail * len(fires)))
    for tf in fires:
        ts.extend(np.linspace(max(t0, tf - NAIL_WINDOW_S), min(t1, tf + NAIL_AFTER_S), per_nail))
    return np.sort(np.asarray(ts))


def write_poster(
    track: ReplayTrack, out: Path, progress: Callable[[int, int], None] | None = None
) -> int:
    """Write the poster GIF of ``track`` to ``out``; returns the number of frames."""
    ts = poster_times(track)
    w, h = POSTER_SIZE
    images = []
    with FrameRenderer(track, CameraName.CHASE, w, h) as fr:
        for k, t in enumerate(ts):
            images.append(Image.fromarray(fr.frame(float(t))))
            if progress is not None:
                progress(k + 1, len(ts))
    palette = images[len(images) // 2].quantize(colors=PALETTE_COLOURS)
    frames = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    out = Path(out)
    tmp = out.with_name(f".{out.name}.partial")
    frames[0].save(
        tmp,
        format="GIF",
        save_all=True,
        append_images=frames[1:],
        duration=round(POSTER_FRAME_S * 1000),
        loop=0,
        optimize=True,
    )
    tmp.replace(out)
    return len(frames)
