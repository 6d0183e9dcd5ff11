"""The replay's command-line choices, importable without the simulator (the parser needs them)."""

from __future__ import annotations

from enum import StrEnum

__all__ = ["CameraName"]


class CameraName(StrEnum):
    """``--camera`` choices (:mod:`aeroroof.replay.cameras` says where each looks from)."""

    CHASE = "chase"
    SIDE = "side"
    TOOL = "tool"
    ALL = "all"
