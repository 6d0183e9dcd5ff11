"""MAVLink2 signing keys: read from a file, never logged, never echoed.

A key file holds either 64 hexadecimal digits (the 32-byte key), exactly 32 raw bytes, or a
passphrase (one line of text), from which the key is ``sha256(passphrase)`` as MAVProxy's
``signing setup`` derives it. :class:`SigningKey` keeps the bytes out of ``repr`` and ``str``.
"""

from __future__ import annotations

import hashlib
import string
import time
from dataclasses import dataclass, field
from pathlib import Path

from aeroroof.config.loader import ConfigError

__all__ = [
    "KEY_BYTES",
    "SIGNING_EPOCH_UNIX_S",
    "SigningKey",
    "load_signing_key",
    "signing_timestamp_now",
]

KEY_BYTES = 32
"""Length of a MAVLink2 signing key (bytes)."""
SIGNING_EPOCH_UNIX_S = 1420070400
"""MAVLink2 signing timestamps count from 2015-01-01T00:00:00Z (Unix time, s)."""
SIGNING_TICKS_PER_S = 100_000
"""Signing timestamp unit: 10 microseconds."""


@dataclass(frozen=True)
class SigningKey:
    """A 32-byte signing secret; its bytes never appear in ``repr``/``str``."""

    secret: bytes = field(repr=False)
    source: str = "<memory>"

    def __post_init__(self) -> None:
        """Check the key's length (its bytes stay out of the message)."""
        if len(self.secret) != KEY_BYTES:
            raise ConfigError(
                f"signing key from {self.source}: expected {KEY_BYTES} bytes, got "
                f"{len(self.secret)}"
            )

    def __str__(self) -> str:
        """Name where the key came from, never its bytes."""
        return f"signing key from {self.source}"

    @property
    def fingerprint(self) -> str:
        """First 8 hex digits of sha256(key): identifies a key in logs without revealing it."""
        return hashlib.sha256(b"aeroroof-key-id" + self.secret).hexdigest()[:8]

    @classmethod
    def from_passphrase(cls, passphrase: str, source: str = "<passphrase>") -> SigningKey:
        """Derive the key from a passphrase as MAVProxy does: sha256 of its UTF-8 bytes."""
        return cls(hashlib.sha256(passphrase.encode("utf-8")).digest(), source)


def load_signing_key(path: str | Path) -> SigningKey:
    """Read a key file (64 hex digits, 32 raw bytes or a passphrase line).

    Raises
    ------
    ConfigError
        The file is missing, unreadable or empty; the message names the file, not the key.
    """
    p = Path(path)
    source = str(p)
    try:
        raw = p.read_bytes()
    except OSError as err:
        raise ConfigError(f"signing key file {source}: cannot read: {err.strerror}") from None
    printable = set(string.printable.encode())
    if len(raw) == KEY_BYTES and not all(b in printable for b in raw):
        return SigningKey(raw, source)
    try:
        text = raw.decode("utf-8").strip()
    except UnicodeDecodeError:
        raise ConfigError(
            f"signing key file {source}: expected 64 hex digits, {KEY_BYTES} raw bytes or a "
            f"passphrase line; got {len(raw)} bytes that are not text"
        ) from None
    if not text:
        raise ConfigError(f"signing key file {source}: empty")
    if len(text) == 2 * KEY_BYTES and all(c in string.hexdigits for c in text):
        return SigningKey(bytes.fromhex(text), source)
    return SigningKey.from_passphrase(text, source)


def signing_timestamp_now() -> int:
    """Return the current MAVLink2 signing timestamp (10 us ticks since 2015-01-01 UTC)."""
    return int(max(time.time() - SIGNING_EPOCH_UNIX_S, 0.0) * SIGNING_TICKS_PER_S)
