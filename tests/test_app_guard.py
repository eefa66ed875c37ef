"""``panel serve app.py`` (the command the README and the user's card name) refuses what ``rollover serve``
refuses: a foreign Host, a DNS-rebinding websocket (Host = Origin = evil.example:PORT), a foreign Origin that
claims ``Sec-Fetch-Site: same-origin``/``none``, and Origin localhost with Host evil; it serves IPv6 localhost.

The servers bind 127.0.0.1 (the probes do not depend on the bound interface: they are about the headers).
Requests are sent with :mod:`http.client` so every header is exactly what the test says.
"""
from __future__ import annotations

import re
import socket
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from dashboards.app_guard import request_refusal
from dashboards.testing import (EVIL, free_port, raw_request, run_host_probes, session_token,
                                stop_server, websocket_upgrade)

ROOT = Path(__file__).resolve().parent.parent


def _request(port, path, headers):
    return raw_request(port, path, headers)


def _upgrade(port, host, origin, token, extra=None):
    return websocket_upgrade(port, host, origin, token, extra)[0]


def _title(page):
    match = re.search(r"<title>([^<]*)</title>", page)
    return match.group(1) if match else ""


def _panel_serve(log):
    """``panel serve app.py --port P`` (on 127.0.0.1), waited for by TCP connect only: no request is sent."""
    port = free_port()
    out = open(log, "w")
    proc = subprocess.Popen([sys.executable, "-m", "panel", "serve", "app.py", "--port", str(port),
                             "--address", "127.0.0.1"], cwd=ROOT, stdout=out, stderr=subprocess.STDOUT)
    out.close()
    for _ in range(300):  # 300 x 0.3 s at most
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return proc, port
        except OSError:
            if proc.poll() is not None:
                break
            time.sleep(0.3)
    stop_server(proc)
    raise RuntimeError(f"panel serve did not start: {Path(log).read_text()[-3000:]}")


@pytest.fixture(scope="module")
def panel_server(tmp_path_factory):
    """A ``panel serve app.py`` whose first session (a local page) has been built."""
    proc, port = _panel_serve(tmp_path_factory.mktemp("panel") / "panel.log")
    try:
        status, page = _request(port, "/app", {"Host": f"localhost:{port}"})
        assert status == 200 and _title(page) == "Coach tripped rollover", (status, page[:500])
        yield SimpleNamespace(port=port, token=session_token(page))
    finally:
        stop_server(proc)


def test_the_first_request_of_a_process_if_foreign_gets_no_dashboard(tmp_path):
    """Before any session, Panel has nothing of ours to run but the app: it builds a refusal, not the dashboard."""
    log = tmp_path / "panel.log"
    proc, port = _panel_serve(log)
    try:
        status, page = _request(port, "/app", {"Host": f"{EVIL}:{port}"})
        assert status in (200, 403) and "refused" in _title(page).lower(), (status, page[:500])
        status, page = _request(port, "/app", {"Host": f"localhost:{port}"})
        assert status == 200 and _title(page) == "Coach tripped rollover"
        status, page = _request(port, "/app", {"Host": f"{EVIL}:{port}"})  # now refused before any session
        assert status == 403 and "refused" in page
    finally:
        stop_server(proc)
    assert "refused a session: Host" in log.read_text()


TUNED_SCRIPT = """
import json
from types import SimpleNamespace
from bokeh.document import Document
from bokeh.settings import settings
from panel.io.state import set_curdoc
import dashboards
from dashboards import bokeh_defaults
from dashboards.app_guard import servable_app

dashboards.create_dashboard = lambda: SimpleNamespace(servable=lambda title: None)  # the tuning alone

request = SimpleNamespace(headers={"Host": "localhost:5006"}, remote_ip="127.0.0.1", uri="/app", arguments={},
                          _request=SimpleNamespace(headers={"Host": "localhost:5006"}))
context = SimpleNamespace(request=request)
seen = [[bokeh_defaults.installed(), settings.perform_document_validation()]]
for _ in range(2):
    doc = Document()
    doc._session_context = lambda: context
    with set_curdoc(doc):
        servable_app(title="t")
    seen.append([bokeh_defaults.installed(), settings.perform_document_validation()])
print(json.dumps(seen))
"""


def test_panel_serve_app_py_builds_sessions_as_cheaply_as_rollover_serve():
    """app.py's first served session tunes the process like ``rollover serve`` does
    (dashboards.serving.tune_serving_process): Bokeh's defaults cache on, the per-session document
    validation off; a script or a notebook importing the package is left as it is."""
    import json

    out = subprocess.run([sys.executable, "-c", TUNED_SCRIPT], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    seen = json.loads(out.stdout.strip().splitlines()[-1])
    assert seen == [[False, True], [True, False], [True, False]]


def test_a_foreign_host_gets_403(panel_server):
    port = panel_server.port
    for host in (f"{EVIL}:{port}", EVIL, f"localhost.{EVIL}:{port}", f"10.0.0.5:{port}"):
        status, page = _request(port, "/app", {"Host": host})
        assert status == 403 and "refused" in page, host
        assert "DNS rebinding" in page


def test_every_host_probe_is_refused_or_served_as_intended(panel_server):
    """The probes of every serving path (dashboards.testing.HOST_PROBES): a foreign Host, a DNS-rebinding
    upgrade (Host = Origin = evil), a foreign Origin claiming Sec-Fetch-Site same-origin/none, Origin
    localhost with Host evil: 403, never 101; the local page, [::1] and their websockets: served."""
    results = run_host_probes(panel_server.port, panel_server.token)
    assert all(outcome in ("refused", "served as intended") for _, _, outcome in results), \
        [(p.name, status, outcome) for p, status, outcome in results]
    assert {outcome for _, _, outcome in results} == {"refused", "served as intended"}


def test_the_local_page_and_ipv6_localhost_are_served(panel_server):
    port = panel_server.port
    assert _upgrade(port, f"localhost:{port}", f"http://localhost:{port}", panel_server.token) == 101
    status, page = _request(port, "/app", {"Host": f"[::1]:{port}"})
    assert status == 200 and _title(page) == "Coach tripped rollover"
    assert _upgrade(port, f"[::1]:{port}", f"http://[::1]:{port}", session_token(page)) == 101


def _fake_request(headers, arrived=None, client="127.0.0.1"):
    return SimpleNamespace(headers=headers, remote_ip=client,
                           _request=SimpleNamespace(headers=arrived if arrived is not None else headers))


@pytest.mark.parametrize("request_, allowed, refused", [
    (_fake_request({"Host": "localhost:5006"}), (), None),
    (_fake_request({"Host": "[::1]:5006", "Origin": "http://[::1]:5006"}), (), None),
    (_fake_request({"Host": "localhost:5006"}, client="::ffff:127.0.0.1"), (), None),
    # panel serve listens on every interface: a client on another machine is refused unless hosts are named
    (_fake_request({"Host": "localhost:5006"}, client="192.168.1.7"), (), "not this machine"),
    (_fake_request({"Host": "lab-pc.local:5006"}, client="192.168.1.7"), ("lab-pc.local",), None),
    (_fake_request({"Host": "lab-pc.local:5006"}), (), "not an allowed name"),
    # a session token's headers are forged: the websocket's own headers are checked too
    (_fake_request({"Host": "localhost:5006"}, arrived={"Host": "evil.example:5006"}), (), "not an allowed name"),
    (_fake_request({"Host": "localhost:5006"}, arrived={"Host": "localhost:5006", "Origin": "http://evil.example:5006"}),
     (), "is not this server"),
])
def test_request_refusal_rules(request_, allowed, refused):
    reason = request_refusal(request_, allowed)
    assert (reason is None) if refused is None else (refused in (reason or "")), reason


def test_allowed_hosts_come_from_the_environment(monkeypatch):
    from dashboards.app_guard import ALLOW_HOSTS_ENV, allowed_hosts

    monkeypatch.setenv(ALLOW_HOSTS_ENV, "192.168.1.20, lab-pc.local")
    monkeypatch.setenv("BOKEH_ALLOW_WS_ORIGIN", "class.example.org:443,*:5006")
    assert allowed_hosts() == ["192.168.1.20", "lab-pc.local", "class.example.org:443"]
