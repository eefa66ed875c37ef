"""The dashboard without a browser: set parameters or widgets, assert on the plotted data and the table.

The dashboard holds no physics, so every plotted array must equal what :class:`rollover.Scenario`
computes for the same parameters; these tests check that the wiring (widgets -> model -> Bokeh
sources and HTML) is right, that hidden tabs catch up when opened, and that invalid combinations
produce a message instead of an exception.
"""
from __future__ import annotations

import math
import re

import numpy as np
import pytest
from browser_pages import off_the_browser_loop

from dashboards import create_dashboard
from dashboards import data as D
from dashboards import families as FAM
from dashboards import figures as F
from dashboards.controls import SLIDERS
from dashboards.dashboard import TAB_NAMES, TAB_VIEWS
from oracles import cvs_k1
from rollover import ALWAYS_ROLLS, OUTSIDE_MODEL, Coach, Scenario, from_kmh, paper, presets


def k_of(dash, key, curve="current"):
    return dash.figures[key].curve_k(curve)


def band_data(dash, key, status):
    """The no-force bands of one status in figure ``key`` (``x0``, ``x1`` [s]), and each one's fill as drawn."""
    data = dash.figures[key].sources["bands"].data
    rows = np.asarray(data["status"]) == status
    return {c: np.asarray(data[c])[rows] for c in ("x0", "x1", "fill_color", "fill_alpha")}


def same(a, b):
    return np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float), equal_nan=True)


def table_kmh(dash, key):
    """The 'ours [km/h]' cell of a table row (2 decimals), as a float."""
    html = dash.speed_table.table.object
    row = re.search(rf'<tr data-key="{key}">(.*?)</tr>', html).group(1)
    return float(re.search(r'rv-kmh">([^<]*)<', row).group(1))


def open_tab(dash, view):
    dash.tabs.active = next(i for i, views in TAB_VIEWS.items() if view in views)


# ---- construction -------------------------------------------------------------------------------
def test_initial_plots_are_the_scenario_curves(dash):
    s = Scenario()
    assert same(k_of(dash, "obstacle_vy0"), s.obstacle_curve().value)
    for v in paper.PAPER_VY0_FAMILY_KMH:
        assert same(k_of(dash, "obstacle_vy0", f"vy0_{v:g}"), s.obstacle_curve(lateral_speed=float(from_kmh(v))).value)
    assert same(k_of(dash, "two_vehicle_y"), s.two_vehicle_curve("y").value)
    assert same(k_of(dash, "two_vehicle_z"), s.two_vehicle_curve("z").value)
    assert same(k_of(dash, "two_vehicle_hp", "hp_0.6"), s.two_vehicle_curve("y", impact_height=0.6).value)
    assert same(k_of(dash, "two_vehicle_hp", "hp_0.6_z"), s.two_vehicle_curve("z", impact_height=0.6).value)
    assert same(dash.figures["obstacle_vy0"].sources["current"].data["dt"], s.durations())
    # the static tipping line k = T/(2 H_g)
    line = dash.figures["obstacle_vy0"].sources["line_tipping"].data["k"]
    assert np.allclose(line, s.coach.ssf)


def test_widgets_have_units_and_km_h(dash):
    for key, spec in SLIDERS.items():
        assert re.search(r"\[.+\]", dash.widgets[key].label), key
    assert dash.widgets["lateral_speed"].label.endswith("[km/h]")
    assert dash.widgets["lateral_speed"].value == pytest.approx(15.0)
    assert dash.scenario.lateral_speed == pytest.approx(15.0 / 3.6)


def test_first_preset_is_the_paper_coach(dash):
    assert list(dash.widgets["preset"].options)[0] == presets.PAPER_PRESET == dash.preset


# ---- the six required sliders ---------------------------------------------------------------------
def test_vy0_slider_moves_the_current_curves_not_the_family(dash):
    before_family = k_of(dash, "obstacle_vy0", "vy0_10").copy()
    dash.widgets["lateral_speed"].value = 30.0
    assert dash.scenario.lateral_speed == pytest.approx(30.0 / 3.6)
    s = Scenario(lateral_speed=float(from_kmh(30.0)))
    assert same(k_of(dash, "obstacle_vy0"), s.obstacle_curve().value)
    assert same(k_of(dash, "obstacle_vy0", "vy0_10"), before_family)
    # above CVS short impacts always roll: the band is shaded and ends at the model's minimum duration
    bands = band_data(dash, "obstacle_vy0", ALWAYS_ROLLS)
    assert len(bands["x0"]) == 1 and bands["x0"][0] == pytest.approx(s.duration_min)
    t_min = s.obstacle_min_duration()
    dt = s.durations()
    i = np.searchsorted(dt, t_min)
    assert dt[i - 1] <= bands["x1"][0] <= dt[i]
    # the outcome at V_y0 follows (the table text follows after the plots, here at once)
    assert "stays upright" not in dash.speed_table.table.object


def test_vy0_slider_updates_hidden_tabs_when_opened(dash):
    dash.widgets["lateral_speed"].value = 25.0
    s = Scenario(lateral_speed=float(from_kmh(25.0)), variant="energy-consistent")
    dash.scenario.variant = "energy-consistent"
    assert dash.widgets["variant"].value == "energy-consistent"
    open_tab(dash, "two_vehicle_y")
    assert same(k_of(dash, "two_vehicle_y"), s.two_vehicle_curve("y").value)
    open_tab(dash, "two_vehicle_hp")
    assert same(k_of(dash, "two_vehicle_hp"), s.two_vehicle_curve("y").value)
    assert same(k_of(dash, "two_vehicle_hp", "current_z"), s.two_vehicle_curve("z").value)


@pytest.mark.parametrize("key, value", [("mass", 15000.0), ("track", 2.3), ("cg_height", 1.3)])
def test_coach_sliders_change_curves_and_table(dash, key, value):
    before = k_of(dash, "obstacle_vy0").copy()
    cvs_before = table_kmh(dash, "CVS")
    dash.widgets[key].value = value
    assert getattr(dash.coach, key) == value
    s = Scenario()
    setattr(s.coach, key, value)
    assert same(k_of(dash, "obstacle_vy0"), s.obstacle_curve().value)
    assert not same(k_of(dash, "obstacle_vy0"), before)
    cvs = next(r for r in s.critical_speed_table() if r["key"] == "CVS")["speed_km_h"]
    assert table_kmh(dash, "CVS") == pytest.approx(cvs, abs=0.005)
    assert table_kmh(dash, "CVS") != pytest.approx(cvs_before, abs=0.005)


def test_hg_slider_moves_the_hg_family_and_its_tipping_lines(dash):
    open_tab(dash, "obstacle_hg")
    dash.widgets["cg_height"].value = 1.2
    s = Scenario()
    s.coach.cg_height = 1.2
    for factor in paper.PAPER_HG_FAMILY_FACTORS:
        key = "current" if factor == 1.0 else f"hg_{factor:g}"
        assert same(k_of(dash, "obstacle_hg", key), s.obstacle_curve(cg_height=1.2 * factor).value)
    assert np.allclose(dash.figures["obstacle_hg"].sources["line_tipping_1"].data["k"], s.coach.ssf)


def test_hp_slider_changes_k_gy_only(dash):
    open_tab(dash, "two_vehicle_hp")
    kz_before = k_of(dash, "two_vehicle_hp", "current_z").copy()
    ky_before = k_of(dash, "two_vehicle_hp").copy()
    cvs_before = table_kmh(dash, "CVS")
    dash.widgets["impact_height"].value = 1.4
    assert dash.coach.impact_height == 1.4
    s = Scenario()
    s.coach.impact_height = 1.4
    assert same(k_of(dash, "two_vehicle_hp"), s.two_vehicle_curve("y").value)
    assert not same(k_of(dash, "two_vehicle_hp"), ky_before)
    assert same(k_of(dash, "two_vehicle_hp", "current_z"), kz_before)  # k_Gz does not depend on H_p
    assert table_kmh(dash, "CVS") == cvs_before


def test_k1_slider_drives_the_table_with_the_default_settings(dash):
    """Default inertia source 'measured': k1 moves the 'CVS at k1' row (eq 29), not the curves."""
    assert dash.coach.inertia_source == "measured"
    before = k_of(dash, "obstacle_vy0").copy()
    html_before = dash.speed_table.table.object
    assert table_kmh(dash, "CVS_k1") == pytest.approx(16.01, abs=0.005) and "73.8491" in html_before
    dash.widgets["k1"].value = 0.9
    assert dash.coach.k1 == 0.9
    assert table_kmh(dash, "CVS_k1") == pytest.approx(3.6 * cvs_k1(0.9), abs=0.005)  # eq (29) by hand: 18.63 km/h
    assert dash.speed_table.table.object != html_before and "CVS at k1 = 0.9" in dash.speed_table.table.object
    assert same(k_of(dash, "obstacle_vy0"), before)  # measured I_xx: the curves keep it ...
    assert "CVS at k₁" in dash.control_cards["k1"].notes["k1"]  # ... and the page says what k1 does


def test_k1_slider_acts_on_the_curves_when_inertia_comes_from_k1(dash):
    before = k_of(dash, "obstacle_vy0").copy()
    dash.widgets["k1"].value = 0.9
    dash.widgets["inertia_source"].value = "k1"
    assert dash.coach.inertia_source == "k1"
    s = Scenario()
    s.coach.param.update(k1=0.9, inertia_source="k1")
    assert same(k_of(dash, "obstacle_vy0"), s.obstacle_curve().value)
    assert not same(k_of(dash, "obstacle_vy0"), before)
    assert "Mass cancels" in dash.control_cards["mass"].notes["mass"]
    cvs = next(r for r in s.critical_speed_table() if r["key"] == "CVS")["speed_km_h"]
    assert table_kmh(dash, "CVS") == pytest.approx(cvs, abs=0.005)
    # with I_xx from k1 the mass cancels: the curves stay put
    k = k_of(dash, "obstacle_vy0").copy()
    dash.widgets["mass"].value = 20000.0
    assert same(k_of(dash, "obstacle_vy0"), k)


# ---- table, notes, messages -------------------------------------------------------------------------
def test_table_has_paper_values_and_explanations(dash):
    html = dash.speed_table.table.object
    for row in Scenario().critical_speed_table():
        assert f'data-key="{row["key"]}"' in html
        assert table_kmh(dash, row["key"]) == pytest.approx(row["speed_km_h"], abs=0.005)
        if row["paper_km_h"] is not None:
            assert f"{row['paper_km_h']:g}" in html
    assert "70.0311" in html and "73.8491" in html
    assert "data-outcome" in html and "stays upright" in html  # 15 km/h < CVS


def test_printed_variant_carries_the_eq24_note(dash):
    for k in ("two_vehicle_y", "two_vehicle_z", "two_vehicle_hp"):
        assert "dimensionally inconsistent" in dash.families[k].variant_note.object
    dash.scenario.variant = "rigid-pivot"
    open_tab(dash, "two_vehicle_y")
    assert "drop out" in dash.families["two_vehicle_y"].variant_note.object
    assert "dimensionally inconsistent" not in dash.families["two_vehicle_y"].variant_note.object


def test_no_force_stretches_are_explained(dash):
    notes = dash.families["obstacle_vy0"].notes.object
    assert "outside the model" in notes and "every impact rolls" in notes
    outside = band_data(dash, "obstacle_vy0", OUTSIDE_MODEL)
    assert len(outside["x0"]) == 1 and outside["x1"][0] == pytest.approx(1.0)


@pytest.mark.parametrize("key, value, param", [("body_height", 0.9, "body_height"),
                                               ("impact_height", 4.0, "impact_height"),
                                               ("trip_height", 0.5, None)])
def test_invalid_combinations_show_a_message(dash, key, value, param):
    if key == "impact_height":
        dash.widgets["body_height"].value = 3.0
    if key == "trip_height":
        dash.widgets["cg_height"].value = 0.45
        param = "trip_height"
    dash.widgets[key].value = value
    check = dash.validity.alert
    assert check.visible and param in check.object and "Invalid combination" in check.object
    # no vehicle has these parameters: the plots draw nothing and say why, also after
    # another slider moves
    dash.widgets["lateral_speed"].value = 22.0
    assert np.all(np.isnan(k_of(dash, "obstacle_vy0")))
    assert param in dash.families["obstacle_vy0"].notes.object
    open_tab(dash, "motion")
    assert param in dash.families["v2_vs_h"].notes.object or param in dash.families["motion"].notes.object
    dash.reset()
    assert not dash.validity.alert.visible


def test_presets_and_reset(dash):
    dash.widgets["preset"].value = "Paper coach on a 15 cm curb"
    assert dash.coach.trip_height == 0.15
    assert dash.widgets["trip_height"].value == 0.15
    assert "curb" in dash.control_notes.texts["preset"]
    dash.widgets["lateral_speed"].value = 40.0
    dash.widgets["mass"].value = 5000.0
    dash.reset()
    assert dash.preset == presets.PAPER_PRESET
    assert dash.coach.trip_height == 0.0 and dash.coach.mass == 10138.0
    assert dash.widgets["lateral_speed"].value == pytest.approx(15.0)
    assert same(k_of(dash, "obstacle_vy0"), Scenario().obstacle_curve().value)


def test_duration_range_and_log_axis(dash):
    dash.widgets["duration_min"].value = 0.01
    dash.widgets["duration_max"].value = 2.0
    dt = dash.figures["obstacle_vy0"].sources["current"].data["dt"]
    assert dt[0] == pytest.approx(0.01) and dt[-1] == pytest.approx(2.0)
    assert type(dash.figures["obstacle_vy0"].figure.x_scale).__name__ == "LogScale"
    dash.log_x = False
    fig = dash.figures["obstacle_vy0"].figure
    assert type(fig.x_scale).__name__ == "LinearScale"
    assert dash.families["obstacle_vy0"].plot.object.children == [fig, dash.figures["obstacle_vy0"].legend]
    open_tab(dash, "two_vehicle_z")
    fig = dash.figures["two_vehicle_z"].figure
    assert type(fig.x_scale).__name__ == "LinearScale" and dash.families["two_vehicle_z"].plot.object.children[0] is fig
    s = Scenario(duration_min=0.01, duration_max=2.0)
    assert same(k_of(dash, "two_vehicle_z"), s.two_vehicle_curve("z").value)


def test_two_dashboards_are_independent():
    a, b = create_dashboard(), create_dashboard()
    a.widgets["lateral_speed"].value = 35.0
    a.widgets["mass"].value = 20000.0
    assert b.scenario.lateral_speed == pytest.approx(15.0 / 3.6) and b.coach.mass == 10138.0
    assert same(k_of(b, "obstacle_vy0"), Scenario().obstacle_curve().value)
    assert a.coach is not b.coach


def test_motion_view_and_v2(dash):
    open_tab(dash, "motion")
    data = D.motion_data(dash.scenario)
    assert data["available"]
    mf = dash.figures["motion"]
    assert mf.n_frames == len(data["t"]) and dash.widgets["player"].end == mf.n_frames - 1
    assert "stays upright" in dash.families["motion"].notes.object
    dash.widgets["lateral_speed"].value = 42.0
    assert "on its roof (180°)" in dash.families["motion"].notes.object
    dash.widgets["lateral_speed"].value = 55.0  # over the roof and the other side, back on its wheels
    assert "back on its wheels after a full roll (360°)" in dash.families["motion"].notes.object
    assert dash.figures["motion"].fig.title.text.endswith("back on its wheels after a full roll (360°)")
    mf.set_frame(mf.n_frames - 1)
    assert len(mf.body.data["y"]) == 4
    v2 = dash.figures["v2_vs_h"].sources["curve"].data["v2"]
    assert np.isfinite(v2).any()
    cur = dash.figures["v2_vs_h"].sources["current"].data
    row = next(r for r in dash.scenario.critical_speed_table() if r["key"] == "V2")
    assert cur["v2"][0] == pytest.approx(row["speed_km_h"], rel=1e-6)


def test_paper_check_tab(dash):
    open_tab(dash, "paper")
    html = dash.paper_view.pane.object
    from rollover.paper_check import paper_check
    for f in paper_check(dash.scenario):
        assert f'data-key="{f.key}"' in html


def test_report_button(dash):
    import asyncio

    button = dash.report_button
    assert button.filename.endswith(".html")
    text = off_the_browser_loop(asyncio.run, button.callback()).read().decode("utf-8")  # built in a worker thread
    assert text.lstrip().lower().startswith("<!doctype html")
    assert button.label == "Download report" and not button.disabled and not button.loading


# ---- figure families (shared with the HTML report and the notebook) ----------------------------------
def test_figure_data_and_static_figures_cover_every_family():
    s = Scenario()
    data = FAM.figure_data(s)
    assert list(data) == [f.key for f in FAM.FAMILIES]
    for key in FAM.curve_keys():
        d = data[key]
        assert {"title", "x_label", "y_label", "dt", "curves", "bands", "lines", "notes"} <= set(d)
        assert any(c["current"] for c in d["curves"])
        for c in d["curves"]:
            assert c["k"].shape == d["dt"].shape and c["status"].shape == d["dt"].shape
    from bokeh.embed import file_html
    from bokeh.layouts import column
    from bokeh.resources import INLINE

    figs = FAM.static_figures(s)
    assert list(figs) == list(data)
    html = file_html(column(*figs.values()), INLINE, "static figures")
    assert "obstacle_vy0:current" in html


def test_tabs_follow_the_family_declarations(dash):
    """The tabs, their views and the dashboard's figures all come from FAMILIES."""
    keys = [f.key for f in FAM.FAMILIES]
    assert [v for views in TAB_VIEWS.values() for v in views if v not in ("paper", "compare", "uncertainty")] == keys
    assert set(dash.figures) == set(keys)
    for fam in FAM.FAMILIES:
        assert TAB_NAMES[next(i for i, v in TAB_VIEWS.items() if fam.key in v)] == fam.tab
        assert dash.view(fam.key) is not None
    with pytest.raises(ValueError, match="key must be one of"):
        dash.view("nope")


def test_a_new_family_is_one_declaration(monkeypatch):
    """Adding a FigureFamily to FAMILIES gives it a figure in the static export and the report."""
    extra = FAM.FigureFamily("obstacle_vy0_copy", "copy", "s21", D.obstacle_vy0_data, FAM.FAMILIES[0].builder)
    monkeypatch.setattr(FAM, "FAMILIES", FAM.FAMILIES + (extra,))
    monkeypatch.setitem(FAM._BY_KEY, extra.key, extra)
    assert "obstacle_vy0_copy" in FAM.static_figures(Scenario(n_durations=20))
    from dashboards.report import report_html
    assert 'data-figure="obstacle_vy0_copy"' in report_html(Scenario(n_durations=20))


def test_status_bands_are_half_way_on_the_log_scale():
    dt = np.geomspace(1e-3, 1.0, 7)
    status = np.array([1, 1, 0, 0, 0, 2, 2])
    b = D.status_bands(dt, status)
    assert [x["status"] for x in b] == [ALWAYS_ROLLS, OUTSIDE_MODEL]
    assert b[0]["x1"] == pytest.approx(math.sqrt(dt[1] * dt[2]))
    assert b[1]["x0"] == pytest.approx(math.sqrt(dt[4] * dt[5])) and b[1]["x1"] == dt[-1]


def test_every_no_force_band_is_one_renderer_in_its_statuss_colour(dash):
    """The bands of all statuses share one renderer (fewer models per session), each band still drawn in the
    colour and alpha of its own status, and one legend entry toggles them all."""
    from bokeh.models import VStrip

    from dashboards import figures as F

    dash.widgets["lateral_speed"].value = 30.0  # above CVS: every impact rolls at short Δt, too
    fig = dash.figures["obstacle_vy0"]
    strips = [r for r in fig.fig.renderers if isinstance(r.glyph, VStrip)]
    assert len(strips) == 1 and strips[0].data_source is fig.sources["bands"]
    assert len(band_data(dash, "obstacle_vy0", ALWAYS_ROLLS)["x0"]) == 1
    dash.widgets["lateral_speed"].value = 15.0  # an outside-the-model stretch at long Δt
    assert len(band_data(dash, "obstacle_vy0", OUTSIDE_MODEL)["x0"]) == 1
    for speed in (30.0, 15.0):
        dash.widgets["lateral_speed"].value = speed
        data = fig.sources["bands"].data
        assert len(data["status"]) >= 1
        for status, color, alpha in zip(data["status"], data["fill_color"], data["fill_alpha"]):
            style = F.band_style(int(status))
            assert (color, alpha) == (style["color"], style["alpha"])
    # the legend's band entry hides that one renderer
    tags = set(strips[0].tags)
    assert len(tags) == 1 and next(iter(tags)) in dash.figures["obstacle_vy0"].legend.js_property_callbacks[
        "change:active"][0].code


def test_a_new_status_gets_a_band_from_the_status_table(monkeypatch):
    """A status added to rollover.domain.STATUS_REASONS is shaded and labelled with no other change."""
    from dashboards import figures as F
    from rollover import domain
    monkeypatch.setitem(domain.STATUS_REASONS, 7, "needs friction μ > 0.9")
    assert 7 in F.band_statuses()
    style = F.band_style(7)
    assert style["label"] == "no critical force: needs friction μ > 0.9" and 0 < style["alpha"] < 1
    assert F.band_style(ALWAYS_ROLLS)["label"].startswith("no critical force: every impact rolls")


def test_every_tab_has_a_name():
    assert len(TAB_NAMES) == len(TAB_VIEWS)


def test_slider_ranges_are_the_parameter_bounds(dash):
    """Labels and ranges come from the param declarations (soft bounds where set), V_y0 in km/h."""
    for key, (owner, *_) in SLIDERS.items():
        p = (Coach if owner == "coach" else Scenario).param[key]
        w = dash.widgets[key]
        lo, hi = p.get_soft_bounds()
        if key == "lateral_speed":
            assert (w.start, w.end) == (pytest.approx(lo * 3.6), pytest.approx(hi * 3.6))
            assert w.label == "Lateral speed V_y0 [km/h]"
        else:
            assert (w.start, w.end) == (lo, hi) and w.label == p.label
        scale = 3.6 if key == "lateral_speed" else 1.0
        assert p.bounds[0] * scale <= w.start < w.end <= p.bounds[1] * scale + 1e-9, key
    assert dash.widgets["impact_height"].start == 0.05  # was 0.0 on a parameter bounded at 0.05
    assert (dash.widgets["mass"].start, dash.widgets["mass"].end) == (1000.0, 30000.0)  # Coach softbounds
    dash.coach.mass = 12000.0  # model -> widget
    assert dash.widgets["mass"].value == 12000.0


def test_assigning_another_coach_copies_its_values(dash):
    dash.scenario.coach = Coach.paper(mass=12000.0)
    assert dash.coach.mass == 12000.0 and dash.widgets["mass"].value == 12000.0
    dash.widgets["mass"].value = 13000.0
    assert dash.scenario.coach.mass == 13000.0


def test_zero_moment_line_follows_the_impact_height():
    """The §2.2 k_Gy figure draws k_Gy = T/(2 H_p): 1.9951/(2·0.8) = 1.2469, then 1.9951/(2·1.0) = 0.9976."""
    s = Scenario()
    line = next(ln for ln in D.two_vehicle_data(s, "y")["lines"] if ln["key"] == "zero_moment")
    assert line["y"] == pytest.approx(1.9951 / 1.6)
    s.coach.impact_height = 1.0
    line = next(ln for ln in D.two_vehicle_data(s, "y")["lines"] if ln["key"] == "zero_moment")
    assert line["y"] == pytest.approx(0.99755)
    z = next(ln for ln in D.two_vehicle_data(s, "z")["lines"] if ln["key"] == "zero_moment")
    assert z["y"] == 0.5


# ---- a server session builds its first tab only -----------------------------------------------------
def test_server_session_builds_the_first_tab_and_the_rest_on_first_view(served_first_document):
    from panel.io.state import set_curdoc

    import dashboards.dashboard as D

    d, doc = served_first_document
    with set_curdoc(doc):
        assert set(d.figures) == set(D.TAB_VIEWS[0])  # only the first tab's families
        assert d.compare_figure is None and not any("katex" in type(m).__name__.lower() for m in doc.models)
        assert d.speed_table.table.object  # the table is there at once, not a moment later
        i = D.TAB_NAMES.index("§2.2 k_Gy: V_y0 family") if "§2.2 k_Gy: V_y0 family" in D.TAB_NAMES else 1
        d.tabs.active = i
        for key in D.TAB_VIEWS[i]:
            assert key in d.figures and not d.scheduler.is_stale(d.families[key])
            assert d.figures[key].sources["current"].data["k"].shape == (d.scenario.n_durations,)
        d.tabs.active = D.TAB_NAMES.index("Compare")
        assert d.compare_figure is not None and d.compare_table_rows is not None
        d.log_x = False  # built figures switch, the others are built with the current axis
        d.tabs.active = D.TAB_NAMES.index("Equations")
        assert any(type(m).__name__ == "KaTeX" for m in doc.models)


def test_a_figure_and_its_legend_are_one_pane_of_the_page(served_first_document):
    """The k–Δt figure and its legend: one Bokeh pane holding a Bokeh Row that wraps the legend below the plot
    under 900 px (a Panel Row of a plot pane and a legend pane was three Panel objects per session)."""
    import panel as pn
    from bokeh.models import Row

    from dashboards.accessibility import WRAP_CSS

    d, doc = served_first_document
    fig = d.figures["obstacle_vy0"]
    row = d.families["obstacle_vy0"].plot.object
    assert isinstance(row, Row) and row.children == [fig.fig, fig.legend] and row.document is doc
    assert WRAP_CSS in row.stylesheets and row.sizing_mode == "stretch_width"
    page = d.__panel__()
    assert [p.object for p in page.select(pn.pane.Bokeh) if p.object in (fig.fig, fig.legend)] == []
    assert len(page.select()) <= 27  # Panel objects on the first page (29 with the Panel Row of two panes)


def test_served_first_document_stays_small(served_first_document):
    """A session's server CPU and the page's first load grow with the number of Bokeh
    models in its first document. Before: 381 models, 150 of them a legend figure of 12 proxy renderers
    (each proxy a renderer, three glyphs, a source with its selection, a view, a CustomJS) and 24 more
    from explicit nonselection/muted glyphs; then 188 (a CheckboxGroup legend, one glyph per renderer,
    one selection policy and one index filter shared by the figure's sources and views); now 176 (a
    tab's views without Columns of their own, hidden messages and the engine check's result panes
    built when first shown). The first screen's coach cross-section, verdict and sweep button add
    ~35 (a bare Plot without axes or tools, its sources sharing one policy and one filter), the five
    suspension and tyre sliders of the tilt table and their card ~8, the typed-value box beside each of
    the 15 sliders and the row holding the two 30, the About & glossary disclosure 1 (256); the k–Δt
    figure's no-force bands of every status one renderer, not one per status: 236; each sidebar card of controls
    one page element of native inputs (dashboards.control_card), where its sliders, boxes, rows, notes, labels,
    choices and card were about a dozen models each: 166; the cross-section an SVG drawing in one HTML pane, in
    place of its bare Plot, sources, glyphs and annotations (27 models fewer): 136; the four cards of controls one page element: 130; the tab bar one page element and the open tab's
    panel, where Panel's Tabs made a panel model per tab and a placeholder per hidden tab: 111; the Vehicle card
    a card of the same element (its Card, Select, button and note panes gone): 104; the paper's four V_y0 curves
    one MultiLine renderer (a source, selection, view and glyph, not four of each), with a hover tool of its own: 89."""
    from bokeh.models import CheckboxGroup, GlyphRenderer, Plot

    d, doc = served_first_document
    assert len(doc.models) <= 89
    plots = [m for m in doc.models if isinstance(m, Plot)]
    assert [p.name for p in plots] == ["obstacle_vy0"]  # no legend figure beside the plot, the coach drawn in SVG
    drawing = [m for m in doc.models if "rv-cross-section" in (getattr(m, "css_classes", None) or [])]
    assert [type(m).__name__ for m in drawing] == ["HTML"] and "&lt;svg" in drawing[0].text
    fig = d.figures["obstacle_vy0"]
    # every drawn renderer is a real one (no legend proxies), with only its glyph
    renderers = [m for m in doc.models if isinstance(m, GlyphRenderer)]
    assert set(renderers) == set(fig.fig.renderers)
    assert all(r.nonselection_glyph == "auto" and r.muted_glyph == "auto" for r in renderers)
    for plot in plots:  # one filter and one selection policy per figure
        assert len({r.view.filter for r in plot.renderers}) == 1
        assert len({r.data_source.selection_policy for r in plot.renderers}) == 1
    legend = d.figures["obstacle_vy0"].legend
    assert isinstance(legend, CheckboxGroup) and doc.get_model_by_id(legend.id) is legend
    assert legend.active == list(range(len(legend.labels)))


def test_messages_and_engine_results_are_built_when_first_shown(served_first_document):
    """The served first document carries no hidden message pane and no empty engine
    result; each one joins the page, in its place, when it first has something to show."""
    d, doc = served_first_document

    def classes():
        return {c for m in doc.models for c in (getattr(m, "css_classes", None) or [])}

    later = {"rv-input-message", "rv-check", "rv-url-check", "rv-vehicle-message", "rv-engine-stage",
             "rv-engine-table"}
    assert not later & classes()
    d._show_input_message("Lateral speed V_y0 [km/h]: must be at most 60, not 500")
    assert "rv-input-message" in classes() and not {"rv-check", "rv-url-check"} & classes()
    main = d._layout.objects[0]  # (the views come first in the page, the sidebar after them)

    def shown():  # the main column's second to fourth objects, by pane key
        keys = {id(d.input_message): "input_message", id(d.validity.alert): "check", id(d.url_check): "url_check"}
        return [keys.get(id(o)) for o in main.objects[1:4]]

    d.url_check.visible = True
    assert shown()[:2] == ["input_message", "url_check"]  # in the page's order, under the header
    d.validity.alert.visible = True
    assert shown() == ["input_message", "check", "url_check"]
    d._show_input_message("")
    assert d.input_message.visible is False and shown() == ["input_message", "check", "url_check"]
    d.engine_view._apply(status="running", stage="starting…")
    assert {"rv-engine-stage", "rv-engine-table"} <= classes()
    d.show_vehicle_message("Cannot read this vehicle file")
    files = d.control_cards["preset"].extra  # the Vehicle card's file buttons, under the preset and reset
    assert d.widgets["vehicle_download"] in files.objects[0].objects
    assert files.objects[1] is d.vehicle.message and "rv-vehicle-message" in classes()


def test_served_first_document_passes_bokehs_integrity_check(served_first_document):
    """The server skips Bokeh's per-session document validation (dashboards.serving.skip_developer_checks);
    this is where it is done instead."""
    from bokeh.core.validation.check import check_integrity

    _, doc = served_first_document
    issues = check_integrity(doc.models)
    assert not issues.error and not issues.warning, issues


def test_legend_entries_toggle_their_own_renderers(dash):
    """The dashboard's legend (a CheckboxGroup) hides entry i's renderers by the i-th tag in its CustomJS;
    each tag sits on exactly the renderer(s) of its entry, and the labels follow the data's."""
    import json

    fig = dash.figures["obstacle_vy0"]
    legend = fig.legend
    code = legend.js_property_callbacks["change:active"][0].code
    tags = json.loads(code[code.index("["):code.index("]") + 1])
    assert len(tags) == len(legend.labels) == len(fig._legend_order)
    tagged = {tag: [r for r in fig.fig.renderers if tag in r.tags] for tag in tags}
    data = D.obstacle_vy0_data(dash.scenario)
    for c in data["curves"]:
        i = fig._legend_order.index(fig._legend_key[c["key"]])
        assert legend.labels[i] == (c["legend"] or (None, c["label"]))[1]
        assert fig._curve_renderers[c["key"]] in tagged[tags[i]]
    family = tagged[tags[fig._legend_order.index("vy0_family")]]  # the paper's four speeds: one entry,
    assert [type(r.glyph).__name__ for r in family] == ["MultiLine"]  # one renderer, a row per speed
    assert list(family[0].data_source.data["name"]) == [f"V_y0 = {v} km/h" for v in (10, 20, 30, 40)]
    assert tagged[tags[fig._legend_order.index("current")]] == [fig._curve_renderers["current"]]
    assert [r.data_source for r in tagged[tags[fig._legend_order.index("rollover")]]] == [fig.sources["rollover"]]
    bands = tagged[tags[fig._legend_order.index("bands")]]
    assert len(bands) == 1 and type(bands[0].glyph).__name__ == "VStrip"  # every status's bands: one renderer
    assert bands[0].data_source is fig.sources["bands"]


def test_curves_sharing_a_legend_entry_and_a_line_style_are_rows_of_one_multiline(dash):
    """The paper's four V_y0 curves: one MultiLine whose rows are the model's curves, before and after a change
    of the vehicle; a H_p's k_Gy (solid) and k_Gz (dashed) keep a line each (BokehJS draws a per-row dash solid)."""
    from bokeh.models import MultiLine

    fig = dash.figures["obstacle_vy0"]
    src = fig.sources["vy0_family"]
    assert src.name == "obstacle_vy0:vy0_family"
    for mass in (None, dash.coach.mass * 1.3):
        if mass is not None:
            dash.coach.mass = mass
        family = [c for c in D.obstacle_vy0_data(dash.scenario)["curves"] if c["key"].startswith("vy0_")]
        assert len(family) == 4 and list(src.data["name"]) == [c["name"] for c in family]
        for c in family:
            assert same(fig.curve_k(c["key"]), c["k"]) and same(c["k"], k_of(dash, "obstacle_vy0", c["key"]))
        assert same(src.data["xs"][0], dash.scenario.durations())
    assert [type(r.glyph) for r in fig.fig.renderers].count(MultiLine) == 1
    open_tab(dash, "two_vehicle_hp")
    hp = dash.figures["two_vehicle_hp"]
    assert not any(isinstance(r.glyph, MultiLine) for r in hp.fig.renderers)
    assert same(hp.curve_k("hp_0.6_z"), hp.sources["hp_0.6_z"].data["k"])


@pytest.mark.parametrize("key", [f.key for f in FAM.FAMILIES if f.is_curve])
def test_a_shared_legend_entry_shows_its_declared_label(dash, key):
    """An entry that several curves share says what it holds ("H_p = 0.6 m: k_Gy solid, k_Gz dashed"), also
    where its key is one of its curves' (it said "k_Gy, H_p = 0.6 m", the first curve's own label, after the
    first update); a curve with an entry of its own shows its label."""
    open_tab(dash, key)
    fig = dash.figures[key]
    for c in FAM.family(key).data(dash.scenario)["curves"]:
        i = fig._legend_order.index(fig._legend_key[c["key"]])
        assert fig.legend.labels[i] == (c["legend"] or (None, c["label"]))[1], c["key"]


@pytest.mark.parametrize("key", [f.key for f in FAM.FAMILIES if f.is_curve])
def test_no_legend_has_more_than_six_entries(dash, key):
    """The families' legends group the paper's family curves, shared reference lines and all the status bands."""
    labels = dash.figures[key].legend.labels
    assert len(labels) <= 6, labels
    assert len(set(labels)) == len(labels)


def test_a_figures_first_update_reuses_its_data_only_while_the_scenario_is_unchanged():
    """A figure is built from the family's data; its first update shows that data again (no second computation)
    unless the scenario changed in between, when it computes the new one."""
    import dataclasses

    import dashboards.families as FAM
    from dashboards.tab_views import FamilyView
    from rollover import Scenario

    fam = FAM.FAMILIES[0]
    calls = []

    def counted(scenario):
        calls.append(scenario.lateral_speed)
        return fam.data(scenario)

    spy = dataclasses.replace(fam, data=counted)
    s = Scenario(n_durations=20)
    view = FamilyView(spy, scenario=s)
    view.build()
    view.update()
    assert len(calls) == 1 and view.plotted is not None
    view.update()  # a later update computes again
    assert len(calls) == 2

    s2 = Scenario(n_durations=20)
    changed = FamilyView(spy, scenario=s2)
    changed.build()
    s2.lateral_speed = 9.0  # moved between the build and the first update
    changed.update()
    assert calls[-1] == 9.0 and len(calls) == 4
    fresh = fam.data(s2)
    assert all(np.array_equal(a["k"], b["k"], equal_nan=True)
               for a, b in zip(changed.plotted["curves"], fresh["curves"]))
