"""The census of every dashboard control's answer to a bad value a modified page can send.

The dashboard is built in-process and placed in a Bokeh document with its input guard installed, as
a served session has it (``tests/conftest.py``'s ``dash`` fixture with ``document=True``); every tab
is shown once so that lazily built views exist. EVERY widget is then found by walking the Panel
layout (``select(Widget)``, which enters tabs, cards, viewers and composite widgets such as an
editable range slider's boxes): no hand list, so a new control is covered automatically. Buttons
and display-only widgets (``Button``, ``FileDownload``, ``StaticText``) carry no client value and are
listed but not tried.

Each value of :data:`BAD_VALUES` is sent to each control's client property (``value``, or ``active``
for radio groups, checkboxes and tabs) the way a browser's patch arrives: a value Bokeh's property
validation refuses goes through the document's ``apply_json_patch`` (where Bokeh validates a
PATCH-DOC), any other through the widget's ``_process_events`` (Panel's entry point for a client
change). Each case is one of:

* ``clear``     — a message naming the control (its label) and, if it has one, its unit, and the
  control snapped back (the widget and its Bokeh model hold the value held before);
* ``unclear``   — a message, but it does not name the control or its unit, or the control moved;
* ``silent``    — no message and the value snapped back or was ignored;
* ``accepted``  — no message and the control took the value;
* ``traceback`` — an exception escaped, or a traceback was logged.

A value that is a valid one for a control (``1.5`` for a float slider whose range holds it) is not
tried: ``1.5`` is tried only on whole-number properties, and an ``unknown option`` only on choices.

    python benchmarks/control_catalogue.py [-v] [--json]

Prints the table (a row per control); ``-v`` prints every non-clear case. Asserts nothing
(``tests/test_control_catalogue.py`` does).
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import logging
import math
import re
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # run as a script from a checkout

OUTCOMES = ("clear", "unclear", "silent", "accepted", "traceback")
#: (description, value) of what a modified page may send.
BAD_VALUES = (("'abc'", "abc"), ("''", ""), ("None", None), ("nan", math.nan), ("inf", math.inf),
              ("-inf", -math.inf), ("-1e308", -1e308), ("1e308", 1e308), ("1.5 (whole-number property)", 1.5),
              ("a list", [1e308, "abc"]), ("a dict", {"a": 1}), ("an unknown option", "no such option"),
              ("a list of unknown names", ["no such vehicle"]))
#: Widgets with no client value to try (their clicks are events, not values; text is display only).
NOT_TRIED = ("Button", "FileDownload", "StaticText", "Toggle")


def build_dashboard():
    """``(dashboard, root, document)``: built as a served session is, every tab shown once."""
    from bokeh.document import Document

    from dashboards import create_dashboard

    dash = create_dashboard()
    root = dash.__panel__()
    doc = Document()
    doc.add_root(root.get_root(doc))
    dash.input_guard.install_document(doc)
    for i in range(len(dash.tabs)):  # every lazily built view exists from now on
        dash.tabs.active = i
    dash.tabs.active = 0
    return dash, root, doc


def controls(dash, root):
    """``[(label, widget)]``: every widget of the layout once (and the tab bar), with the label a person
    reads for it (a value box or an editable slider's box: its slider's label)."""
    import panel as pn

    from dashboards.controls import control_name, label_name_unit

    found, seen = [], set()
    for w in [dash.tabs, *root.select(pn.widgets.Widget)]:
        if id(w) not in seen:
            seen.add(id(w))
            found.append(w)
    owner = {}
    for w in found:
        if isinstance(w, pn.widgets.CompositeWidget):
            for sub in w._composite.select(pn.widgets.Widget):
                owner.setdefault(id(sub), w)
    by_class = {c: w for w in found for c in (w.css_classes or [])}
    out = []
    for w in found:
        label = "Tab" if w is dash.tabs else w.name
        if not label_name_unit(label)[0]:
            parent = owner.get(id(w))
            boxed = next((c[len("rv-w-"):-len("-box")] for c in (w.css_classes or []) if c.endswith("-box")), None)
            if parent is not None:
                label = parent.name
            elif boxed and f"rv-w-{boxed}" in by_class:
                label = by_class[f"rv-w-{boxed}"].name
        out.append((label or control_name(w), w))
    return out + card_controls(root)


class CardControl:
    """A control of a :class:`~dashboards.control_card.ControlCard`: the page sends its value as a message
    ``{key, value}`` (:meth:`~dashboards.control_card.ControlCard.receive`), not as a widget's property."""

    def __init__(self, card, key):
        self.card, self.key = card, key
        item = next(i for i in card.items if i["key"] == key)
        self.name, self.kind = item["label"], item["kind"]
        self.css_classes = [f"rv-w-{key}"]

    @property
    def value(self):
        return self.card.values[self.key]

    @property
    def options(self):
        return next(i for i in self.card.items if i["key"] == self.key).get("options")

    def page_values(self, doc):
        """The value the page's element holds for this control (one per model in ``doc``)."""
        return [m.data.values.get(self.key) for _, (m, _) in self.card._models.items() if m.document is doc]


def card_controls(root):
    """``[(label, CardControl)]`` of every control card of ``root``."""
    from dashboards.control_card import ControlCard

    return [(c.name, c) for card in root.select(ControlCard) for c in (CardControl(card, k) for k in card.keys)]


def client_property(widget):
    """``(Bokeh property, Panel parameter)`` a client sends for ``widget``."""
    mapping = getattr(widget, "_property_mapping", None) or getattr(widget, "_rename", {})
    for pname in ("value", "active"):
        if pname in widget.param:
            return (mapping.get(pname) or pname), pname
    return None, None


def _applies(desc, value, widget, pname):
    import panel as pn

    current = getattr(widget, pname)
    whole = isinstance(current, int) and not isinstance(current, bool)
    if desc.startswith("1.5"):
        return whole
    choice = (isinstance(widget, (pn.widgets.Select, pn.widgets.MultiChoice, pn.widgets.RadioButtonGroup))
              or getattr(widget, "kind", None) == "choice")
    if desc == "an unknown option":
        return choice
    if desc == "a list of unknown names":
        return isinstance(widget, pn.widgets.MultiChoice)
    return True


def _models(widget):
    from dashboards import panel_compat as compat

    return [model for _, model in compat.widget_models(widget)]


def _same(a, b):
    try:
        if a == b:
            return True
    except Exception:  # noqa: BLE001 - arrays and such compare elementwise
        return False
    try:
        return math.isnan(a) and math.isnan(b)
    except TypeError:
        return False


def _model_value(model, prop, unset):
    try:
        return getattr(model, prop)
    except ValueError:  # Bokeh's UnsetValueError: never set, so nothing to snap back
        return unset


def _message(dash):
    pane = dash.input_message
    return pane.object if pane.visible else ""


class _Records(logging.Handler):
    def __init__(self):
        super().__init__(logging.DEBUG)
        self.records = []

    def emit(self, record):
        self.records.append(record)


def try_value(dash, doc, label, widget, prop, pname, value):
    """``(outcome, message)`` of sending ``value`` for ``widget``'s ``prop`` as a page would."""
    from dashboards import panel_compat as compat

    dash.input_guard._set("")
    if isinstance(widget, CardControl):
        return _try_card_control(dash, doc, label, widget, value)
    held = getattr(widget, pname)
    models = [m for m in _models(widget) if m.document is doc]  # a hidden tab's models are not on the page
    valid_for_bokeh = all(m.lookup(prop).property.is_valid(value) for m in models if prop in m.properties())
    if valid_for_bokeh or not models:
        failure = _captured(lambda: widget._process_events({prop: value}))
    else:
        failure = _captured(lambda: doc.apply_json_patch({"events": [{"kind": "ModelChanged", "model": {
            "id": models[0].id}, "attr": prop, "new": value}]}))
    if failure:
        return "traceback", failure
    now = getattr(widget, pname)
    moved = not _same(now, held)
    expected = compat.widget_properties(widget, {pname: now}).get(prop, None)
    model_back = all(_same(_model_value(m, prop, expected), expected) for m in models if prop in m.properties())
    return _outcome(dash, label, moved, model_back)


def _outcome(dash, label, moved, back):
    from html import unescape

    from dashboards.controls import label_name_unit

    message = unescape(_message(dash))
    if not message:
        return ("accepted" if moved else "silent"), ""
    name, unit = label_name_unit(label)
    name = re.sub(r"\s*\([^)]*\)$", "", name)  # "Vehicles to compare (2–4; ...)": its name without the hint
    names_it = name in message and (unit in ("", "-") or unit in message)
    return ("clear" if names_it and not moved and back else "unclear"), message


def _captured(send):
    """Run ``send()`` with every log record and stderr captured: what went wrong as a traceback would show it
    (an exception, a logged traceback), or "" when nothing did."""
    handler, err = _Records(), io.StringIO()
    loggers = [logging.getLogger(n) for n in ("", "panel", "bokeh", "param", "dashboards")]
    saved = [(lg, lg.handlers[:], lg.propagate) for lg in loggers]
    for lg in loggers:  # every record to the census, none to the terminal
        lg.handlers[:] = [handler]
        lg.propagate = False
    raised = None
    try:
        with contextlib.redirect_stderr(err):
            send()
    except Exception as exc:  # noqa: BLE001 - what the census counts
        raised = exc
    finally:
        for lg, handlers, propagate in saved:
            lg.handlers[:] = handlers
            lg.propagate = propagate
    if raised is not None or "Traceback" in err.getvalue() or any(r.exc_info for r in handler.records):
        return f"{type(raised).__name__ if raised else 'logged'}: {raised or err.getvalue()[-200:]}"
    return ""


def _try_card_control(dash, doc, label, control, value):
    """:func:`try_value` for a control of a control card: the page's message, then the held value shown again."""
    held = control.value
    failure = _captured(lambda: control.card.receive(control.key, value))
    if failure:
        return "traceback", failure
    moved = not _same(control.value, held)
    back = all(_same(v, control.value) for v in control.page_values(doc))
    return _outcome(dash, label, moved, back)


def census():
    """``(rows, cases)``: a row per control (label, widget type, property, counts per outcome) and every case.

    Each control is tried while the tab showing it is the active one (a dynamic tab's models exist on the
    page only while it is shown), as a person reaches it."""
    dash, root, doc = build_dashboard()
    found = controls(dash, root)
    results = {}
    for tab in range(len(dash.tabs)):
        dash.tabs.active = tab
        for label, widget in found:
            shown = widget.page_values(doc) if isinstance(widget, CardControl) else [
                m for m in _models(widget) if m.document is doc]
            if id(widget) in results or not shown:
                continue
            results[id(widget)] = _try_control(dash, doc, label, widget)
    dash.tabs.active = 0
    rows, cases = [], []
    for label, widget in found:  # a widget never on the page: its Panel entry point alone
        row, its_cases = results.get(id(widget)) or _try_control(dash, doc, label, widget)
        rows.append(row)
        cases += its_cases
    return rows, cases


def _try_control(dash, doc, label, widget):
    import panel as pn

    kind = type(widget).__name__
    if isinstance(widget, CardControl):
        kind = f"{type(widget).__name__} ({widget.kind})"
        prop, pname = "message", "value"
    else:
        prop, pname = client_property(widget)
    if isinstance(widget, pn.widgets.CompositeWidget):  # no value of its own on the page: its parts are tried
        return dict(control=label, widget=kind, property="(parts)", tried=0, **{o: 0 for o in OUTCOMES}), []
    if kind in NOT_TRIED or prop is None:
        return dict(control=label, widget=kind, property="—", tried=0, **{o: 0 for o in OUTCOMES}), []
    counts, cases = Counter(), []
    for desc, value in BAD_VALUES:
        if not _applies(desc, value, widget, pname):
            continue
        outcome, message = try_value(dash, doc, label, widget, prop, pname, value)
        counts[outcome] += 1
        cases.append(dict(control=label, widget=kind, property=prop, value=desc, outcome=outcome, message=message))
    return dict(control=label, widget=kind, property=prop, tried=sum(counts.values()),
                **{o: counts[o] for o in OUTCOMES}), cases


def print_table(rows, cases, verbose=False):
    width = min(60, max(len(r["control"]) for r in rows))
    print(f"{'control':<{width}} | {'widget':<19} | {'property':<8} | tried | " + " | ".join(OUTCOMES))
    for r in rows:
        print(f"{r['control'][:width]:<{width}} | {r['widget']:<19} | {r['property']:<8} | {r['tried']:>5} | "
              + " | ".join(f"{r[o]:>{len(o)}}" for o in OUTCOMES))
    total = Counter()
    for r in rows:
        total.update({o: r[o] for o in OUTCOMES})
    print(f"\n{len(rows)} widgets ({sum(r['tried'] > 0 for r in rows)} tried), {len(cases)} cases: "
          + ", ".join(f"{o} {total[o]}" for o in OUTCOMES))
    if verbose:
        for c in cases:
            if c["outcome"] != "clear":
                print(f"- {c['outcome']}: {c['control']} ({c['widget']}.{c['property']}) = {c['value']}: "
                      f"{c['message'][:160]}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="print every case that is not clear")
    parser.add_argument("--json", action="store_true", help="print rows and cases as JSON")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.ERROR)
    rows, cases = census()
    if args.json:
        print(json.dumps(dict(rows=rows, cases=cases), indent=1, default=str))
    else:
        print_table(rows, cases, args.verbose)


if __name__ == "__main__":
    main()
