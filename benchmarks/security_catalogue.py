"""The security tally per serving path: every way the project serves or writes HTML, tried as an attacker would.

Each serving path is started on 127.0.0.1 at a free port, sent the Host/Origin probes of
:data:`dashboards.testing.HOST_PROBES` (a foreign Host; a DNS-rebinding websocket upgrade, Host = Origin
= evil.example:PORT; a foreign Origin claiming ``Sec-Fetch-Site: same-origin``/``none``; Origin localhost
with Host evil; and the local page, ``Host: [::1]:PORT`` and their websockets, which must be served),
plus ``autoload.js`` with a foreign ``Referer``/``bokeh-absolute-url`` (reported, not counted: Bokeh's
default, left open, see ``docs/classroom.md``), and stopped; its log is searched for tracebacks.
The paths:

* ``panel serve app.py`` (the README's first command; ``dashboards/app_guard.py``), also with a foreign
  request as the process's very first one, and in Chromium a vehicle file named
  ``<img src=x onerror="window.__xss=1">.json`` uploaded and chosen in *Compare*;
* ``rollover serve``, ``rollover serve --num-procs 2`` and the classroom mode (``--allow-host NAME``,
  what ``ROLLOVER_ALLOW_HOSTS=NAME scripts/run-app.sh`` runs; bound to 127.0.0.1 here, not 0.0.0.0, on
  a shared machine: the probes are about headers), where the allowed name must be served too;
* ``bash scripts/run-app.sh`` (it ends in ``exec python -m dashboards.serving --address 127.0.0.1``, i.e.
  ``rollover serve``; ``--skip-run-app`` skips it);
* the static report (``rollover report -o``) and the fleet report (``rollover screen --html``), made with
  the payloads of :data:`dashboards.testing.INJECTION_PAYLOADS` as vehicle names, sources, notes, title
  and CSV cells: their live elements counted against a plain run, ``window.__xss`` read in Chromium, and
  the screen's CSV searched for cells a spreadsheet would run.

The notebook widgets are not served by this project (Jupyter's server checks its own Host/Origin); their
panes are the dashboard's (``tests/test_html_injection.py``). ``in_process_rows()`` (no server, no
browser; a few seconds) runs the same probes through the two Host checks and the payloads through the
report and the fleet report in-process: ``tests/test_security_catalogue.py`` asserts its counts.

    python benchmarks/security_catalogue.py [--json] [--no-browser] [--skip-run-app]

Prints one table, a row per path. Asserts nothing.
"""
from __future__ import annotations

import argparse
import io
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # run as a script from a checkout

from dashboards.testing import (EVIL, FORMULA_PAYLOADS, HOST_PROBES, INJECTION_PAYLOADS, HostProbe,  # noqa: E402
                                MarkupCensus, autoload_probe, fleet_rows, formula_cells, free_port, live_elements,
                                payload_coach, probe_outcome, raw_request, run_host_probes, session_token,
                                stop_server)

sys.path.insert(0, str(ROOT / "tests"))  # the report and fleet report rendered with the payloads (one copy)
from payload_views import fleet_report_with, report_with  # noqa: E402

COLUMNS = ("probes", "refused", "served as intended", "served foreign", "HTTP 500", "tracebacks in log",
           "live elements", "script executed", "formula cells")
#: The classroom mode's allowed name (what a teacher passes as ROLLOVER_ALLOW_HOSTS / --allow-host).
CLASSROOM_NAME = "lab-pc.example"
CLASSROOM_PROBES = (HostProbe("allowed classroom name GET", "page", f"{CLASSROOM_NAME}:PORT", allowed=True),
                    HostProbe("allowed classroom name's websocket", "websocket", f"{CLASSROOM_NAME}:PORT",
                              f"http://{CLASSROOM_NAME}:PORT", allowed=True))
PYTHON = sys.executable


def _row(path, **counts):
    return dict(path=path, **{c: counts.get(c, "—") for c in COLUMNS}, notes=counts.get("notes", ""))


def _tally(path, results, log_text=None, **more):
    outcomes = [outcome for _, _, outcome in results]
    return _row(path, probes=len(results), refused=outcomes.count("refused"),
                **{"served as intended": outcomes.count("served as intended"),
                   "served foreign": outcomes.count("served foreign"), "HTTP 500": outcomes.count("HTTP 500"),
                   "tracebacks in log": "—" if log_text is None else log_text.count("Traceback (most recent")},
                **more)


# ---- in-process: the two Host checks and the HTML writers, no server ------------------------------
def _fake_request(headers, port):
    """A Bokeh session request as ``app_guard`` sees it: the token's headers and the arrived request's."""
    return SimpleNamespace(headers=headers, remote_ip="127.0.0.1", _request=SimpleNamespace(headers=headers))


def host_check_results(port=5006, probes=HOST_PROBES):
    """``{check name: [(probe, status, outcome)]}``: each probe's headers judged by ``rollover serve``'s
    :class:`dashboards.hosts.HostCheck` and by ``panel serve app.py``'s ``request_refusal`` (403 if refused)."""
    from dashboards.app_guard import request_refusal
    from dashboards.hosts import HostCheck

    check = HostCheck(port)
    out = {"HostCheck (rollover serve)": [], "request_refusal (panel serve app.py)": []}
    for probe in probes:
        headers = probe.headers(port, token="t")
        for name, refused in (("HostCheck (rollover serve)", check.refusal(headers)),
                              ("request_refusal (panel serve app.py)",
                               request_refusal(_fake_request(headers, port), ()))):
            status = 403 if refused else (101 if probe.kind == "websocket" else 200)
            out[name].append((probe, status, probe_outcome(probe, status)))
    return out


def report_live_elements():
    """Live elements of the static report given the payloads as names, source, notes, title and preset."""
    return live_elements(report_with)


def fleet_live_elements_and_formulas():
    """``(live elements, formula cells)`` of the fleet report and the screen's CSV, in-process."""
    import pandas as pd

    from rollover.screen import screen_csv

    live = live_elements(fleet_report_with)
    with tempfile.TemporaryDirectory() as tmp:
        source, target = Path(tmp, "in.csv"), Path(tmp, "out.csv")
        pd.DataFrame(fleet_rows(list(FORMULA_PAYLOADS) + list(INJECTION_PAYLOADS))).to_csv(source, index=False)
        screen_csv(source, target, stderr=io.StringIO())  # the bad row's one-line message
        cells = formula_cells(target.read_text(encoding="utf-8"))
    return live, cells


def in_process_rows():
    """The rows that need no server and no browser (what the test runs)."""
    rows = [_tally(f"in-process: {name}", results, notes="the probes' headers judged in-process")
            for name, results in host_check_results().items()]
    live = report_live_elements()
    rows.append(_row("in-process: report_html", probes=len(INJECTION_PAYLOADS), **{"live elements": len(live)}))
    live, cells = fleet_live_elements_and_formulas()
    rows.append(_row("in-process: fleet_report_html + screen_csv",
                     probes=len(INJECTION_PAYLOADS) + len(FORMULA_PAYLOADS),
                     **{"live elements": len(live), "formula cells": len(cells)}))
    return rows


# ---- served paths ---------------------------------------------------------------------------------
def _start(argv, log, env=None, wait_http=True):
    """``(proc, port)``: ``argv`` (``PORT`` replaced) started in the checkout; waited for by TCP connect."""
    port = free_port()
    with open(log, "w") as out:
        proc = subprocess.Popen([a.replace("PORT", str(port)) for a in argv], cwd=ROOT, stdout=out,
                                stderr=subprocess.STDOUT,
                                env={**os.environ, **{k: v.replace("PORT", str(port)) for k, v in (env or {}).items()}})
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return proc, port
        except OSError:
            time.sleep(0.3)
    stop_server(proc)
    raise RuntimeError(f"{argv} did not start: {Path(log).read_text()[-2000:]}")


def _local_token(port):
    for _ in range(120):
        try:
            status, page = raw_request(port, "/app", {"Host": f"localhost:{port}"}, timeout=120)
        except OSError:
            time.sleep(0.5)
            continue
        if status == 200 and '"token"' in page:
            return session_token(page)
        time.sleep(0.5)
    raise RuntimeError(f"no local page on port {port}")


def served_row(path, argv, tmp, env=None, probes=HOST_PROBES, first_foreign=False, browser=None):
    """One serving path's row: started, probed, stopped, its log read."""
    log = Path(tmp, f"{abs(hash(path))}.log")
    try:
        proc, port = _start(argv, log, env)
    except RuntimeError as exc:
        return _row(path, notes=f"did not start: {str(exc)[-300:]}")
    notes = []
    try:
        results = []
        if first_foreign:  # the process's very first request is a foreign page
            probe = HostProbe("foreign Host as the first request", "page", "EVIL:PORT")
            status, page = raw_request(port, "/app", probe.headers(port), timeout=120)
            outcome = "refused" if status == 403 or (status == 200 and "<title>" in page and
                                                     ": refused</title>" in page) else probe_outcome(probe, status)
            results.append((probe, status, outcome))
            notes.append(f"first foreign request: {status} ({outcome})")
        token = _local_token(port)
        results += run_host_probes(port, token, probes, timeout=120)
        auto = autoload_probe(port, timeout=120)
        notes.append("autoload.js to a foreign Referer: {status}, ACAO {allow_origin}, token in body {token_in_body}, "
                     "reflects bokeh-absolute-url {reflects_url}".format(**auto))
        executed = None
        if browser is not None:
            executed = _compare_upload_executes(browser, f"http://127.0.0.1:{port}")
            notes.append(f"Compare upload of a markup file name, tab shown and entry chosen: script ran {executed}")
    finally:
        stop_server(proc, timeout=20)
    bad = [f"{p.name}: {s} {o}" for p, s, o in results if o not in ("refused", "served as intended")]
    if bad:
        notes.append("; ".join(bad))
    return _tally(path, results, log.read_text(errors="replace"),
                  **{"script executed": "—" if executed is None else int(executed)}, notes=" | ".join(notes))


def _compare_upload_executes(browser, base):
    from browser_pages import compare_upload_of_a_markup_name

    seen = compare_upload_of_a_markup_name(browser, base)
    return seen["xss_on_showing"] is not None or seen["xss_on_choosing"] is not None


# ---- written HTML: the static report and the fleet report -----------------------------------------
def _payload_vehicle(tmp, strings, name):
    from rollover.vehicle_file import dump_vehicle

    path = Path(tmp, name)
    path.write_text(dump_vehicle(payload_coach(strings), notes=[strings[5], strings[6]]), encoding="utf-8")
    return path


def _run(argv):
    done = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


def _xss_in_file(browser, path):
    if browser is None:
        return "—"
    page = browser.new_page()
    try:
        page.goto(Path(path).as_uri())
        page.wait_for_timeout(3000)  # the report's Bokeh documents render
        return int(page.evaluate("() => window.__xss") is not None)
    finally:
        page.close()


def report_row(tmp, browser):
    """``rollover report -o`` with payload names, source, notes and title, against the same with plain text."""
    outputs, logs = {}, ""
    for kind, strings in (("plain", [f"plain text {i}" for i in range(7)]), ("payload", list(INJECTION_PAYLOADS))):
        vehicle = _payload_vehicle(tmp, strings, f"{kind}.json")
        other = _payload_vehicle(tmp, strings[1:] + strings[:1], f"{kind}-other.json")
        out = Path(tmp, f"{kind}-report.html")
        code, text = _run([PYTHON, "-m", "dashboards", "report", "--vehicle", str(vehicle), "--title", strings[3],
                           "--compare", str(vehicle), str(other), "-o", str(out)])
        logs += text
        if code:
            return _row("rollover report -o", notes=f"exit {code}: {text[-300:]}")
        outputs[kind] = out
    plain, payload = (MarkupCensus(outputs[k].read_text(encoding="utf-8")) for k in ("plain", "payload"))
    live = list((payload.elements - plain.elements).items()) + payload.handlers + payload.urls
    return _row("rollover report -o", probes=len(INJECTION_PAYLOADS), **{
        "tracebacks in log": logs.count("Traceback (most recent"), "live elements": len(live),
        "script executed": _xss_in_file(browser, outputs["payload"])},
        notes="payloads as vehicle name, source, assumption, notes (vehicle file), --title, a --compare file")


def fleet_row(tmp, browser):
    """``rollover screen --html`` with payload names (and formula starts) in the CSV, against plain names."""
    import pandas as pd

    outputs, logs, cells = {}, "", []
    for kind, strings in (("plain", [f"plain text {i}" for i in range(13)]),
                          ("payload", list(INJECTION_PAYLOADS) + list(FORMULA_PAYLOADS))):
        source, csv_out, html = (Path(tmp, f"{kind}{s}") for s in (".csv", "-out.csv", "-fleet.html"))
        pd.DataFrame(fleet_rows(strings)).to_csv(source, index=False)
        code, text = _run([PYTHON, "-m", "dashboards", "screen", str(source), "-o", str(csv_out), "--html", str(html)])
        logs += text
        if code not in (0, 1):  # 1: some rows were bad (the bad row is on purpose)
            return _row("rollover screen --html", notes=f"exit {code}: {text[-300:]}")
        outputs[kind] = html
        if kind == "payload":
            cells = formula_cells(csv_out.read_text(encoding="utf-8"))
    plain, payload = (MarkupCensus(outputs[k].read_text(encoding="utf-8")) for k in ("plain", "payload"))
    live = list((payload.elements - plain.elements).items()) + payload.handlers + payload.urls
    return _row("rollover screen --html", probes=len(INJECTION_PAYLOADS) + len(FORMULA_PAYLOADS), **{
        "tracebacks in log": logs.count("Traceback (most recent"), "live elements": len(live),
        "script executed": _xss_in_file(browser, outputs["payload"]), "formula cells": len(cells)},
        notes="payloads as vehicle names (and a bad row's status echoing one); formula cells of the results CSV")


def _browser(enabled):
    if not enabled:
        return None, None
    from playwright.sync_api import sync_playwright

    pw = sync_playwright().start()
    chromium = pw.chromium.launch(executable_path=os.environ.get("ROLLOVER_CHROMIUM", "/usr/bin/chromium"),
                                  headless=True, args=["--no-sandbox"])
    return pw, chromium


def all_rows(browser_on=True, run_app=True):
    rows = in_process_rows()
    pw, browser = _browser(browser_on)
    serve = [PYTHON, "-m", "dashboards", "serve", "--port", "PORT", "--address", "127.0.0.1"]
    try:
        with tempfile.TemporaryDirectory() as tmp:
            rows.append(served_row("panel serve app.py", [PYTHON, "-m", "panel", "serve", "app.py", "--port", "PORT",
                                                          "--address", "127.0.0.1"], tmp, first_foreign=True,
                                   browser=browser))
            rows.append(served_row("rollover serve", serve, tmp))
            rows.append(served_row("rollover serve --num-procs 2", serve + ["--num-procs", "2"], tmp))
            rows.append(served_row(f"classroom: rollover serve --allow-host {CLASSROOM_NAME}",
                                   serve + ["--allow-host", CLASSROOM_NAME], tmp,
                                   probes=HOST_PROBES + CLASSROOM_PROBES))
            if run_app:
                rows.append(served_row("bash scripts/run-app.sh (= rollover serve)", ["bash", "scripts/run-app.sh"],
                                       tmp, env={"ROLLOVER_PORT": "PORT"}))
            rows.append(report_row(tmp, browser))
            rows.append(fleet_row(tmp, browser))
    finally:
        if browser is not None:
            browser.close()
            pw.stop()
    rows.append(_row("notebook widgets", notes="served by Jupyter's server, not ours; the panes are the "
                                               "dashboard's (tests/test_html_injection.py)"))
    return rows


def print_table(rows):
    names = ["path", *COLUMNS]
    width = max(len(r["path"]) for r in rows)
    print(f"{'path':<{width}} | " + " | ".join(names[1:]))
    for r in rows:
        print(f"{r['path']:<{width}} | " + " | ".join(f"{str(r[c]):>{len(c)}}" for c in COLUMNS))
    print()
    for r in rows:
        if r["notes"]:
            print(f"- {r['path']}: {r['notes']}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print the rows as JSON instead of a table")
    parser.add_argument("--no-browser", action="store_true", help="skip the Chromium checks (window.__xss)")
    parser.add_argument("--skip-run-app", action="store_true", help="skip scripts/run-app.sh (it may install .venv)")
    parser.add_argument("--in-process", action="store_true", help="only the rows that need no server")
    args = parser.parse_args(argv)
    rows = in_process_rows() if args.in_process else all_rows(not args.no_browser, not args.skip_run_app)
    if args.json:
        print(json.dumps(rows, indent=1, default=str))
    else:
        print(os.popen("uptime").read().strip())
        print_table(rows)


if __name__ == "__main__":
    main()
