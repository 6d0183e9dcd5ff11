"""aeroroof: autonomous aerial roofing with a nailgun-equipped multirotor."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("aeroroof")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0"

__all__ = ["__version__"]
