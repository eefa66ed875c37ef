"""axe-core (Deque's accessibility rules, npm ``axe-core``) on every tab of the served app and on the
static report: no violation of impact "critical" or "serious".

axe is injected from the local copy that ``scripts/test.sh`` installs with npm
(``.cache/axe/node_modules/axe-core/axe.min.js``); nothing is downloaded at run time.
"""
from __future__ import annotations

import json

import pytest
from browser_pages import ACTIVE_TAB_JS, READY_JS, axe_violations

from dashboards.dashboard import TAB_NAMES, TAB_VIEWS
from dashboards.testing import wait_for

pytestmark = pytest.mark.browser



def test_no_serious_violation_on_any_tab(browser, server, axe_path):
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    page = context.new_page()
    try:
        page.goto(f"{server[0]}/app")
        page.wait_for_function(READY_JS, timeout=60000)
        page.wait_for_timeout(500)
        found = {}
        for i, name in enumerate(TAB_NAMES):
            page.locator(".rv-tab", has_text=name).first.click()
            wait_for(lambda: page.evaluate(ACTIVE_TAB_JS) == i, f"tab {name!r} did not open")
            page.wait_for_timeout(2500 if TAB_VIEWS[i] in (("uncertainty",), ("compare",)) else 1200)
            violations = axe_violations(page, axe_path)
            if violations:
                found[name] = violations
        assert found == {}, json.dumps(found, indent=1, ensure_ascii=False)
    finally:
        context.close()


def test_no_serious_violation_in_the_report(browser, axe_path, tmp_path):
    from rollover import Scenario

    from dashboards.report import report_html

    path = tmp_path / "report.html"
    path.write_text(report_html(Scenario()), encoding="utf-8")
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    page = context.new_page()
    try:
        page.goto(path.as_uri())
        page.wait_for_function("() => window.Bokeh != null", timeout=60000)
        from test_report import scroll_through

        scroll_through(page)  # the figures are built as they come into view (the first screen has none)
        page.wait_for_function("() => window.__rollover_a11y != null", timeout=60000)
        handles = page.evaluate("""() => [...Bokeh.index.query(v => v.model.type == 'Slider')].flatMap(
            v => [...v.shadow_el.querySelectorAll('.noUi-handle')].map(h => h.getAttribute('aria-label')))""")
        assert handles and all(handles), handles  # every slider handle named
        violations = axe_violations(page, axe_path)
        assert violations == [], json.dumps(violations, indent=1, ensure_ascii=False)
    finally:
        context.close()
