"""The first screen as a person uses it, in Debian's Chromium: what 1280×800 shows without scrolling,
what each control changes there, the V_y0 sweep, tabs from the keyboard alone, and a phone's width."""
from __future__ import annotations

import pytest

from dashboards.dashboard import TAB_NAMES
from browser_pages import ACTIVE_TAB_JS, SET_JS, VALUE_JS, open_page
from dashboards.testing import wait_for

pytestmark = pytest.mark.browser

# what the first screen shows: the drawing's labels and outline (its SVG markup), and the verdict's words
SHOWN_JS = """() => {
  const d = Bokeh.documents[0], has = (m, c) => m.css_classes && m.css_classes.includes(c);
  const drawing = [...d.all_models].find(m => has(m, 'rv-cross-section'));
  const verdict = [...d.all_models].find(m => has(m, 'rv-verdict-pane'));
  return JSON.stringify([drawing.text, verdict.text]);
}"""
DRAWING = ".rv-cross-section svg[role=img]"
# the focused element, through the shadow roots
FOCUSED_JS = """() => { let a = document.activeElement;
  while (a && a.shadowRoot && a.shadowRoot.activeElement) { a = a.shadowRoot.activeElement; }
  return a == null ? null : [a.getAttribute('role'), a.textContent, a.getAttribute('aria-selected')]; }"""


@pytest.fixture(scope="module")
def page(browser, server):
    context, page, errors = open_page(browser, server[0])
    yield page
    assert errors == []
    context.close()


def _in_viewport(box, width=1280, height=800):
    return box is not None and box["x"] >= 0 and box["y"] >= 0 and box["x"] + box["width"] <= width \
        and box["y"] + box["height"] <= height


def test_first_screen_shows_the_coach_and_the_verdict(page, artifacts_dir):
    assert page.evaluate("() => window.scrollY") == 0
    verdict = page.locator("[data-verdict]").first
    drawing = page.locator(DRAWING).first
    wait_for(lambda: _in_viewport(drawing.bounding_box()), "the cross-section is not on the first screen")
    assert drawing.bounding_box()["width"] > 250 and drawing.bounding_box()["height"] > 180
    assert "track T = 1.995 m" in drawing.get_attribute("aria-label")
    assert "V_y0 = 15 km/h" in drawing.text_content()
    assert _in_viewport(verdict.bounding_box()), verdict.bounding_box()
    text = verdict.inner_text()
    assert "At 15 km/h the coach stays upright." in text
    assert "critical sliding velocity (CVS)" in text and "16.7 km/h" in text
    assert _in_viewport(page.locator("[data-speedbar]").first.bounding_box())
    assert _in_viewport(page.locator(".rv-w-sweep button").first.bounding_box())
    page.screenshot(path=str(artifacts_dir / "first-screen-1280x800.png"))


@pytest.mark.parametrize("key, value", [("track", 2.3), ("cg_height", 1.3), ("impact_height", 1.2),
                                        ("lateral_speed", 30.0), ("mass", 14000.0), ("k1", 0.6)])
def test_each_control_changes_the_first_screen_or_says_why_not(page, key, value):
    before = page.evaluate(SHOWN_JS)
    page.evaluate(SET_JS, [f"rv-w-{key}", value])
    if key == "k1":  # with the measured I_xx (the default) k1 only sets the table's "CVS at k1" row
        wait_for(lambda: "switch the inertia source" in page.locator(".rv-note-k1 .rv-ctl-note").inner_text(),
                 "the k1 note does not say why the first screen stays")
        page.locator(".rv-w-inertia_source button", has_text="I_xx from k").first.click()
        wait_for(lambda: "Mass cancels" in page.locator(".rv-note-mass .rv-ctl-note").inner_text(), "no mass note")
        before = page.evaluate(SHOWN_JS)
        page.evaluate(SET_JS, ["rv-w-k1", 0.8])
    wait_for(lambda: page.evaluate(SHOWN_JS) != before, f"{key}: the first screen did not change")
    if key == "k1":
        page.locator(".rv-w-inertia_source button", has_text="measured").first.click()
        page.wait_for_timeout(300)


def test_sweep_plays_vy0_and_the_verdict_follows(page):
    page.locator(".rv-w-reset button").first.click()
    wait_for(lambda: page.evaluate(VALUE_JS, "rv-w-lateral_speed") == pytest.approx(15.0), "reset")
    verdict = page.locator("[data-verdict-lead]").first
    wait_for(lambda: "At 15 km/h" in verdict.inner_text(), "no verdict at 15 km/h")
    button = page.get_by_role("button", name="Play V_y0 sweep")
    button.click()
    wait_for(lambda: page.evaluate(VALUE_JS, "rv-w-lateral_speed") > 17.0, "the sweep did not move V_y0", timeout=20)
    wait_for(lambda: "ends on its side" in verdict.inner_text(), f"the verdict did not follow: {verdict.inner_text()}",
             timeout=20)
    page.get_by_role("button", name="Stop V_y0 sweep").click()
    page.wait_for_timeout(600)
    stopped = page.evaluate(VALUE_JS, "rv-w-lateral_speed")
    page.wait_for_timeout(600)
    assert page.evaluate(VALUE_JS, "rv-w-lateral_speed") == stopped
    page.locator(".rv-w-reset button").first.click()


def test_keyboard_alone_switches_every_tab(page):
    page.mouse.click(450, 22)  # on the page's title: the focus starts at the top of the page
    for _ in range(4):  # the tab bar is among the first stops (only the header's report button before it)
        page.keyboard.press("Tab")
        if (page.evaluate(FOCUSED_JS) or [None])[0] == "tab":
            break
    role, name, selected = page.evaluate(FOCUSED_JS)
    assert role == "tab" and selected == "true" and name == TAB_NAMES[0]
    for i in range(1, len(TAB_NAMES)):
        page.keyboard.press("ArrowRight")
        page.wait_for_timeout(300)  # (a person's next key press; the tab bar may be rebuilt meanwhile)
        wait_for(lambda: (page.evaluate(FOCUSED_JS) or [None, None])[1] == TAB_NAMES[i],
                 f"ArrowRight did not move the focus to {TAB_NAMES[i]!r}")
        page.keyboard.press("Enter" if i % 2 else " ")
        wait_for(lambda: page.evaluate(ACTIVE_TAB_JS) == i, f"Enter/Space did not open tab {TAB_NAMES[i]!r}")
        wait_for(lambda: page.evaluate(FOCUSED_JS)[2] == "true", "the opened tab is not marked selected")
        page.wait_for_timeout(1200)  # the tab's contents arrive (and the tab bar is rebuilt) before the next key
    page.keyboard.press("Home")
    page.keyboard.press("Enter")
    wait_for(lambda: page.evaluate(ACTIVE_TAB_JS) == 0, "Home + Enter did not go back to the first tab")


def test_a_phone_does_not_scroll_sideways(browser, server, artifacts_dir):
    context, page, errors = open_page(browser, server[0], 390, 844)
    try:
        assert page.evaluate("() => document.querySelector('meta[name=viewport]') != null")
        assert page.evaluate("() => document.documentElement.scrollWidth") <= 390
        # the sidebar above the views, both as wide as the page
        side = page.locator(".rv-sidebar").first.bounding_box()
        main = page.locator(".rv-main").first.bounding_box()
        assert side["y"] + side["height"] <= main["y"] + 1 and side["width"] <= 390 and main["width"] <= 390
        page.screenshot(path=str(artifacts_dir / "first-screen-390x844.png"))
        assert errors == []
    finally:
        context.close()
