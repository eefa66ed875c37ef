r"""The flight after a lift-off at the trip, where its first contact is certainly the roof corner B.

After a lift-off at the trip itself (released at roll 0, pivot A at the ground, CG at H_p = H_g − h
above it moving with ω R1 (sin θ10, cos θ10) = ω (H_p, T/2), eqs 32/37/40), the corner heights of
the flight (eq 42) written in the roll ψ = ω t are, with W = H − H_g (roof above the CG) and
q = g / (2 ω²):

.. math::

    z_A &= H_p (1 - \cos\psi) + \tfrac{T}{2}(\psi - \sin\psi) - q\psi^2, \\
    z_B &= H_p + \tfrac{T}{2}(\psi - \sin\psi) + W\cos\psi - q\psi^2, \\
    z_D &= z_B + T\sin\psi, \qquad z_C = z_A + T\sin\psi, \qquad z_B - z_A = (H - h)\cos\psi .

So the speed enters only through q (checked with sympy in ``tests/test_rollover_180_trip_flight.py``),
and three facts certify where the flight first touches the ground:

1. **Nothing touches in (0, π/2]** when z_B(π/2) = z_A(π/2) = H_p + (T/2)(π/2 − 1) − q π²/4 > 0 and
   (T/2)(2 − π/2) < (π/2) W + 2 H_p:

   - B: z_B/ψ² − q has the sign of z_B, and d(z_B/ψ²)/dψ · ψ³ = (T/2) a(ψ) − W b(ψ) − 2 H_p with
     a = 2 sin ψ − ψ − ψ cos ψ increasing to 2 − π/2 and b = ψ sin ψ + 2 cos ψ decreasing to π/2, so
     under the inequality z_B/ψ² decreases on (0, π/2] and stays above its value at π/2, which is > q.
   - A: z_A/ψ² = H_p c(ψ) + (T/2) s(ψ) with c = (1 − cos ψ)/ψ², s = (ψ − sin ψ)/ψ²; −c'/s' increases
     from 0 to 1 on (0, π/2], so z_A/ψ² first rises from H_p/2 and then at most falls once
     (unimodal). The released A may start below the ground (q > H_p/2: the dip of
     :mod:`.flight`), but once above it, it stays above up to π/2, where z_A/ψ² = z_B/ψ² > q.
     Nor can it land on a watched approach before re-emerging: it is ignored until then.
   - D is above B on [0, π] (T sin ψ ≥ 0). C: z_C/ψ² = H_p c(ψ) + (T/2)(ψ + sin ψ)/ψ², both parts
     decreasing, so z_C > 0 on (0, π/2] when z_C(π/2) = z_B(π/2) + T > 0 (implied by the above;
     checked in the second case below, where A is under the ground and C could touch first).
2. **On [π/2, π] the lowest corner is B** (z_A − z_B = −(H − h) cos ψ ≥ 0, z_D − z_B = T sin ψ ≥ 0,
   z_C ≥ z_A).
3. So the first contact in (0, π] is the first zero of z_B on [π/2, π] — one function, searched
   with the safe steps of :mod:`.flight` from roll π/2.
4. **B lands first before roll 90° with A under the ground** when z_B(π/2) ≤ 0 (B's zero is the one
   of the decreasing z_B/ψ² in (0, π/2]), q = g/(2ω²) exceeds an upper bound of z_A/ψ² over (0, π/2]
   (:func:`released_corner_level_bound`: A never re-emerges before 90°, the general search ignores it)
   and z_C(π/2) > 0; then the search runs from roll 0. Where the search does not land by roll π, or
   the certificate does not hold, the general four-corner search (:mod:`.vector_chain`) decides.

The same landing (corner, time to round-off) as the general search, for a fraction of the work: it
is what makes the array V2 fast (most lifting vehicles leave the ground at the trip).

References
----------
.. [1] Wu, X.; Wang, Z.; Chen, S. Critical Impact Force and Rollover Velocity of Coach Tripped
   Rollover. Symmetry 2024, 16, 543, §3.2, eqs (32), (37), (40), (42).
"""
from __future__ import annotations

import math

import numpy as np

from .constants import CORNER_B, HALF_PI
from .flight import corner_height_rate, local_safe_step, safe_step

__all__ = ["certified_b_landing", "trip_flight_certificate", "first_contact_on_b", "released_corner_level_bound"]

#: a(π/2) and b(π/2) of the certificate (see the module docstring)
_A_MAX, _B_MIN = 2.0 - HALF_PI, HALF_PI
#: relative margin of the certificate's inequalities (they are decided on rounded numbers)
_CERT_MARGIN = 1e-9
_MAX_STEPS = 64


def _released_corner_table(n=64):
    """c(ψ) = (1 − cos ψ)/ψ² and s(ψ) = (ψ − sin ψ)/ψ² at ψ_i = i π/(2n), i = 0..n (series near 0)."""
    psi = np.linspace(0.0, HALF_PI, n + 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(psi < 1e-2, 0.5 - psi**2 / 24.0 + psi**4 / 720.0, (1.0 - np.cos(psi)) / psi**2)
        s = np.where(psi < 1e-2, psi / 6.0 - psi**3 / 120.0, (psi - np.sin(psi)) / psi**2)
    return c, s


_C_TABLE, _S_TABLE = _released_corner_table()


def released_corner_level_bound(track, pivot_height):
    """An upper bound of z_A/ψ² = H_p c(ψ) + (T/2) s(ψ) over (0, π/2] [m] (c decreases, s increases, so on
    [ψ_i, ψ_(i+1)] it is at most H_p c(ψ_i) + (T/2) s(ψ_(i+1))): while q = g/(2ω²) exceeds it, the
    released corner A stays below the ground up to roll 90°."""
    return np.max(pivot_height[..., None] * _C_TABLE[:-1] + 0.5 * track[..., None] * _S_TABLE[1:], axis=-1)


def trip_flight_certificate(track, pivot_height, roof_above_cg, height_at_quarter_turn, level, level_bound):
    """Which of this module's certified cases holds for a flight released at the trip (arrays of bool):
    ``above`` — no corner touches before roll 90° (fact 1), B is the first to land, on [π/2, π];
    ``below`` — B lands by roll 90° (z_B(π/2) ≤ 0, z_B/ψ² decreasing) with A still below the ground
    all along (q = ``level`` [m] above :func:`released_corner_level_bound`, ``level_bound``) and C
    above it (fact 4).

    Parameters
    ----------
    track, pivot_height, roof_above_cg : ndarray
        T, H_p = H_g − h, W = H − H_g [m].
    height_at_quarter_turn : ndarray
        z_B at roll π/2 of the flight, H_p + (T/2)(π/2 − 1) − q π²/4 [m].
    level, level_bound : ndarray
        q = g/(2ω²) and the bound of :func:`released_corner_level_bound` [m].
    """
    scale = pivot_height + roof_above_cg + track
    geometry = 0.5 * track * _A_MAX < _B_MIN * roof_above_cg + 2.0 * pivot_height - _CERT_MARGIN * scale
    above = geometry & (height_at_quarter_turn > _CERT_MARGIN * scale)
    c_up = height_at_quarter_turn + track > _CERT_MARGIN * scale             # z_C(π/2) > 0
    below = geometry & ~above & c_up & (level > level_bound * (1.0 + _CERT_MARGIN))
    return above, below


def first_contact_on_b(u, w, radius, cg_z, v_z, roll0, omega, g, start_roll):
    """First zero [s] of the height of corner B (body offset ``u``, ``w``, distance ``radius`` from the CG)
    in a flight (CG from ``cg_z`` with rate ``v_z``, roll from ``roll0`` at rate ``omega``), searched from
    roll ``start_roll`` up to roll π with the safe steps of :func:`.flight.safe_step`/:func:`.flight.local_safe_step`
    and the final Newton step of the general search.

    Returns (t, found); ``found`` False where the search reaches roll π, or its step budget, first.
    """
    n = cg_z.size
    t_out, found = np.full(n, np.nan), np.zeros(n, dtype=bool)
    t = (start_roll - roll0) / omega
    t_end = (math.pi - roll0) / omega
    curvature = g + radius * omega * omega
    idx = np.arange(n)
    for _ in range(_MAX_STEPS):
        if idx.size == 0:
            break
        roll = roll0 + omega * t
        z_cg, vz_cg = cg_z + (v_z - 0.5 * g * t) * t, v_z - g * t
        z, dz = corner_height_rate(u, w, np.sin(roll), np.cos(roll), z_cg, vz_cg, omega)
        down = z <= 1e-11
        if down.any():
            newton = down & (dz < 0.0) & (z > 0.0)
            t_down = np.where(newton, t + z / np.where(newton, -dz, 1.0), t)
            t_out[idx[down]], found[idx[down]] = t_down[down], True
        step = local_safe_step(z, dz, z - z_cg, radius, omega, g, safe_step(z, dz, curvature))
        t_next = t + step
        # not down, still before roll π, and moving: go on (the rest is left to the general search)
        go = ~down & (t_next <= t_end) & (step > 1e-15 * (1.0 + t))
        idx, t = idx[go], t_next[go]
        u, w, radius, cg_z, v_z, roll0, omega, g, t_end, curvature = (
            x[go] for x in (u, w, radius, cg_z, v_z, roll0, omega, g, t_end, curvature))
    return t_out, found


def certified_b_landing(b, cg_z, v_z, roll0, omega):
    """Landing time [s] on B of the flights of :class:`.vector_chain.BodyArrays` ``b`` released at the trip
    (``roll0`` = 0) where one of this module's certificates holds and B lands by roll π.

    Returns (t, ok); where ``ok`` is False the general search must decide (t is NaN there).
    """
    n = cg_z.size
    t_out, ok = np.full(n, np.nan), np.zeros(n, dtype=bool)
    quarter = (HALF_PI - roll0) / omega
    z_cg = cg_z + (v_z - 0.5 * b.g * quarter) * quarter
    u, w = b.corner_u[CORNER_B], b.corner_w[CORNER_B]
    z_quarter = corner_height_rate(u, w, 1.0, 0.0, z_cg, 0.0, omega)[0]        # z_B = z_A at roll π/2
    above, below = trip_flight_certificate(b.track, b.pivot_height, b.roof_above_cg, z_quarter,
                                           0.5 * b.g / (omega * omega), b.released_level_bound)
    trip = (roll0 == 0.0) & (omega > 0.0)
    i = np.flatnonzero(trip & (above | below))
    if i.size:
        start = np.where(above[i], HALF_PI, 0.0)     # from roll 90° where nothing can touch before it
        t, found = first_contact_on_b(u[i], w[i], b.corner_radius[CORNER_B][i], cg_z[i], v_z[i], roll0[i],
                                      omega[i], b.g[i], start)
        t_out[i], ok[i] = t, found
    return t_out, ok
