"""The closed forms CVS (eq 28) and V2 (eqs 32–46) against an independent rigid-body engine (MuJoCo).

The engine knows nothing of eqs (25)–(46); it sees a box with the coach's mass, I_xx and CG sliding
onto a fixed edge. These tests check (i) that the engine behaves as the idealisation says where it
should (angular momentum about the edge through the trip impulse, energy in the free pivot, the
energy lost at the trip) and (ii) that its critical speeds agree with ours: CVS within 1 %, V2 within
2 %, on the paper coach and on seeded random coach-like vehicles, with 0, 5 and 15 cm curbs.

Without ``mujoco`` the tests are skipped, except under ``CI=true``, where they must run (as the
browser tests must, see ``conftest.py``).
"""
from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest

from rollover import Coach
from rollover.critical_speed import critical_sliding_velocity
from rollover.geometry import pivot_radius
from rollover.rollover_180 import critical_velocity_180, simulate_rollover


def _mujoco_missing_reason():
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return "the optional 'mujoco' package is not installed (pip install 'rollover[engine]')"
    return None


@pytest.fixture(scope="module", autouse=True)
def _need_mujoco():
    reason = _mujoco_missing_reason()
    if reason:
        if os.environ.get("CI"):
            pytest.fail(f"engine tests must run in CI: {reason}")
        pytest.skip(reason)


@pytest.fixture(scope="module")
def engine():
    from rollover import engine
    return engine


PAPER = Coach.paper()


def _vehicle(c, trip_height=None):
    return dict(track=c.track, cg_height=c.cg_height, body_height=c.body_height,
                roll_inertia=c.effective_roll_inertia, mass=c.mass, g=c.g,
                trip_height=c.trip_height if trip_height is None else trip_height)


def random_coaches(n, seed=13):
    """Coach-like vehicles: m 3–25 t, T 1.6–2.6 m, H_g 0.8–1.6 m, k1 0.25–0.6, H = H_g + 1.2–2.2 m."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        m, T, hg = rng.uniform(3000, 25000), rng.uniform(1.6, 2.6), rng.uniform(0.8, 1.6)
        k1, dh = rng.uniform(0.25, 0.6), rng.uniform(1.2, 2.2)
        out.append(Coach(mass=m, track=T, cg_height=hg, inertia_source="k1", k1=k1, body_height=hg + dh, g=9.80665))
    return out


def test_import_rollover_does_not_import_mujoco():
    code = "import sys, rollover; assert 'mujoco' not in sys.modules and 'rollover.engine' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_model_has_the_vehicle_inertia_and_cg(engine):
    import mujoco
    v = _vehicle(PAPER, 0.15)
    model = mujoco.MjModel.from_xml_string(engine.engine_model_xml(**v))
    body = model.body("coach")
    assert body.mass[0] == pytest.approx(PAPER.mass, rel=1e-12)
    assert body.inertia[0] == pytest.approx(PAPER.roll_inertia, rel=1e-12)  # I_xx about the CG
    assert np.allclose(body.ipos, 0.0)  # the body frame (joints) is at the CG
    data = mujoco.MjData(model)
    data.qpos[:] = (0.0, PAPER.cg_height, 0.0)
    mujoco.mj_forward(model, data)
    # corner spheres touch the box outline: A's sphere is tangent to z = 0 and y = T/2 from the CG
    a = data.geom("A")
    r = model.geom("A").size[0]
    assert a.xpos[2] - r == pytest.approx(0.0, abs=1e-12)
    assert a.xpos[1] + r == pytest.approx(PAPER.track / 2, abs=1e-12)


@pytest.mark.parametrize("trip_height", [0.0, 0.15])
@pytest.mark.parametrize("factor", [1.02, 2.4])
def test_trip_conserves_angular_momentum_about_the_edge(engine, trip_height, factor):
    """Eq (25)/(32): the trip impulse passes through the edge, so it leaves L_E unchanged.

    L_E(t) − L_E(0) minus the angular impulse of gravity and of the road contacts (which act over the
    few ms the soft trip lasts) is the edge's own share: it must vanish. Measured: ≤ 5e-4 L_E(0).
    """
    v = _vehicle(PAPER, trip_height)
    V = factor * critical_sliding_velocity(v["track"], v["cg_height"], roll_inertia=v["roll_inertia"],
                                           mass=v["mass"], g=v["g"], trip_height=trip_height)
    run = engine.simulate_engine(**v, lateral_speed=V, decide="cvs",
                                 settings=engine.EngineSettings(sample_every=1, t_max=0.05))
    lever = v["cg_height"] - trip_height
    L0 = v["mass"] * V * lever
    assert run.angular_momentum_edge[0] == pytest.approx(L0, rel=1e-12)
    t_end = run.diagnostics["trip_end"]
    assert t_end is not None and t_end < 0.01  # a plastic trip: the edge point at rest within 10 ms
    i = np.searchsorted(run.t, t_end + 0.005)
    edge_share = run.angular_momentum_edge[i] - L0 - run.other_angular_impulse[i]
    assert abs(edge_share) < 1e-3 * L0
    # the kinetic energy the trip takes is the idealisation's, ½ m V² (1 − m (H_g−h)²/I_D)
    i_d = v["roll_inertia"] + v["mass"] * pivot_radius(v["track"], lever) ** 2
    loss = 0.5 * v["mass"] * V ** 2 * (1.0 - v["mass"] * lever ** 2 / i_d)
    assert run.energy[0] - run.energy[i] == pytest.approx(loss, rel=1e-3)  # measured ≤ 2e-4


@pytest.mark.parametrize("trip_height", [0.0, 0.15])
def test_energy_is_conserved_in_the_free_pivot(engine, trip_height):
    """Eqs (26)/(34): no losses between the trip and the side landing (measured ≤ 0.05 % of the barrier)."""
    v = _vehicle(PAPER, trip_height)
    V = 1.02 * critical_sliding_velocity(v["track"], v["cg_height"], roll_inertia=v["roll_inertia"],
                                         mass=v["mass"], g=v["g"], trip_height=trip_height)
    run = engine.simulate_engine(**v, lateral_speed=V, decide="cvs", settings=engine.EngineSettings(sample_every=2))
    lever = v["cg_height"] - trip_height
    barrier = v["mass"] * v["g"] * (pivot_radius(v["track"], lever) - lever)
    pivot = (run.t > run.diagnostics["trip_end"] + 0.005) & (run.roll < math.radians(80.0))
    assert pivot.sum() > 100
    energy = run.energy[pivot]
    assert (energy.max() - energy.min()) < 2e-3 * barrier
    assert run.diagnostics["lift_off"] is None  # below 7.4 m/s the coach stays on the edge


def test_outcomes_and_faces_follow_the_model(engine):
    """Upright below CVS, side between CVS and V2, roof above V2, carried over at 13 m/s (as the model).

    The model rests on the roof up to 11.85 m/s (1.035 V2) and carries over beyond; the engine rests
    on the roof at 1.035 V2 and carries over at 1.04 V2 (11.91 m/s).
    """
    v = _vehicle(PAPER, 0.0)
    cvs = critical_sliding_velocity(v["track"], v["cg_height"], roll_inertia=v["roll_inertia"], mass=v["mass"], g=v["g"])
    v2 = critical_velocity_180(v["track"], v["cg_height"], v["body_height"], roll_inertia=v["roll_inertia"],
                               mass=v["mass"], g=v["g"])
    cases = [(0.9 * cvs, engine.OUTCOME_UPRIGHT, "upright"), (1.1 * cvs, engine.OUTCOME_SIDE, "side"),
             (0.97 * v2, engine.OUTCOME_SIDE, "side"), (1.02 * v2, engine.OUTCOME_ROOF, "roof")]
    for V, outcome, face in cases:
        run = engine.simulate_engine(**v, lateral_speed=V)
        assert (run.outcome, run.final_face, run.stopped) == (outcome, face, "at rest"), V
    run = engine.simulate_engine(**v, lateral_speed=13.0)
    model = simulate_rollover(PAPER, 13.0)
    assert run.outcome == model.outcome == engine.OUTCOME_OTHER_SIDE  # over the roof onto the other side
    assert run.max_roll > math.radians(265.0) and run.final_face == "side"
    assert run.diagnostics["lift_off"] is not None  # lifts off at the trip above 7.67 m/s, as the model


def test_lift_off_where_the_model_lifts_off(engine):
    """Table 1: the model's coach leaves the ground from 7.365 m/s (eq 41, N < 0), at the trip from 7.67 m/s.

    The engine's stays on the edge at 7.2 m/s and flies (touches nothing for 10 ms) a few degrees after
    the trip at 7.8 m/s; the flag of the model agrees at both speeds.
    """
    v = _vehicle(PAPER, 0.0)
    s = engine.EngineSettings(t_max=2.5)
    for V, lifts in ((7.2, False), (7.8, True)):
        run = engine.simulate_engine(**v, lateral_speed=V, settings=s)
        lift = run.diagnostics["lift_off"]
        assert (lift is not None) is lifts, V
        assert any(e.kind == "lift-off" for e in simulate_rollover(PAPER, V).events) is lifts, V
        if lifts:
            assert lift[1] < math.radians(6.0)  # just after the trip, as the model's at the trip


def test_overdamped_contact_makes_the_roof_corner_impact_plastic(engine):
    """Why solref_dampratio = 4: with critical damping (1) the roof corner B rebounds (~0.9 m/s) at V2."""
    v = _vehicle(PAPER, 0.05)
    v2 = critical_velocity_180(v["track"], v["cg_height"], v["body_height"], roll_inertia=v["roll_inertia"],
                               mass=v["mass"], g=v["g"], trip_height=0.05)
    s = engine.EngineSettings()
    plastic = engine.simulate_engine(**v, lateral_speed=1.02 * v2, settings=s, decide="v2")
    bouncy = engine.simulate_engine(**v, lateral_speed=1.02 * v2, settings=s.replace(solref_dampratio=1.0), decide="v2")
    # stopped once past the roof (decide="v2"): not followed to rest
    assert plastic.outcome == bouncy.outcome == "rolls at least 180°"
    assert plastic.stopped == bouncy.stopped == "decided"
    assert plastic.diagnostics["bounces"] == []
    assert [b[1] for b in bouncy.diagnostics["bounces"]][:1] == ["B"] and bouncy.diagnostics["bounces"][0][2] > 0.3


CASES = ([("paper", PAPER, h) for h in (0.0, 0.05, 0.15)]
         + [(f"random{i}", c, (0.0, 0.05, 0.15)[i % 3]) for i, c in enumerate(random_coaches(6))])


# the paper coach at h = 0 is the vehicle of the command line's and the dashboard's real engine checks: its
# runs are shared with theirs on one worker (conftest.shared_engine_runs)
PARAMS = [pytest.param(n, c, h, id=f"{n}-h{h}",
                       marks=[pytest.mark.xdist_group("paper_coach_engine")] if (n, h) == ("paper", 0.0) else [])
          for n, c, h in CASES]


@pytest.mark.parametrize("name,coach,trip_height", PARAMS)
def test_engine_critical_speeds_agree_with_ours(engine, name, coach, trip_height, shared_engine_runs):
    """CVS within 1 %, V2 within 2 % (measured over 33 cases in docs/engine.md)."""
    c = Coach(**{k: getattr(coach, k) for k in ("mass", "track", "cg_height", "roll_inertia", "k1", "inertia_source",
                                                "body_height", "g")}, trip_height=trip_height)
    result = engine.engine_check(c, epsilon=0.02, rtol=4e-3)
    for kind, tol in (("cvs", 0.01), ("v2", 0.02)):
        r = result[kind]
        assert math.isfinite(r["ours"]) and math.isfinite(r["engine"]), (kind, r)
        assert abs(r["ratio"] - 1.0) < tol, (kind, r)
        assert r["bracket"] is True and r["below"] is False and r["above"] is True, (kind, r)
        # nothing the idealisation leaves out shows up at the bracket speeds beyond the soft contact's
        # few-mm penetration: no slip along the edge, no rebound of the landing corner
        assert not any("slid" in n or "bounce: B" in n or "bounce: D" in n for n in r["notes"]), (kind, r["notes"])
    assert result["run_time_s"] > 0.0


def test_bad_input_names_the_parameter(engine):
    v = _vehicle(PAPER, 0.0)
    with pytest.raises(ValueError, match="lateral_speed"):
        engine.simulate_engine(**v, lateral_speed=-1.0)
    with pytest.raises(ValueError, match="body_height"):
        engine.simulate_engine(**{**v, "body_height": 1.0}, lateral_speed=5.0)
    with pytest.raises(ValueError, match="trip_height"):
        engine.simulate_engine(**{**v, "trip_height": 1.2}, lateral_speed=5.0)
    with pytest.raises(ValueError, match="kind"):
        engine.engine_critical_speed("v3", **v)
    with pytest.raises(ValueError, match="epsilon"):
        engine.engine_check(PAPER, epsilon=0.7)
