"""The Uncertainty tab against the first tab, in one run: paint latencies as ratios, its first view, and
how long another session waits while one session opens the tab.

Serves ``app.py`` of this checkout (and, with ``--baseline DIR``, of another checkout, e.g. an older
commit unpacked with ``git archive``, in a second server process) and drives headless Chromium (Debian's
/usr/bin/chromium through Playwright). Per server, in interleaved rounds:

* first-tab slider: V_y0 set on the first tab → its highlighted curve's data painted (the baseline);
* Uncertainty tab shown: V_y0 → the k_G band's median painted, and the CG-height σ → the CVS
  histogram painted (the tab computes the CVS part in the session and paints that histogram first;
  the V2 part follows from the worker process; inputs ``--gap`` ms apart);

then, each in a new session: its first view (click → CVS histogram painted with data; the first one of
the process apart: it may find the worker process and the imports not yet warmed), and the wait of
another session: one session opens the tab while a second, on its first tab, moves V_y0 150 ms later;
the second's slider → paint time. Medians and ratios to the first-tab slider; no asserts (shared,
noisy machine).

    python benchmarks/bench_uncertainty_tab.py [--baseline /tmp/old-checkout] [--samples 12]
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_dashboard_latency import CHROMIUM, CHROMIUM_ARGS, MEASURE_JS, open_app  # noqa: E402

from dashboards.testing import (free_port, other_checkout, panel_serve_command, stop_server,  # noqa: E402
                                wait_until_serving)

CURRENT = "obstacle_vy0:current"
HIST = "uncertainty:CVS_hist"
BAND = "uncertainty:k_G_median"
FILLED_JS = f"""() => {{ const s = Bokeh.documents[0].get_model_by_name('{HIST}');
  return s != null && s.data.top != null && Array.from(s.data.top).reduce((a, b) => a + b, 0) > 0; }}"""


#: A tab of the tab bar (dashboards.tab_bar), or of Bokeh's Tabs in a checkout from before it.
TAB = ".rv-tab, .bk-tab"


def start(root, port):
    env = dict(os.environ, PYTHONPATH=str(root))
    proc = subprocess.Popen(panel_serve_command(root / "app.py", port=port), cwd=root, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_until_serving(f"http://127.0.0.1:{port}/app", proc, timeout=300)
    except BaseException:
        stop_server(proc)
        raise
    return proc


def open_tab(page):
    """Click the Uncertainty tab; ms until the CVS histogram is painted with data."""
    t0 = time.perf_counter()
    page.locator(TAB, has_text="Uncertainty").first.click()
    page.wait_for_function(FILLED_JS, timeout=120000)
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => setTimeout(r, 0)))")
    return (time.perf_counter() - t0) * 1e3


def times(page, cls, source, values, gap):
    return [t[0] for t in page.evaluate(MEASURE_JS, dict(cls=cls, source=source, values=values, gap=gap))]


def other_session_wait(browser, base):
    """ms the first-tab slider of one session takes while another session opens the Uncertainty tab."""
    waiting = browser.new_page(viewport={"width": 1400, "height": 1000})
    open_app(waiting, f"{base}/app", CURRENT)
    opening = browser.new_page(viewport={"width": 1400, "height": 1000})
    open_app(opening, f"{base}/app", CURRENT)
    opening.locator(TAB, has_text="Uncertainty").first.click(no_wait_after=True)
    waiting.wait_for_timeout(150)
    ms = times(waiting, "rv-w-lateral_speed", CURRENT, [23.0], 0)[0]
    opening.wait_for_function(FILLED_JS, timeout=120000)
    waiting.close()
    opening.close()
    return ms


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, help="another checkout to measure beside this one")
    ap.add_argument("--samples", type=int, default=12, help="samples per measure and server")
    ap.add_argument("--gap", type=float, default=1200.0, help="idle time between inputs [ms]")
    ap.add_argument("--sessions", type=int, default=3, help="first views and waits measured per server")
    args = ap.parse_args(argv)
    roots = {"this checkout": ROOT}
    if args.baseline:
        roots = {"baseline": other_checkout(args.baseline), **roots}
    from playwright.sync_api import sync_playwright

    servers, bases = {}, {}
    try:
        for name, root in roots.items():
            port = free_port()
            servers[name] = start(root, port)
            bases[name] = f"http://127.0.0.1:{port}"
        res = {name: dict(slider=[], vy0=[], spread=[], first=[], wait=[]) for name in roots}
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
            try:
                pages = {}
                for name, base in bases.items():
                    first = browser.new_page(viewport={"width": 1400, "height": 1000})
                    open_app(first, f"{base}/app", CURRENT)
                    tab = browser.new_page(viewport={"width": 1400, "height": 1000})
                    open_app(tab, f"{base}/app", CURRENT)
                    res[name]["first_in_process"] = open_tab(tab)
                    tab.wait_for_timeout(2000)
                    pages[name] = first, tab
                rounds = max(1, args.samples // 4)
                for r in range(rounds):
                    for name, (first, tab) in pages.items():
                        vy0 = [15.0 + (2.5 + 0.1 * (i + r)) * (1 if i % 2 else -1) for i in range(4)]
                        spread = [2.0 + 0.5 * (1 + (i + r) % 4) for i in range(4)]
                        res[name]["slider"] += times(first, "rv-w-lateral_speed", CURRENT, vy0, 500)
                        res[name]["vy0"] += times(tab, "rv-w-lateral_speed", BAND, vy0, args.gap)
                        res[name]["spread"] += times(tab, "rv-w-u-cg_height_sigma", HIST, spread, args.gap)
                for first, tab in pages.values():
                    first.close()
                    tab.close()
                for _ in range(args.sessions):
                    for name, base in bases.items():
                        page = browser.new_page(viewport={"width": 1400, "height": 1000})
                        open_app(page, f"{base}/app", CURRENT)
                        res[name]["first"].append(open_tab(page))
                        page.close()
                        res[name]["wait"].append(other_session_wait(browser, base))
            finally:
                browser.close()
    finally:
        for proc in servers.values():
            stop_server(proc)

    med = statistics.median
    print(f"Uncertainty tab vs the first tab; {len(res[next(iter(res))]['slider'])} samples per latency, "
          f"{args.sessions} sessions per first view and wait; medians [ms]")
    print(f"{'':16s} {'1st-tab slider':>14s} {'V_y0 (tab)':>16s} {'spread':>16s} {'first view':>11s} "
          f"{'(1st in proc.)':>14s} {'other session waits':>20s}")
    for name, r in res.items():
        base = med(r["slider"])
        print(f"{name:16s} {base:14.0f} {med(r['vy0']):9.0f} ({med(r['vy0']) / base:4.1f}x) "
              f"{med(r['spread']):9.0f} ({med(r['spread']) / base:4.1f}x) {med(r['first']):11.0f} "
              f"{r['first_in_process']:14.0f} {med(r['wait']):12.0f} (max {max(r['wait']):.0f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
