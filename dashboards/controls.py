"""The dashboard's controls, made from the model's parameter declarations (:mod:`rollover.parameters`).

Every slider is ``FloatSlider.from_param`` on the :class:`rollover.Coach` or
:class:`rollover.Scenario` parameter: its label and its range are the parameter's label and its
teaching range (``soft_bounds`` where the physical range is too wide for a usable slider, else
``bounds``), its step and number format the declaration's, and the widget and the parameter are
linked both ways. V_y0 is shown in its display unit, km/h, and stored in m/s (:class:`KmhSlider`,
converted by the declaration's ``to_display``/``from_display``).

:class:`InputGuard` is the one place where a value a client sends is checked before it reaches a
widget or the model: a refused value (out of its parameter's bounds, not a
number, NaN, an option index that does not exist, a preset name that is not one) shows one message
in the parameter's own unit, the control snaps back to the value the model holds, and the message
clears on the next accepted value. Two hooks feed it (both in :mod:`dashboards.panel_compat`): each
guarded widget's ``_process_events`` (Panel's entry point for a client change) and, in a server
session, the document's ``apply_json_patch`` (where Bokeh validates a client's patch, e.g. ``null``
for a slider value).
"""
from __future__ import annotations

import base64
import binascii
import logging
import math
import numbers
import re

import numpy as np
import panel as pn
from bokeh.document.events import ModelChangedEvent

from rollover.parameters import PARAMETERS

from . import panel_compat as compat

__all__ = ["SLIDERS", "KmhSlider", "slider", "choice", "duration_input", "INERTIA_OPTIONS", "InputGuard",
           "number_check", "index_check", "option_check", "slider_checks", "label_name_unit", "sliders_of",
           "declaration", "sidebar_cards", "duration_check", "DURATION_ORDER",
           "bounded_number_check", "range_check", "upload_check", "press_check", "widget_checks", "UNCHECKED_WIDGETS",
           "control_name"]

log = logging.getLogger(__name__)


def sliders_of(table):
    """Slider key (the parameter's name) -> (owner, step, number format) of the declarations ``table``."""
    return {p.name: (p.owner, p.step, p.number_format) for p in table if p.control == "slider"}


def sidebar_cards(table):
    """Card title -> the declarations placed in it, each card in the order of its ``card_order``."""
    cards = {}
    for p in sorted((p for p in table if p.card), key=lambda p: p.card_order):
        cards.setdefault(p.card, []).append(p)
    return cards


def declaration(owner, name):
    """The declaration (:class:`rollover.parameters.Parameter`) of parameter ``name`` of ``owner``."""
    return next(p for p in type(owner).declarations if p.name == name)


#: The sliders: key (the parameter's name) -> (owner, step, number format). Labels and ranges come
#: from the parameters.
SLIDERS = sliders_of(PARAMETERS)
#: Button labels of the inertia source (values: Coach.inertia_source objects).
INERTIA_OPTIONS = {"measured I_xx": "measured", "I_xx from k₁": "k1"}


def label_name_unit(label):
    """(name, unit) of a label "Name [unit]" ("-" for a dimensionless "[-]", "" without brackets)."""
    m = re.match(r"\s*(.*?)\s*\[([^\]]*)\]\s*$", label or "")
    return (m.group(1), m.group(2)) if m else ((label or "").strip(), "")


def _num(x):
    return f"{float(x):.6g}"


def number_check(owner, name, to_param=float, from_param=float, unit=None):
    """A check of a client's number for parameter ``name`` of ``owner``, shown in the widget's unit.

    ``to_param``/``from_param`` convert between the widget's unit and the parameter's (km/h and m/s
    for V_y0); ``unit`` is the widget's unit (default: the one in the parameter's label). Returns
    ``check(value) -> message or None``.
    """
    p = owner.param[name]
    label, label_unit = label_name_unit(p.label)
    unit = label_unit if unit is None else unit
    unit_text = "" if unit in ("", "-") else f" {unit}"
    lo, hi = p.bounds or (None, None)

    def check(value):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            return f"{label} must be a number{unit_text and ' in' + unit_text} (got {value!r})"
        if not math.isfinite(value):
            return f"{label} must be a finite number{unit_text and ' in' + unit_text} (got {value!r})"
        x = to_param(value)
        if (lo is not None and x < lo) or (hi is not None and x > hi):
            lo_t = "-inf" if lo is None else _num(from_param(lo))
            hi_t = "inf" if hi is None else _num(from_param(hi))
            return f"{label} must lie in [{lo_t}, {hi_t}]{unit_text} (got {_num(value)}{unit_text})"
        return None
    return check


#: The Δt pair whose typed values must stay in order: name -> (the other end's name, -1: below it, +1: above it).
DURATION_ORDER = {"duration_min": ("duration_max", -1), "duration_max": ("duration_min", +1)}


def duration_check(owner, name):
    """:func:`number_check` of Δt min or Δt max [s], and the two ends in order: a Δt min at or above Δt max (or
    a Δt max at or below Δt min) is refused with a message in seconds, never swapped behind the boxes' backs."""
    in_range = number_check(owner, name)
    if name not in DURATION_ORDER:
        return in_range
    other, side = DURATION_ORDER[name]
    label, other_label = (label_name_unit(owner.param[n].label)[0] for n in (name, other))

    def check(value):
        msg = in_range(value)
        if msg:
            return msg
        held = getattr(owner, other)
        if (held - value) * side >= 0:  # not on its side of the other end
            relation = "less" if side < 0 else "greater"
            return f"{label} must be {relation} than {other_label} = {_num(held)} s (got {_num(value)} s)"
        return None
    return check


def index_check(label, n_options):
    """A check of a client's option index (``active``) among ``n_options()`` options."""
    def check(value):
        n = n_options()
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 0 <= value < n:
            return f"{label}: no option number {value!r} (there are {n})"
        return None
    return check


def option_check(label, options):
    """A check of a client's choice among ``options()`` (e.g. a Select's labels)."""
    def check(value):
        opts = list(options())
        if not isinstance(value, str) or value not in opts:
            choices = ", ".join(map(repr, opts)) if len(opts) <= 4 else f"the {len(opts)} listed"
            return f"{label} must be one of {choices} (got {value!r})"
        return None
    return check


def choices_check(label, options, max_items):
    """A check of a client's multiple choice: a list of at most ``max_items`` distinct names among ``options()``."""
    def check(value):
        opts = list(options())
        if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
            return f"{label}: a list of names is expected (got {value!r})"
        unknown = [v for v in value if v not in opts]
        if unknown:
            return f"{label}: no vehicle named {', '.join(map(repr, unknown[:3]))} (choose among the listed ones)"
        if len(set(value)) != len(value) or len(value) > max_items:
            return f"{label}: at most {max_items} different vehicles (got {len(value)})"
        return None
    return check


def bounded_number_check(label, lo=None, hi=None, whole=False):
    """A check of a client's number for a control labelled ``label`` ("Name [unit]") within ``[lo, hi]``
    (either may be None, or a callable giving the current end: a player's last frame changes with its
    data), a whole number if ``whole``: the message names the control and its unit."""
    name, unit = label_name_unit(label)
    unit_text = "" if unit in ("", "-") else f" {unit}"
    kind = "a whole number" if whole else "a number"

    def check(value):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            return f"{name} must be {kind}{unit_text and ' in' + unit_text} (got {value!r})"
        if not math.isfinite(value):
            return f"{name} must be a finite number{unit_text and ' in' + unit_text} (got {value!r})"
        if whole and value != int(value):
            return f"{name} must be a whole number{unit_text and ' in' + unit_text} (got {_num(value)})"
        low, high = (end() if callable(end) else end for end in (lo, hi))
        if (low is not None and value < low) or (high is not None and value > high):
            lo_t, hi_t = ("-inf" if low is None else _num(low)), ("inf" if high is None else _num(high))
            return f"{name} must lie in [{lo_t}, {hi_t}]{unit_text} (got {_num(value)}{unit_text})"
        return None
    return check


def range_check(label, lo, hi):
    """A check of a client's (low, high) pair for a range control: two numbers in ``[lo, hi]``, low ≤ high."""
    name, unit = label_name_unit(label)
    unit_text = "" if unit in ("", "-") else f" {unit}"
    end = bounded_number_check(label, lo, hi)

    def check(value):
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            return f"{name} must be two numbers (low, high){unit_text and ' in' + unit_text} (got {value!r})"
        msg = end(value[0]) or end(value[1])
        if msg:
            return msg
        if value[0] > value[1]:
            return (f"{name}: the low end must not exceed the high end "
                    f"(got {_num(value[0])} > {_num(value[1])}{unit_text})")
        return None
    return check


def upload_check(label):
    """A check of a client's file upload: base64 data of a file that is not empty."""
    def check(value):
        if not isinstance(value, str):
            return f"{label}: the page sent no file data (got {type(value).__name__})"
        if not value:
            return f"{label}: the file is empty (0 bytes)"
        try:
            base64.b64decode(value, validate=True)
        except (binascii.Error, ValueError):
            return f"{label}: the page sent file data that is not base64 (the file was not read)"
        return None
    return check


def control_name(widget):
    """A name for a control without a label: its ``rv-w-KEY`` class as words ("Vehicle upload"), else its type."""
    key = next((c[len("rv-w-"):] for c in (widget.css_classes or []) if c.startswith("rv-w-")), "")
    return key.replace("_", " ").replace("-", " ").strip().capitalize() or type(widget).__name__


#: Widgets that send no value a check could refuse (clicks are events; text is display only).
UNCHECKED_WIDGETS = (pn.widgets.Button, pn.widgets.FileDownload, pn.widgets.StaticText)


def press_check(label):
    """The check of a button a control card draws (:class:`~dashboards.control_card.ControlCard`): its page
    sends a press as ``true``, which never reaches a check; any other value is refused, naming the button."""
    return lambda v: f"{label}: a press of the button is expected (got {v!r})"


def widget_checks(widget, label=None, bounds=None):
    """Client-value checks made from the widget itself (its type, ``start``/``end``, options), for a control
    with no declaration of its own (the Uncertainty tab's spreads and counts, the motion player, the
    vehicle upload, an editable slider's boxes). ``bounds``: (lo, hi) to use instead of the widget's own
    (a range slider's fixed ends). Returns ``{Bokeh property: check}``; empty for a widget not checked."""
    label = label or widget.name or control_name(widget)
    if isinstance(widget, pn.widgets.FileInput):
        return {"value": upload_check(label)}
    if isinstance(widget, pn.widgets.Checkbox):
        return {"active": lambda v: None if isinstance(v, bool) else f"{label_name_unit(label)[0]}: "
                                                                     f"on or off is expected (got {v!r})"}
    if isinstance(widget, pn.widgets.RadioButtonGroup):
        return {"active": index_check(label_name_unit(label)[0], lambda: len(widget.options))}
    if isinstance(widget, pn.widgets.Select):
        return {"value": option_check(label_name_unit(label)[0], lambda: widget.labels)}
    if isinstance(widget, (pn.widgets.EditableRangeSlider, pn.widgets.RangeSlider)):
        lo, hi = bounds or (getattr(widget, "fixed_start", None), getattr(widget, "fixed_end", None))
        check = range_check(label, (lambda: widget.start) if lo is None else lo,
                            (lambda: widget.end) if hi is None else hi)
        return {"value": check, "value_throttled": check}
    if isinstance(widget, (pn.widgets.Player, pn.widgets.IntSlider, pn.widgets.IntInput, pn.widgets.FloatSlider,
                           pn.widgets.FloatInput)):
        lo, hi = bounds or (lambda: widget.start, lambda: widget.end)
        whole = isinstance(widget, (pn.widgets.Player, pn.widgets.IntSlider, pn.widgets.IntInput))
        check = bounded_number_check(label, lo, hi, whole=whole)
        return {"value": check, "value_throttled": check}
    return {}


class InputGuard:
    """Checks what a client sends to the guarded widgets: a refused value gives a message, never a traceback.

    Parameters
    ----------
    show : callable
        ``show(text)`` shows the message on the page (``""`` clears it).

    ``add(widget, checks)`` guards a widget: ``checks`` maps a Bokeh property name (what the client
    sends: ``value``, ``value_throttled``, ``active``) to ``check(value) -> message or None``. A
    refused value is not applied and the widget's model is sent the held value again; a property
    without a check is applied, and an exception while applying it is shown as a message too. The
    message clears on the next accepted value of any guarded widget.
    """

    def __init__(self, show):
        self.show = show
        self.widgets = []
        self._checks = {}  # id(widget) -> checks
        self.message = ""

    def add(self, widget, checks=None):
        checks = dict(checks or {})

        def process(original, events, _w=widget, _checks=checks):
            self.process(_w, original, _checks, events)

        compat.wrap_process_events(widget, process)
        self.widgets.append(widget)
        self._checks[id(widget)] = checks
        return widget

    def guards(self, widget):
        """Whether ``widget`` is guarded."""
        return id(widget) in self._checks

    def cover(self, layout):
        """Guard every widget of ``layout`` not guarded yet with :func:`widget_checks` (an editable range
        slider's boxes and slider with its label and fixed ends), and the ``held_widgets`` of a page element
        that draws controls whose values they hold (a :class:`~dashboards.control_card.ControlCard`), so a
        control added to any view is guarded without a hand list. Returns the number of widgets it guarded now."""
        found = [w for w in layout.select(pn.widgets.Widget) if not isinstance(w, UNCHECKED_WIDGETS)]
        # the widgets holding the values that a page element draws (a ControlCard's ``held_widgets``)
        found += [w for o in layout.select(lambda o: hasattr(o, "held_widgets")) for w in o.held_widgets]
        owner = {}
        for w in found:
            if isinstance(w, pn.widgets.CompositeWidget):
                for part in w._composite.select(pn.widgets.Widget):
                    owner.setdefault(id(part), w)
        added = 0
        for w in found:
            if self.guards(w):
                continue
            parent = owner.get(id(w))
            if parent is not None:
                bounds = (getattr(parent, "fixed_start", None), getattr(parent, "fixed_end", None))
                checks = widget_checks(w, label=parent.name, bounds=bounds if None not in bounds else None)
            else:
                checks = widget_checks(w)
            self.add(w, checks)
            added += 1
        return added

    def _set(self, text):
        if text != self.message:
            self.message = text
            self.show(text)

    def process(self, widget, original, checks, events):
        refused = {}
        for attr, value in list(events.items()):
            check = checks.get(attr)
            msg = check(value) if check is not None else None
            if msg:
                refused[attr] = msg
                events.pop(attr)
        if events:
            try:
                original(events)
            except Exception as exc:  # noqa: BLE001 - a client value must never end in a traceback
                log.warning("refused a client value for %s %r: %s: %s", type(widget).__name__, dict(events),
                            type(exc).__name__, exc)
                refused.update({a: f"{_widget_label(widget)}: {exc}" for a in events})
        if refused:
            self._set(next(iter(refused.values())))
            self.resend(widget)
        else:
            self._set("")

    @staticmethod
    def resend(widget):
        """Send the widget's held value to its models again (the page's control snaps back)."""
        props = compat.widget_properties(widget, {k: getattr(widget, k) for k in ("value", "active")
                                                  if k in widget.param})
        for ref, model in compat.widget_models(widget):
            for attr, value in props.items():
                if attr not in model.properties():
                    continue
                doc = model.document
                if getattr(model, attr) != value:
                    # marked as Panel's own change, so the widget does not take it for a client's
                    compat.mark_own_change(widget, ref, attr)
                    setattr(model, attr, value)
                elif doc is not None:  # same on the server, but the page shows something else
                    doc.callbacks.trigger_on_change(ModelChangedEvent(doc, model, attr, value))

    def install_document(self, doc):
        """Guard a session's document: a client patch Bokeh refuses (e.g. ``null`` for a slider value)
        gives the widget's message and snaps the control back instead of a logged traceback."""
        return compat.guard_json_patches(doc, self._refused_patch)

    def _refused_patch(self, patch_json, exc):
        changes = []  # (model id, attr, new) of the patch's ModelChanged events
        content = getattr(patch_json, "content", patch_json)  # a Serialized patch from the server protocol
        try:
            for event in content.get("events", []):
                model = event.get("model") or {}
                if isinstance(model, dict) and "id" in model:
                    changes.append((model["id"], event.get("attr"), event.get("new")))
        except AttributeError:
            pass
        log.warning("refused a client patch: %s", str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
        hit = False
        for w in self.widgets:
            model_ids = {model.id for _, model in compat.widget_models(w)}
            for ref, attr, new in changes:
                if ref not in model_ids:
                    continue
                hit = True
                if isinstance(exc, RecursionError):  # the value cannot even be shown
                    self._set(f"{_widget_label(w)}: the page sent a value nested too deeply for this control")
                    self.resend(w)
                    continue
                check = self._checks[id(w)].get(attr)
                msg = check(new) if check is not None else None
                self._set(msg or f"{_widget_label(w)}: the page sent a value this control cannot take ({new!r})")
                self.resend(w)
        if not hit:
            self._set("The page sent a value that could not be applied; it was ignored.")


def _widget_label(widget):
    return getattr(widget, "name", "") or type(widget).__name__


def _look(key):
    return dict(css_classes=[f"rv-w-{key}"], sizing_mode="stretch_width")


def slider(key, owner):
    """The slider of parameter ``key`` of ``owner`` (a Coach or a Scenario), linked both ways."""
    spec = declaration(owner, key)
    if spec.display:
        return KmhSlider(owner, key, step=spec.step, format=spec.number_format).widget  # lives on in its watchers
    return pn.widgets.FloatSlider.from_param(owner.param[key], step=spec.step, format=spec.number_format,
                                             **_look(key))


def choice(owner, name, options=None):
    """Radio buttons for a ``param.Selector`` (``options``: label -> value, default the objects)."""
    kw = dict(_look(name), color="default")
    if options is not None:
        kw["options"] = options
    return pn.widgets.RadioButtonGroup.from_param(owner.param[name], **kw)


def duration_input(owner, name, step=None):
    """A number input for Δt min/max, linked to the scenario (step: the declaration's)."""
    step = declaration(owner, name).step if step is None else step
    return pn.widgets.FloatInput.from_param(owner.param[name], step=step, css_classes=[f"rv-w-{name}"], width=130)


def slider_checks(key, owner):
    """The client-value checks of slider ``key`` (see :class:`InputGuard`), in the slider's unit."""
    spec = declaration(owner, key)
    check = (number_check(owner, key, to_param=spec.from_display, from_param=spec.to_display, unit=spec.display_unit)
             if spec.display else number_check(owner, key))
    return {"value": check, "value_throttled": check}


class KmhSlider:
    """A slider in a parameter's display unit (km/h for a speed stored in m/s): range and label from its declaration.

    ``widget`` is the Panel FloatSlider; the slider and the parameter follow each other.
    """

    def __init__(self, owner, name, *, step, format):
        self.owner, self.name = owner, name
        self.spec = spec = declaration(owner, name)
        lo, hi = owner.param[name].get_soft_bounds()
        self.widget = pn.widgets.FloatSlider(
            label=spec.display_label, start=round(spec.to_display(lo), 9), end=round(spec.to_display(hi), 9),
            step=step, value=spec.to_display(getattr(owner, name)), format=format, **_look(name))
        self._syncing = False
        self.widget.param.watch(self._to_model, "value")
        owner.param.watch(self._to_widget, name)

    def _to_model(self, event):
        if not self._syncing:
            setattr(self.owner, self.name, self.spec.from_display(event.new))

    def _to_widget(self, event):
        value = self.spec.to_display(event.new)
        if not np.isclose(self.widget.value, value, rtol=1e-12, atol=1e-12):
            self._syncing = True
            try:
                self.widget.value = value
            finally:
                self._syncing = False
