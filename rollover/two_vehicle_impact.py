r"""§2.2 of the paper: critical impact force when another vehicle strikes the coach (eqs 15–24).

The striking vehicle applies F_Ty (horizontal) and F_Tz (vertical) at the point P, at height H_p
and (for F_Tz) lever arm T about the far wheel A; the ground friction is F_Tf (eq 15). With
k_Gy = F_Ty/(m g), k_Gz = F_Tz/(m g), k_f = F_Tf/(m g) and

.. math:: k_{Gyz} = k_{Gy}\frac{H_p}{T} + k_{Gz},\qquad M_D = m g T (k_{Gyz} - \tfrac12),

eq (15c) gives θ'' = M_D / I_D with I_D = I_xx + m(T²/4 + H_g²) (the inertia about A).

Three variants of the energy balance are offered (see ``docs/two_vehicle_impact.md``):

``"printed"``
    Eq (24) exactly as printed, in SI units. ⚑ It is dimensionally inconsistent: the lateral term
    :math:`\frac{1}{mT^2}(V_{y0}/g - (k_{Gy}-k_f)Δt)^2` has units s²/(kg m²) while every other term
    is in s², because eq (22) lacks a factor I_D²/I_E on :math:`m V_{y1}^2`. The printed results
    therefore depend on the unit of mass: in kg the lateral term is ~10⁻⁵ of its consistent size.
``"energy-consistent"``
    The paper's own energy balance, ½ I_D ω1² + ½ m V_z1² + ½ m V_y1² = m g (R1 − H_g − z1),
    with the factor restored. With ρ = I_D/I_E, I_E = I_D + m T²/4, λ = I_D²/(m T² I_E):

    .. math::

        (k_{Gyz}-\tfrac12)^2Δt^2 + \tfrac{ρ}{2}(k_{Gyz}-\tfrac12)Δt^2
        + λ\left(\frac{V_{y0}}{g} - (k_{Gy}-k_f)Δt\right)^2 = \frac{2λ(R_1 - H_g)}{g}.

``"rigid-pivot"``
    What eq (15c) really implies: the coach pivots about A, whose kinetic energy is ½ I_D ω1²
    alone (I_D already contains the CG's translation about A; adding ½ m V_z1² and ½ m V_y1²
    counts it twice). With x = k_Gyz − ½ and K_A = 2 I_D (R1 − H_g)/(m g T²):

    .. math:: x^2Δt^2 + \tfrac12 xΔt^2 = K_A,\qquad x = -\tfrac14 + \sqrt{\tfrac1{16} + K_A/Δt^2},

    so V_y0 and the friction drop out.

The paper plots k_Gy with k_Gz = 0 (``component="y"``) and k_Gz with k_Gy = 0 (``component="z"``).

References
----------
.. [1] Wu, X.; Wang, Z.; Chen, S. Critical Impact Force and Rollover Velocity of Coach Tripped
   Rollover. Symmetry 2024, 16, 543, §2.2, eqs (15)–(24).
"""
from __future__ import annotations

import numpy as np

from ._validation import check_choice, check_nonnegative, check_positive
from .critical_speed import STANDARD_GRAVITY
from .domain import classify, larger_root
from .geometry import pivot_radius

__all__ = [
    "VARIANTS",
    "COMPONENTS",
    "two_vehicle_critical_force",
    "two_vehicle_critical_force_solution",
    "two_vehicle_energy_coefficients",
    "two_vehicle_zero_moment_force",
]

#: The energy balances offered for §2.2.
VARIANTS = ("printed", "energy-consistent", "rigid-pivot")
#: "y": k_Gy with k_Gz = 0; "z": k_Gz with k_Gy = 0.
COMPONENTS = ("y", "z")


def two_vehicle_energy_coefficients(track, cg_height, roll_inertia, mass, g=STANDARD_GRAVITY):
    """The constants of eqs (22)–(24) and of the consistent variants.

    Returns
    -------
    dict
        ``rho`` = I_D/I_E [-]; ``lam`` = λ = I_D²/(m T² I_E) [-]; ``printed_lateral`` = 1/(m T²)
        [1/(kg m²)], the lateral coefficient as printed in eq (24); ``rhs`` = 2λ(R1 − H_g)/g [s²],
        the right side of eq (24) (printed and consistent alike); ``k_a`` = K_A =
        2 I_D (R1 − H_g)/(m g T²) [s²], the rigid-pivot right side.

    Examples
    --------
    >>> c = two_vehicle_energy_coefficients(2.0, 1.0, 1.0, 1.0, g=10.0)
    >>> round(float(c["rho"]), 6), round(float(c["lam"]), 6)
    (0.75, 0.5625)
    """
    track, cg_height, roll_inertia, mass = (np.asarray(v, dtype=float) for v in
                                            (track, cg_height, roll_inertia, mass))
    r1 = pivot_radius(track, cg_height)
    i_d = roll_inertia + mass * r1**2
    i_e = i_d + mass * track**2 / 4.0
    lam = i_d**2 / (mass * track**2 * i_e)
    return dict(
        rho=i_d / i_e,
        lam=lam,
        printed_lateral=1.0 / (mass * track**2),
        rhs=2.0 * lam * (r1 - cg_height) / g,
        k_a=2.0 * i_d * (r1 - cg_height) / (mass * g * track**2),
    )


def two_vehicle_zero_moment_force(component, *, track, impact_height):
    """Force coefficient at which the roll moment about A vanishes, k_Gyz = ½ [-] (eq 15c, M_D = 0).

    k_Gy = T/(2 H_p) for ``component="y"`` (k_Gz = 0), k_Gz = ½ for ``"z"`` (k_Gy = 0). Below it the
    impact does not lift the far wheels at all; critical forces lie above it.

    Examples
    --------
    >>> float(two_vehicle_zero_moment_force("y", track=2.0, impact_height=0.8))
    1.25
    >>> two_vehicle_zero_moment_force("z", track=2.0, impact_height=0.8)
    0.5
    """
    check_choice("component", component, COMPONENTS)
    track = check_positive("track", track, "m")
    impact_height = check_positive("impact_height", impact_height, "m")
    return 0.5 * track / impact_height if component == "y" else 0.5


def two_vehicle_critical_force_solution(duration, lateral_speed, *, component, track, cg_height,
                                        impact_height, roll_inertia, mass, g=STANDARD_GRAVITY,
                                        friction=0.0, variant="printed"):
    """Critical two-vehicle force coefficient (k_Gy or k_Gz) with its domain classification.

    Same parameters as :func:`two_vehicle_critical_force`.

    Returns
    -------
    rollover.domain.CriticalForce
        ``status`` is OUTSIDE_MODEL where the root gives k_Gyz <= ½ (a roll moment <= 0 about A),
        ALWAYS_ROLLS where the quadratic has no real root.

    Examples
    --------
    >>> sol = two_vehicle_critical_force_solution([0.1], 0.0, component="z", track=2.0, cg_height=1.0,
    ...     impact_height=0.8, roll_inertia=1.0, mass=1.0, g=10.0, variant="rigid-pivot")
    >>> sol.reason.tolist()
    ['critical force exists']
    """
    dt = check_positive("duration", duration, "s")
    v = check_nonnegative("lateral_speed", lateral_speed, "m/s")
    check_choice("component", component, COMPONENTS)
    check_choice("variant", variant, VARIANTS)
    check_positive("track", track, "m")
    check_positive("cg_height", cg_height, "m")
    impact_height = check_positive("impact_height", impact_height, "m")
    check_positive("roll_inertia", roll_inertia, "kg m^2")
    check_positive("mass", mass, "kg")
    check_positive("g", g, "m/s^2")
    friction = check_nonnegative("friction", friction)
    c = two_vehicle_energy_coefficients(track, cg_height, roll_inertia, mass, g)
    # k_Gyz = p u, with u the unknown (k_Gy or k_Gz); q = 1 when u also changes the lateral speed.
    p, q = (impact_height / np.asarray(track, dtype=float), 1.0) if component == "y" else (1.0, 0.0)
    dt, v = np.broadcast_arrays(dt, v)
    if variant == "rigid-pivot":
        x = -0.25 + np.sqrt(1.0 / 16.0 + c["k_a"] / dt**2)
        root = (x + 0.5) / p
        return classify(root, p * root > 0.5)
    lateral = c["lam"] if variant == "energy-consistent" else c["printed_lateral"]
    rho = c["rho"]
    w = v / g + friction * dt
    # Expand (p u - ½)² Δt² + (ρ/2)(p u - ½) Δt² + L (w - q u Δt)² - rhs = 0 in powers of u.
    a = p**2 * dt**2 + lateral * q**2 * dt**2
    b = (rho / 2.0 - 1.0) * p * dt**2 - 2.0 * lateral * w * q * dt
    cc = (0.25 - rho / 4.0) * dt**2 + lateral * w**2 - c["rhs"]
    root = larger_root(a, b, cc)
    return classify(root, p * root > 0.5)


def two_vehicle_critical_force(duration, lateral_speed, *, component, track, cg_height, impact_height,
                               roll_inertia, mass, g=STANDARD_GRAVITY, friction=0.0, variant="printed"):
    r"""Critical force coefficient of a two-vehicle impact, k_Gy (k_Gz = 0) or k_Gz (k_Gy = 0) [-] (§2.2).

    Parameters
    ----------
    duration : float or array_like
        Collision duration Δt [s], > 0.
    lateral_speed : float or array_like
        Lateral speed of the struck coach V_y0 [m/s], >= 0 (broadcasts against ``duration``).
    component : {"y", "z"}
        "y": horizontal force coefficient k_Gy = F_Ty/(m g) with F_Tz = 0;
        "z": vertical force coefficient k_Gz = F_Tz/(m g) with F_Ty = 0.
    track, cg_height : float
        T and H_g [m].
    impact_height : float or array_like
        Height of the collision point H_p [m], > 0 (broadcasts, e.g. a column of H_p values).
    roll_inertia : float
        I_xx about the CG [kg m²].
    mass : float
        m [kg].
    g : float, default 9.80665
        [m/s²].
    friction : float, default 0
        Ground friction coefficient of the impact, k_f = F_Tf/(m g) [-].
    variant : {"printed", "energy-consistent", "rigid-pivot"}
        Which energy balance (module docstring): eq (24) as printed (dimensionally inconsistent),
        the paper's balance with the missing I_D²/I_E restored, or the rigid pivot about A.

    Returns
    -------
    ndarray
        k_Gy or k_Gz [-]; NaN where no critical force exists (ask
        :func:`two_vehicle_critical_force_solution` why).

    Examples
    --------
    >>> kw = dict(track=1.9951, cg_height=1.083, impact_height=0.8, roll_inertia=11529, mass=10138, g=9.787)
    >>> round(float(two_vehicle_critical_force(0.1, 0.0, component="z", variant="rigid-pivot", **kw)), 3)
    2.833

    References
    ----------
    .. [1] Wu, Wang & Chen (2024), Symmetry 16, 543, eqs (15)–(24).
    """
    return two_vehicle_critical_force_solution(
        duration, lateral_speed, component=component, track=track, cg_height=cg_height,
        impact_height=impact_height, roll_inertia=roll_inertia, mass=mass, g=g, friction=friction,
        variant=variant).value
