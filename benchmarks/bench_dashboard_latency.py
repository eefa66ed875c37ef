"""Latency from a slider input to the changed plot data in the page, dashboard vs a trivial Panel app.

Serves ``app.py`` and a trivial Panel app (one slider driving one Bokeh line) from one
``panel serve`` process, drives both in headless Chromium (Debian's /usr/bin/chromium through
Playwright) and, per sample, sets the slider's Bokeh model value in the page (what a drag does),
then waits for the target ColumnDataSource's ``data`` to change and for the next animation frame
to be painted. The configurations (the trivial app, the dashboard with the Canvas and with the
WebGL backend, ``?backend=``) are measured in interleaved rounds of 10 samples. Prints median and
p95 per configuration and the ratio to the trivial app, and each page's first load (navigation to
the plot's source present in the page; the first session of each app in the server process).
No asserts.

The dashboard's table and notes follow 250 ms after the last slider change (the plots first), so
the inputs are ``--gap`` 500 ms apart and each sample measures the plot path alone.

    python benchmarks/bench_dashboard_latency.py [--samples 40] [--port 0] [--uncertainty]
        [--before DIR] [--no-webgl]

``--before DIR`` also serves the dashboard of another checkout (e.g. ``git worktree add /tmp/before
COMMIT``; its ``app.py`` with ``PYTHONPATH=DIR``, from a server process of its own) and measures it
in the same interleaved rounds: before and after in one run.

``--uncertainty`` also measures the Uncertainty tab in a session of its own, after the
rest: its first opening (click -> CVS histogram in the page), a spread control (the CG-height σ)
and the V_y0 slider while it is shown, to the CVS histogram's (resp. the k_G band's) data painted (1 s apart: the
analysis and the HoloViews re-render take ~0.5 s).
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # run as a script from a checkout
from dashboards.testing import (free_port, other_checkout, panel_serve_command, stop_server,  # noqa: E402
                                wait_until_serving)
CHROMIUM = os.environ.get("ROLLOVER_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]

TRIVIAL_APP = textwrap.dedent('''
    """A trivial Panel app: one slider drives one Bokeh line (the benchmark's baseline)."""
    import panel as pn
    from bokeh.models import ColumnDataSource
    from bokeh.plotting import figure

    pn.extension()
    source = ColumnDataSource(dict(x=[0.0, 1.0], y=[0.0, 1.0]), name="trivial:line")
    fig = figure(height=300, width=500, output_backend="canvas")
    fig.line("x", "y", source=source)
    slider = pn.widgets.FloatSlider(label="a [-]", start=0.0, end=60.0, step=0.1, value=15.0,
                                    css_classes=["rv-w-lateral_speed"])
    slider.param.watch(lambda e: setattr(source, "data", dict(x=[0.0, 1.0], y=[0.0, e.new])), "value")
    pn.Column(slider, pn.pane.Bokeh(fig)).servable()
''')

# One sample: set the slider model's value, resolve when the source's data changed and a frame was painted.
MEASURE_JS = """
async ({cls, source, values, gap}) => {
  const doc = Bokeh.documents[0];
  // a Bokeh slider model (the trivial app, an older dashboard) or a control of the sidebar's cards
  // (dashboards.control_card: what its range input sends on a drag)
  const model = [...doc.all_models].find(m => m.css_classes && m.css_classes.includes(cls) && 'value' in m);
  const key = cls.replace(/^rv-w-/, '');
  const shown = ((window.__rollover_controls || {})[key] || []).filter(c => c.el.isConnected);
  const slider = model != null ? model : {set value(v) { shown[shown.length - 1].set(v); }};
  const src = doc.get_model_by_name(source);
  const frame = () => new Promise(r => requestAnimationFrame(() => setTimeout(r, 0)));
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const out = [];
  for (const v of values) {
    await sleep(gap);
    const changed = new Promise(resolve => {
      const sig = src.properties.data.change;
      const slot = () => { sig.disconnect(slot); resolve(); };
      sig.connect(slot);
    });
    const t0 = performance.now();
    slider.value = v;
    await changed;
    const t1 = performance.now();
    await frame();
    out.push([performance.now() - t0, t1 - t0]);
  }
  return out;
}
"""


def percentile(xs, q):
    xs = sorted(xs)
    k = (len(xs) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (k - lo)


# the page's V_y0 control (a sidebar card's input, drawn by the page's script) is in the page
CONTROL_JS = """() => ((window.__rollover_controls || {})['lateral_speed'] || []).some(c => c.el.isConnected)"""


def open_app(page, url, ready_source, card=True):
    """Open ``url`` and warm it up once ``ready_source`` (and with ``card``, the dashboard's V_y0 control) is in
    the page; returns the first load [ms] (navigation to the plot's source in the page)."""
    t0 = time.perf_counter()
    page.goto(url)
    page.wait_for_function(f"() => window.Bokeh && Bokeh.documents.length > 0 && "
                           f"Bokeh.documents[0].get_model_by_name('{ready_source}') != null", timeout=60000)
    first_load = (time.perf_counter() - t0) * 1e3
    if card:
        page.wait_for_function(CONTROL_JS, timeout=60000)
    page.wait_for_timeout(1500)
    # warm up the JIT and the server's caches
    page.evaluate(MEASURE_JS, dict(cls="rv-w-lateral_speed", source=ready_source, values=[14.0, 18.0, 15.0], gap=300))
    return first_load


def measure(page, ready_source, values, gap):
    """Latencies [ms] of setting the V_y0 slider to each of ``values``."""
    times = page.evaluate(MEASURE_JS, dict(cls="rv-w-lateral_speed", source=ready_source, values=values, gap=gap))
    return [t[0] for t in times]


def measure_uncertainty_tab(browser, base, samples):
    """Latencies [ms] of the Uncertainty tab: first opening, a spread control, V_y0 (tab shown)."""
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    open_app(page, f"{base}/app", "obstacle_vy0:current")
    source = "uncertainty:CVS_hist"
    t0 = time.perf_counter()
    page.locator(".rv-tab", has_text="Uncertainty").first.click()
    # the figures exist at once (empty): wait for the histogram's data
    page.wait_for_function(f"""() => {{ const s = Bokeh.documents[0].get_model_by_name('{source}');
        return s != null && s.data.top != null && Array.from(s.data.top).reduce((a, b) => a + b, 0) > 0; }}""",
                           timeout=60000)
    first = (time.perf_counter() - t0) * 1e3
    page.wait_for_timeout(1500)
    spread = [2.0 + 0.5 * (1 + i % 4) for i in range(samples)]
    spread_ms = [t[0] for t in page.evaluate(MEASURE_JS, dict(cls="rv-w-u-cg_height_sigma", source=source,
                                                                 values=spread, gap=1000))]
    vy0 = [15.0 + (2.5 + 0.1 * i) * (1 if i % 2 else -1) for i in range(samples)]
    # V_y0 leaves the speed samples alone: it moves the k_G band (and the probabilities)
    vy0_ms = [t[0] for t in page.evaluate(MEASURE_JS, dict(cls="rv-w-lateral_speed", source="uncertainty:k_G_median",
                                                              values=vy0, gap=1000))]
    page.close()
    return first, spread_ms, vy0_ms


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=40)
    ap.add_argument("--gap", type=float, default=500.0,
                    help="idle time between inputs [ms] (longer than the dashboard's 250 ms text delay)")
    ap.add_argument("--port", type=int, default=0)
    ap.add_argument("--uncertainty", action="store_true", help="also measure the Uncertainty tab")
    ap.add_argument("--before", type=Path, help="a checkout whose dashboard is measured too (same rounds)")
    ap.add_argument("--no-webgl", action="store_true", help="skip the WebGL configuration")
    args = ap.parse_args(argv)
    tab = None
    from playwright.sync_api import sync_playwright

    port = args.port or free_port()
    with tempfile.TemporaryDirectory() as tmp:
        trivial = Path(tmp) / "trivial.py"
        trivial.write_text(TRIVIAL_APP, encoding="utf-8")
        server = subprocess.Popen(panel_serve_command(ROOT / "app.py", trivial, port=port), cwd=ROOT,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        before = None
        if args.before:
            args.before = other_checkout(args.before)
            b_port = free_port()
            before = subprocess.Popen(panel_serve_command(args.before / "app.py", port=b_port), cwd=args.before,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                      env=dict(os.environ, PYTHONPATH=str(args.before.resolve())))
        try:
            base = f"http://127.0.0.1:{port}"
            wait_until_serving(f"{base}/trivial", server)
            configs = [("trivial Panel app (canvas)", f"{base}/trivial", "trivial:line"),
                       ("dashboard, canvas", f"{base}/app?backend=canvas", "obstacle_vy0:current")]
            if before is not None:
                wait_until_serving(f"http://127.0.0.1:{b_port}/app", before, timeout=120)
                configs.append(("dashboard before, canvas", f"http://127.0.0.1:{b_port}/app?backend=canvas",
                                "obstacle_vy0:current"))
            if not args.no_webgl:
                configs.append(("dashboard, webgl", f"{base}/app?backend=webgl", "obstacle_vy0:current"))
            results = {name: [] for name, _, _ in configs}
            # Rounds of interleaved samples, so that a change in the machine's load (other jobs on the
            # same cores) hits every configuration alike. Values alternate across CVS = 16.7 km/h.
            rounds = max(1, args.samples // 10)
            per_round = -(-args.samples // rounds)
            with sync_playwright() as pw:
                browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
                try:
                    pages, first_loads = {}, {}
                    for name, url, src in configs:
                        pages[name] = browser.new_page(viewport={"width": 1400, "height": 1000})
                        first_loads[name] = open_app(pages[name], url, src, card=url.split("?")[0].endswith("/app"))
                    for r in range(rounds):
                        values = [15.0 + (2.5 + 0.1 * (i + r)) * (1 if i % 2 else -1) for i in range(per_round)]
                        for name, _, src in configs:
                            results[name] += measure(pages[name], src, values, args.gap)
                    if args.uncertainty:
                        for p in pages.values():
                            p.close()
                        tab = measure_uncertainty_tab(browser, base, max(4, args.samples // 4))
                finally:
                    browser.close()
        finally:
            stop_server(server)
            if before is not None:
                stop_server(before)

    base_med = statistics.median(results[configs[0][0]])
    n = len(next(iter(results.values())))
    print(f"slider input -> changed plot data painted, {n} samples each (interleaved rounds), "
          f"{args.gap:g} ms apart")
    print(f"{'configuration':32s} {'median [ms]':>12s} {'p95 [ms]':>10s} {'ratio':>7s}")
    for name, times in results.items():
        med = statistics.median(times)
        print(f"{name:32s} {med:12.1f} {percentile(times, 0.95):10.1f} {med / base_med:7.2f}")
    print("first load (navigation -> plot source in the page, first session per app in this process) [ms]: "
          + ", ".join(f"{name}: {ms:.0f}" for name, ms in first_loads.items()))
    canvas = statistics.median(results["dashboard, canvas"])
    print(f"dashboard (default canvas backend) / trivial: {canvas / base_med:.2f}x (goal <= 1.2x)")
    if "dashboard before, canvas" in results:
        old = statistics.median(results["dashboard before, canvas"])
        print(f"dashboard before / trivial: {old / base_med:.2f}x; after / before: {canvas / old:.2f}x")
    if tab is not None:
        first, spread_ms, vy0_ms = tab
        print(f"Uncertainty tab: first opening {first:.0f} ms (analysis, figures); "
              f"CG-height σ -> CVS histogram painted: median {statistics.median(spread_ms):.0f} ms, "
              f"p95 {percentile(spread_ms, 0.95):.0f} ms; V_y0 (tab shown) -> k_G band median painted: median "
              f"{statistics.median(vy0_ms):.0f} ms, p95 {percentile(vy0_ms, 0.95):.0f} ms "
              f"({len(spread_ms)} samples each)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
