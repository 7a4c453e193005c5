"""Closed kinematic chains on Pinocchio: generic algorithms, nothing Hexa-specific.

A `ClosedChain` is a tree `pin.Model` plus 3D point closures (pairs of frames whose origins
coincide) and a set of actuated joints. On it:

- the closure residual and its Jacobian (world axes) and Pinocchio's constraint Jacobian;
- `project`: damped Gauss–Newton onto the constraint manifold, optionally with some velocity
  coordinates locked (forward kinematics locks the actuated ones);
- `null_space_map`: S with q̇ = S u for the independent rates u (by default the actuated
  joints'), so that the reduced mass matrix is Sᵀ M S;
- `constrained_accelerations`: Pinocchio's `constraintDynamics`;
- `kinetic_energy`: ½ Σ_bodies (m |v_c|² + ωᵀ I_c ω) from Pinocchio's body velocities;
- `inverse_dynamics`: the independent-coordinate generalised forces Sᵀ rnea(q, q̇, q̈) with
  q̈ = S u̇ + q̈_drift consistent with the closures' acceleration level.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.linalg import lapack

from hexa_pin.closedchain.newton import solve
from hexa_pin.errors import ConvergenceError, InvalidInputError, ModelFileError, SingularPoseError

Array = NDArray[np.float64]
Indices = Sequence[int] | NDArray[np.intp]

#: Projection stops when every closure gap is below this [m]: a few ulps of coordinates of
#: order 1 m, so an assembled configuration meets the 1e-12 m residual checks with margin.
PROJECTION_TOL = 1e-13
PROJECTION_MAX_ITER = 100
#: Levenberg damping of the Gauss–Newton step, relative to the largest singular value²:
#: small enough to keep quadratic convergence, large enough to cross near-singular steps.
PROJECTION_DAMPING = 1e-12
#: The dependent block of the constraint Jacobian counts as singular (a parallel or
#: constraint singularity) when its reciprocal condition number falls below this: LAPACK's
#: 1-norm estimate from the LU factors the solve needs anyway, which is within a factor of
#: the block's size (18 for the Hexa) of the 2-norm one and, unlike an SVD, costs next to
#: nothing. At 1e-12 either means singular to rounding.
DEPENDENT_RCOND = 1e-12


@dataclass
class ClosedChain:
    """A tree model with point closures. Holds Pinocchio's mutable model/data objects."""

    model: pin.Model
    data: pin.Data
    frame_pairs: tuple[tuple[int, int], ...]  # frame ids (a, b) of each closure
    constraints: pin.StdVec_RigidConstraintModel
    constraint_datas: pin.StdVec_RigidConstraintData
    actuated_v: NDArray[np.intp]  # velocity indices of the actuated joints

    @property
    def residual_size(self) -> int:
        return sum(int(c.residualSize()) for c in self.constraints)

    def dependent_v(self, independent_v: Indices) -> NDArray[np.intp]:
        return _split(self.model.nv, _key(independent_v)).dependent


@dataclass(frozen=True)
class _Split:
    """The velocity coordinates split into independent and dependent ones, and the identity
    rows of a null-space map at the independent ones."""

    independent: NDArray[np.intp]
    dependent: NDArray[np.intp]
    identity: Array  # (nv, n_ind)


def _key(indices: Indices) -> tuple[int, ...]:
    return tuple(np.asarray(indices, dtype=np.intp).ravel().tolist())


# The verification computes these once per pose for the same few index sets: worked out
# every time, they cost more than the LU solve they serve.
@functools.cache
def _split(nv: int, independent: tuple[int, ...]) -> _Split:
    ind = np.asarray(independent, dtype=np.intp)
    mask = np.ones(nv, dtype=bool)
    mask[ind] = False
    identity = np.zeros((nv, len(ind)))
    identity[ind, np.arange(len(ind))] = 1.0
    dependent = np.flatnonzero(mask)
    for shared in (ind, dependent, identity):
        shared.flags.writeable = False
    return _Split(ind, dependent, identity)


@functools.cache
def _strict_lower(n: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    rows, cols = np.tril_indices(n, -1)
    rows.flags.writeable = cols.flags.writeable = False
    return rows, cols


def closed_chain(
    model: pin.Model,
    frame_pairs: Sequence[tuple[str, str]],
    actuated_joints: Sequence[str],
) -> ClosedChain:
    """Build the closures (CONTACT_3D, LOCAL) between named frames; joints by name."""
    ids = []
    cmodels = pin.StdVec_RigidConstraintModel()
    for a, b in frame_pairs:
        pair = []
        for name in (a, b):
            if not model.existFrame(name):
                raise ModelFileError(f"closure frame {name!r} is not in the model")
            pair.append(model.getFrameId(name))
        fa, fb = (model.frames[i] for i in pair)
        cm = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_3D,
            model,
            fa.parentJoint,
            fa.placement,
            fb.parentJoint,
            fb.placement,
            pin.ReferenceFrame.LOCAL,
        )
        cm.name = f"{a}={b}"
        cmodels.append(cm)
        ids.append((pair[0], pair[1]))
    actuated = []
    for name in actuated_joints:
        if not model.existJointName(name):
            raise ModelFileError(f"actuated joint {name!r} is not in the model")
        joint = model.joints[model.getJointId(name)]
        if joint.nv != 1:
            raise ModelFileError(f"actuated joint {name!r} has nv={joint.nv}; need 1")
        actuated.append(joint.idx_v)
    data = model.createData()
    cdatas = pin.StdVec_RigidConstraintData()
    for cm in cmodels:
        cdatas.append(cm.createData())
    pin.initConstraintDynamics(model, data, cmodels, cdatas)
    return ClosedChain(model, data, tuple(ids), cmodels, cdatas, np.asarray(actuated))


# ---- kinematics ------------------------------------------------------------------------
def closure_residual(chain: ClosedChain, q: Array) -> Array:
    """Stacked gaps p_a - p_b (3 per closure) in world axes [m]."""
    m, d = chain.model, chain.data
    pin.framesForwardKinematics(m, d, q)
    return np.concatenate(
        [d.oMf[a].translation - d.oMf[b].translation for a, b in chain.frame_pairs]
    )


def closure_jacobian(chain: ClosedChain, q: Array) -> Array:
    """d(residual)/dq in world axes, (3k, nv); assumes nothing computed beforehand."""
    m, d = chain.model, chain.data
    pin.computeJointJacobians(m, d, q)
    pin.updateFramePlacements(m, d)
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    rows = [
        pin.getFrameJacobian(m, d, a, lwa)[:3] - pin.getFrameJacobian(m, d, b, lwa)[:3]
        for a, b in chain.frame_pairs
    ]
    return np.vstack(rows)


def constraint_jacobian(chain: ClosedChain, q: Array) -> Array:
    """Pinocchio's constraint Jacobian (3k, nv) of the closures (LOCAL contact frames)."""
    m, d = chain.model, chain.data
    pin.computeJointJacobians(m, d, q)
    for cm, cd in zip(chain.constraints, chain.constraint_datas, strict=True):
        cm.calc(m, d, cd)
    return np.asarray(pin.getConstraintsJacobian(m, d, chain.constraints, chain.constraint_datas))


def project(
    chain: ClosedChain,
    q0: Array,
    locked_v: Indices = (),
    tol: float = PROJECTION_TOL,
    max_iter: int = PROJECTION_MAX_ITER,
    polished: bool = True,
) -> Array:
    """The configuration nearest q0 (in the free coordinates) that closes every loop.

    Damped Gauss–Newton with backtracking on the world-axes residual, polished to rounding
    once below `tol` (`newton.polish`) unless `polished` is False; velocity coordinates in
    `locked_v` keep their value. Raises `ConvergenceError` if the gap stays above `tol`.
    """
    m = chain.model
    free = chain.dependent_v(locked_v)

    def residual(t: Array) -> Array:
        return closure_residual(chain, t)

    def step_at(t: Array, r: Array) -> Array:
        Jf = closure_jacobian(chain, t)[:, free]
        JJ = Jf @ Jf.T
        mu = PROJECTION_DAMPING * max(float(np.trace(JJ)), 1.0)
        step = np.zeros(m.nv)
        step[free] = -Jf.T @ np.linalg.solve(JJ + mu * np.eye(len(r)), r)
        return step

    q, r, converged = solve(m, np.array(q0, dtype=float), step_at, residual, tol, max_iter,
                            polished)
    if converged:
        return q
    raise ConvergenceError(
        f"projection onto the loop closures did not converge in {max_iter} iterations "
        f"(largest gap {np.max(np.abs(r)):.3g} m > {tol:g} m); try a closer start"
    )


def null_space_from_jacobian(Jc: Array, independent: Indices) -> Array:
    """S (nv, n_ind) with Jc S = 0 and identity rows at `independent` (any library's Jc).

    Raises `SingularPoseError` when the dependent block is singular (the independent rates
    no longer fix the motion).
    """
    split = _split(Jc.shape[1], _key(independent))
    Jd = Jc.take(split.dependent, axis=1)
    if Jd.shape[0] != Jd.shape[1]:
        raise InvalidInputError(
            f"{Jd.shape[0]} closure equations for {Jd.shape[1]} dependent rates: need as many"
        )
    lu, piv, info = lapack.dgetrf(Jd)
    rcond = lapack.dgecon(lu, lapack.dlange("1", Jd))[0] if info == 0 else 0.0
    if not rcond > DEPENDENT_RCOND:
        raise SingularPoseError(
            f"constraint Jacobian's dependent block is singular (rcond {rcond:.3g} "
            f"<= {DEPENDENT_RCOND:g}): the independent rates do not fix the motion"
        )
    S = split.identity.copy()
    S[split.dependent] = -lapack.dgetrs(lu, piv, Jc.take(split.independent, axis=1))[0]
    return S


def project_mass(M: Array, S: Array) -> Array:
    """Sᵀ M S, symmetrised: the mass matrix in the independent rates."""
    Mr = S.T @ M @ S
    return 0.5 * (Mr + Mr.T)


def null_space_map(
    chain: ClosedChain, q: Array, independent_v: Indices | None = None
) -> Array:
    """S (nv, n_ind) with q̇ = S u spanning the closures' velocity null space.

    The rows of S at `independent_v` (default: actuated joints) are the identity; the rest
    solve the constraint Jacobian's dependent block (`null_space_from_jacobian`).
    """
    ind = chain.actuated_v if independent_v is None else np.asarray(independent_v)
    return null_space_from_jacobian(constraint_jacobian(chain, q), ind)


def null_space_and_frame_jacobian(
    chain: ClosedChain, q: Array, frame_id: int, independent_v: Indices | None = None
) -> tuple[Array, Array]:
    """`null_space_map` and a frame's Jacobian (6, nv) in LOCAL_WORLD_ALIGNED axes at q, from
    one pass of the joint Jacobians (the constraint Jacobian's leaves them in the data;
    getFrameJacobian places the frame from its joint itself)."""
    m, d = chain.model, chain.data
    S = null_space_map(chain, q, independent_v)
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    return S, np.asarray(pin.getFrameJacobian(m, d, frame_id, lwa))


def frame_twist_map(chain: ClosedChain, q: Array, S: Array, frame_id: int) -> Array:
    """(6, n): [velocity of the frame origin; angular velocity], world axes, per unit u."""
    m, d = chain.model, chain.data
    pin.computeJointJacobians(m, d, q)
    pin.updateFramePlacements(m, d)
    Jf = pin.getFrameJacobian(m, d, frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    return np.asarray(Jf) @ S


# ---- dynamics --------------------------------------------------------------------------
def joint_space_mass(chain: ClosedChain, q: Array) -> Array:
    """M(q) of the tree (nv, nv), symmetrised (crba fills the upper triangle)."""
    M = np.array(pin.crba(chain.model, chain.data, q))
    lower = _strict_lower(chain.model.nv)
    M[lower] = M.T[lower]
    return M


def reduced_mass(chain: ClosedChain, q: Array, S: Array) -> Array:
    """Sᵀ M S: the mass matrix in the independent rates."""
    return project_mass(joint_space_mass(chain, q), S)


@contextlib.contextmanager
def gravity(chain: ClosedChain, on: bool) -> Iterator[None]:
    """Temporarily switch the model's gravity off (or leave it as it is)."""
    saved = pin.Motion(chain.model.gravity)
    if not on:
        chain.model.gravity = pin.Motion.Zero()
    try:
        yield
    finally:
        chain.model.gravity = saved


def constrained_accelerations(
    chain: ClosedChain, q: Array, v: Array, tau: Array, with_gravity: bool = True
) -> Array:
    """q̈ from Pinocchio's `constraintDynamics` for joint torques `tau` (nv)."""
    m, d = chain.model, chain.data
    with gravity(chain, with_gravity):
        ddq = pin.constraintDynamics(m, d, q, v, tau, chain.constraints, chain.constraint_datas)
    return np.array(ddq)


def kinetic_energy(chain: ClosedChain, q: Array, v: Array) -> float:
    """Total kinetic energy [J], Pinocchio's sum over the bodies' spatial velocities (never
    its joint-space mass matrix, which the energy checks hold M against)."""
    return float(pin.computeKineticEnergy(chain.model, chain.data, q, v))


def body_reduced_masses(chain: ClosedChain, q: Array, S: Array) -> Array:
    """Per joint body j: Sᵀ J_jᵀ I_j J_j S (njoints, n, n); their sum is Sᵀ M S."""
    m, d = chain.model, chain.data
    pin.computeJointJacobians(m, d, q)
    out = np.zeros((m.njoints, S.shape[1], S.shape[1]))
    for j in range(1, m.njoints):
        if m.inertias[j].mass == 0.0:
            continue
        A = pin.getJointJacobian(m, d, j, pin.ReferenceFrame.LOCAL) @ S
        out[j] = A.T @ m.inertias[j].matrix() @ A
    return out


def acceleration_drift(chain: ClosedChain, q: Array, v: Array) -> Array:
    """Closure accelerations at q̈ = 0 (3k, world axes): the term J̇ q̇ of J q̈ + J̇ q̇ = 0."""
    m, d = chain.model, chain.data
    pin.forwardKinematics(m, d, q, v, np.zeros(m.nv))
    pin.updateFramePlacements(m, d)
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    acc = [
        pin.getFrameClassicalAcceleration(m, d, a, lwa).linear
        - pin.getFrameClassicalAcceleration(m, d, b, lwa).linear
        for a, b in chain.frame_pairs
    ]
    return np.concatenate(acc)


def consistent_acceleration(
    chain: ClosedChain, q: Array, v: Array, du: Array, independent_v: Indices
) -> Array:
    """q̈ (nv) with the given independent accelerations that keeps every closure closed."""
    ind = np.asarray(independent_v)
    dep = chain.dependent_v(ind)
    gamma = acceleration_drift(chain, q, v)
    J = closure_jacobian(chain, q)
    a = np.zeros(chain.model.nv)
    a[ind] = du
    a[dep] = -np.linalg.solve(J[:, dep], J[:, ind] @ du + gamma)
    return a


def actuator_forces(
    chain: ClosedChain, q: Array, v: Array, a: Array, with_gravity: bool = True
) -> Array:
    """Actuator torques that produce the closure-consistent motion (q, q̇, q̈).

    d'Alembert on the constrained system: Sᵀ (rnea(q, q̇, q̈) - E_a τ_a) = 0 with S the
    actuated null-space map and Sᵀ E_a = I, so τ_a = Sᵀ rnea(q, q̇, q̈).
    """
    S = null_space_map(chain, q)
    with gravity(chain, with_gravity):
        tau = np.array(pin.rnea(chain.model, chain.data, q, v, a))
    return S.T @ tau


def actuated_torque_vector(chain: ClosedChain, tau_a: Array) -> Array:
    """The joint-space torque vector (nv) with `tau_a` on the actuated joints only."""
    tau = np.zeros(chain.model.nv)
    tau[chain.actuated_v] = tau_a
    return tau
