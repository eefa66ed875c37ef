"""The worker process of the Uncertainty tab's analyses in a served dashboard.

One process per server runs :func:`rollover.uncertainty.uncertainty_analysis` for every session, one
analysis at a time: the whole analysis with the §3.2 V2 (and a large CVS part): the server's event
loop, shared by every session, keeps the GIL to itself (a thread would hold it) and the second core does
the numbers. The arguments (a coach copy, the spreads, counts and impact) and the result are pickled
(~90 kB, < 1 ms). :func:`on_session` hands a result back to the session's event loop;
:func:`warm_later` starts the process and the tab's imports before the tab is first opened. No physics here.
"""
from __future__ import annotations

import multiprocessing
import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from panel.io.state import set_curdoc

from rollover import Coach
from rollover.uncertainty import defaults, uncertainty_analysis

__all__ = ["worker", "warm_later", "on_session", "analysis_kwargs", "error_text", "outcome", "N_SOBOL_CVS"]

#: SALib base samples of the CVS indices (vectorised: ~10 ms).
N_SOBOL_CVS = defaults.N_SOBOL
_WORKER = None
_WORKER_LOCK = threading.Lock()


def worker():
    """The worker process pool, started (and warmed with a tiny analysis) on first use or after it broke."""
    global _WORKER
    with _WORKER_LOCK:
        if _WORKER is None or getattr(_WORKER, "_broken", False):
            _WORKER = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                                          initializer=_exit_with_parent, initargs=(os.getpid(),))
            _WORKER.submit(uncertainty_analysis, Coach.paper(), lateral_speed=0.0, n_samples=64, n_v2=0, n_sobol=32,
                           n_sobol_v2=0)
        return _WORKER


def _exit_with_parent(parent):
    """In the worker: end it when the server process is gone (a killed server leaves no worker behind)."""
    def watch():
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(0)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def analysis_kwargs(request):
    """The keyword arguments of :func:`uncertainty_analysis` for a view's request dict."""
    return dict(n_samples=request["n_samples"], n_v2=request["n_v2"], n_sobol=N_SOBOL_CVS,
                n_sobol_v2=request["n_sobol_v2"], seed=request["seed"], **request["impact"])


def error_text(exc):
    """What the tab says about an analysis that raised ``exc``."""
    if isinstance(exc, ValueError):  # inputs the model refuses: the reason, and the last figures stay
        return str(exc)
    if isinstance(exc, RuntimeError) and not isinstance(exc, BrokenProcessPool):  # a §3.2 solver failure
        return f"§3.2 model error: {exc}"
    return f"Uncertainty analysis failed: {type(exc).__name__}: {exc}"


def outcome(future):
    """(result, error text) of a finished analysis future."""
    try:
        return future.result(), ""
    except Exception as exc:  # noqa: BLE001 - shown on the tab
        return None, error_text(exc)


def on_session(doc, fn, *args, delay_ms=None):
    """Run ``fn(*args)`` on the session's event loop with its document current: at the next turn
    (``Document.add_next_tick_callback``, safe from any thread; Panel, "Set Up Manual Threading") or
    after ``delay_ms`` (from the loop's thread only)."""
    def run():
        with set_curdoc(doc):
            fn(*args)

    if delay_ms is None:
        doc.add_next_tick_callback(run)
    else:
        doc.add_timeout_callback(run, delay_ms)


def warm_later():
    """A few seconds after the server's first session (not during it: it would compete with the page),
    in a background thread: start the worker process and import here what the CVS part needs (SciPy,
    SALib and pandas, ~1.3 s), so that the tab's first opening waits for neither."""
    global _WARMING
    if _WARMING is None:
        _WARMING = threading.Timer(WARM_AFTER_S, _warm)
        _WARMING.daemon = True
        _WARMING.start()


def _warm():
    worker()
    uncertainty_analysis(Coach.paper(), lateral_speed=0.0, n_samples=64, n_v2=0, n_sobol=32, n_sobol_v2=0)


_WARMING = None
#: Seconds after the first session at which the worker process and the imports are warmed [s].
WARM_AFTER_S = 4.0
