"""Standalone, offline HTML report of a :class:`rollover.Scenario`.

:func:`report_html` returns one self-contained HTML document: the inputs (with units and where they
come from), the critical-speed table beside the paper's printed values, every figure family of
:data:`dashboards.families.FAMILIES` as interactive Bokeh plots (zoom, pan, hover, click a legend
entry to hide a curve), a V_y0 selector that moves a highlighted curve on the families that declare
a ``selector`` (precomputed curves and outcome sentences, CustomJS; no Python, no server), the
paper-check findings and a run record. The table and the findings are the dashboard's HTML
(:mod:`dashboards.tables`); every note comes from :mod:`rollover.notes`.

Offline by construction: the page is written here, not by ``bokeh.io.save``/``panel.save`` (which link
CDN stylesheets even with ``resources=INLINE``). BokehJS comes from
``bokeh.embed.bundle.bundle_for_objs_and_resources(..., INLINE)`` (only the components the plots
need), the CSS is our own and inline, and no font, image or script is loaded from anywhere; the figures
are rendered as they come into view and the CSVs carried compressed (:mod:`dashboards.report_embed`).

The dashboard's "Download report" button and ``rollover report`` both call :func:`report_html`.
"""
from __future__ import annotations

import math

import datetime as _dt
import json
import platform

import numpy as np

import rollover
from rollover import presets
from rollover.resources import read_asset_text
from rollover.notes import VARIANT_SUMMARY, parameter_label, variant_note
from rollover.scenario import COACH_PARAMETERS, SCENARIO_PARAMETERS, from_kmh, to_kmh

from . import families as FAM
from .cross_section_figure import CrossSectionFigure
from .tables import findings_html, speed_table_html
from . import downloads as DL
from .data import verdict_data
from .glossary_view import GLOSSARY_CSS, about_html
from .report_embed import bokeh_parts as _bokeh_parts, csv_link_html
from .tables import compare_table_html, html_text, outcome_inline_html, standards_html, vehicle_notes_html, verdict_html

__all__ = ["report_html", "write_report", "paper_findings", "run_record", "input_rows", "VY0_SELECTOR_KMH"]

#: V_y0 values [km/h] the report's selector offers (precomputed curves; 1 km/h steps).
VY0_SELECTOR_KMH = tuple(float(v) for v in range(0, 61))
#: Points per precomputed selector curve (the plotted curves use the scenario's own sampling).
SELECTOR_POINTS = 160

esc = html_text


# ---- content -------------------------------------------------------------------------------------
def input_rows(scenario):
    """Rows (label, value text, note) of the inputs table: every parameter with its unit."""
    c = scenario.coach
    rows = []
    for name in COACH_PARAMETERS:
        value = getattr(c, name)
        text = f"{value:g}" if isinstance(value, float) else str(value)
        note = c.assumptions.get(name, "")
        if name == "roll_inertia" and c.inertia_source == "k1":
            note = (f"not used: I_xx from k1 = {c.effective_roll_inertia:.6g} kg m² "
                    f"(mass cancels when I_xx comes from k1)")
        elif name == "roll_inertia":
            note = (note + "; " if note else "") + f"effective k1 = {c.effective_k1:.4f}"
        elif name == "k1" and c.inertia_source == "measured":
            note = "the table's 'CVS at k1' row; I_xx is the measured one (inertia source 'measured')"
        rows.append((c.param[name].label, text, note))
    s = scenario
    rows += [
        ("Lateral speed V_y0 [km/h]", f"{float(to_kmh(s.lateral_speed)):g}", f"= {s.lateral_speed:.6g} m/s"),
        (s.param.friction.label, f"{s.friction:g}", "§2.2 ground friction k_f"),
        (s.param.variant.label, s.variant, VARIANT_SUMMARY[s.variant]),
        ("Δt range [s]", f"{min(s.duration_min, s.duration_max):g} – {max(s.duration_min, s.duration_max):g}",
         f"{s.n_durations} log-spaced samples"),
    ]
    return rows


def paper_findings(scenario):
    """The paper check for ``scenario``: :func:`rollover.paper_check` as plain dicts.

    Each dict has ``key``, ``where``, ``title``, ``printed`` (what the paper prints or claims),
    ``ours`` (what its equations give at these parameters) and ``explanation`` (why).
    """
    return [{k: str(getattr(f, k)) for k in ("key", "where", "title", "printed", "ours", "explanation")}
            for f in rollover.paper_check(scenario)]


def run_record(scenario, preset=None):
    """Package version, date, parameters and model variants: what reproduces this report."""
    import bokeh
    import param
    import scipy

    c = scenario.coach
    params = {name: getattr(c, name) for name in COACH_PARAMETERS}
    params.update({name: getattr(scenario, name) for name in SCENARIO_PARAMETERS})
    params["vy0_km_h"] = float(to_kmh(scenario.lateral_speed))
    return {
        "package": "rollover", "version": rollover.__version__,
        "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "preset": preset or c.name, "source": c.source, "parameters": params,
        "assumptions": dict(c.assumptions),
        "model_variants": {"two_vehicle_energy_balance": scenario.variant,
                           "available_two_vehicle_variants": list(rollover.VARIANTS),
                           "inertia_source": c.inertia_source,
                           "obstacle_energy_balance": "eq (14) as printed (= corrected eq 12)",
                           "rollover_180": "rollover.rollover_180"},
        "software": {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
                     "param": param.__version__, "bokeh": bokeh.__version__},
    }


# ---- figures ---------------------------------------------------------------------------------------
class _Figure:
    """One family's standalone Bokeh model in the report, with its caption."""

    def __init__(self, fam, title, caption, model, selector):
        self.name, self.section, self.title, self.caption, self.model = fam.key, fam.section, title, caption, model
        #: (model, component) when the V_y0 selector drives a highlighted curve here.
        self.selector = selector


def _figures(scenario):
    """Every figure family (:data:`dashboards.families.FAMILIES`) as standalone Bokeh models."""
    data = FAM.figure_data(scenario)
    static = FAM.static_figures(scenario, data=data)
    out = []
    for fam in FAM.FAMILIES:
        d = data[fam.key]
        notes = list(d.get("notes") or [])
        if d.get("error"):
            notes.insert(0, d["error"])
        elif d.get("reason") and d["reason"] not in notes:
            notes.insert(0, d["reason"])
        out.append(_Figure(fam, d.get("title", fam.key), " ".join(notes), static[fam.key],
                           selector=fam.selector if not d.get("error") else None))
        out[-1].csv = DL.family_csv(fam.key, d)  # the plotted data, offline (a data: URL link)
    return out


# ---- V_y0 selector (CustomJS over precomputed curves and outcomes) ---------------------------------
def _selector_curves(scenario, figure, dt, speeds):
    """The highlighted 'selected V_y0' curve on one figure: (table of every speed's curve, shown curve)."""
    from bokeh.models import ColumnDataSource, HoverTool

    kind, comp = figure.selector
    column = np.asarray(from_kmh(speeds), dtype=float)[:, None]  # one call for the whole family
    if kind == "obstacle":
        values = scenario.obstacle_curve(lateral_speed=column, durations=dt).value
    else:
        values = scenario.two_vehicle_curve(comp, lateral_speed=column, durations=dt).value
    values = np.broadcast_to(values, (len(speeds), len(dt)))
    data = {"dt": dt}
    data.update({f"v{i}": np.asarray(values[i], dtype=np.float32) for i in range(len(speeds))})
    table = ColumnDataSource(data, name=f"{figure.name}_selector_table")
    start = int(np.argmin(np.abs(speeds - to_kmh(scenario.lateral_speed))))
    shown = ColumnDataSource(dict(dt=dt, k=data[f"v{start}"].astype(float),
                                  label=[f"selected V_y0 = {speeds[start]:g} km/h"] * len(dt)),
                             name=f"{figure.name}:selected")
    r = figure.model.line("dt", "k", source=shown, color="#e377c2", line_width=3, line_dash="dotdash",
                          name="selected V_y0", legend_label="selected V_y0 (slider above the plots)")
    figure.model.add_tools(HoverTool(renderers=[r], tooltips=[("curve", "@label"), ("Δt [s]", "@dt{0.0000}"),
                                                              ("k [-]", "@k{0.000}")]))
    return table, shown


def _outcome_line(scenario, rows, speed_kmh):
    """The selector's outcome sentence at one V_y0 [km/h] (the model's :meth:`Scenario.outcome`)."""
    return outcome_inline_html(speed_kmh, scenario.outcome(rows, lateral_speed=float(from_kmh(speed_kmh))))


def _selector(scenario, figures, rows):
    """Add a highlighted 'selected V_y0' curve to the figures with a selector and a slider that moves it,
    and an outcome line that shows the precomputed outcome at each selector speed."""
    from bokeh.models import CustomJS, Div, Slider

    targets = [f for f in figures if f.selector is not None]
    if not targets:
        return None, None
    lo, hi = sorted((scenario.duration_min, scenario.duration_max))
    dt = np.geomspace(lo, hi, SELECTOR_POINTS)
    speeds = np.array(VY0_SELECTOR_KMH)
    pairs = [list(_selector_curves(scenario, f, dt, speeds)) for f in targets]
    outcomes = [_outcome_line(scenario, rows, float(v)) for v in speeds]
    start = int(np.argmin(np.abs(speeds - to_kmh(scenario.lateral_speed))))
    step = float(speeds[1] - speeds[0])
    slider = Slider(start=float(speeds[0]), end=float(speeds[-1]), step=step, value=float(speeds[start]),
                    title="selected V_y0 [km/h]", width=420, name="vy0_slider")
    outcome = Div(text=outcomes[start], name="vy0_outcome")
    slider.js_on_change("value", CustomJS(args=dict(pairs=pairs, outcome=outcome, outcomes=outcomes,
                                                    v0=float(speeds[0]), step=step), code=_SELECTOR_JS))
    return slider, outcome


_SELECTOR_JS = """
const v = cb_obj.value;
const i = Math.round((v - v0) / step);
for (const [table, shown] of pairs) {
  const k = Array.from(table.data['v' + i]);
  shown.data = {dt: shown.data.dt, k: k, label: k.map(() => 'selected V_y0 = ' + v + ' km/h')};
}
outcome.text = outcomes[i];
"""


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
.rv-findings { padding-left: 1.2rem; }
.finding { border-left: 4px solid #c0392b; padding: .2rem .8rem; margin: .8rem 0; background: #fdf6f5; }
.rv-where { color: var(--muted); font-size: .85rem; }
.rv-ftitle { font-weight: 600; margin: .2rem 0; }
.rv-tag { display: inline-block; font-size: .75rem; padding: 0 .3rem; margin-right: .3rem; border-radius: 3px;
          background: #eee; }
.rv-tag.rv-ours { background: #dcecff; }
.rv-why { color: var(--muted); margin-top: .2rem; }
.rv-outcome { font-size: 1rem; }
.rv-note { color: var(--muted); font-size: .9rem; }
pre { background: var(--bg-alt); border: 1px solid var(--line); padding: .8rem; overflow: auto; font-size: .82rem; }
.note { background: #fff8e1; border: 1px solid #f0d98a; border-radius: 6px; padding: .5rem .8rem; }
"""
# the first screen's verdict and speed bar: the dashboard's own rules (assets/dashboard.css), beside the drawing
_CSS += (read_asset_text("dashboard.css").split("/* The first screen")[1].split("/* A narrow page")[0].split("*/", 1)[1]
         + ".first-screen { display: flex; flex-wrap: wrap; gap: 16px; align-items: flex-start; }"
         " .first-screen-drawing { flex: 1 1 320px; max-width: 520px; } .first-screen-verdict { flex: 1 1 320px; }")
_CSS += GLOSSARY_CSS  # the About & glossary disclosure, as in the dashboard


def _table(header, rows, num_cols=()):
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = []
    for row in rows:
        cells = "".join(f'<td class="num">{esc(str(v))}</td>' if i in num_cols else f"<td>{esc(str(v))}</td>"
                        for i, v in enumerate(row))
        body.append(f"<tr>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _json_script(obj, element_id):
    text = json.dumps(obj, ensure_ascii=False, default=str).replace("<", "\\u003c").replace(">", "\\u003e")
    return f'<script type="application/json" id="{element_id}">{text}</script>'


def _figure_sections(scenario, figures, divs):
    """The figure sections, one per report section of the families (:data:`dashboards.families.SECTIONS`)."""
    by_section = {}
    for f in figures:
        by_section.setdefault(f.section, []).append(f)
    out = []
    for key, figs in by_section.items():
        intro = ""
        if any(FAM.family(f.name).variant_note for f in figs):
            intro = f'<p class="note">{esc(variant_note(scenario))}</p>'
        body = "".join(f'<figure id="fig-{esc(f.name)}" data-figure="{esc(f.name)}">{divs[f.name]}'
                       f"<figcaption>{esc(f.caption)} {csv_link_html(f.name, f.csv)}</figcaption></figure>"
                       for f in figs)
        out.append(f'<section id="{esc(key)}"><h2>{esc(FAM.SECTIONS.get(key, key))}</h2>{intro}'
                   f'<div class="grid">{body}</div></section>')
    return "".join(out)


def _body(scenario, *, title, preset_name, source, record, rows, figures, divs, has_selector, vehicle_notes=(),
          extra=""):
    """The report's <body> contents."""
    coach = scenario.coach
    assumptions = "".join(f"<li><b>{esc(parameter_label(k))}</b>: {esc(v)}</li>" for k, v in coach.assumptions.items())
    selector_html = ""
    if has_selector:
        selector_html = (f'<div class="selector" id="vy0-selector">{divs["vy0_slider"]}{divs["vy0_outcome"]}'
                         '<span class="muted">Moves the dotted pink curve on the V_y0-family plots '
                         f"({VY0_SELECTOR_KMH[0]:g}–{VY0_SELECTOR_KMH[-1]:g} km/h, precomputed) and gives the "
                         "outcome there; everything else is drawn for the report's V_y0.</span></div>")
    vy0 = float(to_kmh(scenario.lateral_speed))
    return f"""
<header><h1>{esc(title)}</h1>
<p>Vehicle: {esc(preset_name)} — source: {esc(source or "user input")}. Generated {esc(record["date"])} by
rollover {esc(rollover.__version__)} from the models of Wu, Wang &amp; Chen, <i>Symmetry</i> 2024, 16, 543.</p></header>
<nav><a href="#glossary">Glossary</a><a href="#inputs">Inputs</a><a href="#speeds">Critical speeds</a><a href="#figures">Figures</a>
<a href="#paper-check">Paper check</a><a href="#run-record">Run record</a>{_extra_nav(extra)}</nav>
<main>
<section id="first-screen"><h2>The coach and its verdict</h2>
<div class="first-screen"><div class="first-screen-drawing">{divs["cross_section"]}</div>
<div class="first-screen-verdict">{verdict_html(**verdict_data(scenario, rows), how_to_use=False)}</div></div>
</section>
<section id="glossary" aria-label="About and glossary">{about_html()}</section>
<section id="inputs"><h2>Inputs</h2>
<p>Preset <b id="preset-name">{esc(preset_name)}</b>; source: <span id="preset-source">{esc(source or "user input")}</span>.</p>
{_table(("parameter", "value", "note"), input_rows(scenario), num_cols=(1,))}
{f"<p class='muted'>Assumptions:</p><ul class='muted'>{assumptions}</ul>" if assumptions else ""}
{f"<div class='muted' id='vehicle-notes'><p>Notes on this vehicle:</p>{vehicle_notes_html(notes=vehicle_notes)}</div>" if vehicle_notes else ""}
<h3>Standards context</h3>
{standards_html(coach.track, coach.cg_height, math.degrees(coach.tilt_table_threshold().lift_off_angle))}
</section>
<section id="speeds"><h2>Critical speeds</h2>
{speed_table_html(rows, outcome=scenario.outcome(rows), lateral_speed_kmh=vy0)}
</section>
<div id="figures">{selector_html}{_figure_sections(scenario, figures, divs)}</div>
{extra}
<section id="paper-check"><h2>Paper check</h2>
<p class="muted">What the paper prints, what its own equations give at these parameters, and why they differ.</p>
{findings_html(rollover.paper_check(scenario))}</section>
<section id="run-record"><h2>Run record</h2>
{_table(("item", "value"), _record_rows(record))}
<pre tabindex="0" aria-label="run record (JSON)">{esc(json.dumps(record, indent=2, ensure_ascii=False, default=str))}</pre>
</section>
</main>"""


def report_html(scenario, *, title=None, preset=None, vehicle_notes=None, compare=None, uncertainty=False,
                engine=None):
    """A standalone HTML document for ``scenario`` (str): inputs, table, figures, paper check, run record.

    Parameters
    ----------
    scenario : rollover.Scenario
        The coach and scenario to report.
    title : str, optional
        Report title; default from the preset/coach name. Escaped.
    preset : str, optional
        The preset name the coach came from (shown with its source). Escaped.
    vehicle_notes : list of str, optional
        Notes on the vehicle (how its values were derived); default: the preset's
        (:func:`rollover.presets.notes`), none for a coach that is not a preset.
    compare : sequence of str or Coach, optional
        2–4 vehicles (preset names or coaches) for a "Compare" section: the comparison table and
        their §2.1 k_G–Δt curves at the report's V_y0 (default: no such section).
    uncertainty : bool, default False
        Add the uncertainty section (:mod:`rollover.uncertainty` at the Uncertainty tab's default
        spreads and sample counts; its figures add ~0.5 s and ~100 kB).
    engine : dict, optional
        A :func:`rollover.engine.engine_check` result (the dashboard's engine-check button) to include.

    Returns
    -------
    str
        One HTML document with every script and style inline; it makes no network request.
    """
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
    if vehicle_notes is None:
        vehicle_notes = presets.notes(preset) if preset in known else []
    compare_models, compare_parts = _compare_section(scenario, compare)
    slider, outcome = _selector(scenario, figures, rows)
    models = {f.name: f.model for f in figures}
    if slider is not None:
        models.update(vy0_slider=slider, vy0_outcome=outcome)
    models.update(compare_models)
    unc = _uncertainty_models(scenario) if uncertainty else None
    if isinstance(unc, str):
        unc_error, unc = unc, None
    else:
        unc_error = None
    if unc is not None:
        models.update({f"uncertainty_{k}": m for k, m in unc[1].items()})
    script, divs, bokeh_js, bokeh_css = _bokeh_parts(models)
    # the dashboard's own drawing (SVG markup, not an embedded model)
    divs["cross_section"] = CrossSectionFigure(coach, float(to_kmh(scenario.lateral_speed)), max_width=520,
                                               min_width=0).html
    compare_html = compare_parts(divs) if compare_parts else ""
    record = run_record(scenario, preset_name)
    extra = compare_html + (_uncertainty_section(unc[0], divs) if unc is not None else "") + _engine_section(engine)
    if unc_error:
        extra = (f'<section id="uncertainty"><h2>Uncertainty and sensitivity</h2><p class="note">No uncertainty '
                 f"analysis for these inputs: {esc(unc_error)}</p></section>") + extra
    body = _body(scenario, title=title, preset_name=preset_name, source=source, record=record, rows=rows,
                 figures=figures, divs=divs, has_selector=slider is not None, vehicle_notes=vehicle_notes,
                 extra=extra)
    return html_page(title, _CSS, bokeh_css, bokeh_js, body + "\n" + _json_script(record, "run-record-json"), script)


def html_page(title, css, bokeh_css, bokeh_js, body, script):
    """The one standalone page shell of the reports (this one and the fleet report): inline CSS and
    Bokeh, ``title`` escaped, ``body`` and ``script`` as given."""
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="rollover {esc(rollover.__version__)}">
<title>{esc(title)}</title>
<style>{css}</style>
{bokeh_css}
{bokeh_js}
</head>
<body>
{body}
{script}
</body>
</html>
"""


# ---- optional sections: uncertainty and the engine check --------------------------------------------
def _uncertainty_models(scenario):
    """(plot data, {key: Bokeh model}) of the uncertainty section at the tab's defaults, or the reason
    (str) why the analysis refuses these inputs."""
    from rollover.uncertainty import default_uncertainty, uncertainty_analysis

    from .uncertainty_view import DEFAULT_N_SAMPLES, DEFAULT_N_SOBOL_V2, DEFAULT_N_V2, N_SOBOL_CVS, plot_data, static_models

    lo, hi = sorted((scenario.duration_min, scenario.duration_max))
    try:
        result = uncertainty_analysis(scenario.coach, default_uncertainty(scenario.coach),
                                      lateral_speed=scenario.lateral_speed, variant=scenario.variant,
                                      friction=scenario.friction, n_samples=DEFAULT_N_SAMPLES, n_v2=DEFAULT_N_V2,
                                      n_sobol=N_SOBOL_CVS, n_sobol_v2=DEFAULT_N_SOBOL_V2,
                                      durations=np.geomspace(lo, hi, 60))
    except (ValueError, RuntimeError) as exc:  # the rest of the report still stands
        return str(exc)
    data = plot_data(result, scenario)
    return data, static_models(data)


def _uncertainty_section(data, divs):
    from .uncertainty_view import FIGURES, spreads_table_html, summary_html

    figs = "".join(f'<figure id="fig-uncertainty-{esc(k)}" data-figure="uncertainty:{esc(k)}">'
                   f'{divs[f"uncertainty_{k}"]}</figure>' for k in FIGURES)
    return (f'<section id="uncertainty"><h2>Uncertainty and sensitivity</h2>'
            '<p class="muted">The default spreads (each an assumption to replace, with its basis below) '
            "propagated by a seeded Sobol' Monte Carlo (rollover.uncertainty, docs/uncertainty.md).</p>"
            f'{summary_html(data)}<div class="grid">{figs}</div>'
            f'<h3>Spreads and their basis</h3>{spreads_table_html(data["spreads"])}</section>')


def _engine_section(engine):
    if not engine:
        return ""
    from .engine_view import engine_check_html

    return (f'<section id="engine-check"><h2>Engine check (MuJoCo)</h2>'
            '<p class="muted">CVS and V2 of this vehicle checked against a general rigid-body simulator '
            f"that knows nothing of eqs (25)–(46).</p>{engine_check_html(engine)}</section>")


def _extra_nav(extra):
    links = [("compare", "Compare"), ("uncertainty", "Uncertainty"), ("engine-check", "Engine check")]
    return "".join(f'<a href="#{k}">{t}</a>' for k, t in links if f'id="{k}"' in extra)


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
    """Write :func:`report_html` to ``path`` (UTF-8; a temporary file in the same directory, renamed)."""
    from rollover._io import write_text_atomic

    return write_text_atomic(path, report_html(scenario, **kw))

# ---- the Compare section -------------------------------------------------------------------------
def _compare_vehicles(compare):
    """(coaches, labels) from preset names and/or coaches; ValueError naming ``compare[i]``."""
    from rollover import Coach

    coaches, labels = [], []
    for i, item in enumerate(compare):
        if isinstance(item, Coach):
            coaches.append(item)
            labels.append(item.name if item.name not in labels else f"{item.name} ({i + 1})")
        elif isinstance(item, str):
            try:
                coaches.append(presets.coach_from_preset(item))
            except ValueError as exc:
                raise ValueError(f"compare[{i}]: {exc}") from None
            labels.append(item if item not in labels else f"{item} ({i + 1})")
        else:
            raise TypeError(f"compare[{i}] must be a preset name or a Coach, not {type(item).__name__}")
    if not 2 <= len(coaches) <= 4:
        raise ValueError(f"compare must name 2–4 vehicles (got {len(coaches)})")
    return coaches, labels


def _compare_section(scenario, compare):
    """({name: Bokeh model}, render(divs) -> HTML) of the Compare section, or ({}, None) without ``compare``."""
    if not compare:
        return {}, None
    from . import compare_view as CV
    from .figures import CurveFigure

    coaches, labels = _compare_vehicles(list(compare))
    rows = CV.compare_rows(coaches, labels, scenario.lateral_speed)
    data = CV.compare_data(coaches, labels, scenario.lateral_speed, scenario.durations())
    fig = CurveFigure(CV.COMPARE_KEY, data)
    csv_text = DL.family_csv(CV.COMPARE_KEY, data)

    def render(divs):
        return (f'<section id="compare"><h2>Compare: {len(coaches)} vehicles</h2>'
                f'<p class="muted">At V_y0 = {float(to_kmh(scenario.lateral_speed)):g} km/h; the first vehicle is the '
                f'reference of every difference.</p>{compare_table_html(rows)}'
                f'<figure id="fig-compare" data-figure="compare">{divs["compare"]}'
                f'<figcaption>{esc(" ".join(data["notes"]))} {csv_link_html(CV.COMPARE_KEY, csv_text)}'
                f'</figcaption></figure></section>')

    return {"compare": fig.figure}, render
