"""The nailgun on the companion computer's GPIO (implements ``Nailer``), with libgpiod 2.x.

A relay output line drives the trigger (active high: line high = relay closed) and an input
line reads the tooltip limit switch, debounced in software (a reading counts once it has been
stable for ``debounce_s``; the kernel's debounce is also requested where the chip has it).

Safety: the relay line is requested low, and driven low again on :meth:`GpioNailer.close`, on
leaving the ``with`` block (also by an exception), at interpreter exit (``atexit``) and on
SIGINT, SIGTERM and SIGHUP (then the previous handler runs). The nailgun cannot report a fire,
so :meth:`poll_fired` is always empty; the executive counts a fire from the hold time.
"""

from __future__ import annotations

import atexit
import signal
import threading
import time
from collections.abc import Callable
from datetime import timedelta
from pathlib import Path
from types import FrameType, TracebackType
from typing import Any, Protocol

from pydantic import Field

from aeroroof.config.base import Frozen
from aeroroof.config.loader import ConfigError
from aeroroof.interfaces import FireEvent

__all__ = ["GpioLines", "GpioNailer", "GpioNailerConfig", "LineIO", "open_gpiod_lines"]

CONSUMER = "aeroroof-nailer"
"""Consumer label of the requested lines (shown by ``gpioinfo``)."""
SAFE_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
"""Signals on which the relay is opened before the previous handler runs."""


class GpioNailerConfig(Frozen):
    """Chip and lines of the nailer (``gpioinfo`` lists them)."""

    chip: str = Field("/dev/gpiochip0", min_length=1, description="GPIO chip device path")
    relay_line: int = Field(17, ge=0, le=1023, description="relay output line offset")
    switch_line: int = Field(27, ge=0, le=1023, description="limit-switch input line offset")
    switch_active_low: bool = Field(
        True, description="switch reads low when pressed (to ground, with the pull-up)"
    )
    switch_pull_up: bool = Field(True, description="enable the input's pull-up bias")
    debounce_s: float = Field(
        0.01, ge=0.0, le=1.0, description="switch must be stable this long to count (s)"
    )


class LineIO(Protocol):
    """Reading and driving lines by offset (libgpiod's LineRequest, or a test double)."""

    def get(self, offset: int) -> bool:
        """Physical level: True high."""
        ...

    def set(self, offset: int, high: bool) -> None:
        """Drive an output line."""
        ...

    def release(self) -> None:
        """Give the lines back to the kernel."""
        ...


class GpioLines:
    """:class:`LineIO` over a ``gpiod.LineRequest`` (levels as physical high/low)."""

    def __init__(self, request: Any, value_cls: Any) -> None:
        self._req = request
        self._value = value_cls

    def get(self, offset: int) -> bool:
        """Read the physical level of line ``offset``: True high."""
        return self._req.get_value(offset) == self._value.ACTIVE

    def set(self, offset: int, high: bool) -> None:
        """Drive output line ``offset`` high (True) or low (False)."""
        self._req.set_value(offset, self._value.ACTIVE if high else self._value.INACTIVE)

    def release(self) -> None:
        """Give the lines back to the kernel."""
        self._req.release()


def open_gpiod_lines(cfg: GpioNailerConfig) -> GpioLines:
    """Request the relay line (output, low) and the switch line (input) with libgpiod 2.x.

    Raises
    ------
    ConfigError
        gpiod is not installed, the chip does not exist, or a line cannot be requested.
    """
    try:
        import gpiod
        from gpiod.line import Bias, Direction, Value
    except ImportError:
        raise ConfigError(
            "--relay gpio needs libgpiod's Python binding: pip install gpiod"
        ) from None
    if not Path(cfg.chip).exists():
        raise ConfigError(f"gpio chip {cfg.chip}: no such device (see `gpiodetect`)")
    settings: dict[Any, Any] = {
        cfg.relay_line: gpiod.LineSettings(direction=Direction.OUTPUT, output_value=Value.INACTIVE),
        cfg.switch_line: gpiod.LineSettings(
            direction=Direction.INPUT,
            bias=Bias.PULL_UP if cfg.switch_pull_up else Bias.DISABLED,
            debounce_period=timedelta(seconds=cfg.debounce_s),
        ),
    }
    try:
        req = gpiod.request_lines(cfg.chip, consumer=CONSUMER, config=settings)
    except (OSError, ValueError) as err:
        raise ConfigError(
            f"gpio chip {cfg.chip}: cannot request lines {cfg.relay_line} (relay) and "
            f"{cfg.switch_line} (switch): {err}"
        ) from None
    return GpioLines(req, Value)


class GpioNailer:
    """Relay and limit switch on GPIO lines (implements ``Nailer``).

    Parameters
    ----------
    config
        Chip, lines, polarity and debounce.
    lines
        Line access; default: request them with libgpiod (:func:`open_gpiod_lines`).
    clock
        Monotonic clock for the debounce (s); ``time.monotonic`` by default.
    install_signal_handlers
        Open the relay on SIGINT/SIGTERM/SIGHUP (only possible from the main thread).
    """

    def __init__(
        self,
        config: GpioNailerConfig | None = None,
        lines: LineIO | None = None,
        clock: Callable[[], float] = time.monotonic,
        install_signal_handlers: bool = True,
    ) -> None:
        self.config = config or GpioNailerConfig()
        self._lines = lines if lines is not None else open_gpiod_lines(self.config)
        self._clock = clock
        self._lock = threading.Lock()
        self._closed_relay = False
        self._released = False
        self._raw = self._read_raw()
        self._raw_since = clock()
        self._stable = self._raw
        self._lines.set(self.config.relay_line, False)
        self._previous: dict[int, Any] = {}
        atexit.register(self.close)
        if install_signal_handlers and threading.current_thread() is threading.main_thread():
            for sig in SAFE_SIGNALS:
                self._previous[sig] = signal.signal(sig, self._on_signal)

    def _read_raw(self) -> bool:
        high = self._lines.get(self.config.switch_line)
        return (not high) if self.config.switch_active_low else high

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        self.open_relay()
        prev = self._previous.get(signum)
        if callable(prev):
            prev(signum, frame)
        elif prev == signal.SIG_DFL:
            signal.signal(signum, signal.SIG_DFL)
            signal.raise_signal(signum)

    def open_relay(self) -> None:
        """Drive the relay line low now (safe from signal handlers and other threads)."""
        self._closed_relay = False
        if not self._released:
            self._lines.set(self.config.relay_line, False)

    # ------------------------------------------------------------------ Nailer
    def switch_pressed(self) -> bool:
        """Debounced switch: a new reading counts once stable for ``debounce_s``."""
        with self._lock:
            now = self._clock()
            raw = self._read_raw()
            if raw != self._raw:
                self._raw, self._raw_since = raw, now
            if raw != self._stable and now - self._raw_since >= self.config.debounce_s:
                self._stable = raw
            return self._stable

    def set_relay(self, closed: bool) -> None:
        """Drive the relay line high (closed) or low (open)."""
        if self._released:
            return
        self._closed_relay = bool(closed)
        self._lines.set(self.config.relay_line, bool(closed))

    def relay_closed(self) -> bool:
        """Commanded relay state."""
        return self._closed_relay

    def poll_fired(self) -> list[FireEvent]:
        """Return no fires (always empty): the nailgun has no fire sensor."""
        return []

    # ------------------------------------------------------------------ lifecycle
    def close(self) -> None:
        """Relay low, restore signal handlers, release the lines (idempotent)."""
        if self._released:
            return
        self.open_relay()
        self._released = True
        self._lines.release()
        atexit.unregister(self.close)
        if threading.current_thread() is threading.main_thread():
            for sig, prev in self._previous.items():
                signal.signal(sig, prev)
        self._previous.clear()

    def __enter__(self) -> GpioNailer:
        """Return the nailer (its relay is already open) for the ``with`` block."""
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        """Open the relay and release the lines on leaving the block (also by an exception)."""
        self.close()
