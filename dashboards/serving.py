"""Serve the dashboard safely (the helpers that start and stop a server in tests are :mod:`dashboards.testing`).

:func:`serve_dashboard` is the one way the project serves the app (``rollover serve``,
``scripts/run-app.sh``, ``python -m dashboards.serving``). It binds 127.0.0.1 unless told otherwise
and refuses every request whose ``Host`` header is not an allowed name, and every request whose
``Origin`` is not an allowed ``host:port`` (HTTP 403, before any handler runs, so a websocket upgrade
never reaches 101). This is Jupyter Server's local-host check (``JupyterHandler.check_host``:
loopback addresses and ``localhost`` only, unless remote access is allowed on purpose) applied to the
whole Bokeh/Tornado application; it defeats DNS rebinding, where a page on ``evil.example.com``
re-resolves that name to 127.0.0.1 and talks to the server as a "same-origin" client.

``num_procs`` > 1 forks that many worker processes (Tornado's multi-process mode, as
``panel serve --num-procs``) sharing one listening socket; each worker installs the same check before
its event loop runs. See docs/classroom.md for what that buys and costs (a page's HTTP request and
its websocket may land on different workers, and then the session is built twice).

A serving process is also made cheaper per session: Bokeh's per-session
developer checks are off (:func:`skip_developer_checks`), Bokeh's property defaults are worked out
once per model class (:mod:`dashboards.bokeh_defaults`), a Panel object's first model properties are
worked out in one pass (:func:`dashboards.panel_compat.install_init_params`), Panel's pass for JS links walks only
a root that holds one (:func:`dashboards.panel_compat.install_link_pass`), a pane makes the layout Row Panel gives
it only where it is shown on its own (:func:`dashboards.panel_compat.install_pane_layout_on_use`), a page finds its
stylesheets in the document's model index (:func:`dashboards.panel_compat.install_page_stylesheets`), and the
garbage collector is warmed up,
frozen and given a higher young-generation threshold (:func:`prepare_for_sessions`). ``panel serve app.py``
gets the same at its first session (:func:`tune_serving_process`).
"""
from __future__ import annotations

import argparse
import logging
import os
import re
import signal
import sys

from . import bokeh_defaults
from . import panel_compat as compat
from .connections import quiet_closed_connections
from .hosts import LOCAL_HOSTNAMES, HostCheck, _is_loopback, validate_address, validate_allow_hosts  # noqa: F401
from .serve_options import add_serve_options, check_num_procs, serve_arguments

log = logging.getLogger(__name__)

__all__ = ["LOCAL_HOSTNAMES", "DEVELOPER_CHECKS", "skip_developer_checks", "HostCheck", "install_host_check",
           "serve_dashboard", "prepare_for_sessions", "tune_serving_process", "GC_THRESHOLDS", "GC_TUNING_ENV", "check_num_procs", "PID_HEADER",
           "PID_HEADER_ENV", "quiet_closed_connections", "validate_address",
           "validate_allow_hosts", "main"]

#: Response header naming the worker process's PID, added only when the environment variable
#: :data:`PID_HEADER_ENV` is "1" (the multi-process tests use it to see which worker answered).
PID_HEADER = "X-Rollover-Worker-Pid"
PID_HEADER_ENV = "ROLLOVER_SERVING_PID_HEADER"
#: How often a forked worker checks that its parent still runs [ms] (it stops when the parent is gone).
PARENT_POLL_MS = 1000

def install_host_check(server, allowed_hosts=()):
    """Make the Bokeh ``server`` (as :func:`panel.serve` returns it) refuse foreign Host/Origin headers.

    A Tornado routing rule placed first in the application's router answers 403 for every refused
    request (pages, static files, websocket upgrades) before Bokeh's own handlers see it.
    """
    from tornado import web
    from tornado.routing import Matcher, Rule

    check = HostCheck(server.port, allowed_hosts)
    app = compat.tornado_application(server)

    class _Refused(Matcher):
        def match(self, request):
            return {} if check.refusal(request.headers) else None

    class _Forbidden(web.RequestHandler):
        def prepare(self):
            reason = check.refusal(self.request.headers)
            self.set_status(403)
            self.finish(f"403 Forbidden: {reason}; this server answers {check.describe()} "
                        "(start it with allowed host names to open it to a network).\n")

    router = app.default_router
    router.rules.insert(0, router.process_rule(Rule(_Refused(), _Forbidden)))
    return check


def _add_pid_header(server):
    """Name this process in every HTTP response (tests of the multi-process mode only)."""
    from tornado.web import OutputTransform

    pid = str(os.getpid())

    class _Pid(OutputTransform):
        def transform_first_chunk(self, status_code, headers, chunk, finishing):
            headers[PID_HEADER] = pid
            return status_code, headers, chunk

    compat.tornado_application(server).transforms.append(_Pid)


def _stop_when_orphaned(server, parent_pid):
    """Stop a forked worker's event loop once the process that forked it has exited.

    Tornado's parent only waits for its workers (and restarts crashed ones); if it is killed, nothing
    tells them. Polling the parent PID is portable (Linux's PR_SET_PDEATHSIG is not).
    """
    from tornado.ioloop import PeriodicCallback

    def check():
        if os.getppid() != parent_pid:
            server.io_loop.stop()

    PeriodicCallback(check, PARENT_POLL_MS).start()


def _exit_on_sigterm():
    """SIGTERM ends the process with status 0 (the parent's wait loop, or a worker's event loop)."""
    def handler(signum, frame):
        raise SystemExit(0)
    signal.signal(signal.SIGTERM, handler)


#: Bokeh's developer diagnostics, off when serving (environment variable -> what it checks).
DEVELOPER_CHECKS = {
    "BOKEH_VALIDATE_DOC": "every new session's document is validated (Document.validate)",
    "BOKEH_PERFORM_ERROR_DIAGNOSTICS": "every on_change callback's signature is inspected",
}


def skip_developer_checks():
    """Turn off Bokeh's per-session developer checks (:data:`DEVELOPER_CHECKS`) unless the environment sets them.

    They cost ~20 % of a session's build on the server (``inspect.signature`` of
    ~280 Panel callbacks per session, and a walk over every model of the new document) and find
    nothing in a fixed app: the tests run with both on and check the served first document's
    integrity (tests/test_dashboard.py). Setting ``BOKEH_VALIDATE_DOC=1`` /
    ``BOKEH_PERFORM_ERROR_DIAGNOSTICS=1`` keeps them on.
    """
    from bokeh.settings import settings

    if "BOKEH_VALIDATE_DOC" not in os.environ:
        settings.perform_document_validation.set_value(False)
    if "BOKEH_PERFORM_ERROR_DIAGNOSTICS" not in os.environ:
        settings.perform_error_diagnostics.set_value(False)


#: Environment variable: "0" leaves Python's garbage collector as it is when serving.
GC_TUNING_ENV = "ROLLOVER_GC_TUNING"
#: The collector's thresholds while serving (Python's default: 700, 10, 10).
GC_THRESHOLDS = (10_000, 10, 10)


def prepare_for_sessions(build=None):
    """Warm up the server process and tune its garbage collector before the first session.

    1. ``build`` (a dashboard factory) is called once in a scratch document. The first student's
       session then does not pay for first-time imports and caches.
    2. ``gc.collect()`` then ``gc.freeze()``. What is alive now (modules, classes, caches: about a
       quarter of a million objects) moves to the collector's permanent generation. A full collection during a
       session then walks only the sessions' own objects. Before ``num_procs`` forks, it also keeps
       the workers' copy-on-write pages shared (Python's ``gc.freeze`` documentation).
    3. :data:`GC_THRESHOLDS`. A young-generation collection comes after 10,000 net allocations
       instead of 700. A session's build allocates a few hundred thousand objects, most of them
       alive until the session ends, so at 700 it ran ~50 young collections, each one promoting
       objects that were going to stay anyway.

    Steps 2 and 3 together took ~10 % off the server CPU of a new session here
    (docs/classroom.md). ``ROLLOVER_GC_TUNING=0`` skips them.
    """
    import gc

    if build is not None:
        from bokeh.document import Document
        from panel.io.state import set_curdoc

        doc = Document()
        with set_curdoc(doc):
            build().__panel__().get_root(doc)
        del doc
    if os.environ.get(GC_TUNING_ENV, "1") == "0":
        return
    gc.collect()
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLDS)


def cheaper_sessions():
    """The per-session speed-ups that leave the garbage collector alone: :func:`skip_developer_checks`, then
    each of :data:`SESSION_SPEEDUPS`. Returns, for each of those, whether it is on (False outside the
    versions it was tested with)."""
    skip_developer_checks()
    return {name: install() for name, install in SESSION_SPEEDUPS.items()}


#: What a serving process installs to build a session for less CPU (each gives Bokeh's or Panel's own result).
SESSION_SPEEDUPS = {
    "Bokeh defaults cache": bokeh_defaults.install,  # a session's Bokeh defaults, worked out once per class
    "one-pass Panel properties": compat.install_init_params,  # a Panel object's first model properties
    "link pass where linked": compat.install_link_pass,  # no walk over a new root's models where it holds no link
    "page stylesheets from the index": compat.install_page_stylesheets,  # not three walks per page
    "pane layout on first use": compat.install_pane_layout_on_use,  # a pane's own Row only where shown alone
}


_process_tuned = False


def tune_serving_process(build=None):
    """Make this process cheaper per session, once: :func:`cheaper_sessions` (the developer checks off and
    :data:`SESSION_SPEEDUPS`) and :func:`prepare_for_sessions` (``build``: the warm-up dashboard factory, or
    None to only tune the garbage collector).

    Called by :func:`serve_dashboard` before it serves, and by ``app.py`` (:func:`dashboards.app_guard.servable_app`)
    at the first session of a ``panel serve app.py`` process, so that both serving paths build a session
    for the same CPU. Each step changes Bokeh or Python for the whole process, which is only right in a
    process that serves: never in a notebook, a report export or the tests (the tests tune the collector
    alike and memoise Bokeh's defaults only while the ``dash`` fixture builds: tests/conftest.py).
    """
    global _process_tuned
    if _process_tuned:
        return
    _process_tuned = True
    speedups = cheaper_sessions()
    prepare_for_sessions(build)
    log.info("serving process tuned: %s", ", ".join(f"{name} {'on' if on else 'off'}" for name, on in speedups.items()))


def serve_dashboard(port=5006, address="127.0.0.1", allowed_hosts=(), show=False, start=True, num_procs=1,
                    use_xheaders=False):
    """Serve one fresh dashboard per browser session at ``http://ADDRESS:PORT/app``.

    Parameters
    ----------
    port : int
        TCP port (0 = any free port; read the chosen one from the returned server's ``port``).
    address : str
        Interface to bind. The default serves this machine only; ``"0.0.0.0"`` opens it to the network,
        which also needs ``allowed_hosts``.
    allowed_hosts : iterable of str
        Host names / IP addresses that clients may use besides ``localhost`` and loopback addresses,
        e.g. ``("192.168.1.20", "lab-pc.local")`` for a classroom. Requests naming any other host
        (DNS rebinding) or coming from any other origin get 403.
    show : bool
        Open the page in a web browser.
    start : bool
        Run the server's IO loop until interrupted; ``False`` returns the started, not-yet-looping server
        (for tests and benchmarks: it leaves the calling process's garbage collector alone, see
        :func:`prepare_for_sessions`).
    num_procs : int
        Worker processes [-] (1 = this process; 0 = one per CPU core). More than one forks (POSIX only)
        after the listening socket is bound; every worker applies the Host/Origin check. Needs
        ``start=True`` and ``show=False``. A worker stops when the parent process exits.
    use_xheaders : bool
        Behind a reverse proxy: take the client's address and scheme from ``X-Real-Ip`` /
        ``X-Forwarded-For`` / ``X-Forwarded-Proto`` (Bokeh's ``--use-xheaders``). Only with a proxy
        that sets them; the Host/Origin check still reads ``Host`` and ``Origin``.

    Returns
    -------
    bokeh.server.server.Server
        With ``num_procs`` > 1 this returns only in a worker, after its loop stopped.
    """
    num_procs = check_num_procs(num_procs, show=show, start=start)
    import panel as pn

    from dashboards import create_dashboard

    if start:  # this process serves from here on (before num_procs forks: the workers share it)
        tune_serving_process(create_dashboard)
    else:  # a test's or a benchmark's server: the same per-session cost, the caller's collector left alone
        cheaper_sessions()

    parent_pid = os.getpid()
    if num_procs != 1:
        _exit_on_sigterm()  # inherited by the workers; the parent exits quietly, the workers see it

    allowed = [h for h in allowed_hosts if h]
    if address not in ("", "0.0.0.0", "::") and not _is_loopback(address.strip("[]")) and address != "localhost":
        allowed.append(address)  # serving one named interface: its own name is allowed
    HostCheck(port, allowed)  # a malformed entry fails here, before anything is bound
    # Bokeh's own websocket origin list names the same hosts (the Host/Origin check is the strict one)
    ws_origins = ["localhost", "127.0.0.1", *allowed]
    server = pn.serve({"app": create_dashboard}, port=port, address=address, show=False, start=False,
                      title="Coach tripped rollover", threaded=False, num_procs=num_procs,
                      use_xheaders=bool(use_xheaders),
                      websocket_origin=ws_origins)
    # With num_procs > 1, Server() has forked: from here on this runs in every worker, before its loop
    # starts, so no request is handled without the check.
    install_host_check(server, allowed)
    quiet_closed_connections(server.io_loop.asyncio_loop)
    if os.environ.get(PID_HEADER_ENV) == "1":
        _add_pid_header(server)
    if os.getpid() != parent_pid:
        _stop_when_orphaned(server, parent_pid)
    server.start()
    if show:
        server.io_loop.add_callback(server.show, "/app")
    if start:
        server.io_loop.start()
    return server


def main(argv=None):
    """``python -m dashboards.serving`` with the options of ``rollover serve`` (:mod:`dashboards.serve_options`)."""
    parser = argparse.ArgumentParser(prog="python -m dashboards.serving",
                                     description="Serve one fresh dashboard per browser session at http://ADDRESS:PORT/app.")
    add_serve_options(parser)
    args = parser.parse_args(argv)
    try:  # before the server starts: one line, exit status 2
        kw = serve_arguments(args)
    except (TypeError, ValueError) as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return 2
    print(f"serving the dashboard on http://{'localhost' if args.address == '127.0.0.1' else args.address}:"
          f"{args.port}/app" + (f" with {args.num_procs or 'one per core'} worker processes" if args.num_procs != 1 else "")
          + " (Ctrl-C stops)", file=sys.stderr, flush=True)
    try:
        serve_dashboard(**kw)
    except KeyboardInterrupt:  # Ctrl-C reaches every worker and the parent: end quietly
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
