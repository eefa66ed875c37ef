"""The standalone HTML report: self-contained, offline in a real browser, right numbers, escaped text.

The browser tests load the file written by ``rollover report`` from ``file://`` in Debian's Chromium
with every non-file request aborted (and counted: there must be none), and check that the page logs
no error, draws every plot on a canvas, shows the critical-speed table with the numbers of eqs (28)
and (29) worked out by hand below, and that the V_y0 selector (CustomJS, no Python) works.
"""
from __future__ import annotations

import html
import math
import re

import pytest

from dashboards.report import report_html, write_report
from oracles import cvs_k1, cvs_measured, obstacle_root, ssf
from rollover import Coach, Scenario

EVIL_TITLE = '</title><script>window.__pwned = 1; alert("t")</script><b>T</b>'
EVIL_PRESET = '<img src=x onerror="window.__pwned=2; alert(1)">"\'&{{ 7*7 }}'
EVIL_SOURCE = '<script>window.__pwned = 3</script>'


def cvs_k1_kmh(k1):
    return 3.6 * cvs_k1(k1)


def cvs_measured_kmh():
    return 3.6 * cvs_measured()


def obstacle_k(dt, v):
    """The larger root of eq (14) for Table 1 where the model accepts it (above SSF), else NaN."""
    root = obstacle_root(dt, v)
    return root if root > ssf() else math.nan


# ---- without a browser --------------------------------------------------------------------------
def test_hand_values():
    assert f"{cvs_k1_kmh(1 / 3):.2f}" == "15.60" and f"{cvs_k1_kmh(0.404):.2f}" == "16.01"
    assert f"{cvs_measured_kmh():.2f}" == "16.68"


def test_report_is_self_contained(report_file):
    text = report_file.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>")
    assert report_file.stat().st_size <= 5e6, "target: the default report is at most 5 MB"
    # nothing that makes the browser fetch: no external script/style/img/font references
    assert not re.search(r"<script[^>]+\bsrc\s*=", text, re.I)
    markup = re.sub(r"<script\b[^>]*>.*?</script>", "", text, flags=re.S | re.I)  # BokehJS holds such strings
    assert not re.search(r"<link\b", markup, re.I)
    assert not re.search(r"<(img|iframe|embed|object|source|audio|video)\b", markup, re.I)
    assert "@import" not in markup
    assert not re.search(r"url\(\s*['\"]?(https?:)?//", markup)


def test_report_sections_and_numbers(report_file):
    text = report_file.read_text(encoding="utf-8")
    for anchor in ("inputs", "speeds", "figures", "paper-check", "run-record"):
        assert f'id="{anchor}"' in text
    for number in (f"{cvs_k1_kmh(1 / 3):.2f}", f"{cvs_k1_kmh(0.404):.2f}", f"{cvs_measured_kmh():.2f}",
                   "70.0311", "73.8491"):
        assert number in text
    assert "Wu, Wang &amp; Chen (2024), Table 1" in text  # the preset's source
    assert "Mass m [kg]" in text and "CG height H_g [m]" in text  # inputs with units
    assert '"version": "0.1.0"' in text  # run record


def test_default_report_size(default_report):
    """Target: at most 5 MB (export time is measured by benchmarks/bench_report.py, not asserted)."""
    size = len(default_report.encode("utf-8"))
    assert size <= 5e6


def test_user_text_is_escaped(tmp_path):
    coach = Coach.paper(name=EVIL_PRESET, source=EVIL_SOURCE)
    path = write_report(Scenario(coach=coach), tmp_path / "evil.html", title=EVIL_TITLE, preset=EVIL_PRESET)
    text = path.read_text(encoding="utf-8")
    for raw in (EVIL_TITLE, EVIL_PRESET, EVIL_SOURCE, "<script>window.__pwned", "<img src=x"):
        assert raw not in text
    assert html.escape(EVIL_TITLE) in text
    assert html.escape(EVIL_PRESET) in text
    assert html.escape(EVIL_SOURCE) in text


def test_variant_and_options_reach_the_report():
    text = report_html(Scenario(variant="energy-consistent", lateral_speed=20 / 3.6))
    assert "energy-consistent" in text and "dimensionally inconsistent; its lateral" not in text
    assert "on its side" in text or "at least 90°" in text  # 20 km/h is above CVS


# ---- in Chromium, offline ------------------------------------------------------------------------
_CANVAS_JS = """() => {
  const count = (root) => {
    let n = 0;
    for (const el of root.querySelectorAll('*')) {
      if (el.tagName === 'CANVAS' && el.width > 0 && el.height > 0) n++;
      if (el.shadowRoot) n += count(el.shadowRoot);
    }
    return n;
  };
  return Array.from(document.querySelectorAll('figure[data-figure]')).map(f => [f.dataset.figure, count(f)]);
}"""


# The report's figures are in several Bokeh documents (built as they come into view): find models in any.
MODEL_JS = ("const all = () => Bokeh.documents.flatMap(d => [...d._all_models.values()]); "
            "const model = (n) => Bokeh.documents.map(d => d.get_model_by_name(n)).find(m => m != null);")


def _open(browser, path):
    """Open ``path`` with all network blocked; return (page, aborted requests, console errors)."""
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    aborted, errors = [], []

    def route(r):
        if r.request.url.startswith("file://"):
            r.continue_()
        else:
            aborted.append(r.request.url)
            r.abort()

    page.route("**/*", route)
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("dialog", lambda d: (errors.append(f"dialog: {d.message}"), d.dismiss()))
    page.goto(path.as_uri())
    # the first screen is HTML and an SVG drawing; the figures below are built as they come near the viewport
    page.wait_for_function("() => window.Bokeh != null && document.querySelector('#first-screen svg[role=img]')",
                           timeout=30000)
    scroll_through(page)
    return page, aborted, errors


def scroll_through(page):
    """Scroll down the report as a reader does (its figures are built as they come near the viewport) and
    back; wait until every figure group is rendered."""
    page.evaluate("""async () => { for (let y = 0; y < document.body.scrollHeight; y += 500) {
        window.scrollTo(0, y); await new Promise(r => setTimeout(r, 30)); } window.scrollTo(0, 0); }""")
    page.wait_for_function("() => Bokeh.documents.length == document.querySelectorAll('script.rv-bokeh-doc').length"
                           " && [...Bokeh.index].every(v => v.has_finished())", timeout=60000)
    page.wait_for_timeout(300)


@pytest.mark.browser
def test_report_in_browser_offline(browser, report_file, artifacts_dir):
    page, aborted, errors = _open(browser, report_file)
    try:
        figures = page.evaluate(_CANVAS_JS)
        assert len(figures) == 8, figures  # five k–Δt families, V2 against H, the motion, the tilt table
        for name, n in figures:
            assert n > 0, f"figure {name} has no canvas"
        expected = {"obstacle_vy0", "obstacle_hg", "two_vehicle_y", "two_vehicle_z", "two_vehicle_hp", "v2_vs_h",
                    "motion", "tilt"}
        assert expected == {name for name, _ in figures}
        cells = page.evaluate("""() => Object.fromEntries(Array.from(
            document.querySelectorAll('#critical-speeds tbody tr')).map(
            tr => [tr.dataset.key, Array.from(tr.cells).map(td => td.textContent.trim())]))""")
        assert cells["CVS1"][2] == f"{cvs_k1_kmh(1 / 3):.2f}" == "15.60"
        assert cells["CVS_k1"][2] == f"{cvs_k1_kmh(0.404):.2f}" == "16.01"
        assert cells["CVS"][2] == f"{cvs_measured_kmh():.2f}"
        assert cells["CVS1"][3] == f"{cvs_k1_kmh(1 / 3) / 3.6:.3f}"
        assert cells["CVS1"][4] == "70.0311" and cells["CVS_k1"][4] == "73.8491"
        v2 = {r["key"]: r for r in Scenario().critical_speed_table()}["V2"]  # §3.2, through the table
        assert cells["V2"][2] == f"{v2['speed_km_h']:.2f}" and cells["V2"][4] == "100.368"
        page.screenshot(path=str(artifacts_dir / "report.png"), full_page=True)
        assert errors == []
        assert aborted == [], f"the report requested {len(aborted)} non-file URLs: {aborted[:5]}"
    finally:
        page.close()


@pytest.mark.browser
def test_report_vy0_selector_in_browser(browser, report_file):
    page, aborted, errors = _open(browser, report_file)
    try:
        set_vy0 = f"""(v) => {{ {MODEL_JS} model('vy0_slider').value = v; }}"""
        outcome_has = f"""(s) => {{ {MODEL_JS} return model('vy0_outcome').text.includes(s); }}"""
        page.evaluate(set_vy0, 8)
        page.wait_for_function(outcome_has, arg="At V_y0 = 8 km/h", timeout=10000)  # CustomJS runs async
        result = page.evaluate(f"""() => {{ {MODEL_JS}
            const shown = model('obstacle_vy0:selected');
            return {{outcome: model('vy0_outcome').text,
                    dt: Array.from(shown.data.dt), k: Array.from(shown.data.k, x => (x === null || isNaN(x)) ? null : x)}};
        }}""")
        assert "At V_y0 = 8 km/h" in result["outcome"] and "stays upright" in result["outcome"]
        for dt, k in list(zip(result["dt"], result["k"]))[::20]:
            expected = obstacle_k(dt, 8 / 3.6)
            if math.isnan(expected):
                assert k is None
            else:
                assert k == pytest.approx(expected, rel=1e-5)  # float32 in the page
        page.evaluate(set_vy0, 40)
        page.wait_for_function(outcome_has, arg="At V_y0 = 40 km/h", timeout=10000)
        text = page.evaluate(f"() => {{ {MODEL_JS} return model('vy0_outcome').text; }}")
        expected = Scenario(lateral_speed=40 / 3.6).outcome().outcome  # on its side: CVS < 40 km/h < V2
        assert "At V_y0 = 40 km/h" in text and expected in text
        assert errors == [] and aborted == []
    finally:
        page.close()


@pytest.mark.browser
def test_malicious_text_does_not_run_in_browser(browser, tmp_path):
    coach = Coach.paper(name=EVIL_PRESET, source=EVIL_SOURCE)
    path = write_report(Scenario(coach=coach), tmp_path / "evil.html", title=EVIL_TITLE, preset=EVIL_PRESET)
    page, aborted, errors = _open(browser, path)
    try:
        assert page.evaluate("() => window.__pwned === undefined")
        assert page.title() == EVIL_TITLE
        assert page.inner_text("#preset-name") == EVIL_PRESET
        assert errors == [] and aborted == []
    finally:
        page.close()


@pytest.mark.browser
def test_report_motion_frames_play_offline(browser, report_file):
    """The §3.2 motion view scrubs through its precomputed frames with no Python."""
    assert 'data-figure="motion"' in report_file.read_text(encoding="utf-8")
    page, aborted, errors = _open(browser, report_file)
    try:
        find = f"""() => {{ {MODEL_JS}
            const sliders = all().filter(m => m.type === 'Slider' && m.title === 'frame');
            const body = model('motion:body');
            return {{n: sliders.length, end: sliders.length ? sliders[0].end : 0, y: Array.from(body.data.y)}}; }}"""
        before = page.evaluate(find)
        assert before["n"] == 1 and before["end"] > 1, "the motion figure has no frame slider"
        page.evaluate(f"""(end) => {{ {MODEL_JS}
            const s = all().find(m => m.type === 'Slider' && m.title === 'frame');
            s.value = end; }}""", before["end"])
        page.wait_for_function(f"""(y0) => {{ {MODEL_JS} const y = Array.from(model('motion:body').data.y);
            return JSON.stringify(y) !== JSON.stringify(y0); }}""", arg=before["y"], timeout=10000)
        assert errors == [] and aborted == []
    finally:
        page.close()


def test_report_stays_self_contained_after_the_dashboard_loaded_panel_extensions():
    """Panel's extensions (KaTeX, ES-module shims) join every Bokeh bundle once loaded in the process;
    the report must still reference no file."""
    import re

    from dashboards.dashboard import create_dashboard

    create_dashboard()
    text = report_html(Scenario())
    assert not re.search(r"<script[^>]+\bsrc\s*=", text, re.IGNORECASE)
    assert not re.search(r"<link[^>]+\bhref\s*=", text, re.IGNORECASE)
