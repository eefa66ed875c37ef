"""The figure families, each declared once: from :data:`FAMILIES` follow the dashboard's tabs, the
report's figures and sections, and the notebook's ``RolloverDashboard.view(key)``.

Adding a figure family is one :class:`FigureFamily` entry here (with its data function in
:mod:`dashboards.data` and, if no existing builder fits, a builder in :mod:`dashboards.figures`).

Usable without a server (static export, tests, notebooks)::

    from rollover import Scenario
    from dashboards.families import figure_data, static_figures

    data = figure_data(Scenario())       # {key: plain dict of numpy arrays and strings}
    figs = static_figures(Scenario())    # {key: Bokeh LayoutDOM}, e.g. for bokeh.embed.file_html
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

from . import data as D
from . import figures as F
from .motion_figure import MotionFigure
from .tables import html_text

__all__ = ["FigureFamily", "FAMILIES", "SECTIONS", "family", "figure_data", "static_figures", "curve_keys"]


@dataclass(frozen=True)
class FigureFamily:
    """One figure family: what it shows, where it goes, how its data and its figure are made.

    Attributes
    ----------
    key : str
        Stable key (Bokeh model names ``"<key>:<curve>"``, ``data-figure`` in the report).
    tab : str
        Dashboard tab label; families with the same label share a tab, in declaration order.
    section : str
        Key of the report section (:data:`SECTIONS`).
    data : callable
        ``data(scenario) -> dict`` (:mod:`dashboards.data`); may raise ``ValueError`` for parameters
        the model rejects.
    builder : callable
        ``builder(key, data, *, output_backend, log_x, dashboard) -> figure object`` with ``.figure``
        and ``.update(data)``.
    selector : (str, str or None), optional
        ``(model, component)`` when the report's V_y0 selector drives a highlighted curve here:
        "obstacle" or "two_vehicle" and the §2.2 component.
    variant_note : bool
        The view shows the §2.2 energy-balance note above the plot.
    deferred : bool
        The dashboard computes it a tick after the plots of the shown tab (slow §3.2 views).
    """

    key: str
    tab: str
    section: str
    data: Callable
    builder: Callable
    selector: Optional[tuple] = None
    variant_note: bool = False
    deferred: bool = False

    @property
    def is_curve(self):
        """A k–Δt family (a :class:`~dashboards.figures.CurveFigure`: log/linear Δt axis, legend aside)."""
        return self.builder is _curves


def _curves(key, data, *, output_backend="canvas", log_x=True, dashboard=False):
    # dashboard: titles without slider values (a title change re-lays out the figure in the browser),
    # and the legend in a figure of its own that no update touches
    return F.CurveFigure(key, data, log_x=log_x, output_backend=output_backend, short_title=dashboard,
                         separate_legend=dashboard)


def _v2(key, data, *, output_backend="canvas", log_x=True, dashboard=False):
    return F.V2Figure(data, output_backend=output_backend)


def _motion(key, data, *, output_backend="canvas", log_x=True, dashboard=False):
    return MotionFigure(data, output_backend=output_backend)


def _tilt(key, data, *, output_backend="canvas", log_x=True, dashboard=False):
    from .tilt_figure import TiltFigure
    return TiltFigure(data, output_backend=output_backend)


#: Report sections: key -> title.
SECTIONS = {"s21": "§2.1 Critical impact force: coach against a road obstacle",
            "s22": "§2.2 Critical impact force: two vehicles",
            "s32": "§3.2 The 180° rollover",
            "tilt": "The tilt table: on springs and tyres (our extension of the rigid model)"}

#: Every figure family, in dashboard order.
FAMILIES = (
    FigureFamily("obstacle_vy0", "§2.1 k_G: V_y0 family", "s21", D.obstacle_vy0_data, _curves,
                 selector=("obstacle", None)),
    FigureFamily("obstacle_hg", "§2.1 k_G: H_g family", "s21", D.obstacle_hg_data, _curves),
    FigureFamily("two_vehicle_y", "§2.2 k_Gy: V_y0 family", "s22", lambda s: D.two_vehicle_data(s, "y"), _curves,
                 selector=("two_vehicle", "y"), variant_note=True),
    FigureFamily("two_vehicle_z", "§2.2 k_Gz: V_y0 family", "s22", lambda s: D.two_vehicle_data(s, "z"), _curves,
                 selector=("two_vehicle", "z"), variant_note=True),
    FigureFamily("two_vehicle_hp", "§2.2 H_p family", "s22", D.two_vehicle_hp_data, _curves, variant_note=True),
    FigureFamily("motion", "§3.2 Motion and V2", "s32", D.motion_data, _motion, deferred=True),
    FigureFamily("v2_vs_h", "§3.2 Motion and V2", "s32", D.v2_vs_h_data, _v2, deferred=True),
    FigureFamily("tilt", "Tilt table", "tilt", D.tilt_data, _tilt),
)
_BY_KEY = {f.key: f for f in FAMILIES}


def family(key):
    """The :class:`FigureFamily` of ``key``; ``ValueError`` naming the keys otherwise."""
    try:
        return _BY_KEY[key]
    except KeyError:
        raise ValueError(f"key must be one of {', '.join(map(repr, _BY_KEY))} (got {key!r})") from None


def curve_keys():
    """The keys of the k–Δt curve families."""
    return tuple(f.key for f in FAMILIES if f.is_curve)


def figure_data(scenario, keys=None):
    """The data behind every figure family, ``{key: dict}``.

    A family whose model rejects the current parameters maps to ``{"error": message}``.
    """
    out = {}
    for fam in FAMILIES if keys is None else [family(k) for k in keys]:
        try:
            out[fam.key] = fam.data(scenario)
        except ValueError as exc:  # a parameter combination the model rejects
            out[fam.key] = dict(error=str(exc))
    return out


def static_figures(scenario, *, output_backend="canvas", log_x=True, data=None):
    """One standalone Bokeh object per figure family, ``{key: LayoutDOM}``.

    Needs no server: the objects can go to ``bokeh.embed.file_html``/``components``. The motion
    figure comes with a frame slider wired by a CustomJS callback, so it animates without Python.
    A family the model rejects for these parameters maps to a Bokeh ``Div`` carrying the message.
    ``data`` reuses a :func:`figure_data` result.
    """
    from bokeh.layouts import column
    from bokeh.models import Div, Slider

    data = figure_data(scenario) if data is None else data
    out = {}
    for fam in FAMILIES:
        d = data[fam.key]
        if d.get("error"):
            out[fam.key] = Div(text=f"<b>{html_text(fam.key)}</b>: {html_text(d['error'])}", name=fam.key)
            continue
        fig = fam.builder(fam.key, d, output_backend=output_backend, log_x=log_x)
        out[fam.key] = fig.figure
        if isinstance(fig, MotionFigure) and fig.n_frames:
            slider = Slider(start=0, end=max(fig.n_frames - 1, 1), value=0, step=1, title="frame",
                            sizing_mode="stretch_width")
            slider.js_on_change("value", fig.js_frame_callback())
            out[fam.key] = column(fig.figure, slider, sizing_mode="stretch_width", name=fam.key)
    return out
