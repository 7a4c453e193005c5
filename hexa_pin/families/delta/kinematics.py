"""Closed-form kinematics of the Delta (conventions: `design`), batched over N poses.

The platform only translates: a pose is the platform centre x (N, 3) [m] in base axes. Arm
i's elbow is b_i(θ) = l_a (cos θ_i e_i + sin θ_i z) from its motor axis; both rods of arm i
are the vector d_i = x + (r_P - r_B) e_i - b_i(θ_i) of length l_b (the parallelogram).

- IK: |d_i| = l_b is q_e cos θ + q_z sin θ = K with q = x + (r_P - r_B) e_i, one arm at a
  time; `inverse_kinematics` takes the knee-out branch θ = atan2(q_z, q_e) - acos(K / ρ).
- J: d/dt |d_i|² = 0 gives θ̇_i = d_i · v / (d_i · g_i), g_i = ∂b_i/∂θ_i.
- FK: x is on three spheres of radius l_b about c_i = (r_B - r_P) e_i + b_i(θ_i); of the two
  intersections, the one farther along z (the platform below the base).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError, SingularPoseError, UnreachablePoseError
from hexa_pin.families.delta.design import DeltaDesign

Array = NDArray[np.float64]

#: A pose is refused as a serial singularity (a rod in line with its arm's tangent: θ̇ no
#: longer fixed by v) when |d · g| / (l_a l_b), the sine of that angle, falls below this;
#: near it J grows as its reciprocal, so 1e-9 keeps J finite to ~1e9 and refuses nothing a
#: robot can be driven through.
SERIAL_SINE_MIN = 1e-9
_Z = np.array([0.0, 0.0, 1.0])


def as_positions(x: object, name: str = "x") -> Array:
    """x as a finite float array (N, 3) [m]; a single (3,) position becomes (1, 3).

    Raises:
        InvalidInputError: wrong shape or a value not finite.
    """
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 1:
        arr = arr[None]
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InvalidInputError(f"{name} has shape {np.asarray(x).shape}; need (N, 3)")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} has values that are not finite")
    return arr


@dataclass(frozen=True)
class ArmState:
    """The per-arm vectors at N poses, shapes (N, 3 arms, 3) in base axes [m].

    Attributes:
        theta: (N, 3) actuated angles [rad].
        b: elbow from the motor axis, l_a (cos θ e + sin θ z).
        g: ∂b/∂θ = l_a (-sin θ e + cos θ z), the elbow's velocity per unit θ̇.
        d: a rod, elbow to platform anchor (the same for both rods of an arm).
        dg: d · g (N, 3) [m²].
    """

    theta: Array
    b: Array
    g: Array
    d: Array
    dg: Array


def arm_state(design: DeltaDesign, x: Array, theta: Array) -> ArmState:
    """The `ArmState` of poses x (N, 3) [m] at angles theta (N, 3) [rad]."""
    e, _ = design.arm_axes()
    c, s = np.cos(theta)[..., None], np.sin(theta)[..., None]
    b = design.l_a * (c * e + s * _Z)
    g = design.l_a * (-s * e + c * _Z)
    d = x[:, None, :] + (design.r_P - design.r_B) * e - b
    return ArmState(theta, b, g, d, np.einsum("nij,nij->ni", d, g))


def inverse_kinematics(design: DeltaDesign, x: object) -> Array:
    """Actuated angles (N, 3) [rad] in (-π, π], knee-out branch, for positions x (N, 3) [m].

    Raises:
        UnreachablePoseError: some arm cannot reach (names the first such pose).
        InvalidInputError: x malformed.
    """
    x = as_positions(x)
    e, _ = design.arm_axes()
    q = x[:, None, :] + (design.r_P - design.r_B) * e  # (N, 3, 3)
    qe = np.einsum("nij,ij->ni", q, e)
    qz = q[..., 2]
    rho = np.hypot(qe, qz)
    K = (np.einsum("nij,nij->ni", q, q) + design.l_a**2 - design.l_b**2) / (2 * design.l_a)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = K / rho
    bad = ~(np.abs(ratio) <= 1.0)
    if np.any(bad):
        n = int(np.flatnonzero(bad.any(axis=1))[0])
        raise UnreachablePoseError(
            f"pose {n} x={x[n].tolist()} m is out of reach of the Delta's arms "
            f"(|K/ρ| = {np.nanmax(np.abs(ratio[n])):.6g} > 1)")
    theta = np.arctan2(qz, qe) - np.arccos(ratio)
    return np.mod(theta + np.pi, 2 * np.pi) - np.pi


def checked_state(design: DeltaDesign, x: Array, theta: Array) -> ArmState:
    """`arm_state`, refusing serial singularities (`SERIAL_SINE_MIN`).

    Raises:
        SingularPoseError: names the first singular pose.
    """
    st = arm_state(design, x, theta)
    sine = np.abs(st.dg) / (design.l_a * design.l_b)
    if np.any(~(sine > SERIAL_SINE_MIN)):
        n = int(np.flatnonzero(~(sine > SERIAL_SINE_MIN).all(axis=1))[0])
        raise SingularPoseError(
            f"pose {n} x={x[n].tolist()} m is at a serial singularity of the Delta (rod in "
            f"line with its arm's motion: sine {sine[n].min():.3g} <= {SERIAL_SINE_MIN:g})")
    return st


def jacobian_of(st: ArmState) -> Array:
    """J (N, 3, 3) with θ̇ = J v from an `ArmState`: row i is d_iᵀ / (d_i · g_i) [rad/m]."""
    return st.d / st.dg[..., None]


def jacobian(design: DeltaDesign, x: object) -> Array:
    """θ̇ = J v: J (N, 3 actuated, 3) [rad/m] at positions x (N, 3) [m], v in base axes.

    Raises:
        UnreachablePoseError, SingularPoseError, InvalidInputError.
    """
    x = as_positions(x)
    return jacobian_of(checked_state(design, x, inverse_kinematics(design, x)))


def angle_rates(st: ArmState, v: Array, a: Array) -> tuple[Array, Array]:
    """(θ̇, θ̈), each (N, 3) [rad/s, rad/s²], for platform velocity v and acceleration a
    (N, 3) [m/s, m/s²]: differentiating d · ḋ = 0 with ḋ = v - θ̇ g, ġ = -θ̇ b gives
    θ̈ = (d · a + θ̇² d · b + |ḋ|²) / (d · g)."""
    dtheta = np.einsum("nij,nj->ni", st.d, v) / st.dg
    ddot = v[:, None, :] - dtheta[..., None] * st.g
    num = (np.einsum("nij,nj->ni", st.d, a)
           + dtheta**2 * np.einsum("nij,nij->ni", st.d, st.b)
           + np.einsum("nij,nij->ni", ddot, ddot))
    return dtheta, num / st.dg


def forward_kinematics(design: DeltaDesign, theta: object) -> Array:
    """Platform positions x (N, 3) [m] for actuated angles theta (N, 3) [rad]: the
    three-sphere intersection farther along base z.

    Raises:
        UnreachablePoseError: the spheres do not meet (the arms cannot be assembled).
        InvalidInputError: theta malformed.
    """
    th = as_positions(theta, "theta")
    e, _ = design.arm_axes()
    c = ((design.r_B - design.r_P) * e
         + design.l_a * (np.cos(th)[..., None] * e + np.sin(th)[..., None] * _Z))
    c1, c2, c3 = c[:, 0], c[:, 1], c[:, 2]
    # 2 (c_j - c_1) · x = |c_j|² - |c_1|²: x = p0 + t n on the line they leave
    A = np.stack([c2 - c1, c3 - c1], axis=1) * 2  # (N, 2, 3)
    rhs = np.stack([(c2**2).sum(1) - (c1**2).sum(1), (c3**2).sum(1) - (c1**2).sum(1)], 1)
    n = np.cross(c2 - c1, c3 - c1)
    nn = (n**2).sum(1)
    if np.any(~(nn > 0)):
        raise UnreachablePoseError("the arms' elbows are collinear: no unique assembly")
    y = np.linalg.solve(A @ A.transpose(0, 2, 1), rhs[..., None])[..., 0]
    p0 = np.einsum("nji,nj->ni", A, y)
    r0 = p0 - c1
    # |r0 + t n|² = l_b²
    B = np.einsum("ni,ni->n", r0, n)
    C = (r0**2).sum(1) - design.l_b**2
    disc = B**2 - nn * C
    if np.any(~(disc >= 0)):
        k = int(np.flatnonzero(~(disc >= 0))[0])
        raise UnreachablePoseError(
            f"angles {k} theta={th[k].tolist()} rad: the rods cannot reach a common point")
    roots = (-B[:, None] + np.array([-1.0, 1.0]) * np.sqrt(disc)[:, None]) / nn[:, None]
    cand = p0[:, None, :] + roots[..., None] * n[:, None, :]  # (N, 2, 3)
    pick = np.argmax(cand[..., 2], axis=1)
    return cand[np.arange(len(th)), pick]


#: The arms' angle at the home pose [rad]: about 29° below the horizontal, mid-range of a
#: pick-and-place Delta's arms.
HOME_THETA = 0.5


def home_position(design: DeltaDesign) -> Array:
    """The platform position (3,) [m] with every arm at `HOME_THETA` (on the base's axis)."""
    return forward_kinematics(design, np.full((1, 3), HOME_THETA))[0]
