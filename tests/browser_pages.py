"""What browser tests share: the page-ready condition, reading, setting and dragging a control's value by
its CSS class, opening the served app in a fresh context, running a call off Playwright's event loop, and
axe-core's critical and serious violations of a page or of part of it."""
from __future__ import annotations

import concurrent.futures
from pathlib import Path

from dashboards.testing import wait_for

#: axe-core (Deque's accessibility rules), the local copy ``scripts/test.sh`` installs with npm.
AXE = Path(__file__).resolve().parent.parent / ".cache" / "axe" / "node_modules" / "axe-core" / "axe.min.js"
# axe.run on the page, or on the elements a CSS selector finds (axe follows their shadow roots)
_AXE_RUN_JS = """async (selector) => {
  const context = selector ? document.querySelectorAll(selector) : document;
  const r = await axe.run(context, {resultTypes: ['violations']});
  return r.violations.filter(v => v.impact == 'critical' || v.impact == 'serious').map(v => ({
    id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.slice(0, 3).map(n => [n.target, n.failureSummary.split('\\n').slice(0, 3).join(' ')])}));
}"""


def axe_violations(page, axe_path, selector=None):
    """axe-core's critical and serious violations on ``page`` (or within ``selector``'s elements):
    a list of dicts (id, impact, help, the first three nodes); axe is injected from ``axe_path`` once."""
    if not page.evaluate("() => window.axe != null"):
        page.add_script_tag(path=axe_path)
    return page.evaluate(_AXE_RUN_JS, selector)

#: The served dashboard is ready for a person: the first plot's data, the accessibility script and the sidebar's
#: controls (the control cards' page elements, ``dashboards.control_card``) are in the page.
CONTROLS_READY_JS = ("() => window.Bokeh && Bokeh.documents.length > 0 && window.__rollover_controls != null && "
                     "['mass', 'lateral_speed', 'k1', 'roll_stiffness'].every(k => (window.__rollover_controls[k] || [])"
                     ".some(c => c.el.isConnected))")
READY_JS = ("() => (" + CONTROLS_READY_JS + ")() && "
            "Bokeh.documents[0].get_model_by_name('obstacle_vy0:current') != null && window.__rollover_a11y != null")
#: JavaScript defining ``control(cls)``: the control of CSS class ``cls`` as {get(), set(v)}: a Bokeh widget
#: model, a control of a sidebar card (``rv-w-KEY``: its value as the page holds it; set: as the control
#: would send it) or a slider's typed-value box (``rv-w-KEY-box``: the number the box shows).
CONTROL_FN = """const control = (cls) => {
  const m = [...Bokeh.documents[0].all_models].find(x => x.css_classes && x.css_classes.includes(cls) && 'value' in x);
  if (m != null) { return {get: () => m.value, set: (v) => { m.value = v; }}; }
  const box = /^rv-w-(.*)-box$/.exec(cls);
  const key = box ? box[1] : cls.replace(/^rv-w-/, '');
  const shown = ((window.__rollover_controls || {})[key] || []).filter(c => c.el.isConnected);
  const c = shown[shown.length - 1];
  if (c == null) { throw new Error('no control ' + cls); }
  if (!box) { return c; }
  const input = c.el.querySelector('.rv-value-box input');
  return {get: () => Number(input.value), set: (v) => { c.set(v); }};
};"""
VALUE_JS = "(cls) => { " + CONTROL_FN + " return control(cls).get(); }"
SET_JS = "([cls, value]) => { " + CONTROL_FN + " control(cls).set(value); }"


def drag_slider(page, cls, dx, tries=3):
    """Drag the slider of CSS class ``cls`` by ``dx`` pixels with the mouse (a real drag, several moves),
    from where its thumb is: a sidebar slider (a native range input of a control card) or a Bokeh slider's
    handle. Tries again if the thumb was missed; returns (value before, value after)."""
    before = page.evaluate(VALUE_JS, cls)
    for _ in range(tries):
        page.wait_for_timeout(400)  # (the text that follows a change, 250 ms later, can move the sidebar)
        track = page.locator(f".{cls} input[type=range]")
        if track.count():
            track = track.first
            track.scroll_into_view_if_needed()
            box = track.bounding_box()
            lo, hi = (float(track.get_attribute(a)) for a in ("min", "max"))
            value = float(track.input_value())
            thumb = 8  # about half the thumb's width [px]: its centre runs from the track's start + 8 to its end - 8
            x = box["x"] + thumb + (value - lo) / (hi - lo) * (box["width"] - 2 * thumb)
        else:
            handle = page.locator(f".{cls} .noUi-handle").first
            handle.scroll_into_view_if_needed()
            box = handle.bounding_box()
            x = box["x"] + box["width"] / 2
        y = box["y"] + box["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + dx, y, steps=6)
        page.mouse.up()
        try:
            wait_for(lambda: page.evaluate(VALUE_JS, cls) != before, f"slider {cls} did not move", timeout=3.0)
            break
        except AssertionError:
            continue
    wait_for(lambda: page.evaluate(VALUE_JS, cls) != before, f"slider {cls} did not move", timeout=1.0)
    return before, page.evaluate(VALUE_JS, cls)


#: The open tab's index, as the page's tab bar (``dashboards.tab_bar``, an ESM component: its values on ``data``) holds it.
ACTIVE_TAB_JS = ("() => [...Bokeh.documents[0].all_models].find(m => m.css_classes && m.css_classes.includes('rv-tabs'))"
                 ".data.active")

#: JavaScript defining ``tabHeaders(root)``: every tab header (``.rv-tab``) under ``root``, through the shadow
#: roots BokehJS draws into; prefix it to a page function's body.
TAB_HEADERS_FN = """const tabHeaders = (root) => {
  const found = [];
  const walk = (r) => {
    for (const el of r.querySelectorAll('*')) {
      if (el.classList && el.classList.contains('rv-tab')) { found.push(el); }
      if (el.shadowRoot) { walk(el.shadowRoot); }
    }
  };
  walk(root);
  return found;
};"""


def open_page(browser, base, width=1280, height=800, settle_ms=500):
    """``(context, page, errors)``: ``base + "/app"`` opened at ``width``×``height`` px, once the dashboard
    is ready; ``errors`` collects the page's uncaught errors."""
    context = browser.new_context(viewport={"width": width, "height": height})
    page = context.new_page()
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{base}/app")
    page.wait_for_function(READY_JS, timeout=60000)
    page.wait_for_timeout(settle_ms)
    return context, page, errors


def off_the_browser_loop(fn, *args):
    """``fn(*args)`` in a thread of its own: Playwright's sync API keeps an asyncio loop running in the
    test's thread, where ``asyncio.run`` or a Bokeh client's IOLoop cannot start."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        return pool.submit(fn, *args).result()


#: A valid vehicle file's name made of markup: Choices.js (Bokeh's MultiChoice, ``allowHTML: true``) would
#: run it if the Compare choice "File: NAME" reached it as HTML.
MARKUP_FILE_NAME = '<img src=x onerror="window.__xss=1">.json'
_COMPARE_OPTIONS_JS = """() => {
  const m = [...Bokeh.documents[0].all_models].find(m => m.css_classes && m.css_classes.includes('rv-w-compare'));
  return m == null ? null : {options: m.options.map(o => Array.isArray(o) ? o[1] : o), value: m.value};
}"""


def compare_upload_of_a_markup_name(browser, base):
    """Upload a vehicle file named :data:`MARKUP_FILE_NAME` to the app at ``base``, open *Compare*, choose it.

    Returns what a person (and an attacker) would see: ``xss_on_showing``/``xss_on_choosing`` (``window.__xss``
    after the tab shows and after the entry is chosen; None = no script ran), ``item_text`` (the dropdown
    entry's text), ``images`` (``img`` elements inside the Compare widget), ``table_headers`` (Compare table
    headers naming the file) and ``errors`` (the page's uncaught errors).
    """
    from dashboards.testing import wait_for
    from rollover import Coach
    from rollover.vehicle_file import dump_vehicle

    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    try:
        page = context.new_page()
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(f"{base}/app")
        page.wait_for_function(CONTROLS_READY_JS, timeout=60000)
        page.locator(".rv-w-vehicle_upload input[type=file]").first.set_input_files(
            files=[{"name": MARKUP_FILE_NAME, "mimeType": "application/json",
                    "buffer": dump_vehicle(Coach.paper()).encode("utf-8")}])
        label = f"File: {MARKUP_FILE_NAME}"
        page.wait_for_timeout(2000)  # the upload's round trip (the Compare widget joins the page with its tab)
        page.locator(".rv-tab", has_text="Compare").first.click()
        wait_for(lambda: any("File:" in o for o in (page.evaluate(_COMPARE_OPTIONS_JS) or {}).get("options", [])),
                 "the uploaded file never became a Compare choice", 30)
        choices = page.locator(".rv-w-compare .choices").first
        choices.wait_for(timeout=30000)
        page.wait_for_timeout(500)
        seen = dict(xss_on_showing=page.evaluate("() => window.__xss"))
        choices.click()
        item = page.locator(".rv-w-compare .choices__list--dropdown .choices__item", has_text="File:").first
        item.wait_for(timeout=10000)
        seen["item_text"] = item.inner_text().strip()
        item.click()
        wait_for(lambda: label in page.evaluate(_COMPARE_OPTIONS_JS)["value"][-1] or "&lt;img" in
                 page.evaluate(_COMPARE_OPTIONS_JS)["value"][-1], "choosing the file did not select it", 15)
        page.wait_for_timeout(1000)
        seen.update(xss_on_choosing=page.evaluate("() => window.__xss"),
                    images=page.locator(".rv-w-compare img").count(),
                    table_headers=page.locator("#compare-table th", has_text=label).count(), errors=errors)
        return seen
    finally:
        context.close()
