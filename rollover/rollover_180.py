r"""§3.2 of the paper: the 180° tripped rollover — critical velocity V2 and the motion behind it.

A coach sliding sideways at V trips on its outer wheel contact A (or a curb edge of height h). The
model follows the rigid cross-section (a rectangle of width T and height H, CG at H_g) through its
phases, each with the paper's equation and, where the printed text is wrong, the consistent form (⚑):

1. **Trip** at A: angular momentum about A is conserved, I_D ω2 = m V H_g (eq 32),
   I_D = I_xx + m R1², R1 = √(T²/4 + H_g²), θ10 = atan(2H_g/T).
2. **Pivot about A**: I_D θ'' = −m g R1 cos θ (eq 35); energy gives ω(θ) in closed form (eq 34);
   the CG velocity is eqs (37)/(40), V_y = ω R1 sin θ, V_z = ω R1 cos θ.
   ⚑ eq (33) swaps V_y and V_z at θ10.
3. **Contact**: N = m (a_z + g), a_z from eq (41). With eq (34), N/(m g) is a quadratic in sin θ,

   .. math:: \frac{N}{m g} = 3\kappa s^2 - \left(\frac{R\,E}{g}\right) s + 1 - \kappa,
             \qquad s = \sin\theta,\ \kappa = \frac{m R^2}{I_{xx} + m R^2},\
             E = \omega^2 + \frac{2 g R \sin\theta}{I_{xx}/m + R^2},

   so lift-off is algebraic. ⚑ The vehicle leaves the ground when N < 0, i.e. a_z < −g (the paper
   says "a_z > −g; that is, N < 0", a sign slip).
4. **Flight** (eq 42): the CG on a parabola, ω constant, until the first corner touches the ground
   (the roof corner B in the paper's scenario; any corner, after any number of turns, is detected).
5. **No lift-off**: the coach pivots about A until its side lands (roll 90°); that landing is the
   impact at B. Then L_B = ω (I_xx + m (T²/4 − (H_g − h)(H − H_g))), which is ≤ 0 for tall bodies:
   the side landing alone can then never start a roll over B. (With lift-off such a coach still
   reaches its roof after a flight; ``lift_off=False`` holds the pivot and then V2 = inf.)
6. **Plastic impact** at the landing corner P: ⚑ eqs (43)+(44) as typeset do not conserve angular
   momentum about B; we use that conservation directly,
   (I_xx + m R_P²) ω_p2 = I_xx ω + m [(r_CG − r_P) × v_CG], R2 = √(T²/4 + (H − H_g)²) for P = B.
7. **Criterion** (46): ½ (I_xx + m R2²) ω_p2² ≥ m g R2 (1 − sin θ_p), θ_p the angle of B→CG above
   the horizontal at impact (if the CG is already past B's vertical, any forward ω_p2 rolls it on).

V2 is the smallest lateral speed above CVS (eq 28) for which (7) holds at the first roof-corner
impact. :func:`simulate_rollover` follows the same phases and the impacts after it (rocking on a face,
the roof landing: a face that lands is an impact at its far corner, Housner's rule [2]) until the
body rests on a face, and returns time series for an animation. Its outcome is the rollover gone
through (largest roll < 90°, 90°–180°, ≥ 180°), so it changes exactly at CVS and at V2.

Releasing a hinged pivot where N = 0 leaves the pivot corner accelerating *down* (−g κ cos²θ): in a
band of speeds below V2 the released wheel sinks into the ground before the rotation lifts it. The
paper's flight is kept, the sunk corner ignored until it re-emerges, and the depth flagged.

Two implementations
    ``"analytic"`` (used by the app): closed-form ω(θ), algebraic lift-off, exact parabola with a
    safe-step search for the first contact, and Jacobi elliptic functions for θ(t) in the pivots.
    ``"ode"`` (cross-check): :func:`scipy.integrate.solve_ivp` with events for every phase.
    The impact algebra (angular-momentum conservation) is shared and checked by hand in the tests.

Curb convention (``trip_height`` h): the pivot is the curb edge; H_g → H_g − h in the lever arm, R1
and the parallel-axis term of I_D, H → H − h for the roof corner, the landing plane is at the curb
level, and I_xx about the CG is unchanged. R2 does not change (it only involves H − H_g).

Table 2 prints V2 = 100.368 km/h (:data:`PAPER_V2_KMH`). The paper gives no body height; no plausible
H reproduces that number with eqs (32)–(46) (see ``docs/rollover_180.md``).

References
----------
.. [1] Wu, X.; Wang, Z.; Chen, S. Critical Impact Force and Rollover Velocity of Coach Tripped
   Rollover. Symmetry 2024, 16, 543, §3.2, eqs (32)–(46) and Table 2.
.. [2] Housner, G.W. The behavior of inverted pendulum structures during earthquakes. Bull. Seism.
   Soc. Am. 1963, 53, 403–417 (rocking of a rigid block on its corners: the face-impact rule).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar
from scipy.special import ellipj, ellipk, ellipkinc

from ._validation import check_choice, check_finite, check_nonnegative, check_positive, scalar_or_array
from .critical_speed import STANDARD_GRAVITY, critical_sliding_velocity

__all__ = [
    "PAPER_V2_KMH",
    "OUTCOMES", "OUTCOME_UPRIGHT", "OUTCOME_SIDE", "OUTCOME_ROOF",
    "PHASES", "PHASE_PIVOT", "PHASE_FLIGHT", "PHASE_ROOF_PIVOT", "PHASE_REST",
    "CORNERS",
    "V2_FOUND", "V2_IMPOSSIBLE", "V2_NOT_FOUND", "V2_STATUS_REASONS",
    "V2Solution", "RolloverEvent", "RolloverResult",
    "critical_velocity_180", "critical_velocity_180_solution", "simulate_rollover",
    "side_landing_angular_momentum_factor",
    "trip_velocity_components", "trip_velocity_components_printed",
    "normal_force_ratio", "lifts_off", "lifts_off_printed",
    "roof_corner_impact", "roof_corner_impact_printed", "rollover_margin",
    "body_height_for_v2", "paper_findings",
]

#: Table 2's printed V2 [km/h]. Not reproducible from eqs (32)–(46) for any plausible body height.
PAPER_V2_KMH = 100.368

OUTCOME_UPRIGHT = "stays upright"
OUTCOME_SIDE = "on its side (90°)"
OUTCOME_ROOF = "on its roof (180°)"
#: The three outcomes :func:`simulate_rollover` reports.
OUTCOMES = (OUTCOME_UPRIGHT, OUTCOME_SIDE, OUTCOME_ROOF)

PHASE_PIVOT = "pivot"
PHASE_FLIGHT = "flight"
PHASE_ROOF_PIVOT = "pivot-on-roof-corner"
PHASE_REST = "at rest"
#: The phase labels of :attr:`RolloverResult.phase`.
PHASES = (PHASE_PIVOT, PHASE_FLIGHT, PHASE_ROOF_PIVOT, PHASE_REST)

#: Corners of the cross-section in roll order: A the tripped wheel (bottom, leading side), B the roof
#: corner above it (the paper's B), D the other roof corner, C the other wheel.
CORNERS = ("A", "B", "D", "C")
_FACES = ("wheels", "side (A–B)", "roof (B–D)", "other side (D–C)")

#: V2 exists (finite).
V2_FOUND = 0
#: No 180° rollover at any speed in this model variant (only with ``lift_off=False``: the side
#: landing's angular momentum about B is ≤ 0).
V2_IMPOSSIBLE = 1
#: No 180° rollover found below the search limit.
V2_NOT_FOUND = 2
V2_STATUS_REASONS = {
    V2_FOUND: "V2 exists",
    V2_IMPOSSIBLE: "no 180° rollover at any speed: the angular momentum about the roof corner B at the "
                   "side landing is <= 0",
    V2_NOT_FOUND: "no 180° rollover below the search limit",
}

_HALF_PI = 0.5 * math.pi
_TOL_N = 1e-12  # N/(m g) below -_TOL_N counts as "pulling": lift-off
_MAX_IMPACTS = 24


# =============================================================================================
# Geometry
# =============================================================================================
class _Body:
    """The cross-section in the pivot frame: z = 0 is the pivot (curb) level, heights per unit mass.

    Body-frame corner vectors relative to the CG (u lateral toward the tripped side, w up), in the
    order of :data:`CORNERS`. With a curb the rectangle used for contacts spans from the pivot level
    (H_g − h below the CG) to the roof (H − H_g above it): the issue's H → H − h convention.
    """

    __slots__ = ("T", "hg", "H", "ht", "a", "c", "k2", "g", "m", "inertia", "u", "w", "R", "ip",
                 "delta", "face_h", "R1", "R2")

    def __init__(self, track, cg_height, body_height, roll_inertia, mass, g, trip_height):
        self.T, self.hg, self.H, self.ht = float(track), float(cg_height), float(body_height), float(trip_height)
        self.a = self.hg - self.ht            # CG above the pivot plane
        self.c = self.H - self.hg             # roof above the CG
        self.m, self.inertia, self.g = float(mass), float(roll_inertia), float(g)
        self.k2 = self.inertia / self.m       # I_xx / m [m²]
        half = 0.5 * self.T
        self.u = (half, half, -half, -half)
        self.w = (-self.a, self.c, self.c, -self.a)
        self.R = tuple(math.hypot(u, w) for u, w in zip(self.u, self.w))
        self.ip = tuple(self.k2 + r * r for r in self.R)           # I_P / m about each corner
        self.delta = tuple(math.atan2(-w, u) for u, w in zip(self.u, self.w))  # psi = phi + delta
        self.face_h = (self.a, half, self.c, half)                  # CG height with face j flat
        self.R1, self.R2 = self.R[0], self.R[1]

    # corner k relative to the CG in the world frame at roll phi (clockwise = toward the trip side)
    def rel(self, k, phi):
        s, co = math.sin(phi), math.cos(phi)
        return self.u[k] * co + self.w[k] * s, -self.u[k] * s + self.w[k] * co


def _body(track, cg_height, body_height, *, roll_inertia, mass, g, trip_height):
    track = float(check_positive("track", track, "m"))
    cg_height = float(check_positive("cg_height", cg_height, "m"))
    body_height = float(check_positive("body_height", body_height, "m"))
    roll_inertia = float(check_positive("roll_inertia", roll_inertia, "kg m^2"))
    mass = float(check_positive("mass", mass, "kg"))
    g = float(check_positive("g", g, "m/s^2"))
    trip_height = float(check_nonnegative("trip_height", trip_height, "m"))
    if body_height <= cg_height:
        raise ValueError(f"body_height must be > cg_height = {cg_height:g} m (got {body_height:g} m)")
    if trip_height >= cg_height:
        raise ValueError(f"trip_height must lie in [0, cg_height = {cg_height:g}) m (got {trip_height:g} m)")
    return _Body(track, cg_height, body_height, roll_inertia, mass, g, trip_height)


# =============================================================================================
# The paper's equations, printed and consistent forms
# =============================================================================================
def trip_velocity_components(omega, track, pivot_height):
    r"""CG velocity just after the trip, from eqs (37)/(40) at θ = θ10 [m/s].

    .. math:: V_y = \omega R_1 \sin\theta_{10} = \omega H_g,\qquad V_z = \omega R_1 \cos\theta_{10} = \omega T/2

    ⚑ Eq (33) prints V_z = ω2 R1 sin θ10 and V_y = ω2 R1 cos θ10 — the components swapped; see
    :func:`trip_velocity_components_printed`. Eqs (37)/(40) (and v = ω × r) give the form here.

    Parameters
    ----------
    omega : float or array_like
        Roll rate after the trip ω2 [rad/s] (eq 32).
    track : float or array_like
        Track width T [m].
    pivot_height : float or array_like
        CG height above the pivot, H_g − h [m].

    Returns
    -------
    (V_y, V_z) : tuple of float or ndarray
        Lateral and vertical CG velocity [m/s].

    Examples
    --------
    >>> trip_velocity_components(2.0, 2.0, 1.0)
    (2.0, 2.0)
    >>> [round(v, 3) for v in trip_velocity_components(1.0, 1.9951, 1.083)]
    [1.083, 0.998]

    References
    ----------
    .. [1] Wu, Wang & Chen (2024), eqs (33), (37), (40).
    """
    omega, track, pivot_height = (np.asarray(x, dtype=float) for x in (omega, track, pivot_height))
    return scalar_or_array(omega * pivot_height), scalar_or_array(omega * track / 2.0)


def trip_velocity_components_printed(omega, track, pivot_height):
    """Eq (33) as printed: V_y = ω R1 cos θ10 = ω T/2, V_z = ω R1 sin θ10 = ω H_g [m/s] (⚑ swapped).

    Kept to show the difference; the model uses :func:`trip_velocity_components`.

    Examples
    --------
    >>> [round(v, 3) for v in trip_velocity_components_printed(1.0, 1.9951, 1.083)]
    [0.998, 1.083]
    """
    omega, track, pivot_height = (np.asarray(x, dtype=float) for x in (omega, track, pivot_height))
    return scalar_or_array(omega * track / 2.0), scalar_or_array(omega * pivot_height)


def normal_force_ratio(theta, omega, *, radius, roll_inertia, mass, g=STANDARD_GRAVITY):
    r"""Contact force at the pivot N/(m g) while the body pivots about it [-] (eqs 35, 41).

    .. math:: \frac{N}{m g} = 1 + \frac{a_z}{g},\quad a_z = R(\varepsilon\cos\theta - \omega^2\sin\theta),
              \quad \varepsilon = -\frac{m g R \cos\theta}{I_{xx} + m R^2}

    with θ the angle of pivot→CG above the horizontal and R the pivot–CG distance (R1 for A).

    Parameters
    ----------
    theta : float or array_like
        θ [rad].
    omega : float or array_like
        Roll rate ω [rad/s] at that θ.
    radius : float
        R [m].
    roll_inertia, mass : float
        I_xx about the CG [kg m²] and m [kg].
    g : float, default 9.80665
        [m/s²].

    Returns
    -------
    float or ndarray
        N/(m g); negative means the pivot would have to pull: the body lifts off (:func:`lifts_off`).

    References
    ----------
    .. [1] Wu, Wang & Chen (2024), eqs (35), (41).

    Examples
    --------
    At rest on the pivot with the CG straight above it the contact carries the whole weight:

    >>> normal_force_ratio(math.pi / 2, 0.0, radius=1.5, roll_inertia=1e4, mass=1e4)
    1.0
    """
    theta, omega = np.asarray(theta, dtype=float), np.asarray(omega, dtype=float)
    eps = -mass * g * radius * np.cos(theta) / (roll_inertia + mass * radius**2)
    a_z = radius * (eps * np.cos(theta) - omega**2 * np.sin(theta))
    return scalar_or_array(1.0 + a_z / g)


def lifts_off(a_z, g=STANDARD_GRAVITY):
    """True where the body leaves the ground: N = m (a_z + g) < 0, i.e. a_z < −g.

    ⚑ The paper's "a_z > −g; that is, N < 0" has the inequality reversed
    (:func:`lifts_off_printed`): as printed, a coach standing still (a_z = 0) would be airborne.

    Examples
    --------
    >>> lifts_off(0.0), lifts_off(-12.0)
    (False, True)
    """
    out = np.asarray(a_z, dtype=float) + g < 0.0
    return bool(out) if out.ndim == 0 else out


def lifts_off_printed(a_z, g=STANDARD_GRAVITY):
    """The paper's printed lift-off test a_z > −g (⚑ sign slip; kept to show the difference).

    Examples
    --------
    >>> lifts_off_printed(0.0)
    True
    """
    out = np.asarray(a_z, dtype=float) > -g
    return bool(out) if out.ndim == 0 else out


def roof_corner_impact(omega1, v_y1, v_z1, theta_p, *, roll_inertia, mass, radius):
    r"""Roll rate just after a plastic impact at the roof corner B [rad/s] (consistent eq 43).

    Angular momentum about B is conserved through the impact (the ground impulse acts at B):

    .. math:: (I_{xx} + m R_2^2)\,\omega_{p2} = I_{xx}\,\omega_{p1}
              + m R_2 (V_{py1}\sin\theta_p + V_{pz1}\cos\theta_p)

    with θ_p the angle of B→CG above the horizontal (CG behind B for θ_p < 90°), V_y toward the
    roll direction, V_z up, ω positive in the roll direction. After the impact the CG moves as in
    eq (44), V_py2 = ω_p2 R2 sin θ_p, V_pz2 = ω_p2 R2 cos θ_p.

    ⚑ Eqs (43)+(44) as typeset give :func:`roof_corner_impact_printed` instead, whose denominator
    I_xx + m R2² cos 2θ_p is not the inertia about B: the third line of eq (43) has the wrong relative
    sign of its P_y and P_z terms, whatever sign convention is taken for ω or θ_p.

    Parameters
    ----------
    omega1 : float or array_like
        Roll rate just before the impact ω_p1 [rad/s].
    v_y1, v_z1 : float or array_like
        CG velocity just before the impact V_py1, V_pz1 [m/s].
    theta_p : float or array_like
        Angle of B→CG above the horizontal θ_p [rad].
    roll_inertia, mass : float
        I_xx [kg m²], m [kg].
    radius : float
        R2 = √(T²/4 + (H − H_g)²) [m].

    Returns
    -------
    float or ndarray
        ω_p2 [rad/s].

    References
    ----------
    .. [1] Wu, Wang & Chen (2024), eqs (43)–(45).

    Examples
    --------
    A body falling straight down (no rotation) with the CG behind B is turned backward:

    >>> round(roof_corner_impact(0.0, 0.0, -1.0, 0.5, roll_inertia=1.0, mass=1.0, radius=1.0), 4)
    -0.4388
    """
    omega1, v_y1, v_z1, theta_p = (np.asarray(x, dtype=float) for x in (omega1, v_y1, v_z1, theta_p))
    num = roll_inertia * omega1 + mass * radius * (v_y1 * np.sin(theta_p) + v_z1 * np.cos(theta_p))
    return scalar_or_array(num / (roll_inertia + mass * radius**2))


def roof_corner_impact_printed(omega1, v_y1, v_z1, theta_p, *, roll_inertia, mass, radius):
    r"""ω_p2 from eqs (43)+(44) exactly as typeset [rad/s] (⚑ not angular-momentum conservation).

    Substituting eq (44) into eq (43) and eliminating P_y, P_z:

    .. math:: \omega_{p2} = \frac{I_{xx}\omega_{p1} - m R_2 (V_{py1}\sin\theta_p - V_{pz1}\cos\theta_p)}
                                 {I_{xx} + m R_2^2\cos 2\theta_p}

    The denominator vanishes at θ_p = ½ acos(−I_xx/(m R2²)); kept only to show the difference from
    :func:`roof_corner_impact`.

    Examples
    --------
    >>> round(roof_corner_impact_printed(0.0, 0.0, -1.0, 0.5, roll_inertia=1.0, mass=1.0, radius=1.0), 4)
    -0.5697
    """
    omega1, v_y1, v_z1, theta_p = (np.asarray(x, dtype=float) for x in (omega1, v_y1, v_z1, theta_p))
    num = roll_inertia * omega1 - mass * radius * (v_y1 * np.sin(theta_p) - v_z1 * np.cos(theta_p))
    return scalar_or_array(num / (roll_inertia + mass * radius**2 * np.cos(2.0 * theta_p)))


def rollover_margin(omega_p2, theta_p, *, roll_inertia, mass, radius, g=STANDARD_GRAVITY):
    r"""Signed margin of criterion (46) after the roof-corner impact [-].

    .. math:: M = \operatorname{sgn}(\omega_{p2})\,\frac{(I_{xx} + m R_2^2)\,\omega_{p2}^2}{2 m g R_2}
              - (1 - \sin\theta_p)\,\operatorname{sgn}(\cos\theta_p)

    M ≥ 0 ⇔ the coach turns over B onto its roof. For θ_p < 90° this is eq (46) with ω_p2 > 0; for
    θ_p > 90° (CG already past B's vertical) a forward ω_p2 always rolls it on, a backward one only if
    it cannot lift the CG back over B. M is continuous in ω_p2 and θ_p, so it can be root-found.

    Examples
    --------
    >>> rollover_margin(0.0, math.pi / 2, roll_inertia=1.0, mass=1.0, radius=1.0)
    0.0
    >>> rollover_margin(1.0, 0.0, roll_inertia=1.0, mass=1.0, radius=1.0, g=1.0)
    0.0
    """
    omega_p2, theta_p = np.asarray(omega_p2, dtype=float), np.asarray(theta_p, dtype=float)
    ke = 0.5 * (roll_inertia + mass * radius**2) * omega_p2**2 / (mass * g * radius)
    return scalar_or_array(np.sign(omega_p2) * ke - (1.0 - np.sin(theta_p)) * np.sign(np.cos(theta_p)))


def side_landing_angular_momentum_factor(track, cg_height, body_height, *, roll_inertia, mass,
                                         trip_height=0.0):
    r"""L_B / ω at the side landing without lift-off, I_xx + m (T²/4 − (H_g − h)(H − H_g)) [kg m²].

    When the coach pivots about A until its side lands (roll 90°), the impact is at the roof corner
    B and L_B = ω × this factor. If it is ≤ 0 (tall body, low I_xx) the side landing cannot start a
    roll over B at any speed: the coach stays on its side unless it lifts off earlier.

    Examples
    --------
    >>> round(side_landing_angular_momentum_factor(1.9951, 1.083, 3.2, roll_inertia=11529, mass=10138))
    -1626
    """
    cg_height = np.asarray(cg_height, dtype=float)
    return scalar_or_array(np.asarray(roll_inertia, dtype=float) + np.asarray(mass, dtype=float) * (
        np.asarray(track, dtype=float) ** 2 / 4.0
        - (cg_height - trip_height) * (np.asarray(body_height, dtype=float) - cg_height)))


# =============================================================================================
# Impacts (shared by both paths)
# =============================================================================================
def _corner_impact(b, k, phi, vy, vz, om):
    """Plastic impact at corner k: conserve angular momentum about it. Returns (omega', psi')."""
    dy, dz = b.rel(k, phi)
    gy, gz = -dy, -dz                          # CG relative to the corner
    L = b.k2 * om + gz * vy - gy * vz          # per unit mass, roll-positive
    return L / b.ip[k], math.atan2(gz, -gy)


def _margin(b, k, om, psi):
    """Criterion (46) margin for the pivot about corner k (see :func:`rollover_margin`)."""
    ke = 0.5 * b.ip[k] * om * om / (b.g * b.R[k])
    c = math.cos(psi)
    return math.copysign(ke, om) - (1.0 - math.sin(psi)) * (1.0 if c > 0 else (-1.0 if c < 0 else 0.0))


# =============================================================================================
# Pivot about a corner: closed form (energy, algebraic lift-off, elliptic time)
# =============================================================================================
class _Pendulum:
    r"""θ(t) of I_P ψ'' = −m g R cos ψ in closed form (Jacobi elliptic functions).

    With χ = ψ + π/2 this is a pendulum hanging at χ = 0, χ'' = −(λ/2) sin χ, λ = 2 g R m/I_P and
    ω² = E + λ cos χ. Libration (E < λ: the coach turns back before the CG is over the pivot) is
    sin(χ/2) = k sn(Ω t + u0 | k²), Ω = √(λ/2), k² = (E + λ)/(2λ); rotation (E > λ: passes over)
    is χ/2 = am(½√(E + λ) t + u0 | 1/k²).
    """

    def __init__(self, E, lam, psi0, om0):
        self.E, self.lam = E, lam
        self.sign = 1.0 if om0 > 0 else (-1.0 if om0 < 0 else (1.0 if psi0 > _HALF_PI else -1.0))
        k2 = (E + lam) / (2.0 * lam)
        if abs(k2 - 1.0) < 1e-13:               # separatrix: nudge (measure-zero case)
            k2 = 1.0 - 1e-13 if E < lam else 1.0 + 1e-13
        self.libration = k2 < 1.0
        if self.libration:
            self.m = k2
            self.k = math.sqrt(k2)
            self.Om = math.sqrt(0.5 * lam)
            self.K = float(ellipk(k2))
            self.side = 1.0 if psi0 < _HALF_PI else -1.0   # which side of the vertical it stays on
            chi0 = self._chi(psi0)
            x = max(-1.0, min(1.0, math.sin(0.5 * chi0) / self.k))
            self.F0 = F0 = float(ellipkinc(math.asin(x), k2))
            self.u0 = F0 if self.sign > 0 else 2.0 * self.K - F0
        else:
            self.m = 1.0 / k2
            self.speed = 0.5 * math.sqrt(E + lam)
            self.F0 = float(ellipkinc(0.5 * (psi0 + _HALF_PI), self.m))

    def _chi(self, psi):
        return psi + _HALF_PI if self.side > 0 else psi - 1.5 * math.pi

    def time_to(self, psi_t, after_turn=False):
        """Time from the start until ψ reaches psi_t [s], before or after the turning point."""
        if self.libration:
            x = max(-1.0, min(1.0, math.sin(0.5 * self._chi(psi_t)) / self.k))
            F = float(ellipkinc(math.asin(x), self.m))
            if after_turn:
                # the turning point is sn = ±1, F = ±K on this side; by time reversal, turn → target
                # takes as long as target → turn
                turn = self.side * self.K
                return (abs(turn - self.F0) + abs(turn - F)) / self.Om
            return abs(F - self.F0) / self.Om
        F = float(ellipkinc(0.5 * (psi_t + _HALF_PI), self.m))
        return abs(F - self.F0) / self.speed

    def state(self, t):
        """ψ(t) [rad] and ω(t) [rad/s] for an array of times from the start."""
        t = np.asarray(t, dtype=float)
        if self.libration:
            sn, cn, dn, _ = ellipj(self.u0 + self.Om * t, self.m)
            chi = 2.0 * np.arcsin(np.clip(self.k * sn, -1.0, 1.0))
            psi = np.mod(chi - _HALF_PI, 2.0 * math.pi)
            om = 2.0 * self.k * self.Om * cn
            return psi, om
        _, _, dn, ph = ellipj(self.F0 + self.sign * self.speed * t, self.m)
        return 2.0 * ph - _HALF_PI, self.sign * 2.0 * self.speed * dn


@dataclass
class _PivotPlan:
    slot: int
    k: int
    phi0: float
    psi0: float
    om0: float
    E: float
    lam: float
    kind: str            # "lift-off" | "face"
    psi_end: float
    om_end: float
    phi_end: float
    forward: bool        # face end: the face ahead (True) or behind (False)
    over_top: bool       # the CG passes over the pivot's vertical on the way
    turn_psi: float      # turning point (nan if none)
    after_turn: bool     # the end is reached after the turning point
    immediate: bool      # ends where it starts (landing already past the face, or N < 0 at once)


def _pivot_plan(b, slot, phi, om, lift_off=True):
    """Where a pivot about the corner of ``slot`` ends, from energy and the N(sin ψ) quadratic."""
    k = slot % 4
    R, ip = b.R[k], b.ip[k]
    kap = R * R / ip
    lam = 2.0 * b.g * R / ip
    psi = phi + b.delta[k]
    psi = psi - 2.0 * math.pi * math.floor((psi + math.pi) / (2.0 * math.pi))   # into [-pi, pi)
    psi_lo = psi + (slot * _HALF_PI - phi)
    psi_hi = psi + ((slot + 1) * _HALF_PI - phi)
    E = om * om + lam * math.sin(psi)
    d = 1.0 if om > 0 else (-1.0 if om < 0 else (1.0 if psi > _HALF_PI else -1.0))
    turn = math.nan
    over = False
    if d > 0 and psi >= psi_hi:
        legs, forward = [], True
    elif d < 0 and psi <= psi_lo:
        legs, forward = [], False
    elif d > 0:
        if psi < _HALF_PI:
            if E >= lam:
                legs, forward, over = [(psi, _HALF_PI), (_HALF_PI, psi_hi)], True, True
            else:
                turn = math.asin(E / lam)
                legs, forward = [(psi, turn), (turn, psi_lo)], False
        else:
            legs, forward = [(psi, psi_hi)], True
    else:
        if psi > _HALF_PI:
            if E >= lam:
                legs, forward, over = [(psi, _HALF_PI), (_HALF_PI, psi_lo)], False, True
            else:
                turn = math.pi - math.asin(E / lam)
                legs, forward = [(psi, turn), (turn, psi_hi)], True
        else:
            legs, forward = [(psi, psi_lo)], False
    # lift-off: first point along the path where N/(m g) = 3κs² − (R E/g) s + 1 − κ < 0
    A2, B1, C0 = 3.0 * kap, -R * E / b.g, 1.0 - kap
    disc = B1 * B1 - 4.0 * A2 * C0
    f0 = (A2 * math.sin(psi) + B1) * math.sin(psi) + C0
    lift = None
    if not lift_off:
        pass
    elif f0 < -_TOL_N:
        lift = (psi, om, -1)
    elif disc > 0.0 and legs:
        sq = math.sqrt(disc)
        s1, s2 = (-B1 - sq) / (2.0 * A2), (-B1 + sq) / (2.0 * A2)
        for leg, (ps, pe) in enumerate(legs):
            ss, se = math.sin(ps), math.sin(pe)
            s_l = None
            if se > ss and ss <= s1 < se:
                s_l = s1
            elif se < ss and se < s2 <= ss:
                s_l = s2
            if s_l is not None:
                low_side = ps < _HALF_PI or pe < _HALF_PI
                psi_l = math.asin(min(1.0, s_l)) if low_side else math.pi - math.asin(min(1.0, s_l))
                w = math.sqrt(max(E - lam * s_l, 0.0))
                lift = (psi_l, w if pe > ps else -w, leg)
                break
    if lift is not None:
        psi_l, om_l, leg = lift
        return _PivotPlan(slot, k, phi, psi, om, E, lam, "lift-off", psi_l, om_l, phi + (psi_l - psi),
                          forward, over and (psi_l - _HALF_PI) * d > 0, turn,
                          leg == 1 and not math.isnan(turn), leg < 0)
    psi_e = psi_hi if forward else psi_lo
    phi_e = (slot + 1) * _HALF_PI if forward else slot * _HALF_PI
    if not legs:   # already at or past the face it moves toward: lands now, at its current rate
        return _PivotPlan(slot, k, phi, psi, om, E, lam, "face", psi_e, om, phi_e, forward, False, turn,
                          False, True)
    w = math.sqrt(max(E - lam * math.sin(psi_e), 0.0))
    return _PivotPlan(slot, k, phi, psi, om, E, lam, "face", psi_e, w if forward else -w, phi_e, forward, over,
                      turn, not math.isnan(turn), False)


# =============================================================================================
# Flight: first corner to touch the ground
# =============================================================================================
class _FlightLanding:
    __slots__ = ("t", "corner", "dip", "t_emerge")

    def __init__(self, t, corner, dip, t_emerge):
        self.t, self.corner, self.dip, self.t_emerge = t, corner, dip, t_emerge


def _corner_height_fun(b, k, z0, vz, phi0, om, lift):
    """Scalar z_k(t) during a flight. For the lift-off corner (``lift``) the form is written so the
    z(0) = z'(0) = 0 start does not cancel catastrophically."""
    u, w, g = b.u[k], b.w[k], b.g
    if not lift:
        def f(t):
            ph = phi0 + om * t
            return z0 + vz * t - 0.5 * g * t * t - u * math.sin(ph) + w * math.cos(ph)
        return f
    s0, c0 = math.sin(phi0), math.cos(phi0)
    rho, drho = -u * s0 + w * c0, -u * c0 - w * s0
    # z_P(0) = z0 + rho and z_P'(0) = vz + om drho vanish exactly (contact, zero velocity at the
    # release); their rounding residue would swamp z_P/t² near t = 0, so they are left out

    def f(t):
        x = om * t
        sr = -x * x * x / 6.0 * (1.0 - x * x / 20.0) if abs(x) < 1e-2 else math.sin(x) - x
        return drho * sr - 0.5 * g * t * t - 2.0 * rho * math.sin(0.5 * x) ** 2
    return f


def _flight_landing(b, z0, vz, phi0, om, lift_k, want_dip=True):
    """First downward zero crossing of any corner height in a flight (exact parabola, ω constant).

    Corner heights are z_k(t) = z_G(t) + ρ_k(φ0 + ω t) with |z_k''| ≤ M_k = g + R_k ω². From any t,
    z_k(t + s) ≥ z_k + z_k' s − ½ M_k s², so stepping by the smallest positive root of that bound
    over the corners can never pass a contact (however many turns the body makes in the air), and it
    converges quadratically to the first one.

    The lift-off corner starts on the ground at zero velocity. With the paper's N < 0 criterion it
    usually moves *down* first — it sinks below the ground, an artefact of releasing a hinged pivot,
    reported as ``dip`` [m] — and is ignored until it re-emerges.
    """
    g = b.g
    u, w, M = b.u, b.w, [g + r * om * om for r in b.R]
    active = [True] * 4
    dip, t_emerge = 0.0, 0.0
    t = 0.0
    t_end = (vz + math.sqrt(vz * vz + 2.0 * g * max(z0, 0.0))) / g
    if lift_k is not None:
        k = lift_k
        f = _corner_height_fun(b, k, z0, vz, phi0, om, True)
        rho = -u[k] * math.sin(phi0) + w[k] * math.cos(phi0)
        curv0 = -g - rho * om * om                       # z_P''(0)
        jerk = b.R[k] * abs(om) ** 3                     # bound on the third derivative of z_P
        if curv0 > 1e-12 * M[k]:
            # z_P >= z'' t²/2 - jerk t³/6 > 0 up to 3 z''/jerk: start watching P from half of that
            t_emerge = 1.5 * curv0 / jerk if jerk > 0 else math.inf
        else:
            h = lambda x: f(x) / (x * x)  # noqa: E731  (z_P/t²: no double zero at t = 0)
            lo = 1e-7 * max(t_end, 1e-9)
            hi = max(1e-6, 1e-3 * t_end)
            while h(hi) <= 0.0 and hi < t_end:
                hi *= 2.0
            if h(lo) >= 0.0:          # z'' ≈ 0 and the third-order term lifts it: no dip
                t_emerge = lo
            else:
                t_emerge = brentq(h, lo, hi, xtol=1e-15) if h(hi) > 0.0 else math.inf
        active[k] = False
    best_k = None
    for _ in range(200000):
        if lift_k is not None and not active[lift_k] and t >= t_emerge:
            active[lift_k] = True
        ph = phi0 + om * t
        sp, cp = math.sin(ph), math.cos(ph)
        zg = z0 + (vz - 0.5 * g * t) * t
        vg = vz - g * t
        step = math.inf
        kmin, zmin, dzmin = None, math.inf, 0.0
        for k in range(4):
            if not active[k]:
                continue
            z = zg - u[k] * sp + w[k] * cp
            dz = vg - om * (u[k] * cp + w[k] * sp)
            if z < zmin and (dz < 0.0 or z < -1e-11):   # a corner leaving the ground is not a landing
                kmin, zmin, dzmin = k, z, dz
            s = (dz + math.sqrt(dz * dz + 2.0 * M[k] * max(z, 0.0))) / M[k]
            if s < step:
                step = s
        if kmin is not None and (zmin <= 1e-11 or step <= 1e-15 * (1.0 + t)):
            best_k = kmin
            if dzmin < 0.0 and zmin > 0.0:
                t += zmin / -dzmin            # last Newton step from the safe side: error O(z²)
            break
        if step <= 1e-15 * (1.0 + t):         # a corner touching with zero velocity, not approaching
            step = 1e-9 * max(t_end, 1e-6)
        if lift_k is not None and not active[lift_k] and t + step > t_emerge:
            step = max(t_emerge - t, 0.0)
        t += step
    if best_k is None:  # a CG inside the body reaches the ground by t_end: defensive
        raise RuntimeError("flight landing not found")
    if want_dip and lift_k is not None and t_emerge > 0.0 and t > 0.0:
        top = min(t_emerge, t)
        f = _corner_height_fun(b, lift_k, z0, vz, phi0, om, True)
        res = minimize_scalar(f, bounds=(0.0, top), method="bounded", options={"xatol": 1e-10 * top})
        dip = max(0.0, -float(res.fun), -f(top))
    return _FlightLanding(t, best_k, dip, t_emerge)


# =============================================================================================
# The chain of phases (shared control logic; each backend integrates the phases its own way)
# =============================================================================================
@dataclass
class _Step:
    """One phase of the motion, with what the time series needs to evaluate it."""
    kind: str                 # "pivot" | "flight" | "rest"
    t0: float
    t1: float
    corner: int = -1          # pivot corner (pivot), lift-off corner (flight)
    slot: int = 0
    phi0: float = 0.0
    om0: float = 0.0
    yp: float = 0.0           # pivot ground point (pivot)
    psi0: float = 0.0
    state0: tuple = ()        # flight: (yG, zG, vy, vz)
    motion: object = None     # analytic pendulum or an ODE dense output
    face: int = 0             # rest: face index (angle face * pi/2)


@dataclass
class _ChainResult:
    margin: float = math.nan          # criterion (46) at the first roof-corner impact
    margin_corner: int = -1
    margin_route: str = ""            # "side landing" | "lift-off during the pivot" | "lift-off at the trip"
    impact: tuple = ()                # (ω_p1, V_py1, V_pz1, θ_p, ω_p2) at the first roof-corner impact
    steps: list = field(default_factory=list)
    events: list = field(default_factory=list)
    flags: list = field(default_factory=list)
    face: int | None = None           # resting face (None: still moving at the end)
    truncated: bool = False
    max_roll: float = 0.0             # largest roll angle reached [rad]


def _slot_for(k, phi):
    """The 90° slot j (j mod 4 = k) whose range [j π/2, (j+1) π/2] contains or is nearest to phi."""
    j0 = math.floor(phi / _HALF_PI)
    for j in (j0, j0 + 1, j0 - 1):
        if j % 4 == k:
            return j, j == j0
    return j0 + 2, False


def _face_of_slot_end(slot, forward):
    return slot + 1 if forward else slot


def _rest_on_face(b, face, q, p, om_after, forward):
    """A face landed and the impact moved the pivot to q. Rest if q cannot take over the rotation, or if
    the energy left cannot lift the CG over q or over p: later rocking impacts only lose energy
    (Cauchy–Schwarz: (k² + r_p·r_q)² ≤ (k² + R_p²)(k² + R_q²))."""
    if (om_after <= 0.0) if forward else (om_after >= 0.0):
        return True, "the rotation would reverse about the new corner"
    ke = 0.5 * b.ip[q] * om_after * om_after
    h = b.face_h[face % 4]
    barrier = b.g * min(b.R[q] - h, b.R[p] - h)
    if ke < barrier:
        return True, "the energy left cannot lift the CG over either corner of the face"
    return False, ""


def _run_chain(b, V, backend, *, stop_at_roof=False, t_max=math.inf, need_time=True, lift_off=True):
    """Trip at A, then pivot / flight / impacts until the body rests on a face (or ``stop_at_roof``)."""
    out = _ChainResult()
    om, _ = _corner_impact(b, 0, 0.0, V, 0.0, 0.0)       # eq (32): L_A = m V (H_g − h)
    out.events.append(("trip", 0.0, 0, 0.0, f"trip at A, ω2 = {om:.4g} rad/s", 0.0, om))
    slot, phi, yp, t = 0, 0.0, 0.0, 0.0
    route = "side landing"
    roof_seen = False
    for _ in range(_MAX_IMPACTS):
        if t >= t_max:
            out.truncated = True
            return out
        piv = backend.pivot(b, slot, phi, om, yp, t, need_time, lift_off)
        out.steps.append(piv.step)
        out.max_roll = max(out.max_roll, piv.phi_end)
        k = slot % 4
        if piv.truncated:
            out.truncated = True
            return out
        if piv.over_top:
            out.events.append(("over-the-top", piv.t_top, k, piv.phi_top,
                               f"CG passes over corner {CORNERS[k]}", math.nan, math.nan))
        if piv.kind == "lift-off":
            t = piv.t_end
            if slot == 0 and phi == 0.0 and piv.phi_end == 0.0:
                route = "lift-off at the trip"
            elif route == "side landing":
                route = "lift-off during the pivot"
            R = b.R[k]
            psi = piv.psi_end
            yG, zG = yp - R * math.cos(psi), R * math.sin(psi)
            vy, vz = piv.om_end * R * math.sin(psi), piv.om_end * R * math.cos(psi)
            out.events.append(("lift-off", t, k, piv.phi_end,
                               f"lift-off from {CORNERS[k]} (N < 0) at roll {math.degrees(piv.phi_end):.1f}°",
                               piv.om_end, piv.om_end))
            fl = backend.flight(b, t, yG, zG, vy, vz, piv.phi_end, piv.om_end, k, need_time)
            out.steps.append(fl.step)
            if fl.dip > 1e-9:
                out.flags.append(f"corner {CORNERS[k]} sinks {fl.dip * 1e3:.3g} mm below the ground just after "
                                 f"lift-off at t = {t:.4g} s (the paper's N < 0 lift-off of a hinged pivot: "
                                 f"free flight pulls the pivot corner down); ignored until it re-emerges")
            t = fl.t_end
            kc, phi_c = fl.corner, fl.phi
            out.max_roll = max(out.max_roll, phi_c)
            om2, psi2 = _corner_impact(b, kc, phi_c, fl.vy, fl.vz, piv.om_end)
            turns = phi_c / (2.0 * math.pi)
            out.events.append(("landing", t, kc, phi_c,
                               f"lands on corner {CORNERS[kc]} at roll {math.degrees(phi_c):.1f}°; "
                               f"ω {piv.om_end:.4g} → {om2:.4g} rad/s", piv.om_end, om2))
            if phi_c > math.pi + 1e-9 or phi_c < -1e-9:
                out.flags.append(f"first contact after {math.degrees(phi_c):.0f}° of roll in the air "
                                 f"({turns:.2f} turns) on corner {CORNERS[kc]}")
            new_slot, inside = _slot_for(kc, phi_c)
            phi_piv = min(max(phi_c, new_slot * _HALF_PI), (new_slot + 1) * _HALF_PI)
            if phi_piv != phi_c:
                # only possible while a sunk corner is ignored: the body lies on the face between the two,
                # so its pivot about the landed corner starts from that face (both paths alike)
                out.flags.append(f"corner {CORNERS[kc]} lands at roll {math.degrees(phi_c):.2f}°, outside its "
                                 f"lowest-corner range (a sunk corner is below the ground): the pivot starts "
                                 f"from the face at {math.degrees(phi_piv):.0f}°")
            if kc in (1, 2) and not roof_seen:
                roof_seen = True
                out.margin = _margin(b, kc, om2, psi2) if kc == 1 else 1.0
                out.margin_corner, out.margin_route = kc, route
                out.impact = (piv.om_end, fl.vy, fl.vz, psi2, om2)
                if stop_at_roof:
                    return out
            ry, _ = b.rel(kc, phi_c)
            yp = yG + fl.vy * (fl.t_end - piv.t_end) + ry
            slot, phi, om = new_slot, phi_piv, om2
            continue
        # a face lands
        t = piv.t_end
        forward = piv.forward
        face = _face_of_slot_end(slot, forward)
        new_slot = slot + 1 if forward else slot - 1
        q = new_slot % 4
        R = b.R[k]
        psi = piv.psi_end
        vy, vz = piv.om_end * R * math.sin(psi), piv.om_end * R * math.cos(psi)
        om2, psi2 = _corner_impact(b, q, piv.phi_end, vy, vz, piv.om_end)
        yG = yp - R * math.cos(psi)
        ry, _ = b.rel(q, piv.phi_end)
        yq = yG + ry
        out.events.append(("face-landing", t, q, piv.phi_end,
                           f"the {_FACES[face % 4]} {'land' if face % 4 == 0 else 'lands'} (impact at "
                           f"{CORNERS[q]}); ω {piv.om_end:.4g} → {om2:.4g} rad/s",
                           piv.om_end, om2))
        if q in (1, 2) and not roof_seen:
            roof_seen = True
            out.margin = _margin(b, q, om2, psi2) if q == 1 else 1.0
            out.margin_corner, out.margin_route = q, route
            out.impact = (piv.om_end, vy, vz, psi2, om2)
            if stop_at_roof:
                return out
        rest, why = _rest_on_face(b, face, q, k, om2, forward)
        if rest:
            out.face = face
            out.events.append(("rest", t, -1, face * _HALF_PI, f"at rest on the {_FACES[face % 4]}: {why}",
                               om2, 0.0))
            out.steps.append(_Step("rest", t, math.inf, face=face, phi0=face * _HALF_PI, yp=yq,
                                   corner=q, slot=new_slot))
            if not roof_seen:
                out.margin, out.margin_corner = -1.0 - abs(face - 1), -1
            return out
        slot, phi, om, yp = new_slot, piv.phi_end, om2, yq
    out.flags.append(f"more than {_MAX_IMPACTS} impacts: stopped following the motion")
    out.truncated = True
    return out


class _PivotOut:
    __slots__ = ("kind", "t_end", "phi_end", "om_end", "psi_end", "forward", "over_top", "t_top", "phi_top",
                 "step", "truncated")


class _FlightOut:
    __slots__ = ("t_end", "corner", "phi", "vy", "vz", "dip", "step")


class _AnalyticBackend:
    """Closed-form phases: energy + algebraic lift-off for pivots, exact parabola for flights."""

    name = "analytic"

    def pivot(self, b, slot, phi, om, yp, t0, need_time, lift_off=True):
        plan = _pivot_plan(b, slot, phi, om, lift_off)
        o = _PivotOut()
        o.kind, o.phi_end, o.om_end, o.psi_end, o.forward = plan.kind, plan.phi_end, plan.om_end, plan.psi_end, plan.forward
        o.over_top, o.truncated = plan.over_top, False
        motion = None
        dt, t_top = 0.0, 0.0
        if need_time and not plan.immediate:
            motion = _Pendulum(plan.E, plan.lam, plan.psi0, om)
            dt = motion.time_to(plan.psi_end, plan.after_turn)
            if plan.over_top:
                t_top = motion.time_to(_HALF_PI)
        o.t_end = t0 + dt
        o.t_top = t0 + t_top
        o.phi_top = phi + (_HALF_PI - plan.psi0)
        o.step = _Step("pivot", t0, o.t_end, corner=plan.k, slot=slot, phi0=phi, om0=om, yp=yp,
                       psi0=plan.psi0, motion=motion)
        return o

    def flight(self, b, t0, yG, zG, vy, vz, phi, om, lift_k, need_time):
        land = _flight_landing(b, zG, vz, phi, om, lift_k, want_dip=need_time)
        o = _FlightOut()
        o.t_end = t0 + land.t
        o.corner = land.corner
        o.phi = phi + om * land.t
        o.vy, o.vz = vy, vz - b.g * land.t
        o.dip = land.dip
        o.step = _Step("flight", t0, o.t_end, corner=lift_k, phi0=phi, om0=om, state0=(yG, zG, vy, vz))
        return o


_ANALYTIC = _AnalyticBackend()


class _OdeBackend:
    """Every phase integrated with :func:`scipy.integrate.solve_ivp` (DOP853) and located with events."""

    name = "ode"
    rtol, atol = 1e-11, 1e-12

    def __init__(self, horizon=200.0):
        self.horizon = horizon

    def pivot(self, b, slot, phi, om, yp, t0, need_time, lift_off=True):
        k = slot % 4
        R, ip, g = b.R[k], b.ip[k], b.g
        plan_psi = phi + b.delta[k]
        psi0 = plan_psi - 2.0 * math.pi * math.floor((plan_psi + math.pi) / (2.0 * math.pi))
        off = psi0 - phi
        phi_lo, phi_hi = slot * _HALF_PI, (slot + 1) * _HALF_PI

        def rhs(t, y):
            return [y[1], -g * R * math.cos(y[0] + off) / ip]      # eq (35) about corner k

        def n_ratio(t, y):                                         # N/(m g), eqs (35), (41)
            psi = y[0] + off
            eps = -g * R * math.cos(psi) / ip
            return 1.0 + R * (eps * math.cos(psi) - y[1] * y[1] * math.sin(psi)) / g

        def ev_lift(t, y):
            return n_ratio(t, y)

        def ev_hi(t, y):
            return y[0] - phi_hi

        def ev_lo(t, y):
            return y[0] - phi_lo

        def ev_top(t, y):
            return y[0] + off - _HALF_PI

        ev_lift.terminal, ev_lift.direction = True, -1
        ev_hi.terminal, ev_hi.direction = True, 1
        ev_lo.terminal, ev_lo.direction = True, -1
        ev_top.terminal, ev_top.direction = False, 0
        o = _PivotOut()
        o.over_top, o.t_top, o.phi_top, o.truncated = False, t0, phi, False
        o.step = _Step("pivot", t0, t0, corner=k, slot=slot, phi0=phi, om0=om, yp=yp, psi0=psi0, motion=None)
        d = 1.0 if om > 0 else (-1.0 if om < 0 else (1.0 if psi0 > _HALF_PI else -1.0))
        if (d > 0 and phi >= phi_hi) or (d < 0 and phi <= phi_lo):
            o.kind, o.forward = "face", d > 0      # already at or past that face: lands now, snapped to it
            o.t_end, o.phi_end, o.om_end = t0, phi_hi if d > 0 else phi_lo, om
            o.psi_end = o.phi_end + off
            return o
        if lift_off and n_ratio(0.0, [phi, om]) < -_TOL_N:
            o.kind, o.forward = "lift-off", d > 0
            o.t_end, o.phi_end, o.om_end, o.psi_end = t0, phi, om, psi0
            return o
        if not lift_off:
            ev_lift = _never
        sol = solve_ivp(rhs, (0.0, self.horizon), [phi, om], method="DOP853", rtol=self.rtol, atol=self.atol,
                        events=[ev_lift, ev_hi, ev_lo, ev_top], dense_output=need_time)
        o.step.motion = sol.sol if need_time else None
        o.step.t1 = t0 + sol.t[-1]
        if sol.status != 1:
            o.truncated = True
            o.kind, o.forward = "face", d > 0
            o.t_end, o.phi_end, o.om_end, o.psi_end = t0 + sol.t[-1], sol.y[0, -1], sol.y[1, -1], sol.y[0, -1] + off
            return o
        which = [i for i in range(3) if sol.t_events[i].size]
        i = min(which, key=lambda j: sol.t_events[j][0])
        te, ye = sol.t_events[i][0], sol.y_events[i][0]
        o.t_end, o.phi_end, o.om_end, o.psi_end = t0 + te, ye[0], ye[1], ye[0] + off
        if i == 0:
            o.kind, o.forward = "lift-off", ye[1] > 0
        else:
            o.kind, o.forward = "face", i == 1
            o.phi_end = phi_hi if i == 1 else phi_lo
            o.psi_end = o.phi_end + off
        if sol.t_events[3].size:
            o.over_top, o.t_top, o.phi_top = True, t0 + sol.t_events[3][0], sol.y_events[3][0][0]
        return o

    def flight(self, b, t0, yG, zG, vy, vz, phi, om, lift_k, need_time):
        g = b.g

        def rhs(t, y):
            return [y[2], y[3], 0.0, -g, y[5], 0.0]                # eq (42)

        def corner_event(k):
            u, w = b.u[k], b.w[k]
            if k == lift_k:
                def ev(t, y):   # z_P / t²: the lift-off corner starts at z = z' = 0
                    if t <= 0.0:
                        rho = -u * math.sin(y[4]) + w * math.cos(y[4])
                        return 0.5 * (-g - rho * y[5] ** 2)
                    return (y[1] - u * math.sin(y[4]) + w * math.cos(y[4])) / (t * t)
            else:
                def ev(t, y):
                    return y[1] - u * math.sin(y[4]) + w * math.cos(y[4])
            ev.terminal, ev.direction = True, -1
            return ev

        events = [corner_event(k) for k in range(4)]
        t_end = (vz + math.sqrt(vz * vz + 2.0 * g * max(zG, 0.0))) / g
        max_step = min(math.pi / (32.0 * abs(om)) if om else math.inf, max(t_end, 1e-3) / 32.0)
        sol = solve_ivp(rhs, (0.0, 2.0 * t_end + 1.0), [yG, zG, vy, vz, phi, om], method="DOP853",
                        rtol=self.rtol, atol=self.atol, events=events, dense_output=True, max_step=max_step)
        hits = [(sol.t_events[k][0], k) for k in range(4) if sol.t_events[k].size]
        te, kc = min(hits)
        ye = sol.y_events[kc][0]
        o = _FlightOut()
        o.t_end, o.corner, o.phi, o.vy, o.vz = t0 + te, kc, ye[4], ye[2], ye[3]
        o.dip = 0.0
        if need_time and lift_k is not None:
            ts = np.linspace(0.0, te, 401)[1:]
            ys = sol.sol(ts)
            zl = ys[1] - b.u[lift_k] * np.sin(ys[4]) + b.w[lift_k] * np.cos(ys[4])
            below = zl < 0.0
            if below[0]:
                n_dip = np.argmin(below) if not below.all() else below.size
                o.dip = float(-zl[:n_dip].min())
        o.step = _Step("flight", t0, o.t_end, corner=lift_k, phi0=phi, om0=om, state0=(yG, zG, vy, vz),
                       motion=sol.sol if need_time else None)
        return o


def _never(t, y):
    return 1.0


_never.terminal, _never.direction = True, -1

_ODE = _OdeBackend()


# =============================================================================================
# V2: landmarks, bracket, root
# =============================================================================================
def _landmarks(b):
    """CVS (eq 28), the first speed with lift-off during the pivot about A, and the lift-off-at-trip speed.

    With β = R1 ω2²/g, N/(m g) = 3κs² − (β + 2κ s0) s + 1 − κ along the pivot (s = sin θ); it is
    negative somewhere on s ∈ [min(s0, c0), 1] once β > min_s (3κ s − 2κ s0 + (1 − κ)/s), and
    at the trip (s = s0) once β > (1 − κ c0²)/s0, with s0 = sin θ10, c0 = cos θ10.
    """
    R1, ip, a, g = b.R[0], b.ip[0], b.a, b.g
    kap = R1 * R1 / ip
    s0, c0 = a / R1, 0.5 * b.T / R1
    cvs = float(critical_sliding_velocity(b.T, b.hg, roll_inertia=b.inertia, mass=b.m,
                                          trip_height=b.ht, g=g))

    def v_of_beta(beta):
        return math.sqrt(beta * g / R1) * ip / a

    lo = min(s0, c0)
    s_star = min(1.0, max(lo, math.sqrt((1.0 - kap) / (3.0 * kap))))
    # < 0: even from rest the fall after the top makes the hinge pull (slender body): lift-off for any V
    beta_lift = max(0.0, 3.0 * kap * s_star - 2.0 * kap * s0 + (1.0 - kap) / s_star)
    beta_trip = (1.0 - kap * c0 * c0) / s0
    return cvs, v_of_beta(beta_lift), v_of_beta(beta_trip)


def _side_landing_v2(b):
    """Closed-form V2 of the no-lift-off branch (side landing, impact at B), or inf if L_B ≤ 0."""
    G = b.k2 + 0.25 * b.T * b.T - b.a * b.c
    if G <= 0.0:
        return math.inf
    R1, ip1, R2, ip2, a, g = b.R[0], b.ip[0], b.R[1], b.ip[1], b.a, b.g
    s0, c0 = a / R1, 0.5 * b.T / R1
    lam1 = 2.0 * g * R1 / ip1
    ws2 = 2.0 * g * (R2 - 0.5 * b.T) * ip2 / (G * G)      # ω at the side landing that just clears B
    w02 = ws2 + lam1 * (c0 - s0)                           # energy, eq (34), back to the trip
    return math.sqrt(max(w02, 0.0)) * ip1 / a   # may be <= CVS: then every V > CVS clears B


_GROWTH = 1.04       # sample ratio above the lift-off-at-trip speed
_N_MID = 4           # samples in the lift-off-during-the-pivot band
_V_LIMIT_FACTOR = 25.0


def _solve_v2(b, backend, *, lift_off=True, use_closed_form=True):
    """Smallest V > CVS with margin ≥ 0 at the first roof-corner impact. Returns (V2, status, reason, route)."""
    cvs, v_lift, v_trip = _landmarks(b)
    G = b.k2 + 0.25 * b.T * b.T - b.a * b.c

    def margin(V):
        return _run_chain(b, V, backend, stop_at_roof=True, need_time=False)

    if not lift_off:
        # the phase 5 alone: the pivot about A never releases, the side lands, impact at B;
        # L_B = ω G with G fixed by the geometry, so G ≤ 0 rules out every speed (no search)
        if G <= 0.0:
            return (math.inf, V2_IMPOSSIBLE,
                    f"{V2_STATUS_REASONS[V2_IMPOSSIBLE]}: I_xx/m + T²/4 = {b.k2 + 0.25 * b.T ** 2:.4g} m² ≤ "
                    f"(H_g − h)(H − H_g) = {b.a * b.c:.4g} m² (tall body), and the pivot about A is held",
                    "side landing")
        if use_closed_form:
            v1 = _side_landing_v2(b)
        else:
            def m_hinge(v):
                return _run_chain(b, v, backend, stop_at_roof=True, need_time=False, lift_off=False).margin
            lo = cvs * (1.0 + 1e-7)
            if m_hinge(lo) >= 0.0:
                v1 = cvs
            else:
                hi = lo
                while m_hinge(hi) < 0.0:
                    lo, hi = hi, hi * 1.5
                v1 = brentq(m_hinge, lo, hi, xtol=1e-13, rtol=1e-13)
        if v1 <= cvs:
            return cvs, V2_FOUND, _AT_CVS, "side landing"
        return v1, V2_FOUND, "side landing with the pivot about A held (no lift-off)", "side landing"
    v_lift = max(v_lift, cvs)
    v_trip = max(v_trip, v_lift)
    eps = 1e-9
    # 1) side landing, no lift-off: the margin grows with V there (ω at the landing does)
    if v_lift > cvs * (1.0 + 2.0 * eps):
        if use_closed_form:
            v1 = _side_landing_v2(b)
            if v1 <= cvs:
                return cvs, V2_FOUND, _AT_CVS, "side landing"
            if v1 < v_lift:
                return v1, V2_FOUND, _route_reason("side landing"), "side landing"
        else:
            hi = v_lift * (1.0 - eps)
            if margin(hi).margin >= 0.0:
                lo = cvs * (1.0 + 1e-7)
                if margin(lo).margin >= 0.0:
                    return cvs, V2_FOUND, _AT_CVS, "side landing"
                root = brentq(lambda v: margin(v).margin, lo, hi, xtol=1e-13, rtol=1e-13)
                return root, V2_FOUND, _route_reason("side landing"), "side landing"
    # 2) samples through the lift-off bands, first sign change, then brentq
    samples = []
    if v_trip > v_lift * (1.0 + 2.0 * eps):
        samples += list(np.linspace(v_lift * (1.0 + eps), v_trip * (1.0 - eps), _N_MID))
    v_limit = _V_LIMIT_FACTOR * max(cvs, v_trip)
    v = v_trip * (1.0 + eps)
    prev_v, prev = None, None
    i = 0
    while True:
        if i < len(samples):
            v = samples[i]
        elif i == len(samples):
            v = v_trip * (1.0 + eps)
        else:
            v = v * _GROWTH
        i += 1
        if v > v_limit:
            return (math.inf, V2_NOT_FOUND,
                    f"{V2_STATUS_REASONS[V2_NOT_FOUND]} ({v_limit:.4g} m/s = {_V_LIMIT_FACTOR:g} × max(CVS, "
                    f"lift-off-at-trip speed))", "")
        res = margin(v)
        if res.margin >= 0.0:
            if prev is None:
                root, route = v, res.margin_route
            else:
                root = brentq(lambda x: margin(x).margin, prev_v, v, xtol=1e-13, rtol=1e-13)
                route = margin(root * (1.0 + 1e-12)).margin_route
            return root, V2_FOUND, _route_reason(route), route
        prev_v, prev = v, res


_AT_CVS = ("V2 = CVS: once the CG passes over A, the side landing always carries the coach over B "
           "(squat body: R2 − T/2 is small)")


def _route_reason(route):
    return {
        "side landing": "side landing (no lift-off): impact at B after the 90° pivot",
        "lift-off during the pivot": "lift-off during the pivot about A (N < 0), flight, impact at B",
        "lift-off at the trip": "lift-off at the trip (N < 0 at once), flight, impact at B",
    }.get(route, route)


# =============================================================================================
# Public API
# =============================================================================================
@dataclass(frozen=True)
class V2Solution:
    """V2 with the reason it has that value.

    Attributes
    ----------
    value : float
        V2 [m/s]; ``inf`` when no 180° rollover is possible (see ``status``).
    status : int
        :data:`V2_FOUND`, :data:`V2_IMPOSSIBLE` or :data:`V2_NOT_FOUND`.
    reason : str
        Why: the route to the roof-corner impact at V2, or why there is none.
    route : str
        "side landing", "lift-off during the pivot" or "lift-off at the trip" ("" when none).
    cvs : float
        The 90° critical speed CVS of eq (28) for the same vehicle [m/s] (V2 ≥ CVS).
    """

    value: float
    status: int
    reason: str
    route: str
    cvs: float

    @property
    def value_kmh(self):
        """V2 [km/h], for tables."""
        return self.value * 3.6


@dataclass(frozen=True)
class RolloverEvent:
    """Something that happens once: the trip, a lift-off, a landing (with its corner), the rest."""

    t: float            #: time [s]
    kind: str           #: "trip", "over-the-top", "lift-off", "landing", "face-landing", "rest"
    corner: str | None  #: the corner involved (:data:`CORNERS`), None for "rest"
    roll_angle: float   #: roll angle at the event [rad]
    detail: str         #: one line for people
    omega_before: float = math.nan  #: roll rate just before [rad/s] (impacts, lift-off, trip)
    omega_after: float = math.nan   #: roll rate just after [rad/s]

    def __str__(self):
        return f"t = {self.t:.3f} s, roll {math.degrees(self.roll_angle):.1f}°: {self.detail}"


@dataclass(frozen=True, eq=False)
class RolloverResult:
    """The motion of the cross-section after the trip (:func:`simulate_rollover`).

    Frame: y lateral toward the trip side, z up, origin at the pivot A's ground point at the road
    level (with a curb, the pivot and the landing plane are at z = ``trip_height``).

    Attributes
    ----------
    t : ndarray
        Time from the trip [s], uniform.
    roll_angle : ndarray
        Roll angle [rad]: 0 upright, π/2 on its side, π on its roof.
    roll_rate : ndarray
        [rad/s].
    cg_y, cg_z : ndarray
        CG position [m].
    cg_vy, cg_vz : ndarray
        CG velocity [m/s].
    phase : ndarray of str
        Per sample, one of :data:`PHASES`.
    segment : ndarray of int
        Per sample, the index of the phase it belongs to (consecutive phases of the same kind, e.g.
        two roof-corner pivots, have different indices).
    events : tuple of RolloverEvent
    flags : tuple of str
        Anything unexpected (a corner sinking below the ground after lift-off, a landing after more
        than half a turn in the air, a motion cut at ``t_max``, ...).
    outcome : str
        One of :data:`OUTCOMES`: the rollover the coach goes through, by the largest roll reached
        (< 90°, 90°–180°, ≥ 180°) — the sense of CVS and V2.
    resting_on : str
        The face it comes to rest on ("wheels", "side (A–B)", "roof (B–D)", "other side (D–C)");
        above V2 the roof impact can carry it on to the other side (flagged).
    max_roll : float
        Largest roll angle reached [rad].
    margin : float
        Criterion (46) margin at the first roof-corner impact (≥ 0: over B); NaN if there was none.
    """

    t: np.ndarray
    roll_angle: np.ndarray
    roll_rate: np.ndarray
    cg_y: np.ndarray
    cg_z: np.ndarray
    cg_vy: np.ndarray
    cg_vz: np.ndarray
    phase: np.ndarray
    segment: np.ndarray
    events: tuple
    flags: tuple
    outcome: str
    resting_on: str
    max_roll: float
    margin: float
    lateral_speed: float
    method: str
    track: float
    cg_height: float
    body_height: float
    trip_height: float

    @property
    def trip_point(self):
        """(y, z) of the pivot A at the trip [m]."""
        return (0.0, self.trip_height)

    def body_polygon(self, i):
        """Corners of the body cross-section at sample ``i`` as a (4, 2) array of (y, z) [m].

        The rectangle is T wide and H high with the wheels at its bottom corners, in the order
        wheel A (tripped side), roof corner B, roof corner D, wheel C — close it for drawing.

        Examples
        --------
        >>> from rollover.coach import Coach
        >>> res = simulate_rollover(Coach.paper(), 0.0, n_points=3)
        >>> res.body_polygon(0).round(4).tolist()
        [[0.0, 0.0], [0.0, 3.2], [-1.9951, 3.2], [-1.9951, 0.0]]
        """
        i = int(i)
        phi, y, z = float(self.roll_angle[i]), float(self.cg_y[i]), float(self.cg_z[i])
        half = 0.5 * self.track
        corners = ((half, -self.cg_height), (half, self.body_height - self.cg_height),
                   (-half, self.body_height - self.cg_height), (-half, -self.cg_height))
        s, c = math.sin(phi), math.cos(phi)
        return np.array([(y + u * c + w * s, z - u * s + w * c) for u, w in corners])

    def energy(self, mass, roll_inertia, g):
        """Mechanical energy per sample, ½ m v² + ½ I_xx ω² + m g z_CG [J] (constant within a phase)."""
        return (0.5 * mass * (self.cg_vy ** 2 + self.cg_vz ** 2) + 0.5 * roll_inertia * self.roll_rate ** 2
                + mass * g * self.cg_z)


def critical_velocity_180(track, cg_height, body_height, *, roll_inertia, mass, g=STANDARD_GRAVITY,
                          trip_height=0.0):
    r"""Critical lateral speed V2 for a 180° tripped rollover [m/s] (§3.2, eqs 32–46).

    The smallest lateral CG speed above CVS (eq 28) at which the coach, after the trip at A
    (eq 32), the pivot about A (eqs 34–41), a flight if N < 0 (eq 42, ⚑ lift-off is a_z < −g) and the
    plastic impact at the roof corner B (⚑ angular momentum about B conserved, not eqs 43+44 as
    typeset), satisfies criterion (46): ½ (I_xx + m R2²) ω_p2² ≥ m g R2 (1 − sin θ_p).

    Parameters
    ----------
    track : float or array_like
        Track width T [m].
    cg_height : float or array_like
        CG height above the ground H_g [m].
    body_height : float or array_like
        Height of the roof corner above the ground H [m], > H_g.
    roll_inertia : float or array_like
        I_xx about the CG [kg m²].
    mass : float or array_like
        m [kg].
    g : float, default 9.80665
        [m/s²] (Table 1 uses 9.787).
    trip_height : float or array_like, default 0
        Curb height h [m], < H_g: H_g → H_g − h, H → H − h about the curb edge, I_xx unchanged.

    Returns
    -------
    float or ndarray
        V2 [m/s]; ``inf`` if no 180° rollover is found (use :func:`critical_velocity_180_solution`
        for the reason).

    Raises
    ------
    ValueError
        On a non-positive or non-finite parameter, ``body_height <= cg_height`` or
        ``trip_height >= cg_height``, naming the parameter.

    Notes
    -----
    V2 ≥ CVS: a 180° roll first needs the CG over A, so at CVS the energy of eq (26) is the
    least that can start it (V2 = CVS only for squat bodies whose R2 − T/2 is tiny). For a realistic
    coach V2 grows with H at fixed H_g and I_xx: B is farther from the CG, so (i) the roll inertia
    about B, I_xx + m R2², that the impact has to spin up is larger, (ii) the falling CG lands farther
    behind B, and its downward momentum turns the body *back* about B (the term −m (y_CG − y_B) V_z
    of L_B), and (iii) the CG must climb to R2 above B, a higher barrier. All three need more speed.

    Validity: rigid rectangle, no suspension or deformation, the pivot A a hinge while N ≥ 0 (no
    slip), plastic point impacts, flat ground at the pivot level. The paper's lift-off criterion
    (N < 0 of the hinge) lets the released pivot corner sink into the ground just after lift-off at
    moderate speeds (:func:`simulate_rollover` flags it); at V2 of realistic coaches it does not.

    Examples
    --------
    Table 1 with the assumed H = 3.2 m, in km/h (the paper prints 100.368, :data:`PAPER_V2_KMH`):

    >>> v2 = critical_velocity_180(1.9951, 1.083, 3.2, roll_inertia=11529, mass=10138, g=9.787)
    >>> round(v2, 3), round(v2 * 3.6, 2)
    (11.449, 41.22)

    References
    ----------
    .. [1] Wu, Wang & Chen (2024), Symmetry 16, 543, §3.2, eqs (32)–(46).
    """
    names = ("track", "cg_height", "body_height", "roll_inertia", "mass", "trip_height")
    values = (track, cg_height, body_height, roll_inertia, mass, trip_height)
    inputs = np.broadcast_arrays(*(check_finite(n, x) for n, x in zip(names, values)))
    g = float(check_positive("g", g, "m/s^2"))
    if inputs[0].ndim == 0:
        return critical_velocity_180_solution(*(float(x) for x in inputs[:3]), roll_inertia=float(inputs[3]),
                                              mass=float(inputs[4]), g=g, trip_height=float(inputs[5])).value
    out = np.empty(inputs[0].shape)
    for idx in np.ndindex(out.shape):
        t_, hg_, h_, i_, m_, ht_ = (float(x[idx]) for x in inputs)
        out[idx] = critical_velocity_180_solution(t_, hg_, h_, roll_inertia=i_, mass=m_, g=g, trip_height=ht_).value
    return out


def critical_velocity_180_solution(track, cg_height, body_height, *, roll_inertia, mass, g=STANDARD_GRAVITY,
                                   trip_height=0.0, method="analytic", lift_off=True):
    """V2 [m/s] with its status and reason (scalars), see :func:`critical_velocity_180`.

    Parameters
    ----------
    track, cg_height, body_height, roll_inertia, mass, g, trip_height : float
        As in :func:`critical_velocity_180`.
    method : {"analytic", "ode"}
        ``"analytic"`` (fast: closed forms, a bracket on the landmark speeds and brentq) or ``"ode"``
        (every phase with :func:`scipy.integrate.solve_ivp` and events; the cross-check).
    lift_off : bool, default True
        False holds the pivot about A (no lift-off): only the issue's phase 5 remains, the side
        landing. Then a tall body whose L_B = ω (I_xx + m (T²/4 − (H_g − h)(H − H_g))) ≤ 0 has no
        V2 at any speed (``inf``, status :data:`V2_IMPOSSIBLE`), decided without a search. With
        lift-off (the paper's model) such a body still reaches its roof, after a flight.

    Returns
    -------
    V2Solution

    References
    ----------
    .. [1] Wu, Wang & Chen (2024), Symmetry 16, 543, §3.2, eqs (32)–(46).

    Examples
    --------
    >>> sol = critical_velocity_180_solution(1.9951, 1.083, 3.2, roll_inertia=11529, mass=10138, g=9.787)
    >>> sol.status == V2_FOUND, sol.route
    (True, 'lift-off at the trip')
    >>> held = critical_velocity_180_solution(1.9951, 1.083, 3.2, roll_inertia=11529, mass=10138,
    ...                                       g=9.787, lift_off=False)
    >>> held.value, held.status == V2_IMPOSSIBLE
    (inf, True)
    """
    check_choice("method", method, ("analytic", "ode"))
    b = _body(track, cg_height, body_height, roll_inertia=roll_inertia, mass=mass, g=g, trip_height=trip_height)
    backend = _ANALYTIC if method == "analytic" else _ODE
    value, status, reason, route = _solve_v2(b, backend, lift_off=bool(lift_off),
                                             use_closed_form=method == "analytic")
    cvs = _landmarks(b)[0]
    if lift_off and status == V2_FOUND and route != "side landing":
        G = b.k2 + 0.25 * b.T ** 2 - b.a * b.c
        if G <= 0.0:
            reason += ("; without lift-off the side landing could never roll it over B (L_B ≤ 0: "
                       "I_xx/m + T²/4 ≤ (H_g − h)(H − H_g))")
    return V2Solution(float(value), int(status), reason, route, float(cvs))


def body_height_for_v2(v2, track, cg_height, *, roll_inertia, mass, g=STANDARD_GRAVITY, trip_height=0.0,
                       h_max=30.0):
    """The body height H [m] at which :func:`critical_velocity_180` equals ``v2`` [m/s] (NaN if none ≤ h_max).

    V2 grows with H (see :func:`critical_velocity_180`), so this is a scalar root. It shows what the
    paper's printed V2 would require.

    Examples
    --------
    >>> h = body_height_for_v2(PAPER_V2_KMH / 3.6, 1.9951, 1.083, roll_inertia=11529, mass=10138, g=9.787)
    >>> round(h, 1)
    9.8
    """
    v2 = float(check_positive("v2", v2, "m/s"))

    def f(h):
        return critical_velocity_180(track, cg_height, h, roll_inertia=roll_inertia, mass=mass, g=g,
                                     trip_height=trip_height) - v2
    lo = float(cg_height) * 1.01 + 1e-3
    if f(lo) > 0.0 or f(h_max) < 0.0:
        return math.nan
    return brentq(f, lo, h_max, xtol=1e-6)


def simulate_rollover(coach, lateral_speed, *, method="analytic", t_max=None, n_points=400, lift_off=True):
    """The motion after the trip at ``lateral_speed``: time series, events, flags and the outcome.

    Phases: trip at A (eq 32); pivot about a corner (eqs 34–41); flight when N < 0 (eq 42); plastic
    impacts at the landing corner (angular momentum about it conserved); the roof-corner pivot
    (criterion 46); a face landing is an impact at its far corner, and the body comes to rest on the
    face when that corner cannot take the rotation over or the energy left cannot lift the CG over
    either corner of the face (every later rocking impact only loses energy).

    Parameters
    ----------
    coach : rollover.Coach
        Uses ``track``, ``cg_height``, ``body_height``, ``trip_height``, ``mass``, ``g`` and
        ``effective_roll_inertia``; ``coach.check()`` is called.
    lateral_speed : float
        Lateral CG speed at the trip V [m/s], ≥ 0.
    method : {"analytic", "ode"}
        Closed-form phases (elliptic functions for θ(t)) or :func:`scipy.integrate.solve_ivp`.
    t_max : float, optional
        End of the time series [s]. Default: a little after the body comes to rest (at most 30 s).
    n_points : int, default 400
        Number of uniform samples (≥ 2).
    lift_off : bool, default True
        False holds the pivot about A (and every later pivot): no flights.

    Returns
    -------
    RolloverResult

    Notes
    -----
    Validity as :func:`critical_velocity_180`; after the roof-corner impact the motion depends on the
    face rule, which the paper does not have. Anything unexpected is in ``flags``.

    References
    ----------
    .. [1] Wu, Wang & Chen (2024), Symmetry 16, 543, §3.2, eqs (32)–(46).
    .. [2] Housner (1963), Bull. Seism. Soc. Am. 53, 403–417.

    Examples
    --------
    >>> from rollover.coach import Coach
    >>> c = Coach.paper()
    >>> simulate_rollover(c, 3.0).outcome
    'stays upright'
    >>> simulate_rollover(c, 8.0).outcome
    'on its side (90°)'
    >>> simulate_rollover(c, 12.0).outcome
    'on its roof (180°)'
    """
    for name in ("track", "cg_height", "body_height", "trip_height", "mass", "g", "effective_roll_inertia"):
        if not hasattr(coach, name):
            raise ValueError(f"coach must be a rollover.Coach (missing {name!r})")
    if hasattr(coach, "check"):
        coach.check()
    V = float(check_nonnegative("lateral_speed", lateral_speed, "m/s"))
    check_choice("method", method, ("analytic", "ode"))
    n_points = int(check_finite("n_points", n_points))
    if n_points < 2:
        raise ValueError(f"n_points must be >= 2 (got {n_points})")
    if t_max is not None:
        t_max = float(check_positive("t_max", t_max, "s"))
    b = _body(coach.track, coach.cg_height, coach.body_height, roll_inertia=coach.effective_roll_inertia,
              mass=coach.mass, g=coach.g, trip_height=coach.trip_height)
    backend = _ANALYTIC if method == "analytic" else _ODE
    chain = _run_chain(b, V, backend, need_time=True, lift_off=bool(lift_off))
    flags = list(chain.flags)
    ends = [s.t1 for s in chain.steps if math.isfinite(s.t1)]
    t_last = max(ends) if ends else 0.0
    if t_max is None:
        t_end = min(30.0, t_last + max(0.25, 0.1 * t_last)) if chain.face is not None else min(30.0, t_last)
        if t_end <= 0.0:
            t_end = 0.25
    else:
        t_end = t_max
    if chain.face is not None and chain.steps[-1].t0 > t_end:
        flags.append(f"the body comes to rest at t = {chain.steps[-1].t0:.3g} s, after t_max; the outcome is "
                     f"that of the whole motion")
    if chain.truncated:
        flags.append("motion not followed to rest (impact limit or integration horizon)")
    t = np.linspace(0.0, t_end, n_points)
    series = _evaluate(b, chain.steps, t)
    face = chain.face
    if face is None:
        face = int(round(float(series[0][-1]) / _HALF_PI))
    # the outcome is the rollover the coach went through (the paper's 90° / 180° rollover, the sense
    # of CVS and V2); where it comes to rest is `resting_on`
    top = chain.max_roll
    outcome = OUTCOME_ROOF if top >= math.pi - 1e-9 else (OUTCOME_SIDE if top >= _HALF_PI - 1e-9 else OUTCOME_UPRIGHT)
    resting = _FACES[face % 4]
    expected = {OUTCOME_UPRIGHT: 0, OUTCOME_SIDE: 1, OUTCOME_ROOF: 2}[outcome]
    if face != expected:
        flags.append(f"rolled through {math.degrees(top):.0f}° and came to rest on the {resting} "
                     f"(roll {math.degrees(face * _HALF_PI):.0f}°)")
    events = tuple(RolloverEvent(float(te), kind, (CORNERS[k] if k >= 0 else None), float(ph), detail,
                                 float(w1), float(w2))
                   for kind, te, k, ph, detail, w1, w2 in chain.events)
    return RolloverResult(t=t, roll_angle=series[0], roll_rate=series[1], cg_y=series[2], cg_z=series[3] + b.ht,
                          cg_vy=series[4], cg_vz=series[5], phase=series[6], segment=series[7],
                          events=events, flags=tuple(flags),
                          outcome=outcome, resting_on=resting, max_roll=float(top),
                          margin=float(chain.margin) if chain.margin_corner >= 0 else math.nan,
                          lateral_speed=V, method=method, track=b.T, cg_height=b.hg, body_height=b.H,
                          trip_height=b.ht)


def _evaluate(b, steps, t):
    """Time series (roll, rate, y, z, vy, vz, phase) of the chain's steps at times t (pivot frame)."""
    n = t.size
    phi, om, y, z, vy, vz = (np.full(n, np.nan) for _ in range(6))
    phase = np.empty(n, dtype=object)
    t0s = np.array([s.t0 for s in steps])
    idx = np.clip(np.searchsorted(t0s, t, side="right") - 1, 0, len(steps) - 1)
    for j in np.unique(idx):
        s = steps[j]
        sel = idx == j
        tau = t[sel] - s.t0
        if s.kind == "pivot" and s.t1 <= s.t0:      # zero-length pivot (immediate lift-off or landing)
            tau = np.zeros_like(tau)
        if s.kind == "pivot":
            k = s.corner
            R = b.R[k]
            off = s.psi0 - s.phi0
            if s.motion is None:
                ps, w = np.full(tau.size, s.psi0), np.full(tau.size, s.om0)
            elif isinstance(s.motion, _Pendulum):
                ps, w = s.motion.state(tau)
                ps = s.psi0 + np.arctan2(np.sin(ps - s.psi0), np.cos(ps - s.psi0))
            else:
                yy = s.motion(tau)
                ps, w = yy[0] + off, yy[1]
            phi[sel], om[sel] = ps - off, w
            y[sel], z[sel] = s.yp - R * np.cos(ps), R * np.sin(ps)
            vy[sel], vz[sel] = w * R * np.sin(ps), w * R * np.cos(ps)
            phase[sel] = PHASE_ROOF_PIVOT if k in (1, 2) else PHASE_PIVOT
        elif s.kind == "flight":
            y0, z0, vy0, vz0 = s.state0
            if s.motion is None:
                phi[sel], om[sel] = s.phi0 + s.om0 * tau, s.om0
                y[sel], z[sel] = y0 + vy0 * tau, z0 + vz0 * tau - 0.5 * b.g * tau * tau
                vy[sel], vz[sel] = vy0, vz0 - b.g * tau
            else:
                yy = s.motion(tau)
                y[sel], z[sel], vy[sel], vz[sel], phi[sel], om[sel] = yy
            phase[sel] = PHASE_FLIGHT
        else:
            ry, rz = b.rel(s.corner, s.phi0)
            phi[sel], om[sel] = s.phi0, 0.0
            y[sel], z[sel] = s.yp - ry, -rz
            vy[sel], vz[sel] = 0.0, 0.0
            phase[sel] = PHASE_REST
    return phi, om, y, z, vy, vz, phase.astype(str), idx



def paper_findings(coach):
    """§3.2's printed slips with numbers for ``coach`` (dicts with the fields of ``rollover.Finding``).

    Examples
    --------
    >>> from rollover.coach import Coach
    >>> [f["key"] for f in paper_findings(Coach.paper())]
    ['eq33-swap', 'liftoff-sign', 'eq43-44-momentum', 'liftoff-dip', 'table2-v2']
    """
    b = _body(coach.track, coach.cg_height, coach.body_height, roll_inertia=coach.effective_roll_inertia,
              mass=coach.mass, g=coach.g, trip_height=coach.trip_height)
    sol = critical_velocity_180_solution(b.T, b.hg, b.H, roll_inertia=b.inertia, mass=b.m, g=b.g,
                                         trip_height=b.ht)
    v2 = sol.value
    out = []
    w2 = (v2 if math.isfinite(v2) else sol.cvs) * b.a / b.ip[0]
    vy, vz = trip_velocity_components(w2, b.T, b.a)
    vyp, vzp = trip_velocity_components_printed(w2, b.T, b.a)
    out.append(dict(
        key="eq33-swap", where="§3.2, eq (33)", title="CG velocity after the trip: components swapped",
        printed="V_z = ω2 R1 sin θ10, V_y = ω2 R1 cos θ10",
        ours="V_y = ω2 R1 sin θ10 = ω2 H_g, V_z = ω2 R1 cos θ10 = ω2 T/2 (eqs 37, 40; v = ω × r about A)",
        explanation=f"At V2 (ω2 = {w2:.4g} rad/s) eq (33) gives V_y = {vyp:.4g}, V_z = {vzp:.4g} m/s; "
                    f"eqs (37)/(40) give V_y = {vy:.4g}, V_z = {vz:.4g} m/s. We use (37)/(40).",
        numbers=dict(omega2=w2, vy=vy, vz=vz, vy_printed=vyp, vz_printed=vzp)))
    out.append(dict(
        key="liftoff-sign", where="§3.2, after eq (41)", title="Lift-off condition: inequality reversed",
        printed="'the vehicle satisfies a_z > −g; that is, N < 0'",
        ours="N = m (a_z + g) < 0 ⇔ a_z < −g",
        explanation="As printed, a coach standing still (a_z = 0 > −g) would be airborne. N < 0 is the "
                    "condition meant; we use it.", numbers={}))
    chain = _run_chain(b, v2 * (1.0 + 1e-9), _ANALYTIC, stop_at_roof=True, need_time=False) \
        if math.isfinite(v2) else None
    nums = {}
    text = "no roof-corner impact at these parameters"
    if chain is not None and chain.impact:
        w1, vy1, vz1, th, w_ok = chain.impact
        w_pr = float(roof_corner_impact_printed(w1, vy1, vz1, th, roll_inertia=b.inertia, mass=b.m, radius=b.R2))
        m_ok = float(rollover_margin(w_ok, th, roll_inertia=b.inertia, mass=b.m, radius=b.R2, g=b.g))
        m_pr = float(rollover_margin(w_pr, th, roll_inertia=b.inertia, mass=b.m, radius=b.R2, g=b.g))
        nums = dict(omega_p1=w1, v_py1=vy1, v_pz1=vz1, theta_p=th, omega_p2=w_ok, omega_p2_printed=w_pr,
                    margin=m_ok, margin_printed=m_pr)
        text = (f"At V2 the impact at B has ω_p1 = {w1:.4g} rad/s, θ_p = {math.degrees(th):.1f}°: conservation "
                f"gives ω_p2 = {w_ok:.4g} rad/s (criterion 46 just met), eqs (43)+(44) as typeset give "
                f"{w_pr:.4g} rad/s (margin {m_pr:+.3g} instead of 0).")
    out.append(dict(
        key="eq43-44-momentum", where="§3.2, eqs (43)–(44)",
        title="Impact at the roof corner: angular momentum about B not conserved as typeset",
        printed="I_xx (ω_p1 − ω_p2) = P_y R2 sin θ_p − P_z R2 cos θ_p, with V_py2 = ω_p2 R2 sin θ_p, "
                "V_pz2 = ω_p2 R2 cos θ_p",
        ours="(I_xx + m R2²) ω_p2 = I_xx ω_p1 + m R2 (V_py1 sin θ_p + V_pz1 cos θ_p)",
        explanation="Eliminating P_y, P_z from the printed system gives a denominator I_xx + m R2² cos 2θ_p, "
                    "not the inertia about B, for any sign convention of ω or θ_p; the third line of (43) "
                    "needs −(P_y sin θ_p + P_z cos θ_p). " + text, numbers=nums))
    cvs, v_lift, v_trip = _landmarks(b)
    v_rise = math.sqrt(b.g / b.a) * b.ip[0] / b.a      # A accelerates up in free flight: R1 ω² sin θ10 > g
    lo = max(min(v_lift, v_trip), cvs)
    out.append(dict(
        key="liftoff-dip", where="§3.2, eqs (41)–(42)",
        title="Lift-off by N < 0 lets the released wheel sink into the ground",
        printed="'the vehicle is no longer in contact with the ground … follows a parabolic motion'",
        ours="flagged: at a lift-off during the pivot the free-flight acceleration of A is −g κ cos²θ < 0",
        explanation=f"Releasing a hinged pivot where N = 0 leaves the pivot corner accelerating downward, so "
                    f"it sinks below the ground until the rotation lifts it. For this coach that happens for "
                    f"V from {lo:.3g} m/s ({lo * 3.6:.3g} km/h) up to {v_rise:.3g} m/s ({v_rise * 3.6:.3g} km/h), "
                    f"where the trip itself throws A upward (R1 ω2² sin θ10 > g). V2 = {v2:.4g} m/s is "
                    f"{'above' if v2 > v_rise else 'inside'} that band. A consistent model would add a sliding "
                    f"phase; the paper's is kept and the dip reported by simulate_rollover.",
        numbers=dict(v_from=lo, v_to=v_rise)))
    h_need = body_height_for_v2(PAPER_V2_KMH / 3.6, b.T, b.hg, roll_inertia=b.inertia, mass=b.m, g=b.g,
                                trip_height=b.ht)
    out.append(dict(
        key="table2-v2", where="§3.2, Table 2", title="V2 = 100.368 km/h is not reproducible",
        printed=f"V2 = {PAPER_V2_KMH} km/h (no body height H given)",
        ours=f"V2 = {v2 * 3.6:.2f} km/h ({v2:.4g} m/s) at H = {b.H:g} m",
        explanation=(f"V2 grows with H; the printed value needs H ≈ {h_need:.2f} m for this CG and inertia "
                     f"— {h_need / b.hg:.1f} × H_g, not a coach." if math.isfinite(h_need) else
                     "No body height up to 30 m gives the printed value.") + " " + sol.reason,
        numbers=dict(v2=v2, body_height_needed=h_need)))
    return out
