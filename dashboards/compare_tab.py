"""The Compare tab as a view of the scenario: 2–4 vehicles side by side (:class:`CompareView`).

The data is :mod:`dashboards.compare_view`'s; this module holds the widgets and panes. The first
vehicle is the reference. The current vehicle is the scenario's coach; an uploaded vehicle file is
found in the ``uploaded`` mapping it shares with the dashboard's vehicle card.
"""
from __future__ import annotations

import panel as pn
import param

from rollover import Scenario, presets

from . import compare_view as CV
from . import families as FAM
from .dashboard_common import _html
from .tab_views import FigureView, figure_pane
from .tables import compare_table_html, html_text, notes_html

__all__ = ["CompareView"]


class CompareView(FigureView):
    """The vehicle choice, the comparison table, the §2.1 curves of each vehicle and their notes.

    The figure (``figure``, not among the dashboard's ``figures``: those are the families') is built
    by :meth:`build`, in a server session when the tab is first opened.
    """

    scenario = param.ClassSelector(class_=Scenario, doc="The scenario whose coach is the current vehicle.")

    def __init__(self, uploaded, **params):
        super().__init__(**params)
        self.uploaded = uploaded  # label -> (coach, metadata); the dashboard's vehicle card adds to it
        values = [p.name for p in map(presets.get_preset, presets.preset_names()) if p.kind == "values"]
        self.choice = pn.widgets.MultiChoice(label="Vehicles to compare (2–4; the first is the reference)",
                                             options=self.options(), max_items=CV.MAX_VEHICLES,
                                             value=[CV.CURRENT] + values[:1], css_classes=["rv-w-compare"],
                                             sizing_mode="stretch_width")
        self.table = _html("rv-compare-table")
        self.notes = _html("rv-notes-compare")
        self.figure = self.plot = None
        self.rows = None  # the comparison table's rows (None for fewer than two vehicles)
        self.plotted = None
        self._texts = ("", "")

    def build(self):
        if self.built:
            return
        data = CV.compare_data([], [], self.scenario.lateral_speed, self.scenario.durations())
        fig = FAM._curves(CV.COMPARE_KEY, data, output_backend=self.output_backend, log_x=self.log_x, dashboard=True)
        self.plot = figure_pane(fig)
        self.figure = fig

    def parts(self, csv_button=None):
        self.build()
        return [self.choice, self.table, self.plot,
                *([csv_button] if csv_button is not None else []), self.notes]

    def __panel__(self):
        return pn.Column(*self.parts(), sizing_mode="stretch_width")

    # ---- the vehicles ---------------------------------------------------------------------------
    def options(self):
        """{shown text: choice label}. Bokeh's MultiChoice lets Choices.js render an option as HTML
        (``allowHTML``), so the text it is given is the label escaped: a file named
        ``<img onerror=...>.json`` shows as those characters and runs nothing."""
        return {html_text(label): label for label in [CV.CURRENT] + presets.preset_names() + list(self.uploaded)}

    def vehicles(self):
        """(coaches, labels) of the compared vehicles, in the chosen order."""
        coaches, labels = [], []
        for label in self.choice.value:
            if label == CV.CURRENT:
                coaches.append(self.scenario.coach)
            elif label in self.uploaded:
                coaches.append(self.uploaded[label][0])
            else:
                coaches.append(presets.coach_from_preset(label))
            labels.append(label)
        return coaches, labels

    def report_vehicles(self):
        """The compared vehicles for the report (named by their choice labels), or None for fewer than two."""
        coaches, labels = self.vehicles()
        return CV.named_coaches(coaches, labels) if len(coaches) >= CV.MIN_VEHICLES else None

    # ---- updates --------------------------------------------------------------------------------
    def data_now(self):
        coaches, labels = self.vehicles()
        return CV.compare_data(coaches, labels, self.scenario.lateral_speed, self.scenario.durations())

    def update(self):
        self.build()
        coaches, labels = self.vehicles()
        s = self.scenario
        data = CV.compare_data(coaches, labels, s.lateral_speed, s.durations())
        self.figure.update(data)
        self.plotted = data
        if len(coaches) < CV.MIN_VEHICLES:
            table = notes_html([], f"Choose {CV.MIN_VEHICLES}–{CV.MAX_VEHICLES} vehicles to compare.")
            self.rows = None
        else:
            try:
                self.rows = CV.compare_rows(coaches, labels, s.lateral_speed)
                table = compare_table_html(self.rows)
            except (TypeError, ValueError) as exc:
                self.rows = None
                table = notes_html([], f"No comparison for these vehicles: {exc}")
        self._texts = (table, notes_html(data["notes"]))

    def update_text(self):
        for pane, text in zip((self.table, self.notes), self._texts):
            if pane.object != text:
                pane.object = text
