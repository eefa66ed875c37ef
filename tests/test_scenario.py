"""Scenario: the state object the UI holds; its table and curves follow the coach's parameters."""
import numpy as np
import pytest

from rollover import OUTSIDE_MODEL, Scenario, from_kmh, to_kmh


def test_table_rows_and_units():
    rows = {r["key"]: r for r in Scenario().critical_speed_table()}
    assert rows["CVS1"]["speed_km_h"] == pytest.approx(15.603, abs=1e-3)
    assert rows["CVS1"]["speed_m_s"] == pytest.approx(15.603 / 3.6, abs=1e-3)
    assert rows["CVS1"]["paper_km_h"] == 70.0311
    assert rows["CVS2"]["paper_reproduction"] == pytest.approx(73.8491, abs=5e-5)
    assert rows["CVS"]["speed_km_h"] == pytest.approx(16.685, abs=1e-3)


def test_table_follows_the_inertia_source():
    s = Scenario()
    s.coach.inertia_source = "k1"
    s.coach.k1 = 1 / 3
    rows = {r["key"]: r for r in s.critical_speed_table()}
    assert rows["CVS"]["speed_m_s"] == pytest.approx(rows["CVS1"]["speed_m_s"], rel=1e-12)
    assert rows["CVS"]["equation"] == "(29)"


def test_curves_follow_parameters():
    s = Scenario(n_durations=50)
    before = s.obstacle_curve().root.copy()
    s.coach.cg_height = 1.2
    assert not np.allclose(before, s.obstacle_curve().root)
    s.lateral_speed = from_kmh(40.0)
    assert s.obstacle_min_duration() > 0
    y = s.two_vehicle_curve("y", impact_height=0.6)
    assert y.root.shape == (50,)


def test_scenarios_do_not_share_coaches():
    a, b = Scenario(), Scenario()
    a.coach.mass = 12000.0
    assert b.coach.mass == 10138.0


def test_unit_conversion_round_trip():
    assert float(to_kmh(from_kmh(37.0))) == pytest.approx(37.0)
    assert float(to_kmh(1.0)) == 3.6


def test_durations_are_log_spaced_and_ordered():
    s = Scenario(duration_min=0.5, duration_max=0.005, n_durations=11)
    dt = s.durations()
    np.testing.assert_allclose(dt[[0, 5, 10]], [0.005, 0.05, 0.5])
    np.testing.assert_allclose(dt[1:] / dt[:-1], 10 ** 0.2)
    assert OUTSIDE_MODEL in Scenario(duration_max=50.0, lateral_speed=0.0).obstacle_curve().status


def test_family_in_one_call_equals_one_call_per_member():
    s = Scenario(n_durations=40)
    speeds = np.array([10.0, 20.0, 40.0]) / 3.6
    fam = s.obstacle_curve(lateral_speed=speeds[:, None])
    for i, v in enumerate(speeds):
        np.testing.assert_array_equal(fam.root[i], s.obstacle_curve(lateral_speed=v).root)
    hg = s.coach.cg_height * np.array([0.8, 1.2])
    fam = s.obstacle_curve(cg_height=hg[:, None])
    for i, h in enumerate(hg):
        np.testing.assert_array_equal(fam.status[i], s.obstacle_curve(cg_height=h).status)
    for variant in ("printed", "energy-consistent", "rigid-pivot"):
        hp = np.array([0.6, 1.0])
        fam = s.two_vehicle_curve("y", impact_height=hp[:, None], variant=variant)
        for i, h in enumerate(hp):
            np.testing.assert_allclose(fam.root[i], s.two_vehicle_curve("y", impact_height=h, variant=variant).root,
                                       rtol=1e-14)


def test_outcome_follows_the_lateral_speed_and_the_thresholds():
    s = Scenario()
    rows = {r["key"]: r for r in s.critical_speed_table()}
    cvs, v2 = rows["CVS"]["speed_m_s"], rows["V2"]["speed_m_s"]
    expected = [(0.9 * cvs, "stays upright"), (1.1 * cvs, "on its side (90°)"), (1.05 * v2, "on its roof (180°)")]
    for speed, words in expected:
        s.lateral_speed = speed
        out = s.outcome()
        assert out.outcome == words
        assert f"CVS = {rows['CVS']['speed_km_h']:.2f} km/h" in out.summary


def test_an_impossible_body_height_blanks_only_the_v2_row():
    s = Scenario()
    s.coach.body_height = 1.0  # below H_g: §3.2 cannot run, §3.1 still can
    rows = {r["key"]: r for r in s.critical_speed_table()}
    assert np.isnan(rows["V2"]["speed_m_s"]) and "body_height" in rows["V2"]["explanation"]
    assert rows["CVS1"]["speed_km_h"] == pytest.approx(15.603, abs=1e-3)


def test_outcome_without_a_v2_falls_back_to_cvs():
    s = Scenario(lateral_speed=30 / 3.6)
    s.coach.body_height = 1.0
    assert s.outcome().outcome == "rolls at least 90°"
    s.lateral_speed = 5 / 3.6
    assert s.outcome().outcome == "stays upright"
