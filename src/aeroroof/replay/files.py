"""File names the replay writes into a run directory (a contract with the run report).

``aeroroof simulate --video`` (and ``demo --video``) writes :data:`VIDEO_FILE`,
:data:`POSTER_FILE` and :data:`MCAP_FILE` into the run directory; the run and campaign reports
embed and link these files by these names.
"""

from __future__ import annotations

__all__ = ["MCAP_FILE", "POSTER_FILE", "RRD_FILE", "VIDEO_FILE"]

VIDEO_FILE = "replay.mp4"
"""The flight's H.264 video (chase camera) in the run directory."""
POSTER_FILE = "replay_poster.gif"
"""A small animated GIF of the key moments (the report's poster for the video)."""
MCAP_FILE = "replay.mcap"
"""The flight for Foxglove (frame transforms, 3D scene, plots, logs)."""
RRD_FILE = "replay.rrd"
"""The flight for rerun (the ``rrd`` extra)."""
