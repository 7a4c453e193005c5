"""Poses of a closed chain: assembly at a platform pose, forward kinematics by projection,
and the joint motion of a platform motion, all on Pinocchio alone.

A `Mechanism` is a `ClosedChain` (`hexa_pin.closedchain.constrained`, in base axes) with its
platform frame and the platform's degrees of freedom: 3 (position only) or 6 (position and
rotation). Nothing here knows a robot family.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.linalg import lapack

from hexa_pin.closedchain import constrained as cc
from hexa_pin.closedchain.newton import solve
from hexa_pin.errors import ConvergenceError, InvalidInputError, ModelFileError

Array = NDArray[np.float64]

#: Assembly stops when every closure gap and the platform's pose error are below this [m,
#: rad]: the projection's own tolerance (`constrained.PROJECTION_TOL`).
ASSEMBLY_TOL = cc.PROJECTION_TOL
ASSEMBLY_MAX_ITER = 100
#: `assemble_at_pose` first closes the loops at the IK's angles to this gap [m, rad]: an IK
#: off by a milliradian (a gap of ~1e-4 m at 0.1 m levers) still gets its error measured,
#: and the passive joints are then within ~1e-2 rad of the IK's branch.
IK_NEAR = 1e-3
#: `track_pose`'s steps [m], [rad]: a few Gauss–Newton iterations each, and short enough to
#: stay on the branch of the configuration before.
TRACK_STEP = 0.02
TRACK_TURN = 0.1
#: Forward kinematics moves the actuated angles from the reference configuration to the
#: target in steps of at most this [rad], projecting after each: every projection then
#: starts close enough to stay on the reference configuration's branch.
CONTINUATION_STEP = 0.1
#: The projections on the way to the last step stop at this gap [m], unpolished: they only
#: keep the branch; the last one meets `ASSEMBLY_TOL` and is polished to rounding.
CONTINUATION_TOL = 1e-8
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class Mechanism:
    """A closed chain with its platform. Holds Pinocchio's mutable model and data.

    Attributes:
        chain: the tree with its point closures and actuated joints, in base axes.
        platform: frame id of the platform frame.
        dof: 3 (translations: only the origin is prescribed) or 6.
        actuated_q: configuration indices of the actuated joints, in `name_mot` order.
    """

    chain: cc.ClosedChain
    platform: int
    dof: int
    actuated_q: NDArray[np.intp]

    @property
    def n(self) -> int:
        return len(self.actuated_q)


def mechanism(chain: cc.ClosedChain, platform_frame: str, dof: int) -> Mechanism:
    """The `Mechanism` of `chain` with its platform frame named `platform_frame`.

    Raises:
        ModelFileError: no such frame, or an actuated joint of more than one coordinate;
        InvalidInputError: dof not 3 or 6, or not as many actuated joints as dof (the
        battery inverts the platform's twist map).
    """
    m = chain.model
    if dof not in (3, 6):
        raise InvalidInputError(f"dof={dof!r}; must be 3 or 6")
    if not m.existFrame(platform_frame):
        raise ModelFileError(f"platform frame {platform_frame!r} is not in the model")
    if len(chain.actuated_v) != dof:
        raise InvalidInputError(
            f"{len(chain.actuated_v)} actuated joints for dof={dof}: need as many")
    for j in m.joints[1:]:
        if int(j.idx_v) in set(chain.actuated_v.tolist()) and (j.nq, j.nv) != (1, 1):
            name = m.names[int(j.id)]
            raise ModelFileError(
                f"actuated joint {name!r} has {j.nq} configuration coordinates (a continuous "
                "joint is stored as cos, sin): the battery needs one angle per motor; declare "
                "it revolute, with limits as wide as the motor turns")
    by_v = {int(j.idx_v): int(j.idx_q) for j in m.joints[1:]}
    actuated_q = np.array([by_v[int(v)] for v in chain.actuated_v], dtype=np.intp)
    return Mechanism(chain, int(m.getFrameId(platform_frame)), dof, actuated_q)


def platform_pose(mech: Mechanism, q: Array) -> tuple[Array, Array]:
    """The platform frame's origin (3,) [m] and rotation (3, 3) in base axes at q."""
    m, d = mech.chain.model, mech.chain.data
    pin.framesForwardKinematics(m, d, q)
    placement = d.oMf[mech.platform]
    return np.array(placement.translation), np.array(placement.rotation)


def _assembly_residual(mech: Mechanism, q: Array, x: Array, R: Array | None) -> Array:
    parts = [cc.closure_residual(mech.chain, q)]  # places the frames
    placement = mech.chain.data.oMf[mech.platform]
    parts.append(placement.translation - x)
    if R is not None:
        parts.append(pin.log3(placement.rotation @ R.T))
    return np.concatenate(parts)


def _assembly_jacobian(mech: Mechanism, q: Array, rotation: bool) -> Array:
    Jc = cc.closure_jacobian(mech.chain, q)  # computes the joint Jacobians
    Jf = pin.getFrameJacobian(mech.chain.model, mech.chain.data, mech.platform, LWA)
    return np.vstack([Jc, Jf[:6] if rotation else Jf[:3]])


def assemble(mech: Mechanism, theta: Array, x: Array, R: Array | None, q0: Array,
             free_actuated: bool = False, polished: bool = True,
             tol: float = ASSEMBLY_TOL) -> Array:
    """The configuration with actuated angles `theta` and the platform at (x, R) that closes
    every loop, by Gauss–Newton on the passive joints from q0.

    R None prescribes the position only (dof 3). With `free_actuated` the actuated joints
    move too (from `theta`): the pose alone fixes the configuration. Polished to rounding
    once below `tol` (`newton.polish`) unless `polished` is False. Raises
    `ConvergenceError` when the gaps stay above `tol` (no such assembly near q0).
    """
    chain, m = mech.chain, mech.chain.model
    q = np.array(q0, dtype=float)
    q[mech.actuated_q] = theta
    free = np.arange(m.nv) if free_actuated else chain.dependent_v(chain.actuated_v)

    def residual(t: Array) -> Array:
        return _assembly_residual(mech, t, x, R)

    def step_at(t: Array, r: Array) -> Array:
        A = _assembly_jacobian(mech, t, R is not None)[:, free]
        step = np.zeros(m.nv)
        step[free] = np.linalg.lstsq(A, -r, rcond=None)[0]
        return step

    q, r, converged = solve(m, q, step_at, residual, tol, ASSEMBLY_MAX_ITER, polished)
    if converged:
        return q
    raise ConvergenceError(
        f"no assembly at x={np.round(x, 6).tolist()} m with the model's angles (largest "
        f"gap {np.max(np.abs(r)):.3g} > {tol:g})")


def assemble_at_pose(mech: Mechanism, theta: Array, x: Array, R: Array | None,
                     q0: Array) -> tuple[Array, float]:
    """The configuration that puts the platform at (x, R) and closes every loop (the pose
    alone fixes it: Pinocchio's own IK), and how far its actuated angles are from `theta`
    [rad, wrapped]: the error of the IK that gave `theta`. First the passive joints move
    from q0 with the actuated ones at `theta`, to `IK_NEAR` (that keeps θ's branch), then
    every joint to `ASSEMBLY_TOL`. Raises `ConvergenceError` as `assemble`."""
    near = assemble(mech, theta, x, R, q0, polished=False, tol=IK_NEAR)
    q = assemble(mech, theta, x, R, near, free_actuated=True)
    gap = np.angle(np.exp(1j * (q[mech.actuated_q] - np.asarray(theta, dtype=float))))
    return q, float(np.max(np.abs(gap)))


def track_pose(mech: Mechanism, q_ref: Array, x: Array, R: Array | None) -> Array:
    """The configuration with the platform at (x, R) on q_ref's branch: the platform moves
    from q_ref's pose along a straight line (and a turn about one axis) in steps of at most
    `TRACK_STEP` [m] and `TRACK_TURN` [rad], every joint assembled at each step from the
    step before (Pinocchio's own IK, continued). R None prescribes the position only.

    Raises `ConvergenceError` when a step finds no assembly (the path leaves the reach).
    """
    x0, R0 = platform_pose(mech, q_ref)
    turn = np.zeros(3) if R is None else np.asarray(pin.log3(R @ R0.T))
    steps = max(1, math.ceil(max(float(np.linalg.norm(x - x0)) / TRACK_STEP,
                                 float(np.linalg.norm(turn)) / TRACK_TURN)))
    q = np.array(q_ref, dtype=float)
    for k in range(1, steps + 1):
        t, last = k / steps, k == steps
        Rt = None if R is None else np.asarray(pin.exp3(t * turn)) @ R0
        q = assemble(mech, q[mech.actuated_q], x0 + t * (x - x0), Rt, q, free_actuated=True,
                     polished=last, tol=ASSEMBLY_TOL if last else CONTINUATION_TOL)
    return q


def neutral(mech: Mechanism) -> Array:
    """The URDF's zero configuration (Pinocchio's neutral: identity free joints)."""
    return np.array(pin.neutral(mech.chain.model))


def forward_kinematics(mech: Mechanism, q_ref: Array, theta: Array) -> Array:
    """The configuration with actuated angles `theta` on q_ref's branch: the angles move
    from q_ref's in steps of at most `CONTINUATION_STEP`, each predicted along the closures'
    tangent and projected with the angles locked.

    Raises `ConvergenceError` when a projection fails (no assembly on the way).
    """
    chain = mech.chain
    start = np.asarray(q_ref[mech.actuated_q], dtype=float)
    steps = max(1, math.ceil(float(np.max(np.abs(theta - start))) / CONTINUATION_STEP))
    q = np.array(q_ref, dtype=float)
    for k in range(1, steps + 1):
        target = start + (theta - start) * (k / steps)
        # predictor along the closures' tangent, so the projection starts a step² away
        dq = cc.null_space_map(chain, q) @ (target - q[mech.actuated_q])
        q = np.array(pin.integrate(chain.model, q, dq))
        q[mech.actuated_q] = target
        last = k == steps
        q = cc.project(chain, q, locked_v=chain.actuated_v,
                       tol=ASSEMBLY_TOL if last else CONTINUATION_TOL, polished=last)
    return q


def dependent_rcond(Jc: Array, independent: NDArray[np.intp]) -> float:
    """LAPACK's 1-norm reciprocal condition number of Jc's dependent block (the columns
    not in `independent`): 0 where it is singular (the poses' conditioning bins)."""
    Jd = Jc[:, np.setdiff1d(np.arange(Jc.shape[1]), independent)]
    lu, _, info = lapack.dgetrf(Jd)
    return float(lapack.dgecon(lu, lapack.dlange("1", Jd))[0]) if info == 0 else 0.0


@dataclass(frozen=True)
class JointMotion:
    """The joint motion of a platform motion at one configuration.

    Attributes:
        S: (nv, n) null-space map with identity rows at the actuated joints.
        twist_map: (dof, n) platform twist per unit actuated rate (v, or [v; ω]).
        dq, ddq: (nv,) joint velocity and closure-consistent acceleration.
        dtheta, ddtheta: (n,) the actuated rates and accelerations.
        rcond: the dependent block's reciprocal condition number.
    """

    S: Array
    twist_map: Array
    dq: Array
    ddq: Array
    dtheta: Array
    ddtheta: Array
    rcond: float


def joint_velocity(mech: Mechanism, q: Array, twist: Array) -> Array:
    """q̇ (nv,) at q that gives the platform the twist t = v or [v; ω] (base axes) and keeps
    every loop closed. Raises `SingularPoseError` at a singular dependent block."""
    S, Jf = cc.null_space_and_frame_jacobian(mech.chain, q, mech.platform)
    return np.asarray(S @ np.linalg.solve(Jf[: mech.dof] @ S, twist))


def joint_motion(mech: Mechanism, q: Array, twist: Array, accel: Array) -> JointMotion:
    """q̇ and q̈ at q that give the platform the twist t = v or [v; ω] and the acceleration
    [a; α] (classical, of the frame's origin; base axes) and keep every loop closed.

    Raises `SingularPoseError` at a singular dependent block (`null_space_from_jacobian`).
    """
    chain, m, d = mech.chain, mech.chain.model, mech.chain.data
    Jc = cc.constraint_jacobian(chain, q)
    S = cc.null_space_from_jacobian(Jc, chain.actuated_v)
    rcond = dependent_rcond(Jc, chain.actuated_v)
    pin.updateFramePlacements(m, d)
    Jf = np.asarray(pin.getFrameJacobian(m, d, mech.platform, LWA))[: mech.dof]
    twist_map = Jf @ S
    dtheta = np.linalg.solve(twist_map, twist)
    dq = S @ dtheta
    gamma = cc.acceleration_drift(chain, q, dq)  # leaves q̈ = 0 kinematics in the data
    drift = pin.getFrameClassicalAcceleration(m, d, mech.platform, LWA).vector[: mech.dof]
    A = np.vstack([cc.closure_jacobian(chain, q), Jf])
    b = np.concatenate([-gamma, accel - drift])
    ddq = np.linalg.lstsq(A, b, rcond=None)[0]
    return JointMotion(S, twist_map, dq, ddq, dtheta, ddq[chain.actuated_v], rcond)
