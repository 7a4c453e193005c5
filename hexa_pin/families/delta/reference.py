"""The Delta's quantities from Pinocchio alone (its URDF and closures), for the tests and
`tools/delta_check.py`: the second route the closed-form model is held against.

Nothing here uses the closed-form model but to start the projection: the configuration is
assembled by `hexa_pin.closedchain.constrained.project` with the motors locked, J comes from the
closures' null space S, M is Sᵀ M S and τ is Sᵀ rnea at a closure-consistent q̈.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hexa_pin.closedchain.constrained import (
    ClosedChain,
    actuator_forces,
    closed_chain,
    closure_residual,
    consistent_acceleration,
    kinetic_energy,
    null_space_map,
    project,
    reduced_mass,
)
from hexa_pin.errors import ConvergenceError
from hexa_pin.families.delta.design import CLOSED_LOOP, MOTORS, DeltaDesign
from hexa_pin.families.delta.kinematics import arm_state

Array = NDArray[np.float64]

#: An assembled configuration must close every loop to this [m] and keep the platform's
#: axes the base's to this [rad]: the projection stops at 1e-13 m.
ASSEMBLY_TOL = 1e-11


@dataclass(frozen=True)
class PinocchioDelta:
    """A Delta's closed chain on Pinocchio, and where its platform's freedoms sit."""

    chain: ClosedChain
    platform_q: int  # q index of the platform joint (translation, then quaternion)
    platform_v: int  # v index (linear velocity, then angular, LOCAL = base axes here)
    gravity_base: Array  # the model's gravity in base axes (3,) [m/s²]


def pinocchio_delta(urdf: Path, base_frame: str = "base") -> PinocchioDelta:
    """Build the closed chain of a Delta URDF with its six point closures and motors."""
    pm = pin.buildModelFromUrdf(str(urdf))
    chain = closed_chain(pm, CLOSED_LOOP, MOTORS)
    joint = pm.joints[pm.getJointId("platform_joint")]
    base = pm.frames[pm.getFrameId(base_frame)].placement
    g_base = base.rotation.T @ np.asarray(pm.gravity.linear)
    return PinocchioDelta(chain, joint.idx_q, joint.idx_v, g_base)


def assemble(ref: PinocchioDelta, design: DeltaDesign, x: Array, theta: Array) -> Array:
    """The closed configuration q of one pose x (3,) [m] at motor angles theta (3,) [rad]:
    a start from the rods' directions, then `project` with the motors locked.

    Raises:
        ConvergenceError: the loops do not close, or the platform turned.
    """
    m = ref.chain.model
    q = pin.neutral(m)
    st = arm_state(design, x[None], theta[None])
    e, a = design.arm_axes()
    for i in range(3):
        q[m.joints[m.getJointId(MOTORS[i])].idx_q] = theta[i]
        xa = np.cos(theta[i]) * e[i] + np.sin(theta[i]) * np.array([0.0, 0.0, 1.0])
        ya = np.cross(a[i], xa)
        u = st.d[0, i] / design.l_b
        alpha = np.arctan2(u @ ya, u @ xa)
        beta = -np.arcsin(np.clip(u @ a[i], -1.0, 1.0))
        for k in (2 * i + 1, 2 * i + 2):
            q[m.joints[m.getJointId(f"elbow_{k}_a")].idx_q] = alpha
            q[m.joints[m.getJointId(f"elbow_{k}_b")].idx_q] = beta
    q[ref.platform_q:ref.platform_q + 3] = x
    q[ref.platform_q + 3:ref.platform_q + 7] = [0.0, 0.0, 0.0, 1.0]
    q = project(ref.chain, q, locked_v=ref.chain.actuated_v)
    quat = q[ref.platform_q + 3:ref.platform_q + 6]
    if np.max(np.abs(closure_residual(ref.chain, q))) > ASSEMBLY_TOL or \
            np.max(np.abs(quat)) > ASSEMBLY_TOL:
        raise ConvergenceError(f"pose x={x.tolist()} m did not assemble with its platform level")
    return q


@dataclass(frozen=True)
class Reference:
    """Pinocchio's quantities at one pose (motor order `MOTORS`)."""

    J: Array  # (3, 3) θ̇ = J v, from the inverse of S's platform rows
    M: Array  # (3, 3) Sᵀ M S
    tau: Array  # (3,) Sᵀ rnea at the motion given, with the model's gravity
    energy: float  # kinetic energy at q̇ = S θ̇ [J]
    platform_omega: Array  # (3,) the platform's angular velocity rows of S θ̇ (0 if level)


def reference(ref: PinocchioDelta, q: Array, dtheta: Array, ddtheta: Array) -> Reference:
    """Pinocchio's J, M, τ and energy at closed configuration q for motor rates dtheta
    [rad/s] and ddtheta [rad/s²] (3,) (q̈ closure-consistent, `consistent_acceleration`)."""
    chain = ref.chain
    S = null_space_map(chain, q)
    lin = S[ref.platform_v:ref.platform_v + 3]
    J = np.linalg.inv(lin).astype(float, copy=False)
    dq = S @ dtheta
    ddq = consistent_acceleration(chain, q, dq, ddtheta, chain.actuated_v)
    tau = actuator_forces(chain, q, dq, ddq)
    omega = S[ref.platform_v + 3:ref.platform_v + 6] @ dtheta
    return Reference(J, reduced_mass(chain, q, S), tau, kinetic_energy(chain, q, dq), omega)
