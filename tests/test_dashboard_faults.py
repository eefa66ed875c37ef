"""Client values a modified page can send: a message in the control's unit, the
control snapped back to the held value, never an exception.

The values go through the paths a client message takes in a server: a widget's ``_process_events``
(Panel's entry point for a client change) and the document's ``apply_json_patch`` (where Bokeh
validates a PATCH-DOC from the page), with the session's document built as in a server.
"""
from __future__ import annotations

import html
import logging
import math

import pytest

from dashboards.compare_view import CURRENT
from rollover import to_kmh

pytestmark = pytest.mark.dashboard(document=True)  # the dash fixture's session document (tests/conftest.py)


def message(d):
    pane = d.input_message
    return pane.object if pane.visible else ""


def model(widget):
    (m, _), = widget._models.values()
    return m


def group_model(dash, key):
    """The control card showing control ``key`` and the data model of its page element."""
    group = dash.control_cards[key]
    (m, _), = group._models.values()
    return group, m.data


def test_v_y0_out_of_range_says_km_h_and_snaps_back(dash):
    group, data = group_model(dash, "lateral_speed")
    held_ms = dash.scenario.lateral_speed
    held = group.values["lateral_speed"]
    revision = data.revision
    group.receive("lateral_speed", 500.0)
    assert "V_y0 must lie in [0, 60] km/h (got 500 km/h)" in message(dash)
    assert "16.66" not in message(dash) and "138.8" not in message(dash)  # no m/s under a km/h label
    assert dash.scenario.lateral_speed == held_ms
    # the page is answered with the held value (its box and slider snap back)
    assert data.values["lateral_speed"] == held and data.revision == revision + 1
    # the next accepted value clears it, also when it equals the held one
    group.receive("lateral_speed", held)
    assert message(dash) == ""
    group.receive("lateral_speed", 500.0)
    group.receive("lateral_speed", 30.0)
    assert message(dash) == "" and math.isclose(to_kmh(dash.scenario.lateral_speed), 30.0, rel_tol=1e-12)
    assert data.values["lateral_speed"] == 30.0


@pytest.mark.parametrize("key, value, expected", [
    ("mass", 1e9, "Mass m must lie in [500, 60000] kg (got 1e+09 kg)"),
    ("k1", 0.01, "k₁ must lie in [0.05, 2] (got 0.01)"),
    ("friction", -1.0, "k_f must lie in [0, 1.5] (got -1)"),
    ("cg_height", float("nan"), "must be a finite number in m"),
    ("duration_min", float("nan"), "Δt min must be a finite number in s (got nan)"),
    ("duration_max", None, "Δt max must be a number in s (got None)"),
    ("lateral_speed", "abc", "V_y0 must be a number in km/h"),
])
def test_every_number_control_refuses_in_its_unit(dash, key, value, expected):
    w = dash.widgets[key]
    held = w.value
    w._process_events({"value": value})
    assert expected.replace("'", "&#x27;") in message(dash)
    assert w.value == held


@pytest.mark.parametrize("key, active", [("variant", 7), ("variant", -1), ("inertia_source", 2),
                                         ("variant", "0"), ("variant", True)])
def test_option_index_that_does_not_exist(dash, key, active):
    w = dash.widgets[key]
    card, data = group_model(dash, key)
    before = w.value
    card.receive(key, active)  # no IndexError, and -1 does not pick the last option
    assert "no option number" in message(dash)
    assert w.value == before
    assert data.values[key] == w.values.index(before)  # the page is sent the held choice
    w._process_events({"active": active})  # the widget's own client path (a notebook cell shows it) refuses it too
    assert "no option number" in message(dash) and w.value == before


def test_unknown_preset_and_tab(dash):
    dash.widgets["preset"]._process_events({"value": "nope"})
    assert "Vehicle preset must be one of" in message(dash) and "nope" in message(dash)
    assert dash.preset == dash.param.preset.default
    dash.tabs._process_events({"active": 42})
    assert "Tab: no option number 42" in message(dash) and dash.tabs.active == 0


def test_next_valid_move_works_after_a_refusal(dash):
    dash.widgets["variant"]._process_events({"active": 7})
    dash.widgets["variant"]._process_events({"active": 1})
    assert message(dash) == "" and dash.scenario.variant == dash.widgets["variant"].values[1]


@pytest.mark.parametrize("value", [None, "abc", [1, 2]])
def test_document_patch_bokeh_refuses_gives_a_message(dash, value, caplog):
    """What a modified page can send as a PATCH-DOC: the tab bar's index (on its page element's data model) refused."""
    tabs = dash.tabs
    m = model(tabs).data
    sent = []
    dash.doc.on_change(lambda e: sent.append((getattr(e, "model", None), getattr(e, "attr", None),
                                              getattr(e, "new", None))))
    with caplog.at_level(logging.WARNING):
        dash.doc.apply_json_patch({"events": [{"kind": "ModelChanged", "model": {"id": m.id}, "attr": "active",
                                               "new": value}]})
    assert "Tab: no option number" in message(dash)
    assert (m, "active", tabs.active) in sent  # the page's tab bar is told the held tab again
    assert not any(r.exc_info for r in caplog.records)  # a one-line warning, no traceback


@pytest.mark.parametrize("value", [None, "abc", [1, 2], 500.0])
def test_a_patch_of_a_control_cards_values_goes_through_the_checks(dash, value, caplog):
    """A modified page may patch a control card's ``values`` instead of sending a message: the same
    check and message, the held value sent back, no traceback."""
    group, data = group_model(dash, "lateral_speed")
    held_ms, held = dash.scenario.lateral_speed, dict(group.values)
    revision = data.revision
    with caplog.at_level(logging.WARNING):
        dash.doc.apply_json_patch({"events": [{"kind": "ModelChanged", "model": {"id": data.id}, "attr": "values",
                                               "new": {**held, "lateral_speed": value}}]})
    assert "V_y0 must" in message(dash) and "km/h" in message(dash)
    assert dash.scenario.lateral_speed == held_ms
    assert dict(data.values) == held and data.revision == revision + 1
    assert not any(r.exc_info for r in caplog.records)


def test_a_killed_browser_is_one_quiet_line(caplog):
    """A write to the websocket of a killed browser leaves a WebSocketClosedError in a task: one INFO
    line, not "Task exception was never retrieved" with a traceback; other exceptions still reach asyncio."""
    import asyncio

    from tornado.websocket import WebSocketClosedError

    from dashboards.serving import quiet_closed_connections

    loop = asyncio.new_event_loop()
    try:
        assert quiet_closed_connections(loop) and quiet_closed_connections(loop)  # idempotent
        handler = loop.get_exception_handler()
        with caplog.at_level(logging.INFO):
            handler(loop, {"message": "Task exception was never retrieved", "exception": WebSocketClosedError()})
        assert [r.levelno for r in caplog.records] == [logging.INFO]
        assert "closed its connection" in caplog.records[0].getMessage()
        caplog.clear()
        with caplog.at_level(logging.INFO):
            handler(loop, {"message": "Task exception was never retrieved", "exception": RuntimeError("real")})
        assert any(r.levelno == logging.ERROR and r.exc_info for r in caplog.records)
    finally:
        loop.close()


def test_an_unknown_patch_event_kind_and_a_deeply_nested_value_are_refused_quietly(dash, caplog):
    """A PATCH-DOC with an event kind Bokeh does not know, and a value nested 50,000 deep, reach the
    document's ``apply_json_patch``: a warning, no exception (which the server would log as a traceback).

    A websocket message nested deeper than Python's JSON decoder takes fails in Bokeh's protocol layer,
    before the document sees it; that is Bokeh's to answer (it closes the connection)."""
    _, data = group_model(dash, "preset")  # the sidebar's control card (its values on its data model)
    deep = 0.0
    for _ in range(50_000):
        deep = [deep]
    held = dict(data.values)
    with caplog.at_level(logging.WARNING):
        dash.doc.apply_json_patch({"events": [{"kind": "Bogus"}]})
        dash.doc.apply_json_patch({"events": [{"kind": "ModelChanged", "model": {"id": data.id}, "attr": "values",
                                               "new": deep}]})
    assert data.values == held
    assert sum("refused a client patch" in r.getMessage() for r in caplog.records) == 2


@pytest.mark.parametrize("value, expected", [([CURRENT, "no such bus"], "no vehicle named 'no such bus'"),
                                             (CURRENT, "a list of names is expected"),
                                             ([CURRENT] * 2, "at most 4 different vehicles")])
def test_compare_choice_of_unknown_names_is_refused_with_a_message(dash, value, expected):
    choice = dash.widgets["compare"]
    before = list(choice.value)
    choice._process_events({"value": value})
    shown = html.unescape(message(dash))
    assert expected in shown and "Vehicles to compare" in shown
    assert list(choice.value) == before


@pytest.mark.parametrize("key, events, expected", [("variant", {"active": 1.5}, "no option number 1.5"),
                                                   ("duration_min", {"value": "abc"}, "Δt min")])
def test_a_control_value_of_the_wrong_kind_gets_a_message(dash, key, events, expected):
    w = dash.widgets[key]
    before = w.value
    w._process_events(events)
    assert expected in message(dash)
    assert w.value == before


@pytest.mark.parametrize("css_class, value, expected", [
    ("rv-w-u-mass_sigma", 1e308, "Mass m: σ must lie in [0, 20] % of m (got 1e+308 % of m)"),
    ("rv-w-u-track_sigma", float("nan"), "Track T: σ must be a finite number in mm (got nan)"),
    ("rv-w-u-n_samples", 1.5, "Monte Carlo samples must be a whole number"),
    ("rv-w-u-n_v2", 10**9, "V2 samples must lie in [0, 4096]"),
    ("rv-w-u-component", "no such option", "§2.2 band component must be one of"),
])
def test_the_uncertainty_controls_refuse_in_their_unit(dash, css_class, value, expected):
    """The Uncertainty tab's spreads and counts (no declaration of their own) answer like the sidebar's, as the
    page sends them (its card's message) and through the widget that holds each (a notebook cell may show it)."""
    from dashboards.dashboard_common import UNCERTAINTY_TAB

    dash.tabs.active = UNCERTAINTY_TAB
    card, key = dash.uncertainty_view._controls, css_class[len("rv-w-"):]
    w = card.widgets[key]
    held = w.value
    card.receive(key, value)
    assert expected in html.unescape(message(dash))
    assert w.value == held and card.values[key] == held
    dash.input_guard._set("")
    w._process_events({"value": value})
    assert expected in html.unescape(message(dash))
    assert w.value == held


def test_a_range_beyond_the_fixed_ends_is_refused(dash):
    from dashboards.dashboard_common import UNCERTAINTY_TAB

    dash.tabs.active = UNCERTAINTY_TAB
    card = dash.uncertainty_view._controls
    held = card.widgets["u-k1_range"].value
    card.receive("u-k1_range", [0.3, 1e308])
    assert "Inertia coefficient k₁: uniform range must lie in [0.05, 2] (got 1e+308)" in html.unescape(message(dash))
    assert card.widgets["u-k1_range"].value == held and tuple(card.values["u-k1_range"]) == tuple(held)
    card.receive("u-k1_range", [0.3, 0.7])  # inside the ends: taken (a list, as JSON sends it)
    assert message(dash) == "" and dash.uncertainty_view.k1_range == (0.3, 0.7)


@pytest.mark.parametrize("value, expected", [("", "the file is empty (0 bytes)"),
                                             ("not base64!", "not base64"), (None, "no file data")])
def test_a_bad_upload_says_why(dash, value, expected):
    w = dash.widgets["vehicle_upload"]
    w._process_events({"value": value})
    text = html.unescape(message(dash))
    assert text.startswith("Vehicle upload: ") and expected in text


def test_the_motion_player_refuses_a_frame_that_does_not_exist(dash):
    from dashboards.dashboard_common import TAB_VIEWS

    motion_tab = next(i for i, keys in TAB_VIEWS.items() if "motion" in keys)
    dash.tabs.active = motion_tab
    w = dash.widgets["player"]
    held = w.value
    w._process_events({"value": 10**6})
    assert f"Motion frame must lie in [0, {w.end}] (got 1e+06)" in message(dash)
    assert w.value == held


def test_a_controls_range_is_read_when_the_value_arrives(dash):
    """A check made from a widget's own ends follows them (a player's last frame moves with its data)."""
    import panel as pn

    from dashboards.controls import InputGuard

    shown = []
    guard = InputGuard(shown.append)
    player = pn.widgets.Player(name="Motion frame", start=0, end=10, value=0)
    assert guard.cover(pn.Column(player)) == 1
    player._process_events({"value": 20})
    assert shown[-1] == "Motion frame must lie in [0, 10] (got 20)" and player.value == 0
    player.end = 30
    player._process_events({"value": 20})
    assert shown[-1] == "" and player.value == 20
