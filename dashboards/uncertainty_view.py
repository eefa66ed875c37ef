"""The Uncertainty tab: how sure is the number? (the model is :mod:`rollover.uncertainty`).

:class:`UncertaintyView` points at the dashboard's :class:`rollover.Scenario` (``param.ClassSelector``,
Panel's data-store pattern) and holds the spreads as its own parameters (σ or range, each with the
basis of its default shown beside it), the sample counts and the §2.2 band component. Its
:meth:`~UncertaintyView.update` runs :func:`rollover.uncertainty.uncertainty_analysis` and assigns
plain data (:func:`plot_data`, :mod:`dashboards.uncertainty_data`) to the sources of plain Bokeh figures
(:mod:`dashboards.uncertainty_figures`) in place, under ``pn.io.hold()``. A V_y0, Δt or §2.2 change
recomputes only the k_G bands and the probabilities (``UncertaintyResult.at_impact``: ~10 ms). In a
served session a change of the vehicle, the spreads or the counts computes the CVS part (CVS, its
indices, the bands, P(90°): ~25 ms at 1,024 samples; above 4,096 in the worker too) on the session's
thread and paints the CVS histogram at once, the other figures and the texts ``TEXT_DELAY_MS`` later;
the whole analysis with the §3.2 V2 (~0.1 s) runs in the worker process (:mod:`dashboards.uncertainty_worker`; a thread
would hold the GIL that the server's one event loop, shared by every session, needs), and its result
comes back with ``Document.add_next_tick_callback`` (Bokeh's thread-safe entry; Panel, "Set Up Manual
Threading"). Until then the tab says in words that V2 is still being computed and the V2 figures show
the last V2. Every analysis has a generation number: a V2 result of a superseded one is dropped, never
painted (and cancelled if the worker has not started it). A served tab's first view computes the CVS
part when the tab is laid out, so the tab's first message to the page carries the CVS histogram with its
data; the controls and the other figures are then made one per turn of the event loop (no turn holds it
long) and put into the page in two groups (:data:`LATER_GROUPS`), one message each: every message that
adds figures makes the browser lay out the whole tab again.
Outside a server (a notebook, the tests) everything is computed and built in the caller's thread. The
dashboard calls :meth:`update` only while the tab is shown (its stale/deferred mechanism); hidden,
nothing is computed. The worker process and the CVS part's imports (SciPy, SALib, ~1.3 s) are warmed
in a background thread a few seconds after the server's first session.

The figures are pure functions of :func:`plot_data` (:data:`FIGURE_PARTS`), so the report
(:func:`static_models`) draws the same figures; the teaching notes draw them with HoloViews
(:mod:`dashboards.uncertainty_charts`). No physics here; speeds are converted to km/h at this edge.
"""
from __future__ import annotations

import math
import threading
import time
from contextlib import nullcontext
from types import SimpleNamespace

import numpy as np
import panel as pn
import param

from rollover import Scenario
from rollover.parameters import by_name
from rollover.uncertainty import defaults
from rollover.uncertainty import (DEFAULT_SPREADS, InputUncertainty, Normal, Spread, Uniform, default_uncertainty,
                                  uncertainty_analysis)

from .control_card import ControlCard
from .scheduler import TEXT_DELAY_MS
from .data import coach_copy
from .tables import html_text
from .uncertainty_charts import band_plot, elasticity_chart, sensitivity_chart, speed_histogram
from .uncertainty_data import empty_data, plot_data, spreads_table_html, summary_html
from .uncertainty_figures import BAND_FIGURES, COLORS, FIGURE_PARTS, FIGURES, V2_FIGURES, build_figure, static_models
from .uncertainty_worker import N_SOBOL_CVS, analysis_kwargs as _analysis_kwargs, error_text as _error_text
from .uncertainty_worker import on_session as _on_session, outcome as _outcome, warm_later as _warm_later
from .uncertainty_worker import worker as _worker

__all__ = ["UncertaintyView", "plot_data", "speed_histogram", "sensitivity_chart", "elasticity_chart", "band_plot",
           "static_models", "build_figure", "spreads_table_html", "FIGURES", "DEFAULT_N_SAMPLES", "DEFAULT_N_V2",
           "COLORS"]

esc = html_text

#: Default sample counts: the library's (rollover.uncertainty.defaults, also the CLI's and the report's);
#: ~0.5–0.7 s of server compute here, the V2 Sobol' indices the largest part.
DEFAULT_N_SAMPLES = defaults.N_SAMPLES
DEFAULT_N_V2 = defaults.N_V2
DEFAULT_N_SOBOL_V2 = defaults.N_SOBOL_V2


#: A served session's first view: the CVS histogram in the tab's own turn, then each of these groups in
#: reading order, its figures made one per event-loop turn off the page and put into the page together in
#: one more turn (the card of controls with the first group). Each group costs the browser one layout of
#: the tab; one group for all held the server's loop for ~0.4 s, and the page for over a second.
LATER_GROUPS = (("v2_hist", "cvs_sens", "v2_sens"), ("elasticities", "obstacle_band", "two_vehicle_band"))
#: The order in which the first view builds the figures.
BUILD_ORDER = ("cvs_hist",) + sum(LATER_GROUPS, ())
#: Said on the tab while the V2 part is computed.
V2_PENDING_TEXT = ("V2 (§3.2, 180° roll) is still being computed: its histogram, its indices and P(180° roll) "
                   "follow in a moment; the CVS figures, the k_G bands and P(90° roll) are up to date.")


# ---- the view ----------------------------------------------------------------------------------------
def _default(name, coach=None):
    return (default_uncertainty(coach) if coach is not None else DEFAULT_SPREADS)[name].distribution


#: The vehicle parameters' declarations (titles, units and ranges of the spread controls).
_P = by_name()

class UncertaintyView(pn.viewable.Viewer):
    """Spreads, sample counts and the Uncertainty tab's figures for a :class:`~rollover.Scenario`.

    It does not watch the scenario itself: the dashboard calls :meth:`update` when the vehicle, V_y0,
    the variant or the Δt range change while its tab is shown (a standalone view: call it yourself).
    A change of its own controls recomputes while ``active``.

    Parameters
    ----------
    scenario : rollover.Scenario
        The state (the dashboard's own object).

    Attributes
    ----------
    data : dict
        The last :func:`plot_data` (a placeholder before the first :meth:`update`).
    result : rollover.uncertainty.UncertaintyResult or None
    n_updates : int
        How many times the analysis ran (tests check that a hidden tab computes nothing).
    """

    scenario = param.ClassSelector(class_=Scenario, default=None, doc="The scenario analysed.")
    mass_sigma = param.Number(2.0, bounds=(0.0, 20.0), label=f"{_P['mass'].title}: σ [% of m]")
    track_sigma = param.Number(5.0, bounds=(0.0, 100.0), label=f"{_P['track'].title}: σ [mm]")
    cg_height_sigma = param.Number(2.0, bounds=(0.0, 20.0), label=f"{_P['cg_height'].title}: σ [% of H_g]")
    roll_inertia_sigma = param.Number(5.0, bounds=(0.0, 50.0), label=f"{_P['roll_inertia'].title}: σ [% of I_xx]")
    # the ranges' ends within the parameter's physical range; the soft bounds are this slider's own
    k1_range = param.Range((1.0 / 3.0, 0.6), bounds=_P["k1"].bounds, softbounds=(0.2, 1.0),
                           label=f"{_P['k1'].title}: uniform range [{_P['k1'].unit_text}]")
    body_height_range = param.Range((3.0, 3.5), bounds=_P["body_height"].bounds, softbounds=(2.0, 4.5),
                                    label=f"{_P['body_height'].title}: uniform range [{_P['body_height'].unit_text}]")
    # short labels (they sit side by side); what each count means is the widget's description
    n_samples = param.Integer(DEFAULT_N_SAMPLES, bounds=(64, 65536), label="Monte Carlo samples [-]",
                              doc="Samples of CVS and of the k_G bands (vectorised).")
    n_v2 = param.Integer(DEFAULT_N_V2, bounds=(0, 4096), label="V2 samples [-]",
                         doc="How many of the samples also get V2 (§3.2, ~0.2 ms each).")
    n_sobol_v2 = param.Integer(DEFAULT_N_SOBOL_V2, bounds=(0, 1024), label="V2 Sobol' base samples N [-]",
                               doc="0: linearised variance shares instead of Sobol' indices; else at least 32.")
    component = param.Selector(default="y", objects=["y", "z"], label="§2.2 band component",
                               doc="The force component of the two-vehicle band: k_Gy or k_Gz.")
    seed = param.Integer(0, bounds=(0, None), label="Seed [-]")
    active = param.Boolean(True, precedence=-1, doc="Shown: a change of the controls recomputes; hidden, it "
                           "only marks the view stale (the dashboard sets it from its tabs).")

    _SPREADS = ("mass_sigma", "track_sigma", "cg_height_sigma", "roll_inertia_sigma", "k1_range",
                "body_height_range")
    _SETTINGS = ("n_samples", "n_v2", "n_sobol_v2", "component", "seed")

    def __init__(self, **params):
        if params.get("scenario") is None:
            params["scenario"] = Scenario()
        super().__init__(**params)
        self.data = empty_data()
        self.result = None
        self.error = ""
        self.n_updates = 0
        self.n_partial_updates = 0  # updates that recomputed only the k_G bands and the probabilities
        self._result_key = None
        self._requested = None  # (speeds key, impact key) of the analysis shown or being computed
        self.last_seconds = math.nan
        self.stale = True
        self._following = False
        self._figures = None  # {key: TabFigure}, made when first shown
        self._slots = {}  # {key: (row, index)}: where each figure goes in the layout
        self._turns = []  # the parts of the first view still to build, one per event-loop turn
        self._attach = []  # what puts the parts built in those turns into the page (with the next group)
        self._turning = False
        self._rest_generation = 0  # the deferred rest of a whole update (see _push)
        self._layout = None
        self._controls = None  # the ControlCard of the spreads and counts, made when first shown
        self._v2_data = self.data  # what the V2 figures show (the last V2 while a new one is computed)
        self._generation = 0  # counts the analyses started; a V2 result of an older one is dropped
        self._v2_generation = None  # the analysis whose V2 part is being computed in the worker
        self._v2_future = None
        self.n_superseded = 0  # V2 results dropped because a newer change had superseded them
        self._idle = threading.Event()
        self._idle.set()
        self.param.watch(self._on_settings, list(self._SPREADS + self._SETTINGS))
        if _session_document() is not None:
            _warm_later()

    # ---- the spreads --------------------------------------------------------------------------
    def uncertainty(self):
        """The :class:`~rollover.uncertainty.InputUncertainty` of the controls, each with its basis."""
        coach = self.scenario.coach
        defaults = default_uncertainty(coach)
        chosen = dict(mass=Normal(self.mass_sigma / 100, relative=True), track=Normal(self.track_sigma / 1000),
                      cg_height=Normal(self.cg_height_sigma / 100, relative=True),
                      roll_inertia=Normal(self.roll_inertia_sigma / 100, relative=True),
                      k1=Uniform(*self.k1_range), body_height=Uniform(*self.body_height_range))
        spreads = {}
        for name, dist in chosen.items():
            default = defaults[name]
            if _same(dist, default.distribution):
                spreads[name] = default
            else:
                spreads[name] = Spread(dist, f"User value (default {default.distribution.describe()}; its basis: "
                                             f"{default.basis})")
        return InputUncertainty(spreads)

    def _follow_body_height(self):
        """The default H range belongs to the coach: move it when the coach's H leaves the range."""
        h = self.scenario.coach.body_height
        lo, hi = self.body_height_range
        if not lo <= h <= hi:
            d = _default("body_height", self.scenario.coach)
            self._following = True  # the widget shows the new range; no second analysis
            try:
                self.body_height_range = (d.low, d.high)
            finally:
                self._following = False

    # ---- compute -----------------------------------------------------------------------------
    @property
    def v2_pending(self):
        """True while the §3.2 V2 part of the shown analysis is still being computed (a served session)."""
        return self._v2_generation is not None

    def update(self):
        """Bring the analysis up to date with the scenario and the controls, and show it (when shown).

        Nothing changed since the analysis shown or being computed: nothing is done. Only the impact
        changed: the bands and probabilities, here and now. Otherwise, in a served session,
        the CVS part (CVS, its indices, the k_G bands, P(90°)) here and now if it is small (up to
        :data:`CVS_IN_SESSION_MAX_SAMPLES` samples: a few tens of ms), else in the worker process first;
        then the whole analysis with the §3.2 V2 in the worker, shown when it arrives unless a newer
        change has superseded it (:meth:`wait` blocks until then). Elsewhere the whole analysis here.
        Returns :attr:`data` (in a served session, the data shown so far)."""
        t0 = time.perf_counter()
        self._follow_body_height()
        request = self._analysis_request()
        keys = (request["key"], request["impact_key"])
        if keys == self._requested and not self.error:
            return self.data  # shown or in the worker already (a served tab computes when first shown)
        self._requested = keys
        if self.result is not None and request["key"] == self._result_key:
            self._show(request, *self._compute(request, partial=True), t0, partial=True)
            return self.data
        self._supersede_v2()
        doc = _session_document()
        wants_v2 = bool(request["n_v2"] or request["n_sobol_v2"])
        here = request["n_samples"] <= CVS_IN_SESSION_MAX_SAMPLES
        if doc is None or (here and not wants_v2):
            self._show(request, *self._compute(request), t0)
            return self.data
        generation = self._v2_generation = self._generation
        self._idle.clear()
        cvs_part = dict(request, n_v2=0, n_sobol_v2=0)
        if here:
            self._cvs_arrived(doc, request, generation, *self._compute(cvs_part), t0)
            return self.data
        self._show_status("Computing the analysis for the new inputs…")
        if wants_v2:
            self._submit(doc, cvs_part, lambda *outcome: self._cvs_arrived(doc, request, generation, *outcome, t0))
        else:
            self._submit(doc, request, lambda *outcome: self._v2_arrived(request, generation, *outcome, t0))
        return self.data

    def wait(self, timeout=None):
        """Block until the V2 part of a served analysis has been shown (tests, scripts). True if it has."""
        return self._idle.wait(timeout)

    def _supersede_v2(self):
        """A new analysis starts: the one in flight, if any, is cancelled if the worker has not started it
        and in any case never shown (its generation is no longer the current one)."""
        self._generation += 1
        if self._v2_future is not None:
            self._v2_future.cancel()
        self._v2_future = None
        self._v2_generation = None
        self._idle.set()

    def _submit(self, doc, request, then):
        """The analysis of ``request`` in the worker process; ``then(result, error)`` on the session."""
        def arrived(future):  # on the pool's thread: only hand the outcome over to the session
            outcome = (None, "") if future.cancelled() else _outcome(future)
            _on_session(doc, then, *outcome)

        try:
            future = _worker().submit(uncertainty_analysis, request["coach"], request["uncertainty"],
                                      **_analysis_kwargs(request))
        except Exception as exc:  # noqa: BLE001 - e.g. a worker that died: say so, never a dead tab
            then(None, f"Uncertainty analysis failed: {type(exc).__name__}: {exc}")
            return
        self._v2_future = future
        future.add_done_callback(arrived)

    def _current(self, generation):
        """True if ``generation`` is the analysis in flight (else it was superseded: counted, dropped)."""
        if generation != self._v2_generation:
            self.n_superseded += 1
            return False
        return True

    def _cvs_arrived(self, doc, request, generation, result, error, t0):
        """The CVS part of ``request``: shown (unless superseded), then the whole analysis in the worker."""
        if not self._current(generation):
            return
        if result is None:
            self._v2_generation = None
            self._idle.set()
            self._show(request, None, error, t0)
            return
        self._show(*self._at_now(request, result, error), t0)
        self._submit(doc, request, lambda *outcome: self._v2_arrived(request, generation, *outcome, t0))

    def _v2_arrived(self, request, generation, result, error, t0):
        """The worker's whole analysis of ``request``: shown unless superseded."""
        if not self._current(generation):
            return
        self._v2_future = None
        self._v2_generation = None
        self._show(*self._at_now(request, result, error), t0, counted=False)
        self._idle.set()

    def _at_now(self, request, result, error):
        """(request, result, error) at the impact of now: V_y0 (or Δt, §2.2) may have moved while the
        worker computed, which only the bands and the probabilities depend on."""
        now = self._analysis_request()
        if result is None or now["key"] != request["key"] or now["impact_key"] == request["impact_key"]:
            return request, result, error
        try:
            return now, result.at_impact(now["coach"], **now["impact"]), error
        except (ValueError, RuntimeError) as exc:
            return request, None, _error_text(exc)

    def _analysis_request(self):
        """Everything the analysis reads, copied on the session's thread (the worker never reads params)."""
        s = self.scenario
        lo, hi = sorted((s.duration_min, s.duration_max))
        return dict(key=self._speeds_key(), coach=coach_copy(s.coach), uncertainty=self.uncertainty(),
                    n_samples=self.n_samples, n_v2=self.n_v2, n_sobol_v2=self.n_sobol_v2, seed=self.seed,
                    impact=dict(lateral_speed=s.lateral_speed, variant=s.variant, friction=s.friction,
                                component=self.component, durations=np.geomspace(lo, hi, 60)),
                    impact_key=(s.lateral_speed, s.variant, s.friction, self.component, lo, hi),
                    scenario=SimpleNamespace(variant=s.variant, coach=SimpleNamespace(
                        inertia_source=s.coach.inertia_source)))

    def _compute(self, request, partial=False):
        """(result, error text): the analysis of ``request`` here (partial: the last result at the new impact)."""
        try:
            if partial:
                return self.result.at_impact(request["coach"], **request["impact"]), ""
            return uncertainty_analysis(request["coach"], request["uncertainty"], **_analysis_kwargs(request)), ""
        except (ValueError, RuntimeError) as exc:
            return None, _error_text(exc)

    def _show(self, request, result, error, t0, partial=False, counted=True):
        """Take ``result`` (None: keep the last one) and ``error`` as the analysis shown, and show them."""
        self.error = error
        if result is not None:
            self.result = result
            self._result_key = request["key"]
            self.data = plot_data(result, request["scenario"])
            if not self.v2_pending:
                self._v2_data = self.data
        if counted:
            self.n_updates += 1
            self.n_partial_updates += partial and result is not None
        self.stale = False
        self._push(partial)
        self.last_seconds = time.perf_counter() - t0

    def _speeds_key(self):
        """What the speed distributions, elasticities and Sobol' indices depend on (not the impact)."""
        coach = self.scenario.coach
        return (tuple(coach.to_dict()["parameters"].items()),
                tuple(getattr(self, k) for k in self._SPREADS + ("n_samples", "n_v2", "n_sobol_v2", "seed")))

    def _figure_data(self, key):
        """The data figure ``key`` shows: the V2 ones keep the last V2 while a new one is computed."""
        return self._v2_data if key in V2_FIGURES else self.data

    def _push(self, partial=False):
        """Show :attr:`data`: the figures' sources assigned in place (only the bands after a partial update).

        In a served session a whole update paints the CVS histogram now and the other figures and the
        texts :data:`~dashboards.scheduler.TEXT_DELAY_MS` later (as the dashboard's other tabs do with
        their text): the browser paints the histogram first, not after laying out every figure and pane."""
        if self._layout is None:
            return
        doc = _session_document()
        first_only = doc is not None and not partial and bool(self._figures)
        with pn.io.hold():
            if self._figures is None:
                self._build_figures()
            elif first_only:
                self._update_figures([key for key in self._figures if key == BUILD_ORDER[0]])
            else:
                self._update_figures([key for key in self._figures if key in BAND_FIGURES or not partial])
            if not first_only:
                self._push_texts(partial)
        if first_only:
            self._rest_generation += 1
            _on_session(doc, self._push_rest, self._rest_generation, delay_ms=TEXT_DELAY_MS)

    def _push_rest(self, generation):
        """The figures other than the CVS histogram and the texts of a whole update (unless a newer one
        has rescheduled them)."""
        if generation != self._rest_generation:
            return
        with pn.io.hold():
            self._update_figures([key for key in self._figures if key != BUILD_ORDER[0]])
            self._push_texts(False)

    def _update_figures(self, keys):
        for key in keys:
            self._figures[key].update(self._figure_data(key))

    def _push_texts(self, partial):
        p = self._panes
        p["error"].object = f"**No uncertainty analysis for these inputs:** {self.error}" if self.error else ""
        p["error"].visible = bool(self.error)
        self._show_status(V2_PENDING_TEXT if self.v2_pending else "")
        text = summary_html(self.data, v2_pending=self.v2_pending)
        if p["summary"].object != text:
            p["summary"].object = text
        if not partial:
            text = spreads_table_html(self.data["spreads"])
            if p["spreads"].object != text:
                p["spreads"].object = text
            if self._controls is not None:
                notes = self._basis_notes()
                if notes != self._controls.notes:
                    self._controls.notes = notes

    def _show_status(self, text):
        """The status line (always in the layout: showing or hiding a pane makes the browser lay out the
        whole tab again)."""
        if self._layout is None:
            return
        html = f'<p class="rv-u-status" role="status">{esc(text)}</p>'
        pane = self._panes["status"]
        if pane.object != html:
            pane.object = html

    def _on_settings(self, *events):
        if self._following:
            return
        if self.active:
            self.update()
        else:
            self.stale = True

    def _basis_notes(self):
        return {f"basis_{name}": self._basis_text(name) for name in self._SPREADS}

    def _basis_text(self, name):
        key = name.rsplit("_", 1)[0]
        spread = self.uncertainty()[key]
        return f'<div class="rv-ctl-note" data-basis="{esc(key)}">{esc(spread.basis)}</div>'

    # ---- layout ------------------------------------------------------------------------------
    def __panel__(self):
        if self._layout is None:
            self._layout = self._build()
            if self.active and _session_document() is not None and self.result is None:
                # a served tab opened: computed now, so that the tab's first message to the page carries
                # the CVS histogram with its data (one layout of the tab in the browser, not two)
                self.update()
            elif self.active:  # standalone (a notebook): shown now; in the dashboard, when its tab opens
                self._push()
        return self._layout

    def _build(self):
        """The tab's layout; its controls and figures are added by :meth:`_in_turns`."""
        p = self._panes = {}
        p["error"] = pn.pane.Alert("", alert_type="danger", visible=False, sizing_mode="stretch_width")
        p["status"] = pn.pane.HTML('<p class="rv-u-status" role="status"></p>', sizing_mode="stretch_width")
        p["summary"] = pn.pane.HTML("", sizing_mode="stretch_width", css_classes=["rv-u-summary"])
        p["spreads"] = pn.pane.HTML("", sizing_mode="stretch_width", css_classes=["rv-u-spreads"])
        self._figure_area = pn.Column(sizing_mode="stretch_width", css_classes=["rv-u-figures"])
        intro = pn.pane.Markdown(
            "How sure is the number? The inputs below carry distributions (normal: σ; uniform: range, truncated "
            "to the parameter's bounds), each with its basis; the Monte Carlo (seeded Sobol' sample) propagates "
            "them to CVS, V2 and the k_G bands, the indices say which input matters most "
            "(the method: docs/uncertainty.md).", sizing_mode="stretch_width")
        # the card keeps about its final height until its controls arrive (the figures below do not jump)
        holder = pn.Column(sizing_mode="stretch_width", min_height=CONTROLS_HEIGHT, margin=0)

        def make_controls():  # the spreads and counts as one card of native inputs, each spread with its basis
            card = self._controls = ControlCard("Spreads and samples", self._control_widgets(),
                                                css_classes=["rv-u-controls"])
            card.notes = self._basis_notes()

        def show_controls():
            holder.objects, holder.min_height = [self._controls], None

        self._in_turns([make_controls])
        if self._controls is not None:  # made now (outside a server): shown now
            show_controls()
        else:
            self._attach.append(show_controls)
        return pn.Column(
            intro, holder, p["error"], p["status"], p["summary"], self._figure_area,
            pn.Card(p["spreads"], title="Spreads with their basis", sizing_mode="stretch_width", collapsed=True),
            sizing_mode="stretch_width", css_classes=["rv-uncertainty"])

    def _control_widgets(self):
        """``(key, kind, widget, keyboard step, note)`` of each control: a spread above its basis, then the
        sample counts and the band's component. The widgets hold the values (linked to this view's
        parameters); the page draws them in one :class:`~dashboards.control_card.ControlCard`."""
        controls = []
        for name in self._SPREADS:
            par = self.param[name]
            key = f"u-{name}"
            if isinstance(par, param.Range):
                w = pn.widgets.EditableRangeSlider.from_param(par, step=0.01, format="0[.]000", css_classes=[f"rv-w-{key}"])
                controls.append((key, "range", w, None, f"basis_{name}"))
            else:
                w = pn.widgets.FloatSlider.from_param(par, step=0.5 if name == "track_sigma" else 0.1,
                                                      css_classes=[f"rv-w-{key}"])
                controls.append((key, "slider", w, (w.end - w.start) / 100, f"basis_{name}"))
        for k in ("n_samples", "n_v2", "n_sobol_v2"):
            controls.append((f"u-{k}", "number", pn.widgets.IntInput.from_param(self.param[k], css_classes=[f"rv-w-u-{k}"],
                                                                                description=self.param[k].doc), None, None))
        controls.append(("u-component", "select", pn.widgets.Select.from_param(
            self.param.component, css_classes=["rv-w-u-component"], description=self.param.component.doc), None, None))
        return controls

    def _build_figures(self):
        """The Bokeh figures (:class:`TabFigure`, sources updated in place from then on), each in a slot
        of its size, in :data:`BUILD_ORDER`."""
        self._figures = {}
        slots = {key: pn.Spacer(height=FIGURE_PARTS[key][0].HEIGHT, sizing_mode="stretch_width") for key in FIGURES}
        rows = [pn.Row(slots["cvs_hist"], slots["v2_hist"], sizing_mode="stretch_width"),
                pn.Row(slots["cvs_sens"], slots["v2_sens"], sizing_mode="stretch_width"),
                pn.Row(slots["elasticities"], sizing_mode="stretch_width"),
                pn.Row(slots["obstacle_band"], slots["two_vehicle_band"], sizing_mode="stretch_width")]
        self._slots = {key: (row, list(row).index(slot)) for row in rows for key, slot in slots.items() if slot in row}
        self._figure_area[:] = rows
        first = BUILD_ORDER[0]
        self._make_figure(first)  # in the tab's own turn: its first message to the page shows the histogram
        self._show_figure(first)
        for group in LATER_GROUPS:
            self._in_turns([lambda key=key: self._make_figure(key) for key in group]
                           + [lambda group=group: self._attach_group(group)])

    def _make_figure(self, key):
        """Figure ``key`` and its pane, not yet in the page (updated in place like the shown ones)."""
        fig = self._figures[key] = build_figure(key, self._figure_data(key))
        self._panes[key] = pn.pane.Bokeh(fig.figure, sizing_mode="stretch_width", css_classes=[f"rv-u-{key}"])

    def _show_figure(self, key):
        row, index = self._slots[key]
        row[index] = self._panes[key]

    def _attach_group(self, keys):
        """Figures ``keys`` (made in the turns before) and the parts waiting in :attr:`_attach` put into
        the page at once: one message, so the browser lays the tab out once for them, not once per part
        (each layout of the tab costs the page a few hundred ms, and it paints its figures again)."""
        steps, self._attach = self._attach + [lambda key=key: self._show_figure(key) for key in keys], []
        doc = _session_document()
        # one recomputation of the document's models at the end, not one per part (each walks them all)
        with pn.io.hold(), (doc.models.freeze() if doc is not None else nullcontext()):
            for step in steps:
                step()

    def _in_turns(self, steps):
        """Run ``steps`` (callables) after the ones queued before: in a served session one per turn of the
        event loop, :data:`BUILD_GAP_MS` apart; elsewhere now. The loop is shared by every session, and the
        whole tab built in one turn held it for a second or more (another session's slider waited)."""
        doc = _session_document()
        if doc is None:
            for step in steps:
                step()
            return
        self._turns.extend(steps)
        if not self._turning:
            self._turning = True
            _on_session(doc, self._next_turn, doc, delay_ms=FIRST_TURN_DELAY_MS)

    def _next_turn(self, doc):
        if self._turns:
            self._turns.pop(0)()
        if self._turns:
            _on_session(doc, self._next_turn, doc, delay_ms=BUILD_GAP_MS)
        else:
            self._turning = False


#: The largest CVS part computed on the session's thread (1024 samples: ~25 ms; more goes to the worker) [-].
CVS_IN_SESSION_MAX_SAMPLES = 4096
#: About the height of the card of controls [px] (kept while they are built).
CONTROLS_HEIGHT = 620
#: Milliseconds between the turns of a first view (other sessions' events are served in between) [ms].
BUILD_GAP_MS = 30
#: The turns after the tab's own start this much later: the browser lays out the tab and paints the CVS
#: histogram first (0.25–0.5 s here, more under load), and a message of figures arriving meanwhile holds
#: that paint back; the first group then follows ~0.25 s of turns later still [ms].
FIRST_TURN_DELAY_MS = 500


def _session_document():
    """The served session's document, or None (a notebook, a script, the tests: compute in place)."""
    doc = pn.state.curdoc
    return doc if doc is not None and doc.session_context is not None else None


def _same(a, b):
    """Two distributions equal to rounding (the controls' floats against the defaults)."""
    if type(a) is not type(b) or a.relative != b.relative:
        return False
    fields = ("sigma",) if isinstance(a, Normal) else ("low", "high")
    return all(math.isclose(getattr(a, f), getattr(b, f), rel_tol=1e-9, abs_tol=1e-12) for f in fields)
