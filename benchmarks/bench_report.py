"""Time the default HTML report: its export, its size, and its first plot painted from file:// in headless
Chromium (Debian's /usr/bin/chromium through Playwright). Targets: ≤ 3 s, ≤ 5 MB, first plot ≤ 3 s.

With ``--baseline DIR`` (another checkout, e.g. an older commit unpacked with ``git archive``) the report of
that checkout is written too (in a subprocess with that checkout first on the path) and both are opened
in interleaved rounds, so the ratio holds under the machine's load. "First plot" is the first Bokeh root
view other than the notifications that has finished rendering. Asserts nothing.

    python benchmarks/bench_report.py [--baseline /tmp/old-checkout] [--rounds 3]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from dashboards.testing import other_checkout  # noqa: E402
CHROMIUM = os.environ.get("ROLLOVER_CHROMIUM", "/usr/bin/chromium")
WRITE = ("import sys, time; from dashboards.report import report_html; from rollover import Scenario; "
         "t0 = time.perf_counter(); text = report_html(Scenario()); t1 = time.perf_counter(); "
         "open(sys.argv[1], 'w', encoding='utf-8').write(text); print(t1 - t0)")
FIRST_PLOT_JS = """() => { if (!window.Bokeh || !Bokeh.index) return false;
  for (const v of Bokeh.index) { if (v.model.type != "Notifications" && v.has_finished()) return true; }
  return false; }"""
DRAWING_JS = ("(() => { const s = document.querySelector('#first-screen svg[role=img]');"
              " return s != null && s.getBoundingClientRect().width > 0; })()")


def export(root, path):
    """Write the default report of checkout ``root`` to ``path``; the cold export time [s] (with imports)."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", WRITE, str(path)], cwd=root, env=dict(os.environ, PYTHONPATH=str(root)),
                   check=True, stdout=subprocess.PIPE)
    return time.perf_counter() - t0


def first_plot(browser, path):
    """Seconds from navigation to the first plot painted (a fresh page, file://): the first screen's drawing
    (SVG) when the report has one, else the first Bokeh root; and to the first Bokeh figure after a jump to the
    figures (built as they come near the viewport)."""
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    try:
        t0 = time.perf_counter()
        page.goto(path.as_uri(), wait_until="commit")
        page.wait_for_function(f"() => {DRAWING_JS} || ({FIRST_PLOT_JS})()", timeout=180000, polling=20)
        first = time.perf_counter() - t0
        page.wait_for_function("() => document.getElementById('figures') != null")
        page.evaluate("() => document.getElementById('figures').scrollIntoView()")
        page.wait_for_function(FIRST_PLOT_JS, timeout=180000, polling=20)
        return first, time.perf_counter() - t0
    finally:
        page.close()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    roots = {"this checkout": ROOT} if args.baseline is None else {"baseline": other_checkout(args.baseline),
                                                                   "this checkout": ROOT}
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        paths = {name: Path(tmp) / f"report-{i}.html" for i, name in enumerate(roots)}
        cold = {name: export(root, paths[name]) for name, root in roots.items()}
        times = {name: [] for name in roots}
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True,
                                         args=["--no-sandbox", "--disable-gpu", "--no-first-run"])
            try:
                for _ in range(args.rounds):
                    for name in roots:
                        times[name].append(first_plot(browser, paths[name]))
            finally:
                browser.close()
        print(f"default report, {args.rounds} interleaved rounds (first plot from file://, headless Chromium)")
        ref = [statistics.median(t) for t in zip(*times[next(iter(roots))])]
        for name in roots:
            first, chart = (statistics.median(t) for t in zip(*times[name]))
            print(f"  {name:14s} size {paths[name].stat().st_size / 1e6:5.2f} MB; cold export {cold[name]:5.2f} s; "
                  f"first plot median {first:5.2f} s (ratio {first / ref[0]:.2f}); first Bokeh figure after a jump "
                  f"to the figures {chart:5.2f} s (ratio {chart / ref[1]:.2f})")


if __name__ == "__main__":
    main()
