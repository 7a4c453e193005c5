"""Replay a time-optimal cycle in Pinocchio: its torques drive the closed chain forward.

The torques at time t are the analytic inverse dynamics of the planned motion at s(t),
ṡ(t), s̈(t) (plus the rotor inertia's J_r θ̈); Pinocchio's `constraintDynamics` turns them
into joint accelerations of its own model (URDF, closures, the payload added to the
platform body, the rotor inertia as the motor joints' armature) and RK4 integrates them
(steps aligned with the solver's grid, where s̈ jumps). If the two dynamics agree, the
simulated platform follows the planned path; the drift says how closely.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hexa_pin.checks.cycle import REPLAY_SUBSTEPS
from hexa_pin.closedchain import constrained as cc
from hexa_pin.cycle.path import BlendedPath, Side
from hexa_pin.cycle.task import Task
from hexa_pin.cycle.timing import CycleResult, task_path, task_payload
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.model.pinocchio_model import (
    HexaModel,
    assemble,
    build_hexa,
    platform_pose,
)
from hexa_pin.families.hexa.motion import motor_motion

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Replay:
    """Largest platform-centre drift [m] and motor-angle drift [rad] over the way there,
    the largest closure gap [m] of the simulated chain, and the RK4 steps taken."""

    position_drift: float
    angle_drift: float
    closure_gap: float
    steps: int


def task_model(design: Design, task: Task) -> HexaModel:
    """The design's Pinocchio model with the task's payload on the platform body, the
    rotor inertia as armature on the motor joints and the task's gravity."""
    hexa = build_hexa(design)
    m = hexa.model
    p = task.payload
    if p.mass_kg > 0.0 or np.any(p.inertia):
        j = m.getJointId("platform_joint")
        m.inertias[j] = m.inertias[j] + pin.Inertia(p.mass_kg, np.array(p.com_m), p.inertia)
    armature = np.array(m.armature)
    armature[hexa.chain.actuated_v] = task.motor.rotor_inertia_kg_m2
    m.armature = armature
    # set, not the file's mount: a task's gravity_m_s2 is any vector in base axes (a tilted
    # mount too), where the URDF holds only ceiling or floor
    m.gravity = pin.Motion(np.array(task.gravity_m_s2), np.zeros(3))
    hexa.chain.data = m.createData()
    pin.initConstraintDynamics(m, hexa.chain.data, hexa.chain.constraints,
                               hexa.chain.constraint_datas)
    return hexa


def _planned(result: CycleResult, times: Array,
             interval: NDArray[np.intp] | None = None) -> tuple[Array, Array, Array]:
    """s, ṡ, s̈ of the profile at times (exact: s̈ constant on each interval), in the given
    intervals (default: the one each time falls in; a step's end is still its own)."""
    k: NDArray[np.intp] = interval if interval is not None else np.clip(
        np.searchsorted(result.t, times, side="right") - 1, 0, len(result.sdd) - 1)
    dt = times - result.t[k]
    u = result.sdd[k]
    return result.s[k] + result.sd[k] * dt + 0.5 * u * dt**2, result.sd[k] + u * dt, u


def planned_torques(design: Design, task: Task, path: BlendedPath, result: CycleResult,
                    times: Array, interval: NDArray[np.intp] | None = None,
                    side: Side = "right") -> tuple[Array, Array, Array]:
    """Analytic motor torques (M, 6) [N m] of the planned motion at times (M,) [s], with
    the planned platform centres (M, 3) [m] and motor angles (M, 6) [rad]; `side` as in
    `BlendedPath.sample` (a step's end arrives at a stop from behind)."""
    s, sd, sdd = _planned(result, times, interval)
    p = path.sample(np.clip(s, 0.0, path.length), side=side)
    v, a = p.dx * sd[:, None], p.dx * sdd[:, None] + p.ddx * (sd**2)[:, None]
    w, al = p.dw * sd[:, None], p.dw * sdd[:, None] + p.ddw * (sd**2)[:, None]
    tau = inverse_dynamics(design, p.x, v, a, rotations=p.rotation, omega=w, alpha=al,
                           gravity=task.gravity_m_s2, payload=task_payload(task))
    theta, _, ddtheta = motor_motion(design, p.x, v, a, rotations=p.rotation, omega=w,
                                     alpha=al)
    return tau + task.motor.rotor_inertia_kg_m2 * ddtheta, p.x, theta


def replay(design: Design, task: Task, result: CycleResult,
           substeps: int = REPLAY_SUBSTEPS, model: HexaModel | None = None) -> Replay:
    """Drive Pinocchio's closed chain with the planned torques over the way there (module
    doc) and measure how far it strays from the plan. `model`: the Pinocchio model to drive
    (default `task_model(design, task)`; another one shows what a mismatch does)."""
    path = task_path(task)
    hexa = task_model(design, task) if model is None else model
    chain = hexa.chain
    grid = np.linspace(result.t[:-1], result.t[1:], substeps + 1, axis=1)
    starts, ends = grid[:, :-1].ravel(), grid[:, 1:].ravel()
    h = ends - starts
    n = len(h)
    own = np.repeat(np.arange(len(result.sdd)), substeps)  # each step's interval
    stages = np.concatenate([starts, starts + 0.5 * h])
    tau, _, _ = planned_torques(design, task, path, result, stages, np.tile(own, 2))
    t_end, _, _ = planned_torques(design, task, path, result, ends, own, side="left")
    edges = np.append(starts, ends[-1])
    t_start, t_mid = tau[:n], tau[n:2 * n]
    _, x_plan, th_plan = planned_torques(design, task, path, result, edges)
    first = path.sample([0.0])
    q = assemble(hexa, first.x[0], first.rotation[0])
    v = np.zeros(hexa.model.nv)

    def accel(qk: Array, vk: Array, torque: Array) -> Array:
        return cc.constrained_accelerations(chain, qk, vk,
                                            cc.actuated_torque_vector(chain, torque))

    drift = angle = gap = 0.0
    for k in range(n):
        dt = float(h[k])
        a1 = accel(q, v, t_start[k])
        v2 = v + 0.5 * dt * a1
        a2 = accel(pin.integrate(hexa.model, q, 0.5 * dt * v), v2, t_mid[k])
        v3 = v + 0.5 * dt * a2
        a3 = accel(pin.integrate(hexa.model, q, 0.5 * dt * v2), v3, t_mid[k])
        v4 = v + dt * a3
        a4 = accel(pin.integrate(hexa.model, q, dt * v3), v4, t_end[k])
        q = pin.integrate(hexa.model, q, dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4))
        v = v + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        x_sim, _ = platform_pose(hexa, q)
        drift = max(drift, float(np.linalg.norm(x_sim - x_plan[k + 1])))
        angle = max(angle, float(np.max(np.abs(q[hexa.motor_q] - th_plan[k + 1]))))
        gap = max(gap, float(np.max(np.abs(cc.closure_residual(chain, q)))))
    return Replay(drift, angle, gap, n)
