"""The first screen: the coach's cross-section, the verdict in plain words, the speed bar and the V_y0 sweep.

Each part is a Panel :class:`~panel.viewable.Viewer` pointing at the :class:`rollover.Scenario`
(Panel's "structure a data store" pattern): it watches the scenario's and the coach's parameters
and updates itself in place. While ``active`` is False (its tab is hidden in a server session) a
part only marks itself stale and catches up when made active again: a pane that is not in the page
is never touched. Every sentence comes from :mod:`rollover.notes`; no physics here.
"""
from __future__ import annotations


import panel as pn
import param

from rollover import Scenario, to_kmh
from rollover.scenario import COACH_PARAMETERS, SCENARIO_PARAMETERS

from .cross_section_figure import CrossSectionFigure
from .dashboard_common import CSS
from .data import verdict_data
from .tables import verdict_html

__all__ = ["ScenarioView", "CrossSectionView", "VerdictView", "SweepControl"]

#: Parameters of a coach that change what the first screen shows.
_COACH_WATCHED = tuple(COACH_PARAMETERS)


class ScenarioView(pn.viewable.Viewer):
    """A view of a :class:`~rollover.Scenario` that redraws itself when the scenario changes.

    Subclasses implement ``_render()``. The watchers run after the dashboard's own (precedence 1),
    so the curves of a slider step are sent first.
    """

    scenario = param.ClassSelector(class_=Scenario, doc="The scenario shown.")
    active = param.Boolean(default=True, doc="Shown in the page: update on every change (else mark stale).")

    def __init__(self, **params):
        super().__init__(**params)
        self._stale = False
        self._coach = None
        self.scenario.param.watch(self._on_change, list(SCENARIO_PARAMETERS), precedence=1)
        self.scenario.param.watch(self._on_coach, "coach", precedence=1)
        self._watch_coach(self.scenario.coach)
        self.param.watch(self._on_active, "active")

    def _watch_coach(self, coach):
        if self._coach is not None:
            self._coach.param.unwatch(self._coach_watcher)
        self._coach = coach
        self._coach_watcher = coach.param.watch(self._on_change, list(_COACH_WATCHED), precedence=1)

    def _on_coach(self, event):
        self._watch_coach(event.new)
        self._on_change()

    def _on_change(self, *events):
        if self.active:
            with pn.io.hold():
                self._render()
            self._stale = False
        else:
            self._stale = True

    def _on_active(self, event):
        if event.new and self._stale:
            self._on_change()

    def _render(self):
        raise NotImplementedError


class CrossSectionView(ScenarioView):
    """The coach's cross-section (:class:`~dashboards.cross_section_figure.CrossSectionFigure`), an SVG drawing."""

    def __init__(self, **params):
        super().__init__(**params)
        s = self.scenario
        self.figure = CrossSectionFigure(s.coach, float(to_kmh(s.lateral_speed)))
        self._pane = pn.pane.HTML(self.figure.html, margin=(0, 4), css_classes=["rv-cross-section"],
                                  sizing_mode="stretch_width", max_width=480, min_width=280)

    def __panel__(self):
        return self._pane

    def _render(self):
        self.figure.update(self.scenario.coach, float(to_kmh(self.scenario.lateral_speed)))
        if self._pane.object != self.figure.html:
            self._pane.object = self.figure.html


class VerdictView(ScenarioView):
    """What the coach does at V_y0, in one sentence, with CVS and V2 and the speed bar.

    The critical speeds come from :func:`dashboards.data.critical_speed_rows` (once per set of coach
    values: a V_y0 step only runs the outcome at the new speed, shared with the table).
    """

    def __init__(self, **params):
        super().__init__(**params)
        self._pane = pn.pane.HTML("", stylesheets=[CSS], sizing_mode="stretch_width", css_classes=["rv-verdict-pane"],
                                  margin=(0, 8))
        self._render()

    def __panel__(self):
        return self._pane

    def text(self):
        return verdict_html(**verdict_data(self.scenario))

    def _render(self):
        text = self.text()
        if self._pane.object != text:
            self._pane.object = text


SWEEP_JS = """
const button = cb_obj.origin != null ? cb_obj.origin : cb_obj;  // (an event's model)
// the V_y0 slider: a control card's control (dashboards.control_card) or a Bokeh slider model
const key = SLIDER_CLASS.replace(/^rv-w-/, "");
const shown = ((window.__rollover_controls || {})[key] || []).filter((c) => c.el.isConnected);
const model = [...button.document.all_models].find(
  (m) => m.css_classes != null && m.css_classes.includes(SLIDER_CLASS) && "value" in m && "end" in m);
const slider = shown.length ? shown[shown.length - 1] : model == null ? null :
  {get: () => model.value, set: (v) => { model.value = v; }, start: model.start, end: model.end};
if (slider == null) { return; }
const all = window.__rollover_sweeps || (window.__rollover_sweeps = {});
const state = all[button.id] || (all[button.id] = {timer: null, direction: 1});
if (state.timer != null) {
  clearInterval(state.timer);
  state.timer = null;
  button.label = PLAY;
  return;
}
button.label = STOP;
state.timer = setInterval(() => {
  let v = slider.get() + state.direction * STEP;
  if (v >= slider.end) { v = slider.end; state.direction = -1; }
  else if (v <= slider.start) { v = slider.start; state.direction = 1; }
  slider.set(Math.round(v * 1e6) / 1e6);
}, PERIOD);
"""


#: The sweep button's own colours (white on #0b5cad, 6.6:1): a plain Bokeh button gets BokehJS's #428bca
#: (3.6:1) wherever no Panel design styles it.
SWEEP_CSS = (".bk-btn-primary { background-color: #0b5cad; border-color: #0a4f96; color: #ffffff; }"
             " .bk-btn-primary:hover, .bk-btn-primary:focus { background-color: #0a4f96; }")


class SweepControl(pn.viewable.Viewer):
    """One button that plays V_y0 across the slider's range and back, ``rate`` steps per second, until pressed again.

    The steps are made in the browser, on the V_y0 slider, as a drag would make them: Panel
    processes the latest value a client sent (never a backlog), so a slow page or a busy server
    only makes the steps coarser. (A periodic callback in the session pushed a step every tick
    whatever the page could draw: on a busy machine the page fell seconds behind, and V_y0 went
    on moving for seconds after "Stop".) The button is a plain Bokeh Button with a CustomJS (no
    Panel link, whose tags carry Python object ids: the served document stays the same in every
    process).
    """

    slider_class = param.String("rv-w-lateral_speed", doc="CSS class of the V_y0 slider [km/h] in the page.")
    step_kmh = param.Number(0.5, bounds=(0.01, 10.0), doc="V_y0 step per tick [km/h].")
    rate = param.Number(15.0, bounds=(1.0, 30.0), doc="Ticks per second [1/s].")

    PLAY, STOP = "▶ Play V_y0 sweep", "■ Stop V_y0 sweep"

    def __init__(self, **params):
        from bokeh.models import Button, CustomJS

        super().__init__(**params)
        code = (SWEEP_JS.replace("SLIDER_CLASS", repr(self.slider_class)).replace("PLAY", repr(self.PLAY))
                .replace("STOP", repr(self.STOP)).replace("PERIOD", str(int(round(1000.0 / self.rate))))
                .replace("STEP", repr(float(self.step_kmh))))
        self.callback = CustomJS(code=code)
        self.button = Button(label=self.PLAY, button_type="primary", css_classes=["rv-w-sweep"], width=190,
                             name="sweep", stylesheets=[SWEEP_CSS])
        self.button.js_on_event("button_click", self.callback)
        self._pane = pn.pane.Bokeh(self.button, margin=(5, 10))

    def __panel__(self):
        return self._pane
