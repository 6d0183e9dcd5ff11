"""Sorties: the battery, the magazine, the crew's lead, the order, the planner's costs."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from aeroroof.config.loader import load_mission
from aeroroof.guidance import plan_mission
from aeroroof.roof.costs import SegmentCosts
from aeroroof.roof.energy import G_M_S2, power_model
from aeroroof.roof.loader import load_roof
from aeroroof.roof.plan import plan_roof
from aeroroof.roof.sorties import sortie_time_s


@pytest.fixture(scope="module")
def mission():
    return load_mission()


@pytest.fixture(scope="module")
def plan(mission):
    return plan_roof(load_roof(builtin="hip-house"), mission)


def _planned_vs_estimate(plan, picks, tmp_path):
    """(plan_mission's duration, the file's estimate) of the sortie files of ``picks``."""
    from aeroroof.roof.output import sortie_file
    from aeroroof.roof.sortie_file import dump_sortie

    out = []
    for k in picks:
        sf = sortie_file(plan, plan.sorties[k])
        path = tmp_path / f"sortie_{k + 1:03d}.yaml"
        path.write_text(dump_sortie(sf))
        out.append((plan_mission(load_mission(path)).duration, sf.estimate.flight_time_s))
    return np.array(out)


def _picks(plan, every):
    """Every ``every``-th sortie, each one over two planes and the longest (deterministic)."""
    multi = {
        k
        for k, s in enumerate(plan.sorties)
        if len({plan.shingles[g].plane for g in s.shingle_order}) > 1
    }
    longest = int(np.argmax([s.flight_time_s for s in plan.sorties]))
    return sorted(set(range(0, len(plan.sorties), every)) | multi | {longest})


def _check_estimates(plan, picks, tmp_path):
    got = _planned_vs_estimate(plan, picks, tmp_path)
    # The estimate is the duration of the plan the flight planner makes of the file (the same
    # segments summed in another order: 1e-6 s is a million times the rounding, and 1/1000 of
    # the shortest segment), and no planned flight outlasts the usable battery.
    assert np.max(np.abs(got[:, 0] - got[:, 1])) < 1e-6
    assert np.all(got[:, 0] <= plan.power.endurance_s)
    return got


def test_sortie_estimates_are_the_flight_planners_durations(plan, tmp_path):
    """A subset of the hip house's sorties (all of them: the slow test below)."""
    _check_estimates(plan, _picks(plan, 8), tmp_path)


def test_gable_sortie_estimates_are_the_flight_planners_durations(mission, tmp_path):
    gable = plan_roof(load_roof(builtin="gable-house"), mission)
    got = _check_estimates(gable, _picks(gable, 12), tmp_path)
    # the split is tight: the longest sortie is within a shingle's worth (~40 s) of the battery
    assert got[:, 0].max() > gable.power.endurance_s - 40.0


@pytest.mark.slow
def test_every_sortie_estimate_is_the_flight_planners_duration(mission, tmp_path):
    for name in ("gable-house", "hip-house"):
        p = plan_roof(load_roof(builtin=name), mission)
        _check_estimates(p, range(len(p.sorties)), tmp_path)


def test_hover_power_from_first_principles(mission):
    pm = power_model(mission, 0.2)
    motor = mission.sim.rotors.motor
    thrust = mission.vehicle.mass_kg * G_M_S2 / 8
    # momentum theory over the figure of merit the torque coefficient was derived with (0.65)
    ideal = thrust**1.5 / math.sqrt(2 * 1.225 * math.pi * 0.1905**2)
    assert pm.rotor_shaft_power_W == pytest.approx(ideal / 0.65, rel=1e-3)
    assert motor.thrust_coeff_N_s2 > 0
    # the simulator's energy battery: 720 s of hover from the same pack, to a 20 % reserve
    assert pm.endurance_s == pytest.approx(mission.sim.battery.hover_endurance_s, rel=0.05)
    # a heavier vehicle hovers on more power, as T^1.5
    heavy = mission.model_copy(
        update={"vehicle": mission.vehicle.model_copy(update={"mass_kg": 11.0})}
    )
    assert power_model(heavy, 0.2).hover_power_W > pm.hover_power_W * (11 / 9.2) ** 1.4


def test_sorties_fit_battery_and_magazine_and_cover_every_nail(plan):
    rules = plan.roof.rules.sorties
    assert plan.sorties
    for s in plan.sorties:
        assert s.energy_J <= plan.power.usable_energy_J + 1e-6
        assert len(s.nail_rows) <= rules.magazine_nails
    rows = np.concatenate([s.nail_rows for s in plan.sorties])
    assert sorted(rows.tolist()) == list(range(len(plan.table.shingle_of)))
    assert len(rows) == sum(int(s.vehicle_nail.sum()) for s in plan.shingles)


def test_crew_lead_courses(plan):
    lead = plan.roof.rules.sorties.crew_lead_courses
    for s in plan.sorties:
        by_plane: dict[int, list[int]] = {}
        for g in s.shingle_order:
            sh = plan.shingles[g]
            by_plane.setdefault(sh.plane, []).append(sh.course)
        for courses in by_plane.values():
            assert max(courses) - min(courses) < lead


def test_order_no_slower_than_course_order_and_each_shingle_end_to_end(plan):
    gain = 0.0
    for s in plan.sorties:
        assert s.flight_time_s <= s.baseline_time_s + 1e-9
        gain += s.baseline_time_s - s.flight_time_s
        # each shingle's nails are flown together, from one end to the other
        sh = plan.table.shingle_of[s.nail_rows]
        runs = [k for k in range(len(sh)) if k == 0 or sh[k] != sh[k - 1]]
        assert len(runs) == len(set(sh.tolist()))
        for a, b in zip(runs, [*runs[1:], len(sh)], strict=True):
            d = np.diff(s.nail_rows[a:b])
            assert np.all(d == 1) or np.all(d == -1)
    assert gain > 0.0  # the ordering does find shorter flights
    # the order is re-evaluated exactly: the sortie time of its own rows
    costs = SegmentCosts(plan.mission)
    s = plan.sorties[3]
    site = np.asarray(plan.roof.takeoff_sites_G_m[s.site])
    assert sortie_time_s(costs, plan.table, s.nail_rows, site, s.waypoint_G) == pytest.approx(
        s.flight_time_s
    )


def test_magazine_limits_a_sortie(mission):
    roof = load_roof(builtin="hip-house")
    small = roof.model_copy(
        update={
            "rules": roof.rules.model_copy(
                update={"sorties": roof.rules.sorties.model_copy(update={"magazine_nails": 12})}
            )
        }
    )
    plan = plan_roof(small, mission)
    assert max(len(s.nail_rows) for s in plan.sorties) <= 12


def test_waypoint_legs_through_the_roof_are_avoided_or_flagged(mission):
    roof = load_roof(builtin="gable-house")
    plan = plan_roof(roof, mission)
    assert plan.summary()["sorties_crossing_roof"] == []
    # every flown leg from and to the waypoint misses the roof (checked independently here)
    from aeroroof.roof.clearance import RoofLegs

    legs = RoofLegs([st.T_R2G for st in plan.status], [p.outline_R_m for p in roof.planes], 0.0)
    from aeroroof.guidance.targets_plan import over_roof

    S = plan.table.safety_G
    costs = SegmentCosts(plan.mission)
    for s in plan.sorties:
        z_t = plan.table.transit_z_G(costs, s.nail_rows)
        for a, b in ((s.waypoint_G, S[s.nail_rows[0]]), (S[s.nail_rows[-1]], s.waypoint_G)):
            prev = a
            for p in over_roof(a, b, z_t):  # the pieces plan_mission flies
                assert legs(prev, p)
                prev = p
    # From the south yard only, the north plane's sorties fly over the ridge, as the flight
    # planner does (targets_plan): none is flagged, though their straight legs would cross.
    south = roof.model_copy(update={"takeoff_sites_G_m": roof.takeoff_sites_G_m[:1]})
    splan = plan_roof(south, mission)
    assert splan.summary()["sorties_crossing_roof"] == []
    straight = [legs(s.waypoint_G, splan.table.safety_G[s.nail_rows[0]]) for s in splan.sorties]
    assert not all(straight)
    # a leg over the house from the south yard to the north eave does cross
    a = np.array([0.0, 0.0, -8.0])
    b = plan.status[1].T_R2G @ np.array([0.5, 8.0, -1.0])
    assert not legs(a, b)


def test_multi_plane_sortie_file_round_trips(mission):
    from aeroroof.roof.output import sortie_file
    from aeroroof.roof.sortie_file import SortieFile, dump_sortie

    # the hip house: its packing has sorties that finish one plane and start the next (the
    # gable house's, since the deck-edge hand nails, each keep to one plane)
    plan = plan_roof(load_roof(builtin="hip-house"), mission)
    multi = [s for s in plan.sorties if len({plan.shingles[g].plane for g in s.shingle_order}) > 1]
    assert multi
    sf = sortie_file(plan, multi[0])
    assert len(sf.planes) == 2
    back = SortieFile.model_validate(yaml.safe_load(dump_sortie(sf)))
    assert back == sf
    # nail points in each plane's R map back to the layout's nails
    by_number = {g + 1: plan.shingles[g] for g in multi[0].shingle_order}
    for sh in back.shingles:
        laid = by_number[sh.number]
        got = sorted(tuple(n.p_R_m) for n in sh.nails)
        # unrounded: the file's nails are the ones the sortie was costed with
        want = sorted(tuple(p) for p in laid.vehicle_nails_R)
        assert np.array_equal(got, want)
        assert sh.plane == plan.layouts[laid.plane].spec.id
