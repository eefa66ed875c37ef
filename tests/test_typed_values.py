"""Sliders with a typed value and keyboard steps of about 1 % of their range (rollover.parameters,
dashboards.control_card, dashboards.accessibility.slider_keys). A typed value reaches the server as the
page's message ``{key, value}`` (:meth:`dashboards.control_card.ControlCard.receive`)."""
from __future__ import annotations

import pytest

from dashboards import controls as C
from dashboards.accessibility import slider_keys
from rollover.parameters import PARAMETERS, by_name

pytestmark = pytest.mark.dashboard(n_durations=20)
SLIDER_PARAMETERS = [p for p in PARAMETERS if p.control == "slider"]


@pytest.mark.parametrize("p", SLIDER_PARAMETERS, ids=lambda p: p.name)
def test_one_key_step_is_about_one_percent_of_the_slider(p):
    lo, hi = (p.to_display(b) for b in p.teaching_bounds)
    assert 0.005 <= p.keyboard_step / (hi - lo) <= 0.015
    assert slider_keys()[f"rv-w-{p.name}"] == p.keyboard_step


def test_every_slider_is_shown_by_a_card_that_follows_it_both_ways(dash):
    cards = dash.control_cards
    assert set(C.SLIDERS) <= set(cards)
    for key in C.SLIDERS:
        assert cards[key].values[key] == pytest.approx(dash.widgets[key].value)
        item = next(i for i in cards[key].items if i["key"] == key)
        assert item["label"] == dash.widgets[key].name and item["key_step"] == by_name()[key].keyboard_step
    cards["track"].receive("track", 2.1234)
    assert dash.coach.track == pytest.approx(2.1234) and dash.widgets["track"].value == pytest.approx(2.1234)
    assert cards["track"].values["track"] == pytest.approx(2.1234)
    dash.coach.cg_height = 1.2
    assert cards["cg_height"].values["cg_height"] == pytest.approx(1.2)


def test_vy0_is_typed_in_kmh(dash):
    dash.control_cards["lateral_speed"].receive("lateral_speed", 36.0)
    assert dash.scenario.lateral_speed == pytest.approx(10.0)  # 36 km/h = 10 m/s
    assert dash.input_guard.message == ""


@pytest.mark.parametrize("key, value, words", [("mass", 99999.0, "[500, 60000] kg (got 99999 kg)"),
                                               ("lateral_speed", 75.0, "km/h (got 75 km/h)"),
                                               ("track", float("nan"), "finite number in m"),
                                               ("mass", "", "must be a number in kg (got '')"),
                                               ("mass", None, "must be a number in kg (got None)")])
def test_a_typed_value_outside_the_range_is_refused_in_its_unit_and_snaps_back(dash, key, value, words):
    owner = dash.scenario if key == "lateral_speed" else dash.coach
    card = dash.control_cards[key]
    held, shown, revision = getattr(owner, key), card.values[key], card.revision
    card.receive(key, value)
    assert words in dash.input_guard.message
    assert getattr(owner, key) == held
    # the answer: the held value again, with a new revision (the page's box and slider snap back)
    assert card.values[key] == shown and card.revision == revision + 1


def test_a_typed_value_beyond_the_slider_inside_the_range_is_taken(dash):
    """The slider spans the teaching range (1000–30000 kg); a typed value up to the physical range counts."""
    dash.control_cards["mass"].receive("mass", 45000.0)
    assert dash.coach.mass == 45000.0 and dash.input_guard.message == ""


def test_a_message_for_no_control_changes_nothing_and_is_answered(dash):
    card = dash.control_cards["mass"]
    before, revision = dict(card.values), card.revision
    card._handle_msg({"key": "no_such_control", "value": 1.0})
    card._handle_msg(["not", "a", "message"])
    assert card.values == before and card.revision == revision + 1 and dash.coach.mass == before["mass"]


@pytest.mark.parametrize("key, value, words", [
    ("duration_min", 2.0, "Δt min must be less than Δt max = 1 s (got 2 s)"),
    ("duration_min", 1.0, "Δt min must be less than Δt max = 1 s (got 1 s)"),
    ("duration_max", 0.0005, "Δt max must be greater than Δt min = 0.001 s (got 0.0005 s)")])
def test_dt_ends_out_of_order_are_refused_in_seconds_not_swapped(dash, key, value, words):
    s, card = dash.scenario, dash.control_cards[key]
    held = (s.duration_min, s.duration_max)
    card.receive(key, value)
    assert dash.input_guard.message == words
    assert (s.duration_min, s.duration_max) == held and card.values[key] == getattr(s, key)  # the box snaps back
    card.receive(key, 0.002 if key == "duration_min" else 2.0)  # in order: taken
    assert dash.input_guard.message == "" and getattr(s, key) == (0.002 if key == "duration_min" else 2.0)
    assert card.values[key] == getattr(s, key)
