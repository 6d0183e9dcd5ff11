"""Atomic output directories: written beside the target, renamed into place when complete.

Every command that writes a run, plan or analysis directory writes into a temporary sibling
(``.<name>.partial-<pid>``) and renames it to the target only after the last file is written,
so a failed or interrupted command leaves nothing that looks finished. An existing non-empty
target is refused unless ``overwrite`` (then it is replaced whole, never mixed with the new
files). Problems with the path itself (a file in the way, no permission) are found before any
long work starts, by :meth:`StagedDir.check`.
"""

from __future__ import annotations

import os
import shutil
import uuid
from pathlib import Path

from aeroroof.config.errors import ConfigError

__all__ = ["FAILED_SUFFIX", "StagedDir", "check_output_file"]

FAILED_SUFFIX = ".failed"
"""A kept failed output (``fly``'s evidence) is renamed to ``<target>.failed``."""


def _in_the_way(target: Path, overwrite: bool, option: str) -> None:
    if target.exists() and not target.is_dir():
        raise ConfigError(f"{option} {target}: exists and is not a directory")
    if target.is_dir() and any(target.iterdir()) and not overwrite:
        raise ConfigError(
            f"{option} {target}: exists and is not empty; choose another directory or pass "
            "--overwrite to replace it"
        )


class StagedDir:
    """An output directory written under a temporary name and renamed when complete.

    Parameters
    ----------
    target : Path
        Where the finished directory goes.
    overwrite : bool
        Replace an existing non-empty ``target`` (else refuse it).
    option : str
        The option that named ``target``, for messages (``-o``).
    """

    def __init__(self, target: Path, overwrite: bool = False, option: str = "-o") -> None:
        self.option = option
        self.overwrite = overwrite
        self.target = Path(target)
        if not self.target.resolve().name:
            raise ConfigError(f"{option} {target}: the file-system root cannot be an output")
        if not self.target.name or self.target.name in (".", ".."):
            self.target = self.target.resolve()  # ".", "..": a sibling needs a real name
        self.path = self.target.with_name(f".{self.target.name}.partial-{os.getpid()}")

    def check(self) -> Path:
        """Refuse a target in the way and create the temporary sibling (before long work).

        Returns
        -------
        Path
            The temporary directory to write into.

        Raises
        ------
        ConfigError
            The target is a file, or a non-empty directory without ``overwrite``, or its
            parent cannot be created or written.
        """
        _in_the_way(self.target, self.overwrite, self.option)
        for up in self.target.parents:
            if up.exists() and not up.is_dir():
                raise ConfigError(f"{self.option} {self.target}: {up} is a file, not a folder")
        try:
            self.target.parent.mkdir(parents=True, exist_ok=True)
            if self.path.exists():
                shutil.rmtree(self.path)
            self.path.mkdir()
            probe = self.path / f".probe-{uuid.uuid4().hex}"
            probe.write_bytes(b"")
            probe.unlink()
        except OSError as err:
            raise ConfigError(
                f"{self.option} {self.target}: cannot write there: {err.strerror or err}"
            ) from None
        return self.path

    def commit(self) -> Path:
        """Rename the finished temporary directory to the target (replacing it if allowed).

        Returns
        -------
        Path
            The target.
        """
        _in_the_way(self.target, self.overwrite, self.option)
        old = None
        if self.target.is_dir():
            old = self.target.with_name(f".{self.target.name}.old-{os.getpid()}")
            self.target.rename(old)
        self.path.rename(self.target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        return self.target

    def discard(self) -> None:
        """Remove the temporary directory (a failed or interrupted command)."""
        shutil.rmtree(self.path, ignore_errors=True)

    def keep_failed(self) -> Path:
        """Keep the temporary directory as ``<target>.failed`` (evidence of a failed run).

        Returns
        -------
        Path
            Where it now is (an older ``.failed`` directory there is replaced).
        """
        failed = self.target.with_name(self.target.name + FAILED_SUFFIX)
        if failed.exists():
            shutil.rmtree(failed, ignore_errors=True)
        self.path.rename(failed)
        return failed


def check_output_file(path: Path, option: str = "-o") -> None:
    """Refuse an output file path that is a directory or whose folder cannot be written.

    Parameters
    ----------
    path : Path
        The file to be written.
    option : str
        The option that named it.

    Raises
    ------
    ConfigError
        ``path`` is a directory, or its folder is missing or not writable.
    """
    if path.is_dir():
        raise ConfigError(f"{option} {path}: is a directory; expected a file name")
    parent = path.parent
    if not parent.is_dir():
        raise ConfigError(f"{option} {path}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise ConfigError(f"{option} {path}: folder {parent} is not writable")
