"""Sidebar cards of controls as one page element: :class:`ControlCard`.

The card's controls are drawn by the browser's own inputs (``assets/control_card.js``) in a
``<details>`` card: each slider as its label with the value, an ``<input type=range>``, a box to
type the value and its note; each choice as its buttons; the Δt boxes side by side; a checkbox. A
card, or the sidebar's four cards together, is one Panel object and one Bokeh model, where a Panel
card with a slider, a typed-value box, their row and a note per control were about twenty (the
sidebar was most of a session's models and most of its build time).

The values live in the model's parameters. Each control has a Panel widget (``controls.slider``,
``controls.choice``, ``controls.duration_input``, a Checkbox) linked to its parameter and guarded by the
:class:`~dashboards.controls.InputGuard`; it is not placed on the page (a notebook cell may show it). A
sidebar control's widget is made on first use (:class:`~dashboards.lazy_controls.ParameterControl`: the card is
drawn from the parameter's declaration). What the page sends (a message ``{key, value}``) goes through that
widget's client path (:func:`dashboards.panel_compat.client_change`), so the guard's checks and messages are
the same; the card then shows the value held, which snaps a refused value back.
"""
from __future__ import annotations

import logging
import re

import param
from panel.custom import Child, JSComponent

from rollover.resources import read_asset_text

from . import panel_compat as compat
from .controls import label_name_unit
from .lazy_controls import PAGE_PROPERTY, LazyControl, LazyWidgets, widget_page_value

__all__ = ["ControlCard", "CONTROL_CARD_JS", "CONTROL_CARD_CSS", "control_item"]

log = logging.getLogger(__name__)

CONTROL_CARD_JS = read_asset_text("control_card.js")

#: The card's look (like Panel's cards beside it): a grey title bar, then each control with its note.
CONTROL_CARD_CSS = """
:host { display: block; width: 100%; }
.rv-card { border: 1px solid #d7dbe0; border-radius: 4px; background: #fff; margin: 4px; }
.rv-card-title { background: #f3f5f8; padding: 8px 10px; font-weight: bold; font-size: 15px; cursor: pointer;
                 color: #1a1a1a; border-radius: 4px 4px 0 0; }
.rv-card-body { padding: 6px 0 4px 0; }
.rv-slider, .rv-choice, .rv-checkbox, .rv-numbers, .rv-range, .rv-select { margin: 2px 10px 8px 10px; }
.rv-range .rv-numbers { margin: 0; }
.rv-select { display: flex; flex-direction: column; font-size: 13px; color: #1a1a1a; gap: 2px; }
.rv-select select { font: inherit; font-size: 13px; padding: 3px 4px; border: 1px solid #767676; border-radius: 4px;
                    color: #1a1a1a; background: #fff; max-width: 220px; }
.rv-slider-label, .rv-choice-label { display: block; font-size: 13px; color: #1a1a1a; margin-bottom: 2px; }
.rv-choice-label { font-weight: bold; }
.rv-slider-line { display: flex; align-items: center; gap: 8px; }
.rv-slider-line input[type=range] { flex: 1 1 auto; min-width: 0; accent-color: #0b5cad; height: 24px; margin: 0; }
.rv-value-box input, .rv-number input { width: 88px; box-sizing: border-box; font: inherit; font-size: 13px;
    padding: 3px 4px; border: 1px solid #767676; border-radius: 4px; color: #1a1a1a; background: #fff; }
.rv-numbers { display: flex; flex-wrap: wrap; gap: 10px; }
.rv-number { display: flex; flex-direction: column; font-size: 13px; color: #1a1a1a; gap: 2px; }
.rv-number input { width: 130px; }
.rv-choice-buttons { display: flex; }
.rv-choice-button { flex: 1 1 0; font: inherit; font-size: 13px; padding: 5px 6px; border: 1px solid #767676;
                    background: #fff; color: #1a1a1a; cursor: pointer; }
.rv-choice-button + .rv-choice-button { border-left: none; }
.rv-choice-button:first-child { border-radius: 4px 0 0 4px; }
.rv-choice-button:last-child { border-radius: 0 4px 4px 0; }
.rv-choice-button.rv-active { background: #0b5cad; color: #fff; border-color: #0b5cad; }
.rv-checkbox { display: flex; align-items: center; gap: 6px; font-size: 13px; color: #1a1a1a; }
.rv-button, .rv-note-only { margin: 2px 10px 8px 10px; }
.rv-extra { margin: 0 5px 4px 5px; }
.rv-button button { width: 100%; box-sizing: border-box; font: inherit; font-size: 13px; padding: 5px 8px;
                    border: 1px solid #767676; border-radius: 4px; background: #fff; color: #1a1a1a; cursor: pointer; }
.rv-button button:hover { background: #f3f5f8; }
.rv-card :focus-visible { outline: 2px solid #0b5cad; outline-offset: 2px; }
.rv-ctl-note { color: #595959; font-size: 11px; margin: 2px 0 0 0; line-height: 1.25; }
"""


def _decimals(number_format):
    """Digits after the point of a numbro format ("0.000" -> 3, "0,0" -> 0)."""
    m = re.search(r"\.(0+)", number_format or "")
    return len(m.group(1)) if m else 0


def _described(kind, widget):
    """What :func:`control_item` reads of a Panel widget (as :meth:`~dashboards.lazy_controls.ParameterControl.describe`
    gives it)."""
    if kind == "button":
        return dict(label=widget.label)
    out = dict(label=widget.name)
    if kind == "slider":
        out.update(start=widget.start, end=widget.end, step=widget.step, format=widget.format)
    elif kind in ("number", "range"):
        out.update(step=widget.step)
    elif kind in ("choice", "select"):
        out.update(labels=list(widget.labels))
    return out


class _WidgetControl:
    """A control whose Panel widget exists already (the interface of :class:`dashboards.lazy_controls.LazyControl`)."""

    made = True

    def __init__(self, kind, widget):
        self.kind, self.widget = kind, widget

    def describe(self):
        return _described(self.kind, self.widget)

    def page_value(self):
        return widget_page_value(self.widget, self.kind)

    def watch(self, callback):
        self.widget.param.watch(lambda event: callback(), "value")


def control_item(key, kind, control, key_step=None, note=None):
    """What the page needs to draw control ``key`` of ``kind`` ("slider", "number", "range", "choice", "select",
    "check" or "button"), whose value ``control`` holds: a Panel widget (in its display unit) or a
    :class:`~dashboards.lazy_controls.LazyControl` (its widget made on first use); ``note``: the key of its
    note. Two kinds hold no value (``control`` None): "note" (a note on its own) and "extra" (the card's
    ``extra`` page element, e.g. file buttons)."""
    if control is not None and not isinstance(control, (LazyControl, _WidgetControl)):
        control = _WidgetControl(kind, control)
    d = {} if control is None else control.describe()
    label = d.get("label") or key
    item = dict(key=key, kind=kind, label=label, note=note)
    if kind == "slider":
        fmt = d["format"] if isinstance(d["format"], str) else ""
        item.update(unit=label_name_unit(label)[1], start=float(d["start"]), end=float(d["end"]),
                    step=float(d["step"]), key_step=float(key_step), decimals=_decimals(fmt), grouping="," in fmt)
    elif kind == "number":
        item.update(step=float(d["step"]))
    elif kind == "range":
        item.update(step=float(d["step"]), unit=label_name_unit(label)[1])
    elif kind in ("choice", "select"):
        item.update(options=list(d["labels"]))
    return item


class ControlCard(JSComponent):
    """Cards of controls drawn by the browser's native inputs, their values held by Panel widgets or by the
    model's parameters (a :class:`~dashboards.lazy_controls.LazyControl`, its widget made on first use).

    Parameters
    ----------
    title : str
        The card's title (one card).
    controls : list of tuple
        ``(key, kind, widget or LazyControl, key_step, note)`` per control, in page order (see :func:`control_item`).
    groups : list of (str, list of tuple), optional
        Several cards in one page element instead: ``(title, controls)`` per card, in page order
        (one element, one Bokeh model, for all the sidebar's cards).
    """

    titles = param.List(default=[], item_type=str, doc="The cards' titles, in page order.")
    extra = Child(doc="A page element drawn where the control of kind \"extra\" stands (e.g. file buttons).")
    items = param.List(default=[], doc="One dict per control (:func:`control_item`) with its card's index "
                                       "(``group``), in page order.")
    values = param.Dict(default={}, doc="Control key -> the value held as the page shows it (a slider's or box's "
                                        "number in its display unit, a choice's option index, a checkbox's state).")
    notes = param.Dict(default={}, doc="Note key -> the note (HTML) under its control.")
    revision = param.Integer(default=0, doc="Counts the page's values answered; the page shows the held values "
                                            "again at each (a refused value snaps back) and sends its next one.")

    _esm = CONTROL_CARD_JS
    _stylesheets = [CONTROL_CARD_CSS]

    def __init__(self, title=None, controls=(), *, groups=None, **params):
        params.setdefault("sizing_mode", "stretch_width")
        params.setdefault("margin", 0)
        groups = [(title, controls)] if groups is None else list(groups)
        every = [control for _, controls in groups for control in controls]
        #: Control key -> what holds its value (a LazyControl, or the adapter of a widget).
        self._controls = {key: (held if isinstance(held, LazyControl) else _WidgetControl(kind, held))
                          for key, kind, held, *_ in every if held is not None}
        self._kinds = {key: kind for key, kind, *_ in every}
        items = [dict(control_item(key, kind, self._controls.get(key), *rest), group=i)
                 for i, (_, controls) in enumerate(groups) for key, kind, held, *rest in controls]
        super().__init__(titles=[str(t) for t, _ in groups], items=items,
                         values={k: self._shown(k) for k in self._controls}, **params)
        for key, control in self._controls.items():
            control.watch(lambda _key=key: self._follow(_key))

    @property
    def widgets(self):
        """Control key -> the Panel widget that holds its value (a lazily made one is made when looked up)."""
        return LazyWidgets({k: c if isinstance(c, LazyControl) else c.widget for k, c in self._controls.items()})

    @property
    def held_widgets(self):
        """The widgets made so far that hold the card's values (the input guard covers them:
        :meth:`dashboards.controls.InputGuard.cover`; one made later is guarded when it is made)."""
        return [c.widget for c in self._controls.values() if c.made]

    @property
    def keys(self):
        """The keys of the card's controls, in page order."""
        return tuple(self._controls)

    @property
    def note_keys(self):
        """The keys of the notes the card shows."""
        return tuple(i["note"] for i in self.items if i["note"])

    def _shown(self, key):
        """The value of control ``key`` as the page shows it (the widget's own Bokeh property)."""
        return None if self._kinds[key] == "button" else self._controls[key].page_value()

    def _follow(self, key):
        shown = self._shown(key)
        if self.values.get(key) != shown:
            self.values = {**self.values, key: shown}

    def receive(self, key, value):
        """Apply what the page sent for control ``key``: through the widget's own client path (its checks,
        its message), then answer with the value it holds (a refused value snaps back). An unknown key
        changes nothing."""
        control = self._controls.get(key) if isinstance(key, str) else None
        if control is None:
            log.warning("a control card got a value for an unknown control %r", key)
            self.revision += 1
            return
        widget = control.widget  # made (and guarded) now if it was not yet
        if self._kinds[key] == "button":  # a press is sent as true; anything else goes to the widget's checks
            try:
                if value is True:
                    widget.clicks += 1
                else:
                    compat.client_change(widget, {"clicks": value})
            finally:
                self.revision += 1
            return
        if self._kinds[key] == "range" and isinstance(value, list) and len(value) == 2:
            value = tuple(value)  # (JSON has no tuples; a range widget takes one)
        try:
            compat.client_change(widget, {PAGE_PROPERTY[self._kinds[key]]: value})
        finally:
            shown = self._shown(key)
            if self.values.get(key) != shown:
                self.values = {**self.values, key: shown}
            else:  # (the page's model may hold what it sent: a patch of ``values``)
                self.param.trigger("values")
            self.revision += 1  # the answer: the page shows the held values (a refused one snaps back)

    def _handle_msg(self, msg):
        if isinstance(msg, dict):
            self.receive(msg.get("key"), msg.get("value"))

    def _process_events(self, events):
        """A client's change of the card's own properties (the page sends messages; a modified page may
        patch ``values``): each changed value goes through :meth:`receive`, anything else is ignored."""
        values = events.get("values")
        if not isinstance(values, dict):
            if events:
                log.warning("a control card ignored a client change of %s", ", ".join(map(str, events)))
                self.param.trigger("values")
            return
        changed = [(k, v) for k, v in values.items() if k not in self.values or self.values[k] != v]
        for key, value in changed or [(None, None)]:
            self.receive(key, value)
