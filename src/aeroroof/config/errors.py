"""The error every bad input becomes (exit code 2 with its message, no traceback)."""

from __future__ import annotations

__all__ = ["ConfigError"]


class ConfigError(ValueError):
    """A mission or campaign file that cannot be used; the message is for the user."""
