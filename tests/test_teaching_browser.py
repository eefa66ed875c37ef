"""Words and controls a student can use, in Debian's Chromium: the About & glossary disclosure early in
the focus order, no Python identifier on the page, a typed value beside every slider, arrow keys of
about 1 % of a slider's range and values announced unrounded."""
from __future__ import annotations

import re

import pytest

from browser_pages import SET_JS, VALUE_JS, open_page
from dashboards.testing import wait_for
from rollover.parameters import by_name

pytestmark = pytest.mark.browser

MESSAGE_JS = """() => {
  const m = [...Bokeh.documents[0].all_models].find(m => m.css_classes && m.css_classes.includes('rv-input-message'));
  return m == null ? '' : (m.visible ? String(m.object == null ? m.text : m.object) : '');
}"""
# every text node and the names a screen reader reads, through the shadow roots
TEXT_JS = """() => { const out = [];
  const walk = (n) => {
    if (n.nodeType === 3) { out.push(n.textContent); return; }
    if (n.nodeType === 1) {
      if (n.tagName === 'STYLE' || n.tagName === 'SCRIPT') { return; }
      for (const a of ['aria-label', 'title', 'alt', 'aria-valuetext']) { const v = n.getAttribute(a); if (v) out.push(v); }
    } else if (n.nodeType !== 11) { return; }
    if (n.shadowRoot) { walk(n.shadowRoot); }
    for (const c of n.childNodes) { walk(c); }
  };
  walk(document.body); return out.join(' | '); }"""
FOCUSED_JS = """() => { let a = document.activeElement;
  while (a && a.shadowRoot && a.shadowRoot.activeElement) { a = a.shadowRoot.activeElement; }
  return a == null ? null : [a.tagName, a.getAttribute('role'), a.textContent.slice(0, 60)]; }"""
SNAKE_CASE = re.compile(r"\b[a-z]{2,}(?:_[a-z0-9]+)+\b")


@pytest.fixture(scope="module")
def page(browser, server):
    context, page, errors = open_page(browser, server[0], settle_ms=800)
    yield page
    assert errors == []
    context.close()


def test_no_python_identifier_reaches_the_page(page):
    text = re.sub(r"[\w./-]+\.(?:md|py|json|csv|html)\b", " ", page.evaluate(TEXT_JS))  # file names may stay
    assert sorted(set(SNAKE_CASE.findall(text))) == []


def test_the_first_screen_spells_out_its_speeds(page):
    verdict = page.locator("[data-verdict]").first.inner_text()
    assert verdict.index("critical sliding velocity (CVS)") < verdict.index("CVS ")  # spelled out, then the bar's mark
    assert "V_y0 is the lateral speed" in verdict and "onto its roof from 41.2 km/h (V2)" in verdict
    assert "Move a slider" in verdict  # the how-to-use line


def test_the_glossary_is_reached_before_the_tabs_and_opens_from_the_keyboard(page):
    page.mouse.click(450, 22)  # on the page's title
    stops = []
    for _ in range(4):
        page.keyboard.press("Tab")
        stops.append(page.evaluate(FOCUSED_JS))
        if stops[-1][1] == "tab":
            break
    names = [s[2] for s in stops]
    glossary = next(i for i, n in enumerate(names) if n.startswith("About & glossary"))
    assert stops[-1][1] == "tab" and glossary < len(stops) - 1, stops
    page.keyboard.press("Shift+Tab")
    assert page.evaluate(FOCUSED_JS)[2].startswith("About & glossary")
    page.keyboard.press("Enter")
    glossary_pane = page.locator("[data-glossary]").first
    wait_for(lambda: glossary_pane.get_attribute("open") is not None, "Enter did not open the glossary")
    text = glossary_pane.inner_text()
    for words in ("Critical sliding velocity", "Static stability factor", "MuJoCo", "no real root", "N < 0"):
        assert words in text
    page.keyboard.press("Enter")  # closed again: the first screen as it was
    wait_for(lambda: glossary_pane.get_attribute("open") is None, "Enter did not close the glossary")


def test_arrow_keys_step_about_one_percent_and_the_value_is_announced_unrounded(page):
    handle = page.locator(".rv-w-track input[type=range]").first
    assert handle.get_attribute("aria-valuetext") == "1.9951 m"
    handle.focus()
    page.keyboard.press("ArrowRight")
    step = by_name()["track"].keyboard_step
    wait_for(lambda: page.evaluate(VALUE_JS, "rv-w-track") == pytest.approx(1.9951 + step), "ArrowRight")
    wait_for(lambda: handle.get_attribute("aria-valuetext") == f"{1.9951 + step:g} m", "the new value is not announced")
    page.keyboard.press("PageDown")
    wait_for(lambda: page.evaluate(VALUE_JS, "rv-w-track") == pytest.approx(1.9951 - 9 * step), "PageDown")
    page.evaluate(SET_JS, ["rv-w-track", 1.9951])


def test_a_typed_value_moves_the_model_and_a_bad_one_is_refused_in_its_unit(page):
    box = page.locator(".rv-w-lateral_speed-box input").first
    assert box.get_attribute("aria-label") == "Lateral speed V_y0 [km/h], typed value"
    box.fill("33.3")
    box.press("Enter")
    wait_for(lambda: "At 33.3 km/h the coach ends on its side" in page.locator("[data-verdict-lead]").first.inner_text(),
             "the typed V_y0 did not reach the verdict")
    assert page.evaluate(VALUE_JS, "rv-w-lateral_speed") == pytest.approx(33.3)
    mass = page.locator(".rv-w-mass-box input").first
    mass.fill("99999")
    mass.press("Enter")
    wait_for(lambda: "[500, 60000] kg (got 99999 kg)" in page.evaluate(MESSAGE_JS), "no message in kg")
    wait_for(lambda: page.evaluate(VALUE_JS, "rv-w-mass-box") == 10138, "the box did not snap back")
    page.evaluate(SET_JS, ["rv-w-lateral_speed", 15.0])


def test_a_box_being_typed_in_keeps_its_text_while_another_control_is_answered(page):
    """A person types into the V_y0 box; before they press Enter the server answers a change of another control
    (the sidebar's controls are one page element, which shows the held values again): the typed text stays,
    and Enter sends it."""
    box = page.locator(".rv-w-lateral_speed-box input").first
    box.fill("22.2")  # typed, not yet sent
    page.evaluate(SET_JS, ["rv-w-track", 2.0])
    wait_for(lambda: page.evaluate(VALUE_JS, "rv-w-track") == pytest.approx(2.0), "the track did not move")
    page.wait_for_timeout(300)
    assert box.input_value() == "22.2"
    box.press("Enter")
    wait_for(lambda: page.evaluate(VALUE_JS, "rv-w-lateral_speed") == pytest.approx(22.2), "the typed V_y0 was lost")
    page.evaluate(SET_JS, ["rv-w-track", 1.9951])
    page.evaluate(SET_JS, ["rv-w-lateral_speed", 15.0])
    wait_for(lambda: page.evaluate(VALUE_JS, "rv-w-lateral_speed") == pytest.approx(15.0), "V_y0 back to 15 km/h")


def test_the_file_input_stays_inside_its_card(page):
    card = page.locator(".rv-sidebar .rv-card").first.bounding_box()  # the Vehicle card (dashboards.control_card)
    field = page.locator(".rv-w-vehicle_upload input[type=file]").first.bounding_box()
    assert field["x"] >= card["x"] and field["x"] + field["width"] <= card["x"] + card["width"], (field, card)


def test_the_equations_use_a_math_font_with_stretchy_brackets(page):
    """Panel's KaTeX shows MathML with no KaTeX fonts offline: the equations ask for a system math font."""
    page.locator(".rv-tab", has_text="Equations").first.click()
    wait_for(lambda: page.locator(".rv-eq math").count() > 5, "the equations did not render")
    family = page.locator(".rv-eq math").first.evaluate("(m) => getComputedStyle(m).fontFamily")
    assert family.startswith("math")
    page.locator(".rv-tab").first.click()


def test_the_trip_energy_bars_follow_the_sliders(page):
    bar = page.locator('[data-energy="after"] .rv-energy-bar').first
    share = lambda: bar.evaluate("(b) => b.getBoundingClientRect().width / b.parentElement.getBoundingClientRect().width")  # noqa: E731
    wait_for(lambda: 0.5 < share() < 0.99, "at 15 km/h the roll energy is short of the lift")
    page.evaluate(SET_JS, ["rv-w-lateral_speed", 25.0])
    wait_for(lambda: share() > 0.99, "at 25 km/h (above CVS) the roll energy bar is not the full one")
    page.evaluate(SET_JS, ["rv-w-cg_height", 1.5])  # a taller CG: less lift needed, the lift bar shrinks
    lift = page.locator('[data-energy="lift"] .rv-energy-bar').first
    wait_for(lambda: lift.evaluate("(b) => b.getBoundingClientRect().width / b.parentElement.getBoundingClientRect().width")
             < 0.5, "the lift bar did not follow H_g")
    page.evaluate(SET_JS, ["rv-w-cg_height", 1.083])
    page.evaluate(SET_JS, ["rv-w-lateral_speed", 15.0])
