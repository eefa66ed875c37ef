"""Shareable links, the Compare tab and the CSV downloads in a real browser.

``panel serve app.py`` on localhost (one server for the module) driven by Debian's Chromium: a URL
with parameters restores the sliders, moving a slider rewrites the address without a reload, a bad
value in the address shows the message naming the parameter and its unit and keeps the default, a
downloaded CSV parses back to the data of the page's Bokeh source, and no request leaves localhost.
"""
from __future__ import annotations

import csv
import io
import math
import urllib.parse
from pathlib import Path

import pytest
from browser_pages import CONTROLS_READY_JS, VALUE_JS, drag_slider

from dashboards.testing import wait_for


pytestmark = pytest.mark.browser

BUS = "School bus (McHenry, Ref. 24)"
SOURCE_JS = """(name) => {
  const s = Bokeh.documents[0].get_model_by_name(name);
  return s == null ? null : {k: Array.from(s.data.k, x => Number.isFinite(x) ? x : null),
                             dt: Array.from(s.data.dt)};
}"""
MODEL_JS = """(cls) => {
  const m = [...Bokeh.documents[0].all_models].find(m => m.css_classes && m.css_classes.includes(cls));
  return m == null ? null : {visible: m.visible, text: m.object == null ? (m.text == null ? null : String(m.text)) : String(m.object)};
}"""


class Page:
    def __init__(self, browser, base, query=""):
        self.base = base
        self.context = browser.new_context(viewport={"width": 1400, "height": 1000}, accept_downloads=True)
        self.page = self.context.new_page()
        self.requests, self.errors = [], []
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(f"{base}/app{query}")
        self.page.wait_for_function(CONTROLS_READY_JS, timeout=60000)
        self.page.wait_for_timeout(800)

    def close(self):
        self.context.close()

    def slider(self, key):
        return self.page.evaluate(VALUE_JS, f"rv-w-{key}")

    def model(self, cls):
        return self.page.evaluate(MODEL_JS, cls)

    def source(self, name):
        return self.page.evaluate(SOURCE_JS, name)

    def query(self):
        """The page address's query, read in the page (``page.url`` lags same-document navigation)."""
        return urllib.parse.parse_qs(self.page.evaluate("() => window.location.search").lstrip("?"))

    def wait(self, cond, message, timeout=20.0):
        wait_for(cond, message, timeout)

    def external_requests(self):
        local = (self.base + "/", "blob:", "data:")
        return [u for u in self.requests if not u.startswith(local)]


@pytest.fixture
def open_page(browser, server):
    pages = []

    def make(query=""):
        p = Page(browser, server[0], query)
        pages.append(p)
        return p

    yield make
    for p in pages:
        assert p.external_requests() == [], "a request left localhost"
        assert p.errors == []
        p.close()


def test_a_link_restores_the_sliders_tab_and_compared_vehicles(open_page):
    q = urllib.parse.urlencode([("cg_height", "1.2"), ("lateral_speed", "5"), ("k1", "0.5"), ("tab", "obstacle_hg"),
                                ("compare", "current"), ("compare", BUS)])
    p = open_page("?" + q)
    p.wait(lambda: p.slider("cg_height") == pytest.approx(1.2), "cg_height not restored from the link")
    assert p.slider("lateral_speed") == pytest.approx(18.0)  # 5 m/s in km/h
    assert p.slider("k1") == pytest.approx(0.5)
    p.wait(lambda: p.source("obstacle_hg:current") is not None, "the H_g tab is not the one shown")
    # no warning about the address: its pane is not even in the page until one is shown
    assert (p.model("rv-url-check") or {"visible": False})["visible"] is False
    assert p.query()["compare"] == ["current", BUS]


def test_moving_a_slider_changes_the_address_without_a_reload(open_page):
    p = open_page()
    p.wait(lambda: "cg_height" in p.query(), "the state never reached the address")
    p.page.evaluate("() => { window.__not_reloaded = true; }")
    drag_slider(p.page, "rv-w-cg_height", 40)
    p.wait(lambda: p.slider("cg_height") != pytest.approx(1.083), "the slider did not move")
    # (the drag's last values may still be arriving: the address follows the value the slider holds)
    p.wait(lambda: float(p.query()["cg_height"][0]) == pytest.approx(p.slider("cg_height"), abs=1e-9),
           "the address did not follow the slider")
    assert p.page.evaluate("() => window.__not_reloaded === true")


def test_a_bad_value_in_the_address_shows_the_message_and_keeps_the_default(open_page):
    p = open_page("?cg_height=abc&mass=1&preset=nope&lateral_speed=5")
    p.wait(lambda: (p.model("rv-url-check") or {}).get("visible"), "no message for the bad address")
    text = p.model("rv-url-check")["text"]
    assert "cg_height [m] must be a number" in text
    assert "mass [kg] must be between 500 and 60000" in text and "preset must be one of" in text
    assert p.slider("cg_height") == pytest.approx(1.083) and p.slider("mass") == pytest.approx(10138)
    assert p.slider("lateral_speed") == pytest.approx(18.0)  # the good value is kept


def test_a_downloaded_csv_is_the_plotted_data(open_page):
    p = open_page("?tab=obstacle_vy0")
    p.wait(lambda: p.source("obstacle_vy0:current") is not None, "no §2.1 figure")
    plotted = p.source("obstacle_vy0:current")
    with p.page.expect_download() as info:
        p.page.locator(".rv-w-csv_obstacle_vy0 button").first.click()
    text = Path(info.value.path()).read_text(encoding="utf-8")
    rows = [r for r in csv.DictReader(io.StringIO(text)) if r["curve"] == "current"]
    k = [None if math.isnan(float(r["k_G"])) else float(r["k_G"]) for r in rows]
    assert [float(r["duration_s"]) for r in rows] == plotted["dt"]
    assert k == plotted["k"]  # exactly the numbers in the page's Bokeh source


def test_the_compare_tab_shows_two_vehicles(open_page):
    p = open_page("?" + urllib.parse.urlencode([("tab", "compare"), ("compare", "current"), ("compare", BUS)]))
    p.wait(lambda: p.page.locator("#compare-table").count() > 0, "no comparison table")
    heads = p.page.locator("#compare-table thead th").all_inner_texts()
    assert heads[1:3] == ["Current vehicle (sliders)", BUS]
    p.wait(lambda: p.source("compare:v1") is not None and any(v is not None for v in p.source("compare:v1")["k"]),
           "the second vehicle's curve is not drawn")
    assert all(v is None for v in p.source("compare:v2")["k"])
