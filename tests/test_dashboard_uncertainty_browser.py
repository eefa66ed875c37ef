"""The Uncertainty tab and the engine-check button in a real browser (Debian's Chromium, Playwright):
the tab renders offline, a spread control changes the histogram's data; the engine check shows
progress, the sliders keep working while it runs, then its result appears."""
from __future__ import annotations

import time

import pytest
from browser_pages import READY_JS, SET_JS, drag_slider

from dashboards.testing import wait_for

from dashboards.engine_view import mujoco_available

pytestmark = pytest.mark.browser

HIST_JS = """(name) => {
  const s = Bokeh.documents[0].get_model_by_name(name);
  return s == null ? null : {left: Array.from(s.data.left), top: Array.from(s.data.top)};
}"""
CURVE_JS = """(name) => {
  const s = Bokeh.documents[0].get_model_by_name(name);
  return s == null ? null : Array.from(s.data.k, x => Number.isFinite(x) ? x : null);
}"""
# the engine view's spinner (Panel's LoadingSpinner: an HTML model with the classes "loader" and "spin"), shown or not
SPINNER_JS = """() => [...Bokeh.documents[0].all_models].some(m => m.css_classes && m.visible &&
  m.css_classes.includes('loader') && m.css_classes.includes('spin'))"""


@pytest.fixture
def page(browser, server):
    base = server[0]
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    pg = context.new_page()
    pg.requests, pg.errors = [], []
    pg.on("request", lambda r: pg.requests.append(r.url))
    pg.on("pageerror", lambda e: pg.errors.append(str(e)))
    pg.on("console", lambda m: m.type == "error" and pg.errors.append(m.text))
    pg.goto(f"{base}/app")
    pg.wait_for_function(READY_JS, timeout=60000)
    pg.wait_for_timeout(500)
    pg.base = base
    yield pg
    context.close()


def _wait(cond, message, timeout=20.0):
    wait_for(cond, message, timeout)


def _drag(page, css, dx):
    return drag_slider(page, css, dx)[0]


def _external(page):
    local = (page.base + "/", "blob:", "data:")
    return [u for u in page.requests if not u.startswith(local)]


def test_uncertainty_tab_renders_offline_and_follows_a_spread(page):
    assert page.evaluate(HIST_JS, "uncertainty:CVS_hist") is None  # hidden tab: not in the page
    page.locator(".rv-tab", has_text="Uncertainty").first.click()
    _wait(lambda: (page.evaluate(HIST_JS, "uncertainty:CVS_hist") or {}).get("top") and
          sum(page.evaluate(HIST_JS, "uncertainty:CVS_hist")["top"]) > 0, "the CVS histogram did not render",
          60)  # the first view imports HoloViews (~5 s on an idle 2-core machine) and runs the analysis
    _wait(lambda: page.evaluate(HIST_JS, "uncertainty:V2_hist") is not None, "the V2 histogram did not render")
    before = page.evaluate(HIST_JS, "uncertainty:CVS_hist")
    _drag(page, "rv-w-u-cg_height_sigma", 60)
    _wait(lambda: page.evaluate(HIST_JS, "uncertainty:CVS_hist")["left"] != before["left"],
          "moving the CG-height spread did not change the histogram")
    _wait(lambda: page.locator("[data-basis=cg_height]").first.inner_text().startswith("User value"),
          "the changed spread's basis does not say it is the user's value")
    assert _external(page) == []
    assert page.errors == []


@pytest.mark.skipif(not mujoco_available(), reason="needs the [engine] extra (mujoco)")
def test_engine_check_runs_in_the_background(page):
    page.locator(".rv-w-engine button").first.click()
    _wait(lambda: page.locator("[data-status=running]").count() > 0, "no progress shown")
    _wait(lambda: page.evaluate(SPINNER_JS), "no spinner shown", 5)
    _wait(lambda: "Running" in page.locator("[data-status=running]").first.inner_text(), "no stage shown", 10)
    # the page stays responsive: a slider drag moves the curve while the engine runs
    before = page.evaluate(CURVE_JS, "obstacle_vy0:current")
    t0 = time.time()
    _drag(page, "rv-w-lateral_speed", 40)
    _wait(lambda: page.evaluate(CURVE_JS, "obstacle_vy0:current") != before, "the curve did not follow", 10)
    responded = time.time() - t0
    assert page.locator("[data-status=running]").count() > 0, "the check ended before the slider responded"
    print(f"slider answered in {responded:.2f} s while the engine ran")
    _wait(lambda: page.locator("tr[data-kind=v2]").count() > 0, "no engine result", 120)
    assert page.locator("tr[data-kind=cvs] [data-bracket]").first.inner_text() == "yes"
    assert page.locator("[data-status=done]").count() > 0
    assert not page.evaluate(SPINNER_JS)
    assert _external(page) == [] and page.errors == []


def _ms(page):
    """The shown analysis' "Computed in … ms" (None before the first); Playwright's locator reaches
    into the panes' shadow roots."""
    loc = page.locator("[data-ms]")
    return loc.first.inner_text() if loc.count() else None


def _v2(page):
    """The V2 histogram's counts: they change only when a whole analysis (with V2) is shown."""
    return (page.evaluate(HIST_JS, "uncertainty:V2_hist") or {}).get("top")


def test_another_session_is_served_while_the_analysis_runs(page, browser):
    """One session recomputes a heavy analysis (65,536 samples, 4,096 for V2, 1,024 V2 Sobol' base samples);
    a second session's slider move is answered before that analysis is shown (the server's event loop is
    not held: so large a CVS part is computed in the worker process too)."""
    page.locator(".rv-tab", has_text="Uncertainty").first.click()
    _wait(lambda: _ms(page) is not None and _v2(page) and sum(_v2(page)) > 0, "the first analysis was not shown", 60)
    _wait(lambda: page.locator("[data-p180]").count() > 0, "P(180° roll) was not shown", 30)
    other = browser.new_page(viewport={"width": 1400, "height": 1000})
    try:
        other.goto(f"{page.base}/app")
        other.wait_for_function(READY_JS, timeout=60000)
        other.wait_for_timeout(500)
        before = other.evaluate(CURVE_JS, "obstacle_vy0:current")
        other.evaluate(SET_JS, ["rv-w-lateral_speed", 27.0])  # a first move (the session's first update)
        _wait(lambda: other.evaluate(CURVE_JS, "obstacle_vy0:current") != before, "the other session is not live", 60)
        shown = _v2(page)
        before = other.evaluate(CURVE_JS, "obstacle_vy0:current")
        page.evaluate(SET_JS, ["rv-w-u-n_samples", 65536])
        page.evaluate(SET_JS, ["rv-w-u-n_v2", 4096])
        page.evaluate(SET_JS, ["rv-w-u-n_sobol_v2", 1024])
        page.wait_for_timeout(300)  # the change has reached the server and the analysis has started
        other.evaluate(SET_JS, ["rv-w-lateral_speed", 31.0])
        _wait(lambda: other.evaluate(CURVE_JS, "obstacle_vy0:current") != before,
              "the other session's curve did not follow its slider", 60)
        assert _v2(page) == shown, "the other session was answered only after the analysis had finished"
        _wait(lambda: _v2(page) != shown, "the heavy analysis was never shown", 120)
        _wait(lambda: page.locator("[data-p180]").count() > 0, "the tab still says V2 is being computed", 30)
    finally:
        other.close()
    assert page.errors == []
