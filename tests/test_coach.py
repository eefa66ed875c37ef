"""Coach: Table 1 values, derived properties by hand, bounds and cross-parameter checks."""
import math

import pytest

from rollover import Coach
from rollover.presets import coach_from_preset, preset_names


def test_paper_coach_is_table1_with_body_height_marked_assumed():
    c = Coach.paper()
    assert (c.mass, c.track, c.cg_height, c.roll_inertia, c.g) == (10138.0, 1.9951, 1.083, 11529.0, 9.787)
    assert c.body_height == 3.2 and "body_height" in c.assumptions


def test_derived_properties_by_hand():
    c = Coach.paper()
    r1_sq = 1.9951**2 / 4 + 1.083**2  # 0.99511 + 1.172889
    assert c.r1 == pytest.approx(math.sqrt(r1_sq))
    assert c.ssf == pytest.approx(1.9951 / 2.166)
    assert c.effective_k1 == pytest.approx(11529 / (10138 * r1_sq))
    assert c.pivot_inertia == pytest.approx(11529 + 10138 * r1_sq)
    c.inertia_source = "k1"
    c.k1 = 1 / 3
    assert c.effective_roll_inertia == pytest.approx(10138 * r1_sq / 3)
    assert c.mass_cancels


def test_curb_moves_the_pivot_but_not_the_k1_inertia():
    c = Coach.paper(trip_height=0.1, inertia_source="k1")
    assert c.r1 == pytest.approx(math.hypot(1.9951 / 2, 0.983))
    assert c.effective_roll_inertia == pytest.approx(0.404 * 10138 * (1.9951**2 / 4 + 1.083**2))


def test_param_bounds_reject_out_of_range_values():
    c = Coach.paper()
    with pytest.raises(ValueError, match="mass"):
        c.mass = -1.0
    with pytest.raises(ValueError, match="inertia_source"):
        c.inertia_source = "guess"


@pytest.mark.parametrize("overrides, name", [
    (dict(body_height=1.0), "body_height"),
    (dict(trip_height=0.45, cg_height=0.4), "trip_height"),
    (dict(impact_height=3.5), "impact_height"),
])
def test_check_names_the_bad_combination(overrides, name):
    with pytest.raises(ValueError, match=name):
        Coach.paper(**overrides).check()


def test_presets_apply_their_overrides():
    names = preset_names()
    assert names[0] == "Paper coach (Table 1)"
    curb = coach_from_preset("Paper coach on a 15 cm curb")
    assert curb.trip_height == 0.15 and curb.mass == 10138.0
    assert coach_from_preset("Paper coach, H_g +20 % (Fig 8)").cg_height == pytest.approx(1.2996)
    with pytest.raises(ValueError, match="preset"):
        coach_from_preset("nope")
