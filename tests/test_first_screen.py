"""The first screen: the cross-section's points, the verdict's words and the views that show them."""
from __future__ import annotations

import re

import math

import pytest

from rollover import Coach, Scenario, from_kmh
from rollover.cross_section import cross_section_points
from rollover.notes import speed_kmh_text, verdict_sentences


def test_cross_section_points_are_the_papers_rectangle():
    c = Coach.paper(trip_height=0.1)
    p = cross_section_points(c.track, c.cg_height, c.body_height, c.impact_height, c.trip_height)
    (ay, az), (by, bz), (dy, dz), (cy, cz) = p["A"], p["B"], p["D"], p["C"]
    assert (by - dy, bz - cz) == pytest.approx((c.track, c.body_height))  # T wide, H high
    assert ay == by and dy == cy and cz == 0.0 and az == pytest.approx(0.1)  # A on the tripped side, at the curb
    # the CG is half-way across, and its distance from the pivot A is R1 with the pivot height H_g − h
    gy, gz = p["CG"]
    assert gy == pytest.approx(-c.track / 2) and gz == c.cg_height
    assert math.hypot(gy - ay, gz - az) == pytest.approx(c.r1, rel=1e-12)
    # P is on the far side at H_p: lever arm T for a vertical push about A (eq 15c)
    assert p["P"] == pytest.approx((dy, c.impact_height)) and ay - p["P"][0] == pytest.approx(c.track)


def test_cross_section_points_refuse_bad_input_by_name():
    with pytest.raises(ValueError, match="track"):
        cross_section_points(-1.0, 1.0, 3.0, 0.8)
    with pytest.raises(ValueError, match="impact_height"):
        cross_section_points(2.0, 1.0, 3.0, float("nan"))


def test_verdict_sentences():
    lead, thresholds = verdict_sentences(15.0, "stays upright", 16.685, 41.21)
    assert lead == "At 15 km/h the coach stays upright."
    assert "onto its side from 16.7 km/h, the critical sliding velocity (CVS)" in thresholds
    assert "onto its roof from 41.2 km/h (V2)" in thresholds
    assert verdict_sentences(30.0, "on its side (90°)", 16.685, 41.21)[0] == "At 30 km/h the coach ends on its side (90°)."
    assert "cannot be computed" in verdict_sentences(30.0, "rolls at least 90°", 16.685, math.nan)[1]
    assert speed_kmh_text(59.96) == "60" and speed_kmh_text(0.04) == "0"


def test_verdict_view_follows_the_scenario():
    from dashboards.first_screen import VerdictView

    s = Scenario()
    v = VerdictView(scenario=s)
    text = v._pane.object
    assert "At 15 km/h the coach stays upright." in text and "critical sliding velocity (CVS)" in text
    assert "16.7 km/h" in text and "41.2 km/h" in text  # CVS and V2 of Table 1 (table: 16.68, 41.22)
    s.lateral_speed = float(from_kmh(30.0))
    assert "At 30 km/h the coach ends on its side" in v._pane.object
    s.coach.track = 2.3  # a wider coach has a higher CVS (eq 28)
    assert "At 30 km/h" in v._pane.object and "16.7 km/h" not in v._pane.object
    s.coach.body_height = 1.0  # below H_g: no vehicle has it
    assert "No verdict for these parameters" in v._pane.object and "body_height" in v._pane.object


def test_verdict_view_mass_cancels_with_inertia_from_k1():
    """With I_xx = k1 m (T²/4 + H_g²) only I_xx/m enters: the verdict must not move with m."""
    from dashboards.first_screen import VerdictView

    s = Scenario(coach=Coach.paper(inertia_source="k1"))
    v = VerdictView(scenario=s)
    before = v._pane.object
    s.coach.mass = 15000.0
    # (the trip's energies in kJ scale with m; their bars and shares do not)
    assert re.sub(r"[\d.]+ kJ", "", v._pane.object) == re.sub(r"[\d.]+ kJ", "", before)
    s.coach.k1 = 0.6  # k1 sets I_xx then: CVS moves
    assert v._pane.object != before


def test_inactive_views_wait_until_shown():
    from dashboards.first_screen import CrossSectionView

    s = Scenario()
    view = CrossSectionView(scenario=s, active=False)
    shown = view._pane.object
    s.coach.track = 2.4
    assert view._pane.object is shown and "T = 2.400 m" not in view.figure.labels  # hidden: nothing touched
    view.active = True
    assert view._pane.object == view.figure.html != shown
    outline = [y for y, _ in view.figure.outline]
    assert max(outline) - min(outline) == pytest.approx(2.4)
    assert "T = 2.400 m" in view.figure.labels and "V_y0 = 15 km/h" in view.figure.labels


def test_cross_section_drawing_is_to_scale_and_named():
    """The SVG's body outline, read back from the markup, is T wide and H high in one scale; the image's
    name gives the dimensions in words (a screen reader reads it; the drawing has no other text for it)."""
    import xml.etree.ElementTree as ET

    from dashboards.cross_section_figure import VIEW_WIDTH, CrossSectionFigure

    coach = Coach.paper()
    coach.track, coach.body_height, coach.impact_height = 2.5, 3.5, 1.1
    fig = CrossSectionFigure(coach, 30.0)
    svg = ET.fromstring(fig.svg)
    ns = "{http://www.w3.org/2000/svg}"
    assert svg.get("role") == "img" and svg.get("viewBox").startswith(f"0 0 {VIEW_WIDTH:.1f} ")
    body = [tuple(map(float, q.split(","))) for q in svg.find(f"{ns}polygon").get("points").split()]
    xs, ys = [x for x, _ in body], [y for _, y in body]
    assert (max(ys) - min(ys)) / (max(xs) - min(xs)) == pytest.approx(3.5 / 2.5, rel=2e-3)
    texts = [t.text for t in svg.iter(f"{ns}text")]
    assert texts == [*fig.labels[:5], "V_y0 = 30 km/h", "push F_T (§2.2)",
                     "A (pivot)", "B", "C", "D", "CG", "P"]
    name = svg.get("aria-label")
    assert "T = 2.500 m" in name and "H = 3.50 m" in name and "H_p = 1.10 m" in name and "30 km/h" in name
    assert svg.find(f"{ns}title").text == name
    # the V_y0 arrow grows with V_y0 and is gone at rest (no zero-length arrow head)
    lines = lambda f: [e for e in ET.fromstring(f.svg).iter(f"{ns}line") if e.get("stroke-width") == "3"]
    assert len(lines(fig)) == 2 and len(lines(CrossSectionFigure(coach, 0.0))) == 1


def test_sweep_button_steps_the_vy0_slider_in_the_page():
    """The steps are made in the browser on the V_y0 slider (tests/test_first_screen_browser.py plays it)."""
    from dashboards.first_screen import SweepControl

    sweep = SweepControl()
    assert sweep.button.js_event_callbacks["button_click"] == [sweep.callback]
    code = sweep.callback.code
    assert "'rv-w-lateral_speed'" in code and "slider.set(" in code and "slider.end" in code
    assert "__rollover_controls" in code  # a control card's control (dashboards.control_card)
    assert "clearInterval" in code and ", 67);" in code and "* 0.5" in code  # 15 steps of 0.5 km/h per second


def test_motion_label_never_says_minus_zero_degrees():
    import numpy as np

    from dashboards.motion_figure import MotionFigure

    frames = MotionFigure._frames(dict(t=[0.0, 0.1, 0.2], roll_deg=[-0.04, -0.0, -1.26], cg_y=[0.0] * 3, cg_z=[1.0] * 3,
                                       phase=["a"] * 3, poly_y=[[0.0]] * 3, poly_z=[[0.0]] * 3))
    roll = frames["roll_deg"]
    assert roll.tolist() == [0.0, 0.0, -1.3] and not np.signbit(roll[:2]).any()


def _count_calls(monkeypatch, owner, name):
    calls = []
    original = getattr(owner, name)

    def counted(self, *args, **kwargs):
        calls.append(name)
        return original(self, *args, **kwargs)
    monkeypatch.setattr(owner, name, counted)
    return calls


def test_verdict_and_table_share_one_critical_speed_table(monkeypatch):
    """The table depends on the coach alone: a V_y0 step does not run the V2 search again, a change of
    a coach value does (once for the verdict and the table together), and both show the same numbers."""
    from dashboards.first_screen import VerdictView
    from dashboards.tab_views import SpeedTableView

    s = Scenario()
    verdict, table = VerdictView(scenario=s), SpeedTableView(scenario=s)
    table.update_text()
    tables = _count_calls(monkeypatch, Scenario, "critical_speed_table")
    outcomes = _count_calls(monkeypatch, Scenario, "outcome")
    s.lateral_speed = float(from_kmh(31.0))
    table.update_text()
    assert tables == [] and len(outcomes) == 1
    assert "At 31 km/h" in verdict._pane.object and "31 km/h" in table.table.object
    s.coach.track = 2.31  # a value never used before in this process
    table.update_text()
    assert len(tables) == 1
    cvs = Scenario(coach=Coach.paper(track=2.31)).critical_speeds()["CVS"]
    assert speed_kmh_text(float(cvs * 3.6)) in verdict._pane.object and f"{cvs * 3.6:.2f}" in table.table.object
