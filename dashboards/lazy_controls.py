"""Controls that a page element draws itself (a :class:`~dashboards.control_card.ControlCard`), each Panel
widget made on first use.

The card draws a control from what the model declares: :class:`ParameterControl` gives a parameter's label,
range, step and format (:mod:`rollover.parameters`) and its value in the page's unit, and watches the
parameter. The Panel widget behind the control (:mod:`dashboards.controls`: ``slider``, ``choice``,
``duration_input``, a Checkbox, a Select; guarded by the :class:`~dashboards.controls.InputGuard`) takes a
page's value through its checks; it is made when the first value arrives or a script looks it up
(``dashboard.widgets[key]``, a :class:`LazyWidgets`). A served session whose sidebar is never touched makes
none of them (22 Panel objects). :class:`ButtonControl` is the same for a button.
"""
from __future__ import annotations

from collections.abc import MutableMapping

from . import panel_compat as compat
from .controls import declaration

__all__ = ["PAGE_PROPERTY", "widget_page_value", "LazyControl", "ButtonControl", "ParameterControl", "LazyWidgets"]

#: The Bokeh property a control's page value stands for, by kind.
PAGE_PROPERTY = {"slider": "value", "number": "value", "range": "value", "select": "value", "choice": "active",
                 "check": "active"}


def widget_page_value(widget, kind):
    """The value of a control of ``kind`` as the page shows it: its Panel ``widget``'s own Bokeh property (None
    for a button)."""
    if kind not in PAGE_PROPERTY:
        return None
    return compat.widget_properties(widget, {"value": widget.value}).get(PAGE_PROPERTY[kind])


class LazyControl:
    """A control of a page element that draws it itself (a :class:`~dashboards.control_card.ControlCard`),
    whose Panel widget (``make()``: the widget, guarded) is made on first use: when the first value arrives
    or a script asks for it. A served session whose controls are never touched makes none of these widgets
    (about twenty Panel objects)."""

    kind = ""

    def __init__(self, make):
        self._make = make
        self._widget = None
        self._callbacks = []

    @property
    def made(self):
        """Whether the widget exists."""
        return self._widget is not None

    @property
    def widget(self):
        """The Panel widget that holds the value (made, and guarded, on first use)."""
        if self._widget is None:
            self._widget = widget = self._make()
            if "value" in widget.param:
                # from now on the widget's value is what the page shows (a typed 30 km/h stays 30, not
                # 30.000000000000004 back from m/s), and it follows the parameter after the card's own
                # watcher of the parameter has run
                widget.param.watch(self._changed, "value")
        return self._widget

    def _changed(self, event=None):
        for callback in self._callbacks:
            callback()

    def watch(self, callback):
        """Call ``callback()`` when the value may have changed."""
        self._callbacks.append(callback)


class ButtonControl(LazyControl):
    """A button drawn by a control card (``label``), its Panel Button (``make()``, guarded) made on first press."""

    kind = "button"

    def __init__(self, label, make):
        super().__init__(make)
        self.label = label

    def describe(self):
        return dict(label=self.label)

    def page_value(self):
        return None


class ParameterControl(LazyControl):
    """A control of parameter ``name`` of ``owner``, drawn from its declaration; its Panel widget made on first use.

    A :class:`~dashboards.control_card.ControlCard` draws the control from the declaration (:meth:`describe`,
    :meth:`page_value`, :meth:`watch`: the parameter itself); the widget that takes a page's value through its
    checks is made by ``make()`` when the first value arrives or a script asks for it (:class:`LazyControl`).

    Parameters
    ----------
    owner : param.Parameterized
        The Coach, the Scenario or the dashboard (for a dashboard setting such as ``log_x`` or ``preset``).
    name : str
        The parameter's name, the control's key.
    kind : str
        "slider", "number", "choice", "select" or "check" (see :func:`dashboards.control_card.control_item`).
    make : callable
        ``make()`` -> the guarded Panel widget linked to the parameter (:func:`slider`, :func:`choice`, ...).
    options : dict, optional
        A choice's button labels -> values (default: the parameter's objects).
    """

    def __init__(self, owner, name, kind, make, *, options=None):
        super().__init__(make)
        self.owner, self.name, self.kind = owner, name, kind
        self._options = options

    def _values(self):
        return list(self._options.values()) if self._options else list(self.owner.param[self.name].objects)

    def describe(self):
        """What the card draws, as the widget would have it: ``label``, and by kind ``start``, ``end``,
        ``step``, ``format`` (a slider), ``step`` (a number box), ``labels`` (a choice)."""
        p = self.owner.param[self.name]
        if self.kind == "slider":
            spec = declaration(self.owner, self.name)
            lo, hi = p.get_soft_bounds()
            if spec.display:
                return dict(label=spec.display_label, start=round(spec.to_display(lo), 9),
                            end=round(spec.to_display(hi), 9), step=spec.step, format=spec.number_format)
            return dict(label=p.label, start=lo, end=hi, step=spec.step, format=spec.number_format)
        if self.kind == "number":
            return dict(label=p.label, step=declaration(self.owner, self.name).step)
        if self.kind in ("choice", "select"):
            labels = list(self._options) if self._options else [str(o) for o in p.objects]
            return dict(label=p.label, labels=labels)
        return dict(label=p.label)

    def page_value(self):
        """The value as the page shows it (the widget's Bokeh property: a slider's number in its display unit,
        a choice's option index, a checkbox's state); once the widget is made, the widget's own."""
        if self._widget is not None:
            return widget_page_value(self._widget, self.kind)
        value = getattr(self.owner, self.name)
        if self.kind == "slider":
            spec = declaration(self.owner, self.name)
            return spec.to_display(value) if spec.display else value
        if self.kind == "choice":
            values = self._values()
            return values.index(value) if value in values else None
        if self.kind == "check":
            return bool(value)
        if self.kind == "select":
            return str(value)
        return value

    def watch(self, callback):
        """Call ``callback()`` when the value may have changed (the parameter's watcher, and the widget's once made)."""
        if not self._callbacks:
            self.owner.param.watch(self._changed, self.name)
        super().watch(callback)


class LazyWidgets(MutableMapping):
    """The dashboard's widgets by key, in order: ``entries`` maps each key to a widget or to a
    :class:`LazyControl`, whose widget is made when first looked up (``widgets["mass"]``). Iteration, ``in``
    and ``len`` see every key; :meth:`made` gives the widgets that exist, :meth:`holder` what holds a value."""

    def __init__(self, entries=()):
        entries = dict(entries)
        self.controls = {k: v for k, v in entries.items() if isinstance(v, LazyControl)}
        self._held = {k: v for k, v in entries.items() if k not in self.controls}
        self._order = list(entries)

    def __getitem__(self, key):
        if key not in self._held:
            self._held[key] = self.controls[key].widget  # a KeyError for a key that is neither
        return self._held[key]

    def __setitem__(self, key, widget):
        if key not in self._held and key not in self.controls:
            self._order.append(key)
        self._held[key] = widget

    def __delitem__(self, key):
        if key not in self._held and key not in self.controls:
            raise KeyError(key)
        self._held.pop(key, None)
        self.controls.pop(key, None)
        self._order.remove(key)

    def __iter__(self):
        return iter(list(self._order))

    def __len__(self):
        return len(self._order)

    def __contains__(self, key):
        return key in self._held or key in self.controls

    def holder(self, key):
        """What holds the value of ``key`` without making its widget: its :class:`LazyControl`, else the widget."""
        return self.controls[key] if key in self.controls else self._held[key]

    def made(self):
        """Key -> widget of the widgets made so far."""
        made = {}
        for k in self._order:
            if k in self._held:
                made[k] = self._held[k]
            elif self.controls[k].made:
                made[k] = self.controls[k].widget
        return made
