"""The Uncertainty tab's data and texts: :func:`plot_data` of an
:class:`~rollover.uncertainty.UncertaintyResult` (plain dicts of numpy arrays and strings, speeds in
km/h), the placeholder shown before the first computation, the summary and the table of spreads. The
tab (:mod:`dashboards.uncertainty_view`), the report and the teaching notes draw from these. No physics
here; speeds are converted to km/h at this edge.
"""
from __future__ import annotations

import math

import numpy as np

from rollover import to_kmh
from rollover.paper import TABLE2_KMH

from .tables import html_text
from .uncertainty_figures import SYMBOLS

__all__ = ["plot_data", "empty_data", "summary_html", "spreads_table_html"]

esc = html_text


# ---- data (plain dicts of numpy arrays and strings) -------------------------------------------------
def _kmh(x):
    return np.asarray(to_kmh(np.asarray(x, dtype=float)), dtype=float)


def _speed(dist, paper):
    """One speed distribution in km/h with its point value and the paper's value (or None)."""
    if dist is None:
        return dict(name="V2", samples_kmh=np.array([]), nominal_kmh=math.nan, paper_kmh=paper, p05=math.nan,
                    median=math.nan, p95=math.nan, n=0, n_invalid=0, invalid={})
    return dict(name=dist.name, samples_kmh=_kmh(dist.finite), nominal_kmh=float(_kmh(dist.nominal)),
                paper_kmh=paper, p05=float(_kmh(dist.p05)), median=float(_kmh(dist.median)),
                p95=float(_kmh(dist.p95)), n=dist.n_samples, n_invalid=dist.n_invalid,
                invalid={k: v for k, v in dist.invalid.items() if v})


def _band(band):
    return dict(quantity=band.quantity, dt=np.asarray(band.durations, dtype=float), p05=np.asarray(band.p05),
                median=np.asarray(band.median), p95=np.asarray(band.p95), n=band.n_samples,
                fraction_valid=np.asarray(band.fraction_valid))


def _indices(names, first, total, first_conf, total_conf, kind, note):
    return dict(kind=kind, note=note, names=list(names), S1=np.asarray(first, dtype=float),
                ST=np.asarray(total, dtype=float), S1_conf=np.asarray(first_conf, dtype=float),
                ST_conf=np.asarray(total_conf, dtype=float))


def _sensitivity(result, output):
    """Sobol' indices of ``output`` if computed, else its linearised variance shares (said in ``note``)."""
    sob = result.sobol.get(output)
    if sob is not None:
        note = (f"Sobol' indices (SALib, N = {sob.n_base}, {sob.n_evaluations} runs; bars ± 95 % bootstrap "
                f"half-width; {sob.n_invalid_blocks} invalid blocks dropped)")
        return _indices(sob.names, sob.S1, sob.ST, sob.S1_conf, sob.ST_conf, "sobol", note)
    shares = {k: v for k, v in result.variance_shares.get(output, {}).items() if v > 0}
    names = list(shares)
    zeros = np.zeros(len(names))
    note = ("linearised variance shares (ε σ/x)²/Σ from the elasticities — the V2 sample is too small "
            "for Sobol' indices within the tab's time budget (set 'V2 Sobol' base samples' above 0)")
    return _indices(names, [shares[n] for n in names], [shares[n] for n in names], zeros, zeros, "shares", note)


def plot_data(result, scenario):
    """The tab's data from an :class:`~rollover.uncertainty.UncertaintyResult` (speeds in km/h).

    Returns
    -------
    dict
        ``cvs``, ``v2`` (samples [km/h], point value, paper's value, quantiles, counts), ``cvs_sens``,
        ``v2_sens`` (indices or shares per parameter, their kind and a note), ``elasticities``
        (``{output: {parameter: ε}}``), ``obstacle_band`` and ``two_vehicle_band`` (Δt [s], 5 %,
        median, 95 %), ``p90``, ``p180``, ``vy0_kmh``, ``variant``, ``spreads`` and ``timings``.
    """
    mc = result.monte_carlo
    paper_cvs = TABLE2_KMH["CVS2"] if scenario.coach.inertia_source == "k1" else TABLE2_KMH["CVS1"]
    return dict(
        cvs=_speed(mc.cvs, paper_cvs), v2=_speed(mc.v2, TABLE2_KMH["V2"]),
        cvs_sens=_sensitivity(result, "CVS"), v2_sens=_sensitivity(result, "V2"),
        elasticities={k: {n: float(v) for n, v in e.items() if v != 0 and n in SYMBOLS}
                      for k, e in result.elasticities.items()},
        obstacle_band=_band(mc.obstacle_band), two_vehicle_band=_band(mc.two_vehicle_band),
        p90=float(mc.p_rollover_90), p180=float(mc.p_rollover_180), vy0_kmh=float(_kmh(mc.lateral_speed)),
        variant=scenario.variant, spreads=list(result.spreads), timings=dict(result.timings),
        inertia_source=scenario.coach.inertia_source,
    )


def empty_data():
    """Placeholder of the same shape (shown before the first computation)."""
    speed = dict(name="", samples_kmh=np.array([]), nominal_kmh=math.nan, paper_kmh=None, p05=math.nan,
                 median=math.nan, p95=math.nan, n=0, n_invalid=0, invalid={})
    sens = _indices([], [], [], [], [], "shares", "")
    band = dict(quantity="k_G", dt=np.geomspace(1e-3, 1.0, 2), p05=np.full(2, np.nan), median=np.full(2, np.nan),
                p95=np.full(2, np.nan), n=0, fraction_valid=np.zeros(2))
    return dict(cvs=dict(speed, name="CVS"), v2=dict(speed, name="V2"), cvs_sens=sens, v2_sens=sens,
                elasticities={}, obstacle_band=band, two_vehicle_band=dict(band, quantity="k_Gy"), p90=math.nan,
                p180=math.nan, vy0_kmh=math.nan, variant="", spreads=[], timings={}, inertia_source="")


# ---- texts -------------------------------------------------------------------------------------------
def spreads_table_html(rows):
    """The spreads with their basis (:meth:`rollover.uncertainty.InputUncertainty.table` rows)."""
    body = "".join(f"<tr><td>{esc(r['parameter'])} [{esc(r['unit'])}]</td><td>{esc(r['distribution'])}</td>"
                   f"<td>{esc(r['basis'])}</td></tr>" for r in rows)
    return ("<table class='rv-spreads'><thead><tr><th>parameter</th><th>distribution</th><th>basis</th></tr>"
            f"</thead><tbody>{body}</tbody></table>")


def summary_html(d, v2_pending=False):
    """Probabilities at V_y0, invalid counts, what the V2 chart shows, and the compute time (``v2_pending``:
    the V2 part is still being computed, and the text says so instead of its numbers)."""
    if not d["timings"]:
        return "<p>Not computed yet.</p>"
    p180 = "<b data-p180-pending>still being computed</b>" if v2_pending else f"<b data-p180>{d['p180']:.3f}</b>"
    parts = [f"<p>At V_y0 = {d['vy0_kmh']:.1f} km/h: P(90° roll, V_y0 ≥ CVS) = <b data-p90>{d['p90']:.3f}</b>, "
             f"P(180° roll, V_y0 ≥ V2) = {p180}.</p>"]
    for key in (("cvs",) if v2_pending else ("cvs", "v2")):
        inv = d[key]["invalid"]
        if inv:
            parts.append(f"<p>{esc(d[key]['name'])}: samples not counted — "
                         + "; ".join(f"{esc(k)}: {v}" for k, v in inv.items()) + ".</p>")
    v2_note = "still being computed" if v2_pending else esc(d["v2_sens"]["note"])
    parts.append(f"<p>CVS chart: {esc(d['cvs_sens']['note'])}. V2 chart: {v2_note}.</p>")
    what = "The CVS part computed" if v2_pending else "Computed"
    parts.append(f"<p class='rv-timing'>{what} in <span data-ms>{1e3 * d['timings'].get('total', math.nan):.0f}"
                 "</span> ms.</p>")
    return "".join(parts)
