"""Take the README screenshot of the dashboard: ``python scripts/screenshot.py [-o assets/dashboard.png]``.

Serves ``app.py`` with ``panel serve`` on a free localhost port, opens it in headless Chromium
(Debian's /usr/bin/chromium through Playwright), optionally moves V_y0 (``--vy0`` km/h, set on the
slider's Bokeh model as a drag would) and opens a tab (``--tab``), then saves a PNG.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # run as a script from a checkout
from dashboards.testing import free_port, panel_serve_command, stop_server, wait_until_serving  # noqa: E402
CHROMIUM = os.environ.get("ROLLOVER_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
# the V_y0 control of the sidebar's cards (dashboards.control_card: as its input would send it)
SET_SLIDER_JS = """([key, value]) => {
  const shown = ((window.__rollover_controls || {})[key] || []).filter(c => c.el.isConnected);
  shown[shown.length - 1].set(value);
}"""
READY_JS = ("() => window.Bokeh && Bokeh.documents.length > 0 && "
            "Bokeh.documents[0].get_model_by_name('obstacle_vy0:current') != null && "
            "((window.__rollover_controls || {}).lateral_speed || []).some(c => c.el.isConnected)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default=str(ROOT / "assets" / "dashboard.png"))
    ap.add_argument("--vy0", type=float, default=20.0, help="lateral speed to show [km/h] (default 20)")
    ap.add_argument("--tab", default=None, help="text of the tab to open (default: the first)")
    ap.add_argument("--width", type=int, default=1280)
    ap.add_argument("--height", type=int, default=800)
    args = ap.parse_args(argv)
    from playwright.sync_api import sync_playwright

    port = free_port()
    server = subprocess.Popen(panel_serve_command("app.py", port=port), cwd=ROOT, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    try:
        url = f"http://127.0.0.1:{port}/app"
        wait_until_serving(url, server)
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": args.width, "height": args.height})
            page.goto(url)
            page.wait_for_function(READY_JS, timeout=60000)
            page.evaluate(SET_SLIDER_JS, ["lateral_speed", args.vy0])
            if args.tab:
                page.locator(".rv-tab", has_text=args.tab).first.click()
            page.wait_for_timeout(1500)
            out = Path(args.output)
            out.parent.mkdir(parents=True, exist_ok=True)
            partial = out.with_name(f".{out.name}.partial.png")  # written whole, then renamed over the old one
            page.screenshot(path=str(partial), full_page=False)
            os.replace(partial, out)
            browser.close()
    finally:
        stop_server(server)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
