"""Time V2 (§3.2, the 180° critical speed) for one vehicle with both implementations.

The Table 1 coach with the assumed H = 3.2 m. The semi-analytic path (closed forms, algebraic
lift-off, safe-step landing search, a bracket on landmark speeds and brentq) is what the app uses;
the solve_ivp path integrates every phase with events and is the cross-check. Prints the median time
of each, their ratio and the two V2 values, all measured in this one run. Asserts nothing (shared,
noisy machines).

    python benchmarks/bench_rollover_180.py
"""
from __future__ import annotations

import statistics
import time

from rollover.coach import Coach
from rollover.rollover_180 import critical_velocity_180_solution


def timed(fn, repeats):
    fn()                                   # warm-up (imports, caches)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), out


def main():
    c = Coach.paper()
    kw = dict(roll_inertia=c.effective_roll_inertia, mass=c.mass, g=c.g, trip_height=c.trip_height)

    def analytic():
        return critical_velocity_180_solution(c.track, c.cg_height, c.body_height, **kw)

    def ode():
        return critical_velocity_180_solution(c.track, c.cg_height, c.body_height, method="ode", **kw)

    t_a, t_a_min, sol_a = timed(analytic, 200)
    t_o, t_o_min, sol_o = timed(ode, 7)
    print(f"V2 for {c.name}, H = {c.body_height:g} m")
    print(f"  semi-analytic: {t_a * 1e3:8.3f} ms median ({t_a_min * 1e3:.3f} ms best of 200)   "
          f"V2 = {sol_a.value:.10f} m/s = {sol_a.value_kmh:.4f} km/h")
    print(f"  solve_ivp    : {t_o * 1e3:8.3f} ms median ({t_o_min * 1e3:.3f} ms best of 7)     "
          f"V2 = {sol_o.value:.10f} m/s")
    print(f"  ratio solve_ivp / semi-analytic: {t_o / t_a:.0f}×   "
          f"relative difference of V2: {abs(sol_o.value - sol_a.value) / sol_a.value:.1e}")


if __name__ == "__main__":
    main()
