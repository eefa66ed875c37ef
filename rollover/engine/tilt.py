"""The sprung coach on a tilt table in MuJoCo: an independent check of :mod:`rollover.tilt_table`.

The engine knows nothing of the two moment balances of the model. It holds a planar axle (slide y,
slide z, hinge x) carrying the unsprung mass, two tyre "feet" on vertical slide joints with the tyre
stiffness k_t (the tyre springs), resting with friction on the platform, and the sprung body on a
hinge at the roll-centre height with the roll stiffness K_φ. Tilting a table by β is the same, for a
quasi-static test, as turning gravity by β in the table's frame: gravity is g (0, sin β, −cos β) with
+y towards the lower wheels, and β is raised slowly (damped springs keep the motion quasi-static).
The lift-off angle is where the upper foot's contact force, extrapolated linearly over its last
stretch above zero, reaches zero.

The springs are preloaded (``springref``) so that at β = 0 the vehicle rests with its nominal heights,
as the model assumes.

References
----------
.. [1] Todorov, E.; Erez, T.; Tassa, Y. MuJoCo: A physics engine for model-based control. IROS 2012.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..tilt_table import sprung_mass_properties, tilt_table_threshold
from .model import _import_mujoco

__all__ = ["EngineTilt", "engine_tilt_model_xml", "engine_tilt_angle"]

#: Mass of each tyre foot [kg] (part of the unsprung mass): small against the vehicle, large enough
#: that the foot's own vertical mode on the tyre spring is far above the vehicle's and resolved by the step.
_FOOT_MASS = 20.0
_FOOT_RADIUS = 0.05


def engine_tilt_model_xml(*, track, cg_height, mass, roll_stiffness, roll_centre_height, tyre_stiffness,
                          unsprung_mass, unsprung_cg_height, roll_inertia=None, g=9.80665, timestep=5e-4):
    """MJCF text of the sprung coach on the (level) tilt table; gravity is turned by the run.

    Frame: y along the platform towards the side that goes down, z normal to it; the axle frame at the
    axle height. Parameters as :func:`rollover.tilt_table.tilt_equilibrium` (SI); ``roll_inertia``
    [kg m²] of the sprung body about its CG (only the dynamics of the slow ramp depend on it).
    """
    if not (math.isfinite(roll_stiffness) and math.isfinite(tyre_stiffness)):
        raise ValueError("the engine check needs finite roll_stiffness [N m/rad] and tyre_stiffness [N/m]")
    if unsprung_mass <= 2 * _FOOT_MASS:
        raise ValueError(f"unsprung_mass must exceed {2 * _FOOT_MASS:g} kg for the engine model (the two tyre feet)")
    sprung, sprung_height = sprung_mass_properties(mass, cg_height, unsprung_mass, unsprung_cg_height)
    half = track / 2.0
    axle_mass = unsprung_mass - 2 * _FOOT_MASS
    # the axle's own CG so that axle + feet have their CG at the unsprung height
    axle_cg = (unsprung_mass * unsprung_cg_height - 2 * _FOOT_MASS * _FOOT_RADIUS) / axle_mass - unsprung_cg_height
    inertia = roll_inertia if roll_inertia is not None else sprung * (track ** 2 / 4 + sprung_height ** 2) / 3.0
    preload = mass * g / (2.0 * tyre_stiffness)  # the static tyre deflection, built into the spring
    tyre_damping = 2.0 * 0.7 * math.sqrt(tyre_stiffness * mass / 2.0)
    arm = sprung_height - roll_centre_height
    roll_damping = 2.0 * 0.7 * math.sqrt(roll_stiffness * (inertia + sprung * arm ** 2))
    feet = "\n".join(
        f"""      <body name="{side}_tyre" pos="0 {y:.9g} {_FOOT_RADIUS - unsprung_cg_height:.9g}">
        <joint name="{side}_tyre" type="slide" axis="0 0 1" stiffness="{tyre_stiffness:.9g}" springref="{-preload:.9g}"
               damping="{tyre_damping:.9g}"/>
        <inertial pos="0 0 0" mass="{_FOOT_MASS:.9g}" diaginertia="0.05 0.05 0.05"/>
        <geom name="{side}" type="sphere" size="{_FOOT_RADIUS:.9g}"/>
      </body>""" for side, y in (("lower", half), ("upper", -half)))
    return f"""<mujoco model="rollover-tilt-table">
  <option timestep="{timestep:.9g}" gravity="0 0 {-g:.9g}" integrator="implicitfast"/>
  <default><geom solref="{4 * timestep:.9g} 1" solimp="0.99 0.999 0.0001" friction="3 0.005 0.0001" condim="3"/></default>
  <worldbody>
    <geom name="platform" type="plane" size="0 0 1"/>
    <body name="axle" pos="0 0 {unsprung_cg_height:.9g}">
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <joint name="axle_roll" type="hinge" axis="-1 0 0"/>
      <inertial pos="0 0 {axle_cg:.9g}" mass="{axle_mass:.9g}" diaginertia="{axle_mass * half ** 2 / 3:.9g} {axle_mass * half ** 2 / 3:.9g} {axle_mass * half ** 2 / 3:.9g}"/>
{feet}
      <body name="body" pos="0 0 {roll_centre_height - unsprung_cg_height:.9g}">
        <joint name="body_roll" type="hinge" axis="-1 0 0" stiffness="{roll_stiffness:.9g}" damping="{roll_damping:.9g}"/>
        <inertial pos="0 0 {arm:.9g}" mass="{sprung:.9g}" diaginertia="{inertia:.9g} {inertia:.9g} {inertia:.9g}"/>
      </body>
    </body>
  </worldbody>
</mujoco>"""


@dataclass(frozen=True)
class EngineTilt:
    """The engine's tilt-table run beside the model.

    Attributes
    ----------
    lift_off_angle : float
        The engine's β* [rad] (the upper contact force extrapolated to zero).
    model_angle : float
        :func:`rollover.tilt_table.tilt_table_threshold`'s β* [rad].
    rigid_angle : float
        atan(SSF) [rad].
    tilt_angle, upper_load, lower_load, body_roll : ndarray
        The sampled ramp: β [rad], contact forces of the upper and the lower foot [N], body roll [rad].
    wall_time : float
        [s].
    """

    lift_off_angle: float
    model_angle: float
    rigid_angle: float
    tilt_angle: np.ndarray
    upper_load: np.ndarray
    lower_load: np.ndarray
    body_roll: np.ndarray
    wall_time: float

    @property
    def difference(self):
        """Engine minus model [rad]."""
        return self.lift_off_angle - self.model_angle


def _contact_normal(mujoco, model, data, geom_id):
    total = 0.0
    force = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        if geom_id in (c.geom1, c.geom2):
            mujoco.mj_contactForce(model, data, i, force)
            total += force[0]
    return total


def engine_tilt_angle(*, track, cg_height, mass, roll_stiffness, roll_centre_height, tyre_stiffness, unsprung_mass,
                      unsprung_cg_height, roll_inertia=None, g=9.80665, rate_deg_s=1.0, settle_s=2.0):
    """Tilt the engine's sprung coach slowly and find the angle at which its upper wheels lift.

    Parameters
    ----------
    track, cg_height, mass, roll_stiffness, roll_centre_height, tyre_stiffness, unsprung_mass, unsprung_cg_height, g
        As :func:`rollover.tilt_table.tilt_equilibrium` (SI); the stiffnesses must be finite.
    roll_inertia : float, optional
        The sprung body's roll inertia about its CG [kg m²] (the slow ramp barely depends on it).
    rate_deg_s : float, default 1
        Tilting rate [°/s]; the table starts from rest after ``settle_s`` seconds [s] at β = 0.

    Returns
    -------
    EngineTilt
    """
    mujoco = _import_mujoco()
    t0 = time.perf_counter()
    xml = engine_tilt_model_xml(track=track, cg_height=cg_height, mass=mass, roll_stiffness=roll_stiffness,
                                roll_centre_height=roll_centre_height, tyre_stiffness=tyre_stiffness,
                                unsprung_mass=unsprung_mass, unsprung_cg_height=unsprung_cg_height,
                                roll_inertia=roll_inertia, g=g)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    upper = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "upper")
    lower = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "lower")
    roll_adr = model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "body_roll")]
    expected = tilt_table_threshold(track=track, cg_height=cg_height, mass=mass, roll_stiffness=roll_stiffness,
                                    roll_centre_height=roll_centre_height, tyre_stiffness=tyre_stiffness,
                                    unsprung_mass=unsprung_mass, unsprung_cg_height=unsprung_cg_height, g=g)
    dt = model.opt.timestep
    for _ in range(int(settle_s / dt)):
        mujoco.mj_step(model, data)
    rate = math.radians(rate_deg_s)
    beta_end = expected.rigid_angle + math.radians(1.0)
    every = max(1, int(0.01 / dt))
    rows = []
    beta, step = 0.0, 0
    gravity = model.opt.gravity  # a view of the model's gravity, looked up once: a lookup costs more than the math
    gravity[0] = 0.0
    while beta < beta_end:
        beta += rate * dt
        gravity[1], gravity[2] = g * math.sin(beta), -g * math.cos(beta)
        mujoco.mj_step(model, data)
        step += 1
        if step % every == 0:
            up = _contact_normal(mujoco, model, data, upper)
            rows.append((beta, up, _contact_normal(mujoco, model, data, lower), float(data.qpos[roll_adr])))
            if up <= 0.0 and len(rows) > 10:
                break
    b, up, low, roll = (np.array(c) for c in zip(*rows))
    start = up[0]
    # the last stretch of a falling upper load, between 40 % and 5 % of its level value: a straight line
    # there, extrapolated to zero, does not see the dynamics of the final unloading
    window = (up < 0.4 * start) & (up > 0.05 * start)
    if np.count_nonzero(window) >= 3:
        slope, intercept = np.polyfit(b[window], up[window], 1)
        angle = -intercept / slope
    else:
        angle = float(b[np.argmax(up <= 0.0)]) if np.any(up <= 0.0) else math.nan
    return EngineTilt(float(angle), expected.lift_off_angle, expected.rigid_angle, b, up, low, roll,
                      time.perf_counter() - t0)
