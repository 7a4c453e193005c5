"""The analytic inverse dynamics against MuJoCo, on the exported MJCF with the payload a body.

MuJoCo's `mj_inverse` computes qfrc_inverse = M q̈ + c(q, q̇) + g(q) - (constraint and passive
forces) on the tree's 24 dofs. It does not solve for the loop closures' forces: with the six
`connect` equalities active its constraint forces come from its soft-constraint model, not
from the closures, so qfrc_inverse keeps torques on the passive universal joints and the
platform's dofs (tens of N m and N at 1 m/s, 10 m/s²; `MujocoTorques.passive`) and is not
the motor torques. What it does give exactly is the tree's inverse dynamics, and the
closures reduce it: with G the 18×24 Jacobian of the six anchor points (rod's minus
platform's) and S its null space in the motor rates (G S = 0,
`hexa_pin.closedchain.constrained.null_space_from_jacobian`),

    q̇ = S θ̇,   q̈_motors = θ̈,   q̈_dependent from G q̈ + Ġ q̇ = 0 (Ġ q̇ by `mj_jacDot`),
    τ = Sᵀ qfrc_inverse,

which removes every force in the range of Gᵀ (the closures', whatever MuJoCo made of them)
and leaves the motor torques. θ̇ and θ̈ are the analytic ones (`hexa_pin.families.hexa.motion`), so
MuJoCo
checks the Newton-Euler sums, the bodies' data as exported and gravity; the motion's
consistency is MuJoCo's own (the platform's twist from q̇ is compared too).

MuJoCo is imported lazily (the optional `mujoco` extra).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.checks.mjcf_agreement import set_mujoco_pose
from hexa_pin.checks.mujoco_tolerances import MUJOCO_DYNAMICS_TOL as MUJOCO_DYNAMICS_TOL
from hexa_pin.closedchain.constrained import null_space_from_jacobian
from hexa_pin.errors import VerificationError, require
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY, NO_PAYLOAD, Payload, check_gravity
from hexa_pin.families.hexa.model.mjcf import DEFAULT_REFERENCE, assembled_pose, mjcf_string
from hexa_pin.families.hexa.motion import motor_motion, platform_motion

Array = NDArray[np.float64]


def mujoco_model(
    design: Design, payload: Payload, reference: ArrayLike = DEFAULT_REFERENCE,
    reference_rotation: ArrayLike | None = None,
) -> Any:
    """The design's MJCF (written at the reference pose) compiled by MuJoCo, with the payload
    as a body fixed to the platform."""
    mujoco: Any = require("mujoco", "mujoco", "the MuJoCo check")
    spec = mujoco.MjSpec.from_string(mjcf_string(design, reference, reference_rotation))
    if payload.mass > 0.0 or np.any(payload.inertia_array):
        body = spec.body("platform").add_body(name="payload", pos=payload.com_array)
        body.explicitinertial = True
        body.mass = payload.mass
        body.ipos = [0.0, 0.0, 0.0]
        i = payload.inertia_array
        body.fullinertia = [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]
    model = spec.compile()
    model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    return model


def _closure_jacobian(mujoco: Any, model: Any, data: Any, derivative: bool) -> Array:
    """(18, nv): the anchors' Jacobian (rod minus platform), or its time derivative."""
    fn = mujoco.mj_jacDot if derivative else mujoco.mj_jac
    platform = model.body("platform").id
    rows = []
    for k in range(1, 7):
        eq = model.equality(f"closure_{k}")
        rod = int(eq.obj1id[0])
        point = data.xpos[rod] + data.xmat[rod].reshape(3, 3) @ eq.data[:3]
        j_rod, j_platform = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        fn(model, data, j_rod, None, point, rod)
        fn(model, data, j_platform, None, point, platform)
        rows.append(j_rod - j_platform)
    return np.vstack(rows)


@dataclass(frozen=True)
class MujocoTorques:
    """Per sample: MuJoCo's motor torques (N, 6) [N m], the analytic ones' relative error
    against them (N,), the largest |qfrc_inverse| on the passive dofs with the equalities
    active (N,) [N m or N], and the platform twist's error from MuJoCo's q̇ (N,)."""

    tau: Array
    rel_err: Array
    passive: Array
    twist_err: Array


def mujoco_torques(
    design: Design,
    x: ArrayLike,
    v: ArrayLike,
    a: ArrayLike,
    rotations: ArrayLike | None = None,
    omega: ArrayLike | None = None,
    alpha: ArrayLike | None = None,
    gravity: ArrayLike = DEFAULT_GRAVITY,
    payload: Payload | None = None,
) -> MujocoTorques:
    """The module doc's reduced `mj_inverse` at N samples (arguments as `inverse_dynamics`)."""
    mujoco: Any = require("mujoco", "mujoco", "the MuJoCo check")
    load = NO_PAYLOAD if payload is None else payload
    g = check_gravity(gravity)
    m = platform_motion(x, v, a, rotations, omega, alpha)
    _, thd, thdd = motor_motion(design, m.position, m.velocity, m.accel, m.rotation, m.omega,
                                m.alpha)
    tau_a = inverse_dynamics(design, m.position, m.velocity, m.accel, m.rotation, m.omega,
                             m.alpha, g, load)
    # written at the first sample's pose: regular (the torques exist), where the workspace
    # centre, the MJCF's default, need not be for every design
    ref_x, ref_R = m.position[0], m.rotation[0]
    model = mujoco_model(design, load, ref_x, ref_R)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    # the file's base sits in the world by its mount: g (base axes) and twists turn with it
    to_world = data.xmat[model.body("base").id].reshape(3, 3).copy()
    model.opt.gravity[:] = to_world @ g
    n = len(m.position)
    out = np.empty((n, 6))
    passive, twist_err = np.empty(n), np.empty(n)
    for k in range(n):
        pose = assembled_pose(design, m.position[k], m.rotation[k], ref_x, ref_R)
        motors = set_mujoco_pose(model, data, pose)
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)  # mj_jac reads the subtrees' centres
        G = _closure_jacobian(mujoco, model, data, derivative=False)
        S = null_space_from_jacobian(G, motors)
        dependent = np.setdiff1d(np.arange(model.nv), motors)
        data.qvel[:] = S @ thd[k]
        mujoco.mj_forward(model, data)
        twist = np.zeros(6)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY,
                                 model.body("platform").id, twist, 0)
        twist_err[k] = np.max(np.abs(twist - np.r_[to_world @ m.omega[k],
                                                   to_world @ m.velocity[k]]))
        drift = _closure_jacobian(mujoco, model, data, derivative=True) @ data.qvel
        qacc = np.zeros(model.nv)
        qacc[motors] = thdd[k]
        qacc[dependent] = -np.linalg.solve(G[:, dependent], G[:, motors] @ thdd[k] + drift)
        data.qacc[:] = qacc
        mujoco.mj_inverse(model, data)
        passive[k] = float(np.max(np.abs(data.qfrc_inverse[dependent])))
        out[k] = S.T @ data.qfrc_inverse
    if not np.all(np.isfinite(out)):
        raise VerificationError("MuJoCo's inverse dynamics returned a non-finite torque")
    scale = np.maximum(np.max(np.abs(out), axis=-1), 1e-300)
    return MujocoTorques(out, np.max(np.abs(tau_a - out), axis=-1) / scale, passive, twist_err)
