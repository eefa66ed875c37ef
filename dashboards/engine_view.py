"""The engine-check button beside the speed table (the model is :mod:`rollover.engine`).

:class:`EngineCheckView` runs :func:`rollover.engine.engine_check` for the current vehicle in a
background thread (a per-process ``concurrent.futures.ThreadPoolExecutor``), so the session's event
loop stays free: sliders keep working while MuJoCo runs (about 30 s for the paper coach on this
2-core machine, docs/engine.md). Progress (an indeterminate spinner and the stage: CVS first, then
V2) and the result are pushed back onto the session's
document with ``Document.add_next_tick_callback``, the one Bokeh document method that is safe from
another thread (Bokeh, ``bokeh.document.locking``; Panel, "Set Up Manual Threading"). Outside a
server (a notebook, tests) they are applied directly.

The result is marked stale when the vehicle changes. :func:`engine_check_html` renders it for the
dashboard and the report (``report_html(..., engine=result)``). No physics here; km/h at this edge.
"""
from __future__ import annotations

import importlib.util
import math
import threading
from concurrent.futures import ThreadPoolExecutor

import panel as pn
import param
from panel.io.state import set_curdoc

from rollover import Scenario, to_kmh
from rollover.scenario import COACH_PARAMETERS

from .data import coach_copy
from .tables import html_text

__all__ = ["EngineCheckView", "engine_check_html", "mujoco_available", "run_engine_check", "EPSILON"]

esc = html_text

#: Relative bracket half-width ε of the check [-] (``rollover engine-check``'s default).
EPSILON = 0.02
#: One engine run at a time per server process (2 cores here; MuJoCo runs hold the GIL briefly per step).
_EXECUTOR = ThreadPoolExecutor(max_workers=1, thread_name_prefix="engine-check")
_MISSING = ("MuJoCo is not installed: the engine check needs the optional `[engine]` extra "
            "(`pip install 'rollover[engine]'`, i.e. the `mujoco` package).")
_STAGES = (("cvs", "CVS (eq 28): bracket at (1 ± ε)·CVS and bisection"),
           ("v2", "V2 (§3.2): bracket at (1 ± ε)·V2 and bisection"))


def mujoco_available():
    """True when the ``mujoco`` package can be imported (the ``[engine]`` extra)."""
    return importlib.util.find_spec("mujoco") is not None


def _engine_check(coach, epsilon, kinds):
    from rollover.engine import engine_check  # loaded on first use (imports mujoco)

    return engine_check(coach, epsilon, kinds=kinds)


def run_engine_check(coach, epsilon=EPSILON, progress=None):
    """:func:`rollover.engine.engine_check` stage by stage (CVS, then V2), reporting each stage.

    Parameters
    ----------
    coach : rollover.Coach
        The vehicle (a copy is checked).
    epsilon : float
        Relative bracket half-width ε [-].
    progress : callable, optional
        ``progress(i, n, text)`` before each stage.

    Returns
    -------
    dict
        As :func:`rollover.engine.engine_check`: ``cvs`` and ``v2`` entries plus ``epsilon`` and the
        total ``run_time_s``.
    """
    result = {}
    for i, (kind, text) in enumerate(_STAGES):
        if progress is not None:
            progress(i, len(_STAGES), text)
        part = _engine_check(coach, epsilon, (kind,))
        result[kind] = part[kind]
        for key in ("epsilon", "rtol", "settings"):
            result.setdefault(key, part.get(key))
    result["run_time_s"] = sum(result[k].get("run_time_s", 0.0) for k, _ in _STAGES)
    return result


def _yes_no(value):
    return "—" if value is None else ("yes" if value else "no")


def _kmh_text(v):
    return "—" if v is None or not math.isfinite(v) else f"{float(to_kmh(v)):.2f}"


def engine_check_html(result, *, stale=False):
    """The engine check as a small table: ours, engine, ratio, bracket holds, what the engine saw."""
    if not result:
        return ""
    rows = []
    for kind, label in (("cvs", "CVS (90°)"), ("v2", "V2 (180°)")):
        r = result.get(kind)
        if not r:
            continue
        ratio = r.get("ratio")
        ratio_text = "—" if ratio is None or not math.isfinite(ratio) else f"{ratio:.4f}"
        notes = r.get("notes") or []
        seen = "; ".join(esc(n) for n in notes) if notes else "nothing the model idealises away"
        rows.append(f'<tr data-kind="{kind}"><td>{label}</td><td class="num">{_kmh_text(r.get("ours"))}</td>'
                    f'<td class="num">{_kmh_text(r.get("engine"))}</td><td class="num">{ratio_text}</td>'
                    f'<td data-bracket>{_yes_no(r.get("bracket"))}</td><td>{seen}</td></tr>')
    eps = result.get("epsilon")
    head = ("<tr><th>speed</th><th>ours [km/h]</th><th>engine [km/h]</th><th>ratio engine/ours [-]</th>"
            f"<th>bracket (1 ± {eps:g})·ours holds</th><th>what the engine saw</th></tr>" if eps is not None else "")
    stale_text = ('<p class="rv-engine-stale"><b>Stale:</b> the vehicle changed since this run; run the check '
                  "again.</p>" if stale else "")
    return (f'<div class="rv-engine-result{" rv-stale" if stale else ""}">{stale_text}'
            f"<table><thead>{head}</thead><tbody>{''.join(rows)}</tbody></table>"
            f'<p class="muted">MuJoCo rigid-body check (rollover.engine, docs/engine.md); run time '
            f'{result.get("run_time_s", math.nan):.1f} s.</p></div>')


def _signature(coach):
    return tuple(getattr(coach, k) for k in COACH_PARAMETERS)


class EngineCheckView(pn.viewable.Viewer):
    """A button that checks CVS and V2 of the scenario's coach against MuJoCo, in the background.

    Attributes
    ----------
    status : str
        "idle", "running", "done", "error" or "missing" (no ``mujoco``).
    result : dict or None
        The last :func:`run_engine_check` result.
    stale : bool
        The vehicle changed since ``result`` was computed.
    """

    scenario = param.ClassSelector(class_=Scenario, default=None, doc="The scenario whose coach is checked.")
    epsilon = param.Number(EPSILON, bounds=(1e-4, 0.49), label="ε [-]")
    status = param.Selector(default="idle", objects=["idle", "running", "done", "error", "missing"])
    stage = param.String("", doc="What the background run is doing.")
    result = param.Dict(default=None, allow_None=True)
    stale = param.Boolean(False)

    def __init__(self, **params):
        if params.get("scenario") is None:
            params["scenario"] = Scenario()
        super().__init__(**params)
        self._future = None
        self._signature = None
        self._done = threading.Event()
        self.button = pn.widgets.Button(label="Check against a physics engine (MuJoCo)", color="default",
                                        css_classes=["rv-w-engine"], width=300)
        self.button.on_click(self.run)
        # the spinner, the stage and the table are made and join the layout when there is something to
        # show: a served session that never runs the check does not build them (fewer objects and models)
        self.spinner = self.stage_pane = self.table = None
        self._layout = pn.Column(self.button, sizing_mode="stretch_width", css_classes=["rv-engine"])
        self.scenario.coach.param.watch(self._on_vehicle, list(COACH_PARAMETERS))

    def __panel__(self):
        return self._layout

    # ---- running -----------------------------------------------------------------------------
    def run(self, event=None):
        """Start the check for the current vehicle in the background (ignored while one runs)."""
        if self.status == "running":
            return None
        if not mujoco_available():
            self._apply(status="missing", stage=_MISSING)
            return None
        coach = coach_copy(self.scenario.coach)
        signature = _signature(self.scenario.coach)
        doc = pn.state.curdoc if (pn.state.curdoc is not None and pn.state.curdoc.session_context) else None
        self._done.clear()
        self._apply(status="running", stage="starting…")

        def push(**changes):
            if doc is None:
                self._apply(**changes)
            else:
                def apply():
                    with set_curdoc(doc):
                        self._apply(**changes)
                doc.add_next_tick_callback(apply)  # the thread-safe way onto the session's document

        def progress(i, n, text):
            push(stage=f"Running {i + 1}/{n}: {text}…")

        def work():
            try:
                result = run_engine_check(coach, self.epsilon, progress)
            except Exception as exc:  # noqa: BLE001 - shown to the user, never a dead button
                push(status="error", stage=f"Engine check failed: {type(exc).__name__}: {exc}")
            else:
                push(status="done", result=result, signature=signature,
                     stage=f"Done in {result['run_time_s']:.1f} s.")
            finally:
                self._done.set()

        self._future = _EXECUTOR.submit(work)
        return self._future

    def wait(self, timeout=None):
        """Block until the running check has finished (tests, scripts). True if it finished."""
        return self._done.wait(timeout)

    def _reveal(self):
        if self.table is None:  # the button alone
            self.spinner = pn.indicators.LoadingSpinner(value=False, visible=False, size=22,
                                                        css_classes=["rv-engine-spin"])
            self.stage_pane = pn.pane.HTML("", css_classes=["rv-engine-stage"], margin=(5, 10))
            self.table = pn.pane.HTML("", sizing_mode="stretch_width", css_classes=["rv-engine-table"])
            self._layout.objects = [pn.Row(self.button, self.spinner, self.stage_pane), self.table]

    def _apply(self, status=None, stage=None, result=None, signature=None):
        self._reveal()
        if status is not None:
            self.status = status
        if stage is not None:
            self.stage = stage
        if result is not None:
            self._signature = signature
            self.result = result
            self.stale = signature != _signature(self.scenario.coach)
        running = self.status == "running"
        self.spinner.param.update(value=running, visible=running)
        self.button.disabled = running
        text = f'<span class="rv-engine-status" data-status="{esc(self.status)}">{esc(self.stage)}</span>'
        if self.stage_pane.object != text:
            self.stage_pane.object = text
        self._render_table()

    def _render_table(self):
        text = engine_check_html(self.result, stale=self.stale)
        if self.table.object != text:
            self.table.object = text

    def _on_vehicle(self, *events):
        if self.result is not None and not self.stale and _signature(self.scenario.coach) != self._signature:
            self._reveal()
            self.stale = True
            self._render_table()
