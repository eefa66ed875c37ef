"""The Uncertainty tab's figures as plain Bokeh, updated in place (the tab, the report).

Each class takes the matching part of :func:`dashboards.uncertainty_view.plot_data` and exposes
``.figure`` and ``.update(d)``, which assigns new columns to its ColumnDataSources (named
``"uncertainty:<key>"``) and new texts to its titles and legend entries, so an update sends data,
not a new figure, and zoom and pan survive it (as :mod:`dashboards.figures` does for the curve tabs).
The geometry (histogram bins, bar rows, tick labels) comes from the pure ``*_columns`` functions, which
the HoloViews charts of the teaching notes (:mod:`dashboards.uncertainty_charts`) share.

What each mark means is said in the legend below the plot, not in text drawn over the bars (labels
at the same height overprinted each other), and the numbers go in a subtitle line, so the title of
a half-width figure is not cut off. :data:`FIGURE_PARTS` names each figure of the tab and the report
by key (:func:`build_figure`, :func:`static_models`). No physics here; speeds are in km/h already.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["SpeedHistogram", "SensitivityChart", "ElasticityChart", "BandPlot", "histogram_columns",
           "sensitivity_columns", "elasticity_columns", "speed_title", "sensitivity_title", "band_title",
           "COLORS", "SYMBOLS", "TITLES", "FIGURE_PARTS", "FIGURES", "BAND_FIGURES", "V2_FIGURES", "TabFigure",
           "build_figure", "static_models"]

#: Colours: samples, our point value, the paper's printed value, S1, ST, the k_G band.
COLORS = dict(hist="#7aa6d6", ours="#1f5fa8", paper="#c0392b", S1="#1f77b4", ST="#ff7f0e", band="#9ecae1")
#: Labels of the uncertain parameters (the paper's symbols).
SYMBOLS = dict(mass="m", track="T", cg_height="H_g", roll_inertia="I_xx", k1="k₁", body_height="H",
               trip_height="h_t")
TITLES = {"CVS": "CVS (§3.1, 90° roll)", "V2": "V2 (§3.2, 180° roll)"}
ELASTICITY_TITLE = "Elasticities ∂ln y/∂ln x at the point value (1 % in x → ε % in y)"


# ---- geometry (pure functions of plot_data's parts) -----------------------------------------------
def histogram_columns(d):
    """Bins of a speed distribution: ``left``, ``right`` [km/h], ``top`` (counts) and the marks.

    Returns ``dict(left, right, top, ours, paper, paper_on_axis)``: the point value (NaN if none)
    and the paper's value; a paper value more than one axis span outside the samples (Table 2's slips,
    see the paper check) is not put on the axis, which would flatten the histogram.
    """
    x = np.asarray(d["samples_kmh"], dtype=float)
    if x.size:
        lo, hi = float(x.min()), float(x.max())
        pad = max(hi - lo, 1e-6 * max(abs(hi), 1.0)) * 0.1
        edges = np.linspace(lo - pad, hi + pad, int(np.clip(np.sqrt(x.size), 6, 40)) + 1)
    else:
        edges = np.linspace(0.0, 1.0, 7)
    counts, edges = np.histogram(x, bins=edges)
    paper = d["paper_kmh"]
    span = edges[-1] - edges[0]
    on_axis = paper is not None and edges[0] - span <= paper <= edges[-1] + span
    return dict(left=edges[:-1], right=edges[1:], top=counts.astype(float), ours=d["nominal_kmh"], paper=paper,
                paper_on_axis=bool(on_axis))


def speed_title(d):
    """(title, subtitle) of a speed histogram: the quantity, then its quantiles and sample counts."""
    name = d["name"] or "speed"
    q = (f"5 % {d['p05']:.2f} · median {d['median']:.2f} · 95 % {d['p95']:.2f} km/h; "
         f"{d['n'] - d['n_invalid']} of {d['n']} samples" if d["n"] else "not computed")
    return TITLES.get(name, name), q


def mark_labels(cols):
    """Legend texts of the two marks of a histogram: our point value, the paper's printed value."""
    ours = cols["ours"]
    paper = cols["paper"]
    ours_text = f"ours {ours:.2f} km/h" if math.isfinite(ours) else "ours: not computed"
    if paper is None:
        paper_text = "paper: no printed value"
    elif cols["paper_on_axis"]:
        paper_text = f"paper {paper:g} km/h"
    else:
        paper_text = f"paper prints {paper:g} km/h (off this axis: see Paper check)"
    return ours_text, paper_text


def sensitivity_columns(d):
    """Bars of S1 and ST (or the variance shares) per parameter, largest ST on top.

    Returns ``dict(bars=dict(left, right, bottom, top, color, index), errors=dict(x0, x1, y), ticks,
    labels, n)``: bar rectangles, ± 95 % half-width whiskers, and the row tick positions and symbols.
    """
    names = d["names"]
    n = len(names)
    order = np.argsort(d["ST"])[::-1] if n else np.array([], dtype=int)
    kinds = ("S1", "ST") if d["kind"] == "sobol" else ("S1",)
    h = 0.38 if len(kinds) == 2 else 0.6
    bars = {k: [] for k in ("left", "right", "bottom", "top", "color", "index")}
    errors = {k: [] for k in ("x0", "x1", "y")}
    for row, i in enumerate(order):
        y = n - 1 - row
        for j, key in enumerate(kinds):
            y0 = y - 0.4 + j * h + (0.1 if len(kinds) == 1 else 0.0)
            value = float(d[key][i])
            half = float(d[f"{key}_conf"][i])
            for k, v in zip(bars, (0.0, value, y0, y0 + h, COLORS[key],
                                   key if d["kind"] == "sobol" else "share")):
                bars[k].append(v)
            errors["x0"].append(value - half)
            errors["x1"].append(value + half)
            errors["y"].append(y0 + h / 2)
    ticks = [n - 1 - row for row in range(n)]
    labels = [SYMBOLS.get(names[i], names[i]) for i in order]
    bars = {k: np.asarray(v, dtype=object if k in ("color", "index") else float) for k, v in bars.items()}
    errors = {k: np.asarray(v, dtype=float) for k, v in errors.items()}
    return dict(bars=bars, errors=errors, ticks=ticks, labels=labels, n=n)


def sensitivity_title(d, output):
    what = "S1 (blue) and ST (orange)" if d["kind"] == "sobol" else "variance share"
    xlabel = "Sobol' index [-]" if d["kind"] == "sobol" else "variance share [-]"
    return f"What matters for {output}: {what}", xlabel


def elasticity_columns(elasticities):
    """Grouped bars of ε per input: ``{output: dict(x, top, input)}`` for CVS and V2, and the inputs.

    Input i sits at x = i; CVS at i − 0.2, V2 at i + 0.2 (bar width 0.38).
    """
    inputs = []
    for out in ("CVS", "V2"):
        for name in elasticities.get(out, {}):
            if SYMBOLS.get(name, name) not in inputs:
                inputs.append(SYMBOLS.get(name, name))
    pos = {s: i for i, s in enumerate(inputs)}
    cols = {}
    for out, shift in (("CVS", -0.2), ("V2", 0.2)):
        items = [(SYMBOLS.get(n, n), float(v)) for n, v in elasticities.get(out, {}).items()]
        cols[out] = dict(x=np.array([pos[s] + shift for s, _ in items], dtype=float),
                         top=np.array([v for _, v in items], dtype=float),
                         input=np.array([s for s, _ in items], dtype=object))
    return cols, inputs


def band_title(d, vy0_kmh, variant=""):
    q = d["quantity"]
    where = "§2.1 obstacle" if q == "k_G" else f"§2.2 two vehicles, variant '{variant}'"
    return f"{q}: 5–95 % band and median ({where})", f"at V_y0 = {vy0_kmh:.1f} km/h"


# ---- Bokeh -----------------------------------------------------------------------------------------
def _bokeh():
    from bokeh import models, plotting
    return models, plotting


def _figure(title, subtitle, x_label, y_label, *, height, width=None, log_x=False, name=None, **kw):
    """A figure with a bold title and a plain subtitle line above the plot (two lines, never cut)."""
    models, plotting = _bokeh()
    size = dict(sizing_mode="stretch_width", min_width=300) if width is None else dict(width=width)
    fig = plotting.figure(height=height, x_axis_label=x_label, y_axis_label=y_label, name=name,
                          x_axis_type="log" if log_x else "linear", tools="pan,wheel_zoom,box_zoom,reset,save",
                          active_scroll=None, **size, **kw)
    fig.toolbar.logo = None
    fig.add_layout(models.Title(text=subtitle or " ", text_font_size="11px", text_font_style="normal"), "above")
    fig.add_layout(models.Title(text=title, text_font_size="12px"), "above")
    if log_x:
        fig.xaxis.formatter = models.LogTickFormatter(min_exponent=5)
    return fig


def _titles(fig):
    """(title, subtitle) Title models of :func:`_figure` (Bokeh draws the last added 'above' outermost)."""
    above = [m for m in fig.above if type(m).__name__ == "Title"]
    return above[-1], above[0]


def _set_text(model, text):
    if model.text != text:
        model.text = text


def _set_data(src, cols):
    """Assign the columns (one ``data`` change; skipped when nothing changed)."""
    old = src.data
    if set(old) == set(cols) and all(len(old[k]) == len(v) and np.array_equal(np.asarray(old[k]), np.asarray(v))
                                     for k, v in cols.items()):
        return False
    src.data = cols
    return True


def _legend(fig, items):
    models, _ = _bokeh()
    legend = models.Legend(items=[models.LegendItem(label=label, renderers=[r]) for label, r in items],
                           orientation="horizontal", label_text_font_size="11px", spacing=12, margin=4,
                           click_policy="none", padding=2, border_line_alpha=0)
    fig.add_layout(legend, "below")
    return legend


class SpeedHistogram:
    """Histogram of a speed [km/h] (source ``uncertainty:<name>_hist``: ``left``, ``right``, ``top``) with
    our point value and the paper's printed value as vertical lines named in the legend."""

    HEIGHT = 330  # [px]

    def __init__(self, d, *, height=None, width=None):
        height = height or self.HEIGHT
        models, _ = _bokeh()
        name = d["name"] or "speed"
        self.key = f"{name.lower()}_hist"
        title, sub = speed_title(d)
        self.fig = fig = _figure(title, sub, f"{name} [km/h]", "samples", height=height, width=width,
                                 name=f"uncertainty:{self.key}")
        fig.y_range = models.DataRange1d(start=0)
        self.source = models.ColumnDataSource(dict(left=[], right=[], top=[]), name=f"uncertainty:{name}_hist")
        self.marks = {k: models.ColumnDataSource(dict(x=[], y0=[], y1=[]), name=f"uncertainty:{name}_{k}")
                      for k in ("ours", "paper")}
        bars = fig.add_glyph(self.source, models.Quad(left="left", right="right", bottom=0, top="top",
                                                      fill_color=COLORS["hist"], line_color="white", fill_alpha=0.85))
        ours = fig.add_glyph(self.marks["ours"], models.Segment(x0="x", x1="x", y0="y0", y1="y1",
                                                                 line_color=COLORS["ours"], line_width=2))
        paper = fig.add_glyph(self.marks["paper"], models.Segment(x0="x", x1="x", y0="y0", y1="y1",
                                                                   line_color=COLORS["paper"], line_width=2,
                                                                   line_dash="dashed"))
        fig.add_tools(models.HoverTool(renderers=[bars], tooltips=[(f"{name} [km/h]", "@left{0.00}–@right{0.00}"),
                                                                    ("samples", "@top")]))
        self.legend = _legend(fig, [("ours", ours), ("paper", paper)])
        self.update(d)

    @property
    def figure(self):
        return self.fig

    def update(self, d):
        cols = histogram_columns(d)
        _set_data(self.source, dict(left=cols["left"], right=cols["right"], top=cols["top"]))
        top = max(float(cols["top"].max()) if cols["top"].size else 0.0, 1.0) * 1.08
        ours = cols["ours"]
        _set_data(self.marks["ours"], dict(x=[ours], y0=[0.0], y1=[top]) if math.isfinite(ours)
                  else dict(x=[], y0=[], y1=[]))
        paper = cols["paper"]
        _set_data(self.marks["paper"], dict(x=[float(paper)], y0=[0.0], y1=[top]) if cols["paper_on_axis"]
                  else dict(x=[], y0=[], y1=[]))
        for item, text in zip(self.legend.items, mark_labels(cols)):
            if item.label != dict(value=text):
                item.label = dict(value=text)
        title, sub = speed_title(d)
        t, s = _titles(self.fig)
        _set_text(t, title)
        _set_text(s, sub)


class SensitivityChart:
    """Bars of S1 and ST (or the variance shares) per input, ± 95 % half-widths (source
    ``uncertainty:<output>_sens``)."""

    HEIGHT = 280  # [px]

    def __init__(self, d, output, *, height=None, width=None):
        height = height or self.HEIGHT
        models, _ = _bokeh()
        self.output = output
        self.key = f"{output.lower()}_sens"
        title, xlabel = sensitivity_title(d, output)
        self.fig = fig = _figure(title, "", xlabel, "input", height=height, width=width,
                                 name=f"uncertainty:{self.key}")
        fig.y_range = models.Range1d(-0.6, 0.6)
        fig.yaxis.ticker = models.FixedTicker(ticks=[])
        fig.ygrid.grid_line_color = None
        self.source = models.ColumnDataSource(dict(left=[], right=[], bottom=[], top=[], color=[], index=[]),
                                              name=f"uncertainty:{output}_sens")
        self.errors = models.ColumnDataSource(dict(x0=[], x1=[], y=[]), name=f"uncertainty:{output}_sens_conf")
        bars = fig.add_glyph(self.source, models.Quad(left="left", right="right", bottom="bottom", top="top",
                                                      fill_color="color", line_color=None))
        fig.add_glyph(self.errors, models.Segment(x0="x0", x1="x1", y0="y", y1="y", line_color="black",
                                                  line_width=1))
        fig.add_tools(models.HoverTool(renderers=[bars], tooltips=[("index", "@index"), ("value", "@right{0.000}")]))
        self.update(d)

    @property
    def figure(self):
        return self.fig

    def update(self, d, output=None):
        cols = sensitivity_columns(d)
        _set_data(self.source, cols["bars"])
        _set_data(self.errors, cols["errors"])
        fig = self.fig
        ticker = fig.yaxis[0].ticker
        if list(ticker.ticks) != cols["ticks"]:
            ticker.ticks = cols["ticks"]
        overrides = {t: s for t, s in zip(cols["ticks"], cols["labels"])}
        if dict(fig.yaxis[0].major_label_overrides) != overrides:
            fig.yaxis[0].major_label_overrides = overrides
        lo, hi = -0.6, max(cols["n"], 1) - 0.4
        if (fig.y_range.start, fig.y_range.end) != (lo, hi):
            fig.y_range.update(start=lo, end=hi)
        title, xlabel = sensitivity_title(d, self.output)
        t, s = _titles(fig)
        _set_text(t, title)
        _set_text(s, "bars ± 95 % bootstrap half-width" if d["kind"] == "sobol" else
                  "linearised from the elasticities (no Sobol' indices asked for)" if d["names"] else "")
        if fig.xaxis[0].axis_label != xlabel:
            fig.xaxis[0].axis_label = xlabel


class ElasticityChart:
    """Grouped bars of ∂ln y/∂ln x per input, CVS and V2 (sources ``uncertainty:elasticity_<output>``)."""

    HEIGHT = 280  # [px]

    def __init__(self, elasticities, *, height=None, width=None):
        height = height or self.HEIGHT
        models, _ = _bokeh()
        self.key = "elasticities"
        self.fig = fig = _figure(ELASTICITY_TITLE, "", "input", "elasticity [-]", height=height, width=width,
                                 name="uncertainty:elasticities")
        fig.xaxis.ticker = models.FixedTicker(ticks=[])
        fig.xgrid.grid_line_color = None
        self.sources = {out: models.ColumnDataSource(dict(x=[], top=[], input=[]),
                                                     name=f"uncertainty:elasticity_{out}") for out in ("CVS", "V2")}
        renderers = {out: fig.add_glyph(src, models.VBar(x="x", top="top", bottom=0, width=0.38, line_color=None,
                                                         fill_color=COLORS["S1" if out == "CVS" else "ST"]))
                     for out, src in self.sources.items()}
        fig.add_tools(models.HoverTool(renderers=list(renderers.values()),
                                       tooltips=[("input", "@input"), ("elasticity", "@top{0.000}")]))
        _legend(fig, [(out, r) for out, r in renderers.items()])
        self.update(elasticities)

    @property
    def figure(self):
        return self.fig

    def update(self, elasticities):
        cols, inputs = elasticity_columns(elasticities)
        for out, src in self.sources.items():
            _set_data(src, cols[out])
        axis = self.fig.xaxis[0]
        ticks = list(range(len(inputs)))
        if list(axis.ticker.ticks) != ticks:
            axis.ticker.ticks = ticks
        overrides = dict(zip(ticks, inputs))
        if dict(axis.major_label_overrides) != overrides:
            axis.major_label_overrides = overrides


class BandPlot:
    """5–95 % band and median of k_G (or k_Gy/k_Gz) against Δt [s], log Δt axis (sources
    ``uncertainty:<q>_band`` with ``dt``, ``p05``, ``p95`` and ``uncertainty:<q>_median`` with ``dt``, ``k``)."""

    HEIGHT = 330  # [px]

    def __init__(self, d, vy0_kmh, variant="", *, height=None, width=None):
        height = height or self.HEIGHT
        models, _ = _bokeh()
        q = d["quantity"]
        self.key = "obstacle_band" if q == "k_G" else "two_vehicle_band"
        title, sub = band_title(d, vy0_kmh, variant)
        self.fig = fig = _figure(title, sub, "Δt [s]", f"{q} [-]", height=height, width=width, log_x=True,
                                 name=f"uncertainty:{self.key}")
        self.band = models.ColumnDataSource(dict(dt=[], p05=[], p95=[]), name=f"uncertainty:{q}_band")
        self.median = models.ColumnDataSource(dict(dt=[], k=[]), name=f"uncertainty:{q}_median")
        band = fig.add_glyph(self.band, models.VArea(x="dt", y1="p05", y2="p95", fill_color=COLORS["band"],
                                                     fill_alpha=0.6))
        line = fig.add_glyph(self.median, models.Line(x="dt", y="k", line_color=COLORS["ours"], line_width=2))
        fig.add_tools(models.HoverTool(renderers=[line], tooltips=[("Δt [s]", "@dt{0.0000}"), (q, "@k{0.000}")]))
        _legend(fig, [("5–95 % of the samples", band), ("median", line)])
        self.update(d, vy0_kmh, variant)

    @property
    def figure(self):
        return self.fig

    def update(self, d, vy0_kmh, variant=""):
        dt = np.asarray(d["dt"], dtype=float)
        _set_data(self.band, dict(dt=dt, p05=np.asarray(d["p05"], dtype=float), p95=np.asarray(d["p95"], dtype=float)))
        _set_data(self.median, dict(dt=dt, k=np.asarray(d["median"], dtype=float)))
        title, sub = band_title(d, vy0_kmh, variant)
        t, s = _titles(self.fig)
        _set_text(t, title)
        _set_text(s, sub)


# ---- the tab's and the report's figures, by key ------------------------------------------------
#: Each figure of the tab and the report: its class and the parts of
#: :func:`~dashboards.uncertainty_data.plot_data` it shows, in order.
FIGURE_PARTS = {
    "cvs_hist": (SpeedHistogram, lambda d: (d["cvs"],)),
    "v2_hist": (SpeedHistogram, lambda d: (d["v2"],)),
    "cvs_sens": (SensitivityChart, lambda d: (d["cvs_sens"], "CVS")),
    "v2_sens": (SensitivityChart, lambda d: (d["v2_sens"], "V2")),
    "elasticities": (ElasticityChart, lambda d: (d["elasticities"],)),
    "obstacle_band": (BandPlot, lambda d: (d["obstacle_band"], d["vy0_kmh"])),
    "two_vehicle_band": (BandPlot, lambda d: (d["two_vehicle_band"], d["vy0_kmh"], d["variant"])),
}
FIGURES = tuple(FIGURE_PARTS)
#: The figures that depend on the impact (V_y0, Δt, §2.2); the others only on the vehicle and the spreads.
BAND_FIGURES = ("obstacle_band", "two_vehicle_band")
#: The figures that need the §3.2 V2 samples (computed after the CVS ones; until then they show the last V2).
V2_FIGURES = ("v2_hist", "v2_sens")


class TabFigure:
    """One figure of :data:`FIGURES` bound to its part of :func:`~dashboards.uncertainty_data.plot_data`:
    ``.figure`` (Bokeh) and ``.update(data)`` (the whole plot data; the figure's sources are assigned in place)."""

    def __init__(self, key, data, width=None):
        cls, self._parts = FIGURE_PARTS[key]
        self.key = key
        self.chart = cls(*self._parts(data), width=width)
        self.figure = self.chart.figure

    def update(self, data):
        self.chart.update(*self._parts(data))


def build_figure(key, data, width=None):
    """The :class:`TabFigure` ``key`` of ``data`` (stretching to its container, or ``width`` px wide)."""
    return TabFigure(key, data, width=width)


def static_models(d, width=600):
    """Standalone Bokeh models ``{key: figure}`` of :func:`~dashboards.uncertainty_data.plot_data` (the report's
    figures)."""
    out = {}
    for key in FIGURES:
        fig = build_figure(key, d, width=width).figure
        fig.name = f"uncertainty:{key}"
        out[key] = fig
    return out
