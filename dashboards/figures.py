"""Bokeh figure builders for the figure families: plain Bokeh, usable without a server.

Each builder takes the data dict of its family (:mod:`dashboards.data`) and exposes ``.figure``
and ``.update(data)``, which pushes only the columns that changed into its ColumnDataSources, so
zoom and pan survive an update (the dashboard) and the same figure exports standalone (the report).
The families themselves (which data goes with which builder, tab and report section) are declared
in :mod:`dashboards.families`.
"""
from __future__ import annotations

import json

import numpy as np

from rollover import ALWAYS_ROLLS, CRITICAL, OUTSIDE_MODEL, STATUS_REASONS
from rollover.domain import NOT_FINITE, PIVOT_LIFTS_OFF, PIVOT_SLIPS
from rollover.notes import STATUS_BANDS_LEGEND, status_band_label

from .data import CURRENT_COLOR

__all__ = ["CurveFigure", "V2Figure", "BAND_STYLE", "band_style", "band_statuses",
           "ROLLOVER_FILL"]

ROLLOVER_FILL = "#d62728"
#: Shading of the Δt stretches where a curve has no critical force, by status of
#: :mod:`rollover.domain`: (fill colour, alpha). A new status is one line here; a status missing here
#: is shaded with :data:`DEFAULT_BAND_STYLE`. The legend labels come from :mod:`rollover.notes`.
BAND_STYLE = {
    ALWAYS_ROLLS: ("#e6550d", 0.18),
    OUTSIDE_MODEL: ("#7f7f7f", 0.22),
    PIVOT_LIFTS_OFF: ("#9e9ac8", 0.22),
    PIVOT_SLIPS: ("#fdd0a2", 0.30),
    NOT_FINITE: ("#000000", 0.12),
}
DEFAULT_BAND_STYLE = ("#8c564b", 0.18)


def band_statuses():
    """Every status of :data:`rollover.domain.STATUS_REASONS` that is shaded (all but a critical force)."""
    return tuple(st for st in STATUS_REASONS if st != CRITICAL)


def band_style(status):
    """``dict(color, alpha, label)`` of a status band."""
    color, alpha = BAND_STYLE.get(status, DEFAULT_BAND_STYLE)
    return dict(color=color, alpha=alpha, label=status_band_label(status))


def _bokeh():
    from bokeh import models, plotting
    return models, plotting


def _new_figure(title, x_label, y_label, *, log_x, log_y, output_backend, height=380, name=None):
    models, plotting = _bokeh()
    fig = plotting.figure(
        title=title, x_axis_label=x_label, y_axis_label=y_label,
        x_axis_type="log" if log_x else "linear", y_axis_type="log" if log_y else "linear",
        height=height, min_width=300, sizing_mode="stretch_width", output_backend=output_backend,
        tools="pan,wheel_zoom,box_zoom,reset,save", active_scroll=None, name=name,
    )
    fig.title.text_font_size = "12px"
    fig.toolbar.logo = None
    # Plain tick labels (0.001, 0.01, ...) instead of superscripted powers of ten: BokehJS lays
    # those out as rich text on every repaint, which costs several ms per figure.
    if log_x:
        fig.xaxis.formatter = models.LogTickFormatter(min_exponent=5)
    if log_y:
        fig.yaxis.formatter = models.LogTickFormatter(min_exponent=5)
    return fig


_LINK_JS = """
for (const m of cb_obj.document.all_models) {
  if (m.tags != null && m.tags.includes(TAG)) { m.visible = cb_obj.visible; }
}
"""
_link_counter = [0]


def _legend_item(fig, label, method, fields, real, **style):
    """A LegendItem drawn from a proxy renderer with an empty, never-changing source.

    BokehJS re-renders a legend's HTML whenever anything its items reference changes, transitively;
    a legend pointing at the live renderers rebuilds itself (and forces a style recalculation) on
    every data update. The proxy keeps the legend static; clicking it toggles the real renderer(s),
    found by tag, so the link references no live model (it also works in static HTML exports).
    Used for the in-figure legends of standalone figures (the report); the dashboard's curve figures
    use :func:`_legend_checkboxes` (one model instead of ~12 per entry).
    """
    models, _ = _bokeh()
    # one NaN row: nothing is drawn in the plot, but the legend has a row to draw its glyph from
    src = models.ColumnDataSource({f: [float("nan")] for f in fields})
    proxy = getattr(fig, method)(*fields, source=src, **style)
    _link_counter[0] += 1
    tag = f"rv-legend-{_link_counter[0]}"
    for r in (real if isinstance(real, (list, tuple)) else [real]):
        r.tags = list(r.tags) + [tag]
    proxy.js_on_change("visible", models.CustomJS(code=_LINK_JS.replace("TAG", repr(tag))))
    return models.LegendItem(label=_value(label), renderers=[proxy])


#: CSS border style of a Bokeh line dash in a legend swatch (CSS has no dot-dash).
_CSS_DASH = {"solid": "solid", "dashed": "dashed", "dotted": "dotted", "dotdash": "dashed", "dashdot": "dashed"}

_TOGGLE_JS = """
const on = cb_obj.active;
for (const m of cb_obj.document.all_models) {
  if (m.tags == null || m.tags.length == 0) { continue; }
  for (let i = 0; i < TAGS.length; i++) {
    if (m.tags.includes(TAGS[i])) { m.visible = on.includes(i); }
  }
}
"""


def _swatch_css(kind, style):
    """CSS of a legend swatch: a line (colour, width, dash) or a filled box (colour, alpha)."""
    colors = style.get("colors")
    if colors:  # an entry shared by several curves: a stripe of each one's colour
        stops = ", ".join(f"{c} {100 * i / len(colors):.0f}% {100 * (i + 1) / len(colors):.0f}%"
                          for i, c in enumerate(colors))
        height, opacity = ("3px", 1.0) if kind == "line" else ("10px", 0.5)
        return f"height:{height};background:linear-gradient(90deg, {stops});opacity:{opacity:g};"
    if kind == "line":
        dash = _CSS_DASH.get(style.get("line_dash", "solid"), "solid")
        return f"height:0;border-top:{style.get('line_width', 1.5):g}px {dash} {style['line_color']};"
    return f"height:10px;background:{style['fill_color']};opacity:{style.get('fill_alpha', 1.0):g};"


def _legend_checkboxes(entries, name=None):
    """A legend as one Bokeh ``CheckboxGroup`` (one model, plus one CustomJS): a swatch and a label per
    entry, unticking an entry hides its renderer(s).

    ``entries``: ``[(label, kind, style, renderers)]``, ``kind`` "line" or "fill". It replaces a legend
    figure of proxy renderers (~150 Bokeh models for 12 entries, and a second canvas to lay out and
    paint on the first load). Like the proxies it references no live model: the
    toggle finds the renderers by tag, so no data update touches it (BokehJS re-renders a widget only
    when its own properties change: a changed label, see :meth:`CurveFigure.update`).
    """
    models, _ = _bokeh()
    tags, css = [], [":host{font-size:11px;}",
                     ".bk-input-group>label{display:flex;align-items:center;margin:1px 0;white-space:normal;line-height:1.2;}",
                     ".bk-input-group>label>span::before{content:'';display:inline-block;flex:none;width:22px;"
                     "margin:0 6px 0 4px;vertical-align:middle;}",
                     ".bk-input-group>label>span{display:flex;align-items:center;top:0;}",
                     "input:not(:checked)+span{color:#999;}",
                     ".bk-input-group>label:has(span:empty){display:none;}"]  # an entry with no label: unused
    for i, (_, kind, style, real) in enumerate(entries):
        _link_counter[0] += 1
        tag = f"rv-legend-{_link_counter[0]}"
        tags.append(tag)
        for r in (real if isinstance(real, (list, tuple)) else [real]):
            r.tags = list(r.tags) + [tag]
        css.append(f".bk-input-group>label:nth-child({i + 1})>span::before{{{_swatch_css(kind, style)}}}")
    widget = models.CheckboxGroup(labels=[e[0] for e in entries], active=list(range(len(entries))), width=300,
                                  height=None, stylesheets=["\n".join(css)], css_classes=["rv-legend"], name=name,
                                  margin=(10, 5, 5, 5))
    widget.js_on_change("active", models.CustomJS(code=_TOGGLE_JS.replace("TAGS", json.dumps(tags))))
    return widget


def _add_glyph(fig, source, glyph_class, *, view_filter, name=None, **props):
    """A renderer with only its glyph: BokehJS derives the nonselection/muted glyphs ("auto"), where
    ``figure.line`` etc. would add two more glyph models per renderer (no selection or mute tools here).
    Its view filters with ``view_filter``, the figure's one shared :class:`AllIndices` (:func:`_shared_models`)."""
    models, _ = _bokeh()
    kw = {} if name is None else dict(name=name)
    return fig.add_glyph(source, getattr(models, glyph_class)(**props), view=models.CDSView(filter=view_filter), **kw)


def _shared_models():
    """The stateless models the sources and views of one figure can share: ``policy`` (UnionRenderers,
    a selection policy without state) and ``filter`` (AllIndices, a pure function of its source).
    By default each source and each view brings its own (two models per curve);
    the per-source Selection and the per-renderer CDSView hold state and stay one each."""
    models, _ = _bokeh()
    return dict(policy=models.UnionRenderers(), filter=models.AllIndices())


class CurveFigure:
    """A k–Δt family figure whose data updates in place (one ColumnDataSource per curve).

    ``sources`` maps each curve key to its source (Bokeh ``name`` ``"<figure key>:<curve key>"``,
    columns ``dt``, ``k``; the highlighted curve's source also has ``top`` and draws the "rollover"
    shading above it, ``sources["rollover"]``), except for the curves that share a legend entry and one line
    dash and width (the paper's V_y0 family): those are one ``MultiLine`` renderer whose source is
    ``sources[<entry key>]`` (name ``"<figure key>:<entry key>"``, columns ``xs``, ``ys``, ``name``,
    ``line_color``, a row per curve; :meth:`curve_k` reads any curve's values);
    ``bands`` holds the no-force bands of every status
    (``x0``, ``x1``, ``status``, ``fill_color``, ``fill_alpha``; name ``"<key>:bands"``) and ``line_<line key>``
    the reference lines (names ``"<key>:line_<line key>"``).
    :meth:`update` sends only the columns that changed, so zoom and pan survive an update.
    """

    def __init__(self, key, data, *, log_x=True, log_y=True, output_backend="canvas", height=380, short_title=False,
                 separate_legend=False):
        models, _ = _bokeh()
        self.key = key
        self._title_key = "short_title" if short_title else "title"
        self.log_y = log_y
        self.fig = fig = _new_figure(data["title"], data["x_label"], data["y_label"], log_x=log_x, log_y=log_y,
                                     output_backend=output_backend, height=height, name=key)
        self.sources, self._items, curve_renderers = {}, {}, []
        # entries of the legend, by key: [label, kind ("line" or "fill"), style, real renderer, method, fields]
        entries = {}
        shared = _shared_models()

        def source(data, name):
            return models.ColumnDataSource(data, name=name, selection_policy=shared["policy"])

        def glyph(src, glyph_class, **props):
            return _add_glyph(fig, src, glyph_class, view_filter=shared["filter"], **props)

        dt = data["dt"]
        # no-force bands (behind everything): one renderer for every status, each band with its status's
        # colour and alpha (one source, view and glyph instead of one per status: 20 Bokeh models fewer)
        src = source(dict(x0=[], x1=[], status=[], fill_color=[], fill_alpha=[]), f"{key}:bands")
        bands = glyph(src, "VStrip", x0="x0", x1="x1", fill_color="fill_color", fill_alpha="fill_alpha", line_alpha=0)
        self.sources["bands"] = src
        for st in band_statuses():
            style = band_style(st)
            look = dict(fill_color=style["color"], fill_alpha=style["alpha"], line_alpha=0)
            entries[f"band_{st}"] = [style["label"], "fill", look, bands, "vstrip", ("x0", "x1")]
        # rollover region above the highlighted curve: drawn from the highlighted curve's own source
        # (one data change per update instead of two)
        top = 1e6 if log_y else 1e3
        hl = next(c for c in data["curves"] if c["key"] == data["highlight"])
        self._highlight = data["highlight"]
        hl_src = source(dict(dt=dt, k=hl["k"], top=_top(hl["k"], top)), f"{key}:{data['highlight']}")
        look = dict(fill_color=ROLLOVER_FILL, fill_alpha=0.10)
        r = glyph(hl_src, "VArea", x="dt", y1="k", y2="top", **look)
        self.sources["rollover"] = hl_src
        entries["rollover"] = ["rollover (above the current curve)", "fill", look, r, "varea", ("x", "y1", "y2")]
        for line in data["lines"]:
            src = source(dict(dt=[dt[0], dt[-1]], k=[line["y"], line["y"]]), f"{key}:line_{line['key']}")
            look = dict(line_color=line["color"], line_dash=line["dash"], line_width=1.5)
            r = glyph(src, "Line", x="dt", y="k", name=line.get("name", line["label"]), **look)
            self.sources[f"line_{line['key']}"] = src
            entries[f"line_{line['key']}"] = [line["label"], "line", look, r, "line", ("x", "y")]
            curve_renderers.append(r)
        self._curve_renderers = {}
        # curves that share a legend entry (not the highlighted one): one MultiLine renderer, where a
        # renderer each made five Bokeh models per curve (15 fewer for the paper's four V_y0 curves)
        self._grouped = _shared_entry_groups(data["curves"], self._highlight)  # curve key -> (entry key, row)
        multi_lines = {}  # entry key -> its MultiLine renderer
        for c in data["curves"]:
            look = dict(line_color=c["color"], line_width=c["width"], line_dash=c["dash"])
            entries[c["key"]] = [c["label"], "line", look, None, "line", ("x", "y")]
            group = self._grouped.get(c["key"])
            if group is not None:
                entry_key, row = group
                if row == 0:
                    rows = [g for g in data["curves"] if self._grouped.get(g["key"], (None,))[0] == entry_key]
                    src = source(_multi_line_data(dt, rows), f"{key}:{entry_key}")
                    r = glyph(src, "MultiLine", xs="xs", ys="ys", line_color="line_color", line_width=c["width"],
                              line_dash=c["dash"], name=c["legend"][1])
                    self.sources[entry_key], multi_lines[entry_key] = src, r
                    curve_renderers.append(r)
                r = multi_lines[entry_key]
            else:
                src = hl_src if c["key"] == self._highlight else source(dict(dt=dt, k=c["k"]), f"{key}:{c['key']}")
                r = glyph(src, "Line", x="dt", y="k", name=c.get("name", c["label"]), **look)
                self.sources[c["key"]] = src
                curve_renderers.append(r)
            self._curve_renderers[c["key"]] = r
            entries[c["key"]][3] = r
        order = [c["key"] for c in data["curves"]] + [f"line_{ln['key']}" for ln in data["lines"]] + \
            ["rollover"] + [f"band_{st}" for st in band_statuses()]
        fig.x_range.renderers = curve_renderers
        fig.y_range.renderers = curve_renderers
        # legend entries: curves and lines that declare a shared entry, and all the bands, share one
        # (a legend of ~6 entries a reader can take in, not 12)
        shared_entry = {c["key"]: c.get("legend") for c in data["curves"]}
        shared_entry.update({f"line_{ln['key']}": ln.get("legend") for ln in data["lines"]})
        shared_entry.update({f"band_{st}": ("bands", STATUS_BANDS_LEGEND) for st in band_statuses()})
        self._legend_key, legend_entries = {}, {}
        # an entry declared with a label of its own keeps it, also where its key is one of its curves' keys
        # (a H_p's entry "hp_0.6" holds the curves "hp_0.6" and "hp_0.6_z")
        self._declared = {k for k, entry in shared_entry.items() if entry}
        for k in order:
            entry_key, entry_label = shared_entry.get(k) or (k, None)
            self._legend_key[k] = entry_key
            label, kind, look, r, method, fields = entries[k]
            if entry_key not in legend_entries:
                legend_entries[entry_key] = [entry_label or label, kind, dict(look), [r], method, fields]
            else:
                e = legend_entries[entry_key]
                if r not in e[3]:
                    e[3].append(r)
                e[2].setdefault("colors", [e[2].get("line_color", e[2].get("fill_color"))])
                e[2]["colors"].append(look.get("line_color", look.get("fill_color")))
        legend_order = list(legend_entries)
        if separate_legend:
            # the dashboard: the legend is a CheckboxGroup beside the plot (``legend``), no proxies
            self._legend_order = legend_order
            self.legend = _legend_checkboxes([legend_entries[k][:4] for k in legend_order], name=f"{key}:legend")
        else:
            # standalone (the report): an in-figure Legend of proxies (see _legend_item)
            self._legend_order = None
            self.legend = None
            legend_order = [k for k in legend_order if legend_entries[k][0]]  # (an unused slot has no label)
            for k in legend_order:
                label, _, look, r, method, fields = legend_entries[k]
                look = {a: v for a, v in look.items() if a != "colors"}
                self._items[k] = _legend_item(fig, label, method, fields, r, **look)
            fig.add_layout(models.Legend(items=[self._items[k] for k in legend_order], click_policy="hide",
                                         label_text_font_size="11px", spacing=0, glyph_height=14, glyph_width=22),
                           "right")
        lines = [r for r in dict.fromkeys(self._curve_renderers.values()) if r not in multi_lines.values()]
        fig.add_tools(models.HoverTool(renderers=lines,
                                       tooltips=[("curve", "$name"), ("Δt [s]", "@dt{0.0000}"), ("k [-]", "@k{0.000}")]))
        if multi_lines:  # (a MultiLine's curve is its row's name; the values are the nearest point's)
            fig.add_tools(models.HoverTool(renderers=list(multi_lines.values()), tooltips=[
                ("curve", "@name"), ("Δt [s]", "$snap_x{0.0000}"), ("k [-]", "$snap_y{0.000}")]))
        self.update(data, force=True)

    def curve_k(self, key):
        """The values k [-] the figure draws for curve ``key`` (from its own source or its MultiLine row)."""
        group = self._grouped.get(key)
        if group is None:
            return np.asarray(self.sources[key].data["k"], dtype=float)
        entry_key, row = group
        return np.asarray(self.sources[entry_key].data["ys"][row], dtype=float)

    def _set_label(self, key, label):
        """Set a legend entry's label if it changed (the widget's labels or the Legend item's); an entry
        shared by several curves or lines keeps its own label."""
        if self._legend_key.get(key, key) != key or key in self._declared:
            return
        if self._legend_order is not None:
            labels = self.legend.labels
            i = self._legend_order.index(key)
            if labels[i] != label:
                self.legend.labels = labels[:i] + [label] + labels[i + 1:]
        elif key in self._items:  # (a standalone figure has no item for an unlabelled, unused curve)
            item = self._items[key]
            if _label(item) != label:
                item.label = _value(label)

    @property
    def figure(self):
        return self.fig

    def set_log_x(self, log_x):
        """Switch the Δt axis between log and linear in place (scale, ticker, formatter, grid): the
        same figure model stays in the page, with its sources and tools."""
        models, _ = _bokeh()
        fig = self.fig
        if isinstance(fig.x_scale, models.LogScale) == bool(log_x):
            return
        ticker = models.LogTicker() if log_x else models.BasicTicker()
        fig.x_scale = models.LogScale() if log_x else models.LinearScale()
        for axis in fig.xaxis:
            axis.ticker = ticker
            axis.formatter = models.LogTickFormatter(min_exponent=5) if log_x else models.BasicTickFormatter()
        for grid in fig.xgrid:
            grid.ticker = ticker

    @staticmethod
    def _set(src, **cols):
        """Assign only the columns that changed (a full replace when the length changes)."""
        data = src.data
        if any(k not in data or len(data[k]) != len(v) for k, v in cols.items()):
            src.data = {**dict(data), **cols}
            return True
        changed = {k: v for k, v in cols.items() if not _same(data[k], v)}
        if changed:
            src.data.update(changed)
        return bool(changed)

    def update(self, data, force=False):
        """Push new data (a dict from the matching ``*_data`` function) into the figure's sources."""
        if data.get("error"):
            return
        fig, dt = self.fig, data["dt"]
        title = data.get(self._title_key, data["title"])
        if fig.title.text != title:
            fig.title.text = title
        dt_changed = force or not _same(self.sources[self._highlight].data["dt"], dt)
        top = 1e6 if self.log_y else 1e3
        rows = {}  # entry key -> its curves, in row order
        for c in data["curves"]:
            if c["key"] in self._grouped:
                rows.setdefault(self._grouped[c["key"]][0], []).append(c)
        for entry_key, curves in rows.items():
            src, new = self.sources[entry_key], _multi_line_data(dt, curves)
            if dt_changed:
                src.data = new
            else:
                self._set(src, ys=new["ys"], name=new["name"])
        for c in data["curves"]:
            if c["key"] in self._grouped:
                continue
            src = self.sources[c["key"]]
            cols = dict(k=c["k"])
            if c["key"] == self._highlight:
                cols["top"] = _top(c["k"], top)
            if dt_changed:
                src.data = dict(dt=dt, **cols)
            else:
                self._set(src, **cols)
            r = self._curve_renderers[c["key"]]
            self._set_label(c["key"], c["label"])
            if r.name != c.get("name", c["label"]):
                r.name = c.get("name", c["label"])
        for line in data["lines"]:
            self._set(self.sources[f"line_{line['key']}"], dt=np.array([dt[0], dt[-1]]),
                      k=np.array([line["y"], line["y"]], dtype=float))
            self._set_label(f"line_{line['key']}", line["label"])
        styles = {st: band_style(st) for st in band_statuses()}
        bands = [b for st in styles for b in data["bands"] if b["status"] == st]  # drawn in status order
        self._set(self.sources["bands"], x0=np.array([b["x0"] for b in bands], dtype=float),
                  x1=np.array([b["x1"] for b in bands], dtype=float),
                  status=np.array([b["status"] for b in bands], dtype=np.int64),
                  fill_color=np.array([styles[b["status"]]["color"] for b in bands], dtype=str),
                  fill_alpha=np.array([styles[b["status"]]["alpha"] for b in bands], dtype=float))
        # (the legend keeps its band entry: toggling an item re-renders the whole legend)


def _shared_entry_groups(curves, highlight):
    """Curve key -> (legend entry key, row) for the curves drawn as rows of one MultiLine: two or more that
    share a legend entry and one line dash and width, other than the highlighted curve (which carries the
    rollover shading). (BokehJS draws a dash given per row as a solid line: a k_Gy solid and k_Gz dashed
    pair keeps a renderer each.)"""
    by_entry = {}
    for c in curves:
        if c["key"] != highlight and c.get("legend"):
            by_entry.setdefault(c["legend"][0], []).append(c)
    return {c["key"]: (entry, row) for entry, group in by_entry.items()
            if len(group) > 1 and len({(c["dash"], c["width"]) for c in group}) == 1
            for row, c in enumerate(group)}


def _multi_line_data(dt, curves):
    """A MultiLine source's columns: a row per curve (its Δt [s] and k [-], name and colour)."""
    return dict(xs=[dt] * len(curves), ys=[np.asarray(c["k"], dtype=float) for c in curves],
                name=[c.get("name", c["label"]) for c in curves], line_color=[c["color"] for c in curves])


def _top(k, top):
    """Upper edge of the "rollover" shading: ``top`` where the curve exists, NaN where it does not
    (both edges NaN, so BokehJS breaks the area there instead of bridging the gap)."""
    return np.where(np.isfinite(k), top, np.nan)


def _value(text):
    from bokeh.core.properties import value
    return value(text)


def _label(item):
    lab = item.label
    return lab.get("value") if isinstance(lab, dict) else getattr(lab, "value", lab)


def _same(a, b):
    a = np.asarray(a)
    b = np.asarray(b)
    if a.shape != b.shape:
        return False
    if a.dtype.kind in "fc" and b.dtype.kind in "fc":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


class V2Figure:
    """V2 against the body height H, with CVS, the paper's printed V2 and the current V_y0 as lines."""

    def __init__(self, data, *, output_backend="canvas", height=360):
        models, _ = _bokeh()
        self.fig = fig = _new_figure(data["title"], data["x_label"], data["y_label"], log_x=False, log_y=False,
                                     output_backend=output_backend, height=height, name="v2_vs_h")
        self.sources, self._items = {}, {}
        src = models.ColumnDataSource(dict(x0=[], x1=[]), name="v2_vs_h:bands")
        look = dict(fill_color=band_style(OUTSIDE_MODEL)["color"], fill_alpha=band_style(OUTSIDE_MODEL)["alpha"],
                    line_alpha=0)
        rb = fig.vstrip(x0="x0", x1="x1", source=src, **look)
        self.sources["bands"] = src
        self._items["bands"] = _legend_item(fig, "no 180° rollover possible", "vstrip", ("x0", "x1"), rb, **look)
        src = models.ColumnDataSource(dict(h=[], v2=[]), name="v2_vs_h:curve")
        look = dict(line_color=CURRENT_COLOR, line_width=2.5)
        rc = fig.line("h", "v2", source=src, name="V2(H)", **look)
        self.sources["curve"] = src
        self._items["curve"] = _legend_item(fig, "V2 (ours, eqs 32–46 corrected)", "line", ("x", "y"), rc, **look)
        renderers = [rc]
        for key in ("cvs", "paper", "vy0"):
            line = next(ln for ln in data["lines"] if ln["key"] == key)
            s = models.ColumnDataSource(dict(h=[], v2=[]), name=f"v2_vs_h:line_{key}")
            look = dict(line_color=line["color"], line_dash=line["dash"], line_width=1.5)
            r = fig.line("h", "v2", source=s, **look)
            self.sources[f"line_{key}"] = s
            self._items[f"line_{key}"] = _legend_item(fig, line["label"], "line", ("x", "y"), r, **look)
            renderers.append(r)
        src = models.ColumnDataSource(dict(h=[], v2=[]), name="v2_vs_h:current")
        look = dict(size=10, color=ROLLOVER_FILL)
        rp = fig.scatter("h", "v2", source=src, name="current H", **look)
        self.sources["current"] = src
        self._items["current"] = _legend_item(fig, "current H", "scatter", ("x", "y"), rp, **look)
        renderers.append(rp)
        fig.x_range.renderers = renderers
        fig.y_range.renderers = renderers
        fig.add_layout(models.Legend(items=[self._items[k] for k in ("curve", "current", "line_cvs", "line_paper",
                                                                     "line_vy0", "bands")],
                                     click_policy="hide", label_text_font_size="11px"), "right")
        fig.add_tools(models.HoverTool(renderers=[rc, rp], tooltips=[("H [m]", "@h{0.000}"), ("V2 [km/h]", "@v2{0.00}")]))
        self.update(data)

    @property
    def figure(self):
        return self.fig

    def update(self, data):
        if data.get("error"):
            return
        if self.fig.title.text != data["title"]:
            self.fig.title.text = data["title"]
        h = np.asarray(data["h"], dtype=float)
        CurveFigure._set(self.sources["curve"], h=h, v2=np.asarray(data["v2_kmh"], dtype=float))
        ends = np.array([h[0], h[-1]]) if h.size else np.array([data["current_h"] - 0.5, data["current_h"] + 0.5])
        for line in data["lines"]:
            CurveFigure._set(self.sources[f"line_{line['key']}"], h=ends, v2=np.array([line["y"]] * 2, dtype=float))
            item = self._items[f"line_{line['key']}"]
            if _label(item) != line["label"]:
                item.label = _value(line["label"])
        cur = data["current_v2_kmh"]
        CurveFigure._set(self.sources["current"], h=np.array([data["current_h"]] if np.isfinite(cur) else []),
                         v2=np.array([cur] if np.isfinite(cur) else []))
        CurveFigure._set(self.sources["bands"], x0=np.array([b["x0"] for b in data["bands"]], dtype=float),
                         x1=np.array([b["x1"] for b in data["bands"]], dtype=float))
        if self._items["bands"].visible != bool(data["bands"]):
            self._items["bands"].visible = bool(data["bands"])
