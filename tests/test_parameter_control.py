"""The sidebar's controls drawn from their declarations, each widget made on first use
(dashboards.lazy_controls: ParameterControl, ButtonControl, LazyWidgets; dashboards.control_card)."""
from __future__ import annotations

import math

import pytest

from dashboards import controls as C
from dashboards import lazy_controls as LC
from dashboards.control_card import _WidgetControl, control_item

pytestmark = pytest.mark.dashboard(n_durations=20)

def _sidebar_controls(dash):
    return {k: c for k, c in dash.widgets.controls.items()}


def _close(a, b):
    if isinstance(a, float) or isinstance(b, float):
        return a == pytest.approx(b, rel=1e-12)
    return a == b and type(a) is type(b)


def test_every_sidebar_control_is_drawn_from_its_declaration_as_its_widget_would_draw_it(dash):
    controls = _sidebar_controls(dash)
    assert set(C.SLIDERS) | {"inertia_source", "variant", "duration_min", "duration_max", "log_x", "preset",
                             "reset"} <= set(controls)
    for key, control in controls.items():
        card = dash.control_cards[key]
        drawn = next(i for i in card.items if i["key"] == key)
        step = drawn.get("key_step")
        before = control_item(key, control.kind, control, step, drawn["note"])
        lazy_value = control.page_value()
        widget = control.widget  # made now
        assert control_item(key, control.kind, _WidgetControl(control.kind, widget), step, drawn["note"]) == before
        assert {k: v for k, v in drawn.items() if k != "group"} == before
        shown = _WidgetControl(control.kind, widget).page_value()
        assert _close(lazy_value, shown), key


def _model_values(control):
    """Values of the control's parameter, in its own unit, across its range or its options."""
    p = control.owner.param[control.name]
    if control.kind == "slider":
        lo, hi = p.get_soft_bounds()
        return [lo, 0.37 * lo + 0.63 * hi, hi]
    if control.kind in ("choice", "select"):
        return list(p.objects)
    if control.kind == "check":
        return [False, True, False]
    lo, hi = p.bounds
    return [lo * 3.0, min(hi, 1.5)]


def test_a_control_shows_the_same_value_before_and_after_its_widget_is_made():
    from dashboards import create_dashboard

    lazy, made = create_dashboard(), create_dashboard()
    for key, control in lazy.widgets.controls.items():
        if isinstance(control, LC.ButtonControl):
            continue
        made.widgets[key]  # this one's widget exists, the other's not
        for value in _model_values(control):
            if key == "duration_max":
                value = max(value, 2.0 * made.scenario.duration_min)
            for d in (lazy, made):
                setattr(d.widgets.controls[key].owner, key, value)
            assert not control.made
            shown, held = (d.control_cards[key].values[key] for d in (lazy, made))
            assert _close(shown, held), (key, value)
            assert _close(held, _WidgetControl(control.kind, made.widgets[key]).page_value())


def test_a_served_session_makes_no_sidebar_widget_until_a_value_arrives(served_first_document):
    from panel.io.state import set_curdoc

    d, doc = served_first_document
    with set_curdoc(doc):
        lazy = d.widgets.controls
        assert lazy and not any(c.made for c in lazy.values())
        assert not set(d.widgets.made()) & set(lazy)
        assert set(lazy) <= set(d.widgets) and len(d.widgets) == len(list(d.widgets))
        card = d.control_cards["mass"]
        card.receive("mass", -5.0)  # refused: made and guarded now, the card snaps back
        assert lazy["mass"].made and d.input_guard.guards(d.widgets["mass"])
        assert "Mass" in d._input_message.pane.object and card.values["mass"] == d.coach.mass
        card.receive("mass", 14000.0)
        assert d.coach.mass == 14000.0 and card.values["mass"] == 14000.0
        assert [k for k in lazy if lazy[k].made] == ["mass"]


def test_a_script_that_looks_a_widget_up_moves_the_model_and_the_card_follows(dash):
    w = dash.widgets["lateral_speed"]  # km/h
    w.value = 36.0
    assert math.isclose(dash.scenario.lateral_speed, 10.0, rel_tol=1e-12)
    assert dash.control_cards["lateral_speed"].values["lateral_speed"] == 36.0
    dash.scenario.lateral_speed = 5.0  # the model moves: the widget and then the card follow
    assert dash.control_cards["lateral_speed"].values["lateral_speed"] == pytest.approx(18.0, rel=1e-12)
    assert w.value == pytest.approx(18.0, rel=1e-12)


def test_lazy_widgets_behave_as_a_mapping():
    made = []

    def control(key):
        return LC.ButtonControl(key, lambda: made.append(key) or _Widget(key))

    w = LC.LazyWidgets({"a": "held a", "b": control("b")})
    assert list(w) == ["a", "b"] and len(w) == 2 and "b" in w and made == []
    assert w.holder("b") is w.controls["b"] and w.made() == {"a": "held a"}
    assert w["b"].key == "b" and w["b"] is w["b"] and made == ["b"] and list(w.made()) == ["a", "b"]
    w["c"] = "held c"
    assert list(w) == ["a", "b", "c"] and w.get("zzz") is None
    del w["b"]
    assert list(w) == ["a", "c"]
    with pytest.raises(KeyError):
        w["zzz"]


class _Widget:
    """A stand-in for a Panel widget: a parameter list without "value"."""

    param = ()

    def __init__(self, key):
        self.key = key
