"""The library's bad-input catalogue (benchmarks/hardening_catalogue.py): every refusal names its parameter.

Each public model function, Scenario method and Coach/Scenario parameter fed None, "1.0", nan, inf,
-1, 0, 1e300, arrays, complex, Decimal and bool: a clear TypeError/ValueError naming the parameter,
or a documented NaN; never an unnamed error, another exception or a silent accept.
"""
import decimal

import numpy as np
import pytest

from rollover import Coach, Scenario, from_kmh, to_kmh
from rollover.tilt_table import sprung_mass_properties, tilt_table_threshold

from project_scripts import load_script


def _catalogue():
    return load_script("benchmarks/hardening_catalogue.py")


def test_the_catalogue_finds_no_unnamed_error_no_other_exception_and_no_silent_accept():
    catalogue = _catalogue()
    cases = list(catalogue.library_cases())
    bad = [c for c in cases if c[4] not in ("clear", "nan")]
    assert not bad, "\n".join(f"{c[4]} {c[1]}({c[2]}={c[3]!r:.30}): {c[5]}" for c in bad[:20])
    assert len(cases) > 2500  # the catalogue ran its cases (a catalogue of nothing would pass)
    # the documented NaNs are the conversions' and a solution's "no root", nothing else
    assert {c[1] for c in cases if c[4] == "nan"} <= {"units.to_kmh", "units.from_kmh", "units.lb_to_kg",
                                                      "units.inch_to_m", "units.lbf_s2_in_to_kg_m2",
                                                      "two_vehicle_impact.two_vehicle_pivot_reactions"}


@pytest.mark.parametrize("convert, unit", [(to_kmh, "m/s"), (from_kmh, "km/h")])
@pytest.mark.parametrize("value", [None, "1.0", True, 1 + 0j, decimal.Decimal("1.0"), np.array(["1"])])
def test_the_speed_conversions_refuse_what_is_not_a_real_number(convert, unit, value):
    with pytest.raises(TypeError, match=rf"speed \[{unit}\] must be a real number"):
        convert(value)


def test_the_speed_conversions_carry_nan_through():
    assert np.isnan(to_kmh(float("nan"))) and float(from_kmh(36)) == 10.0


@pytest.mark.parametrize("value, kind", [(np.array([1.0, 2.0]), ValueError), (1 + 0j, TypeError),
                                         (decimal.Decimal("1.0"), TypeError), (True, TypeError),
                                         (np.array(1.083), ValueError), ("1.0", TypeError), (None, TypeError)])
@pytest.mark.parametrize("cls, name", [(Coach, "cg_height"), (Coach, "track"), (Scenario, "lateral_speed"),
                                       (Scenario, "duration_min")])
def test_coach_and_scenario_parameters_name_themselves_and_their_unit(cls, name, value, kind):
    unit = {"cg_height": "m", "track": "m", "lateral_speed": "m/s", "duration_min": "s"}[name]
    with pytest.raises(kind) as info:
        cls(**{name: value})
    text = str(info.value)
    assert text.startswith(f"{name} [{unit}]"), text
    assert "truth value" not in text and "not supported between" not in text


def test_an_integer_parameter_names_itself():
    with pytest.raises(TypeError, match="n_durations must be an integer"):
        Scenario(n_durations=1.5)
    with pytest.raises(ValueError, match=r"n_durations must be an integer in \[10, 20000\]"):
        Scenario(n_durations=5)


def test_the_tilt_table_checks_its_inputs():
    with pytest.raises(ValueError, match=r"track must lie in \[0.1, 10\] m"):
        tilt_table_threshold(track=1e300, cg_height=1.083, mass=10138.0)
    with pytest.raises(ValueError, match=r"cg_height \[m\] must be a single number"):
        tilt_table_threshold(track=1.9951, cg_height=np.array([1.0, 1.1]), mass=10138.0)
    with pytest.raises(TypeError, match="mass"):
        sprung_mass_properties("1.0", 1.1, 1000.0, 0.5)
    with pytest.raises(ValueError, match="unsprung_mass must be < mass"):
        sprung_mass_properties(1000.0, 1.1, 1000.0, 0.5)


def test_the_minimum_duration_takes_single_numbers():
    with pytest.raises(ValueError, match=r"lateral_speed \[m/s\] must be a single number"):
        Scenario().obstacle_min_duration(lateral_speed=np.ones((2, 2)))


def test_every_bad_vehicle_file_is_refused_naming_its_field_or_where_it_breaks_a_limit():
    catalogue = load_script("benchmarks/vehicle_file_catalogue.py")
    found = list(catalogue.cases())
    bad = [c for c in found if c[2] != "clear"]
    assert not bad, "\n".join(f"{c[2]} {c[0]}={str(c[1])[:30]!r}: {c[3][:120]}" for c in bad[:20])
    assert len(found) > 200  # every field of the file was tried


def test_a_vehicle_file_nested_too_deep_says_where():
    from rollover.vehicle_file import parse_vehicle_document

    text = '{"format": "rollover-vehicle",\n "notes": ' + "[" * 70 + "]" * 70 + "}"
    with pytest.raises(ValueError, match="nested deeper than 64 levels .* at line 2 column 74"):
        parse_vehicle_document(text)
