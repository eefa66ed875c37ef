"""The Panel dashboard: :class:`RolloverDashboard`, served by ``panel serve app.py``.

Built the way Panel's "structure a data store" tutorial builds an app: the
:class:`rollover.Scenario` (with its :class:`rollover.Coach`) is the store; every part of the page
is a :class:`~panel.viewable.Viewer` pointing at it and owning its panes (one
:class:`~dashboards.tab_views.FamilyView` per figure family of :mod:`dashboards.families`, the
critical-speed table, the paper check, Compare, Uncertainty, the engine check, the first screen's
cross-section and verdict); one :class:`~dashboards.scheduler.Scheduler` decides when each is
recomputed. The dashboard itself is the composition: controls (made from the parameter
declarations, :mod:`dashboards.controls`) + views + scheduler + layout (:mod:`dashboards.page_layout`).
It holds no physics.

The figures are plain Bokeh (:mod:`dashboards.figures`) whose ColumnDataSources are updated in
place, only the columns that changed, in one batch per change (``pn.io.hold``), so the user's zoom
and pan survive an update.

What keeps a slider step cheap (measured with benchmarks/bench_dashboard_latency.py, headless
Chromium without a GPU, where every visible Bokeh figure costs ~20 ms of repaint per update):

- one figure family per tab, and the page holds only the tabs seen, the open one shown;
  hidden views are marked stale and recomputed when their tab is opened; in a server session the
  other tabs are not even built until their first view, so a new session costs what its first tab
  shows; hidden messages and the engine check's results join the page when first shown;
- the legends are CheckboxGroups beside the plots that no update touches;
- titles and legend labels do not carry slider values (a title change re-lays out the figure);
- the table and the notes follow TEXT_DELAY_MS after the last change (in a server session), the
  §3.2 views and the paper check a tick after the plots: the curves go first;
- the Canvas backend (WebGL through software rendering was 2.5–3.5× slower here).

Every value a client sends to a control goes through one check (:class:`dashboards.controls.InputGuard`):
a refused value gives a message in the control's unit and the control snaps back.

>>> d = create_dashboard()
>>> d.scenario.lateral_speed = 30 / 3.6
>>> d.figures["obstacle_vy0"].sources["current"].data["k"].shape
(400,)
"""
from __future__ import annotations

import html
import io
import types
from contextlib import contextmanager

import panel as pn
import param

from rollover import Coach, Scenario, presets
from rollover.parameters import PARAMETERS
from rollover.scenario import SCENARIO_PARAMETERS

from . import compare_view as CV
from . import controls as C
from . import downloads as DL
from . import families as FAM
from . import lazy_controls as LC
from . import page_layout as L
from .accessibility import ALERT_CSS, NARROW_CSS, install_page, notebook_script
from .background import background_download
from .compare_tab import CompareView
from .tab_bar import TabBar
from .dashboard_common import (CONTROL_NOTES, CSS, DEFERRED_VIEWS, LazyMessage, TAB_NAMES, TAB_VIEWS,  # noqa: F401
                               UNCERTAINTY_TAB, _PRESET_PARAMS)
from .engine_view import EngineCheckView
from .first_screen import CrossSectionView, SweepControl, VerdictView
from .report import report_html
from .scheduler import TEXT_DELAY_MS, Scheduler, in_server  # noqa: F401
from .tab_views import ControlNotes, EquationsView, FamilyView, PaperCheckView, SpeedTableView, ValidityView
from .tables import html_text
from .uncertainty_view import UncertaintyView
from .vehicle_card import VehicleCard

__all__ = ["RolloverDashboard", "create_dashboard", "TAB_NAMES", "TAB_VIEWS", "CSS"]

#: The button labels of a choice parameter where they differ from its values.
_CHOICE_LABELS = {"inertia_source": C.INERTIA_OPTIONS}


class RolloverDashboard(pn.viewable.Viewer):
    """The dashboard: controls for a :class:`~rollover.Scenario` and in-place views of its models.

    Parameters
    ----------
    scenario : rollover.Scenario, optional
        The state to show and edit (a fresh paper-coach scenario by default). The dashboard keeps its
        coach object: assigning another coach to ``scenario.coach`` copies that coach's values into it.
    output_backend : {"canvas", "webgl", "svg"}
        Bokeh output backend of the figures ("canvas": measured faster than WebGL in headless
        Chromium without a GPU, see benchmarks/bench_dashboard_latency.py).
    log_x : bool
        Log Δt axis (switched in place on every curve figure).

    Attributes
    ----------
    widgets : dashboards.lazy_controls.LazyWidgets
        Every control by key (the keys of :data:`dashboards.controls.SLIDERS`, plus "preset", "reset",
        "inertia_source", "variant", "duration_min", "duration_max", "log_x", "player", "compare",
        "vehicle_download", "vehicle_upload", "csv_<figure key>"). A sidebar control's widget is made
        when first looked up (or when the page first sends its value); the card draws it from its declaration.
    families : dict
        The :class:`~dashboards.tab_views.FamilyView` of each figure family, by family key.
    figures : mapping
        The built figure objects by family key (``.figure``, ``.sources``), read-only.
    scheduler : dashboards.scheduler.Scheduler
        When the views are recomputed.
    """

    scenario = param.ClassSelector(class_=Scenario, default=None, doc="The scenario shown and edited.")
    preset = param.Selector(default=presets.PAPER_PRESET, objects=presets.preset_names(), label="Vehicle preset")
    output_backend = param.Selector(default="canvas", objects=["canvas", "webgl", "svg"])
    log_x = param.Boolean(default=True, label="log Δt axis")

    def __init__(self, **params):
        if params.get("scenario") is None:
            params["scenario"] = Scenario()
        super().__init__(**params)
        self.url_state = None
        self.scheduler = sch = Scheduler(lambda: self.tabs.active)
        self._uncertainty_embedded = False  # view("uncertainty") shown outside the tabs (a notebook)
        self._build_views()
        self._build_controls()
        self._layout = self._build_layout()
        self._notebook_page = None
        self.scenario.param.watch(self._on_model_change, list(SCENARIO_PARAMETERS))
        self.scenario.param.watch(self._on_coach_replaced, "coach")
        self.coach.param.watch(self._on_model_change, list(_PRESET_PARAMS))
        self.param.watch(self._on_log_x, "log_x")
        self.param.watch(self._on_preset, "preset")
        self.refresh(all_tabs=not sch.lazy)
        sch.initial = False
        for part in [self._layout, *self.tab_panels.values()]:  # every control without its own checks
            self.input_guard.cover(part)  # (a tab built later: on its first view)

    # ---- construction ---------------------------------------------------------------------------
    def _build_views(self):
        s, sch, fig = self.scenario, self.scheduler, dict(output_backend=self.output_backend, log_x=self.log_x)
        self.families = {f.key: FamilyView(f, scenario=s, **fig) for f in FAM.FAMILIES}
        for key in TAB_VIEWS[0] if sch.lazy else self.families:
            self.families[key].build()
        self.validity = ValidityView(scenario=s)
        self.speed_table = SpeedTableView(scenario=s)
        self.paper_view = PaperCheckView(scenario=s)
        self.equations = EquationsView()
        self.vehicle = VehicleCard(self._preset_control(), self.reset, self.load_vehicle_file, origin=self.preset,
                                   guard=lambda widget, checks: self.input_guard.add(widget, checks), scenario=s)
        self.control_notes = ControlNotes(scenario=s, more={"vehicle_notes": self.vehicle.notes_text})
        self.compare_view = CompareView(self.vehicle.uploaded, scenario=s, **fig)
        if not sch.lazy:
            self.compare_view.build()
        self.compare_view.choice.param.watch(self._on_compare_choice, "value")
        self.uncertainty_view = UncertaintyView(scenario=s, active=False)
        self.engine_view = EngineCheckView(scenario=s)
        # the first screen: the coach, the verdict and the sweep (Viewers that watch the scenario themselves)
        self.cross_section_view = CrossSectionView(scenario=s)
        self.verdict_view = VerdictView(scenario=s)
        self.sweep = SweepControl()  # steps the V_y0 slider ("rv-w-lateral_speed") in the page
        by_key = {**self.families, "compare": self.compare_view, "paper": self.paper_view,
                  "uncertainty": self.uncertainty_view}
        for tab, keys in TAB_VIEWS.items():
            for key in keys:
                sch.add(by_key[key], tab, deferred=key in DEFERRED_VIEWS)
        sch.always += [self.validity, self.speed_table, self.control_notes]

    def _preset_control(self):
        """The preset choice, drawn by the Vehicle card; its Select widget (guarded) made on first use."""
        def make():
            widget = pn.widgets.Select.from_param(self.param.preset, css_classes=["rv-w-preset"],
                                                  sizing_mode="stretch_width")
            return self.input_guard.add(widget, {"value": C.option_check(self.param.preset.label,
                                                                          lambda: widget.labels)})
        return LC.ParameterControl(self, "preset", "select", make)

    def _build_controls(self):
        """The controls from the parameter declarations, each guarded (:class:`dashboards.controls.InputGuard`)."""
        s, c, v = self.scenario, self.coach, self.vehicle

        def warning(css_class):
            return LazyMessage(lambda: pn.pane.Alert("", alert_type="warning", stylesheets=[ALERT_CSS], visible=False,
                                                     sizing_mode="stretch_width", css_classes=[css_class]))

        self._input_message, self._url_check = warning("rv-input-message"), warning("rv-url-check")
        self.input_guard = guard = C.InputGuard(self._show_input_message)
        lazy = {}  # the sidebar's controls: each widget made, and guarded, on first use (LC.ParameterControl)
        for key, (owner, *_) in C.SLIDERS.items():
            o = c if owner == "coach" else s
            lazy[key] = LC.ParameterControl(o, key, "slider", lambda _k=key, _o=o: guard.add(
                C.slider(_k, _o), C.slider_checks(_k, _o)))
        for spec in PARAMETERS:
            o = c if spec.owner == "coach" else s
            if spec.control == "choice":
                options = _CHOICE_LABELS.get(spec.name)

                def make_choice(_o=o, _name=spec.name, _options=options):
                    widget = C.choice(_o, _name, _options)
                    return guard.add(widget, {"active": C.index_check(widget.name or _name,
                                                                      lambda: len(widget.options))})
                lazy[spec.name] = LC.ParameterControl(o, spec.name, "choice", make_choice, options=options)
            elif spec.control == "number":
                def make_number(_o=o, _name=spec.name):
                    check = C.duration_check(_o, _name)
                    return guard.add(C.duration_input(_o, _name), {"value": check, "value_throttled": check})
                lazy[spec.name] = LC.ParameterControl(o, spec.name, "number", make_number)

        def make_log_x():
            widget = pn.widgets.Checkbox.from_param(self.param.log_x, css_classes=["rv-w-log_x"])
            return guard.add(widget, C.widget_checks(widget))
        lazy["log_x"] = LC.ParameterControl(self, "log_x", "check", make_log_x)
        w = self.widgets = LC.LazyWidgets({"preset": v.preset_control, "reset": v.reset_control,
                                          "vehicle_download": v.download, "vehicle_upload": v.upload,
                                          "compare": self.compare_view.choice, **lazy})
        choice = self.compare_view.choice
        guard.add(choice, {"value": C.choices_check("Vehicles to compare", lambda: choice.options, CV.MAX_VEHICLES)})
        motion = next((f for f in self.families.values() if f.family.key == "motion"), None)
        if motion is not None and motion.built:
            w["player"] = motion.player
        if not self.scheduler.lazy:  # a CSV download per figure; in a server session built with its tab
            for key in [*self.families, CV.COMPARE_KEY]:
                self._csv_widget(key)

    def _csv_widget(self, key):
        """The CSV download of figure ``key`` (``widgets["csv_<key>"]``), made on first use."""
        name = f"csv_{key}"
        if name not in self.widgets:
            def callback():
                return io.BytesIO(self.figure_csv(key).encode("utf-8"))
            self.widgets[name] = pn.widgets.FileDownload(
                callback=callback, filename=DL.csv_filename(key), embed=False, label="Download the plotted data (CSV)",
                color="light", css_classes=["rv-w-csv", f"rv-w-csv_{key}"], width=260)
        return self.widgets[name]

    def _report_button(self):
        """The "Download report" button: :func:`dashboards.report.report_html` of the current scenario."""
        def callback():
            try:
                ev = self.engine_view  # a current engine-check result goes into the report
                text = report_html(self.scenario, preset=self.vehicle.origin, vehicle_notes=self.vehicle.notes,
                                   compare=self.compare_view.report_vehicles(),
                                   engine=ev.result if ev.result is not None and not ev.stale else None)
            except ValueError as exc:
                text = (f"<!doctype html><meta charset='utf-8'><title>rollover report</title>"
                        f"<p>No report for these parameters: {html.escape(str(exc))}</p>")
            return io.BytesIO(text.encode("utf-8"))

        return background_download(callback, busy_label="Building the report…", filename="rollover-report.html",
                                   label="Download report", color="primary", css_classes=["rv-w-report"], width=170)

    def _build_layout(self):
        #: What each tab shows, by tab index: a Column (in a server session made on the tab's first view).
        self.tab_panels = {}
        for i in TAB_VIEWS:
            if self.scheduler.lazy and i != 0:
                self.scheduler.defer_tab(i, lambda _i=i: self._build_tab(_i))
            else:
                self._build_tab(i)
        self.tabs = tabs = TabBar(TAB_NAMES, css_classes=["rv-tabs"])
        # the open tab's panel; a tab's panel joins on its first opening and then hides and shows itself
        # (the page holds only the tabs seen, and a tab seen before comes back without a new document part)
        self._open_panels = pn.Column(self.tab_panels[0], sizing_mode="stretch_width", margin=0,
                                      stylesheets=[NARROW_CSS])
        tabs.param.watch(self._on_tab, "active")
        self.input_guard.add(tabs, {"active": C.index_check("Tab", lambda: len(tabs))})
        self.report_button = self._report_button()
        cards = self.control_notes.cards = L.control_cards(self.widgets, self.vehicle)  # the notes go to their cards
        side = L.sidebar(cards)
        #: Control key -> the :class:`~dashboards.control_card.ControlCard` that shows it on the page.
        self.control_cards = {k: card for card in cards for k in card.keys}
        return L.page(L.header(self.report_button), [tabs, self._open_panels],
                      [self.speed_table.table, self.speed_table.standards, self.engine_view],
                      side, [self._input_message, self.validity.message_slot, self._url_check])

    def _build_tab(self, tab):
        self.tab_panels[tab] = pn.Column(*self._tab_items(TAB_VIEWS[tab]), sizing_mode="stretch_width",
                                         stylesheets=[NARROW_CSS])

    def _tab_items(self, keys):
        """What one tab shows, in order: its Column holds them directly (each layout level is a Panel
        object and a Bokeh model more per session)."""
        if keys == ("compare",):
            return [pn.Column(*self.compare_view.parts(self._csv_widget(CV.COMPARE_KEY)), sizing_mode="stretch_width")]
        if keys == ("paper",):
            return [self.paper_view.pane]
        if keys == ("uncertainty",):
            return [self.uncertainty_view]
        if not keys:
            return [self.equations]
        items = [L.first_screen(self.cross_section_view, self.verdict_view, self.sweep)] if keys == TAB_VIEWS[0] else []
        for key in keys:
            items += [*self._family_parts(key), self._csv_widget(key)]
        return items

    def _family_parts(self, key):
        view = self.families[key]
        if not view.built:
            view.build()
            self.scheduler.update(view)
        if view.player is not None:
            self.widgets["player"] = view.player
        return view.parts()

    # ---- public ---------------------------------------------------------------------------------
    @property
    def coach(self) -> Coach:
        return self.scenario.coach

    @property
    def figures(self):
        """The built figure objects by family key (read-only; a server session builds a tab's on its first view)."""
        return types.MappingProxyType({k: v.figure for k, v in self.families.items() if v.built})

    @property
    def compare_figure(self):
        """The Compare tab's figure object (None until its tab is built)."""
        return self.compare_view.figure

    @property
    def compare_table_rows(self):
        return self.compare_view.rows

    def __panel__(self):
        if self.scheduler.lazy:  # a server session: install_page runs the script on document_ready
            return self._layout
        if self._notebook_page is None:  # a notebook cell: the served page's accessibility script too
            self._notebook_page = pn.Column(self._layout, notebook_script(), sizing_mode="stretch_width", margin=0)
        return self._notebook_page

    def refresh(self, all_tabs=False):
        """Recompute and push the views of the shown tab (of every tab with ``all_tabs=True``).

        The critical-speed table, the validity message and the control notes are always updated;
        the views of hidden tabs are marked stale and recomputed when their tab is opened.
        """
        self.scheduler.refresh(all_tabs)

    @contextmanager
    def batch(self):
        """Apply several parameter changes with one refresh at the end."""
        with self.scheduler.batch():
            yield self

    def reset(self, event=None):
        """Back to the paper coach (Table 1) and the default scenario settings."""
        defaults = {k: self.scenario.param[k].default for k in SCENARIO_PARAMETERS}
        with self.batch():
            if self.preset != presets.PAPER_PRESET:
                self.preset = presets.PAPER_PRESET
            else:
                self._apply_preset(presets.PAPER_PRESET)
            self.scenario.param.update(**defaults)

    def view(self, key):
        """One figure family as its tab shows it (variant note, plot, legend, notes), or the table.

        ``key`` is a family key (:data:`dashboards.families.FAMILIES`), ``"table"`` or ``"uncertainty"``.
        Notebooks embed these; in a notebook every view updates on every change (see :meth:`refresh`).
        """
        if key == "table":
            return self.speed_table.table
        if key == "uncertainty":
            self._uncertainty_embedded = self.uncertainty_view.active = True
            if self.scheduler.is_stale(self.uncertainty_view):
                self.scheduler.update(self.uncertainty_view)
            self.input_guard.cover(self.uncertainty_view.__panel__())
            return self.uncertainty_view
        FAM.family(key)  # a ValueError naming the keys for an unknown one
        column = pn.Column(*self._family_parts(key), sizing_mode="stretch_width")
        self.input_guard.cover(column)
        return column

    def figure_csv(self, key):
        """The CSV of the data figure ``key`` plots (a family key or "compare"),
        :func:`dashboards.downloads.family_csv`."""
        view = self.compare_view if key == CV.COMPARE_KEY else self.families[FAM.family(key).key]
        data = view.plotted
        if data is None or self.scheduler.is_stale(view):
            data = view.data_now()
        return DL.family_csv(key, data)

    # ---- messages -------------------------------------------------------------------------------
    @property
    def input_message(self):
        """The message of a refused value (a pane made on first use)."""
        return self._input_message.pane

    @property
    def url_check(self):
        """The message on a shared link's values (a pane made on first use)."""
        return self._url_check.pane

    def _show_input_message(self, text):
        self._input_message.show(html.escape(text))

    def show_url_messages(self, messages):
        self._url_check.show("<br>".join(html_text(m) for m in messages))

    def show_vehicle_message(self, text):
        """Show (or, with "", hide) the one-line message of the vehicle file widgets."""
        self.vehicle.show_message(text)

    # ---- vehicles -------------------------------------------------------------------------------
    def load_vehicle_file(self, data, filename="vehicle.json"):
        """Apply an uploaded vehicle file (bytes) in one batch; on a bad file show its message and change nothing.

        Returns the compare label of the loaded vehicle, or None.
        """
        read = self.vehicle.read_file(data, filename)
        if read is None:
            return None
        coach, meta, label = read
        with self.batch(), param.parameterized.batch_call_watchers(self.coach), param.edit_constant(self.coach):
            self.coach.param.update(name=coach.name, **{k: getattr(coach, k) for k in _PRESET_PARAMS})
        self.vehicle.set_origin(label, meta.get("notes"), meta.get("sources"))
        self.scheduler.text(self.control_notes)
        self.compare_view.choice.options = self.compare_view.options()
        return label

    def compared_vehicles(self):
        """(coaches, labels) of the compared vehicles, in the chosen order."""
        return self.compare_view.vehicles()

    # ---- the URL (dashboards.url_state) ---------------------------------------------------------
    @property
    def tab_keys(self):
        """The URL key of each tab (:func:`dashboards.url_state.tab_key`), in tab order."""
        from .url_state import tab_key
        return [tab_key(views, name) for name, views in zip(TAB_NAMES, TAB_VIEWS.values())]

    def compare_url_choices(self):
        from .url_state import CURRENT_KEY
        return [CURRENT_KEY] + presets.preset_names()

    def compare_url_values(self):
        """The compared vehicles as URL values (uploaded files cannot be named in a link: left out)."""
        from .url_state import CURRENT_KEY
        return [CURRENT_KEY if v == CV.CURRENT else v for v in self.compare_view.choice.value
                if v not in self.vehicle.uploaded]

    def set_compare_from_url(self, values):
        from .url_state import CURRENT_KEY
        self.compare_view.choice.value = [CV.CURRENT if v == CURRENT_KEY else v for v in values]

    # ---- events ---------------------------------------------------------------------------------
    def _on_model_change(self, *events):
        self.refresh()

    def _on_coach_replaced(self, event):
        """Keep the dashboard's coach object (its widgets are linked to it): adopt the new coach's values."""
        new, old = event.new, event.old
        with param.parameterized.discard_events(self.scenario):
            self.scenario.coach = old
        with self.batch():
            old.param.update(name=new.name, **{k: getattr(new, k) for k in _PRESET_PARAMS})

    def _on_preset(self, event):
        self._apply_preset(event.new)

    def _apply_preset(self, name):
        new = presets.coach_from_preset(name)
        with self.batch(), param.parameterized.batch_call_watchers(self.coach):
            self.coach.param.update(**{k: getattr(new, k) for k in _PRESET_PARAMS})
        self.vehicle.set_origin(name, presets.notes(name))
        self.scheduler.text(self.control_notes)

    def _on_log_x(self, event):
        """Switch every curve figure's Δt axis in place (no new figure: the page keeps its models)."""
        with pn.io.hold():
            for view in [*self.families.values(), self.compare_view]:
                view.log_x = event.new  # (a figure not built yet is built with the current axis)

    def _on_tab(self, event):
        self.cross_section_view.active = self.verdict_view.active = event.new == 0
        self.uncertainty_view.active = self._uncertainty_embedded or event.new == UNCERTAINTY_TAB
        with pn.io.hold():
            self.scheduler.tab_opened(event.new)  # (built on its first view, before it joins the page)
            panel = self.tab_panels[event.new]
            shown = self._open_panels
            if all(p is not panel for p in shown.objects):
                shown.objects = [*shown.objects, panel]
            for p in shown.objects:
                p.visible = p is panel
        self.input_guard.cover(panel)

    def _on_compare_choice(self, event):
        self.scheduler.mark_stale(self.compare_view)
        if self.compare_view in self.scheduler.views(self.tabs.active):
            with pn.io.hold():
                self.scheduler.update(self.compare_view)


def create_dashboard(**kwargs):
    """A fresh :class:`RolloverDashboard` (one per browser session; also displays in a notebook).

    In a server session the URL query may choose the Bokeh backend, e.g. ``?backend=webgl``
    (used by the latency benchmark).
    """
    if in_server() or "katex" not in getattr(pn.extension, "_loaded_extensions", ()):
        pn.extension("katex", notifications=False)  # (a notebook that already loaded it is left alone)
    if "output_backend" not in kwargs and in_server():
        args = pn.state.session_args or {}
        backend = (args.get("backend") or [b""])[0].decode()
        if backend in ("canvas", "webgl", "svg"):
            kwargs["output_backend"] = backend
    dashboard = RolloverDashboard(**kwargs)
    if in_server():  # the state in the page URL; not in a notebook or the report
        from .url_state import UrlState, session_location

        dashboard.url_state = UrlState(dashboard, session_location(), dashboard.scheduler.soon,
                                       onload=pn.state.onload)
        dashboard.show_url_messages(dashboard.url_state.messages)
        dashboard.input_guard.install_document(pn.state.curdoc)
        install_page(pn.state.curdoc)  # viewport tag, main landmark, keyboard tabs and control names
        from .connections import quiet_closed_connections
        quiet_closed_connections()  # also under a plain ``panel serve app.py``
    return dashboard
