"""Text drawn into the replay's frames (PIL): time, state, nail count, force, pose source."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from aeroroof.replay.track import ReplayPose, ReplayTrack

__all__ = ["caption_lines", "draw_panel", "draw_text_bar"]

#: Text height as a fraction of the frame height, and its smallest size (pixels).
TEXT_FRACTION = 0.042
TEXT_MIN_PX = 9
#: Bar: background grey level and opacity (0..255), text colour.
BAR_GREY = 0
BAR_ALPHA = 150
TEXT_RGB = (255, 255, 255)


@lru_cache(maxsize=16)
def _font(size: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    return ImageFont.load_default(size=size)


def caption_lines(track: ReplayTrack, pose: ReplayPose) -> list[str]:
    """Compose the overlay's lines at ``pose``: time, state and nails; force and pose source.

    Returns
    -------
    list of str
        Two lines.
    """
    n_total = len(track.nails)
    state = pose.state.upper() if pose.state else "-"
    force = float(np.linalg.norm(pose.f_tip_R))
    return [
        f"t {pose.t - track.t0:.2f} s   {state}   nail {pose.nail}/{n_total}",
        f"|F| {force:5.1f} N   pose: {track.pose_source}   {track.mission.name}",
    ]


def _size(height: int) -> int:
    return max(TEXT_MIN_PX, round(TEXT_FRACTION * height))


def draw_text_bar(frame: np.ndarray, lines: list[str], scale_height: int | None = None) -> None:
    """Draw ``lines`` on a translucent bar across the top of ``frame`` (H, W, 3) in place."""
    h = frame.shape[0]
    size = _size(scale_height or h)
    pad = max(2, size // 4)
    bar_h = min(h, len(lines) * (size + pad) + pad)
    region = frame[:bar_h]
    region[:] = (region.astype(np.uint16) * (255 - BAR_ALPHA) // 255 + BAR_GREY).astype(np.uint8)
    img = Image.fromarray(np.ascontiguousarray(region))
    draw = ImageDraw.Draw(img)
    for k, line in enumerate(lines):
        draw.text((pad, pad + k * (size + pad)), line, fill=TEXT_RGB, font=_font(size))
    region[:] = np.asarray(img)


def draw_panel(frame: np.ndarray, lines: list[str], scale_height: int) -> None:
    """Fill ``frame`` (H, W, 3) with a dark panel of text lines, in place."""
    frame[:] = 24
    size = _size(scale_height)
    pad = max(2, size // 3)
    img = Image.fromarray(np.ascontiguousarray(frame))
    draw = ImageDraw.Draw(img)
    for k, line in enumerate(lines):
        draw.text((pad, pad + k * (size + pad)), line, fill=TEXT_RGB, font=_font(size))
    frame[:] = np.asarray(img)
