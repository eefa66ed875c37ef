"""Values a modified page sends, in a real browser.

``panel serve app.py`` on localhost (one server for the module) driven by Debian's Chromium. The test
sets a control's Bokeh model from the page (``Bokeh.documents[0]`` ... ``.value = ...``), which sends
the same PATCH-DOC a modified client would, and checks the message on the page (in the control's own
unit), that the control snaps back to the held value, that the next valid move works, and that
neither the console nor the server log shows a traceback.
"""
from __future__ import annotations


import pytest
from browser_pages import CONTROL_FN, READY_JS

from dashboards.testing import wait_for


pytestmark = pytest.mark.browser

FIND_JS = """(cls) => [...Bokeh.documents[0].all_models].find(m => m.css_classes && m.css_classes.includes(cls)
                                                        && ('value' in m || 'active' in m))"""
# a widget's Bokeh model property, or for a control of a sidebar card (dashboards.control_card) what its
# page element sends: the message {key, value}, whatever the value
SET_JS = ("([cls, attr, value]) => { const m = (" + FIND_JS + ")(cls); if (m != null) { m[attr] = value; return; } "
          + CONTROL_FN + " control(cls).set(value); }")
GET_JS = ("([cls, attr]) => { const m = (" + FIND_JS + ")(cls); if (m != null) { return m[attr]; } "
          + CONTROL_FN + " return control(cls).get(); }")
MESSAGE_JS = """() => {
  const m = [...Bokeh.documents[0].all_models].find(m => m.css_classes && m.css_classes.includes('rv-input-message'));
  return m == null ? null : (m.visible ? String(m.object == null ? m.text : m.object) : '');
}"""
SOURCE_MAX_JS = """(name) => { const s = Bokeh.documents[0].get_model_by_name(name);
  return Math.max(...Array.from(s.data.k).filter(Number.isFinite)); }"""


@pytest.fixture(scope="module")
def page(browser, server):
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    pg = context.new_page()
    pg.console_lines = []
    pg.on("console", lambda m: pg.console_lines.append((m.type, m.text)))
    pg.on("pageerror", lambda e: pg.console_lines.append(("error", str(e))))
    pg.goto(f"{server[0]}/app")
    pg.wait_for_function(READY_JS, timeout=60000)
    pg.wait_for_timeout(500)
    yield pg
    context.close()


def wait(cond, message, timeout=15.0):
    wait_for(cond, message, timeout)


@pytest.mark.parametrize("cls, attr, bad, expected", [
    ("rv-w-lateral_speed", "value", 500, "V_y0 must lie in [0, 60] km/h (got 500 km/h)"),
    ("rv-w-lateral_speed", "value", None, "V_y0 must be a number in km/h"),
    ("rv-w-lateral_speed", "value", "abc", "V_y0 must be a number in km/h"),
    ("rv-w-variant", "active", 7, "no option number 7"),
    ("rv-w-variant", "active", -1, "no option number -1"),
    ("rv-w-duration_min", "value", float("nan"), "Δt min must be a finite number in s"),
    ("rv-w-preset", "value", "nope", "Vehicle preset must be one of"),
])
def test_a_refused_value_gives_a_message_and_snaps_back(page, server, cls, attr, bad, expected):
    held = page.evaluate(GET_JS, [cls, attr])
    page.evaluate(SET_JS, [cls, attr, bad])
    wait(lambda: expected in (page.evaluate(MESSAGE_JS) or "").replace("&#x27;", "'"),
         f"no message {expected!r} (got {page.evaluate(MESSAGE_JS)!r})")
    wait(lambda: page.evaluate(GET_JS, [cls, attr]) == held, "the control did not snap back to the held value")
    assert "16.66" not in page.evaluate(MESSAGE_JS)  # never m/s under a km/h label
    # the next valid move works and clears the message
    before = page.evaluate(SOURCE_MAX_JS, "obstacle_vy0:current")
    page.evaluate(SET_JS, ["rv-w-lateral_speed", "value", 30.0 if page.evaluate(GET_JS, ["rv-w-lateral_speed", "value"]) != 30.0 else 20.0])
    wait(lambda: page.evaluate(MESSAGE_JS) == "", "the message did not clear on the next accepted value")
    wait(lambda: page.evaluate(SOURCE_MAX_JS, "obstacle_vy0:current") != before, "the plot did not follow the next move")
    errors = [t for kind, t in page.console_lines if kind == "error"]
    assert not errors, errors
    log = server[1].read_text()
    assert "Traceback" not in log and "Task exception" not in log, log[-3000:]
