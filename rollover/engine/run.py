"""One engine run: :func:`simulate_engine` (build, step loop with its stop rules, samples, result)."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .._validation import check_choice, check_nonnegative
from ..critical_speed import STANDARD_GRAVITY
from .model import _check_vehicle, _import_mujoco, engine_model_xml
from ..outcome import QUARTER_TURN, motion_outcome
from .settings import _CORNERS, _ROOF_DECIDED, _SIDE_DECIDED, _SURFACES, ROLL_TOLERANCE, EngineSettings

@dataclass
class EngineRun:
    """One engine run (MuJoCo) of the coach sliding onto the trip edge.

    Attributes
    ----------
    lateral_speed : float
        V_y0 [m/s].
    max_roll : float
        Largest roll angle reached [rad] (0 upright, π/2 side, π roof).
    final_roll : float
        Roll angle at the end [rad].
    final_face : str
        Face it ended on: "upright", "side" or "roof" (:data:`FACES`); "moving" if not at rest.
    outcome : str
        What the run ends in, by the model's rule and words (:func:`rollover.outcome.motion_outcome`):
        the face it rests on, or "rolls at least" the quarter turns ``max_roll`` reached (within 5°,
        the contact compliance) when it stopped before rest.
    stopped : str
        "at rest", "decided" (a ``decide`` run stopped once the outcome was certain) or "t_max".
    diagnostics : dict
        What the idealisation ignores: ``penetration`` (largest depth [m] of each corner A–D and the
        shell below a surface), ``edge_drift`` (largest displacement [m] of the body point at A, from
        the end of the trip while the body touches the edge: slip of the pivot plus contact compliance),
        ``lift_off`` (time [s] and roll [rad] when the body left the edge and flew, touching
        nothing, before the side landed, or None), ``bounces`` (list of (t [s], geom, separation
        speed [m/s]) for contacts ending faster than ``bounce_speed`` soon after they began),
        ``trip_end`` (time [s] the body point at A came to rest), ``steps``.
    t, roll, roll_rate, cg_y, cg_z, cg_vy, cg_vz : ndarray
        Sampled traces [s, rad, rad/s, m, m, m/s, m/s] (CG position relative to the trip point A,
        the foremost line of the edge capsule at the trip height, where the shell's corner sticks).
    energy : ndarray
        Kinetic + potential energy from MuJoCo (``mj_energyPos/Vel``) [J].
    angular_momentum_edge : ndarray
        Angular momentum about the trip point A, roll positive, L_E = I_xx ω + m (r × v) [kg m²/s].
    other_angular_impulse : ndarray
        Cumulative angular impulse about A of every force but the edge contact (gravity, road
        and shoulder contacts) [kg m²/s]; L_A − L_A(0) − this is the edge contact's share (rectangle
        rule over the samples: use ``sample_every=1`` to test it).
    edge_force : ndarray
        Total normal force of the edge contact [N].
    wall_time : float
        Run time [s].
    """

    lateral_speed: float
    max_roll: float
    final_roll: float
    final_face: str
    outcome: str
    stopped: str
    diagnostics: dict
    t: np.ndarray
    roll: np.ndarray
    roll_rate: np.ndarray
    cg_y: np.ndarray
    cg_z: np.ndarray
    cg_vy: np.ndarray
    cg_vz: np.ndarray
    energy: np.ndarray
    angular_momentum_edge: np.ndarray
    other_angular_impulse: np.ndarray
    edge_force: np.ndarray
    wall_time: float



def _face_of(roll):
    """Face the body rests on at roll angle ``roll`` [rad]."""
    quarter = int(round(roll / (math.pi / 2))) % 4
    return ("upright", "side", "roof", "side")[quarter]


def _outcome_of(max_roll, final_roll, at_rest):
    """The model's outcome rule (:func:`rollover.outcome.motion_outcome`) with the engine's roll tolerance."""
    resting = int(round(final_roll / QUARTER_TURN)) if at_rest else None
    return motion_outcome(max_roll, resting, tolerance=ROLL_TOLERANCE)


def simulate_engine(track, cg_height, body_height, *, roll_inertia, mass, lateral_speed, g=STANDARD_GRAVITY,
                    trip_height=0.0, settings=None, decide=None):
    """Run the coach in MuJoCo from sliding at ``lateral_speed`` onto the trip edge until it settles.

    The engine reproduces the motion of §3.1–§3.2 (trip, eq 25/32; pivot, eqs 34–41; flight, eq 42;
    roof-corner impact, eqs 43–46) without using any of those equations.

    Parameters
    ----------
    track, cg_height, body_height : float
        T, H_g, H [m].
    roll_inertia : float
        I_xx about the CG [kg m²].
    mass : float
        m [kg].
    lateral_speed : float
        Lateral CG speed V_y0 at the trip [m/s], ≥ 0.
    g : float, default 9.80665
        [m/s²].
    trip_height : float, default 0
        Edge height h [m], < H_g.
    settings : EngineSettings, optional
    decide : {None, "cvs", "v2"}
        None: run until at rest (or ``t_max``). "cvs"/"v2": stop as soon as it is certain whether the
        coach reaches its side/roof (used by the bisection).

    Returns
    -------
    EngineRun

    References
    ----------
    .. [1] Wu, Wang & Chen (2024), Symmetry 16, 543, §3.1–§3.2.
    """
    mujoco = _import_mujoco()
    T, Hg, H, I, m, g, h = _check_vehicle(track, cg_height, body_height, roll_inertia, mass, g, trip_height)
    V = float(check_nonnegative("lateral_speed", lateral_speed, "m/s"))
    if decide is not None:
        check_choice("decide", decide, (None, "cvs", "v2"))
    s = settings or EngineSettings()
    model, data = _build(mujoco, T, Hg, H, I, m, g, h, V, s)
    recorder = _Recorder(mujoco, model, data, I=I, m=m, g=g, h=h, V=V, settings=s)
    t0 = time.perf_counter()
    step, max_roll, stopped = _step_loop(mujoco, model, data, recorder, s, decide, I=I, m=m, g=g, H=H)
    return _engine_run(V, data, recorder, step, max_roll, stopped, time.perf_counter() - t0)


def _trip_point_y(s):
    """y [m] of the trip point A: the foremost line of the edge capsule at the trip height."""
    return -s.edge_radius * math.cos(math.radians(s.edge_contact_angle))


def _build(mujoco, T, Hg, H, I, m, g, h, V, s):
    """The MuJoCo model and data at t = 0: the coach ``approach_gap`` before the edge, sliding at V [m/s]."""
    model = mujoco.MjModel.from_xml_string(engine_model_xml(T, Hg, H, roll_inertia=I, mass=m, g=g,
                                                            trip_height=h, settings=s))
    data = mujoco.MjData(model)
    data.qpos[:] = (_trip_point_y(s) - T / 2 - s.approach_gap, Hg, 0.0)
    data.qvel[:] = (V, 0.0, 0.0)
    mujoco.mj_forward(model, data)
    return model, data


def _decided(decide, phi, om, t, max_roll):
    """Whether a ``decide`` run may stop: past the side (roof), or turned back before it got there."""
    if decide == "cvs":
        # turned back before the CG passed over A
        return phi > _SIDE_DECIDED or (om < 0.0 and t > 0.02)
    if decide == "v2":
        # turned back from B, or never got over A
        return phi > _ROOF_DECIDED or (om < 0.0 and (max_roll > math.radians(95.0)
                                                     or (t > 0.02 and max_roll < _SIDE_DECIDED)))
    return False


def _step_loop(mujoco, model, data, recorder, s, decide, *, I, m, g, H):
    """Step until decided (``decide``), at rest or at ``t_max``: (last step, largest roll [rad], why it stopped)."""
    dt = model.opt.timestep
    n_max = int(math.ceil(s.t_max / dt))
    every = max(1, int(s.sample_every))
    settle_steps = int(math.ceil(s.settle_time / dt))
    ke_rest = s.settle_energy * m * g * H
    qpos, qvel = data.qpos, data.qvel
    max_roll, still, stopped = 0.0, 0, "t_max"
    recorder.sample(0)
    for step in range(1, n_max + 1):
        mujoco.mj_step(model, data)
        phi = qpos.item(2)  # Python floats: the same doubles, cheaper arithmetic than NumPy scalars
        _, vz, om = qvel.tolist()
        if phi > max_roll:
            max_roll = recorder.max_roll = phi
        if step % every == 0:
            recorder.sample(step)
        if decide is not None and _decided(decide, phi, om, data.time, max_roll):
            stopped = "decided"
            break
        # rest: no roll and no heave (on the frictionless road a lateral drift never stops)
        ke = 0.5 * I * om * om + 0.5 * m * vz * vz
        still = still + 1 if ke < ke_rest else 0
        if still >= settle_steps and data.time > 0.05:
            stopped = "at rest"
            break
    if step % every:
        recorder.sample(step)
    return step, max_roll, stopped


class _Recorder:
    """The traces and diagnostics of one run, sampled every ``sample_every`` steps (:meth:`sample`)."""

    def __init__(self, mujoco, model, data, *, I, m, g, h, V, settings):
        self.mujoco, self.model, self.data = mujoco, model, data
        self.I, self.m, self.g, self.h, self.V, self.s = I, m, g, h, V, settings
        self.dt = model.opt.timestep
        self.geom_name = [model.geom(i).name for i in range(model.ngeom)]
        self.edge_id = self.geom_name.index("edge")
        self.body_geoms = set(range(model.ngeom)) - {self.geom_name.index(n) for n in _SURFACES}
        # the trip point A: where the shell's corner first touches the edge capsule (its foremost line,
        # at the trip height); the corner sticks there, so it is the pivot of the idealisation
        self.y_a = _trip_point_y(settings)
        self.cols = {k: [] for k in ("t", "roll", "om", "y", "z", "vy", "vz", "E", "L", "J", "Fe")}
        self.penetration = {k: 0.0 for k in (*_CORNERS, "shell")}
        self.bounces, self.lift_off = [], None
        self.in_contact = {}         # geom id -> (pos, normal, surface, start time) of its last contact
        self.edge_lost = None        # (t, roll) since when the body touches nothing
        self.edge_point_body = None  # body coordinates of A when the trip ended
        self.trip_end, self.edge_drift = None, 0.0
        self.last_sample = 0         # step of the previous sample, for the angular impulse
        self.J_other = 0.0
        self.max_roll = 0.0          # kept up to date by the step loop (the lift-off rule reads it)
        self.force6 = np.zeros(6)

    def point_velocity(self, p):
        """Velocity (y, z) [m/s] of the body point at world (y, z) ``p``."""
        return np.array(self._point_velocity(p))

    def _point_velocity(self, p):
        """:meth:`point_velocity` as two floats (called at every sample: no array)."""
        # v = v_G + ω (r_z, −r_y) for a roll rate ω about −x, r = p − G (world y, z)
        y, z, _ = self.data.qpos.tolist()
        vy, vz, om = self.data.qvel.tolist()
        ry, rz = p[0] - y, p[1] - z
        return vy + om * rz, vz - om * ry

    def sample(self, step):
        """Record the state after ``step`` and update the diagnostics."""
        data, y_a, h = self.data, self.y_a, self.h
        y, z, phi = data.qpos.tolist()  # Python floats: the same doubles, cheaper arithmetic
        vy, vz, om = data.qvel.tolist()
        ry, rz = y - y_a, z - h  # CG relative to the trip point A
        L = self.I * om + self.m * (rz * vy - ry * vz)
        # torque about the edge (roll positive) of gravity and of the non-edge contacts
        tau, Fe, now = self._contacts(self.m * self.g * ry)
        # rectangle rule over the steps since the last sample (exact to O(dt) with sample_every = 1)
        self.J_other += tau * self.dt * (step - self.last_sample)
        self.last_sample = step
        self._ended_contacts(now)
        self._lift_off_and_pivot(now, y, z, phi, om)
        energy = data.energy[0] + data.energy[1]
        for k, v in zip(self.cols, (data.time, phi, om, y - y_a, z - h, vy, vz, energy, L, self.J_other, Fe)):
            self.cols[k].append(float(v))

    def _contacts(self, tau):
        """Penetrations; ``tau`` plus the torque about A of the non-edge contacts [N m], the edge's normal force [N]."""
        mujoco, model, data, force6 = self.mujoco, self.model, self.data, self.force6
        geom_name, body_geoms, edge_id, in_contact = self.geom_name, self.body_geoms, self.edge_id, self.in_contact
        Fe, now = 0.0, {}
        ncon = data.ncon
        if ncon == 0:
            return tau, Fe, now
        # the contacts' fields as arrays, read once (a per-contact struct costs more than its few numbers)
        contacts = data.contact
        geom1, geom2, dist = contacts.geom1.tolist(), contacts.geom2.tolist(), contacts.dist.tolist()
        frames, positions = contacts.frame, contacts.pos
        for i in range(ncon):
            g1, g2 = geom1[i], geom2[i]
            body_g = g2 if g2 in body_geoms else g1
            surf = g1 if body_g == g2 else g2
            name = geom_name[body_g]
            self.penetration[name] = max(self.penetration[name], -dist[i])
            mujoco.mj_contactForce(model, data, i, force6)
            frame = frames[i].reshape(3, 3)
            f_world = frame.T @ force6[:3]
            if body_g == g1:  # the force is on geom2; the body is geom1
                f_world = -f_world
            p = positions[i]
            if surf == edge_id:
                Fe += force6[0]
            else:
                tau += (p[2] - self.h) * f_world[1] - (p[1] - self.y_a) * f_world[2]
            start = in_contact[body_g][3] if body_g in in_contact else float(data.time)
            now[body_g] = ((p[1], p[2]), frame[0, 1:].copy(), surf, start)
        return tau, Fe, now

    def _ended_contacts(self, now):
        """Contacts that ended since the last sample: a bounce, or nothing to report."""
        data, s = self.data, self.s
        for gid, (p, normal, surf, start) in self.in_contact.items():
            if gid not in now:
                v_sep = abs(float(self.point_velocity(p) @ normal))
                if surf == self.edge_id:
                    continue  # the edge lets go at lift-off, or chatters while A takes over near 90°
                if self.trip_end is None or start < self.trip_end:
                    continue  # a wheel the trip lifts off the road
                if data.time - start < s.bounce_window and v_sep > s.bounce_speed:
                    self.bounces.append((float(data.time), self.geom_name[gid], v_sep))
        self.in_contact.clear()
        self.in_contact.update(now)

    def _lift_off_and_pivot(self, now, y, z, phi, om):
        """Lift-off (eq 42), the end of the trip and the drift of the body point at A (the pivot)."""
        data, s, y_a, h = self.data, self.s, self.y_a, self.h
        edge_touching = any(v[2] == self.edge_id for v in now.values())
        # lift-off (eq 42): the body leaves the edge and touches nothing, for longer than a dropped contact
        if now or om <= 0.0:
            self.edge_lost = None
        elif self.edge_lost is None:
            self.edge_lost = (float(data.time), float(phi))
        elif (self.lift_off is None and self.trip_end is not None and self.max_roll < _SIDE_DECIDED
              and data.time - self.edge_lost[0] >= s.lift_off_time):
            self.lift_off = self.edge_lost
        cph, sph = math.cos(phi), math.sin(phi)
        body_xy = (cph * (y_a - y) - sph * (h - z), sph * (y_a - y) + cph * (h - z))
        if (self.trip_end is None and edge_touching
                and abs(self._point_velocity((y_a, h))[0]) < 0.01 * max(self.V, 1e-9)):
            self.trip_end, self.edge_point_body = float(data.time), body_xy
        elif self.edge_point_body is not None and edge_touching and self.lift_off is None:
            self.edge_drift = max(self.edge_drift, math.hypot(body_xy[0] - self.edge_point_body[0],
                                                              body_xy[1] - self.edge_point_body[1]))


def _engine_run(V, data, recorder, step, max_roll, stopped, wall):
    """The :class:`EngineRun` of a finished run."""
    final_roll = float(data.qpos[2])
    arr = {k: np.asarray(v) for k, v in recorder.cols.items()}
    diagnostics = dict(penetration=recorder.penetration, edge_drift=recorder.edge_drift, lift_off=recorder.lift_off,
                       bounces=recorder.bounces, trip_end=recorder.trip_end, steps=step)
    return EngineRun(lateral_speed=V, max_roll=float(max_roll), final_roll=final_roll,
                     final_face=_face_of(final_roll) if stopped == "at rest" else "moving",
                     outcome=_outcome_of(max_roll, final_roll, stopped == "at rest"), stopped=stopped, diagnostics=diagnostics,
                     t=arr["t"], roll=arr["roll"], roll_rate=arr["om"], cg_y=arr["y"], cg_z=arr["z"],
                     cg_vy=arr["vy"], cg_vz=arr["vz"], energy=arr["E"], angular_momentum_edge=arr["L"],
                     other_angular_impulse=arr["J"], edge_force=arr["Fe"], wall_time=wall)


def engine_outcome(track, cg_height, body_height, *, roll_inertia, mass, lateral_speed, g=STANDARD_GRAVITY,
                   trip_height=0.0, settings=None):
    """What the engine's coach ends in at ``lateral_speed`` (:func:`rollover.outcome.motion_outcome`).

    Same parameters as :func:`simulate_engine`; the run goes on until the body is at rest.
    """
    return simulate_engine(track, cg_height, body_height, roll_inertia=roll_inertia, mass=mass,
                           lateral_speed=lateral_speed, g=g, trip_height=trip_height, settings=settings).outcome

