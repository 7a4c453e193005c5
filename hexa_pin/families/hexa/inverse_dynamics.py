"""Motor torques of a platform motion: the Hexa's full inverse dynamics, from the bodies of M.

**Route.** The motor angles θ are independent coordinates of the closed chain (ideal joints,
no friction). Each body b has its centre velocity v_b = A_b θ̇ and angular velocity
ω_b = B_b θ̇ linear in θ̇: the maps of the mass matrix (`hexa_pin.families.hexa.mass_matrix`, eqs.
26-49 and the
rods' spin). By virtual power (d'Alembert, Kane) the motor torques are

    τ = Σ_b A_bᵀ m_b (a_b - g) + B_bᵀ (I_b α_b + ω_b × I_b ω_b)                        (1)

with a_b, α_b the body's true accelerations and g the acceleration of gravity
(`hexa_pin.families.hexa.loads`). Putting a_b = A_b θ̈ + Ȧ_b θ̇ and α_b = B_b θ̈ + Ḃ_b θ̇ in (1) gives

    τ = M θ̈ + τ_v(θ, θ̇) + τ_g(θ),      M = Σ_b m_b A_bᵀ A_b + B_bᵀ I_b B_b (the same M),
    τ_v = Σ_b A_bᵀ m_b Ȧ_b θ̇ + B_bᵀ (I_b Ḃ_b θ̇ + ω_b × I_b ω_b),   τ_g = -Σ_b A_bᵀ m_b g,

which is Lagrange's d/dt(∂T/∂θ̇) - ∂T/∂θ + ∂V/∂θ for T = ½ θ̇ᵀ M θ̇ (the tests check the
power balance τ·θ̇ = d(T + V)/dt). Nothing here forms Ȧ or Ḃ: (1) is evaluated from each
body's accelerations (`hexa_pin.families.hexa.motion`: θ̈ and the joints' accelerations in closed
form), and
the transposed maps are applied as forces at the joints:

- **Platform** and **payload** (m, centre c, inertia I_c; `hexa_pin.families.hexa.loads.Payload`):
their
  twist is Ẋ = K θ̇ with K = J⁻¹, so their part of (1) is Kᵀ W, W = [f; n] the Newton-Euler
  wrench about the platform centre: f = m_P (a - g), n = I_w α + ω × I_w ω, I_w = R I_P Rᵀ;
  the payload at r = R c adds f_c = m (a + α × r + ω × (ω × r) - g) and
  n_c = r × f_c + I_cw α + ω × I_cw ω with I_cw = R I_c Rᵀ.
- **Arm i** turns about its fixed hinge h_i at θ̇_i: I_h θ̈_i with I_h = I_a + m_a l1²/4
  (eqs. 30-32; ω × I ω has no component along h), and gravity on its centre at mid-arm,
  -(m_a/2) g·∂U_i/∂θ_i.
- **Rod i**: its centre is (U_i + P_i)/2, so its translation is the force
  F_t = (m_r/2)(a_c - g) at each end. Its angular velocity is ω_r = ω_⊥ + s n with n = λ/l2,
  ω_⊥ = n × ṅ (eq. 39) and the spin s = c (h·ω_⊥)/(1 - c²), c = h·n, that the universal joint
  fixes (`hexa_pin.families.hexa.mass_matrix`). Its angular momentum about its centre, H = I_t ω_⊥
  + I_ax s n,
  gives the torque N = Ḣ = I_t n × n̈ + I_ax (ṡ n + s ṅ) with
  ṡ = (ċ (h·ω_⊥) + c h·(n × n̈) + 2 s c ċ)/(1 - c²), ċ = h·ṅ; written as Ḣ, the gyroscopic
  ω_r × I ω_r = -(I_t - I_ax) s ṅ never appears (it turns the I_t s ṅ of I α_r into
  I_ax s ṅ). Since
  ω_r = L λ̇ with L = (1 + k n hᵀ)[n]×/l2, k = c/(1 - c²), N does work on λ̇ = v_P - v_U as
  the force F_r = (N + k (n·N) h) × n / l2: F_P = F_t + F_r acts at P_i, F_U = F_t - F_r at U_i.

Collected: τ_i = I_h θ̈_i + ∂U_i/∂θ_i·(F_Ui - (m_a/2) g) + (Kᵀ W)_i with
W = platform's + payload's + Σ_i [F_Pi; R p_i × F_Pi] and Kᵀ W = diag(λ_q) J_X⁻ᵀ W: one 6×6
solve, K itself never formed. Torques are about the motor axes h_i in the sense of θ_i.

**What this shows about eqs. 55-56.** The paper keeps τ = M J Ẍ. At the same M the full
torque is M J Ẍ + M J̇ Ẋ + τ_v + τ_g: eq. 55 drops (i) M J̇ Ẋ, the motor accelerations that
the platform's velocity alone causes (θ̈ ≠ J Ẍ even at Ẍ = 0); (ii) τ_v, quadratic in θ̇, from
the rods' centripetal accelerations and turning axes and the platform's ω × I ω (the arms,
on fixed axes, have none); (iii) τ_g, set by the pose alone. (i) and (ii) grow as the
platform speed squared and (iii) is constant, so beside the inertial term they scale as
v²/(a L) and g/a: eq. 55 is the torque only for motions whose accelerations dominate both.
The index η_M (eqs. 57-60), a property of M J alone, is untouched; the torques it implies are
not the motors'. `tools/neglected_terms.py` measures the omission along moves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError, SingularPoseError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import LegState, as_geometry
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY, NO_PAYLOAD, Payload, check_gravity
from hexa_pin.families.hexa.motion import (
    LegMotion,
    PlatformMotion,
    leg_motion,
    platform_motion,
    regular_state,
)

Array = NDArray[np.float64]

#: A rod within this of parallel to its motor axis, 1 - (h·n)² below it, is at the universal
#: joint's own singularity: the spin s = c (h·ω_⊥)/(1 - c²) and its inertia term diverge
#: (as in M's exact model). 1e-8 is a rod within 1e-4 rad of its hinge axis, far past any
#: working pose; the Hexa's workspace keeps 1 - c² above ~0.1.
UJOINT_SINGULAR_TOL = 1e-8


def _dot(a: Array, b: Array) -> Array:
    return np.einsum("...k,...k->...", a, b)


def _hinge(geom: Geometry, like: Array) -> Array:
    return np.broadcast_to(geom.hinge, like.shape)


def spin_factor(geom: Geometry, state: LegState) -> tuple[Array, Array]:
    """(n, k) per leg: the rod direction n = λ/l2 (..., 6, 3) and k = c/(1 - c²), c = h·n
    (..., 6), the universal joint's spin per unit h·ω_⊥. Raises SingularPoseError at the
    joint's singularity (`UJOINT_SINGULAR_TOL`)."""
    n = state.lam / geom.l2[..., None, None]
    c = _dot(_hinge(geom, n), n)
    gap = 1.0 - c**2
    if np.any(gap < UJOINT_SINGULAR_TOL):
        k = int(np.flatnonzero((gap < UJOINT_SINGULAR_TOL).any(axis=-1).ravel())[0])
        raise SingularPoseError(
            f"pose #{k} puts a rod within {np.sqrt(np.min(gap)):.3g} rad of its motor axis: "
            f"the universal joint's singularity (1 - (h.n)^2 < {UJOINT_SINGULAR_TOL:g})"
        )
    return n, c / gap


def _rod_end_forces(
    geom: Geometry, state: LegState, legs: LegMotion, g: Array
) -> tuple[Array, Array]:
    """The rods' part of (1) as forces (..., 6, 3) at P_i and at U_i (module doc)."""
    l2 = geom.l2[..., None, None]
    n, k = spin_factor(geom, state)
    h = _hinge(geom, n)
    nd, ndd = legs.lam_dot / l2, legs.lam_ddot / l2
    w_perp = np.cross(n, nd)
    wd_perp = np.cross(n, ndd)
    c, cd = _dot(h, n), _dot(h, nd)
    hw = _dot(h, w_perp)
    s = k * hw
    sd = (cd * hw + c * _dot(h, wd_perp) + 2.0 * s * c * cd) / (1.0 - c**2)
    i_t = geom.rod_inertia_transverse[..., None, None]
    i_ax = geom.rod_inertia_axial[..., None, None]
    N = i_t * wd_perp + i_ax * (sd[..., None] * n + s[..., None] * nd)
    F_r = np.cross(N + (k * _dot(n, N))[..., None] * h, n) / l2
    a_c = 0.5 * (legs.a_P + legs.a_U)
    F_t = 0.5 * geom.rod_mass[..., None, None] * (a_c - g)
    return F_t + F_r, F_t - F_r


def _rigid_wrench(
    mass: Array, inertia_world: Array, r: Array, motion: PlatformMotion, g: Array
) -> Array:
    """Newton-Euler wrench (..., 6) about the platform centre of a body fixed to the platform
    with its centre at r (..., 3) from it [m] and its inertia there in base axes (..., 3, 3)."""
    w, al = motion.omega, motion.alpha
    a_c = motion.accel + np.cross(al, r) + np.cross(w, np.cross(w, r))
    f = mass[..., None] * (a_c - g)
    Iw = np.einsum("...ij,...j->...i", inertia_world, w)
    n = np.cross(r, f) + np.einsum("...ij,...j->...i", inertia_world, al) + np.cross(w, Iw)
    return np.concatenate([f, n], axis=-1)


def platform_wrench(
    geom: Geometry, motion: PlatformMotion, g: Array, payload: Payload = NO_PAYLOAD
) -> Array:
    """The platform's and the payload's Newton-Euler wrench [f; n] (..., 6) about the platform
    centre in base axes [N, N m], gravity included."""
    R = motion.rotation
    Rt = np.swapaxes(R, -1, -2)
    batch = np.broadcast_shapes(geom.shape, motion.position.shape[:-1])
    m_p = np.broadcast_to(geom.platform_mass, batch)
    W = _rigid_wrench(m_p, R @ geom.platform_inertia @ Rt, np.zeros(3), motion, g)
    if payload.mass > 0.0 or np.any(payload.inertia_array):
        r = np.einsum("...ij,j->...i", R, payload.com_array)
        I_c = R @ payload.inertia_array @ Rt
        W = W + _rigid_wrench(np.full(batch, payload.mass), I_c, r, motion, g)
    return W


def torques_at(
    geom: Geometry,
    state: LegState,
    motion: PlatformMotion,
    g: Array,
    payload: Payload = NO_PAYLOAD,
) -> Array:
    """τ (..., 6) [N m] at regular poses (the caller has checked them): the module doc's sum."""
    legs = leg_motion(geom, state, motion)
    F_P, F_U = _rod_end_forces(geom, state, legs, g)
    W = platform_wrench(geom, motion, g, payload)
    W = W + np.concatenate([F_P.sum(axis=-2), np.cross(state.Rp, F_P).sum(axis=-2)], axis=-1)
    arm_weight = 0.5 * geom.arm_mass[..., None, None] * g
    direct = geom.arm_hinge_inertia[..., None] * legs.theta_ddot + _dot(
        state.dU, F_U - arm_weight
    )
    y = np.linalg.solve(np.swapaxes(state.JX, -1, -2), W[..., None])[..., 0]
    return direct + state.jq * y


def _checked(
    design: Design | Geometry,
    x: ArrayLike,
    v: ArrayLike | None,
    a: ArrayLike | None,
    rotations: ArrayLike | None,
    omega: ArrayLike | None,
    alpha: ArrayLike | None,
    gravity: ArrayLike,
    payload: Payload | None,
) -> tuple[Geometry, LegState, PlatformMotion, Array, Payload]:
    geom = as_geometry(design)
    motion = platform_motion(x, v, a, rotations, omega, alpha)
    g = check_gravity(gravity)
    load = NO_PAYLOAD if payload is None else payload
    if not isinstance(load, Payload):
        raise InvalidInputError(f"payload={payload!r} must be a hexa_pin.Payload or None")
    state = regular_state(geom, motion)
    spin_factor(geom, state)  # the universal joints' singularity, before any NaN
    return geom, state, motion, g, load


def inverse_dynamics(
    design: Design | Geometry,
    x: ArrayLike,
    v: ArrayLike | None,
    a: ArrayLike | None,
    rotations: ArrayLike | None = None,
    omega: ArrayLike | None = None,
    alpha: ArrayLike | None = None,
    gravity: ArrayLike = DEFAULT_GRAVITY,
    payload: Payload | None = None,
) -> Array:
    """Motor torques that drive the platform through a motion: τ = M θ̈ + τ_v + τ_g (+ payload).

    The full inverse dynamics derived in this module's doc from the bodies of the mass matrix
    (platform, arms, rods with their spin; eqs. 26-49), which the paper's eq. 55 truncates to
    M J Ẍ; checked against Pinocchio's constrained dynamics (`hexa-pin verify`).

    Args:
        design: a Design (or a Geometry; its batch axes broadcast with the poses').
        x: (N, 3) platform centre [m]; v: (N, 3) its velocity [m/s] (None: 0); a: (N, 3) its
            acceleration [m/s²] (None: 0); base axes, any leading shape, the same for all.
        rotations: (N, 3, 3) platform orientations in base axes, or None (identity).
        omega, alpha: (N, 3) angular velocity [rad/s] and acceleration [rad/s²] in base
            axes, or None (zero).
        gravity: the acceleration of gravity in base axes [m/s²]; the default (0, 0, +9.81)
            is a ceiling-mounted robot, (0, 0, -9.81) a floor-mounted one
            (`hexa_pin.families.hexa.loads`).
        payload: a `Payload` carried by the platform, or None.

    Returns:
        τ (N, 6) [N m], the torque each motor applies to its arm about its axis h_i in the
        sense of θ_i.

    Raises:
        InvalidInputError: a non-finite or wrongly shaped argument, a rotation that is not
        one, a payload that is not a Payload. UnreachablePoseError, SingularPoseError: a pose
        the legs cannot reach, a serial or parallel singularity, or a rod along its motor axis.
    """
    geom, state, motion, g, load = _checked(
        design, x, v, a, rotations, omega, alpha, gravity, payload
    )
    return torques_at(geom, state, motion, g, load)


@dataclass(frozen=True)
class TorqueTerms:
    """τ split in motor coordinates (each (..., 6) [N m], the payload in every term):
    `inertial` = M θ̈, `velocity` = τ_v(θ, θ̇), `gravity` = τ_g(θ); their sum is `total`."""

    inertial: Array
    velocity: Array
    gravity: Array
    total: Array


def torque_terms(
    design: Design | Geometry,
    x: ArrayLike,
    v: ArrayLike | None,
    a: ArrayLike | None,
    rotations: ArrayLike | None = None,
    omega: ArrayLike | None = None,
    alpha: ArrayLike | None = None,
    gravity: ArrayLike = DEFAULT_GRAVITY,
    payload: Payload | None = None,
) -> TorqueTerms:
    """`inverse_dynamics` split as τ = M θ̈ + τ_v(θ, θ̇) + τ_g(θ); same arguments and errors.

    τ is affine in θ̈ and in g, so each term is τ of a motion of its own at the same pose:
    M θ̈ at rest with the motor accelerations θ̈ (platform acceleration K θ̈), τ_v with the
    velocities and θ̈ = 0, τ_g at rest. Their sum is the total to rounding.
    """
    geom, state, motion, g, load = _checked(
        design, x, v, a, rotations, omega, alpha, gravity, payload
    )
    theta_ddot = leg_motion(geom, state, motion).theta_ddot
    accel_in = np.asarray(
        np.linalg.solve(state.JX, (state.jq * theta_ddot)[..., None])[..., 0], dtype=float
    )
    zero = np.zeros_like(motion.position)
    zero_g = np.zeros(3)

    def at(v_: Array, w_: Array, a6: Array, grav: Array) -> Array:
        m = PlatformMotion(motion.position, motion.rotation, v_, w_, a6[..., :3], a6[..., 3:])
        return torques_at(geom, state, m, grav, load)

    accel = np.concatenate([motion.accel, motion.alpha], axis=-1)
    rest = np.concatenate([zero, zero], axis=-1)
    return TorqueTerms(
        inertial=at(zero, zero, accel_in, zero_g),
        velocity=at(motion.velocity, motion.omega, accel - accel_in, zero_g),
        gravity=at(zero, zero, rest, g),
        total=torques_at(geom, state, motion, g, load),
    )
