"""The Uncertainty tab without a browser: its data follow the scenario and the spreads, it is computed
only while its tab is shown, and the report's uncertainty section."""
from __future__ import annotations

import numpy as np
import pytest

from dashboards.dashboard import TAB_NAMES, UNCERTAINTY_TAB, RolloverDashboard
from dashboards.data import critical_speed_data
from dashboards.report import report_html
from dashboards.uncertainty_view import FIGURES, UncertaintyView, build_figure, plot_data
from rollover import Scenario, from_kmh
from rollover.paper import TABLE2_KMH
from rollover.uncertainty import default_uncertainty, uncertainty_analysis

SMALL = dict(n_samples=256, n_v2=8, n_sobol_v2=0)


@pytest.fixture
def view():
    return UncertaintyView(scenario=Scenario(), **SMALL)


def _table_kmh(scenario, name_start):
    rows = critical_speed_data(scenario)["rows"]
    return next(r["speed_km_h"] for r in rows if r["name"].startswith(name_start))


def test_point_values_are_the_tables(view):
    d = view.update()
    assert d["cvs"]["nominal_kmh"] == pytest.approx(_table_kmh(view.scenario, "CVS (current"), rel=1e-12)
    assert d["v2"]["nominal_kmh"] == pytest.approx(_table_kmh(view.scenario, "V2"), rel=1e-9)
    assert d["cvs"]["paper_kmh"] == TABLE2_KMH["CVS1"] and d["v2"]["paper_kmh"] == TABLE2_KMH["V2"]
    # the quantiles are those of the km/h samples shown
    x = d["cvs"]["samples_kmh"]
    assert x.size == SMALL["n_samples"]
    assert d["cvs"]["median"] == pytest.approx(np.median(x), rel=1e-12)


def test_data_follow_the_scenario(view):
    s = view.scenario
    s.lateral_speed = float(from_kmh(0.0))
    d0 = view.update()
    assert d0["vy0_kmh"] == 0.0 and d0["p90"] == 0.0 and d0["p180"] == 0.0
    s.lateral_speed = float(from_kmh(60.0))
    d1 = view.update()
    assert d1["p90"] == 1.0
    assert d1["p180"] == pytest.approx(np.mean(d1["v2"]["samples_kmh"] <= 60.0), abs=1e-12)
    before = view.data["cvs"]["nominal_kmh"]
    s.coach.cg_height = 1.2  # a higher CG: a lower CVS
    d2 = view.update()
    assert d2["cvs"]["nominal_kmh"] < before
    assert d2["cvs"]["nominal_kmh"] == pytest.approx(_table_kmh(s, "CVS (current"), rel=1e-12)
    printed = d2["two_vehicle_band"]["median"]
    s.variant = "energy-consistent"
    d3 = view.update()
    assert d3["variant"] == "energy-consistent" and not np.array_equal(d3["two_vehicle_band"]["median"], printed,
                                                               equal_nan=True)


def test_the_view_equals_the_model_call(view):
    """The view adds nothing: its data are plot_data of uncertainty_analysis with the same settings."""
    d = view.update()
    s = view.scenario
    dt = np.geomspace(min(s.duration_min, s.duration_max), max(s.duration_min, s.duration_max), 60)
    r = uncertainty_analysis(s.coach, default_uncertainty(s.coach), lateral_speed=s.lateral_speed, n_sobol=256,
                             durations=dt, **SMALL)
    ref = plot_data(r, s)
    np.testing.assert_array_equal(d["cvs"]["samples_kmh"], ref["cvs"]["samples_kmh"])
    np.testing.assert_array_equal(d["obstacle_band"]["p95"], ref["obstacle_band"]["p95"])


def test_a_spread_control_changes_the_histogram_and_says_user_value(view):
    view.update()
    hist = build_figure("cvs_hist", view.data)
    edges0 = np.array(hist.chart.source.data["left"])
    spread0 = np.ptp(view.data["cvs"]["samples_kmh"])
    view.cg_height_sigma = 6.0  # a change of a control recomputes
    hist.update(view.data)
    assert np.ptp(view.data["cvs"]["samples_kmh"]) > 2 * spread0
    assert not np.array_equal(edges0, hist.chart.source.data["left"])
    assert int(np.sum(hist.chart.source.data["top"])) == view.data["cvs"]["samples_kmh"].size
    basis = {r["parameter"]: r["basis"] for r in view.data["spreads"]}
    assert basis["cg_height"].startswith("User value") and basis["mass"].startswith("Assumption")


def test_zero_spreads_give_the_point_value(view):
    view.param.update(mass_sigma=0.0, track_sigma=0.0, cg_height_sigma=0.0, roll_inertia_sigma=0.0)
    d = view.data
    np.testing.assert_allclose(d["cvs"]["samples_kmh"], d["cvs"]["nominal_kmh"], rtol=1e-13)


def test_v2_chart_says_which_estimate(view):
    d = view.update()
    assert d["v2_sens"]["kind"] == "shares" and "variance shares" in d["v2_sens"]["note"]
    assert d["cvs_sens"]["kind"] == "sobol"
    # the CVS shares: H_g dominates (docs/uncertainty.md: ST ≈ 0.81)
    st = dict(zip(d["cvs_sens"]["names"], d["cvs_sens"]["ST"]))
    assert max(st, key=st.get) == "cg_height"
    view.n_sobol_v2 = 4  # too few base samples: refused, with the reason on the tab
    assert "n_sobol_v2 = 4 is too few" in view.error
    view.n_sobol_v2 = 32
    assert view.error == "" and view.data["v2_sens"]["kind"] == "sobol"


def test_body_height_range_follows_the_coach(view):
    view.scenario.coach.body_height = 4.0
    view.update()
    assert view.body_height_range == pytest.approx((3.8, 4.3))


def test_figures_build_from_the_data(view):
    d = view.update()
    for key in FIGURES:
        assert build_figure(key, d).figure is not None, key


# ---- in the dashboard: computed only while its tab is shown ----------------------------------------
def test_hidden_tab_is_not_computed():
    board = RolloverDashboard()
    u = board.uncertainty_view
    assert TAB_NAMES[UNCERTAINTY_TAB] == "Uncertainty"
    assert u.n_updates == 0 and board.scheduler.is_stale(board.uncertainty_view)
    board.scenario.lateral_speed = float(from_kmh(25.0))
    board.coach.mass = 11000.0
    assert u.n_updates == 0
    u.param.update(n_samples=256, n_v2=4)  # a control change while hidden: only marks it stale
    assert u.n_updates == 0
    board.tabs.active = UNCERTAINTY_TAB  # opened: computed once, for the current state
    assert u.n_updates == 1 and u.data["vy0_kmh"] == pytest.approx(25.0)
    board.scenario.lateral_speed = float(from_kmh(30.0))  # shown: follows
    assert u.n_updates == 2 and u.data["vy0_kmh"] == pytest.approx(30.0)
    board.tabs.active = 0
    board.scenario.lateral_speed = float(from_kmh(35.0))
    board.coach.track = 2.1
    assert u.n_updates == 2 and board.scheduler.is_stale(board.uncertainty_view)
    board.tabs.active = UNCERTAINTY_TAB
    assert u.n_updates == 3 and u.data["vy0_kmh"] == pytest.approx(35.0)


def test_view_key_for_a_notebook():
    board = RolloverDashboard()
    board.uncertainty_view.param.update(n_samples=256, n_v2=4)
    assert board.view("uncertainty") is board.uncertainty_view
    n = board.uncertainty_view.n_updates
    assert n == 1
    board.scenario.lateral_speed = float(from_kmh(12.0))  # embedded outside the tabs: follows every change
    assert board.uncertainty_view.n_updates == n + 1


# ---- report ------------------------------------------------------------------------------------
def test_report_uncertainty_section_only_when_asked(default_report):
    s = Scenario()
    assert 'id="uncertainty"' not in default_report
    text = report_html(s, uncertainty=True)
    assert 'id="uncertainty"' in text and 'href="#uncertainty"' in text
    for key in FIGURES:
        assert f'data-figure="uncertainty:{key}"' in text
    assert "Winkler" in text  # the basis of the CG-height spread
    assert "<link" not in text and "<script src" not in text


def test_body_height_range_widget_follows_without_a_second_run(view):
    layout = view.__panel__()  # noqa: F841  (the widgets exist)
    view.update()
    n = view.n_updates
    view.scenario.coach.body_height = 4.0
    view.update()
    assert view.n_updates == n + 1
    card = view._controls
    assert tuple(card.widgets["u-body_height_range"].value) == pytest.approx((3.8, 4.3))
    assert tuple(card.values["u-body_height_range"]) == pytest.approx((3.8, 4.3))  # what the page shows


def test_a_vy0_move_recomputes_only_the_impact(view):
    """A V_y0 move keeps the speed samples and indices (they do not depend on it) and recomputes the
    bands and probabilities; a spread change recomputes everything."""
    first = view.update()
    view.scenario.lateral_speed = 30 / 3.6
    moved = view.update()
    assert view.n_partial_updates == 1
    assert moved["cvs"]["samples_kmh"] is not None
    np.testing.assert_array_equal(moved["cvs"]["samples_kmh"], first["cvs"]["samples_kmh"])
    assert moved["vy0_kmh"] == pytest.approx(30.0) and moved["p90"] == 1.0
    s = view.scenario
    lo, hi = sorted((s.duration_min, s.duration_max))
    full = uncertainty_analysis(s.coach, view.uncertainty(), lateral_speed=s.lateral_speed,
                                durations=np.geomspace(lo, hi, 60), n_sobol=256, **SMALL)
    np.testing.assert_array_equal(moved["obstacle_band"]["median"], full.monte_carlo.obstacle_band.median)
    view.cg_height_sigma = 3.0
    assert view.n_partial_updates == 1  # the spread change ran the whole analysis
    view.scenario.coach.track = 2.1
    view.update()
    assert view.n_partial_updates == 1  # so does a vehicle change
