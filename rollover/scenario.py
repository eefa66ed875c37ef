"""A scenario: a :class:`~rollover.coach.Coach` plus the impact and speed settings, and its results.

:class:`Scenario` is the state a dashboard, a notebook or a report holds. Its methods only call the
pure model functions with the coach's parameters; they add no physics.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import param

from . import paper
from .coach import Coach
from .critical_speed import K1_CORRECTED, K1_UNIFORM, critical_sliding_velocity
from .obstacle_impact import obstacle_critical_force_solution, obstacle_min_duration
from .two_vehicle_impact import VARIANTS, two_vehicle_critical_force_solution

__all__ = ["Scenario", "Outcome", "KMH", "to_kmh", "from_kmh"]

#: 1 km/h in m/s.
KMH = 1.0 / 3.6


def to_kmh(speed):
    """m/s -> km/h (the only place the model layer converts, for tables and labels)."""
    return np.asarray(speed, dtype=float) * 3.6 + 0.0


def from_kmh(speed):
    """km/h -> m/s."""
    return np.asarray(speed, dtype=float) / 3.6 + 0.0


@dataclass(frozen=True)
class Outcome:
    """What the coach does at the scenario's V_y0, in the words every view uses.

    Attributes
    ----------
    outcome : str
        "stays upright", "on its side (90°)", "on its roof (180°)", or "rolls at least 90°" when the
        §3.2 model cannot tell.
    summary : str
        One line for a page: the outcome with the thresholds in brackets.
    source : str
        "§3.2 simulation" or "CVS/V2 thresholds".
    """

    outcome: str
    summary: str
    source: str


class Scenario(param.Parameterized):
    """A coach and an impact scenario, with the derived curves and critical-speed table.

    Examples
    --------
    >>> s = Scenario()
    >>> [row["name"] for row in s.critical_speed_table()][:3]
    ['CVS (current inertia)', 'CVS1 (k1 = 1/3)', 'CVS2 (k1 = 0.404)']
    """

    coach = param.ClassSelector(class_=Coach, default=None, instantiate=True,
                                doc="The vehicle; Coach.paper() by default.")
    lateral_speed = param.Number(15.0 * KMH, bounds=(0.0, 60.0 * KMH), label="V_y0 [m/s]",
                                 doc="Lateral speed of the coach at the start of the impact V_y0 [m/s].")
    friction = param.Number(0.0, bounds=(0.0, 1.5), label="k_f [-]",
                            doc="Ground friction coefficient during a two-vehicle impact, F_Tf/(m g) [-].")
    variant = param.Selector(default="printed", objects=list(VARIANTS), label="§2.2 energy balance",
                             doc="Energy balance of §2.2: eq (24) as printed, energy-consistent, rigid pivot.")
    duration_min = param.Number(1e-3, bounds=(1e-5, 10.0), label="Δt min [s]")
    duration_max = param.Number(1.0, bounds=(1e-4, 100.0), label="Δt max [s]")
    n_durations = param.Integer(400, bounds=(10, 20000), label="Δt samples")

    def __init__(self, **params):
        if params.get("coach") is None:
            params["coach"] = Coach.paper()
        super().__init__(**params)

    # ---- sampling ---------------------------------------------------------------------------
    def durations(self):
        """Log-spaced collision durations Δt [s] between ``duration_min`` and ``duration_max`` (read-only)."""
        key = (self.duration_min, self.duration_max, self.n_durations)
        cached = getattr(self, "_durations_cache", None)
        if cached is None or cached[0] != key:
            lo, hi = sorted(key[:2])
            dt = np.geomspace(lo, hi, self.n_durations)
            dt.flags.writeable = False  # shared between calls: callers must not modify it in place
            self._durations_cache = cached = (key, dt)
        return cached[1]

    # ---- §2.1 -----------------------------------------------------------------------------
    def obstacle_curve(self, lateral_speed=None, cg_height=None, durations=None):
        """k_G–Δt of eq (14) as a :class:`~rollover.domain.CriticalForce` (§2.1).

        ``lateral_speed`` [m/s] and ``cg_height`` [m] override the scenario's for family curves; pass a
        column (shape ``(n, 1)``) to get a whole family in one call, one row per member.
        """
        kw = self.coach.model_kwargs()
        if cg_height is not None:
            kw["cg_height"] = cg_height
        dt = self.durations() if durations is None else durations
        v = self.lateral_speed if lateral_speed is None else lateral_speed
        return obstacle_critical_force_solution(dt, v, **kw)

    def obstacle_min_duration(self, lateral_speed=None, cg_height=None):
        """Shortest Δt [s] with a real root of eq (14) (0 while V_y0 <= CVS)."""
        kw = self.coach.model_kwargs()
        if cg_height is not None:
            kw["cg_height"] = cg_height
        v = self.lateral_speed if lateral_speed is None else lateral_speed
        return float(obstacle_min_duration(v, **kw))

    # ---- §2.2 -----------------------------------------------------------------------------
    def two_vehicle_curve(self, component, lateral_speed=None, impact_height=None, variant=None,
                          durations=None):
        """k_Gy (component "y") or k_Gz ("z") against Δt as a CriticalForce (§2.2).

        ``lateral_speed`` [m/s] and ``impact_height`` [m] may be columns (shape ``(n, 1)``) for a family.
        """
        kw = self.coach.model_kwargs()
        dt = self.durations() if durations is None else durations
        return two_vehicle_critical_force_solution(
            dt, self.lateral_speed if lateral_speed is None else lateral_speed,
            component=component,
            impact_height=self.coach.impact_height if impact_height is None else impact_height,
            friction=self.friction, variant=self.variant if variant is None else variant, **kw)

    # ---- §3 -------------------------------------------------------------------------------
    def critical_speeds(self):
        """CVS, CVS1, CVS2 [m/s] for the coach (its trip height and g included)."""
        c = self.coach
        geo = dict(track=c.track, cg_height=c.cg_height, trip_height=c.trip_height, g=c.g)
        return {
            "CVS": float(critical_sliding_velocity(roll_inertia=c.effective_roll_inertia, mass=c.mass, **geo)),
            "CVS1": float(critical_sliding_velocity(k1=K1_UNIFORM, **geo)),
            "CVS2": float(critical_sliding_velocity(k1=K1_CORRECTED, **geo)),
        }

    def critical_speed_table(self):
        """Rows of the critical-speed table: ours in m/s and km/h beside the paper's printed value.

        Each row is a dict with keys ``name``, ``equation``, ``speed_m_s``, ``speed_km_h``,
        ``paper_km_h`` (None where the paper prints nothing), ``paper_reproduction`` (what the slip
        formula gives for these parameters, or None) and ``explanation``.
        """
        c = self.coach
        speeds = self.critical_speeds()
        inertia = (f"I_xx from k1 = {c.k1:g}" if c.inertia_source == "k1"
                   else f"measured I_xx = {c.roll_inertia:g} kg m² (effective k1 = {c.effective_k1:.3f})")
        rows = [dict(name="CVS (current inertia)", equation="(28)" if c.inertia_source == "measured" else "(29)",
                     key="CVS", paper_km_h=None, paper_reproduction=None,
                     explanation=f"90° rollover with {inertia}; the paper prints no value for it.")]
        for key, k1, eq in (("CVS1", "1/3", "(30)"), ("CVS2", "0.404", "(31)")):
            slip = float(paper.table2_slip_value(paper.TABLE2_SLIP_CONSTANTS[key], c.track, c.cg_height, c.g))
            rows.append(dict(
                name=f"{key} (k1 = {k1})", equation=eq, key=key, paper_km_h=paper.TABLE2_KMH[key],
                paper_reproduction=slip,
                explanation=(f"Table 2 prints {paper.TABLE2_KMH[key]:g}; eq {eq} gives "
                             f"{to_kmh(speeds[key]):.2f} km/h. The printed number is eq {eq} evaluated "
                             f"without the outer square root and with '- 1' after the product "
                             f"(c = {paper.TABLE2_SLIP_CONSTANTS[key]:g}), which gives {slip:.4f} here.")))
        v2_row = self._v2_row()
        if v2_row is not None:
            speeds["V2"] = v2_row.pop("_value")
            rows.append(v2_row)
        for row in rows:
            value = speeds[row["key"]]
            row["speed_m_s"] = value
            row["speed_km_h"] = float(to_kmh(value))
        return rows

    def outcome(self, rows=None):
        """What the coach does at ``lateral_speed``: the §3.2 simulation's outcome, thresholds as context.

        ``rows`` may pass an already computed :meth:`critical_speed_table` to avoid recomputing it.

        Returns
        -------
        Outcome
        """
        rows = self.critical_speed_table() if rows is None else rows
        kmh = {r["key"]: r["speed_km_h"] for r in rows}
        bracket = f"CVS = {kmh['CVS']:.2f} km/h" + (
            f", V2 = {kmh['V2']:.2f} km/h" if math.isfinite(kmh.get("V2", math.nan)) else "")
        try:
            from .rollover_180 import simulate_rollover
        except ImportError:  # §3.2 not available in this build
            simulate_rollover = None
        if simulate_rollover is not None:
            try:
                result = str(simulate_rollover(self.coach, self.lateral_speed).outcome)
            except ValueError:  # parameters §3.2 cannot run with (e.g. H <= H_g): fall back to thresholds
                pass
            else:
                return Outcome(result, f"{result} ({bracket}; §3.2 simulation)", "§3.2 simulation")
        speed = float(to_kmh(self.lateral_speed))
        v2 = kmh.get("V2", math.nan)
        if speed < kmh["CVS"]:
            result = "stays upright"
        elif not math.isfinite(v2):
            result = "rolls at least 90°"
        else:
            result = "on its side (90°)" if speed < v2 else "on its roof (180°)"
        return Outcome(result, f"{result} ({bracket})", "CVS/V2 thresholds")

    def _v2_row(self):
        try:
            from .rollover_180 import critical_velocity_180_solution
        except ImportError:  # §3.2 not available in this build
            return None
        c = self.coach
        try:
            sol = critical_velocity_180_solution(c.track, c.cg_height, c.body_height,
                                                 roll_inertia=c.effective_roll_inertia, mass=c.mass, g=c.g,
                                                 trip_height=c.trip_height)
        except ValueError as exc:  # e.g. body_height <= cg_height: the §3.1 rows stay valid
            return dict(name="V2 (180°)", equation="(32)–(46)", key="V2", paper_km_h=paper.TABLE2_KMH["V2"],
                        paper_reproduction=None, _value=math.nan,
                        explanation=f"Not computed for these parameters: {exc}.")
        return dict(name="V2 (180°)", equation="(32)–(46)", key="V2", paper_km_h=paper.TABLE2_KMH["V2"],
                    paper_reproduction=None, _value=float(sol.value),
                    explanation=(f"Table 2 prints {paper.TABLE2_KMH['V2']:g} km/h; not reproducible from "
                                 f"eqs (32)–(46) for any plausible body height. Ours uses H = "
                                 f"{c.body_height:g} m. {sol.reason}"))
