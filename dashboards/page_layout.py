"""Where the dashboard's parts go on the page: the header, the sidebar cards, the main column, and
messages that join the page only when first shown. Layout only: no state, no updates."""
from __future__ import annotations

import panel as pn

from rollover.parameters import PARAMETERS

from . import controls as C
from .accessibility import LAYOUT_CSS, WRAP_CSS
from .dashboard_common import CONTROL_NOTES, CSS, LazyMessage
from .control_card import ControlCard
from .lazy_controls import LazyWidgets
from .glossary_view import AboutView

__all__ = ["placed_when_shown", "control_cards", "sidebar", "header", "first_screen", "page"]

#: The note pane shown under a control, where its key is not the parameter's name.
_NOTE_OF = {"inertia_source": "inertia"}
#: Controls of the dashboard's own (no model parameter) at the end of a card.
_CARD_EXTRAS = {"Impact": ("log_x",)}


def placed_when_shown(container, after, *panes):
    """Put ``panes`` (messages, hidden at first; a pane or a :class:`~dashboards.dashboard_common.LazyMessage`)
    into ``container`` after ``after`` only when each is first made visible, in the given order. A served
    session whose messages never show does not build them (fewer Bokeh models per session); once placed, a
    pane stays and hides and shows itself. (Not an empty Column to hold them: Bokeh warns about an empty layout.)"""
    rank = {}

    def place(pane):
        objects = list(container.objects)
        i = next(k for k, o in enumerate(objects) if o is after) + 1
        while i < len(objects) and rank.get(id(objects[i]), len(panes)) < rank[id(pane)]:
            i += 1
        objects.insert(i, pane)
        container.objects = objects

    def on_visible(event):
        if event.new and all(o is not event.obj for o in container.objects):
            place(event.obj)

    def watch(pane, r):
        rank[id(pane)] = r
        if pane.visible:
            place(pane)
        pane.param.watch(on_visible, "visible")

    for r, pane in enumerate(panes):
        if isinstance(pane, LazyMessage):
            pane.when_made(lambda made, _r=r: watch(made, _r))
        else:
            watch(pane, r)


def control_cards(widgets, vehicle=None):
    """The sidebar's cards of controls drawn from what holds the values, ``widgets`` (a
    :class:`~dashboards.lazy_controls.LazyWidgets`: a sidebar control's widget is not made here; or a dict of widgets): the
    Vehicle card (the preset, its note, reset, the file buttons of ``vehicle``, a
    :class:`~dashboards.vehicle_card.VehicleCard`, and its notes), then a card per group of
    :func:`dashboards.controls.sidebar_cards` (each slider with its typed value and its note, each choice with
    its note): a list of one :class:`~dashboards.control_card.ControlCard` that draws them all (one page element)."""
    held = widgets.holder if isinstance(widgets, LazyWidgets) else widgets.__getitem__
    groups = []
    if vehicle is not None:
        groups.append(("Vehicle", [("preset", "select", held("preset"), None, "preset"),
                                   ("reset", "button", held("reset"), None, None),
                                   ("vehicle_files", "extra", None, None, None),
                                   ("vehicle_notes", "note", None, None, "vehicle_notes")]))
    for title, specs in C.sidebar_cards(PARAMETERS).items():
        controls = []
        for spec in specs:
            note = _NOTE_OF.get(spec.name, spec.name)
            step = spec.keyboard_step if spec.control == "slider" else None
            controls.append((spec.name, spec.control, held(spec.name), step,
                             note if note in CONTROL_NOTES else None))
        controls += [(key, "check", held(key), None, None) for key in _CARD_EXTRAS.get(title, ())]
        groups.append((title, controls))
    extra = {}
    if vehicle is not None:
        files = vehicle.files_row()
        extra["extra"] = files_box = pn.Column(files, margin=0, sizing_mode="stretch_width")
        placed_when_shown(files_box, files, vehicle.message_slot)
    return [ControlCard(groups=groups, css_classes=["rv-control-card"], **extra)]


def sidebar(cards):
    """The sidebar: the control ``cards`` (:func:`control_cards`, the Vehicle card first)."""
    return pn.Column(*cards, width=340, scroll=True, css_classes=["rv-sidebar"], margin=(0, 8, 0, 0))


def header(report_button):
    text = pn.pane.HTML(
        '<div class="rv-header"><h1>Coach tripped rollover</h1><p>The models of Wu, Wang &amp; Chen, '
        '<i>Symmetry</i> 2024, 16, 543 — critical impact force (§2) and critical rollover speeds (§3), '
        'checked against their own equations.</p></div>', stylesheets=[CSS], sizing_mode="stretch_width")
    return pn.Row(text, report_button, sizing_mode="stretch_width")


def first_screen(cross_section, verdict, sweep):
    """The coach's cross-section beside the verdict, the speed bar and the sweep button."""
    return pn.Row(cross_section, pn.Column(verdict, sweep, sizing_mode="stretch_width", margin=0),
                  sizing_mode="stretch_width", css_classes=["rv-first-screen"], margin=(4, 0), stylesheets=[WRAP_CSS])


def page(top, tabs, below, side, messages):
    """The page: the header and the ``tabs`` (the tab bar and what it shows; the first tab opens with the
    coach and the verdict), the audit tables ``below`` them (the critical speeds first), the sidebar beside;
    ``messages`` join under the header when first shown."""
    main = pn.Column(
        top, AboutView(), *tabs, *below, sizing_mode="stretch_width", css_classes=["rv-main"],
    )
    placed_when_shown(main, top, *messages)
    return pn.Row(main, side, sizing_mode="stretch_width", css_classes=["rv-dashboard"], stylesheets=[LAYOUT_CSS])
