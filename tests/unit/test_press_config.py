"""The press settings: off by default, carried by a gain file, refused with a named field."""

from __future__ import annotations

import pytest

from aeroroof.config.errors import ConfigError
from aeroroof.config.gain_files import read_gain_set, read_press
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.press_config import PressConfig, PressMode
from aeroroof.flight.simulated import with_gain_set_press


def test_the_default_press_is_the_papers() -> None:
    assert ExecutiveConfig().press.mode is PressMode.PLAN
    for name in ("set1", "set2", "steep"):
        assert read_press(name) is None


def test_a_gain_file_carries_a_press_apart_from_its_parameters(tmp_path) -> None:
    p = tmp_path / "g.yaml"
    p.write_text("press: {mode: thrust, normal_force_N: 30.0}\nATC_RAT_PIT_P: 0.3\n")
    assert read_gain_set(str(p)).ATC_RAT_PIT_P == 0.3
    press = read_press(str(p))
    assert press is not None and press.mode is PressMode.THRUST
    assert press.normal_force_N == 30.0


def test_a_bad_press_names_the_file_key_and_field(tmp_path) -> None:
    p = tmp_path / "g.yaml"
    p.write_text("press: {mode: thrust, normal_force_N: -3}\n")
    with pytest.raises(ConfigError, match=r"press.*normal_force_N"):
        read_press(str(p))


def test_an_explicit_press_wins_over_the_gain_sets() -> None:
    mine = ExecutiveConfig(press=PressConfig(mode=PressMode.THRUST, normal_force_N=40.0))
    assert with_gain_set_press(mine, "aeroroof") is mine
    got = with_gain_set_press(ExecutiveConfig(exec_hz=50.0), "aeroroof")
    assert got is not None and got.exec_hz == 50.0 and got.press.mode is PressMode.THRUST
