"""The analytic inverse dynamics against Pinocchio's closed chain, two ways.

At a platform motion (pose, twist, acceleration; any ω, α; payload; gravity either way):

- **rnea**: the closed chain's joint motion consistent with the platform's, q̇ = S_x ν and
  q̈ = S_x ν̇ + drift (the platform's free-flyer rates ν independent), gives the motor torques
  τ = Sᵀ rnea(q, q̇, q̈) (S the motors' null-space map; `hexa_pin.closedchain.constrained`), which
  must equal `hexa_pin.families.hexa.inverse_dynamics.inverse_dynamics`;
- **constraintDynamics**: driven by the analytic τ on the motors alone, Pinocchio's
  constrained forward dynamics must give back the commanded platform acceleration, linear
  and angular.

The payload is added to the platform body's inertia of the model for the check, and removed
after. Pinocchio's free-flyer rates are in platform axes: ν = [Rᵀ v; Rᵀ ω] and, since
d/dt Rᵀ = -Rᵀ [ω]×, ν̇ = [Rᵀ (a - ω × v); Rᵀ α].
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY, NO_PAYLOAD, Payload, check_gravity
from hexa_pin.families.hexa.motion import PlatformMotion, platform_motion

if TYPE_CHECKING:
    from hexa_pin.families.hexa.model.pinocchio_model import HexaModel

Array = NDArray[np.float64]

#: Analytic τ vs Sᵀ rnea, and the platform acceleration constraintDynamics gives back from
#: the analytic τ, relative: both sides exact, so only rounding separates them, amplified by
#: the conditioning of J_X and of the closures' dependent block; observed up to 2.7e-14 at
#: verify's poses (parallel measure >= 1e-3) and 2.8e-12 down to a measure of 1e-8. 1e-9
#: leaves that room and still catches a dropped term: the smallest, the rods' spin, moves τ
#: by ~7e-6 of its scale.
INVERSE_DYNAMICS_TOL = 1e-9


@contextlib.contextmanager
def loaded(hexa: HexaModel, payload: Payload, gravity: Array) -> Iterator[None]:
    """The model with the payload fixed to its platform body and the given gravity."""
    import pinocchio as pin  # lazy, as all of Pinocchio here: verify reads this module's tolerance

    from hexa_pin.families.hexa.model.pinocchio_model import PLATFORM_JOINT

    model = hexa.model
    jid = model.getJointId(PLATFORM_JOINT)
    inertia = model.inertias[jid].copy()
    saved_gravity = pin.Motion(model.gravity)
    if payload.mass > 0.0 or np.any(payload.inertia_array):
        extra = pin.Inertia(payload.mass, payload.com_array, payload.inertia_array)
        model.inertias[jid] = inertia + extra
    model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
    try:
        yield
    finally:
        model.inertias[jid] = inertia
        model.gravity = saved_gravity


def free_flyer_rates(
    R: Array, v: Array, w: Array, a: Array, al: Array
) -> tuple[Array, Array]:
    """ν and ν̇ (6,) of Pinocchio's platform free-flyer for a motion in base axes."""
    nu = np.concatenate([R.T @ v, R.T @ w])
    dnu = np.concatenate([R.T @ (a - np.cross(w, v)), R.T @ al])
    return nu, dnu


def joint_motion(hexa: HexaModel, q: Array, nu: Array, dnu: Array) -> tuple[Array, Array]:
    """q̇, q̈ (nv,) of the closed chain moving with the platform's free-flyer rates ν, ν̇."""
    from hexa_pin.closedchain import constrained as cc

    chain = hexa.chain
    ff = np.arange(hexa.platform_v, hexa.platform_v + 6)
    qd = cc.null_space_map(chain, q, ff) @ nu
    return qd, cc.consistent_acceleration(chain, q, qd, dnu, ff)


@dataclass(frozen=True)
class InverseDynamicsErrors:
    """Per sample (N,): the analytic τ against Pinocchio's, relative to max|τ_Pinocchio|;
    the platform acceleration constraintDynamics(τ) gives, relative to the commanded one
    (linear to max(|a|, |g|), angular to max(|α|, |g|/r_P)); and Pinocchio's τ (N, 6)."""

    torque: Array
    linear: Array
    angular: Array
    tau_pinocchio: Array

    @property
    def worst(self) -> float:
        return float(max(self.torque.max(), self.linear.max(), self.angular.max()))


def pinocchio_torques(
    hexa: HexaModel, motion: PlatformMotion, gravity: Array, payload: Payload = NO_PAYLOAD
) -> tuple[Array, list[tuple[Array, Array]]]:
    """The Pinocchio route: τ (N, 6) = Sᵀ rnea(q, q̇, q̈) at the motion's N samples (the
    module doc), and each sample's (q, q̇) for what else is asked of the model there."""
    from hexa_pin.closedchain import constrained as cc
    from hexa_pin.families.hexa.model.pinocchio_model import assemble

    m = motion
    tau = np.empty((len(m.position), 6))
    states = []
    with loaded(hexa, payload, gravity):
        qs = assemble(hexa, m.position, m.rotation)
        for k, q in enumerate(qs):
            nu, dnu = free_flyer_rates(m.rotation[k], m.velocity[k], m.omega[k], m.accel[k],
                                       m.alpha[k])
            qd, qdd = joint_motion(hexa, q, nu, dnu)
            tau[k] = cc.actuator_forces(hexa.chain, q, qd, qdd)
            states.append((q, qd))
    return tau, states


def compare_inverse_dynamics(
    design: Design | HexaModel,
    x: ArrayLike,
    v: ArrayLike,
    a: ArrayLike,
    rotations: ArrayLike | None = None,
    omega: ArrayLike | None = None,
    alpha: ArrayLike | None = None,
    gravity: ArrayLike = DEFAULT_GRAVITY,
    payload: Payload | None = None,
) -> InverseDynamicsErrors:
    """Both checks of the module doc at N samples (arguments as `inverse_dynamics`, (N, 3))."""
    from hexa_pin.closedchain import constrained as cc
    from hexa_pin.families.hexa.model.pinocchio_model import build_hexa

    hexa = build_hexa(design) if isinstance(design, Design) else design
    load = NO_PAYLOAD if payload is None else payload
    g = check_gravity(gravity)
    m = platform_motion(x, v, a, rotations, omega, alpha)
    tau_a = inverse_dynamics(hexa.design, m.position, m.velocity, m.accel, m.rotation, m.omega,
                             m.alpha, g, load)
    tau_p, states = pinocchio_torques(hexa, m, g, load)
    ff = np.arange(hexa.platform_v, hexa.platform_v + 6)
    n = len(m.position)
    lin, ang = np.empty(n), np.empty(n)
    g_norm = float(np.linalg.norm(g))
    with loaded(hexa, load, g):
        for k, (q, qd) in enumerate(states):
            R = m.rotation[k]
            back = cc.constrained_accelerations(
                hexa.chain, q, qd, cc.actuated_torque_vector(hexa.chain, tau_a[k])
            )[ff]
            a_back = R @ back[:3] + np.cross(m.omega[k], m.velocity[k])
            lin[k] = np.linalg.norm(a_back - m.accel[k]) / max(
                float(np.linalg.norm(m.accel[k])), g_norm, 1e-300)
            ang[k] = np.linalg.norm(R @ back[3:] - m.alpha[k]) / max(
                float(np.linalg.norm(m.alpha[k])), g_norm / hexa.design.r_P, 1e-300)
    scale = np.maximum(np.max(np.abs(tau_p), axis=-1), 1e-300)
    return InverseDynamicsErrors(np.max(np.abs(tau_a - tau_p), axis=-1) / scale, lin, ang, tau_p)


def random_motions(
    rng: np.random.Generator, n: int, speed: float, accel: float, spin: float = 2.0,
    spin_accel: float = 20.0,
) -> tuple[Array, Array, Array, Array]:
    """v, ω, a, α (n, 3): random directions, magnitudes uniform up to speed [m/s], spin
    [rad/s], accel [m/s²] and spin_accel [rad/s²]."""
    out = []
    for top in (speed, spin, accel, spin_accel):
        d = rng.normal(size=(n, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        out.append(d * rng.uniform(0.0, top, size=(n, 1)))
    return out[0], out[1], out[2], out[3]


#: The motions of verify's payload check (`hexa_pin.checks.design_check`): speeds up to
#: 1 m/s and 2 rad/s, accelerations up to 10 m/s² and 20 rad/s² (a fast pick-and-place
#: Hexa's), random directions.
VERIFY_MOTION = {"speed": 1.0, "accel": 10.0, "spin": 2.0, "spin_accel": 20.0}
#: verify's payload: off the platform's centre, with a full inertia.
VERIFY_PAYLOAD = Payload(
    0.5, (0.01, -0.02, 0.03), ((2e-4, 1e-5, 0.0), (1e-5, 3e-4, 2e-5), (0.0, 2e-5, 4e-4))
)
