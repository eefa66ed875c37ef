"""A classroom on one server (one or several worker processes): session build cost, first load, updates/s.

Measured in one run, dashboard against a one-figure Panel app (one slider, one Bokeh line):

(a) session build cost [s of CPU]
    - in-process: ``create_dashboard()`` plus the Bokeh document build
      (``d.__panel__().get_root(Document())``), ``time.process_time()``;
    - server: CPU time of the server process (``psutil``) per new session opened with Bokeh's client
      API (``bokeh.client.pull_session``: websocket, session built, document pulled) and per HTTP
      ``GET /app`` (what a browser's first request costs: the session is built there); the mean of
      ``--sessions`` rounds, each round one session of every server in turn;
(b) first load [s]: headless Chromium (Debian's /usr/bin/chromium via Playwright, a fresh browser
    context per load, so a cold cache) from ``goto`` until the first plot's data source is in the page,
    a canvas is visible and an animation frame has been painted;
(d) with ``--num-procs 2``: server CPU (all workers) per browser-like page load (GET /app, then a
    websocket session with the page's session id) and how often two workers built the session;
(e) where a session's server CPU goes: the dashboard served in this process, N browser-like page loads
    (GET /app, then the page's websocket session); thread time of the server's thread in building the
    document (``Application.initialize_document``: the app code and Panel's Bokeh models) and in
    serialising it for the websocket (``Document.to_json``), with the number of models sent;
(c) updates per second one process sustains: N client sessions (no browsers) each set the V_y0 slider
    (then the mass slider) once per round, each a value no client sent before, rounds ``--gap`` apart
    (longer than the dashboard's TEXT_DELAY_MS, so the deferred table/notes are included); the server's CPU time per processed
    update gives updates/s = 1 / CPU per update.

The dashboard is served by ``python -m dashboards.serving`` (the Host/Origin check included), the
reference app by ``python -m panel serve``. Prints figures and ratios; no asserts.

    python benchmarks/bench_sessions.py [--sessions 4] [--loads 3] [--clients 4] [--rounds 8] [--no-phases]
        [--before DIR] [--no-multi]

``--before DIR`` also serves the dashboard of another checkout (``python -m dashboards.serving`` with
``PYTHONPATH=DIR``, a server process of its own) and measures its (a) server figures, (b) and (c)
in the same run, the first loads interleaved with the others.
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
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # run as a script from a checkout
from dashboards.testing import (free_port, other_checkout, panel_serve_command, stop_server,  # noqa: E402
                                wait_until_serving)

CHROMIUM = os.environ.get("ROLLOVER_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]

ONE_FIGURE_APP = textwrap.dedent('''
    """A one-figure Panel app: one slider drives one Bokeh line (the benchmark's reference)."""
    import panel as pn
    from bokeh.models import ColumnDataSource
    from bokeh.plotting import figure


    def one_figure_app():
        source = ColumnDataSource(dict(x=[0.0, 1.0], y=[0.0, 1.0]), name="trivial:line")
        fig = figure(height=300, width=500, output_backend="canvas")
        fig.line("x", "y", source=source)
        slider = pn.widgets.FloatSlider(label="a [-]", start=0.0, end=60.0, step=0.1, value=15.0,
                                        css_classes=["rv-w-lateral_speed"])
        slider.param.watch(lambda e: setattr(source, "data", dict(x=[0.0, 1.0], y=[0.0, e.new])), "value")
        return pn.Column(slider, pn.pane.Bokeh(fig))


    if __name__.startswith("bokeh"):
        pn.extension()
        one_figure_app().servable()
''')

FIRST_PLOT_JS = """(name) => window.Bokeh && Bokeh.documents.length > 0 &&
  Bokeh.documents[0].get_model_by_name(name) != null"""


def cpu_seconds(proc):
    """User + system CPU time [s] of a process."""
    t = proc.cpu_times()
    return t.user + t.system


def wait_idle(proc, quiet=0.3, timeout=20.0):
    """Wait until ``proc`` has used no CPU for ``quiet`` seconds (pending callbacks done)."""
    deadline = time.monotonic() + timeout
    last = cpu_seconds(proc)
    while time.monotonic() < deadline:
        time.sleep(quiet)
        now = cpu_seconds(proc)
        if now - last < 0.005:
            return
        last = now


def inprocess_build(n, one_figure_app):
    """CPU seconds of building a dashboard / a one-figure app with its Bokeh document, n times each."""
    import panel as pn
    from bokeh.document import Document

    from dashboards import create_dashboard

    pn.extension("katex", notifications=False)

    def dash():
        return create_dashboard().__panel__().get_root(Document())

    def ref():
        return one_figure_app().get_root(Document())

    out = {}
    for name, build in (("dashboard", dash), ("one-figure app", ref)):
        build()  # warm: imports, caches
        times = []
        for _ in range(n):
            t0 = time.process_time()
            build()
            times.append(time.process_time() - t0)
        out[name] = statistics.median(times)
    return out


def client_modules():
    """Import the Panel models so a client can deserialize the documents."""
    import panel  # noqa: F401
    import panel.models.katex  # noqa: F401
    import panel.models.layout  # noqa: F401
    import panel.models.markup  # noqa: F401
    import panel.models.widgets  # noqa: F401


def server_session_cost(servers, n):
    """Server CPU [s] per pull_session (websocket session) and per HTTP GET of the page, for each of
    ``servers`` (name -> (psutil process, url)), the servers taken in turn for each of the ``n`` rounds (a
    slower or faster spell of a shared machine falls on all of them). Returns name -> (pull, GET), each the
    mean over the rounds: ``psutil`` counts CPU in 10 ms ticks, which a median of single sessions keeps
    (0.12 or 0.13 s) and a mean averages out."""
    from bokeh.client import pull_session

    pulls = {name: [] for name in servers}
    gets = {name: [] for name in servers}
    for _ in range(n):
        for name, (proc, url) in servers.items():
            wait_idle(proc)
            c0 = cpu_seconds(proc)
            session = pull_session(url=url)
            wait_idle(proc)
            pulls[name].append(cpu_seconds(proc) - c0)
            session.close()
            wait_idle(proc)
            c0 = cpu_seconds(proc)
            with urllib.request.urlopen(url, timeout=60) as resp:
                resp.read()
            wait_idle(proc)
            gets[name].append(cpu_seconds(proc) - c0)
    return {name: (statistics.mean(pulls[name]), statistics.mean(gets[name])) for name in servers}


class CardValue:
    """A control of a sidebar card (``dashboards.control_card``) seen through Bokeh's client API: setting
    ``value`` patches the card's ``values``, which the server takes through the control's checks."""

    def __init__(self, data, key):
        self.data, self.key = data, key

    @property
    def value(self):
        return self.data.values[self.key]

    @value.setter
    def value(self, v):
        self.data.values = {**self.data.values, self.key: v}


def updates_per_second(proc, url, clients, rounds, gap, slider_classes):
    """Server CPU [s] per processed update and the implied updates/s, for each slider class."""
    from bokeh.client import pull_session

    sessions = [pull_session(url=url) for _ in range(clients)]
    out = {}
    try:
        for cls, values in slider_classes.items():
            sliders = []
            for s in sessions:
                found = [m for m in s.document.models
                         if cls in (getattr(m, "css_classes", None) or []) and hasattr(m, "value")]
                found += [CardValue(m.data, cls[len("rv-w-"):]) for m in s.document.models
                          if isinstance(getattr(getattr(m, "data", None), "values", None), dict)
                          and cls[len("rv-w-"):] in m.data.values]
                sliders.append(found[0] if found else None)
            if None in sliders:
                continue
            wait_idle(proc)
            c0, t0 = cpu_seconds(proc), time.monotonic()
            for r in range(rounds):
                for ci, (s, slider) in enumerate(zip(sessions, sliders)):
                    # a value no client has sent before (a result cached per process must not flatter it)
                    slider.value = values[r % len(values)] * (1 + 1e-3 * (ci + clients * (r // len(values))))
                    s.force_roundtrip()  # sends the change (and reads the server's patches)
                time.sleep(gap)
                for s in sessions:
                    s.force_roundtrip()
            wait_idle(proc)
            cpu = cpu_seconds(proc) - c0
            n = rounds * clients
            out[cls] = dict(cpu_per_update=cpu / n, updates_per_s=n / cpu if cpu > 0 else float("inf"),
                            wall=time.monotonic() - t0)
    finally:
        for s in sessions:
            s.close()
    return out


def page_loads_over_workers(url, parent, n):
    """Browser-like page loads (GET /app, then the page's websocket session) on a ``--num-procs`` server.

    Returns (median CPU [s] summed over the workers per load, fraction of loads whose session was built
    by two workers). Bokeh builds a session on the GET and again on a websocket that lands on another
    worker (that worker has never seen the session id).
    """
    import re

    from bokeh.client import pull_session
    from bokeh.util.token import get_session_id

    workers = parent.children()
    totals, doubles = [], 0
    for _ in range(n):
        for w in workers:
            wait_idle(w)
        c0 = [cpu_seconds(w) for w in workers]
        with urllib.request.urlopen(url, timeout=60) as resp:
            page = resp.read().decode()
        token = re.search(r'"token":\s*"([^"]+)"', page).group(1)
        session = pull_session(session_id=get_session_id(token), url=url)
        for w in workers:
            wait_idle(w)
        deltas = [cpu_seconds(w) - c for w, c in zip(workers, c0)]
        session.close()
        totals.append(sum(deltas))
        doubles += sum(d > 0.4 * max(deltas) for d in deltas) > 1
    return statistics.median(totals), doubles / n


def page_loads_over_workers_single(proc, url, n):
    """The same browser-like page load on a one-process server: (median CPU [s], 0.0)."""
    import re

    from bokeh.client import pull_session
    from bokeh.util.token import get_session_id

    totals = []
    for _ in range(n):
        wait_idle(proc)
        c0 = cpu_seconds(proc)
        with urllib.request.urlopen(url, timeout=60) as resp:
            page = resp.read().decode()
        session = pull_session(session_id=get_session_id(re.search(r'"token":\s*"([^"]+)"', page).group(1)), url=url)
        wait_idle(proc)
        totals.append(cpu_seconds(proc) - c0)
        session.close()
    return statistics.median(totals), 0.0


def server_phases(n):
    """(e): median thread time [s] of the server's thread per page load in building and in serialising
    the session's document, and the number of Bokeh models sent. Runs the dashboard's server in this
    process (its IO loop in the main thread, the client in a thread)."""
    import re
    import threading
    from collections import defaultdict

    from bokeh.application.application import Application
    from bokeh.client import pull_session
    from bokeh.document import Document
    from bokeh.util.token import get_session_id

    from dashboards import create_dashboard
    from dashboards.serving import prepare_for_sessions, serve_dashboard

    spent, models = defaultdict(list), []
    originals = {}

    def timed(owner, name, label):
        orig = originals[(owner, name)] = getattr(owner, name)

        def wrapper(*args, **kwargs):
            t0 = time.thread_time()
            try:
                return orig(*args, **kwargs)
            finally:
                spent[label].append(time.thread_time() - t0)
        setattr(owner, name, wrapper)

    timed(Application, "initialize_document", "build")
    timed(Document, "to_json", "serialise")
    server = serve_dashboard(port=0, start=False)
    prepare_for_sessions(create_dashboard)  # as serve_dashboard(start=True) does in a served process
    url = f"http://127.0.0.1:{server.port}/app"
    failure = []

    def client():
        try:
            client_modules()
            with urllib.request.urlopen(url, timeout=60) as resp:  # warm: imports, caches
                resp.read()
            time.sleep(0.5)
            spent.clear()
            for _ in range(n):
                with urllib.request.urlopen(url, timeout=60) as resp:
                    page = resp.read().decode()
                token = re.search(r'"token":\s*"([^"]+)"', page).group(1)
                session = pull_session(session_id=get_session_id(token), url=url)
                models.append(len(session.document.models))
                time.sleep(0.5)
                session.close()
        except Exception as exc:  # noqa: BLE001 - reported after the loop stops
            failure.append(exc)
        finally:
            server.io_loop.add_callback(server.io_loop.stop)

    threading.Thread(target=client, daemon=True).start()
    try:
        server.io_loop.start()
    finally:
        server.stop()
        for (owner, name), orig in originals.items():
            setattr(owner, name, orig)
    if failure:
        raise failure[0]
    return (statistics.median(spent["build"]), statistics.median(spent["serialise"]),
            statistics.median(models))


def first_loads(urls, loads):
    """Median seconds from goto to the first plot painted, per (name -> (url, source name))."""
    from playwright.sync_api import sync_playwright

    times = {name: [] for name in urls}
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        try:
            for i in range(loads + 1):  # the first round warms the servers' page caches, not counted
                for name, (url, source) in urls.items():
                    context = browser.new_context(viewport={"width": 1400, "height": 1000})
                    page = context.new_page()
                    t0 = time.perf_counter()
                    page.goto(url)
                    page.wait_for_function(FIRST_PLOT_JS, arg=source, timeout=90000)
                    page.locator("canvas").first.wait_for(state="visible", timeout=90000)
                    page.evaluate("() => new Promise(r => requestAnimationFrame(() => setTimeout(r, 0)))")
                    if i:
                        times[name].append(time.perf_counter() - t0)
                    context.close()
        finally:
            browser.close()
    return {name: statistics.median(t) for name, t in times.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sessions", type=int, default=4, help="sessions per build-cost figure (median)")
    ap.add_argument("--loads", type=int, default=3, help="browser first loads per app (median)")
    ap.add_argument("--clients", type=int, default=4, help="client sessions moving sliders")
    ap.add_argument("--rounds", type=int, default=8, help="updates per client and slider")
    ap.add_argument("--gap", type=float, default=0.35, help="seconds between rounds (> TEXT_DELAY_MS)")
    ap.add_argument("--no-browser", action="store_true", help="skip (b)")
    ap.add_argument("--page-loads", type=int, default=6, help="page loads on the --num-procs 2 server (d)")
    ap.add_argument("--no-phases", action="store_true", help="skip (e)")
    ap.add_argument("--no-multi", action="store_true", help="skip (d)")
    ap.add_argument("--before", type=Path, help="a checkout whose dashboard is measured too (same run)")
    args = ap.parse_args(argv)
    import psutil

    t_start = time.monotonic()
    with tempfile.TemporaryDirectory() as tmp:
        ref_file = Path(tmp) / "one_figure.py"
        ref_file.write_text(ONE_FIGURE_APP, encoding="utf-8")
        sys.path.insert(0, tmp)
        from one_figure import one_figure_app

        build = inprocess_build(args.sessions, one_figure_app)

        d_port, r_port = free_port(), free_port()
        d_log, r_log = open(Path(tmp) / "dash.log", "w"), open(Path(tmp) / "ref.log", "w")
        env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
        dash = subprocess.Popen([sys.executable, "-m", "dashboards.serving", "--port", str(d_port)], cwd=ROOT,
                                stdout=d_log, stderr=subprocess.STDOUT, env=env)
        ref = subprocess.Popen(panel_serve_command(ref_file, port=r_port), cwd=tmp, stdout=r_log,
                               stderr=subprocess.STDOUT)
        d_url, r_url = f"http://127.0.0.1:{d_port}/app", f"http://127.0.0.1:{r_port}/one_figure"
        old = b_url = None
        if args.before:
            args.before = other_checkout(args.before)
            b_port = free_port()
            b_url = f"http://127.0.0.1:{b_port}/app"
            b_log = open(Path(tmp) / "before.log", "w")
            old = subprocess.Popen([sys.executable, "-m", "dashboards.serving", "--port", str(b_port)],
                                   cwd=args.before, stdout=b_log, stderr=subprocess.STDOUT,
                                   env=dict(os.environ, PYTHONPATH=str(args.before.resolve())))
        sliders = {"rv-w-lateral_speed": [30.0, 20.0, 25.0, 12.0], "rv-w-mass": [15000.0, 18000.0, 12000.0, 16000.0]}
        try:
            wait_until_serving(d_url, dash, timeout=120)
            wait_until_serving(r_url, ref, timeout=120)
            if old is not None:
                wait_until_serving(b_url, old, timeout=120)
            client_modules()
            d_proc, r_proc = psutil.Process(dash.pid), psutil.Process(ref.pid)
            servers = {"dashboard": (d_proc, d_url), "one-figure app": (r_proc, r_url)}
            if old is not None:
                b_proc = psutil.Process(old.pid)
                servers["dashboard before"] = (b_proc, b_url)
            costs = server_session_cost(servers, args.sessions)
            (d_pull, d_get), (r_pull, r_get) = costs["dashboard"], costs["one-figure app"]
            if old is not None:
                b_pull, b_get = costs["dashboard before"]
            urls = {"dashboard": (d_url, "obstacle_vy0:current"), "one-figure app": (r_url, "trivial:line")}
            if old is not None:
                urls["dashboard before"] = (b_url, "obstacle_vy0:current")
            loads = None if args.no_browser else first_loads(urls, args.loads)
            d_upd = updates_per_second(d_proc, d_url, args.clients, args.rounds, args.gap, sliders)
            b_upd = (updates_per_second(b_proc, b_url, args.clients, args.rounds, args.gap, sliders)
                     if old is not None else {})
            r_upd = updates_per_second(r_proc, r_url, args.clients, args.rounds, args.gap,
                                       {"rv-w-lateral_speed": [30.0, 20.0, 25.0, 12.0]})
            # a browser-like page load on the one-process server, for (d)
            one_load, _ = page_loads_over_workers_single(d_proc, d_url, max(2, args.page_loads // 2))
        finally:
            stop_server(dash)
            stop_server(ref)
            d_log.close()
            r_log.close()
            if old is not None:
                stop_server(old)
                b_log.close()
        multi_load = multi_double = None
        if not args.no_multi:
            m_port = free_port()
            m_url = f"http://127.0.0.1:{m_port}/app"
            with open(Path(tmp) / "multi.log", "w") as m_log:
                multi = subprocess.Popen([sys.executable, "-m", "dashboards.serving", "--port", str(m_port),
                                          "--num-procs", "2"], cwd=ROOT, stdout=m_log, stderr=subprocess.STDOUT,
                                         env=env)
            try:
                wait_until_serving(m_url, multi, timeout=120)
                multi_load, multi_double = page_loads_over_workers(m_url, psutil.Process(multi.pid), args.page_loads)
            finally:
                stop_server(multi)

    print(f"Session cost, dashboard vs one-figure Panel app (in-process: median of {args.sessions}; server: mean "
          f"of {args.sessions}, the servers in turn; CPU seconds)")
    print(f"{'':44s} {'dashboard':>10s} {'one-fig':>10s} {'ratio':>7s}")
    rows = [("in-process build (create + get_root) [s]", build["dashboard"], build["one-figure app"]),
            ("server CPU per pull_session (ws) [s]", d_pull, r_pull),
            ("server CPU per GET /app (page) [s]", d_get, r_get)]
    for label, d, r in rows:
        print(f"{label:44s} {d:10.3f} {r:10.3f} {d / r:7.2f}")
    if args.before:
        for label, b, d, r in (("server CPU per pull_session (ws) [s]", b_pull, d_pull, r_pull),
                               ("server CPU per GET /app (page) [s]", b_get, d_get, r_get)):
            print(f"  before: {label:36s} {b:10.3f} (ratio to one-figure {b / r:.2f}; after / before {d / b:.2f})")
    print(f"  -> sessions/s one process builds (1 / CPU per GET): {1 / d_get:.2f} "
          f"(30 students at once: {30 * d_get:.0f} s of CPU queued; goal <= 0.2 s per session)")
    if loads:
        print(f"First load to first plot painted (headless Chromium, cold context, median of {args.loads}):")
        print(f"  dashboard {loads['dashboard']:.2f} s, one-figure app {loads['one-figure app']:.2f} s, "
              f"ratio {loads['dashboard'] / loads['one-figure app']:.2f}x (goal <= 1.5x)")
        if "dashboard before" in loads:
            print(f"  dashboard before {loads['dashboard before']:.2f} s, ratio "
                  f"{loads['dashboard before'] / loads['one-figure app']:.2f}x")
    print(f"Server CPU per slider update ({args.clients} client sessions x {args.rounds} rounds, "
          f"{args.gap:g} s apart, deferred text included):")
    for cls, res in d_upd.items():
        print(f"  dashboard {cls[5:]:14s} {1000 * res['cpu_per_update']:7.1f} ms/update -> "
              f"{res['updates_per_s']:6.1f} updates/s per process")
    for cls, res in b_upd.items():
        print(f"  before    {cls[5:]:14s} {1000 * res['cpu_per_update']:7.1f} ms/update -> "
              f"{res['updates_per_s']:6.1f} updates/s per process")
    for cls, res in r_upd.items():
        print(f"  one-figure {cls[5:]:13s} {1000 * res['cpu_per_update']:7.1f} ms/update -> "
              f"{res['updates_per_s']:6.1f} updates/s per process")
    print("Browser-like page load (GET /app + its websocket session), server CPU summed over processes:")
    if multi_load is None:
        print(f"  one process {one_load:.3f} s")
    else:
        print(f"  one process {one_load:.3f} s; --num-procs 2: {multi_load:.3f} s (median of {args.page_loads}), "
              f"session built twice in {100 * multi_double:.0f}% of loads")
    if not args.no_phases:
        build_s, serialise_s, n_models = server_phases(max(3, args.sessions))
        print(f"Server thread time per page load (dashboard served in this process, median of {max(3, args.sessions)}):")
        print(f"  building the document {build_s:.3f} s + serialising it for the websocket {serialise_s:.3f} s "
              f"= {build_s + serialise_s:.3f} s; {n_models:.0f} Bokeh models sent")
    print(f"(run took {time.monotonic() - t_start:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
