"""§2.1: critical obstacle force (eqs 1–14): sympy derivation, an ODE energy check, limits, domain."""
import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from rollover import (ALWAYS_ROLLS, CRITICAL, OUTSIDE_MODEL, critical_sliding_velocity,
                      obstacle_critical_force, obstacle_critical_force_solution, obstacle_min_duration)
from rollover.obstacle_impact import obstacle_energy_residual
from rollover.paper import TABLE1

KW = dict(track=TABLE1["track"], cg_height=TABLE1["cg_height"], roll_inertia=TABLE1["roll_inertia"],
          mass=TABLE1["mass"], g=TABLE1["g"])
T, HG, IXX, M, G = KW["track"], KW["cg_height"], KW["roll_inertia"], KW["mass"], KW["g"]


def _symbols():
    return sp.symbols("m g T H_g I_xx V_y0 Delta_t k_G", positive=True)


def _energy_terms(m, g, t, h, ixx, v, dt, k, half_on_inertia=True, printed_bracket=False):
    """Eqs (7)-(11) substituted into eq (12); returns LHS - RHS."""
    txx = ixx + m * t**2 / 4
    f = k * m * g
    mt = f * h - m * g * t / 2
    w1 = mt / txx * dt                      # (7)
    vz1 = t * mt / (2 * txx) * dt            # (9)
    z1 = t * mt / (4 * txx) * dt**2          # (10)
    vy1 = v - f / m * dt                     # (11)
    rot = (sp.Rational(1, 2) if half_on_inertia else 1) * ixx * w1**2
    lift = (sp.sqrt(t**2 / 4) + h**2 - h - z1) if printed_bracket else (sp.sqrt(t**2 / 4 + h**2) - h - z1)
    return rot + m * vz1**2 / 2 + m * vy1**2 / 2 - m * g * lift


def _eq14(m, g, t, h, ixx, v, dt, k):
    s = t / (2 * h)
    txx = ixx + m * t**2 / 4
    return ((k - s) ** 2 * dt**2 + s * (k - s) * dt**2 + txx / (m * h**2) * (v / g - k * dt) ** 2
            - 2 * txx / (m * g * h) * (sp.sqrt(s**2 + 1) - 1))


def test_eq14_follows_from_corrected_eq12_sympy():
    """With the ½ on I_xx ω1² and the bracket √(T²/4 + H_g²) restored, eq (12) is eq (14) times m²g²H_g²/(2T_xx)."""
    m, g, t, h, ixx, v, dt, k = _symbols()
    txx = ixx + m * t**2 / 4
    corrected = _energy_terms(m, g, t, h, ixx, v, dt, k)
    assert sp.simplify(corrected * 2 * txx / (m**2 * g**2 * h**2) - _eq14(m, g, t, h, ixx, v, dt, k)) == 0


def test_printed_eq12_typos_do_not_give_eq14_sympy():
    """Each typo alone breaks the equivalence, so they are typos, not a different model."""
    m, g, t, h, ixx, v, dt, k = _symbols()
    txx = ixx + m * t**2 / 4
    scale = 2 * txx / (m**2 * g**2 * h**2)
    for kw in (dict(half_on_inertia=False), dict(printed_bracket=True)):
        expr = _energy_terms(m, g, t, h, ixx, v, dt, k, **kw) * scale - _eq14(m, g, t, h, ixx, v, dt, k)
        assert sp.simplify(expr) != 0


def test_root_satisfies_eq14_as_written():
    dt = np.geomspace(1e-3, 1.0, 50)
    for v_kmh in (0, 10, 15):
        k = obstacle_critical_force(dt, v_kmh / 3.6, **KW)
        ok = ~np.isnan(k)
        res = obstacle_energy_residual(k[ok], dt[ok], v_kmh / 3.6, **KW)
        scale = (k[ok] * dt[ok]) ** 2
        assert np.all(np.abs(res) <= 1e-10 * np.maximum(scale, 1e-3))


def _integrate_impact(k, dt, v0):
    """Integrate eqs (1) with the small-angle contact (2) over the impact (second method)."""
    f = k * M * G
    txx = IXX + M * T**2 / 4

    def rhs(_, y):  # y = [y, vy, theta, omega]
        theta_dd = (f * HG - M * G * T / 2) / txx  # (1b)+(1c) with z'' = T/2 θ''
        return [y[1], -f / M, y[3], theta_dd]

    sol = solve_ivp(rhs, (0, dt), [0.0, v0, 0.0, 0.0], rtol=1e-11, atol=1e-13)
    _, vy, theta, omega = sol.y[:, -1]
    vz, z = T / 2 * omega, T / 2 * theta
    kinetic = 0.5 * IXX * omega**2 + 0.5 * M * vz**2 + 0.5 * M * vy**2
    lift = M * G * (math.hypot(T / 2, HG) - HG - z)
    return kinetic - lift


@pytest.mark.parametrize("dt, v_kmh", [(0.01, 0), (0.05, 10), (0.2, 15), (0.3, 5)])
def test_integrated_impact_rolls_just_above_k_plus_and_not_just_below(dt, v_kmh):
    k = float(obstacle_critical_force(dt, v_kmh / 3.6, **KW))
    assert not math.isnan(k)
    assert _integrate_impact(k * 1.001, dt, v_kmh / 3.6) > 0
    assert _integrate_impact(k * 0.999, dt, v_kmh / 3.6) < 0


def test_real_roots_for_every_duration_iff_below_cvs():
    cvs = critical_sliding_velocity(T, HG, roll_inertia=IXX, mass=M, g=G)
    tiny = np.geomspace(1e-6, 1e-3, 5)
    below = obstacle_critical_force_solution(tiny, 0.999 * cvs, **KW)
    above = obstacle_critical_force_solution(tiny, 1.001 * cvs, **KW)
    assert np.all(below.status == CRITICAL)
    assert np.all(above.status == ALWAYS_ROLLS)
    assert np.all(np.isnan(above.value))
    assert obstacle_min_duration(0.999 * cvs, **KW) == 0.0


def test_min_duration_is_where_roots_appear():
    v = 25 / 3.6
    t0 = float(obstacle_min_duration(v, **KW))
    assert t0 > 0
    assert obstacle_critical_force_solution(t0 * 0.999, v, **KW).status == ALWAYS_ROLLS
    assert not np.isnan(obstacle_critical_force_solution(t0 * 1.001, v, **KW).root)


def test_impulse_limit_as_duration_vanishes():
    """k Δt -> [βV/g + √((1+β)γ - βV²/g²)]/(1+β) as Δt -> 0 (leading order of eq 14, by hand)."""
    s = T / (2 * HG)
    txx = IXX + M * T**2 / 4
    beta = txx / (M * HG**2)
    gamma = 2 * txx / (M * G * HG) * (math.sqrt(s * s + 1) - 1)
    for v in (0.0, 2.0, 4.0):
        limit = (beta * v / G + math.sqrt((1 + beta) * gamma - beta * v**2 / G**2)) / (1 + beta)
        dt = np.array([1e-5, 1e-6, 1e-7])
        impulse = obstacle_critical_force(dt, v, **KW) * dt
        assert impulse[-1] == pytest.approx(limit, rel=1e-6)
        assert np.all(np.diff(np.abs(impulse - limit)) < 0)


def test_k_decreases_with_duration_at_zero_speed():
    dt = np.geomspace(1e-3, 0.2, 60)
    k = obstacle_critical_force(dt, 0.0, **KW)
    assert np.all(np.diff(k) < 0)


def test_long_impacts_fall_outside_the_model():
    """For V = 0 the root tends to s/(1+β) < T/(2H_g): a negative roll moment, flagged, not drawn."""
    sol = obstacle_critical_force_solution([10.0, 100.0], 0.0, **KW)
    assert np.all(sol.status == OUTSIDE_MODEL)
    assert np.all(np.isnan(sol.value))
    assert np.all(sol.root < T / (2 * HG))
    assert "roll moment" in sol.reason[0]


def test_mass_cancels_when_inertia_scales_with_mass():
    kw2 = dict(KW, roll_inertia=IXX * 0.5, mass=M * 0.5)
    dt = np.geomspace(1e-3, 1, 20)
    np.testing.assert_allclose(obstacle_critical_force_solution(dt, 3.0, **kw2).root,
                               obstacle_critical_force_solution(dt, 3.0, **KW).root, rtol=1e-12)


def test_broadcasting_and_scalars():
    out = obstacle_critical_force(np.geomspace(0.01, 1, 5)[None, :], np.array([0.0, 2.0])[:, None], **KW)
    assert out.shape == (2, 5)
    assert np.ndim(obstacle_critical_force(0.1, 1.0, **KW)) == 0


@pytest.mark.parametrize("override, name", [
    (dict(duration=0.0), "duration"), (dict(duration=-1.0), "duration"), (dict(duration=np.nan), "duration"),
    (dict(lateral_speed=-1.0), "lateral_speed"), (dict(lateral_speed=np.inf), "lateral_speed"),
    (dict(track=0.0), "track"), (dict(cg_height=-1.0), "cg_height"), (dict(mass=np.nan), "mass"),
    (dict(roll_inertia=0.0), "roll_inertia"), (dict(g=-9.8), "g"),
])
def test_bad_input_names_the_parameter(override, name):
    args = dict(duration=0.1, lateral_speed=1.0)
    kw = dict(KW)
    for key, value in override.items():
        (args if key in args else kw)[key] = value
    with pytest.raises(ValueError, match=name):
        obstacle_critical_force(args["duration"], args["lateral_speed"], **kw)
