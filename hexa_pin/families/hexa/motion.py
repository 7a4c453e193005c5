"""Motor motion from platform motion, exactly: θ, θ̇, θ̈ in closed form (eqs. 13-25 differentiated).

A platform motion at an instant is its pose (x, R), twist (v, ω) and acceleration (a, α), all
in base axes: v, a of the platform centre, ω, α the true angular velocity and acceleration.
Per leg, with P_i = x + R p_i, U_i on the arm, λ_i = P_i - U_i (|λ_i| = l2) and the arm vector
b_i = U_i - B_i = l1 (cos θ_i e_i + sin θ_i z), so that ∂U_i/∂θ_i = l1 (-sin θ_i e_i + cos θ_i z)
and ∂²U_i/∂θ_i² = -b_i:

    v_Pi = v + ω × R p_i,        a_Pi = a + α × R p_i + ω × (ω × R p_i)
    λ·λ = l2²  ⇒  λ·λ̇ = 0       with λ̇ = v_P - ∂U/∂θ θ̇:       θ̇_i = λ·v_P / λ_q   (= J Ẋ)
    d/dt again  ⇒  |λ̇|² + λ·λ̈ = 0  with λ̈ = a_P - ∂U/∂θ θ̈ + b θ̇²:
                 θ̈_i = (λ·a_P + θ̇_i² λ·b + |λ̇|²) / λ_q

with λ_q = λ·∂U/∂θ (eq. 21). The second line is J [a; α] plus the term J̇ [v; ω] that the
paper's τ = M J Ẍ (eq. 55) leaves out. No finite differences anywhere; the tests check these
against central differences of the IK along smooth motions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import (
    LegState,
    as_geometry,
    check_positions,
    check_rotations,
    leg_state,
    require_regular,
)

Array = NDArray[np.float64]


def _dot(a: Array, b: Array) -> Array:
    return np.einsum("...k,...k->...", a, b)


#: The largest |rate| per component, by argument: what it is and its bound in its unit.
#: Orders of magnitude beyond any robot (and beyond the cycle's path derivatives, the
#: curvature of a sub-micrometre blend at unit speed), yet far from where the dynamics'
#: squares and products overflow to inf and NaN.
MAX_RATES: dict[str, tuple[str, float, str]] = {
    "v": ("velocity", 1e6, "m/s"),
    "omega": ("angular velocity", 1e6, "rad/s"),
    "a": ("acceleration", 1e12, "m/s^2"),
    "alpha": ("angular acceleration", 1e12, "rad/s^2"),
}


def _rate(name: str, value: ArrayLike | None, shape: tuple[int, ...]) -> Array:
    """A finite array of exactly `shape` (zeros when None) within MAX_RATES."""
    if value is None:
        return np.zeros(shape)
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be numbers of shape {shape}") from None
    if a.shape != shape:
        raise InvalidInputError(f"{name} must have the shape of x, {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        k = int(np.flatnonzero(~np.isfinite(a).all(axis=-1).ravel())[0])
        raise InvalidInputError(
            f"{name} #{k} = {a.reshape(-1, 3)[k].tolist()} is not finite"
        )
    what, bound, unit = MAX_RATES[name]
    worst = float(np.max(np.abs(a))) if a.size else 0.0
    if worst > bound:
        raise InvalidInputError(f"{name} ({what}) holds {worst:.3g} {unit}, outside "
                                f"[-{bound:g}, {bound:g}] {unit}")
    return a


@dataclass(frozen=True)
class PlatformMotion:
    """A checked platform motion: every array (..., 3), `rotation` (..., 3, 3); base axes."""

    position: Array  # x [m]
    rotation: Array  # R
    velocity: Array  # v [m/s]
    omega: Array  # ω [rad/s]
    accel: Array  # a [m/s²]
    alpha: Array  # α [rad/s²]


def platform_motion(
    x: ArrayLike,
    v: ArrayLike | None,
    a: ArrayLike | None,
    rotations: ArrayLike | None = None,
    omega: ArrayLike | None = None,
    alpha: ArrayLike | None = None,
) -> PlatformMotion:
    """Check a platform motion: x (..., 3) and v, a, ω, α of its shape (zeros when None),
    rotations (..., 3, 3) proper (identity when None). Raises InvalidInputError naming the
    first bad value."""
    pos = check_positions(x)
    shape = pos.shape
    rot = check_rotations(rotations, shape[:-1])
    if rot.shape[:-2] != shape[:-1]:
        raise InvalidInputError(
            f"rotations must have shape {(*shape[:-1], 3, 3)} to match x, got {rot.shape}"
        )
    return PlatformMotion(
        pos,
        rot,
        _rate("v", v, shape),
        _rate("omega", omega, shape),
        _rate("a", a, shape),
        _rate("alpha", alpha, shape),
    )


@dataclass(frozen=True)
class LegMotion:
    """The legs' rates behind the motor motion: per leg (..., 6) and (..., 6, 3), base axes."""

    theta_dot: Array  # θ̇ [rad/s]
    theta_ddot: Array  # θ̈ [rad/s²]
    v_P: Array  # velocity of the spherical joints [m/s]
    a_P: Array  # their acceleration [m/s²]
    a_U: Array  # acceleration of the universal joints [m/s²]
    lam_dot: Array  # λ̇ = v_P - v_U [m/s]
    lam_ddot: Array  # λ̈ = a_P - a_U [m/s²]


def leg_motion(geom: Geometry, state: LegState, motion: PlatformMotion) -> LegMotion:
    """θ̇, θ̈ and the joints' velocities and accelerations at regular poses (module doc)."""
    Rp = state.Rp
    w = motion.omega[..., None, :]
    v_P = motion.velocity[..., None, :] + np.cross(w, Rp)
    a_P = (
        motion.accel[..., None, :]
        + np.cross(motion.alpha[..., None, :], Rp)
        + np.cross(w, np.cross(w, Rp))
    )
    arm = state.U - geom.base
    theta_dot = _dot(state.lam, v_P) / state.jq
    lam_dot = v_P - state.dU * theta_dot[..., None]
    theta_ddot = (
        _dot(state.lam, a_P) + theta_dot**2 * _dot(state.lam, arm) + _dot(lam_dot, lam_dot)
    ) / state.jq
    a_U = state.dU * theta_ddot[..., None] - arm * (theta_dot**2)[..., None]
    return LegMotion(theta_dot, theta_ddot, v_P, a_P, a_U, lam_dot, a_P - a_U)


def regular_state(geom: Geometry, motion: PlatformMotion) -> LegState:
    """The IK at the motion's poses; raises at an unreachable or singular pose."""
    state = leg_state(geom, motion.position, motion.rotation)
    require_regular(state, geom, motion.position)
    return state


def motor_motion(
    design: Design | Geometry,
    x: ArrayLike,
    v: ArrayLike | None,
    a: ArrayLike | None,
    rotations: ArrayLike | None = None,
    omega: ArrayLike | None = None,
    alpha: ArrayLike | None = None,
) -> tuple[Array, Array, Array]:
    """Motor angles, rates and accelerations of a platform motion, in closed form.

    Args:
        design: a Design (or a Geometry; its batch axes broadcast with the poses').
        x: (N, 3) platform centre [m]; v: (N, 3) its velocity [m/s]; a: (N, 3) its
            acceleration [m/s²]; all in base axes (any leading shape, the same for all).
        rotations: (N, 3, 3) platform orientations, or None (identity).
        omega, alpha: (N, 3) angular velocity [rad/s] and acceleration [rad/s²] in base
            axes, or None (zero).

    Returns:
        theta, theta_dot, theta_ddot, each (N, 6): θ [rad] of eq. 13, θ̇ = J [v; ω] [rad/s]
        (eqs. 14-25) and θ̈ = J [a; α] + J̇ [v; ω] [rad/s²] (the module doc's closed form).

    Raises:
        InvalidInputError: a non-finite or wrongly shaped argument, a rotation that is not
        one. UnreachablePoseError, SingularPoseError: at a pose the legs cannot reach or at a
        serial or parallel singularity.
    """
    geom = as_geometry(design)
    motion = platform_motion(x, v, a, rotations, omega, alpha)
    state = regular_state(geom, motion)
    legs = leg_motion(geom, state, motion)
    return state.theta, legs.theta_dot, legs.theta_ddot
