"""Plot data of every figure family: plain dicts of numpy arrays and strings, no Bokeh, no Panel.

Every curve family dict has the same shape (see :func:`obstacle_vy0_data`); the status of each
point comes from :class:`rollover.domain.CriticalForce`, and stretches without a critical force are
given as ``bands`` (shaded and explained in the figures), never drawn as broken lines. Every note
text comes from :mod:`rollover.notes`.

This module holds no physics: every number comes from :class:`rollover.Scenario`,
:class:`rollover.Coach` and the model functions of :mod:`rollover`.
"""
from __future__ import annotations

import math
from collections import OrderedDict

import numpy as np

from rollover import CRITICAL, OUTSIDE_MODEL, STATUS_REASONS, Coach, from_kmh, paper, to_kmh
from rollover.geometry import static_stability_factor
from rollover.domain import VALUE_STATUSES
from rollover.notes import (HP_FAMILY_NOTE, coincidence_note, curve_note, events_note, no_v2_note, number,
                            obstacle_family_note, status_short, v2_at_body_height_note, v2_refused_note, variant_note)
from rollover.scenario import COACH_PARAMETERS
from rollover.rollover_180 import critical_velocity_180_solution, simulate_rollover
from rollover.trip_energy import trip_energies
from rollover.two_vehicle_impact import two_vehicle_zero_moment_force

__all__ = [
    "obstacle_vy0_data", "obstacle_hg_data", "two_vehicle_data", "two_vehicle_hp_data", "v2_vs_h_data",
    "motion_data", "critical_speed_data", "critical_speed_rows", "outcome_now", "verdict_data",
    "status_bands", "curve_notes", "coach_copy", "FAMILY_COLORS", "CURRENT_COLOR",
]

FAMILY_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd")
CURRENT_COLOR = "#111111"


def coach_copy(coach):
    """A new :class:`~rollover.Coach` with ``coach``'s values (not its name): what a background job computes
    with, so that later edits of the session's own coach do not reach it."""
    return Coach(**{k: v for k, v in coach.param.values().items() if k != "name"})


# ---- domain bands and notes ----------------------------------------------------------------------
def status_bands(dt, status):
    """Contiguous Δt stretches where ``status != CRITICAL``, as a list of dicts.

    Each band has ``x0``, ``x1`` [s] (boundaries half-way, on the log scale, between the last sample
    of one status and the first of the next; the sampled range's ends otherwise), ``status`` and
    ``reason`` (:data:`rollover.STATUS_REASONS`).

    >>> import numpy as np
    >>> bands = status_bands(np.array([1., 2., 4., 8.]), np.array([1, 1, 0, 2]))
    >>> [(round(b["x0"], 3), round(b["x1"], 3), b["status"]) for b in bands]
    [(1.0, 2.828, 1), (5.657, 8.0, 2)]
    """
    dt = np.asarray(dt, dtype=float)
    status = np.asarray(status, dtype=int)
    bands = []
    if dt.size == 0:
        return bands
    change = np.flatnonzero(np.diff(status)) + 1
    starts = np.concatenate(([0], change))
    ends = np.concatenate((change, [status.size]))
    for i0, i1 in zip(starts, ends):
        st = int(status[i0])
        if st == CRITICAL:
            continue
        x0 = dt[0] if i0 == 0 else math.sqrt(dt[i0 - 1] * dt[i0])
        x1 = dt[-1] if i1 == status.size else math.sqrt(dt[i1 - 1] * dt[i1])
        bands.append(dict(x0=float(x0), x1=float(x1), status=st, reason=STATUS_REASONS[st]))
    return bands


def curve_notes(label, dt, status):
    """One sentence per curve saying where it has no critical force and why (empty if everywhere)."""
    parts = [(b["x0"], b["x1"], status_short(b["status"])) for b in status_bands(dt, status)]
    if not parts:
        return None
    if len(parts) == 1 and not np.any(np.isin(np.asarray(status), VALUE_STATUSES)):
        return curve_note(label, parts, nowhere=status_short(status[0]))
    return curve_note(label, parts)


def _curve(key, label, solution, color, *, dash="solid", width=2.0, current=False, group=None, name=None,
           legend=None):
    """One curve of a family; ``legend``: (entry key, label) of the legend entry it shares with others
    (None: an entry of its own, labelled ``label``)."""
    return dict(key=key, label=label, name=name or label, k=np.asarray(solution.value, dtype=float),
                status=np.asarray(solution.status, dtype=np.int8), color=color, dash=dash, width=width,
                current=current, group=group, legend=legend)


def _vy0_family_legend():
    """The one legend entry of the paper's V_y0 family curves."""
    speeds = ", ".join(f"{v:g}" for v in paper.PAPER_VY0_FAMILY_KMH)
    return ("vy0_family", f"V_y0 = {speeds} km/h (the paper's)")


def _coincidence_note(dt, curves):
    """A note when the V_y0 family curves lie on top of each other (they would hide under the current one)."""
    family = [c for c in curves if c["key"].startswith("vy0_")]
    if len(family) < 2:
        return None
    k = np.array([c["k"] for c in family])
    ok = np.all(np.isfinite(k), axis=0)
    if not ok.any():
        return None
    spread = float(np.max((k[:, ok].max(axis=0) - k[:, ok].min(axis=0)) / np.abs(k[:, ok]).min(axis=0)))
    if spread < 0.01:
        return coincidence_note(len(family), spread)
    return None


def _family(title, y_label, dt, curves, highlight, lines=(), notes=(), x_label="collision duration Δt [s]",
            variant_note=None, short_title=None):
    current = next(c for c in curves if c["key"] == highlight)
    all_notes = ([variant_note] if variant_note else []) + list(notes)
    same = _coincidence_note(dt, curves)
    if same:
        all_notes.append(same)
    for c in curves:
        n = curve_notes(c["label"], dt, c["status"]) if c["label"] else None  # (no label: an unused slot)
        if n:
            all_notes.append(n)
    return dict(title=title, short_title=short_title or title, x_label=x_label, y_label=y_label,
                dt=np.asarray(dt, dtype=float), curves=list(curves), highlight=highlight, lines=list(lines),
                bands=status_bands(dt, current["status"]), notes=all_notes, variant_note=variant_note)


# ---- data per figure family ----------------------------------------------------------------------
def obstacle_vy0_data(scenario):
    """§2.1 k_G–Δt for the paper's V_y0 family plus the current V_y0 (eq 14, Figs 2–5).

    Returns a curve-family dict: ``title``, ``x_label``, ``y_label``, ``dt`` [s], ``curves`` (list of
    dicts with ``key``, ``label``, ``k`` (NaN where no critical force), ``status``, ``color``,
    ``dash``, ``width``, ``current``), ``highlight`` (key of the current curve, whose region above is
    "rollover" and whose no-force stretches are the ``bands``), ``lines`` (horizontal reference
    lines: ``key``, ``label``, ``y``, ``color``, ``dash``) and ``notes`` (sentences).
    """
    coach = scenario.coach
    dt = scenario.durations()
    curves = []
    for i, v in enumerate(paper.PAPER_VY0_FAMILY_KMH):
        curves.append(_curve(f"vy0_{v:g}", f"V_y0 = {v:g} km/h",
                             scenario.obstacle_curve(lateral_speed=float(from_kmh(v)), durations=dt),
                             FAMILY_COLORS[i], width=1.6, legend=_vy0_family_legend()))
    v_now = float(to_kmh(scenario.lateral_speed))
    curves.append(_curve("current", "current V_y0 (slider)", scenario.obstacle_curve(durations=dt),
                         CURRENT_COLOR, width=3.0, current=True))
    ssf = coach.ssf
    lines = [dict(key="tipping", label="static tipping k = T/(2H_g)", y=ssf, name=f"T/(2H_g) = {ssf:.3f}",
                  color="#555555", dash="dashed")]
    notes = [obstacle_family_note(coach)]
    return _family(f"§2.1 obstacle: critical k_G vs Δt, V_y0 family (Figs 2–5) and current V_y0 = {v_now:.1f} km/h, "
                   f"T/(2H_g) = {ssf:.3f}",
                   "critical force k_G = F_Tf/(m g) [-]", dt, curves, "current", lines, notes,
                   short_title="§2.1 obstacle: critical k_G vs Δt, V_y0 family (Figs 2–5) and the current V_y0")


def obstacle_hg_data(scenario):
    """§2.1 k_G–Δt for H_g −20 % / nominal / +20 % at the current V_y0 (Figs 6–8); same shape."""
    coach = scenario.coach
    dt = scenario.durations()
    v_now = float(to_kmh(scenario.lateral_speed))
    curves, lines = [], []
    colors = (FAMILY_COLORS[0], CURRENT_COLOR, FAMILY_COLORS[1])
    for factor, color in zip(paper.PAPER_HG_FAMILY_FACTORS, colors):
        hg = coach.cg_height * factor
        nominal = factor == 1.0
        key = "current" if nominal else f"hg_{factor:g}"
        pct = "nominal" if nominal else f"{(factor - 1) * 100:+.0f} %"
        curves.append(_curve(key, f"H_g {pct}" if not nominal else "nominal H_g (slider)",
                             scenario.obstacle_curve(cg_height=hg, durations=dt), color,
                             width=3.0 if nominal else 1.6, current=nominal, name=f"H_g = {hg:.4g} m ({pct})"))
        ssf = float(static_stability_factor(coach.track, hg))
        lines.append(dict(key=f"tipping_{factor:g}", label=f"T/(2H_g), H_g {pct}", name=f"T/(2H_g) = {ssf:.3f} ({pct})",
                          y=ssf, color=color, dash="dashed" if nominal else "dotted",
                          legend=("tipping", "static tipping T/(2H_g) of each H_g")))
    hgs = " / ".join(f"{coach.cg_height * f:.4g}" for f in paper.PAPER_HG_FAMILY_FACTORS)
    return _family(f"§2.1 obstacle: H_g family (−20 % / nominal / +20 %: {hgs} m) at V_y0 = {v_now:.1f} km/h (Figs 6–8)",
                   "critical force k_G = F_Tf/(m g) [-]", dt, curves, "current", lines,
                   short_title="§2.1 obstacle: H_g −20 % / nominal / +20 % at the current V_y0 (Figs 6–8)")


def two_vehicle_data(scenario, component):
    """§2.2 k_Gy (component "y", k_Gz = 0) or k_Gz ("z", k_Gy = 0) against Δt for the V_y0 family plus
    the current V_y0, for the scenario's variant (Figs 10–17); same shape as :func:`obstacle_vy0_data`."""
    dt = scenario.durations()
    sym = "k_Gy" if component == "y" else "k_Gz"
    other = "k_Gz" if component == "y" else "k_Gy"
    curves = []
    for i, v in enumerate(paper.PAPER_VY0_FAMILY_KMH):
        curves.append(_curve(f"vy0_{v:g}", f"V_y0 = {v:g} km/h",
                             scenario.two_vehicle_curve(component, lateral_speed=float(from_kmh(v)), durations=dt),
                             FAMILY_COLORS[i], width=1.6, legend=_vy0_family_legend()))
    v_now = float(to_kmh(scenario.lateral_speed))
    curves.append(_curve("current", "current V_y0 (slider)", scenario.two_vehicle_curve(component, durations=dt),
                         CURRENT_COLOR, width=3.0, current=True))
    figs = "Figs 14–17" if component == "y" else "Figs 10–13"
    force = "F_Ty" if component == "y" else "F_Tz"
    zero = two_vehicle_zero_moment_force(component, track=scenario.coach.track,
                                         impact_height=scenario.coach.impact_height)
    formula = "T/(2H_p)" if component == "y" else "½"
    lines = [dict(key="zero_moment", label=f"zero roll moment {sym} = {formula}", y=zero,
                  name=f"{sym} = {formula} = {zero:.3f}", color="#555555", dash="dashed")]
    return _family(f"§2.2 two vehicles: critical {sym} ({other} = 0) vs Δt, V_y0 family ({figs}) and current "
                   f"V_y0 = {v_now:.1f} km/h, {scenario.variant}", f"critical force {sym} = {force}/(m g) [-]", dt, curves,
                   "current", lines, variant_note=variant_note(scenario),
                   short_title=f"§2.2 two vehicles: critical {sym} ({other} = 0) vs Δt, V_y0 family ({figs}), "
                               f"{scenario.variant}")


def two_vehicle_hp_data(scenario):
    """§2.2 k_Gy (solid) and k_Gz (dashed) for H_p = 0.6/0.8/1.0 m plus the current H_p, at the current
    V_y0 (Figs 18–20). The highlighted curve is k_Gy at the current H_p."""
    dt = scenario.durations()
    v_now = float(to_kmh(scenario.lateral_speed))
    hp_now = scenario.coach.impact_height
    curves = []
    entries = [(hp, FAMILY_COLORS[i], False) for i, hp in enumerate(paper.PAPER_HP_FAMILY)]
    entries.append((hp_now, CURRENT_COLOR, True))
    for hp, color, current in entries:
        tag = "current" if current else f"hp_{hp:g}"
        name = "current H_p (slider)" if current else f"H_p = {hp:g} m"
        for comp, dash in (("y", "solid"), ("z", "dashed")):
            sol = scenario.two_vehicle_curve(comp, impact_height=hp, durations=dt)
            key = tag if comp == "y" else f"{tag}_z"
            curves.append(_curve(key, f"k_G{comp}, {name}", sol, color, dash=dash,
                                 width=3.0 if current else 1.6, current=current, group=tag,
                                 name=f"k_G{comp}, H_p = {hp:.3g} m",
                                 legend=(tag, f"{name}: k_Gy solid, k_Gz dashed")))
    notes = [HP_FAMILY_NOTE]
    return _family(f"§2.2 two vehicles: H_p family 0.6/0.8/1.0 m and current H_p = {hp_now:.3g} m at "
                   f"V_y0 = {v_now:.1f} km/h (Figs 18–20), {scenario.variant}",
                   "critical force k_Gy (solid), k_Gz (dashed) [-]", dt, curves, "current", notes=notes,
                   variant_note=variant_note(scenario),
                   short_title=f"§2.2 two vehicles: H_p family 0.6/0.8/1.0 m and the current H_p at the current V_y0 "
                               f"(Figs 18–20), {scenario.variant}")


def v2_vs_h_data(scenario, n=36):
    """§3.2 V2 [km/h] against body height H [m] for the current coach.

    Returns ``h`` [m], ``v2_kmh`` (NaN where no 180° rollover is possible), ``bands`` (H stretches
    without V2, with reasons), ``current_h``, ``current_v2_kmh``, ``lines`` (CVS, the paper's printed
    V2 and the current V_y0, in km/h) and ``notes``.
    """
    c = scenario.coach
    v_now = float(to_kmh(scenario.lateral_speed))
    out = dict(title="§3.2 critical speed for a 180° rollover V2 vs body height H",
               x_label="body height H [m]", y_label="V2 [km/h]",
               h=np.array([]), v2_kmh=np.array([]), bands=[], current_h=c.body_height, current_v2_kmh=float("nan"),
               lines=[], notes=[])
    try:
        cvs = float(to_kmh(scenario.critical_speeds()["CVS"]))
    except ValueError as exc:
        out["notes"].append(str(exc))
        cvs = float("nan")
    out["lines"] = [dict(key="cvs", label=f"CVS (90°) = {number(cvs)} km/h", y=cvs, color="#2ca02c", dash="dashed"),
                    dict(key="paper", label=f"paper's Table 2 V2 = {paper.TABLE2_KMH['V2']:g} km/h (H ≈ 2.37 m with the printed rule)",
                         y=paper.TABLE2_KMH["V2"], color="#d62728", dash="dotted"),
                    dict(key="vy0", label=f"current V_y0 = {v_now:.1f} km/h", y=v_now, color=CURRENT_COLOR,
                         dash="dotdash")]
    h = np.linspace(max(c.cg_height * 1.02, c.cg_height + 0.05), max(5.0, c.body_height), n)
    kw = dict(roll_inertia=c.effective_roll_inertia, mass=c.mass, g=c.g, trip_height=c.trip_height)

    def solve(body_height):
        """(V2 [km/h] or NaN, reason) at one body height."""
        try:
            sol = critical_velocity_180_solution(c.track, c.cg_height, float(body_height), threshold=False, **kw)
        except ValueError as exc:
            return float("nan"), str(exc)
        value = float(sol.value)
        return (float(to_kmh(value)) if np.isfinite(value) else float("nan")), sol.reason

    try:  # every H in one call of the array V2 (which picks the vectorised chain or the scalar search)
        sol = critical_velocity_180_solution(c.track, c.cg_height, h, **kw)
    except ValueError:  # an H the model refuses (e.g. the inertia bound at a low H): one by one, each with its reason
        solved = [solve(hh) for hh in h]
    else:
        solved = [(float(to_kmh(v)) if np.isfinite(v) else float("nan"), str(r))
                  for v, r in zip(np.asarray(sol.value, dtype=float), sol.reason)]
    v2 = np.array([v for v, _ in solved])
    out["h"], out["v2_kmh"] = h, v2
    missing = ~np.isfinite(v2)
    change = np.flatnonzero(np.diff(missing.astype(int))) + 1
    for i0, i1 in zip(np.concatenate(([0], change)), np.concatenate((change, [n]))):
        if not missing[i0]:
            continue
        x0 = h[0] if i0 == 0 else 0.5 * (h[i0 - 1] + h[i0])
        x1 = h[-1] if i1 == n else 0.5 * (h[i1 - 1] + h[i1])
        why = solved[i0][1] or "no 180° rollover is possible at any speed"
        out["bands"].append(dict(x0=float(x0), x1=float(x1), status=OUTSIDE_MODEL, reason=why))
        out["notes"].append(no_v2_note(x0, x1, why))
    try:
        sol = critical_velocity_180_solution(c.track, c.cg_height, c.body_height, threshold=False, **kw)
    except ValueError as exc:
        out["notes"].insert(0, v2_refused_note(c.body_height, exc))
    else:
        v2_now = float(sol.value)
        out["current_v2_kmh"] = float(to_kmh(v2_now)) if np.isfinite(v2_now) else float("nan")
        out["notes"].insert(0, v2_at_body_height_note(c.body_height, out["current_v2_kmh"], sol.reason))
    return out


def motion_data(scenario, max_frames=240):
    """§3.2 the coach's cross-section through the roll at the current V_y0 (frames for an animation).

    Returns ``available`` (False, with ``reason``, where §3.2 cannot run with these parameters), and
    per frame ``t`` [s], ``roll_deg`` [°], ``cg_y``, ``cg_z`` [m], ``phase`` (str),
    ``poly_y``/``poly_z`` (list of arrays, the body outline [m]); plus ``trip_point`` ((y, z) of the
    pivot A [m]), ``events`` (list of str), ``outcome`` (str), ``title`` and ``notes``.
    """
    out = dict(title="§3.2 motion", available=False, t=np.array([]), roll_deg=np.array([]),
               cg_y=np.array([]), cg_z=np.array([]), phase=[], poly_y=[], poly_z=[], events=[], outcome=None,
               trip_point=(0.0, 0.0), reason=None, notes=[])
    try:
        scenario.coach.check()
        res = simulate_rollover(scenario.coach, scenario.lateral_speed)
    except ValueError as exc:
        out.update(reason=str(exc), notes=[str(exc)])
        return out
    idx = np.unique(np.linspace(0, res.t.size - 1, min(max_frames, res.t.size)).round().astype(int))
    polygons = [np.asarray(res.body_polygon(int(i)), dtype=float) for i in idx]
    v = float(to_kmh(scenario.lateral_speed))
    out.update(available=True, t=res.t[idx], roll_deg=np.degrees(res.roll_angle[idx]), cg_y=res.cg_y[idx],
               cg_z=res.cg_z[idx], phase=[str(res.phase[i]) for i in idx], poly_y=[p[:, 0] for p in polygons],
               poly_z=[p[:, 1] for p in polygons], outcome=str(res.outcome), events=[str(e) for e in res.events],
               trip_point=tuple(float(x) for x in res.trip_point),
               title=f"§3.2 motion at V_y0 = {v:.1f} km/h: {res.outcome}")
    out["notes"] = [events_note(out["events"])] if out["events"] else []
    return out


#: How many sets of coach values (and V_y0s) :func:`critical_speed_rows` / :func:`outcome_now` remember per process.
RESULT_CACHE_SIZE = 64
_rows_cache = OrderedDict()  # coach values -> rows of Scenario.critical_speed_table()
_outcome_cache = OrderedDict()  # (coach values, V_y0 [m/s]) -> Outcome


def _remember(cache, key, make):
    try:
        cache.move_to_end(key)
        return cache[key]
    except KeyError:
        value = cache[key] = make()
        if len(cache) > RESULT_CACHE_SIZE:
            cache.popitem(last=False)
        return value
    except TypeError:  # a value that cannot be a key (never for a checked coach): no memo
        return make()


def _coach_key(coach):
    return (type(coach),) + tuple(getattr(coach, k) for k in COACH_PARAMETERS)


def critical_speed_rows(scenario):
    """:meth:`Scenario.critical_speed_table`, worked out once per set of coach values in this process.

    The table depends on the coach alone: a V_y0 step reuses it, the verdict and the table share it,
    and a new session with the paper coach does not run the V2 search again. The rows are shared:
    read them, never change them. A ``ValueError`` (values the model refuses) is raised each time, not kept.
    """
    return _remember(_rows_cache, _coach_key(scenario.coach), scenario.critical_speed_table)


def outcome_now(scenario, rows=None):
    """:meth:`Scenario.outcome` at the scenario's V_y0, once per (coach values, V_y0) in this process
    (the verdict and the table show the same one)."""
    rows = critical_speed_rows(scenario) if rows is None else rows
    return _remember(_outcome_cache, (_coach_key(scenario.coach), float(scenario.lateral_speed)),
                     lambda: scenario.outcome(rows=rows))


def critical_speed_data(scenario):
    """The critical-speed table (rows of :meth:`Scenario.critical_speed_table`) and the outcome at V_y0.

    Returns ``rows`` (list of dicts, shared: see :func:`critical_speed_rows`), ``outcome`` (a
    :class:`rollover.scenario.Outcome`, or None), ``lateral_speed_kmh`` and ``error`` (None, or why the
    table cannot be computed).
    """
    out = dict(rows=[], outcome=None, lateral_speed_kmh=float(to_kmh(scenario.lateral_speed)), error=None)
    try:
        out["rows"] = critical_speed_rows(scenario)
        out["outcome"] = outcome_now(scenario, out["rows"])
    except ValueError as exc:
        out["error"] = str(exc)
    return out


def verdict_data(scenario, rows=None):
    """What the first screen's verdict says (:func:`dashboards.tables.verdict_html`'s arguments).

    Returns ``lateral_speed_kmh``, ``outcome`` (:attr:`rollover.scenario.Outcome.outcome`, None on
    an error), ``cvs_kmh``, ``v2_kmh`` (NaN where not computed), ``top_kmh`` (the top of V_y0's
    range), ``energies`` (:func:`rollover.trip_energy.trip_energies` at V_y0; absent on an error) and
    ``error`` (None, or why there is no verdict). ``rows`` may pass an already computed
    :meth:`Scenario.critical_speed_table` (by default :func:`critical_speed_rows`).
    """
    out = dict(lateral_speed_kmh=float(to_kmh(scenario.lateral_speed)), outcome=None, cvs_kmh=math.nan,
               v2_kmh=math.nan, top_kmh=float(to_kmh(scenario.param.lateral_speed.bounds[1])), error=None)
    try:
        if rows is None:
            rows = critical_speed_rows(scenario)
            out["outcome"] = outcome_now(scenario, rows).outcome
        else:
            out["outcome"] = scenario.outcome(rows=rows).outcome
    except (ValueError, TypeError) as exc:
        out["error"] = str(exc)
        return out
    kmh = {r["key"]: r["speed_km_h"] for r in rows}
    out.update(cvs_kmh=kmh["CVS"], v2_kmh=kmh.get("V2", math.nan),
               energies=trip_energies(scenario.coach, scenario.lateral_speed))
    return out


def tilt_data(scenario, n=60):
    """The sprung coach on the tilt table (:mod:`rollover.tilt_table`): wheel loads [kN] and body roll [°]
    against the platform angle β [°] up to the lift-off, with the lift-off, the rigid atan(SSF) and the
    required tilt angles [°] as lines."""
    from rollover.standards import TILT_REQUIREMENTS
    from rollover.tilt_table import tilt_equilibrium
    from rollover.notes import compliant_cvs_note, tilt_summary

    c = scenario.coach
    t = c.tilt_table_threshold()
    rigid, sprung = math.degrees(t.rigid_angle), math.degrees(t.lift_off_angle)
    end = t.lift_off_angle if t.status == "ok" else t.rigid_angle
    state = tilt_equilibrium(np.linspace(0.0, end, n), **c.tilt_kwargs())
    required = sorted({r.angle_deg for r in TILT_REQUIREMENTS})
    lines = [dict(key="sprung", label=f"upper wheels lift: {number(sprung, 1)}°", x=sprung, color=CURRENT_COLOR,
                  dash="solid"),
             dict(key="rigid", label=f"rigid body, atan(SSF): {number(rigid, 1)}°", x=rigid, color="#7f7f7f",
                  dash="dashed")]
    lines += [dict(key=f"required_{a:g}", label=f"required {a:g}°", x=a, color="#d62728", dash="dotted")
              for a in required]
    return dict(title="Tilt table: wheel loads and body roll on springs and tyres (our extension)",
                x_label="platform tilt β [°]", y_label="wheel load [kN]", y2_label="body roll [°]",
                beta_deg=np.degrees(state.tilt_angle), lower_kn=state.lower_load / 1e3, upper_kn=state.upper_load / 1e3,
                body_roll_deg=np.degrees(state.body_roll), total_roll_deg=np.degrees(state.total_roll),
                lines=lines, rigid_deg=rigid, sprung_deg=sprung, status=t.status,
                notes=[n for n in (tilt_summary(rigid, sprung, t.reason),
                                   compliant_cvs_note(float(to_kmh(c.critical_sliding_velocity())),
                                                      float(to_kmh(c.compliant_critical_sliding_velocity())),
                                                      t.effective_track)) if n])
