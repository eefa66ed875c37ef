"""Standalone, offline HTML report of a :class:`rollover.Scenario`.

:func:`report_html` returns one self-contained HTML document: the inputs (with units and where they
come from), the critical-speed table beside the paper's printed values, every figure family of the
dashboard as interactive Bokeh plots (zoom, pan, hover, click a legend entry to hide a curve), a
V_y0 selector that moves a highlighted curve on the V_y0-family plots in the browser (precomputed
curves, CustomJS; no Python, no server), the paper-check findings and a run record.

Offline by construction: the page is written here, not by ``bokeh.io.save``/``panel.save`` (which link
CDN stylesheets even with ``resources=INLINE``). BokehJS comes from
``bokeh.embed.bundle.bundle_for_objs_and_resources(..., INLINE)`` (only the components the plots
need), the CSS is our own and inline, and no font, image or script is loaded from anywhere.

The dashboard's "Download report" button and ``rollover report`` both call :func:`report_html`.
"""
from __future__ import annotations

import datetime as _dt
import html
import json
import math
import platform
from pathlib import Path

import numpy as np

import rollover
from rollover import presets
from rollover.scenario import from_kmh, to_kmh

__all__ = ["report_html", "write_report", "paper_findings", "run_record", "input_rows", "VY0_SELECTOR_KMH"]

#: V_y0 values [km/h] the report's selector offers (precomputed curves; 1 km/h steps).
VY0_SELECTOR_KMH = tuple(float(v) for v in range(0, 61))
#: Points per precomputed selector curve (the plotted curves use the scenario's own sampling).
SELECTOR_POINTS = 160

esc = html.escape

_COACH_INPUTS = ("mass", "track", "cg_height", "roll_inertia", "inertia_source", "k1", "impact_height",
                 "body_height", "trip_height", "g")


# ---- content -------------------------------------------------------------------------------------
def input_rows(scenario):
    """Rows (label, value text, note) of the inputs table: every parameter with its unit."""
    c = scenario.coach
    rows = []
    for name in _COACH_INPUTS:
        p = c.param[name]
        value = getattr(c, name)
        text = f"{value:g}" if isinstance(value, float) else str(value)
        note = c.assumptions.get(name, "")
        if name == "roll_inertia" and c.inertia_source == "k1":
            note = (f"not used: I_xx from k1 = {c.effective_roll_inertia:.6g} kg m² "
                    f"(mass cancels when I_xx comes from k1)")
        elif name == "roll_inertia":
            note = (note + "; " if note else "") + f"effective k1 = {c.effective_k1:.4f}"
        elif name == "k1" and c.inertia_source == "measured":
            note = "not used: the measured I_xx is used (inertia source 'measured')"
        rows.append((p.label, text, note))
    s = scenario
    rows += [
        ("V_y0 [km/h]", f"{float(to_kmh(s.lateral_speed)):g}", f"= {s.lateral_speed:.6g} m/s"),
        (s.param.friction.label, f"{s.friction:g}", "§2.2 ground friction k_f"),
        (s.param.variant.label, s.variant, _VARIANT_NOTES[s.variant]),
        ("Δt range [s]", f"{min(s.duration_min, s.duration_max):g} – {max(s.duration_min, s.duration_max):g}",
         f"{s.n_durations} log-spaced samples"),
    ]
    return rows


_VARIANT_NOTES = {
    "printed": "eq (24) as printed: dimensionally inconsistent (its lateral term lacks I_D²/I_E), so "
               "V_y0 and the friction barely matter",
    "energy-consistent": "the paper's energy balance with the missing factor I_D²/I_E restored",
    "rigid-pivot": "the coach pivots about A: kinetic energy ½ I_D ω1² only; V_y0 and friction drop out",
}


def paper_findings(scenario):
    """The paper check for ``scenario``: :func:`rollover.paper_check` as plain dicts.

    Each dict has ``key``, ``where``, ``title``, ``printed`` (what the paper prints or claims),
    ``ours`` (what its equations give at these parameters) and ``explanation`` (why).
    """
    out = []
    for f in rollover.paper_check(scenario):
        d = {k: getattr(f, k, "") for k in ("key", "where", "title", "printed", "ours", "explanation")}
        out.append({k: v if isinstance(v, str) else str(v) for k, v in d.items()})
    return out


def run_record(scenario, preset=None):
    """Package version, date, parameters and model variants: what reproduces this report."""
    import bokeh
    import param
    import scipy

    c = scenario.coach
    params = {name: getattr(c, name) for name in _COACH_INPUTS}
    params.update(lateral_speed_m_s=scenario.lateral_speed, vy0_km_h=float(to_kmh(scenario.lateral_speed)),
                  friction=scenario.friction, variant=scenario.variant, duration_min=scenario.duration_min,
                  duration_max=scenario.duration_max, n_durations=scenario.n_durations)
    import importlib.util

    has_180 = importlib.util.find_spec("rollover.rollover_180") is not None
    return {
        "package": "rollover", "version": rollover.__version__,
        "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "preset": preset or c.name, "source": c.source, "parameters": params,
        "assumptions": dict(c.assumptions),
        "model_variants": {"two_vehicle_energy_balance": scenario.variant,
                           "available_two_vehicle_variants": list(rollover.VARIANTS),
                           "inertia_source": c.inertia_source,
                           "obstacle_energy_balance": "eq (14) as printed (= corrected eq 12)",
                           "rollover_180": "rollover.rollover_180" if has_180 else "not available"},
        "software": {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
                     "param": param.__version__, "bokeh": bokeh.__version__},
    }


# ---- figures ---------------------------------------------------------------------------------------
class _Figure:
    def __init__(self, name, section, title, caption, model, selector=None):
        self.name, self.section, self.title, self.caption, self.model = name, section, title, caption, model
        #: (model key, component) when the V_y0 selector should drive a highlighted curve here.
        self.selector = selector


_SECTIONS = {"obstacle_vy0": "s21", "obstacle_hg": "s21", "two_vehicle_y": "s22", "two_vehicle_z": "s22",
             "two_vehicle_hp": "s22", "v2_vs_h": "s32", "motion": "s32"}
_SELECTORS = {"obstacle_vy0": ("obstacle", None), "two_vehicle_y": ("two_vehicle", "y"),
              "two_vehicle_z": ("two_vehicle", "z")}


def _figures(scenario):
    """Every figure family of the dashboard as standalone Bokeh models (:mod:`dashboards.figures`)."""
    from dashboards import figures as shared

    data = shared.figure_data(scenario)
    static = shared.static_figures(scenario, data=data)
    out = []
    for key in shared.FIGURE_KEYS:
        if key == "critical_speed_table":  # the report has its own table, with the slip reproduction
            continue
        d = data.get(key, {})
        notes = list(d.get("notes") or [])
        if d.get("error"):
            notes.insert(0, d["error"])
        elif d.get("reason") and d["reason"] not in notes:
            notes.insert(0, d["reason"])
        out.append(_Figure(key, _SECTIONS.get(key, "figures"), d.get("title", key), " ".join(notes), static[key],
                           selector=_SELECTORS.get(key) if not d.get("error") else None))
    return out


# ---- V_y0 selector (CustomJS over precomputed curves) ----------------------------------------------
def _selector(scenario, figures):
    """Add a highlighted 'selected V_y0' curve to the V_y0-family figures and a slider that moves it."""
    from bokeh.models import ColumnDataSource, CustomJS, Div, HoverTool, Slider

    targets = [f for f in figures if f.selector is not None]
    if not targets:
        return None, None
    lo, hi = sorted((scenario.duration_min, scenario.duration_max))
    dt = np.geomspace(lo, hi, SELECTOR_POINTS)
    speeds = np.array(VY0_SELECTOR_KMH)
    sources = []
    for f in targets:
        kind, comp = f.selector
        column = np.asarray(from_kmh(speeds), dtype=float)[:, None]  # one call for the whole family
        if kind == "obstacle":
            values = scenario.obstacle_curve(lateral_speed=column, durations=dt).value
        else:
            values = scenario.two_vehicle_curve(comp, lateral_speed=column, durations=dt).value
        values = np.broadcast_to(values, (len(speeds), len(dt)))
        data = {"dt": dt}
        data.update({f"v{i}": np.asarray(values[i], dtype=np.float32) for i in range(len(speeds))})
        table = ColumnDataSource(data, name=f"{f.name}_selector_table")
        start = int(np.argmin(np.abs(speeds - to_kmh(scenario.lateral_speed))))
        shown = ColumnDataSource(dict(dt=dt, k=data[f"v{start}"].astype(float),
                                      label=[f"selected V_y0 = {speeds[start]:g} km/h"] * len(dt)),
                                 name=f"{f.name}:selected")
        r = f.model.line("dt", "k", source=shown, color="#e377c2", line_width=3, line_dash="dotdash",
                         name="selected V_y0", legend_label="selected V_y0 (slider above the plots)")
        f.model.add_tools(HoverTool(renderers=[r], tooltips=[("curve", "@label"), ("Δt [s]", "@dt{0.0000}"),
                                                             ("k [-]", "@k{0.000}")]))
        sources.append((table, shown))
    rows = {r["key"]: r["speed_km_h"] for r in scenario.critical_speed_table()}
    start_v = float(speeds[int(np.argmin(np.abs(speeds - to_kmh(scenario.lateral_speed))))])
    slider = Slider(start=float(speeds[0]), end=float(speeds[-1]), step=float(speeds[1] - speeds[0]),
                    value=start_v, title="selected V_y0 [km/h]", width=420, name="vy0_slider")
    outcome = Div(text=_outcome_text(start_v, rows), name="vy0_outcome")
    slider.js_on_change("value", CustomJS(args=dict(pairs=[[t, s] for t, s in sources], outcome=outcome,
                                                    cvs=rows.get("CVS"), v2=rows.get("V2"),
                                                    v0=float(speeds[0]), step=float(speeds[1] - speeds[0])),
                                          code=_SELECTOR_JS))
    return slider, outcome


_SELECTOR_JS = """
const v = cb_obj.value;
const i = Math.round((v - v0) / step);
for (const [table, shown] of pairs) {
  const k = Array.from(table.data['v' + i]);
  shown.data = {dt: shown.data.dt, k: k, label: k.map(() => 'selected V_y0 = ' + v + ' km/h')};
}
const has_v2 = v2 !== null && v2 !== undefined && isFinite(v2);
const limits = 'CVS = ' + cvs.toFixed(2) + ' km/h' + (has_v2 ? ', V2 = ' + v2.toFixed(2) + ' km/h' : '');
let text;
if (v < cvs) { text = 'stays upright'; }
else if (!has_v2) { text = 'rolls at least 90°'; }
else if (v < v2) { text = 'ends on its side (90°)'; }
else { text = 'ends on its roof (180°)'; }
outcome.text = '<b>At V_y0 = ' + v + ' km/h</b> the coach ' + text + ' (' + limits + ').';
"""


def _outcome_text(v, rows):
    """The selector's outcome line (the same rule as its CustomJS: V_y0 against CVS and V2)."""
    cvs, v2 = rows.get("CVS"), rows.get("V2")
    has_v2 = v2 is not None and math.isfinite(v2)
    limits = f"CVS = {cvs:.2f} km/h" + (f", V2 = {v2:.2f} km/h" if has_v2 else "")
    if v < cvs:
        text = "stays upright"
    elif not has_v2:
        text = "rolls at least 90°"
    elif v < v2:
        text = "ends on its side (90°)"
    else:
        text = "ends on its roof (180°)"
    return f"<b>At V_y0 = {v:g} km/h</b> the coach {esc(text)} ({esc(limits)})."


# ---- HTML ------------------------------------------------------------------------------------------
_CSS = """
:root { --fg: #1d2330; --muted: #5b6473; --line: #d9dee7; --accent: #1f5fa8; --bg-alt: #f5f7fa; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif;
       color: var(--fg); background: #fff; }
header { background: #16324f; color: #fff; padding: 1.2rem 2rem; }
header h1 { margin: 0 0 .3rem; font-size: 1.5rem; }
header p { margin: 0; color: #c9d6e6; }
nav { position: sticky; top: 0; z-index: 10; background: #fff; border-bottom: 1px solid var(--line); padding: .4rem 2rem; }
nav a { margin-right: 1rem; color: var(--accent); text-decoration: none; font-size: .9rem; }
main { max-width: 1280px; margin: 0 auto; padding: 0 2rem 3rem; }
section { margin-top: 2rem; }
h2 { border-bottom: 2px solid var(--line); padding-bottom: .2rem; font-size: 1.25rem; }
table { border-collapse: collapse; width: 100%; margin: .5rem 0; font-size: .92rem; }
th, td { border: 1px solid var(--line); padding: .35rem .55rem; text-align: left; vertical-align: top; }
th { background: var(--bg-alt); }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.muted { color: var(--muted); font-size: .9rem; }
.grid { display: grid; grid-template-columns: minmax(0, 1fr); gap: 1.2rem; }
figure { margin: 0; border: 1px solid var(--line); border-radius: 6px; padding: .5rem; min-width: 0; }
figcaption { color: var(--muted); font-size: .85rem; margin-top: .3rem; }
.selector { background: var(--bg-alt); border: 1px solid var(--line); border-radius: 6px; padding: .6rem 1rem;
            display: flex; flex-wrap: wrap; gap: 1.5rem; align-items: center; }
.finding { border-left: 4px solid #c0392b; padding: .2rem .8rem; margin: .8rem 0; background: #fdf6f5; }
.finding h3 { margin: .2rem 0; font-size: 1rem; }
.finding dl { display: grid; grid-template-columns: 11rem 1fr; margin: .2rem 0; gap: .1rem .5rem; }
.finding dt { font-weight: 600; color: var(--muted); }
.finding dd { margin: 0; }
pre { background: var(--bg-alt); border: 1px solid var(--line); padding: .8rem; overflow: auto; font-size: .82rem; }
.note { background: #fff8e1; border: 1px solid #f0d98a; border-radius: 6px; padding: .5rem .8rem; }
"""


def _table(header, rows, num_cols=()):
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = []
    for row in rows:
        cells = "".join(f'<td class="num">{esc(str(v))}</td>' if i in num_cols else f"<td>{esc(str(v))}</td>"
                        for i, v in enumerate(row))
        body.append(f"<tr>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _fmt(v, digits):
    if v is None:
        return "—"
    if isinstance(v, float) and not math.isfinite(v):
        return "—"
    return f"{v:.{digits}f}"


def _speed_table_html(rows):
    header = ("speed", "equation", "ours [km/h]", "ours [m/s]", "paper prints [km/h]",
              "slip reproduction", "why they differ")
    body = [(r["name"], r["equation"], _fmt(r["speed_km_h"], 2), _fmt(r["speed_m_s"], 3),
             "—" if r["paper_km_h"] is None else f"{r['paper_km_h']:g}", _fmt(r["paper_reproduction"], 4),
             r["explanation"]) for r in rows]
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    trs = []
    for r, cells in zip(rows, body):
        tds = "".join(f'<td class="num">{esc(c)}</td>' if 2 <= i <= 5 else f"<td>{esc(c)}</td>"
                      for i, c in enumerate(cells))
        trs.append(f'<tr data-key="{esc(r["key"])}">{tds}</tr>')
    return f'<table id="critical-speeds"><thead><tr>{head}</tr></thead><tbody>{"".join(trs)}</tbody></table>'


def _json_script(obj, element_id):
    text = json.dumps(obj, ensure_ascii=False, default=str).replace("<", "\\u003c").replace(">", "\\u003e")
    return f'<script type="application/json" id="{element_id}">{text}</script>'


def report_html(scenario, *, title=None, preset=None):
    """A standalone HTML document for ``scenario`` (str): inputs, table, figures, paper check, run record.

    Parameters
    ----------
    scenario : rollover.Scenario
        The coach and scenario to report.
    title : str, optional
        Report title; default from the preset/coach name. Escaped.
    preset : str, optional
        The preset name the coach came from (shown with its source). Escaped.

    Returns
    -------
    str
        One HTML document with every script and style inline; it makes no network request.
    """
    from bokeh.core.templates import CSS_RESOURCES, JS_RESOURCES
    from bokeh.document import Document
    from bokeh.embed import components
    from bokeh.embed.bundle import bundle_for_objs_and_resources
    from bokeh.resources import INLINE

    scenario.coach.check()
    coach = scenario.coach
    preset_name = preset or coach.name
    source = coach.source
    known = presets.load_presets()
    if preset in known and known[preset]["source"]:
        source = known[preset]["source"]
    title = title or f"Coach tripped rollover report: {preset_name}"
    rows = scenario.critical_speed_table()
    figures = _figures(scenario)
    slider, outcome = _selector(scenario, figures)
    models = {f.name: f.model for f in figures}
    if slider is not None:
        models.update(vy0_slider=slider, vy0_outcome=outcome)
    doc = Document()
    with doc.models.freeze():  # one model-graph recompute instead of one per root
        for model in models.values():
            doc.add_root(model)
    script, divs = components(models)
    bundle = bundle_for_objs_and_resources(list(models.values()), INLINE)
    # Only the inline parts: once Panel extensions are loaded in this process (the dashboard, a
    # notebook), Bokeh bundles also list their server-relative files, which a standalone file can't load.
    bokeh_js = JS_RESOURCES.render(js_raw=bundle.js_raw, js_files=[])
    bokeh_css = CSS_RESOURCES.render(css_raw=bundle.css_raw, css_files=[])
    record = run_record(scenario, preset_name)
    findings = paper_findings(scenario)

    def figure_html(f):
        return (f'<figure id="fig-{esc(f.name)}" data-figure="{esc(f.name)}">{divs[f.name]}'
                f"<figcaption>{esc(f.caption)}</figcaption></figure>")

    by_section = {}
    for f in figures:
        by_section.setdefault(f.section, []).append(f)
    figure_sections = []
    section_titles = {"s21": "§2.1 Critical impact force: coach against a road obstacle",
                      "s22": "§2.2 Critical impact force: two vehicles",
                      "s32": "§3.2 The 180° rollover", "figures": "Figures"}
    for key, figs in by_section.items():
        intro = ""
        if key == "s22" and scenario.variant == "printed":
            intro = ('<p class="note">Variant <b>printed</b>: eq (24) is dimensionally inconsistent; its lateral '
                     "term is orders of magnitude too small in SI units, so V_y0 and the friction barely "
                     "change the curves. Choose the energy-consistent variant (<code>--variant "
                     "energy-consistent</code>) to see the lateral speed matter.</p>")
        figure_sections.append(
            f'<section id="{esc(key)}"><h2>{esc(section_titles.get(key, key))}</h2>{intro}'
            f'<div class="grid">{"".join(figure_html(f) for f in figs)}</div></section>')

    assumptions = "".join(f"<li><b>{esc(k)}</b>: {esc(v)}</li>" for k, v in coach.assumptions.items())
    finding_html = "".join(
        f'<div class="finding" data-key="{esc(f["key"])}"><h3>{esc(f["title"])} '
        f'<span class="muted">({esc(f["where"])})</span></h3><dl><dt>the paper</dt><dd>{esc(f["printed"])}</dd>'
        f'<dt>its equations give</dt><dd>{esc(f["ours"])}</dd><dt>why</dt><dd>{esc(f["explanation"])}</dd>'
        "</dl></div>" for f in findings)
    selector_html = ""
    if slider is not None:
        selector_html = (f'<div class="selector" id="vy0-selector">{divs["vy0_slider"]}{divs["vy0_outcome"]}'
                         '<span class="muted">Moves the dotted pink curve on the V_y0-family plots '
                         f"({VY0_SELECTOR_KMH[0]:g}–{VY0_SELECTOR_KMH[-1]:g} km/h, precomputed) and compares it with CVS "
                         "and V2; everything else is drawn for the report's V_y0.</span></div>")
    vy0 = float(to_kmh(scenario.lateral_speed))
    from rollover.cli import outcome as _outcome

    body = f"""
<header><h1>{esc(title)}</h1>
<p>Vehicle: {esc(preset_name)} — source: {esc(source or "user input")}. Generated {esc(record["date"])} by
rollover {esc(rollover.__version__)} from the models of Wu, Wang &amp; Chen, <i>Symmetry</i> 2024, 16, 543.</p></header>
<nav><a href="#inputs">Inputs</a><a href="#speeds">Critical speeds</a><a href="#figures">Figures</a>
<a href="#paper-check">Paper check</a><a href="#run-record">Run record</a></nav>
<main>
<section id="inputs"><h2>Inputs</h2>
<p>Preset <b id="preset-name">{esc(preset_name)}</b>; source: <span id="preset-source">{esc(source or "user input")}</span>.</p>
{_table(("parameter", "value", "note"), input_rows(scenario), num_cols=(1,))}
{f"<p class='muted'>Assumptions:</p><ul class='muted'>{assumptions}</ul>" if assumptions else ""}
</section>
<section id="speeds"><h2>Critical speeds</h2>
{_speed_table_html(rows)}
<p id="outcome">At the report's V_y0 = {vy0:g} km/h the coach {esc(_outcome(scenario, rows))}.</p>
<p class="muted">CVS: eq (28) with the current inertia; CVS1/CVS2: eqs (30)/(31) with k1 = 1/3 and 0.404.
"Slip reproduction" is what the slip that explains the printed Table 2 value gives for these parameters.</p>
</section>
<div id="figures">{selector_html}{"".join(figure_sections)}</div>
<section id="paper-check"><h2>Paper check</h2>
<p class="muted">What the paper prints, what its own equations give at these parameters, and why they differ.</p>
{finding_html}</section>
<section id="run-record"><h2>Run record</h2>
{_table(("item", "value"), _record_rows(record))}
<pre>{esc(json.dumps(record, indent=2, ensure_ascii=False, default=str))}</pre>
</section>
</main>"""
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="rollover {esc(rollover.__version__)}">
<title>{esc(title)}</title>
<style>{_CSS}</style>
{bokeh_css}
{bokeh_js}
</head>
<body>
{body}
{_json_script(record, "run-record-json")}
{script}
</body>
</html>
"""


def _record_rows(record):
    rows = [("package", f"{record['package']} {record['version']}"), ("date (UTC)", record["date"]),
            ("preset", record["preset"]), ("source", record["source"])]
    rows += [(f"variant: {k}", v if isinstance(v, str) else ", ".join(v))
             for k, v in record["model_variants"].items()]
    rows += [(f"parameter: {k}", f"{v:g}" if isinstance(v, float) else str(v))
             for k, v in record["parameters"].items()]
    rows += [("software", ", ".join(f"{k} {v}" for k, v in record["software"].items()))]
    return rows


def write_report(scenario, path, **kw):
    """Write :func:`report_html` to ``path`` (UTF-8) and return the path."""
    path = Path(path)
    path.write_text(report_html(scenario, **kw), encoding="utf-8")
    return path
