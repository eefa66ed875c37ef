"""Server CPU per browser-like session counted to idle, every unused session discarded: what one more
student opening the page costs a server process in all (the page's GET, its websocket session with the
document, and the server discarding the session afterwards).

Serves the dashboard (``python -m dashboards.serving``), the one-figure Panel app of ``bench_sessions.py``
and, with ``--before DIR``, another checkout's dashboard, each in a process of its own; opens ``--sessions``
sessions on each in turn (GET /app, then a Bokeh client session with the page's session id, closed at once),
waits until the servers have discarded them (Bokeh checks every 17 s), and divides each server's CPU
(``psutil``) by the number of sessions, less the CPU the same server spends idle over the same span
(measured before). Prints seconds per session and the ratios; asserts nothing.

    python benchmarks/bench_session_total.py [--sessions 12] [--before DIR]
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_sessions import ONE_FIGURE_APP, client_modules, cpu_seconds  # noqa: E402
from dashboards.testing import (free_port, other_checkout, panel_serve_command, stop_server,  # noqa: E402
                                wait_until_serving)

IDLE_S, DISCARD_S = 45.0, 40.0


def open_session(url):
    """One browser-like session: the page, then its websocket session (the page's session id), closed."""
    from bokeh.client import pull_session
    from bokeh.util.token import get_session_id

    page = urllib.request.urlopen(url, timeout=60).read().decode()
    token = re.search(r'"token":\s*"([^"]+)"', page).group(1)
    pull_session(session_id=get_session_id(token), url=url).close()


def main(argv=None):
    import psutil

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sessions", type=int, default=12, help="sessions per server")
    ap.add_argument("--before", type=Path, help="another checkout whose dashboard is measured too")
    args = ap.parse_args(argv)
    client_modules()
    import dashboards.dashboard  # noqa: F401 - the client deserialises the page's own component models

    procs, urls = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        ref = Path(tmp) / "one_figure.py"
        ref.write_text(ONE_FIGURE_APP, encoding="utf-8")
        try:
            roots = {"dashboard": ROOT}
            if args.before:
                roots["dashboard before"] = other_checkout(args.before)
            for name, root in roots.items():
                port = free_port()
                procs[name] = subprocess.Popen([sys.executable, "-m", "dashboards.serving", "--port", str(port)],
                                               cwd=root, env=dict(os.environ, PYTHONPATH=str(root)),
                                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                urls[name] = f"http://127.0.0.1:{port}/app"
            port = free_port()
            procs["one-figure app"] = subprocess.Popen(panel_serve_command(ref, port=port), cwd=tmp,
                                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            urls["one-figure app"] = f"http://127.0.0.1:{port}/one_figure"
            for name, url in urls.items():
                wait_until_serving(url, procs[name], timeout=120)
                for _ in range(3):  # warm: imports, caches
                    open_session(url)
            ps = {name: psutil.Process(p.pid) for name, p in procs.items()}
            time.sleep(DISCARD_S)
            start = {name: cpu_seconds(p) for name, p in ps.items()}
            time.sleep(IDLE_S)
            idle_rate = {name: (cpu_seconds(p) - start[name]) / IDLE_S for name, p in ps.items()}
            start, t0 = {name: cpu_seconds(p) for name, p in ps.items()}, time.monotonic()
            for _ in range(args.sessions):
                for url in urls.values():
                    open_session(url)
                    time.sleep(0.4)
            time.sleep(DISCARD_S)
            span = time.monotonic() - t0
            per = {name: (cpu_seconds(p) - start[name] - idle_rate[name] * span) / args.sessions
                   for name, p in ps.items()}
        finally:
            for p in procs.values():
                stop_server(p)
    ref_s = per["one-figure app"]
    print(f"server CPU per browser-like session, counted to idle ({args.sessions} sessions each, interleaved; "
          f"load {os.getloadavg()[0]:.2f})")
    for name, s in per.items():
        print(f"  {name:18s} {s:6.3f} s  ({s / ref_s:4.2f}x the one-figure app)")
    if args.before:
        print(f"  after / before: {per['dashboard'] / per['dashboard before']:.2f}")


if __name__ == "__main__":
    main()
