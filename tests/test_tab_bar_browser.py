"""The tab bar wraps (dashboards.tab_bar.TAB_BAR_CSS): at every page width every tab header is inside the
viewport, shown whole (its text not cut), and reachable with the mouse (the point at its centre is that header)."""
from __future__ import annotations

import pytest
from browser_pages import TAB_HEADERS_FN, open_page

from dashboards.dashboard_common import TAB_NAMES

pytestmark = pytest.mark.browser

HEADERS_JS = ("() => { " + TAB_HEADERS_FN + """
  const found = tabHeaders(document);
  return found.map(el => {
    const r = el.getBoundingClientRect();
    const label = el.querySelector('.rv-tab') || el;
    let hit = el.getRootNode().elementFromPoint(r.x + r.width / 2, r.y + r.height / 2);
    return {text: el.textContent.trim(), x: r.x, y: r.y, right: r.right, width: r.width, height: r.height,
            cut: label.scrollWidth > label.clientWidth + 1 || el.scrollWidth > el.clientWidth + 1,
            hit: hit != null && (hit === el || el.contains(hit))};
  });
}""")


@pytest.mark.parametrize("width, height", [(1024, 768), (1280, 800), (1400, 900), (390, 844)])
def test_every_tab_header_is_inside_the_page_whole_and_clickable(browser, server, width, height):
    context, page, errors = open_page(browser, server[0], width, height)
    try:
        headers = [h for h in page.evaluate(HEADERS_JS) if h["text"] in TAB_NAMES]
        assert [h["text"] for h in headers] == list(TAB_NAMES)
        page_width = page.evaluate("() => document.documentElement.clientWidth")
        for h in headers:
            assert h["width"] > 0 and h["height"] > 0, h
            assert h["x"] >= 0 and h["right"] <= page_width + 0.5, (width, h)  # none beyond the edge
            assert not h["cut"], (width, h)  # the whole title shows
        for h in headers:  # reachable: the header is what a click at its centre lands on
            page.evaluate(f"() => window.scrollTo(0, {max(0, h['y'] - 100)})")
            visible = [v for v in page.evaluate(HEADERS_JS) if v["text"] == h["text"]][0]
            assert visible["hit"], (width, visible)
        assert not errors, errors
    finally:
        context.close()
