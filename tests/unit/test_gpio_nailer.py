"""GPIO nailer: debounce, relay driven low on close / exception / signal / exit, and the real
libgpiod path on a gpio-sim chip when the kernel offers one (skipped with the reason if not)."""

from __future__ import annotations

import glob
import os
import signal
from pathlib import Path

import pytest

from aeroroof.config import ConfigError
from aeroroof.hw.gpio_nailer import GpioNailer, GpioNailerConfig, open_gpiod_lines

RELAY, SWITCH = 3, 4
DEBOUNCE_S = 0.01


class FakeLines:
    """Line levels in a dict; records every write to the relay line."""

    def __init__(self) -> None:
        self.level = {RELAY: True, SWITCH: True}  # relay high at start: must be driven low
        self.relay_writes: list[bool] = []
        self.released = False

    def get(self, offset: int) -> bool:
        return self.level[offset]

    def set(self, offset: int, high: bool) -> None:
        assert not self.released
        self.level[offset] = high
        if offset == RELAY:
            self.relay_writes.append(high)

    def release(self) -> None:
        self.released = True


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def _nailer(lines: FakeLines, clock: Clock, signals: bool = False) -> GpioNailer:
    cfg = GpioNailerConfig(relay_line=RELAY, switch_line=SWITCH, debounce_s=DEBOUNCE_S)
    return GpioNailer(cfg, lines, clock, install_signal_handlers=signals)


def test_relay_low_at_start_and_switch_debounced() -> None:
    lines, clock = FakeLines(), Clock()
    n = _nailer(lines, clock)
    assert lines.level[RELAY] is False  # requested low
    assert not n.switch_pressed()  # high = released (active low, pull-up)
    lines.level[SWITCH] = False  # pressed, but bouncing
    assert not n.switch_pressed()
    clock.t += DEBOUNCE_S / 2
    lines.level[SWITCH] = True
    assert not n.switch_pressed()
    lines.level[SWITCH] = False
    clock.t += DEBOUNCE_S / 2
    assert not n.switch_pressed()  # the bounce restarted the count
    clock.t += DEBOUNCE_S
    assert n.switch_pressed()
    n.set_relay(True)
    assert lines.level[RELAY] and n.relay_closed()
    assert n.poll_fired() == []
    n.close()
    assert lines.level[RELAY] is False and lines.released
    n.set_relay(True)  # after close: ignored, never drives a released line
    assert not n.relay_closed()


def test_relay_low_when_an_exception_leaves_the_block() -> None:
    lines = FakeLines()
    with pytest.raises(RuntimeError), _nailer(lines, Clock()) as n:
        n.set_relay(True)
        raise RuntimeError("executive crashed")
    assert lines.relay_writes[-1] is False and lines.released


def test_relay_low_on_signal_then_previous_handler_runs() -> None:
    seen: list[int] = []
    old = signal.signal(signal.SIGHUP, lambda s, f: seen.append(s))
    try:
        lines = FakeLines()
        n = _nailer(lines, Clock(), signals=True)
        n.set_relay(True)
        os.kill(os.getpid(), signal.SIGHUP)
        assert lines.level[RELAY] is False
        assert seen == [signal.SIGHUP]
        n.close()
    finally:
        signal.signal(signal.SIGHUP, old)


def test_missing_chip_is_a_config_error(tmp_path: Path) -> None:
    pytest.importorskip("gpiod", reason="libgpiod Python binding (gpiod) not installed")
    with pytest.raises(ConfigError, match="no such device"):
        open_gpiod_lines(GpioNailerConfig(chip=str(tmp_path / "gpiochip99")))


def _label(chip: str) -> str:
    try:
        return Path(f"/sys/bus/gpio/devices/{Path(chip).name}/label").read_text()
    except OSError:
        return ""


def _gpio_sim_chip() -> str | None:
    sim = [c for c in sorted(glob.glob("/dev/gpiochip*")) if "gpio-sim" in _label(c)]
    return sim[0] if sim else None


def test_real_gpiod_lines_on_gpio_sim() -> None:
    pytest.importorskip("gpiod", reason="libgpiod Python binding (gpiod) not installed")
    if not glob.glob("/dev/gpiochip*"):
        pytest.skip("no GPIO chip on this machine (/dev/gpiochip* absent; no gpio-sim)")
    chip = _gpio_sim_chip()
    if chip is None:
        pytest.skip("GPIO chips exist but none is a gpio-sim chip; not driving real hardware")
    with GpioNailer(
        GpioNailerConfig(chip=chip, relay_line=0, switch_line=1), install_signal_handlers=False
    ) as n:
        n.set_relay(True)
        assert n.relay_closed()
        n.set_relay(False)
        assert not n.relay_closed()
