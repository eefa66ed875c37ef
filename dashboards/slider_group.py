"""The sidebar's sliders as one page element: :class:`SliderGroup`.

Each slider of a card is drawn by the browser's own inputs (``assets/slider_group.js``): its label
with the value, an ``<input type=range>``, a box to type the value and its note. A card's sliders are
one Panel object and one Bokeh model, where a Panel slider, its typed-value box, their row and the
note were four of each (the sidebar was most of a session's models and most of its build time).

The values live where they did: each slider key has its Panel ``FloatSlider`` (``controls.slider``,
linked to the model's parameter and guarded by the :class:`~dashboards.controls.InputGuard`), which
is not placed on the page. What the page sends (a message ``{key, value}``) goes through that
widget's client path (:func:`dashboards.panel_compat.client_change`), so the guard's checks and
messages are the same as before; the group then shows the value the widget holds, which snaps a
refused value back.
"""
from __future__ import annotations

import logging
import re

import param
from panel.custom import JSComponent

from rollover.resources import read_asset_text

from . import panel_compat as compat
from .controls import label_name_unit

__all__ = ["SliderGroup", "SLIDER_GROUP_JS", "SLIDER_GROUP_CSS", "slider_item"]

log = logging.getLogger(__name__)

SLIDER_GROUP_JS = read_asset_text("slider_group.js")

#: The group's look: the label and value above a range input and its box, the note below.
SLIDER_GROUP_CSS = """
:host { display: block; width: 100%; }
.rv-slider { margin: 2px 10px 8px 10px; }
.rv-slider-label { display: block; font-size: 13px; color: #1a1a1a; margin-bottom: 2px; }
.rv-slider-line { display: flex; align-items: center; gap: 8px; }
.rv-slider-line input[type=range] { flex: 1 1 auto; min-width: 0; accent-color: #0b5cad; height: 24px; margin: 0; }
.rv-value-box input { width: 88px; box-sizing: border-box; font: inherit; font-size: 13px; padding: 3px 4px;
                      border: 1px solid #767676; border-radius: 4px; color: #1a1a1a; background: #fff; }
.rv-slider :focus-visible { outline: 2px solid #0b5cad; outline-offset: 2px; }
.rv-ctl-note { color: #595959; font-size: 11px; margin: 2px 0 0 0; line-height: 1.25; }
"""


def _decimals(number_format):
    """Digits after the point of a numbro format ("0.000" -> 3, "0,0" -> 0)."""
    m = re.search(r"\.(0+)", number_format or "")
    return len(m.group(1)) if m else 0


def slider_item(key, widget, key_step):
    """What the page needs to draw slider ``key`` (a Panel FloatSlider holding its value in its display unit)."""
    label = widget.name or key
    fmt = widget.format if isinstance(widget.format, str) else ""
    return dict(key=key, label=label, unit=label_name_unit(label)[1], start=float(widget.start),
                end=float(widget.end), step=float(widget.step), key_step=float(key_step),
                decimals=_decimals(fmt), grouping="," in fmt)


class SliderGroup(JSComponent):
    """A card's sliders drawn by the browser's native inputs, their values held by Panel sliders.

    Parameters
    ----------
    sliders : dict
        Slider key -> the Panel ``FloatSlider`` that holds its value (display unit) and is guarded.
    key_steps : dict
        Slider key -> one arrow key's step (display unit).
    """

    items = param.List(default=[], doc="One dict per slider (:func:`slider_item`), in page order.")
    values = param.Dict(default={}, doc="Slider key -> the value held (display unit), as the page shows it.")
    notes = param.Dict(default={}, doc="Slider key -> the note under it (HTML).")
    revision = param.Integer(default=0, doc="Counts the page's values answered; the page shows the held values "
                                            "again at each (a refused value snaps back) and sends its next one.")

    _esm = SLIDER_GROUP_JS
    _stylesheets = [SLIDER_GROUP_CSS]

    def __init__(self, sliders, key_steps, **params):
        params.setdefault("sizing_mode", "stretch_width")
        params.setdefault("margin", (4, 0))
        items = [slider_item(k, w, key_steps[k]) for k, w in sliders.items()]
        super().__init__(items=items, values={k: w.value for k, w in sliders.items()}, **params)
        self.sliders = dict(sliders)
        for key, widget in self.sliders.items():
            widget.param.watch(lambda event, _key=key: self._follow(_key, event.new), "value")

    @property
    def keys(self):
        return tuple(self.sliders)

    def _follow(self, key, value):
        if self.values.get(key) != value:
            self.values = {**self.values, key: value}

    def receive(self, key, value):
        """Apply what the page sent for slider ``key``: through the slider's own client path (its checks,
        its message), then show the value it holds (a refused value snaps back). An unknown key is ignored."""
        widget = self.sliders.get(key) if isinstance(key, str) else None
        if widget is None:
            log.warning("a slider group got a value for an unknown control %r", key)
            self.revision += 1
            return
        try:
            compat.client_change(widget, {"value": value})
        finally:
            held = widget.value
            if self.values.get(key) != held:
                self.values = {**self.values, key: held}
            else:  # (the page's model may hold what it sent: a patch of ``values``)
                self.param.trigger("values")
            self.revision += 1  # the answer: the page shows the held values (a refused one snaps back)

    def _handle_msg(self, msg):
        if isinstance(msg, dict):
            self.receive(msg.get("key"), msg.get("value"))

    def _process_events(self, events):
        """A client's change of the group's own properties (the page sends messages; a modified page may
        patch ``values``): each changed value goes through :meth:`receive`, anything else is ignored."""
        values = events.get("values")
        if not isinstance(values, dict):
            if events:
                log.warning("a slider group ignored a client change of %s", ", ".join(map(str, events)))
                self.param.trigger("values")
            return
        changed = [(k, v) for k, v in values.items() if k not in self.values or self.values[k] != v]
        for key, value in changed or [(None, None)]:
            self.receive(key, value)
