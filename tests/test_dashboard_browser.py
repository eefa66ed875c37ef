"""The served dashboard in a real browser: ``panel serve app.py`` on localhost, driven in Debian's Chromium.

One server for the module (started as a subprocess, killed at the end, its log kept to check that
nothing was logged as a traceback). The tests read the plotted data straight from the page's Bokeh
document (``window.Bokeh.documents[0]``, sources named ``"<figure>:<curve>"``) and the table from
its HTML, after dragging the real slider handles with the mouse.
"""
from __future__ import annotations


import pytest
from browser_pages import READY_JS, SET_JS, VALUE_JS, drag_slider

from dashboards.testing import wait_for


pytestmark = pytest.mark.browser

SOURCE_JS = """(name) => {
  const doc = Bokeh.documents[0];
  const s = doc.get_model_by_name(name);
  const values = (k) => Array.from(k, x => Number.isFinite(x) ? x : null);
  if (s == null) return null;
  return s.data.k != null ? values(s.data.k) : Array.from(s.data.ys, values);  // a curve, or a MultiLine's rows
}"""
MODEL_JS = """(cls) => {
  const doc = Bokeh.documents[0];
  const m = [...doc.all_models].find(m => m.css_classes && m.css_classes.includes(cls));
  return m == null ? null : {visible: m.visible, text: m.text == null ? null : String(m.text)};
}"""


class Session:
    """One browser context on the app, recording every request and console message."""

    def __init__(self, browser, base, path="/app"):
        self.base = base
        self.context = browser.new_context(viewport={"width": 1400, "height": 1000})
        self.page = self.context.new_page()
        self.requests, self.console, self.errors = [], [], []
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("console", lambda m: self.console.append((m.type, m.text)))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(f"{base}{path}")
        self.page.wait_for_function(READY_JS, timeout=60000)
        self.page.wait_for_timeout(500)

    def close(self):
        self.context.close()

    def source(self, name):
        return self.page.evaluate(SOURCE_JS, name)

    def slider(self, key):
        return self.page.evaluate(VALUE_JS, f"rv-w-{key}")

    def model(self, cls):
        """``visible`` and ``text`` of the Bokeh model carrying a CSS class (a pane's model)."""
        return self.page.evaluate(MODEL_JS, cls)

    def table_cell(self, key, cls="rv-kmh"):
        return self.page.locator(f'.rv-table tr[data-key="{key}"] .{cls}').inner_text()

    def outcome(self):
        return self.page.locator(".rv-table ~ .rv-outcome [data-outcome]").inner_text()

    def drag(self, key, dx):
        """Drag a slider by ``dx`` pixels with the mouse (:func:`browser_pages.drag_slider`)."""
        return drag_slider(self.page, f"rv-w-{key}", dx)

    def open_tab(self, name):
        self.page.locator(".rv-tab", has_text=name).first.click()

    def wait(self, cond, message, timeout=15.0):
        wait_for(cond, message, timeout)

    def external_requests(self):
        local = (self.base + "/", "blob:", "data:")
        return [u for u in self.requests if not u.startswith(local)]

    def console_errors(self):
        return [t for kind, t in self.console if kind == "error"] + self.errors


@pytest.fixture(scope="module")
def session(browser, server):
    s = Session(browser, server[0])
    yield s
    s.close()


def test_page_loads_offline_without_errors(session, artifacts_dir):
    assert session.requests, "no request was recorded"
    assert session.external_requests() == []
    assert session.console_errors() == []
    assert session.slider("lateral_speed") == pytest.approx(15.0)
    assert session.table_cell("CVS") == "16.68"  # eq (28), 16.685 km/h, 2 decimals
    assert session.table_cell("CVS1", "rv-paper") == "70.0311"
    # the equations render with Panel's own KaTeX, no CDN
    session.open_tab("Equations")
    session.wait(lambda: session.page.locator(".katex").count() > 10, "KaTeX did not render the equations")
    session.open_tab("Paper check")
    session.wait(lambda: session.page.locator(".rv-finding").count() >= 5, "no paper-check findings")
    session.open_tab("§2.1 k_G: V_y0 family")
    session.page.wait_for_timeout(300)
    assert session.external_requests() == [] and session.console_errors() == []


def test_vy0_slider_moves_the_curve_and_the_outcome(session):
    before = session.source("obstacle_vy0:current")
    family = session.source("obstacle_vy0:vy0_family")  # the paper's four V_y0 curves, one MultiLine
    assert len(family) == 4 and all(len(row) == len(before) for row in family)
    _, v = session.drag("lateral_speed", 60)
    assert v > 17.0  # above CVS = 16.7 km/h
    session.wait(lambda: session.source("obstacle_vy0:current") != before, "k_G curve did not change")
    assert session.source("obstacle_vy0:vy0_family") == family  # the paper's family stays
    session.wait(lambda: "on its side" in session.outcome(), f"outcome did not change: {session.outcome()}")
    assert session.table_cell("CVS") == "16.68"  # V_y0 moves no critical speed (CVS = 16.685 km/h, 2 decimals)


@pytest.mark.parametrize("key", ["mass", "track", "cg_height"])
def test_coach_sliders_move_curves_and_table(session, key):
    before = session.source("obstacle_vy0:current")
    cvs = session.table_cell("CVS")
    session.drag(key, 40)
    session.wait(lambda: session.source("obstacle_vy0:current") != before, f"{key}: the k_G curve did not change")
    session.wait(lambda: session.table_cell("CVS") != cvs, f"{key}: CVS in the table did not change")


def test_hp_slider_moves_k_gy_not_the_table(session):
    session.open_tab("§2.2 H_p family")
    session.wait(lambda: session.source("two_vehicle_hp:current") is not None, "H_p figure not shown")
    ky, kz = session.source("two_vehicle_hp:current"), session.source("two_vehicle_hp:current_z")
    cvs = session.table_cell("CVS")
    session.drag("impact_height", 50)
    session.wait(lambda: session.source("two_vehicle_hp:current") != ky, "k_Gy did not follow H_p")
    assert session.source("two_vehicle_hp:current_z") == kz  # k_Gz does not depend on H_p
    assert session.table_cell("CVS") == cvs
    session.open_tab("§2.1 k_G: V_y0 family")


def test_k1_slider_changes_the_table_with_the_default_settings(session):
    """Inertia source 'measured' (the default): k1 drives the 'CVS at k1' row, not the curves."""
    session.page.locator(".rv-w-reset button").first.click()  # the tests before moved T and H_g
    session.wait(lambda: session.table_cell("CVS_k1") == "16.01", "reset did not restore the paper coach")
    # eq (31), the paper's CVS2, at k1 = 0.404
    assert "73.8491" in session.table_cell("CVS_k1", "rv-paper")
    curve, cvs = session.source("obstacle_vy0:current"), session.table_cell("CVS")
    session.drag("k1", 40)
    session.wait(lambda: session.table_cell("CVS_k1") != "16.01", "k1: the 'CVS at k1' row did not change")
    assert session.table_cell("CVS_k1", "rv-paper") == "—"  # Table 2's CVS2 belongs to k1 = 0.404
    assert session.table_cell("CVS") == cvs and session.source("obstacle_vy0:current") == curve
    session.page.locator(".rv-w-reset button").first.click()
    session.wait(lambda: session.table_cell("CVS_k1") == "16.01", "reset did not restore k1 = 0.404")


def test_k1_slider_after_switching_the_inertia_source(session):
    before = session.source("obstacle_vy0:current")
    session.page.locator(".rv-w-inertia_source button", has_text="I_xx from k").first.click()
    session.wait(lambda: session.source("obstacle_vy0:current") != before, "inertia source had no effect")
    before, cvs = session.source("obstacle_vy0:current"), session.table_cell("CVS")
    session.drag("k1", 40)
    session.wait(lambda: session.source("obstacle_vy0:current") != before, "k1: the k_G curve did not change")
    session.wait(lambda: session.table_cell("CVS") != cvs, "k1: CVS did not change")
    assert "Mass cancels" in session.page.locator(".rv-note-mass .rv-ctl-note").inner_text()


def test_motion_view_scrubs_in_the_browser(session):
    page = session.page
    page.evaluate(SET_JS, ["rv-w-lateral_speed", 50.0])
    session.open_tab("§3.2 Motion and V2")
    frames = """() => { const d = Bokeh.documents[0]; const f = d.get_model_by_name('motion:frames');
                        const b = d.get_model_by_name('motion:body');
                        return f == null ? null : [f.data.t.length, Array.from(b.data.y), Array.from(b.data.z)]; }"""
    session.wait(lambda: (page.evaluate(frames) or [0])[0] > 10, "no motion frames")
    session.wait(lambda: "on its other side, over the roof" in session.model("rv-motion-info")["text"],
                 "outcome at 50 km/h not shown")
    n, y0, z0 = page.evaluate(frames)
    # scrub: the player's value drives the drawn frame in the browser (CustomJS, no round trip)
    page.evaluate(f"""() => {{ const m = [...Bokeh.documents[0].all_models].find(
        m => m.css_classes && m.css_classes.includes('rv-w-player') && 'value' in m); m.value = {n // 2}; }}""")
    session.wait(lambda: page.evaluate(frames)[1:] != [y0, z0], "the body did not move")
    label = page.evaluate("""() => [...Bokeh.documents[0].all_models].find(
        m => m.type == 'Label' && m.text.startsWith('t = ')).text""")
    assert "roll" in label and "s ·" in label
    session.open_tab("§2.1 k_G: V_y0 family")
    session.page.locator(".rv-w-reset button").first.click()
    session.page.wait_for_timeout(500)


def test_legend_hides_and_shows_a_curve(session):
    """The legend beside the plot is one CheckboxGroup (no legend figure of proxy
    renderers): unticking an entry hides its curve in the page, ticking it shows it again."""
    page = session.page
    visible = """() => [...Bokeh.documents[0].all_models].filter(  // the paper's four V_y0 curves: one MultiLine
        m => m.type == 'GlyphRenderer' && m.glyph.type == 'MultiLine' && m.name.startsWith('V_y0 = 10, 20, 30, 40 km/h')
      ).map(m => m.visible)"""
    assert page.evaluate(visible) == [True]
    entry = page.locator(".rv-legend label", has_text="V_y0 = 10, 20, 30, 40 km/h").first  # one entry for the four
    entry.scroll_into_view_if_needed()
    entry.click()
    session.wait(lambda: not any(page.evaluate(visible)), "the curves were not hidden")
    entry.click()
    session.wait(lambda: all(page.evaluate(visible)), "the curves were not shown again")


def test_zoom_survives_an_update(session):
    page = session.page
    plot = page.locator(".rv-main canvas").first
    plot.scroll_into_view_if_needed()
    page.locator(".bk-tool-icon-wheel-zoom").first.click()
    box = plot.bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.35, box["y"] + box["height"] * 0.5)
    page.mouse.wheel(0, -400)
    page.wait_for_timeout(500)
    ranges = """() => { const f = Bokeh.documents[0].get_model_by_name('obstacle_vy0');
                        return [f.x_range.start, f.x_range.end, f.y_range.start, f.y_range.end]; }"""
    zoomed = page.evaluate(ranges)
    before = session.source("obstacle_vy0:current")
    session.drag("lateral_speed", -30)
    session.wait(lambda: session.source("obstacle_vy0:current") != before, "no update")
    page.wait_for_timeout(300)
    assert page.evaluate(ranges) == pytest.approx(zoomed)


def test_invalid_combination_shows_a_message(session):
    alert = session.page.locator(".rv-check")
    session.drag("body_height", -400)  # to H = 0.5 m < H_g
    session.wait(lambda: alert.is_visible() and "body_height must be" in session.model("rv-check")["text"],
                 "no invalid-combination message")
    assert "Invalid combination" in session.model("rv-check")["text"]
    # no vehicle has these parameters: the curves draw nothing, also after another move
    session.drag("lateral_speed", 30)
    session.wait(lambda: all(v is None or v != v for v in (session.source("obstacle_vy0:current") or [])),
                 "the curve of an impossible vehicle is drawn")
    session.page.locator(".rv-w-reset button").first.click()
    session.wait(lambda: not alert.is_visible(), "the message did not go away after the reset")
    before = session.source("obstacle_vy0:current")
    session.drag("lateral_speed", 30)  # the app keeps working
    session.wait(lambda: session.source("obstacle_vy0:current") != before, "the app stopped updating")
    assert session.console_errors() == []


def test_log_axis_toggle_and_quick_tab_changes_stay_offline(session):
    page = session.page
    scale = "() => Bokeh.documents[0].get_model_by_name('obstacle_vy0').x_scale.type"
    assert page.evaluate(scale) == "LogScale"
    page.locator(".rv-w-log_x input").first.click()
    session.wait(lambda: page.evaluate(scale) == "LinearScale", "the Δt axis did not turn linear")
    session.drag("lateral_speed", 20)
    session.open_tab("§2.2 k_Gz: V_y0 family")  # within the 250 ms the notes wait for
    session.wait(lambda: session.source("two_vehicle_z:current") is not None, "k_Gz tab not shown")
    assert page.evaluate("() => Bokeh.documents[0].get_model_by_name('two_vehicle_z').x_scale.type") == "LinearScale"
    session.open_tab("§2.1 k_G: V_y0 family")
    page.locator(".rv-w-log_x input").first.click()
    session.wait(lambda: page.evaluate(scale) == "LogScale", "the Δt axis did not turn back to log")
    page.wait_for_timeout(500)
    assert session.external_requests() == [] and session.console_errors() == []


def test_download_report(session, artifacts_dir):
    button = session.page.locator(".rv-w-report")
    with session.page.expect_download(timeout=60000) as info:
        button.locator("button, a").first.click()
    path = artifacts_dir / "dashboard-report.html"
    info.value.save_as(path)
    text = path.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html") and "70.0311" in text
    # the page is still offline and alive after the export ran in the server process
    before = session.source("obstacle_vy0:current")
    session.drag("lateral_speed", 25)
    session.wait(lambda: session.source("obstacle_vy0:current") != before, "no update after the download")
    session.open_tab("Paper check")
    session.open_tab("§2.1 k_G: V_y0 family")
    session.page.wait_for_timeout(500)
    assert session.external_requests() == [] and session.console_errors() == []


def test_two_sessions_do_not_affect_each_other(browser, server, session):
    other = Session(browser, server[0])
    try:
        mine = session.source("obstacle_vy0:current")
        theirs, speed = other.source("obstacle_vy0:current"), other.slider("lateral_speed")
        session.drag("lateral_speed", 80)
        session.wait(lambda: session.source("obstacle_vy0:current") != mine, "no update in the first session")
        other.page.wait_for_timeout(800)
        assert other.source("obstacle_vy0:current") == theirs
        assert other.slider("lateral_speed") == speed
        mass = session.slider("mass")
        other.drag("mass", 60)
        session.page.wait_for_timeout(500)
        assert session.slider("mass") == mass
        assert other.external_requests() == [] and other.console_errors() == []
    finally:
        other.close()


def test_screenshot(session, artifacts_dir):
    session.page.locator(".rv-w-reset button").first.click()
    session.page.locator(".bk-tool-icon-reset").first.click()  # undo the zoom of the zoom test
    session.page.wait_for_timeout(800)
    path = artifacts_dir / "dashboard-browser-test.png"
    session.page.screenshot(path=str(path), full_page=True)
    assert path.stat().st_size > 10_000


def test_no_traceback_in_the_server_log(session, server):
    assert session.external_requests() == [] and session.console_errors() == []
    log = server[1].read_text()
    assert "Traceback" not in log and "ERROR" not in log, log[-3000:]
