"""The dashboard's views of the scenario: one figure family, the critical-speed table, the paper check,
the validity message, the control notes and the equations.

Each is a Panel :class:`~panel.viewable.Viewer` pointing at the :class:`rollover.Scenario` (the
store of Panel's "structure a data store" pattern) and owning its panes as attributes. They do not
watch the scenario themselves: the dashboard's :class:`~dashboards.scheduler.Scheduler` decides
when each is recomputed (``update()``: the plots) and when its text is set (``update_text()``).
No physics here.
"""
from __future__ import annotations

import html
import math

import numpy as np
import panel as pn
import param

from rollover import Scenario, to_kmh
from rollover.notes import (PRINTED_VARIANT_LABEL, control_notes, invalid_combination_note, model_error_note,
                            outcome_lead, provenance_note)
from rollover.outcome import outcome_predicate

from . import figures as F
from .accessibility import ALERT_CSS, WRAP_CSS
from .dashboard_common import CONTROL_NOTES, CSS, LazyMessage, _html
from .motion_figure import MotionFigure
from .data import critical_speed_data
from .sections import EQUATIONS, MATH_CSS, paper_check_html
from .tables import notes_html, speed_table_html, standards_html

__all__ = ["figure_pane", "FigureView", "FamilyView", "SpeedTableView", "PaperCheckView", "ValidityView", "ControlNotes", "EquationsView",
           "empty_data"]


def figure_pane(fig):
    """One Bokeh pane showing ``fig`` (a figure object of :mod:`dashboards.figures`) and, where it has one, its
    legend beside it, both in one Bokeh ``Row`` that wraps the legend below the plot under 900 px.

    (One Panel object, where a Panel Row of a plot pane and a legend pane is three: each costs a served session
    about 1.5 ms to make, render and discard; the page gets the same Bokeh Row.)"""
    from bokeh.models import Row

    legend = getattr(fig, "legend", None)
    if legend is None:
        return pn.pane.Bokeh(fig.figure, sizing_mode="stretch_width")
    row = Row(children=[fig.figure, legend], sizing_mode="stretch_width", margin=0, align="start",
              min_width=(fig.figure.min_width or 0) + legend.width, stylesheets=[WRAP_CSS])
    return pn.pane.Bokeh(row, sizing_mode="stretch_width", margin=0)


def empty_data(family, scenario):
    """The shape of a family's data with every curve NaN (shown while the model refuses the inputs)."""
    s = scenario
    d = family.data(Scenario(duration_min=s.duration_min, duration_max=s.duration_max, n_durations=s.n_durations))
    if not family.is_curve:
        return d
    d = dict(d, bands=[], notes=[])
    d["curves"] = [dict(c, k=np.full(d["dt"].size, np.nan), status=np.zeros(d["dt"].size, dtype=np.int8))
                   for c in d["curves"]]
    return d


class FigureView(pn.viewable.Viewer):
    """A view of the scenario whose figure is built on first need (:meth:`build` of the subclass sets
    ``figure``) and whose Δt axis follows ``log_x`` in place once built."""

    scenario = param.ClassSelector(class_=Scenario, doc="The scenario shown.")
    output_backend = param.Selector(default="canvas", objects=["canvas", "webgl", "svg"])
    log_x = param.Boolean(default=True, doc="Log Δt axis (switched in place on a built curve figure).")

    def __init__(self, **params):
        super().__init__(**params)
        self.figure = None
        self.param.watch(self._on_log_x, "log_x")

    @property
    def built(self):
        return self.figure is not None

    def has_dt_axis(self):
        return True

    def _on_log_x(self, event):
        if self.built and self.has_dt_axis():
            self.figure.set_log_x(event.new)


def _state(scenario):
    """Every value the scenario's results depend on (its own parameters and its coach's), to compare."""
    own = tuple((k, v) for k, v in scenario.param.values().items() if k not in ("coach", "name"))
    return own + tuple(scenario.coach.param.values().items())


class FamilyView(FigureView):
    """One figure family (:class:`dashboards.families.FigureFamily`): its variant note, plot, legend,
    the motion's frame player and its notes.

    The figure and its panes are built by :meth:`build` (in a server session, when its tab is first
    opened); ``figure`` is the figure object (``.figure``, ``.sources``), ``plotted`` the data last
    pushed into it.
    """

    def __init__(self, family, **params):
        super().__init__(**params)
        self.family = family
        self.key = family.key
        self.figure = self.plot = self.notes = self.variant_note = self.player = None
        self.plotted = None
        self._notes_text = ""
        self._built_from = None  # (scenario state, data) the figure was built with

    def has_dt_axis(self):
        return self.family.is_curve

    def build(self):
        """Make the figure and its panes (once)."""
        if self.built:
            return
        fam = self.family
        try:
            first = fam.data(self.scenario)
            self._built_from = (_state(self.scenario), first)  # the first update shows these, not computed again
        except ValueError:
            first = empty_data(fam, self.scenario)
        fig = fam.builder(fam.key, first, output_backend=self.output_backend, log_x=self.log_x, dashboard=True)
        self.plot = figure_pane(fig)
        motion = isinstance(fig, MotionFigure)
        self.notes = _html(f"rv-notes-{fam.key}")
        if motion:
            self.notes.css_classes = [f"rv-notes-{fam.key}", "rv-motion-info"]
            self.player = self._player(fig)
        if fam.variant_note:
            self.variant_note = pn.pane.Alert("", alert_type="warning", stylesheets=[ALERT_CSS],
                                              sizing_mode="stretch_width", css_classes=["rv-variant-note"])
        self.figure = fig

    @staticmethod
    def _player(motion_figure):
        """The motion's frame player: a CustomJS draws the frame in the browser (no round trip)."""
        player = pn.widgets.Player(label="Motion frame", start=0, end=1, value=0, step=1, interval=40,
                                   loop_policy="once", show_loop_controls=False, css_classes=["rv-w-player"],
                                   sizing_mode="stretch_width")
        mf = motion_figure
        player.jscallback(value=MotionFigure.FRAME_JS, args=dict(frames=mf.frames, body=mf.body, cg=mf.cg,
                                                                   label=mf.label))
        return player

    def parts(self):
        """What the view shows, in order (a tab holds them directly, with no Column of their own)."""
        self.build()
        parts = [self.variant_note] if self.variant_note is not None else []
        parts.append(self.plot)
        if self.player is not None:
            parts.append(self.player)
        parts.append(self.notes)
        return parts

    def __panel__(self):
        return pn.Column(*self.parts(), sizing_mode="stretch_width")

    def data_now(self):
        """The data the figure shows for the current scenario (``{"error": ...}`` where the model refuses it)."""
        try:
            return self.family.data(self.scenario)
        except ValueError as exc:
            return dict(error=str(exc))

    def update(self):
        """Recompute the data and push it into the figure; the notes follow with :meth:`update_text`."""
        try:
            self._update()
        except Exception as exc:  # noqa: BLE001 - a slow §3.2 model failure must not break the page
            if not self.family.deferred:
                raise
            self._notes_text = notes_html([], model_error_note(exc))

    def _update(self):
        fam, fig, s = self.family, self.figure, self.scenario
        built_from, self._built_from = self._built_from, None
        try:
            data = built_from[1] if built_from is not None and built_from[0] == _state(s) else fam.data(s)
        except ValueError as exc:  # parameters the model rejects: blank figure, the reason as its note
            fig.update(empty_data(fam, s))
            self.plotted = None
            self._notes_text = notes_html([], str(exc))
            return
        fig.update(data)
        self.plotted = data
        if self.player is not None:
            self.player.param.update(end=max(fig.n_frames - 1, 1), value=0)
        vnote = data.get("variant_note")
        if self.variant_note is not None:
            self.variant_note.alert_type = "warning" if s.variant == "printed" else "info"
            text = (PRINTED_VARIANT_LABEL if s.variant == "printed" else "") + (vnote or "")
            if self.variant_note.object != text:
                self.variant_note.object = text
        text = notes_html([n for n in data.get("notes", []) if n != vnote])  # the variant note has its own alert
        if data.get("outcome"):  # the §3.2 motion: the outcome first
            text = (f'<p>{html.escape(outcome_lead(float(to_kmh(s.lateral_speed))))}'
                    f'<b data-outcome>{html.escape(outcome_predicate(data["outcome"]))}</b>.</p>' + text)
        self._notes_text = text

    def update_text(self):
        if self.notes.object != self._notes_text:
            self.notes.object = self._notes_text


#: The table's heading, in its pane (a pane of its own was two Panel objects more per session).
SPEEDS_HEADING = '<div class="rv-speeds-heading"><b>Critical speeds</b> (Table 2 of the paper beside ours)</div>'


class SpeedTableView(pn.viewable.Viewer):
    """The critical-speed table (Table 2 of the paper beside ours) and the standards context of SSF."""

    scenario = param.ClassSelector(class_=Scenario, doc="The scenario shown.")

    def __init__(self, **params):
        super().__init__(**params)
        self.table = _html("rv-speed-table")
        self.standards = _html("rv-standards")

    def update(self):
        """(Nothing to plot: the table is text.)"""

    def update_text(self):
        d = critical_speed_data(self.scenario)
        text = SPEEDS_HEADING + speed_table_html(d["rows"], outcome=d["outcome"], lateral_speed_kmh=d["lateral_speed_kmh"],
                                                 error=d["error"])
        if self.table.object != text:
            self.table.object = text
        c = self.scenario.coach
        text = standards_html(c.track, c.cg_height, math.degrees(c.tilt_table_threshold().lift_off_angle))
        if self.standards.object != text:
            self.standards.object = text

    def __panel__(self):
        return pn.Column(self.table, self.standards, sizing_mode="stretch_width")


class PaperCheckView(pn.viewable.Viewer):
    """Every discrepancy of the paper at the current parameters (:func:`dashboards.sections.paper_check_html`)."""

    scenario = param.ClassSelector(class_=Scenario, doc="The scenario checked.")

    def __init__(self, **params):
        super().__init__(**params)
        self.pane = _html("rv-paper-check")

    def update(self):
        text = paper_check_html(self.scenario)
        if self.pane.object != text:
            self.pane.object = text

    def __panel__(self):
        return self.pane


class ValidityView(pn.viewable.Viewer):
    """The message shown while the coach's values are an impossible combination (hidden otherwise)."""

    scenario = param.ClassSelector(class_=Scenario, doc="The scenario checked.")

    def __init__(self, **params):
        super().__init__(**params)
        self.message_slot = LazyMessage(lambda: pn.pane.Alert("", alert_type="danger", visible=False,
                                                         sizing_mode="stretch_width", css_classes=["rv-check"]))

    @property
    def alert(self):
        """The message pane (made on first use)."""
        return self.message_slot.pane

    def update(self):
        try:
            self.scenario.coach.check()
        except ValueError as exc:
            self.message_slot.show(invalid_combination_note(exc))
        else:
            self.message_slot.show("")

    def __panel__(self):
        return self.alert


class ControlNotes(pn.viewable.Viewer):
    """The sidebar's notes under the controls (:func:`rollover.notes.control_notes`, the preset's provenance,
    and the notes ``more`` gives, e.g. the vehicle's): ``texts[note key]`` the HTML of each; each
    :class:`~dashboards.control_card.ControlCard` in ``cards`` shows its controls' notes."""

    scenario = param.ClassSelector(class_=Scenario, doc="The scenario described.")
    texts = param.Dict(default={}, doc="Note key -> its note (HTML; empty for none).")

    def __init__(self, more=None, **params):
        super().__init__(**params)
        self.cards = []
        self._more = dict(more or {})  # note key -> a callable giving its HTML (e.g. the vehicle's notes)

    def update(self):
        """(Nothing to plot: the notes are text.)"""

    def update_text(self):
        c = self.scenario.coach
        notes = control_notes(self.scenario)
        notes["preset"] = provenance_note(c.source, c.assumptions, c.g)
        self.texts = texts = {k: f'<div class="rv-ctl-note">{html.escape(notes[k])}</div>' if notes.get(k) else ""
                              for k in CONTROL_NOTES}
        texts.update({k: text() for k, text in self._more.items()})
        for card in self.cards:
            shown = {k: texts[k] for k in card.note_keys}
            if shown != card.notes:
                card.notes = shown

    def __panel__(self):
        return pn.Column(*self.cards, sizing_mode="stretch_width")  # the notes are shown by their cards


class EquationsView(pn.viewable.Viewer):
    """The implemented equations, typeset by KaTeX (static: built when first shown)."""

    def __panel__(self):
        items = []
        for title, eqs in EQUATIONS:
            items.append(pn.pane.HTML(f'<div class="rv-eq-title">{html.escape(title)}</div>', stylesheets=[CSS],
                                      margin=(8, 10, 0, 10)))
            for number, latex, note in eqs:
                row = [pn.pane.HTML(f"<b>{html.escape(number)}</b>", width=150, margin=(14, 10)),
                       pn.pane.LaTeX(f"$${latex}$$", renderer="katex", sizing_mode="stretch_width",
                                     css_classes=["rv-eq"], stylesheets=[MATH_CSS])]
                items.append(pn.Row(*row, sizing_mode="stretch_width"))
                if note:
                    items.append(pn.pane.HTML(f'<div class="rv-eq-note">{html.escape(note)}</div>', stylesheets=[CSS],
                                              margin=(0, 10, 4, 170)))
        return pn.Column(*items, sizing_mode="stretch_width", css_classes=["rv-equations"])
