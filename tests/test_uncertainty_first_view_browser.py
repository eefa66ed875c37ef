"""The Uncertainty tab's first view as the page receives it (Debian's Chromium, Playwright): the tab's
first message carries its layout with the CVS histogram and its data, and the other figures and the
controls follow in two more messages. Every message that brings figures makes the browser lay out the
whole tab and paint its figures again (a few hundred ms each here), so their number is what is checked;
how long they take is the benchmark's business (benchmarks/bench_uncertainty_tab.py), not a test's."""
from __future__ import annotations

import json

import pytest
from browser_pages import READY_JS

from dashboards.uncertainty_view import FIGURES

pytestmark = pytest.mark.browser

FIGURES_JS = """(names) => names.every(n => Bokeh.documents[0].get_model_by_name(n) != null)"""
# the CVS histogram's source has its data in the same task as the figure first appears in the page
HIST_WATCH_JS = """() => {
  const doc = Bokeh.documents[0];
  window.__hist_on_arrival = null;
  const check = () => {
    const s = doc.get_model_by_name('uncertainty:CVS_hist');
    if (s == null) return;
    window.__hist_on_arrival = Array.from(s.data.top || []).reduce((a, b) => a + b, 0);
    doc.remove_on_change(check);
  };
  doc.on_change(check);
}"""


def _new_models(content):
    """Names of the Bokeh models a PATCH-DOC content frame brings into the page."""
    names = []

    def walk(x):
        if isinstance(x, dict):
            if x.get("type") == "object" and "name" in x and "id" in x and "attributes" in x:
                names.append(x["name"])
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)

    walk(content)
    return names


@pytest.fixture
def page(browser, server):
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    pg = context.new_page()
    pg.frames_in = []
    pg.on("websocket", lambda ws: ws.on("framereceived", lambda p: pg.frames_in.append(p)))
    pg.goto(f"{server[0]}/app")
    pg.wait_for_function(READY_JS, timeout=60000)
    pg.wait_for_timeout(500)
    yield pg
    context.close()


def test_first_view_reaches_the_page_in_three_messages_the_cvs_histogram_in_the_first(page):
    page.evaluate(HIST_WATCH_JS)
    page.frames_in.clear()
    page.locator(".rv-tab", has_text="Uncertainty").first.click()
    names = [f"uncertainty:{key}" for key in FIGURES]
    page.wait_for_function(FIGURES_JS, arg=names, timeout=60000)
    page.wait_for_timeout(1500)  # anything still on its way
    contents = []
    for frame in page.frames_in:
        if isinstance(frame, str) and frame.startswith('{"events"'):
            contents.append(json.loads(frame))
    with_figures = [m.count("Figure") for m in map(_new_models, contents) if "Figure" in m]
    layout = next(i for i, c in enumerate(contents) if "rv-uncertainty" in json.dumps(c))
    assert "Figure" in _new_models(contents[layout])  # the tab's layout comes with its first figure
    assert with_figures == [1, 3, 3], with_figures  # the CVS histogram, then two groups of three
    assert page.evaluate("() => window.__hist_on_arrival") > 0  # with its samples
