"""The "Replay" section of a run's report: the flight video inline, its poster, the files.

``aeroroof replay`` and ``simulate --video`` leave in the run directory an H.264 MP4
(:data:`VIDEO_FILE`), an animated GIF poster (:data:`POSTER_FILE`), a Foxglove recording
(:data:`MCAP_FILE`) and a rerun recording (:data:`RRD_FILE`). The page links the video
relatively (a file beside the page, not embedded: a clip is megabytes) and embeds the poster
as a data URI, so a page mailed without its folder still shows the flight moving. A run with
none of the files gets no section.
"""

from __future__ import annotations

import os
from pathlib import Path
from urllib.parse import quote

from aeroroof.analysis.html import (
    fmt_bytes,
    html_file_links,
    html_image,
    html_section,
    html_video,
)
from aeroroof.replay.files import MCAP_FILE, POSTER_FILE, RRD_FILE, VIDEO_FILE

__all__ = [
    "MCAP_FILE",
    "POSTER_EMBED_MAX_BYTES",
    "POSTER_FILE",
    "RRD_FILE",
    "VIDEO_FILE",
    "replay_section",
]

POSTER_EMBED_MAX_BYTES = 4_000_000
"""Largest poster embedded in the page (bytes); a bigger one is linked instead, so that a
report stays a few megabytes at most (a poster is meant to be a few hundred kB)."""


def _url(run_dir: Path, page_dir: Path, name: str) -> str:
    """URL of ``run_dir/name`` relative to a page in ``page_dir`` (POSIX, percent-quoted)."""
    rel = os.path.relpath(run_dir.resolve() / name, page_dir.resolve())
    return quote(Path(rel).as_posix())


def replay_section(run_dir: Path, page_dir: Path) -> str | None:
    """Build the section showing a run's replay files; None when the run has none.

    Parameters
    ----------
    run_dir : Path
        The run directory.
    page_dir : Path
        The folder the report is written into (its links are relative to it).

    Returns
    -------
    str or None
        An ``html_section``: the ``<video>`` (when :data:`VIDEO_FILE` exists, with the poster
        as its still), the animated poster embedded (when :data:`POSTER_FILE` exists) and
        links to the files with their sizes.
    """
    video, poster, mcap, rrd = (run_dir / n for n in (VIDEO_FILE, POSTER_FILE, MCAP_FILE, RRD_FILE))
    present = [p for p in (video, mcap, rrd, poster) if p.is_file()]
    if not present:
        return None
    body = []
    if video.is_file():
        body.append(
            html_video(
                _url(run_dir, page_dir, VIDEO_FILE),
                f"the flight ({VIDEO_FILE}, beside this page; plays here when the page is "
                "opened from its folder)",
                poster=_url(run_dir, page_dir, POSTER_FILE) if poster.is_file() else "",
            )
        )
    if poster.is_file():
        size = poster.stat().st_size
        if size <= POSTER_EMBED_MAX_BYTES:
            body.append(html_image(poster, "animated poster of the flight", "animated poster"))
        else:
            body.append(
                f'<p class="note">The poster ({fmt_bytes(size)}) is too large to embed '
                f"(over {fmt_bytes(POSTER_EMBED_MAX_BYTES)}): see the link below.</p>"
            )
    links = [(_url(run_dir, page_dir, p.name), p.name, p.stat().st_size) for p in present]
    body.append(html_file_links(links))
    if mcap.is_file():
        body.append(
            f'<p class="note">{MCAP_FILE}: open it in Foxglove (frames, 3D scene, '
            "setpoint/estimate/truth plots, state log).</p>"
        )
    if rrd.is_file():
        body.append(f'<p class="note">{RRD_FILE}: open it with the rerun viewer.</p>')
    return html_section("Replay", "\n".join(body))
