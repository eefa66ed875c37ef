"""When the dashboard's views are recomputed: one :class:`Scheduler` per dashboard owns the deferral.

A *view* here is any object with ``update()`` (recompute and push its plots) and, optionally,
``update_text()`` (set its text panes), ``built`` (False while a server session has not built it
yet) and ``active`` (False: hidden, it stays stale). The scheduler knows which tab shows which
views and applies these rules:

- a refresh recomputes the views of the shown tab (every view outside a server session) and marks
  the others stale; a stale view catches up when its tab is opened;
- in a server session the text of a refresh (tables, notes) follows :data:`TEXT_DELAY_MS` after
  the last change, and the *deferred* views (the slow §3.2 ones, the paper check, Compare,
  Uncertainty) a tick after the plots: a drag moves the curves at full rate;
- a text whose view was hidden meanwhile is not set (a pane that is not in the page is never
  touched: Panel would resolve its stylesheets as for a standalone file, from the CDN); the view is
  marked stale instead;
- in a server session a tab's contents are built on its first view (``defer_tab``/``ensure_tab``);
- ``batch()`` applies several changes with one refresh at the end.

:func:`later` runs a callback on the session's event loop with the session's document as
``pn.state.curdoc``; :func:`in_server` tells whether this is a server session. Both are looked up
on this module at call time, so tests replace them here.
"""
from __future__ import annotations

from contextlib import contextmanager
from functools import partial

import panel as pn
from panel.io.state import set_curdoc

__all__ = ["TEXT_DELAY_MS", "Scheduler", "later", "in_server"]

#: In a server session, the table and the notes follow the last slider change by this much [ms].
TEXT_DELAY_MS = 250


def later(callback, delay_ms=None):
    """Run ``callback`` on the session's event loop (next tick, or after ``delay_ms``) with the session's
    document as ``pn.state.curdoc``.

    Without it, models Panel creates or restyles in the callback resolve their stylesheets as for a
    standalone export, i.e. from cdn.holoviz.org (seen here: the §3.2 tab's first update).
    """
    doc = pn.state.curdoc

    def run():
        with set_curdoc(doc):
            callback()

    if delay_ms is None:
        doc.add_next_tick_callback(run)
    else:
        doc.add_timeout_callback(run, delay_ms)


def in_server():
    """True in a Bokeh server session (a browser page), False in a notebook, a test or a script."""
    doc = pn.state.curdoc
    return doc is not None and doc.session_context is not None


class Scheduler:
    """Which views to recompute, when, and which are stale (see the module docstring).

    Parameters
    ----------
    active_tab : callable
        ``active_tab() -> int``, the index of the shown tab.
    """

    def __init__(self, active_tab):
        self._active_tab = active_tab
        #: Build the other tabs on their first view (a server session) rather than at once.
        self.lazy = in_server()
        #: True while the dashboard is being constructed (its first refresh sets the text at once).
        self.initial = True
        self.always = []  # views updated on every refresh, whatever the tab (table, notes, validity)
        self._tabs = {}  # tab index -> [view]
        self._tab_of = {}  # id(view) -> tab index
        self._deferred = set()  # id(view) of the views computed a tick after the plots
        self._stale = set()  # id(view)
        self._unbuilt = {}  # tab index -> the builder of its contents
        self._suspend = 0
        self._pending_refresh = False
        self._defer_text = False
        self._text = {}  # id(view) -> view whose update_text() is due
        self._text_generation = 0
        self._deferred_scheduled = False

    # ---- registration ---------------------------------------------------------------------------
    def add(self, view, tab, deferred=False):
        """Register ``view`` as shown by tab ``tab`` (stale until first computed)."""
        self._tabs.setdefault(tab, []).append(view)
        self._tab_of[id(view)] = tab
        if deferred:
            self._deferred.add(id(view))
        self._stale.add(id(view))

    def views(self, tab=None):
        """The views of tab ``tab`` (of every tab with None), in order."""
        if tab is not None:
            return list(self._tabs.get(tab, ()))
        return [v for views in self._tabs.values() for v in views]

    def is_stale(self, view):
        return id(view) in self._stale

    def mark_stale(self, view):
        self._stale.add(id(view))

    @property
    def suspended(self):
        """True inside :meth:`batch`."""
        return self._suspend > 0

    # ---- refreshing -----------------------------------------------------------------------------
    def refresh(self, all_tabs=False):
        """Recompute the views of the shown tab (of every tab with ``all_tabs``; always outside a
        server) and the :attr:`always` views; mark the other views stale."""
        if self._suspend:
            self._pending_refresh = True
            return
        self._pending_refresh = False
        all_tabs = all_tabs or not in_server()
        self._stale.update(self._tab_of)
        self._defer_text = in_server() and not all_tabs and not self.initial
        try:
            with pn.io.hold():
                for view in self.always:
                    self.update(view)
                for view in self.views(None if all_tabs else self._active_tab()):
                    if all_tabs or id(view) not in self._deferred:
                        self.update(view)
        finally:
            self._defer_text = False
        if not all_tabs:
            self._schedule_deferred()
        if self._text:
            self._text_generation += 1
            later(partial(self.flush_text, self._text_generation), TEXT_DELAY_MS)

    def update(self, view):
        """Recompute one view now (its text now, or after the text delay while a refresh defers it).

        A view not built yet is left stale (it is computed when built); a hidden (inactive) one too.
        """
        if not getattr(view, "built", True) or not getattr(view, "active", True):
            return
        view.update()
        self.text(view)
        self._stale.discard(id(view))

    def text(self, view):
        """Set ``view``'s text now, or after the text delay while a server refresh defers text."""
        if not hasattr(view, "update_text"):
            return
        if self._defer_text:
            self._text[id(view)] = view
            return
        self._text.pop(id(view), None)
        view.update_text()

    def flush_text(self, generation=None):
        """Set the text that a refresh deferred (skipped if a later change has rescheduled it)."""
        if generation is not None and generation != self._text_generation:
            return
        pending, self._text = self._text, {}
        shown = {id(v) for v in self.views(self._active_tab())}
        with pn.io.hold():
            for key, view in pending.items():
                if key in self._tab_of and key not in shown:  # its tab was closed meanwhile
                    self._stale.add(key)
                    continue
                view.update_text()

    def tab_opened(self, tab):
        """Build tab ``tab`` if it is not yet, and bring its stale views up to date."""
        self.ensure_tab(tab)
        with pn.io.hold():
            for view in self.views(tab):
                if id(view) in self._stale:
                    self.update(view)

    def _schedule_deferred(self):
        if not any(id(v) in self._deferred for v in self.views(self._active_tab())):
            return
        if in_server():
            if not self._deferred_scheduled:
                self._deferred_scheduled = True
                later(self.run_deferred)
        else:
            self.run_deferred()

    def run_deferred(self):
        """Compute the shown tab's stale views (a tick after a refresh sent the plots)."""
        self._deferred_scheduled = False
        with pn.io.hold():
            for view in self.views(self._active_tab()):
                if id(view) in self._stale:
                    self.update(view)

    def soon(self, callback):
        """Run ``callback`` after the text delay (on the session's event loop)."""
        later(callback, TEXT_DELAY_MS)

    @contextmanager
    def batch(self):
        """Hold refreshes until the (outermost) block ends, then refresh once if one was asked for."""
        self._suspend += 1
        try:
            yield
        finally:
            self._suspend -= 1
            if not self._suspend and self._pending_refresh:
                self.refresh()

    # ---- tabs built on their first view ---------------------------------------------------------
    def defer_tab(self, tab, build):
        """Tab ``tab`` is built by ``build()`` on its first view (:meth:`ensure_tab`), not before."""
        self._unbuilt[tab] = build

    def ensure_tab(self, tab):
        build = self._unbuilt.pop(tab, None)
        if build is not None:
            build()

    def is_built(self, tab):
        return tab not in self._unbuilt
