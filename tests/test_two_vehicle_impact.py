"""§2.2: two-vehicle critical force (eqs 15–24): derivations of the three variants checked with sympy,
the printed form's mass-unit dependence, invariances and the domain."""
import numpy as np
import pytest
import sympy as sp

from rollover import ALWAYS_ROLLS, CRITICAL, OUTSIDE_MODEL, two_vehicle_critical_force
from rollover import two_vehicle_critical_force_solution as solve
from rollover.paper import TABLE1

KW = dict(track=TABLE1["track"], cg_height=TABLE1["cg_height"], roll_inertia=TABLE1["roll_inertia"],
          mass=TABLE1["mass"], g=TABLE1["g"], impact_height=0.8)


def _impact_state(m, g, t, h, ixx, hp, v, dt, ky, kz, kf):
    """Eqs (18)-(21): state at the end of the impact."""
    i_d = ixx + m * (t**2 / 4 + h**2)
    md = ky * m * g * hp + kz * m * g * t - m * g * t / 2
    w1 = md / i_d * dt                       # (20)
    vz1 = t * md / (2 * i_d) * dt             # (18)
    z1 = t * md / (4 * i_d) * dt**2           # (19)
    vy1 = v - (ky - kf) * g * dt              # (21)
    r1 = sp.sqrt(t**2 / 4 + h**2)
    return i_d, w1, vz1, z1, vy1, r1


SYMS = sp.symbols("m g T H_g I_xx H_p V_y0 Delta_t k_Gy k_Gz k_f", positive=True)


def _stated_consistent(m, g, t, h, ixx, hp, v, dt, ky, kz, kf):
    i_d = ixx + m * (t**2 / 4 + h**2)
    i_e = i_d + m * t**2 / 4
    rho, lam = i_d / i_e, i_d**2 / (m * t**2 * i_e)
    x = ky * hp / t + kz - sp.Rational(1, 2)
    r1 = sp.sqrt(t**2 / 4 + h**2)
    return x**2 * dt**2 + rho / 2 * x * dt**2 + lam * (v / g - (ky - kf) * dt) ** 2 - 2 * lam * (r1 - h) / g


def test_energy_consistent_variant_is_the_papers_energy_balance_sympy():
    """½ I_D ω1² + ½ m V_z1² + ½ m V_y1² = m g (R1 − H_g − z1), times 2 I_D²/(I_E (m g T)²)."""
    m, g, t, h, ixx, hp, v, dt, ky, kz, kf = SYMS
    i_d, w1, vz1, z1, vy1, r1 = _impact_state(*SYMS)
    i_e = i_d + m * t**2 / 4
    balance = i_d * w1**2 / 2 + m * vz1**2 / 2 + m * vy1**2 / 2 - m * g * (r1 - h - z1)
    scaled = balance * 2 * i_d**2 / (i_e * (m * g * t) ** 2)
    assert sp.simplify(scaled - _stated_consistent(*SYMS)) == 0


def test_printed_eq22_lacks_the_factor_on_the_lateral_term_sympy():
    """Eq (22) as printed equals the consistent balance except m V_y1² is missing I_D²/I_E."""
    m, g, t, h, ixx, hp, v, dt, ky, kz, kf = SYMS
    i_d, w1, vz1, z1, vy1, r1 = _impact_state(*SYMS)
    i_e = i_d + m * t**2 / 4
    md = (ky * hp + kz * t) * m * g - m * g * t / 2
    printed22 = (md**2 * dt**2 + m * g * t / 2 * (i_d / i_e) * md * dt**2 + m * vy1**2
                 - 2 * m * g * (r1 - h) * i_d**2 / i_e)
    consistent22 = printed22 - m * vy1**2 + m * vy1**2 * i_d**2 / i_e
    balance = i_d * w1**2 / 2 + m * vz1**2 / 2 + m * vy1**2 / 2 - m * g * (r1 - h - z1)
    assert sp.simplify(consistent22 - balance * 2 * i_d**2 / i_e) == 0
    assert sp.simplify(printed22 - balance * 2 * i_d**2 / i_e) != 0
    # eq (24) is eq (22) divided by (m g T)²; its lateral coefficient is then 1/(m T²) [1/(kg m²)]
    lateral = sp.expand(printed22 / (m * g * t) ** 2).coeff(v, 2)
    assert sp.simplify(lateral - 1 / (m * t**2 * g**2)) == 0


def test_rigid_pivot_variant_sympy():
    """½ I_D ω1² = m g (R1 − H_g − z1) gives x²Δt² + xΔt²/2 = K_A, K_A = 2 I_D (R1 − H_g)/(m g T²)."""
    m, g, t, h, ixx, hp, v, dt, ky, kz, kf = SYMS
    i_d, w1, vz1, z1, vy1, r1 = _impact_state(*SYMS)
    x = ky * hp / t + kz - sp.Rational(1, 2)
    k_a = 2 * i_d * (r1 - h) / (m * g * t**2)
    balance = i_d * w1**2 / 2 - m * g * (r1 - h - z1)
    assert sp.simplify(balance * 2 * i_d / (m * g * t) ** 2 - (x**2 * dt**2 + x * dt**2 / 2 - k_a)) == 0


def _numeric(expr_fn, **vals):
    syms = dict(zip(("m", "g", "T", "H_g", "I_xx", "H_p", "V_y0", "Delta_t", "k_Gy", "k_Gz", "k_f"), SYMS))
    return float(expr_fn(*SYMS).subs({syms[k]: v for k, v in vals.items()}))


@pytest.mark.parametrize("component", ["y", "z"])
def test_energy_consistent_root_solves_the_stated_equation(component):
    vals = dict(m=KW["mass"], g=KW["g"], T=KW["track"], H_g=KW["cg_height"], I_xx=KW["roll_inertia"],
                H_p=0.8, k_f=0.2)
    for dt, v in ((0.05, 1.0), (0.3, 2.0), (0.1, 0.5)):
        k = float(two_vehicle_critical_force(dt, v, component=component, variant="energy-consistent",
                                             friction=0.2, **KW))
        assert not np.isnan(k)
        ky, kz = (k, 0.0) if component == "y" else (0.0, k)
        res = _numeric(_stated_consistent, **vals, V_y0=v, Delta_t=dt, k_Gy=ky, k_Gz=kz)
        assert abs(res) < 1e-9
        # and it is the larger root: a slightly larger force gives more energy than needed
        ky2, kz2 = (k * 1.01, 0.0) if component == "y" else (0.0, k * 1.01)
        assert _numeric(_stated_consistent, **vals, V_y0=v, Delta_t=dt, k_Gy=ky2, k_Gz=kz2) > 0


def test_printed_variant_against_eq24_typed_by_hand():
    """Eq (24) written out in SI with Table 1, H_p = 0.8 m, k_Gz = 0, V_y0 = 20 km/h, Δt = 0.1 s."""
    m, g, t, h, ixx, hp = (KW[k] for k in ("mass", "g", "track", "cg_height", "roll_inertia", "impact_height"))
    i_d = ixx + m * (t**2 / 4 + h**2)
    i_e = i_d + m * t**2 / 4
    v, dt = 20 / 3.6, 0.1

    def eq24(ky):
        x = ky * hp / t - 0.5
        rhs = 2 / (m * g * t) * (np.sqrt(0.25 + (h / t) ** 2) - h / t) * i_d**2 / i_e
        return x**2 * dt**2 + 0.5 * (i_d / i_e) * x * dt**2 + (v / g - ky * dt) ** 2 / (m * t**2) - rhs

    k = float(two_vehicle_critical_force(dt, v, component="y", variant="printed", **KW))
    assert abs(eq24(k)) < 1e-12
    assert eq24(k * 1.001) > 0 > eq24(k * 0.999)


def test_printed_depends_on_the_mass_unit_consistent_do_not():
    """Expressing m and I_xx in tonnes (÷1000) changes eq (24) only through 1/(m T²)."""
    tonnes = dict(KW, mass=KW["mass"] / 1000, roll_inertia=KW["roll_inertia"] / 1000)
    dt = np.geomspace(0.01, 1.0, 9)
    v = 20 / 3.6
    for variant, should_change in (("printed", True), ("energy-consistent", False), ("rigid-pivot", False)):
        kg = solve(dt, v, component="y", variant=variant, **KW).root
        t = solve(dt, v, component="y", variant=variant, **tonnes).root
        changed = not np.allclose(kg, t, rtol=1e-9, equal_nan=True)
        assert changed == should_change, variant


def test_printed_variant_barely_sees_the_lateral_speed():
    """Why the paper finds 'V_y0 has little impact on k_Gz/k_Gy' (Figs 10–17): the 1/(m T²) slip."""
    dt = np.geomspace(0.01, 1.0, 9)
    k10 = two_vehicle_critical_force(dt, 10 / 3.6, component="z", variant="printed", **KW)
    k40 = two_vehicle_critical_force(dt, 40 / 3.6, component="z", variant="printed", **KW)
    assert np.max(np.abs(k40 / k10 - 1)) < 1e-3
    c10 = solve(dt, 10 / 3.6, component="z", variant="energy-consistent", **KW)
    c40 = solve(dt, 40 / 3.6, component="z", variant="energy-consistent", **KW)
    assert np.count_nonzero(c40.status == CRITICAL) < np.count_nonzero(c10.status == CRITICAL) or \
        np.all(c40.status == ALWAYS_ROLLS)


def test_rigid_pivot_closed_form_and_independence_of_speed_and_friction():
    m, g, t, h, ixx, hp = (KW[k] for k in ("mass", "g", "track", "cg_height", "roll_inertia", "impact_height"))
    r1 = np.hypot(t / 2, h)
    i_d = ixx + m * r1**2
    k_a = 2 * i_d * (r1 - h) / (m * g * t**2)
    dt = np.geomspace(1e-3, 1, 11)
    kyz = 0.25 + np.sqrt(1 / 16 + k_a / dt**2)
    for v, kf in ((0.0, 0.0), (10.0, 0.5)):
        np.testing.assert_allclose(two_vehicle_critical_force(dt, v, component="z", variant="rigid-pivot",
                                                              friction=kf, **KW), kyz, rtol=1e-12)
        np.testing.assert_allclose(two_vehicle_critical_force(dt, v, component="y", variant="rigid-pivot",
                                                              friction=kf, **KW), kyz * t / hp, rtol=1e-12)


def test_higher_impact_point_needs_less_horizontal_force():
    """k_Gy H_p/T is the lever: at fixed k_Gyz, k_Gy ∝ 1/H_p (rigid-pivot) and falls with H_p in all."""
    dt = np.array([0.05, 0.2])
    for variant in ("printed", "energy-consistent", "rigid-pivot"):
        ks = [two_vehicle_critical_force(dt, 0.5, component="y", variant=variant, **dict(KW, impact_height=hp))
              for hp in (0.6, 0.8, 1.0)]
        assert np.all(ks[0] > ks[1]) and np.all(ks[1] > ks[2]), variant


def test_impulse_limit():
    for variant in ("printed", "energy-consistent", "rigid-pivot"):
        dt = np.array([1e-6, 1e-7])
        imp = two_vehicle_critical_force(dt, 0.5, component="z", variant=variant, **KW) * dt
        assert imp[0] == pytest.approx(imp[1], rel=1e-4), variant


def test_domain_classification():
    # A vertical force gives no lateral impulse: with the consistent balance a fast-sliding coach has
    # more lateral energy than the lift needs, so every impact "rolls" it (an artefact the UI explains).
    fast = solve([0.01, 0.1], 40 / 3.6, component="z", variant="energy-consistent", **KW)
    assert np.all(fast.status == ALWAYS_ROLLS)
    # A long horizontal push: the lateral energy the force itself gives is counted as lifting energy,
    # so the root falls to a negative roll moment (k_Gyz < ½): outside the model.
    long = solve([0.8, 2.0], 0.5, component="y", variant="energy-consistent", friction=0.2, **KW)
    assert np.all(long.status == OUTSIDE_MODEL)
    assert np.all(long.root * KW["impact_height"] / KW["track"] <= 0.5) and np.all(np.isnan(long.value))
    # the vertical component approaches ½ from above for long impacts: still a critical force
    vertical = solve([2.0, 5.0], 1.0, component="z", variant="energy-consistent", **KW)
    assert np.all(vertical.status == CRITICAL) and np.all(vertical.value > 0.5)


@pytest.mark.parametrize("override, name", [
    (dict(component="x"), "component"), (dict(variant="fixed"), "variant"),
    (dict(impact_height=0.0), "impact_height"), (dict(friction=np.nan), "friction"), (dict(friction=-0.1), "friction"),
    (dict(track=-2.0), "track"), (dict(mass=0.0), "mass"),
])
def test_bad_input_names_the_parameter(override, name):
    kw = dict(KW, component="y", variant="printed")
    kw.update(override)
    with pytest.raises(ValueError, match=name):
        two_vehicle_critical_force(0.1, 1.0, **kw)
    with pytest.raises(ValueError, match="duration"):
        two_vehicle_critical_force(-0.1, 1.0, **dict(KW, component="y"))
