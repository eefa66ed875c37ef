"""The paper-check findings carry the right numbers and follow the scenario."""
import math

import numpy as np
import pytest

from rollover import Scenario, paper_check


def _by_key(scenario):
    return {f.key: f for f in paper_check(scenario)}


def test_every_finding_is_complete():
    for f in paper_check(Scenario()):
        assert f.where and f.title and f.printed and f.ours and f.explanation


def test_table2_numbers_by_hand():
    f = _by_key(Scenario())["table2-cvs"]
    assert f.numbers["CVS1_km_h"] == pytest.approx(15.603, abs=1e-3)
    assert f.numbers["CVS2_slip"] == pytest.approx(73.8491, abs=5e-5)
    assert "70.0311" in f.printed


def test_lateral_energy_threshold_by_hand():
    """√(2 g (R1 − H_g)) for Table 1: R1 = √(0.99755² + 1.083²) = 1.47241 m -> 2.7606 m/s = 9.94 km/h."""
    f = _by_key(Scenario())["fig10-17-prose"]
    r1 = math.hypot(1.9951 / 2, 1.083)
    assert f.numbers["threshold_km_h"] == pytest.approx(math.sqrt(2 * 9.787 * (r1 - 1.083)) * 3.6, rel=1e-12)
    assert f.numbers["threshold_km_h"] == pytest.approx(9.94, abs=0.005)


def test_prose_checks_show_missing_forces_above_cvs():
    f = _by_key(Scenario())["fig2-5-prose"]
    assert np.isnan(f.numbers["k_G_40kmh"]).all()
    assert not np.isnan(f.numbers["k_G_10kmh"]).any()


def test_mass_note_follows_inertia_source():
    s = Scenario()
    assert "I_xx/m" in _by_key(s)["mass"].ours
    s.coach.inertia_source = "k1"
    assert "cancels" in _by_key(s)["mass"].ours
