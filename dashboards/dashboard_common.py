"""What the dashboard's modules share: its tabs, the CSS, a small HTML helper and :class:`LazyMessage`.

:mod:`dashboards.dashboard` re-exports the public names (``from dashboards.dashboard import TAB_NAMES`` etc.).
"""
from __future__ import annotations

import panel as pn

from rollover.resources import read_asset_text
from rollover.scenario import COACH_PARAMETERS

from . import families as FAM

CSS = read_asset_text("dashboard.css")


def _tabs():
    """(tab label, views) in order: the families grouped by their tab, then the paper check and the equations."""
    tabs = {}
    for fam in FAM.FAMILIES:
        tabs.setdefault(fam.tab, []).append(fam.key)
    return ([(name, tuple(keys)) for name, keys in tabs.items()] + [("Compare", ("compare",))]
            + [("Paper check", ("paper",)), ("Equations", ()), ("Uncertainty", ("uncertainty",))])


#: Tabs of the main area, and the views in each: a view is recomputed only while its tab is shown
#: (the others are marked stale and catch up when their tab is opened). The page holds only the tabs
#: seen, and shows the open one; one figure family per tab where possible, since each
#: visible Bokeh figure costs ~20 ms of paint per update in headless Chromium without a GPU.
TAB_NAMES = tuple(name for name, _ in _tabs())
TAB_VIEWS = {i: views for i, (_, views) in enumerate(_tabs())}
#: Views that are computed after the shown plots have been sent (a next-tick callback in a server).
DEFERRED_VIEWS = tuple(f.key for f in FAM.FAMILIES if f.deferred) + ("paper", "compare", "uncertainty")
#: The Uncertainty tab's index (its view is computed only while it is shown, never by all_tabs).
UNCERTAINTY_TAB = TAB_NAMES.index("Uncertainty")
#: Sidebar notes under the controls (texts from rollover.notes.control_notes, plus the preset's).
CONTROL_NOTES = ("mass", "k1", "roll_inertia", "impact_height", "body_height", "trip_height", "friction",
                 "inertia", "preset")
#: Every coach parameter a preset sets.
_PRESET_PARAMS = COACH_PARAMETERS + ("source", "assumptions")


def _html(css_class, **kw):
    return pn.pane.HTML("", stylesheets=[CSS], sizing_mode="stretch_width", css_classes=[css_class], **kw)


class LazyMessage:
    """A message pane made by ``make()`` on first use: a session whose message never shows does not
    build it (its Panel pane and layout, its Bokeh model). :func:`dashboards.page_layout.placed_when_shown`
    puts it into the page when first made visible.

    ``pane`` is the pane (made now if not yet); ``show(html)`` sets its text and shows it, ``show("")``
    hides it (and makes nothing when there is nothing to hide).
    """

    def __init__(self, make):
        self._make, self._pane, self._on_made = make, None, []

    @property
    def pane(self):
        if self._pane is None:
            self._pane = self._make()
            for callback in self._on_made:
                callback(self._pane)
        return self._pane

    def when_made(self, callback):
        """Call ``callback(pane)`` once the pane is made (at once if it is)."""
        if self._pane is not None:
            callback(self._pane)
        else:
            self._on_made.append(callback)

    def show(self, text):
        if text or self._pane is not None:
            self.pane.object = text
            self.pane.visible = bool(text)
