"""Time one full dashboard update's worth of critical-force curves (§2.1 and §2.2).

About 20 curves × 400 Δt points: the §2.1 V_y0 family (4 + current) and H_g family (3), the §2.2
k_Gy and k_Gz V_y0 families (2 × 5) and the H_p family (2 × 4). Prints the time per update, once
with one call per curve and once batched by broadcasting a family in one call, and their ratio,
measured in the same run. Asserts nothing (shared, noisy machines).

    python benchmarks/bench_curves.py
"""
from __future__ import annotations

import time

import numpy as np

from rollover import Scenario, from_kmh, obstacle_critical_force_solution, two_vehicle_critical_force_solution
from rollover.paper import PAPER_HG_FAMILY_FACTORS, PAPER_HP_FAMILY, PAPER_VY0_FAMILY_KMH


def per_curve(scenario):
    n = 0
    speeds = [from_kmh(v) for v in PAPER_VY0_FAMILY_KMH] + [scenario.lateral_speed]
    for v in speeds:
        scenario.obstacle_curve(lateral_speed=v); n += 1
    for f in PAPER_HG_FAMILY_FACTORS:
        scenario.obstacle_curve(cg_height=scenario.coach.cg_height * f); n += 1
    for comp in ("y", "z"):
        for v in speeds:
            scenario.two_vehicle_curve(comp, lateral_speed=v); n += 1
        for hp in PAPER_HP_FAMILY + (scenario.coach.impact_height,):
            scenario.two_vehicle_curve(comp, impact_height=hp); n += 1
    return n


def batched(scenario):
    dt = scenario.durations()
    kw = scenario.coach.model_kwargs()
    speeds = np.array([from_kmh(v) for v in PAPER_VY0_FAMILY_KMH] + [scenario.lateral_speed])[:, None]
    obstacle_critical_force_solution(dt, speeds, **kw)
    hg = dict(kw, cg_height=kw["cg_height"] * np.array(PAPER_HG_FAMILY_FACTORS)[:, None])
    obstacle_critical_force_solution(dt, scenario.lateral_speed, **hg)
    hps = np.array(PAPER_HP_FAMILY + (scenario.coach.impact_height,))[:, None]
    for comp in ("y", "z"):
        two_vehicle_critical_force_solution(dt, speeds, component=comp, impact_height=scenario.coach.impact_height,
                                            variant=scenario.variant, **kw)
        two_vehicle_critical_force_solution(dt, scenario.lateral_speed, component=comp, impact_height=hps,
                                            variant=scenario.variant, **kw)


def timeit(fn, arg, repeat=200):
    fn(arg)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(arg)
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main():
    scenario = Scenario(n_durations=400)
    n = per_curve(scenario)
    rows = []
    for variant in ("printed", "energy-consistent", "rigid-pivot"):
        scenario.variant = variant
        a = timeit(per_curve, scenario)
        b = timeit(batched, scenario)
        rows.append((variant, a, b))
    print(f"{n} curves x {scenario.n_durations} durations per update (median of 200)")
    print(f"{'variant':>18} {'per curve [ms]':>15} {'batched [ms]':>13} {'ratio':>6}")
    for variant, a, b in rows:
        print(f"{variant:>18} {a * 1e3:15.3f} {b * 1e3:13.3f} {a / b:6.2f}")


if __name__ == "__main__":
    main()
