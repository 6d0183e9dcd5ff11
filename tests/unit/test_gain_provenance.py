"""Gain sets say what they were tuned on, and the acceptance tests fly other seeds.

A closed-loop test on a seed the gains were tuned on grades the set on its own training data;
``tests/support/scenarios.py`` ACCEPTANCE_SEEDS is the one list the acceptance tests fly.
"""

from __future__ import annotations

import pytest

from aeroroof.config.loader import ConfigError
from aeroroof.config.sim import BUNDLED_GAIN_SETS, GainSet
from aeroroof.sim.gains import TUNED_ON_KEY, load_gains, tuned_on, tuned_seeds
from support.scenarios import ACCEPTANCE_SEEDS

#: The tuned-on seeds, read off the files' headers and git history by hand (set2.yaml's
#: steps 2-3 and the rejected retune, steep.yaml's search): the files' lists must match.
HEADER_SEEDS = {
    "set1": set(),
    "set2": {0, 1, 3, 5, 7},
    "steep": {0, 1, 3, 5, 7},
    # set2's, the lab press choice on 20000-20003, and acceptance seed 2 (its 0 deg bounce
    # chose when the press reads the hover throttle): sim/data/aeroroof.yaml's header
    "aeroroof": {0, 1, 2, 3, 5, 7, 20000, 20001, 20002, 20003},
}
#: Sets flown by the acceptance tests (ACCEPTANCE_SEEDS); aeroroof's own tests fly the
#: smallest acceptance seeds outside its tuned_on (tests/integration/test_thrust_press.py).
ACCEPTANCE_GAIN_SETS = tuple(g for g in BUNDLED_GAIN_SETS if g != "aeroroof")


@pytest.mark.parametrize("gain_set", ACCEPTANCE_GAIN_SETS)
def test_acceptance_seeds_are_not_tuned_on(gain_set: str) -> None:
    assert ACCEPTANCE_SEEDS, "no acceptance seeds"
    assert not set(ACCEPTANCE_SEEDS) & tuned_seeds(gain_set)


@pytest.mark.parametrize("gain_set", BUNDLED_GAIN_SETS)
def test_every_bundled_set_lists_its_tuning(gain_set: str) -> None:
    t = tuned_on(gain_set)
    assert t is not None and t.note
    assert set(t.seeds) == HEADER_SEEDS[gain_set]
    # tuned on nothing means no scenario either, and tuned on something names its slopes
    assert bool(t.slopes_deg) == bool(t.seeds) == bool(t.winds)


def test_set1_is_untuned_defaults() -> None:
    assert tuned_seeds(GainSet.SET1) == frozenset()


def test_tuned_on_is_kept_apart_from_the_gains(tmp_path) -> None:
    p = tmp_path / "g.yaml"
    p.write_text(
        f"{TUNED_ON_KEY}: {{seeds: [9], slopes_deg: [20.0], winds: [calm], note: grid}}\n"
        "ATC_RAT_PIT_P: 0.3\n"
    )
    g = load_gains(str(p))
    assert g.ATC_RAT_PIT_P == 0.3 and TUNED_ON_KEY not in g.model_dump()
    assert tuned_seeds(str(p)) == frozenset({9})


def test_user_file_without_tuned_on_is_unknown_not_empty(tmp_path) -> None:
    p = tmp_path / "g.yaml"
    p.write_text("ATC_RAT_PIT_P: 0.3\n")
    assert tuned_on(str(p)) is None
    with pytest.raises(ConfigError, match="tuned on"):
        tuned_seeds(str(p))


@pytest.mark.parametrize(
    ("entry", "field"),
    [
        ("{seeds: [1, 1], slopes_deg: [], winds: [], note: x}", "seeds"),
        ("{seeds: [-1], slopes_deg: [], winds: [], note: x}", "seeds"),
        ("{seeds: [], slopes_deg: [95.0], winds: [], note: x}", "slopes_deg"),
        ("{seeds: [], slopes_deg: [], winds: []}", "note"),
    ],
)
def test_bad_tuned_on_names_the_field(tmp_path, entry: str, field: str) -> None:
    p = tmp_path / "g.yaml"
    p.write_text(f"{TUNED_ON_KEY}: {entry}\n")
    with pytest.raises(ConfigError, match=field):
        tuned_on(str(p))
