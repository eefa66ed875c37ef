"""Exposure and several worker processes: the served dashboard listens on 127.0.0.1 and refuses requests whose
Host header or Origin is not this server (DNS rebinding), before any page or websocket handler runs.

Requests are sent with :mod:`http.client` so every header is exactly what the test says.
"""
from __future__ import annotations

import os
import shlex
import socket
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from dashboards.serving import PID_HEADER, PID_HEADER_ENV, HostCheck, check_num_procs
from dashboards.testing import (free_port, raw_request, raw_response, run_host_probes, session_token, stop_server,
                                upgrade_headers, wait_until_serving, websocket_upgrade)

ROOT = Path(__file__).resolve().parent.parent
RUN_APP = ROOT / "scripts" / "run-app.sh"
EVIL = "evil.example.com"


def _request(port, path, headers, method="GET"):
    return raw_request(port, path, headers, method, timeout=20, limit=4096)


def _upgrade(port, host, origin=None, token=None, extra=None):
    return websocket_upgrade(port, host, origin, token, extra, timeout=20)


def _start(args, log):
    port = free_port()
    argv = [a.replace("PORT", str(port)) for a in args]
    out = open(log, "w")
    proc = subprocess.Popen([sys.executable, "-m", "dashboards.serving", *argv], cwd=ROOT, stdout=out,
                            stderr=subprocess.STDOUT)
    out.close()
    wait_until_serving(f"http://127.0.0.1:{port}/app", proc, timeout=90, describe=lambda: Path(log).read_text()[-3000:])
    return proc, port


def _run_app_args():
    """The arguments scripts/run-app.sh gives ``python -m dashboards.serving`` by default (no env vars)."""
    lines = [line.strip() for line in RUN_APP.read_text(encoding="utf-8").splitlines()
             if line.strip().startswith("exec ")]
    default = lines[-1]  # the last exec is the default path; the one before needs ROLLOVER_ALLOW_HOSTS
    words = shlex.split(default.replace('"$PORT"', "PORT").replace('"$@"', "").replace('"$VENV/bin/python"', ".venv/bin/python"))
    assert words[:4] == ["exec", ".venv/bin/python", "-m", "dashboards.serving"], default
    return words[4:]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """The dashboard started exactly as scripts/run-app.sh starts it by default."""
    proc, port = _start(_run_app_args(), tmp_path_factory.mktemp("serve") / "serve.log")
    yield port
    stop_server(proc)


@pytest.fixture(scope="module")
def token(server):
    """A valid Bokeh session token (from one page load), so refusals cannot come from a bad token."""
    status, page = _request(server, "/app", {"Host": f"localhost:{server}"})
    assert status == 200
    return session_token(page)


def test_every_host_probe_is_refused_or_served_as_intended(server, token):
    """The probes every serving path gets (dashboards.testing.HOST_PROBES, also the security catalogue's)."""
    results = run_host_probes(server, token, timeout=20)
    assert all(outcome in ("refused", "served as intended") for _, _, outcome in results), \
        [(p.name, status, outcome) for p, status, outcome in results]


def test_run_script_binds_loopback_by_default():
    assert subprocess.run(["bash", "-n", str(RUN_APP)]).returncode == 0
    args = _run_app_args()
    assert args[args.index("--address") + 1] == "127.0.0.1"
    assert "--allow-host" not in args and "0.0.0.0" not in args


def test_localhost_requests_are_served(server, token):
    for host in (f"localhost:{server}", f"127.0.0.1:{server}", f"LOCALHOST:{server}"):
        status, page = _request(server, "/app", {"Host": host})
        assert status == 200 and "bokeh" in page.lower(), host
    status, _ = _request(server, "/static/js/bokeh.min.js", {"Host": f"localhost:{server}"})
    assert status == 200
    # a page's own websocket (same origin, Bokeh's session token) is upgraded
    assert _upgrade(server, f"localhost:{server}", origin=f"http://localhost:{server}", token=token)[0] == 101


def test_ipv6_localhost_is_served(server):
    """A page opened as http://[::1]:PORT/app (allowed by the check) gets the dashboard, not a 500."""
    status, page = _request(server, "/app", {"Host": f"[::1]:{server}"})
    assert status == 200 and "<title>Coach tripped rollover</title>" in page, page[:2000]
    assert _upgrade(server, f"[::1]:{server}", origin=f"http://[::1]:{server}", token=session_token(page))[0] == 101


@pytest.mark.parametrize("host", [f"{EVIL}:PORT", EVIL, "localhost.evil.example.com:PORT",
                                  "127.0.0.1.evil.example.com:PORT", "10.0.0.5:PORT", ""])
def test_foreign_host_is_refused(server, host):
    host = host.replace("PORT", str(server))
    status, body = _request(server, "/app", {"Host": host})
    assert status == 403 and "not an allowed name" in body
    assert _request(server, "/static/js/bokeh.min.js", {"Host": host})[0] == 403


def test_dns_rebinding_upgrade_is_refused(server, token):
    """What a browser sends after evil.example.com re-resolves to 127.0.0.1: no 101."""
    host = f"{EVIL}:{server}"
    status, body = _upgrade(server, host, origin=f"http://{host}", token=token)
    assert status == 403 and "not an allowed name" in body


@pytest.mark.parametrize("origin", [f"http://{EVIL}:PORT", "http://localhost:1", "null", "file://",
                                    "ftp://localhost:PORT"])
def test_foreign_origin_is_refused_even_if_it_claims_same_origin(server, token, origin):
    origin = origin.replace("PORT", str(server))
    host = f"localhost:{server}"
    extra = {"Sec-Fetch-Site": "same-origin"}
    for status, body in (_upgrade(server, host, origin=origin, token=token, extra=extra),
                         _request(server, "/app", {"Host": host, "Origin": origin, **extra})):
        assert status == 403 and "is not this server" in body


def test_server_listens_on_loopback_only(server):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        try:
            probe.connect(("10.255.255.255", 1))  # no packet is sent: this only picks the outgoing interface
            lan_ip = probe.getsockname()[0]
        except OSError:
            lan_ip = None
    if not lan_ip or lan_ip.startswith("127."):
        pytest.skip("this machine has no non-loopback IPv4 address to probe")
    with pytest.raises(OSError):
        socket.create_connection((lan_ip, server), timeout=3).close()


@pytest.mark.parametrize("headers, allowed", [
    ({"Host": "localhost:5006"}, True),
    ({"Host": "127.0.0.1:5006", "Origin": "http://127.0.0.1:5006"}, True),
    ({"Host": "[::1]:5006", "Origin": "http://[::1]:5006"}, True),
    ({"Host": "127.0.0.2:5006"}, True),                      # all of 127/8 is loopback
    ({"Host": "lab-pc.local:5006", "Origin": "http://lab-pc.local:5006"}, True),   # named on purpose
    ({"Host": "localhost:5006", "Origin": "http://lab-pc.local:5006"}, True),
    ({"Host": "192.168.1.20:5006"}, False),
    ({"Host": "localhost:5006", "Origin": "http://localhost:5007"}, False),
    ({"Host": "localhost:5006", "Origin": "https://localhost"}, False),
    ({"Host": "localhost:notaport"}, False),
    ({}, False),
    # behind a reverse proxy on https://class.example.org (allowed as "class.example.org:443")
    ({"Host": "class.example.org", "Origin": "https://class.example.org"}, True),
    ({"Host": "class.example.org", "Origin": "https://class.example.org:443"}, True),
    ({"Host": "class.example.org", "Origin": "http://class.example.org"}, False),      # port 80 not named
    ({"Host": "class.example.org", "Origin": "https://class.example.org:8443"}, False),
    ({"Host": "localhost:5006", "Origin": "https://lab-pc.local"}, False),             # no port named for it
])
def test_host_check_rules(headers, allowed):
    check = HostCheck(5006, allowed_hosts=("lab-pc.local", "class.example.org:443"))
    assert (check.refusal(headers) is None) is allowed, check.refusal(headers)


# ---- several worker processes --------------------------------------------------------------------
def _pid(headers):
    return int(headers[PID_HEADER]) if headers.get(PID_HEADER) else None


def _get(port, host, path="/app", extra=None):
    """(status, worker PID from the test-only header, body) of one GET."""
    status, headers, body = raw_response(port, path, {"Host": host, **(extra or {})})
    return status, _pid(headers), body


def _concurrently(calls):
    with ThreadPoolExecutor(max_workers=len(calls)) as pool:
        return list(pool.map(lambda c: c(), calls))


@pytest.fixture(scope="module")
def workers(tmp_path_factory):
    """``python -m dashboards.serving --num-procs 2`` on 127.0.0.1, naming its worker in a test-only header."""
    log = tmp_path_factory.mktemp("serve2") / "serve.log"
    port = free_port()
    env = dict(os.environ, **{PID_HEADER_ENV: "1"})
    with open(log, "w") as out:
        proc = subprocess.Popen([sys.executable, "-m", "dashboards.serving", "--port", str(port),
                                 "--address", "127.0.0.1", "--num-procs", "2"], cwd=ROOT, stdout=out,
                                stderr=subprocess.STDOUT, env=env)
    wait_until_serving(f"http://127.0.0.1:{port}/app", proc, timeout=90, describe=lambda: log.read_text()[-3000:])
    info = dict(proc=proc, port=port, pids=set())
    yield info
    stop_server(proc)


def test_sessions_are_spread_over_the_workers(workers):
    """Pages opened at once are built by more than one worker, none of them the parent; every page's
    own websocket is upgraded (101) by whichever worker takes it."""
    port, proc = workers["port"], workers["proc"]
    host = f"localhost:{port}"
    results = []
    for _ in range(5):  # a busy worker (building a session) leaves the next connection to the other one
        results += _concurrently([lambda: _get(port, host)] * 4)
        if len({pid for _, pid, _ in results}) >= 2:
            break
    assert all(status == 200 and "bokeh" in page.lower() for status, _, page in results)
    pids = {pid for _, pid, _ in results}
    assert len(pids) == 2 and proc.pid not in pids and None not in pids, pids
    workers["pids"] = pids
    for _, _, page in results[:4]:
        assert _upgrade(port, host, origin=f"http://{host}", token=session_token(page))[0] == 101


def test_every_worker_refuses_a_foreign_host(workers):
    port = workers["port"]
    host, evil = f"localhost:{port}", f"{EVIL}:{port}"
    refused_by, statuses = set(), []
    for _ in range(8):
        # two page builds keep the workers busy in turn, so the foreign requests meet both of them
        out = _concurrently([lambda: _get(port, host)] * 2 + [lambda: _get(port, evil)] * 4
                            + [lambda: _get(port, host, "/app/ws", upgrade_headers(host, origin=f"http://{evil}"))] * 2)
        for status, pid, body in out[2:]:
            statuses.append((status, "not an allowed name" in body or "is not this server" in body))
            refused_by.add(pid)
        if len(refused_by) >= 2:
            break
    assert all(s == (403, True) for s in statuses), statuses
    assert len(refused_by) == 2 and None not in refused_by, refused_by


def test_workers_stop_with_the_parent(workers):
    """Terminating the parent (what stop_server, systemd or a supervisor does) ends every worker."""
    pids = workers["pids"] or {pid for _, pid, _ in _concurrently([lambda: _get(workers["port"], f"localhost:{workers['port']}")] * 4)}
    assert pids
    stop_server(workers["proc"])
    deadline = time.monotonic() + 15
    alive = set(pids)
    while alive and time.monotonic() < deadline:
        for pid in list(alive):
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                alive.discard(pid)
        time.sleep(0.2)
    assert not alive, f"workers still running after the parent stopped: {alive}"


@pytest.mark.parametrize("value, error", [(-1, ValueError), (1.5, TypeError), (True, TypeError), ("2", TypeError)])
def test_num_procs_must_be_a_count(value, error):
    with pytest.raises(error, match="num_procs"):
        check_num_procs(value)


def test_num_procs_refuses_show_and_no_start():
    assert check_num_procs(2) == 2 and check_num_procs(0) == 0 and check_num_procs(1, show=True, start=False) == 1
    with pytest.raises(ValueError, match="show"):
        check_num_procs(2, show=True)
    with pytest.raises(ValueError, match="start"):
        check_num_procs(2, start=False)


def test_host_check_rejects_malformed_entries():
    with pytest.raises(ValueError, match="allowed host"):
        HostCheck(5006, allowed_hosts=(":443",))


def test_cli_rejects_bad_num_procs():
    for args in (["--num-procs", "-1"], ["--num-procs", "2", "--show"]):
        res = subprocess.run([sys.executable, "-m", "dashboards.serving", "--port", "1", *args], cwd=ROOT,
                             capture_output=True, text=True, timeout=60)
        assert res.returncode == 2 and "num_procs" in res.stderr, res.stderr


def test_behind_a_reverse_proxy_on_https(tmp_path):
    """``--allow-host class.example.org:443 --use-xheaders``: what nginx forwards for a page on
    https://class.example.org (Host without port, Origin without port) is served and upgraded, by our
    check and by Bokeh's own websocket origin check; any other origin port is still refused."""
    proc, port = _start(["--port", "PORT", "--address", "127.0.0.1", "--allow-host", "class.example.org:443",
                         "--use-xheaders"], tmp_path / "proxy.log")
    try:
        fwd = {"X-Forwarded-For": "192.0.2.7", "X-Forwarded-Proto": "https", "X-Real-Ip": "192.0.2.7"}
        status, page = _request(port, "/app", {"Host": "class.example.org", **fwd})
        assert status == 200
        token = session_token(page)
        assert _upgrade(port, "class.example.org", origin="https://class.example.org", token=token, extra=fwd)[0] == 101
        status, body = _upgrade(port, "class.example.org", origin="https://class.example.org:8443", token=token,
                                extra=fwd)
        assert status == 403 and "is not this server" in body
        assert _request(port, "/app", {"Host": f"{EVIL}", **fwd})[0] == 403
    finally:
        stop_server(proc)


_PREPARED_SCRIPT = """
import gc, json, sys
sys.path.insert(0, sys.argv[1])
from tornado.platform.asyncio import BaseAsyncIOLoop
from dashboards import bokeh_defaults, serving

BaseAsyncIOLoop.start = lambda self: None  # return instead of serving: what would the sessions find?
default = gc.get_threshold()
serving.serve_dashboard(port=0, start=sys.argv[2] == "1")
print(json.dumps(dict(default=default, threshold=gc.get_threshold(), frozen=gc.get_freeze_count(),
                      defaults_cached=bokeh_defaults.installed(), supported=bokeh_defaults.supported())))
"""


@pytest.mark.parametrize("start, env, tuned", [(True, {}, True), (False, {}, False),
                                               (True, {"ROLLOVER_GC_TUNING": "0"}, False)])
def test_a_serving_process_is_prepared_for_sessions(start, env, tuned):
    """The process that serves (``start=True``: the CLI, the run script) warms up,
    freezes what is alive at startup out of the collector's way and raises the young-generation
    threshold; ``start=False`` (tests, benchmarks in their own process) leaves the collector alone.
    Both cache Bokeh's property defaults (tests/test_bokeh_defaults.py)."""
    import json

    from dashboards.serving import GC_THRESHOLDS

    run = subprocess.run([sys.executable, "-c", _PREPARED_SCRIPT, str(ROOT), "1" if start else "0"], cwd=ROOT,
                         env=dict(os.environ, PYTHONPATH=str(ROOT), **env), capture_output=True, text=True,
                         timeout=180)
    assert run.returncode == 0, run.stderr[-3000:]
    state = json.loads(run.stdout.strip().splitlines()[-1])
    assert state["defaults_cached"] is state["supported"]  # on every Bokeh it was tested on
    if tuned:
        assert tuple(state["threshold"]) == GC_THRESHOLDS != tuple(state["default"])
        assert state["frozen"] > 100_000  # modules, classes, the warmed-up caches
    else:
        assert state["threshold"] == state["default"] and state["frozen"] == 0
