"""The teaching notes as a teacher opens them: JupyterLab on localhost, Run All, live Bokeh views.

JupyterLab runs on 127.0.0.1 (a free port, a token) on a temporary copy of the notebook, with
temporary Jupyter config, runtime, data, settings and workspace directories, so nothing touches the
user's settings. Chromium (Debian's, headless) opens the notebook, runs every cell, and the test checks
that the Bokeh views render, that dragging the first V_y0 slider (found by its label) changes a plot's
data in the kernel, and that the page made no request outside localhost. The kernel is read back with
jupyter_client through the kernel's connection file in the temporary runtime directory.
"""
from __future__ import annotations

import json
import os
import secrets
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from browser_pages import TAB_HEADERS_FN, axe_violations

from dashboards.testing import free_port, stop_server, wait_until_serving

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK = ROOT / "notebooks" / "teaching-notes.ipynb"
LOCAL_PREFIXES = ("http://127.0.0.1:", "ws://127.0.0.1:", "data:", "blob:", "about:")

# Settings for the temporary JupyterLab: every cell stays in the DOM (no windowing), no news fetch.
LAB_SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {"fetchNews": "false",
                                                                        "checkForUpdates": False},
}

# Every code cell has run: an execution count in each prompt, and the kernel is idle.
ALL_RUN_JS = """() => {
  const prompts = [...document.querySelectorAll('.jp-Notebook .jp-CodeCell .jp-InputPrompt')];
  const app = window.jupyterapp;
  const panel = app && app.shell.currentWidget;
  const status = panel && panel.sessionContext && panel.sessionContext.kernelDisplayStatus;
  return prompts.length > 0 && prompts.every(p => /\\[\\d+\\]/.test(p.textContent)) && status === 'idle';
}"""

# Lateral speeds of every Scenario and a fingerprint of every Bokeh data source in the kernel.
KERNEL_STATE = r"""
import gc as _gc, hashlib as _hl, json as _json
import numpy as _np
import rollover as _rv
from bokeh.models import ColumnDataSource as _CDS
def _fp(src):
    h = _hl.sha1()
    for k in sorted(src.data):
        h.update(k.encode()); h.update(repr(_np.asarray(src.data[k]).ravel().tolist()).encode())
    return h.hexdigest()
print(_json.dumps({
    "speeds": sorted(float(o.lateral_speed) for o in _gc.get_objects() if isinstance(o, _rv.Scenario)),
    "sources": {str(o.id): _fp(o) for o in _gc.get_objects() if isinstance(o, _CDS)},
}))
"""


def _jupyter_env(tmp):
    env = dict(os.environ)
    for name, sub in (("JUPYTER_CONFIG_DIR", "config"), ("JUPYTER_RUNTIME_DIR", "runtime"),
                      ("JUPYTER_DATA_DIR", "data"), ("JUPYTERLAB_SETTINGS_DIR", "settings"),
                      ("JUPYTERLAB_WORKSPACES_DIR", "workspaces"), ("IPYTHONDIR", "ipython")):
        (tmp / sub).mkdir(parents=True, exist_ok=True)
        env[name] = str(tmp / sub)
    for rel, value in LAB_SETTINGS.items():
        path = tmp / "settings" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(value), encoding="utf-8")
    env["JUPYTER_PLATFORM_DIRS"] = "1"
    return env


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """JupyterLab on 127.0.0.1 serving a temporary copy of the notes; yields (url of the notebook, runtime dir)."""
    tmp = tmp_path_factory.mktemp("jupyterlab")
    work = tmp / "work"
    work.mkdir()
    shutil.copy(NOTEBOOK, work / NOTEBOOK.name)
    env = _jupyter_env(tmp)
    port, token = free_port(), secrets.token_hex(16)
    log = tmp / "lab.log"
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
           "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={work}",
           "--LabApp.expose_app_in_browser=True", "--LabApp.news_url=None", "--LabApp.extension_manager=readonly",
           "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-root")  # CI containers run as root
    with open(log, "w") as out:
        proc = subprocess.Popen(cmd, cwd=work, env=env, stdout=out, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        wait_until_serving(f"{base}/api/status?token={token}", proc, timeout=90, describe=lambda: log.read_text()[-3000:])
        yield f"{base}/lab/tree/{NOTEBOOK.name}?token={token}", Path(env["JUPYTER_RUNTIME_DIR"]), log
    finally:
        stop_server(proc)


def _kernel_state(runtime):
    from jupyter_client import BlockingKernelClient

    (connection,) = runtime.glob("kernel-*.json")
    client = BlockingKernelClient(connection_file=str(connection))
    client.load_connection_file()
    client.start_channels()
    try:
        client.wait_for_ready(timeout=30)
        lines = []
        reply = client.execute_interactive(KERNEL_STATE, timeout=60, store_history=False,
                                           output_hook=lambda msg: lines.append(msg["content"].get("text", ""))
                                           if msg["msg_type"] == "stream" else None)
        assert reply["content"]["status"] == "ok", reply["content"]
        return json.loads("".join(lines))
    finally:
        client.stop_channels()


def _wait(cond, message, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = cond()
        if value:
            return value
        time.sleep(0.25)
    raise AssertionError(message)


class Notebook:
    """The notes open in one browser page, every request the page makes recorded (those leaving
    localhost are aborted, so the test machine needs no network)."""

    def __init__(self, browser, url):
        self.context = browser.new_context(viewport={"width": 1400, "height": 1000})
        self.page = self.context.new_page()
        self.requests, self.errors = [], []
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("websocket", lambda ws: self.requests.append(ws.url))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.context.route("**/*", lambda route: route.continue_() if route.request.url.startswith(LOCAL_PREFIXES)
                           else route.abort())
        self.page.goto(url)
        self.page.wait_for_function(
            "() => { const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;"
            " return w && w.sessionContext && w.sessionContext.session"
            " && w.sessionContext.kernelDisplayStatus === 'idle'; }", timeout=60000)

    def run_all(self):
        self.page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        self.page.wait_for_function(ALL_RUN_JS, timeout=90000, polling=500)

    def external_requests(self):
        return [u for u in self.requests if not u.startswith(LOCAL_PREFIXES)]


@pytest.fixture(scope="module")
def notebook(browser, lab, artifacts_dir):
    url, runtime, log = lab
    nb = Notebook(browser, url)
    try:
        nb.run_all()
        yield nb
    except Exception:
        nb.page.screenshot(path=str(artifacts_dir / "jupyterlab-failure.png"), full_page=True)
        print(log.read_text()[-3000:])
        raise
    finally:
        nb.context.close()


def test_run_all_cells_renders_the_bokeh_views(notebook):
    page = notebook.page
    errors = page.locator('.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.error"]')
    assert errors.count() == 0, errors.first.inner_text()
    # Playwright's CSS engine pierces the open shadow roots Bokeh renders into
    canvases = page.locator(".jp-OutputArea-output .bk-Canvas")
    _wait(lambda: canvases.count() >= 3, "no Bokeh canvas rendered in the outputs", timeout=30)
    assert not notebook.errors, notebook.errors


def test_vy0_slider_changes_a_plot_through_the_kernel(notebook, lab):
    page, runtime = notebook.page, lab[1]
    # the first V_y0 slider, found by its label, not by the notebook's layout
    slider = page.locator(".jp-OutputArea-output .bk-input-group",
                          has=page.locator(".bk-slider-title", has_text="V_y0")).first
    title = slider.locator(".bk-slider-title")
    before_text = title.inner_text()
    before = _kernel_state(runtime)
    handle = slider.locator(".noUi-handle").first
    handle.scroll_into_view_if_needed()
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 80, y, steps=6)
    page.mouse.up()
    _wait(lambda: title.inner_text() != before_text, f"the V_y0 slider did not move ({before_text!r})", timeout=10)
    shown_kmh = float(title.inner_text().rsplit(":", 1)[1].strip().split()[0])

    def settled():  # a Scenario holds the value the slider shows, and some plot's data moved
        state = _kernel_state(runtime)
        moved = [k for k, fp in before["sources"].items() if state["sources"].get(k, fp) != fp]
        hit = any(abs(v * 3.6 - shown_kmh) < 0.051 for v in state["speeds"])
        return (state, moved) if hit and moved else None

    try:
        after, moved = _wait(settled, "", timeout=20)
    except AssertionError:
        state = _kernel_state(runtime)
        raise AssertionError(f"slider shows {shown_kmh} km/h; kernel speeds {[v * 3.6 for v in state['speeds']]} "
                             f"km/h (before {[v * 3.6 for v in before['speeds']]}); changed sources: "
                             f"{sum(state['sources'].get(k, fp) != fp for k, fp in before['sources'].items())}")
    assert after["speeds"] != before["speeds"] and moved
    assert not notebook.errors, notebook.errors


def test_no_request_leaves_localhost(notebook):
    # HoloViews results are displayed through Panel (dashboards.notebook.setup_notebook), whose
    # inline mode swaps the CDN stylesheets (css/loading.css, bundled/theme/*.css) for inline ones
    external = notebook.external_requests()
    assert not external, f"requests left localhost: {sorted(set(external))}"


# The dashboard cell's tab headers: (role, aria-selected, text) of each, through the shadow roots.
DASHBOARD_TABS_JS = ("() => { " + TAB_HEADERS_FN + """
  const found = [...document.querySelectorAll('.jp-OutputArea-output')].flatMap(tabHeaders);
  return found.map(el => [el.getAttribute('role'), el.getAttribute('aria-selected'), el.textContent.trim()]);
}""")
FOCUSED_TAB_JS = """() => { let el = document.activeElement;
  while (el && el.shadowRoot && el.shadowRoot.activeElement) { el = el.shadowRoot.activeElement; }
  return el ? [el.getAttribute('role'), el.textContent.trim(), el.getAttribute('aria-selected')] : null; }"""


def test_the_dashboard_cell_has_the_served_pages_keyboard_tabs_and_names(notebook):
    """The full dashboard cell gets the served page's accessibility script (dashboards.accessibility
    .notebook_script): tab headers with role=tab that the arrow keys and Enter switch, named slider handles."""
    from dashboards.dashboard_common import TAB_NAMES

    page = notebook.page
    tabs = _wait(lambda: [t for t in page.evaluate(DASHBOARD_TABS_JS) if t[2] in TAB_NAMES] or None,
                 "no dashboard tab bar in the outputs", timeout=30)
    _wait(lambda: all(t[0] == "tab" for t in page.evaluate(DASHBOARD_TABS_JS) if t[2] in TAB_NAMES),
          f"the dashboard's tab headers have no role=tab: {tabs}", timeout=20)
    first = page.locator(".jp-OutputArea-output .rv-tab", has_text=TAB_NAMES[0]).last
    first.scroll_into_view_if_needed()
    first.focus()
    assert page.evaluate(FOCUSED_TAB_JS)[:2] == ["tab", TAB_NAMES[0]]
    page.keyboard.press("ArrowRight")
    _wait(lambda: (page.evaluate(FOCUSED_TAB_JS) or [None, None])[1] == TAB_NAMES[1],
          "ArrowRight did not move the focus to the next tab", timeout=10)
    page.keyboard.press("Enter")
    _wait(lambda: (page.evaluate(FOCUSED_TAB_JS) or [None] * 3)[2] == "true", "Enter did not open the tab", timeout=15)
    handles = page.locator(".jp-OutputArea-output .noUi-handle")
    names = [handles.nth(i).get_attribute("aria-label") for i in range(handles.count())]
    assert names and all(names), names
    assert not notebook.errors, notebook.errors


def test_no_serious_violation_in_the_notebooks_outputs(notebook, axe_path):
    """axe-core on the executed notes' outputs (the dashboard cell and the figures; JupyterLab's own UI is
    not ours): no critical or serious violation, as on the served page and in the report."""
    page = notebook.page
    _wait(lambda: all(t[0] == "tab" for t in page.evaluate(DASHBOARD_TABS_JS)) and page.evaluate(DASHBOARD_TABS_JS),
          "the dashboard cell's accessibility script did not run", timeout=30)
    violations = axe_violations(page, axe_path, ".jp-OutputArea-output")
    assert violations == [], json.dumps(violations, indent=1, ensure_ascii=False)

