"""The legacy -> ArduPilot 4.7 parameter table: names exist, fit PARAM_* ids, convert both ways."""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config.sim_gains import GainsConfig
from aeroroof.mavlink.link.param_names import (
    FAMILY_PROBE,
    METRIC_RENAMES,
    ParamFamily,
    legacy_from_vehicle,
    vehicle_from_legacy,
    vehicle_name,
)

PARAM_ID_LEN = 16
"""PARAM_SET/PARAM_VALUE param_id length (characters)."""


def test_every_renamed_field_is_a_gain_and_every_name_fits_and_is_unique() -> None:
    fields = set(GainsConfig.model_fields)
    assert set(METRIC_RENAMES) <= fields
    metric = [vehicle_name(f, ParamFamily.METRIC) for f in GainsConfig.model_fields]
    assert len(set(metric)) == len(metric)
    assert all(len(n) <= PARAM_ID_LEN for n in metric)
    # The probes tell the families apart: each exists in its own family only.
    legacy = list(GainsConfig.model_fields)
    assert (
        FAMILY_PROBE[ParamFamily.LEGACY] in legacy
        and FAMILY_PROBE[ParamFamily.LEGACY] not in metric
    )
    assert (
        FAMILY_PROBE[ParamFamily.METRIC] in metric
        and FAMILY_PROBE[ParamFamily.METRIC] not in legacy
    )


def test_migration_factors_from_the_sources() -> None:
    """Defaults of 4.6 and 4.7 side by side (the migration table): 0.5 -> 0.05, 800 -> 0.8."""
    m = ParamFamily.METRIC
    assert vehicle_from_legacy("PSC_ACCZ_P", 0.5, m) == ("PSC_D_ACC_P", pytest.approx(0.05))
    assert vehicle_from_legacy("PSC_ACCZ_I", 1.0, m) == ("PSC_D_ACC_I", pytest.approx(0.1))
    assert vehicle_from_legacy("PSC_ACCZ_IMAX", 800.0, m) == ("PSC_D_ACC_IMAX", pytest.approx(0.8))
    assert vehicle_from_legacy("PSC_VELXY_IMAX", 1000.0, m) == (
        "PSC_NE_VEL_IMAX",
        pytest.approx(10),
    )
    assert vehicle_from_legacy("LAND_SPEED", 50.0, m) == ("LAND_SPD_MS", pytest.approx(0.5))
    assert vehicle_from_legacy("PSC_POSXY_P", 1.0, m) == ("PSC_NE_POS_P", 1.0)
    assert vehicle_from_legacy("ATC_RAT_RLL_P", 0.135, m) == ("ATC_RAT_RLL_P", 0.135)
    assert vehicle_from_legacy("PSC_ACCZ_P", 0.5, ParamFamily.LEGACY) == ("PSC_ACCZ_P", 0.5)


@pytest.mark.parametrize("family", list(ParamFamily))
def test_round_trip(family: ParamFamily) -> None:
    rng = np.random.default_rng(1202)
    for name in GainsConfig.model_fields:
        v = float(rng.uniform(0.01, 1000.0))
        back = legacy_from_vehicle(*vehicle_from_legacy(name, v, family))
        assert back[0] == name and back[1] == pytest.approx(v, rel=1e-12)
