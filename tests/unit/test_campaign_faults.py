"""The campaign's faults: axis: parsing, deterministic per-seed draws, stable flight ids."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from aeroroof.campaign.faults import NO_FAULT, FaultEntry, sample_fault
from aeroroof.campaign.runner import plan_stage, world_bases
from aeroroof.campaign.spec import _parse, builtin_campaign, builtin_mission_path
from aeroroof.config.loader import ConfigError
from aeroroof.flight.faults import FaultKind
from aeroroof.sim.fault_bursts import dropout_windows, jitter_windows

AXIS = [
    FaultEntry(kind=NO_FAULT, weight=2.0),
    FaultEntry(kind="motor_lost", t_s=[2.0, 8.0], motor=[1, 8]),
    FaultEntry(kind="gust", t_s=[1.0, 3.0], duration_s=[1.0, 2.0], speed_m_s=[6.0, 12.0]),
    FaultEntry(kind="mocap_dropout", t_s=4.0, duration_s=[0.5, 3.0], value=[0.2, 0.8]),
]


def test_the_draw_is_a_function_of_the_seed_and_the_axis() -> None:
    a = [sample_fault(AXIS, s) for s in range(50)]
    b = [sample_fault(AXIS, s) for s in range(50)]
    assert a == b
    other = [sample_fault([*AXIS, FaultEntry(kind="misfire")], s) for s in range(50)]
    assert other != a  # another axis draws another sequence
    assert sample_fault([], 3) is None


def test_draws_follow_the_weights_and_stay_in_their_ranges() -> None:
    n = 2000
    draws = [sample_fault(AXIS, s) for s in range(n)]
    kinds = Counter(NO_FAULT if f is None else f.kind.value for f in draws)
    # weights 2:1:1:1 -> 0.4, 0.2, 0.2, 0.2; a binomial's 4.5 sigma at n = 2000 is ~0.05
    assert abs(kinds[NO_FAULT] / n - 0.4) < 0.05
    for k in ("motor_lost", "gust", "mocap_dropout"):
        assert abs(kinds[k] / n - 0.2) < 0.045
    for f in draws:
        if f is None:
            continue
        if f.kind is FaultKind.MOTOR_LOST:
            assert 2.0 <= f.t_s <= 8.0 and 1 <= f.motor <= 8
        elif f.kind is FaultKind.GUST:
            speed = np.hypot(f.v_G[0], f.v_G[1])
            assert 6.0 <= speed <= 12.0 and f.v_G[2] == 0.0 and 1.0 <= f.duration_s <= 2.0
        else:
            assert f.t_s == 4.0 and 0.2 <= f.value <= 0.8 and f.motor == 0
    motors = {f.motor for f in draws if f is not None and f.kind is FaultKind.MOTOR_LOST}
    assert motors == set(range(1, 9))


@pytest.mark.parametrize(
    ("entry", "says"),
    [
        ({"kind": "melt"}, "faults kind: got 'melt'"),
        ({"kind": "gust", "t_s": [1, 2]}, "speed_m_s is for (and required by) gust"),
        ({"kind": "motor_lost", "motor": [0, 9]}, "need 1..8"),
        ({"kind": "misfire", "t_s": [5, 1]}, "need finite low <= high"),
        ({"kind": "stuck_switch", "t_s": 2.0}, "must be 0"),
        ({"kind": "low_battery", "value": [-1, 0.2]}, "must be >= 0"),
    ],
)
def test_a_bad_entry_names_the_field_and_the_value(entry: dict, says: str) -> None:
    with pytest.raises(ConfigError, match=None) as err:
        _parse({"name": "x", "faults": [entry]}, "c.yaml")
    assert says in str(err.value) and "c.yaml" in str(err.value)


def test_reliability_flights_keep_their_ids_and_faults_when_the_count_changes() -> None:
    spec = builtin_campaign("reliability")
    assert spec.flight_count == 10_000  # the default the issue asks for
    bases = world_bases(spec, builtin_mission_path(spec))
    few = plan_stage(spec.model_copy(update={"flights": 20}), bases, Path("o"), 1, {})
    more = plan_stage(spec.model_copy(update={"flights": 45}), bases, Path("o"), 1, {})
    by_seed = {t["seed"]: t for t in more}
    assert len(few) == 20 and len(more) == 45 and sorted(by_seed) == list(range(45))
    for t in few:
        twin = by_seed[t["seed"]]
        assert t["flight_id"] == twin["flight_id"] and t["faults"] == twin["faults"]
    n_cond = len(spec.conditions())
    # flight k is flown in condition k mod (number of conditions)
    conds = spec.conditions()
    for t in more:
        assert t["condition_key"] == conds[t["seed"] % n_cond].key


def test_dropout_windows_are_whole_lost_slots() -> None:
    rng = np.random.default_rng(0)
    assert dropout_windows(1.0, 0.5, 0.01, 0.0, rng).shape == (0, 2)
    full = dropout_windows(1.0, 0.5, 0.01, 1.0, rng)
    assert full.shape == (1, 2) and np.allclose(full[0], [1.0, 1.5])  # one merged gap
    w = dropout_windows(2.0, 1.0, 0.005, 0.5, np.random.default_rng(1))
    lost = np.sum(w[:, 1] - w[:, 0]) / 0.005
    assert abs(lost - round(lost)) < 1e-6 and 0.4 * 200 < lost < 0.6 * 200
    assert np.all(w[1:, 0] > w[:-1, 1])  # disjoint, sorted, separated by a received frame


def test_jitter_windows_delay_each_frame_by_at_most_the_limit() -> None:
    w = jitter_windows(3.0, 0.2, 0.005, 0.02, np.random.default_rng(2))
    assert w.shape == (40, 2)
    assert np.allclose(w[:, 0], 3.0 + 0.005 * np.arange(40))
    d = w[:, 1] - w[:, 0]
    assert np.all((d >= 0.0) & (d <= 0.02)) and d.std() > 0.003  # spread over (0, 20 ms)


def test_a_pilot_entry_draws_one_of_its_modes() -> None:
    axis = [FaultEntry(kind="pilot_mode_change", t_s=[2.0, 4.0], mode=["LOITER", "RTL"])]
    modes = {f.mode for f in (sample_fault(axis, s) for s in range(40)) if f is not None}
    assert modes == {"LOITER", "RTL"}
    with pytest.raises(ConfigError) as err:
        _parse({"name": "x", "faults": [{"kind": "pilot_mode_change", "mode": ["FLIP"]}]}, "c")
    assert "FLIP" in str(err.value) and "LOITER" in str(err.value)
    with pytest.raises(ConfigError, match="mode is for"):
        _parse({"name": "x", "faults": [{"kind": "misfire", "mode": ["LAND"]}]}, "c")


@pytest.mark.parametrize(
    ("entry", "says"),
    [
        ({"kind": "low_battery", "value": [1.2, 1.5]}, "charge fraction range within [0, 1]"),
        ({"kind": "link_loss"}, "must be > 0 s"),
        ({"kind": "estimate_loss", "duration_s": 0}, "must be > 0 s"),
        ({"kind": "pilot_mode_change", "mode": ["stabilize"]}, "modes a pilot takes"),
    ],
)
def test_a_fault_entry_outside_what_the_simulator_can_fly_is_refused_at_load(
    entry: dict, says: str
) -> None:
    """Refused when the file is read (exit 2 at the CLI), not at the first flight."""
    with pytest.raises(ValueError, match=says.replace("[", r"\[").replace("]", r"\]")):
        FaultEntry(**entry)
