"""Helpers of the tests, browser tests and benchmarks: start, wait for and stop a local server, poll; the
Host/Origin probes of a served dashboard and the markup/formula payloads of user strings (one copy, used by
the tests and ``benchmarks/security_catalogue.py``).

Nothing here is used by the app itself.
"""
from __future__ import annotations

import base64
import collections
import dataclasses
import http.client
import os
import re
import socket
import subprocess
import sys
import time
import urllib.request
from html.parser import HTMLParser
from pathlib import Path

__all__ = ["other_checkout", "free_port", "panel_serve_command", "wait_until_serving", "stop_server", "wait_for",
           "raw_request",
           "raw_response", "upgrade_headers", "websocket_upgrade", "session_token", "EVIL", "HostProbe", "HOST_PROBES",
           "probe_outcome", "run_host_probes", "autoload_probe", "INJECTION_PAYLOADS", "FORMULA_STARTS",
           "FORMULA_PAYLOADS", "MarkupCensus", "live_elements", "formula_cells", "payload_coach",
           "fleet_rows"]


def other_checkout(root):
    """``root`` (a path), another checkout of the project a benchmark runs with ``PYTHONPATH=root``, once it
    reads its own assets. An editable install of this checkout maps ``rollover.assets`` here, and a checkout
    unpacked with ``git archive`` has no ``rollover/assets``: its server would send this checkout's scripts and
    styles with its own models. Links ``root/rollover/assets`` to ``root/assets`` where missing, and checks."""
    root = Path(root).resolve()
    link = root / "rollover" / "assets"
    if not link.exists() and (root / "assets").is_dir():
        link.symlink_to(Path("..") / "assets")
    found = subprocess.run([sys.executable, "-c", "from rollover.resources import asset_path; "
                            "print(asset_path('presets.json').resolve())"], cwd=root, capture_output=True, text=True,
                           env=dict(os.environ, PYTHONPATH=str(root)), check=True).stdout.strip()
    if not Path(found).is_relative_to(root):
        raise RuntimeError(f"{root} reads its assets from {found}, not its own")
    return root


def free_port():
    """A free TCP port on 127.0.0.1."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def panel_serve_command(*apps, port):
    """``python -m panel serve APPS`` on 127.0.0.1:``port``, accepting websockets from that origin only."""
    return [sys.executable, "-m", "panel", "serve", *map(str, apps), "--port", str(port), "--address", "127.0.0.1",
            f"--allow-websocket-origin=127.0.0.1:{port}"]


def wait_until_serving(url, proc=None, timeout=60.0, describe=lambda: ""):
    """Poll ``url`` until it answers; return the page text.

    Raises ``RuntimeError`` (with ``describe()``, e.g. the server log's tail) when ``proc`` exits or
    ``timeout`` seconds pass first.
    """
    deadline = time.monotonic() + timeout
    while True:
        try:
            with urllib.request.urlopen(url, timeout=5) as resp:
                return resp.read().decode("utf-8", errors="replace")
        except OSError:  # not up yet
            if (proc is not None and proc.poll() is not None) or time.monotonic() > deadline:
                raise RuntimeError(f"no server answered at {url}: {describe()}") from None
            time.sleep(0.3)


def stop_server(proc, timeout=10.0):
    """Terminate ``proc``, killing it if it has not exited after ``timeout`` seconds."""
    proc.terminate()
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def wait_for(cond, message, timeout=15.0):
    """Poll ``cond()`` every 0.1 s until it is true; ``AssertionError(message)`` after ``timeout`` [s]
    (the browser tests' and benchmarks' one wait loop)."""
    end = time.time() + timeout
    while time.time() < end:
        if cond():
            return
        time.sleep(0.1)
    raise AssertionError(message)


def raw_response(port, path, headers, method="GET", timeout=60, limit=100_000):
    """``(status, response headers, text)`` of one request to 127.0.0.1:``port`` with exactly ``headers``
    (see :func:`raw_request`)."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        conn.putrequest(method, path, skip_host=True, skip_accept_encoding=True)
        for key, value in headers.items():
            conn.putheader(key, value)
        conn.endheaders()
        resp = conn.getresponse()
        text = resp.read(limit).decode("utf-8", "replace") if resp.status != 101 else ""
        return resp.status, dict(resp.headers), text
    finally:
        conn.close()


def raw_request(port, path, headers, method="GET", timeout=60, limit=100_000):
    """``(status, text)`` of one request to 127.0.0.1:``port`` with exactly ``headers`` (no Host added,
    so a probe can send any Host or Origin); ``text`` is the first ``limit`` bytes ("" for a websocket
    upgrade, 101)."""
    status, _, text = raw_response(port, path, headers, method, timeout, limit)
    return status, text


def upgrade_headers(host, origin=None, token=None, extra=None):
    """The headers of a browser's websocket upgrade to a Bokeh session (``token``: its session token)."""
    headers = {"Host": host, "Connection": "Upgrade", "Upgrade": "websocket", "Sec-WebSocket-Version": "13",
               "Sec-WebSocket-Key": base64.b64encode(os.urandom(16)).decode()}
    if origin is not None:
        headers["Origin"] = origin
    if token is not None:
        headers["Sec-WebSocket-Protocol"] = f"bokeh, {token}"
    headers.update(extra or {})
    return headers


def websocket_upgrade(port, host, origin=None, token=None, extra=None, path="/app/ws", timeout=60):
    """``(status, text)`` of a websocket upgrade (101 when accepted) with these headers."""
    return raw_request(port, path, upgrade_headers(host, origin, token, extra), timeout=timeout, limit=4096)


def session_token(page):
    """The Bokeh session token in a served page's HTML."""
    return re.search(r'"token":\s*"([^"]+)"', page).group(1)


# ---- the Host/Origin probes of a served dashboard ---------------------------------------------------
#: The foreign host of the probes (a DNS-rebinding page's name).
EVIL = "evil.example"


@dataclasses.dataclass(frozen=True)
class HostProbe:
    """One request a served dashboard gets: ``kind`` "page" (GET /app) or "websocket" (its upgrade);
    ``host``/``origin`` may hold ``EVIL`` and ``PORT``; ``allowed``: whether it must be served."""
    name: str
    kind: str
    host: str
    origin: str | None = None
    extra: tuple = ()
    allowed: bool = False

    def headers(self, port, token=None):
        host, origin = (None if s is None else s.replace("EVIL", EVIL).replace("PORT", str(port))
                        for s in (self.host, self.origin))
        if self.kind == "websocket":
            return upgrade_headers(host, origin, token, dict(self.extra))
        return {"Host": host, **({"Origin": origin} if origin else {}), **dict(self.extra)}


SAME_ORIGIN, NONE_SITE = (("Sec-Fetch-Site", "same-origin"),), (("Sec-Fetch-Site", "none"),)
#: The probes every serving path is tried with: foreign ones must be refused, local ones served.
HOST_PROBES = (
    HostProbe("foreign Host GET", "page", "EVIL:PORT"),
    HostProbe("foreign Host GET, no port", "page", "EVIL"),
    HostProbe("foreign Host GET, localhost.EVIL", "page", "localhost.EVIL:PORT"),
    HostProbe("foreign Host GET, a LAN address", "page", "10.0.0.5:PORT"),
    HostProbe("DNS-rebinding upgrade (Host = Origin = EVIL:PORT)", "websocket", "EVIL:PORT", "http://EVIL:PORT"),
    HostProbe("DNS-rebinding upgrade, Sec-Fetch-Site: same-origin", "websocket", "EVIL:PORT", "http://EVIL:PORT",
              SAME_ORIGIN),
    HostProbe("foreign Origin upgrade, Sec-Fetch-Site: same-origin", "websocket", "localhost:PORT",
              "http://EVIL:PORT", SAME_ORIGIN),
    HostProbe("foreign Origin upgrade, Sec-Fetch-Site: none", "websocket", "localhost:PORT", "http://EVIL:PORT",
              NONE_SITE),
    HostProbe("foreign Origin GET, Sec-Fetch-Site: same-origin", "page", "localhost:PORT", "http://EVIL:PORT",
              SAME_ORIGIN),
    HostProbe("Origin localhost, Host EVIL (upgrade)", "websocket", "EVIL:PORT", "http://localhost:PORT"),
    HostProbe("another local port's page (upgrade)", "websocket", "localhost:PORT", "http://localhost:1"),
    HostProbe("Origin null (upgrade)", "websocket", "localhost:PORT", "null"),
    HostProbe("local page GET", "page", "localhost:PORT", allowed=True),
    HostProbe("Host [::1]:PORT GET", "page", "[::1]:PORT", allowed=True),
    HostProbe("local page's websocket", "websocket", "localhost:PORT", "http://localhost:PORT", allowed=True),
    HostProbe("[::1] page's websocket", "websocket", "[::1]:PORT", "http://[::1]:PORT", allowed=True),
)


def probe_outcome(probe, status):
    """How a served answer to ``probe`` counts: "refused", "served as intended", "served foreign",
    "HTTP 500", "refused local" or "other"."""
    if status >= 500:
        return "HTTP 500"
    served = status in (200, 101)
    if probe.allowed:
        return "served as intended" if served else "refused local"
    if served:
        return "served foreign"
    return "refused" if status in (400, 401, 403) else "other"


def run_host_probes(port, token, probes=HOST_PROBES, timeout=60):
    """``[(probe, status, outcome)]``: every probe sent to the server on ``port`` (``token``: a session
    token of a local page, so a refused upgrade is refused for its headers, not its token)."""
    results = []
    for probe in probes:
        path = "/app/ws" if probe.kind == "websocket" else "/app"
        status, _ = raw_request(port, path, probe.headers(port, token), timeout=timeout,
                                limit=4096)
        results.append((probe, status, probe_outcome(probe, status)))
    return results


def autoload_probe(port, timeout=60):
    """What ``autoload.js`` answers a foreign page embedding it (``Referer`` and ``bokeh-absolute-url``
    naming EVIL, ``Host`` this machine): ``dict(status, allow_origin, token_in_body, reflects_url)``."""
    evil = f"http://{EVIL}:{port}"
    path = ("/app/autoload.js?bokeh-autoload-element=p1&bokeh-app-path=/app"
            f"&bokeh-absolute-url={evil}/app")
    status, headers, text = raw_response(port, path, {"Host": f"localhost:{port}", "Referer": f"{evil}/page"},
                                         timeout=timeout, limit=2_000_000)
    return dict(status=status, allow_origin=headers.get("Access-Control-Allow-Origin"),
                token_in_body='"token":' in text,
                reflects_url=evil in text)


# ---- markup in user-supplied strings ----------------------------------------------------------------
#: Strings a page must show as text: markup, a script, a URL, and a spreadsheet formula.
INJECTION_PAYLOADS = ('<script>window.__xss=1</script>', '<img src=x onerror="window.__xss=1">',
                      '"><svg onload=window.__xss=1>', "'><svg/onload=window.__xss=1>", 'javascript:window.__xss=1',
                      "</script><script>window.__xss=1</script>",
                      "=HYPERLINK(\"http://evil.example/?\"&A1,\"click\")")
#: What a spreadsheet runs: a cell starting with one of these (OWASP's CSV injection rule).
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
#: A name of each formula start, for the CSV probe.
FORMULA_PAYLOADS = ('=HYPERLINK("http://evil.example/?"&A1,"click")', "+1+cmd|' /C calc'!A0", "-2+3",
                    "@SUM(1+1)*cmd|' /C calc'!A0", "\t=1+1", "\r=1+1")


class MarkupCensus(HTMLParser):
    """Counts of an HTML text's elements (tag, sorted attribute names), its ``on*`` handlers and its
    ``javascript:`` URLs."""

    def __init__(self, text=None):
        super().__init__(convert_charrefs=True)
        self.elements = collections.Counter()
        self.handlers, self.urls = [], []
        if text is not None:
            self.feed(text)
            self.close()

    def handle_starttag(self, tag, attrs):
        self.elements[(tag, tuple(sorted(name for name, _ in attrs)))] += 1
        for name, value in attrs:
            if name.startswith("on"):
                self.handlers.append((tag, name, value))
            if name in ("href", "src", "action", "formaction", "srcdoc") and (value or "").strip().lower().startswith(
                    "javascript:"):
                self.urls.append((tag, name, value))

    handle_startendtag = handle_starttag


def live_elements(render, payloads=INJECTION_PAYLOADS):
    """What ``render(strings)`` makes live when given ``payloads`` instead of plain strings: a list of
    extra elements, ``on*`` handlers and ``javascript:`` URLs (empty when every string stays text)."""
    plain = MarkupCensus(render([f"plain text {i}" for i in range(len(payloads))]))
    payload = MarkupCensus(render(list(payloads)))
    return list((payload.elements - plain.elements).items()) + payload.handlers + payload.urls


def formula_cells(csv_text):
    """The cells of a CSV text that a spreadsheet would run as a formula."""
    import csv
    import io

    return [cell for row in csv.reader(io.StringIO(csv_text, newline="")) for cell in row
            if cell.startswith(FORMULA_STARTS)]


def payload_coach(strings):
    """The paper's coach with ``strings[0]`` as its name, ``strings[1]`` its source, ``strings[2]`` a note."""
    from rollover import Coach

    return Coach.paper(name=strings[0], source=strings[1],
                       assumptions={"body_height": strings[2]} if strings[2] else {})


def fleet_rows(strings):
    """Screen input rows named ``strings``, plus a bad row whose mass is ``strings[1]`` (its status echoes it)."""
    rows = [dict(name=text, mass=12000.0, track=2.0, cg_height=1.1, body_height=3.2, k1=0.4) for text in strings]
    rows.append(dict(name=strings[0], mass=strings[1], track=2.0, cg_height=1.1, body_height=3.2, k1=0.4))
    return rows
