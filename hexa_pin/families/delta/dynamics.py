"""Mass matrix and inverse dynamics of the Delta, exactly from its bodies, batched over poses.

Bodies (`design.DeltaDesign`): three arms with their elbow bars (rotating about the fixed
motor axes), six rods (rigid cylinders between the elbows and the platform) and the platform
(translating only). Every body's velocity is a linear map of θ̇ (v = K θ̇, K = J⁻¹):

- arm i: ω = θ̇_i a_i;
- rod of arm i: its ends move with V_B = θ̇_i g_i and V_C = v, so its centre with
  ½ (V_B + V_C) and its direction u = d_i / l_b with u̇ = (V_C - V_B) / l_b; its angular
  velocity is u × u̇ plus the spin s u the universal joint at the elbow imposes (its first
  axis a_i is fixed in the base): ω = ψ̇ a_i + β̇ a₂ with a₂ ⟂ a_i, u, so
  s = u · ω = (a_i · u) u̇ · (a_i × u) / |a_i × u|²;
- platform: v.

So ½ θ̇ᵀ M θ̇ = Σ ½ (m |v_c|² + ωᵀ I_c ω) gives M = Σ m Vᵀ V + Ωᵀ I_c Ω, and the virtual
power of the bodies' inertia and weight, Σ Vᵀ m (a_c - g) + Ωᵀ (I_c ω̇ + ω × I_c ω), gives τ.

`lumped_*` is Codourey's textbook model: each rod's mass split between its ends, a share at
the elbow (turning with the arm) and the rest on the platform; no rod inertia of its own.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.delta.design import DeltaDesign
from hexa_pin.families.delta.kinematics import (
    ArmState,
    angle_rates,
    as_positions,
    checked_state,
    inverse_kinematics,
    jacobian_of,
)

Array = NDArray[np.float64]

#: Codourey's split: the share of each rod's mass placed at its elbow end (the rest goes to
#: the platform); equal halves, the usual choice.
LUMPED_ELBOW_SHARE = 0.5


@dataclass(frozen=True)
class RodMaps:
    """Each arm's rod velocity maps at N poses (θ̇ -> body velocity), base axes.

    Attributes:
        K: (N, 3, 3) v = K θ̇ [m/rad].
        V: (N, 3 arms, 3, 3) rod centre velocity per θ̇ [m/rad].
        W: (N, 3 arms, 3, 3) rod angular velocity per θ̇ [1].
        u: (N, 3 arms, 3) rod direction (unit).
    """

    K: Array
    V: Array
    W: Array
    u: Array


def _state(design: DeltaDesign, x: object) -> tuple[Array, ArmState]:
    x = as_positions(x)
    return x, checked_state(design, x, inverse_kinematics(design, x))


def _spin_factor(u: Array, a: Array) -> tuple[Array, Array]:
    """(c / |a × u|², a × u) with c = a · u: the spin is factor * (u̇ · (a × u))."""
    c = np.einsum("nij,ij->ni", u, a)
    n = np.cross(a, u)
    return c / (1.0 - c**2), n


def rod_maps(design: DeltaDesign, st: ArmState) -> RodMaps:
    """The `RodMaps` at an `ArmState` (K from J's inverse)."""
    K = np.linalg.inv(jacobian_of(st)).astype(float, copy=False)
    eye = np.eye(3)
    G = st.g[..., :, None] * eye[:, None, :]  # (N, i, 3, 3): column i of G_i is g_i
    V = 0.5 * (G + K[:, None])
    Udot = (K[:, None] - G) / design.l_b
    u = st.d / design.l_b
    _, a = design.arm_axes()
    factor, n = _spin_factor(u, a)
    W_perp = np.cross(u[..., :, None], Udot, axis=-2)  # u × each column of Udot
    spin = factor[..., None] * np.einsum("nik,nikj->nij", n, Udot)  # (N, i, 3)
    W = W_perp + u[..., :, None] * spin[..., None, :]
    return RodMaps(K, V, W, u)


def _rod_inertia_world(design: DeltaDesign, u: Array) -> Array:
    """I_c (N, 3, 3, 3) of each arm's rod in base axes: I_t (1 - u uᵀ) + I_a u uᵀ."""
    It, Ia = design.rod_inertias
    uu = u[..., :, None] * u[..., None, :]
    return It * np.eye(3) + (Ia - It) * uu


def mass_matrix(design: DeltaDesign, x: object) -> Array:
    """M (N, 3, 3) [kg m²] with kinetic energy ½ θ̇ᵀ M θ̇, at positions x (N, 3) [m].

    Raises:
        UnreachablePoseError, SingularPoseError, InvalidInputError.
    """
    _, st = _state(design, x)
    maps = rod_maps(design, st)
    inertia = _rod_inertia_world(design, maps.u)
    rods = (design.rod_mass * np.einsum("nikp,nikq->npq", maps.V, maps.V)
            + np.einsum("nikp,nikl,nilq->npq", maps.W, inertia, maps.W))
    platform = design.platform_mass * np.einsum("nkp,nkq->npq", maps.K, maps.K)
    M = 2.0 * rods + platform + design.arm_inertia * np.eye(3)
    return 0.5 * (M + M.transpose(0, 2, 1))


def _gravity(gravity: object) -> Array:
    g = np.asarray(gravity, dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise InvalidInputError(f"gravity={np.asarray(gravity).tolist()} must be 3 finite values")
    return g


def _motion(x: Array, v: object, a: object) -> tuple[Array, Array]:
    out = []
    for name, arr in (("v", v), ("a", a)):
        arr = as_positions(arr, name)
        if arr.shape != x.shape:
            raise InvalidInputError(f"{name} has shape {arr.shape}; x has {x.shape}")
        out.append(arr)
    return out[0], out[1]


def _rod_spin(st: ArmState, design: DeltaDesign, v: Array, a: Array, dth: Array,
              ddth: Array) -> tuple[Array, Array, Array, Array]:
    """(a_c, ω, ω̇, u) of each arm's rods (N, 3, 3): centre acceleration, angular velocity
    and acceleration, direction, base axes."""
    lb = design.l_b
    VB = dth[..., None] * st.g
    AB = ddth[..., None] * st.g - dth[..., None] ** 2 * st.b
    ac = 0.5 * (AB + a[:, None, :])
    u = st.d / lb
    du = (v[:, None, :] - VB) / lb
    ddu = (a[:, None, :] - AB) / lb
    _, ax = design.arm_axes()
    factor, n = _spin_factor(u, ax)
    c = np.einsum("nij,ij->ni", u, ax)
    D = 1.0 - c**2
    N = np.einsum("nij,nij->ni", du, n)
    s = factor * N
    dc = np.einsum("nij,ij->ni", du, ax)
    dN = np.einsum("nij,nij->ni", ddu, n)  # u̇ · (a × u̇) = 0
    ds = (dc * N + c * dN) / D + 2.0 * c**2 * dc * N / D**2
    omega = np.cross(u, du) + s[..., None] * u
    domega = np.cross(u, ddu) + ds[..., None] * u + s[..., None] * du
    return ac, omega, domega, u


def inverse_dynamics(design: DeltaDesign, x: object, v: object, a: object,
                     gravity: object) -> Array:
    """Motor torques τ (N, 3) [N m] for the platform motion x, v, a (N, 3) [m, m/s, m/s²]
    under gravity (3,) [m/s²], all in base axes: inertial, velocity and gravity terms.

    Raises:
        UnreachablePoseError, SingularPoseError, InvalidInputError.
    """
    x, st = _state(design, x)
    v, a = _motion(x, v, a)
    g = _gravity(gravity)
    dth, ddth = angle_rates(st, v, a)
    maps = rod_maps(design, st)
    ac, omega, domega, u = _rod_spin(st, design, v, a, dth, ddth)
    It, Ia = design.rod_inertias
    I_omega = It * omega + (Ia - It) * np.einsum("nij,nij->ni", u, omega)[..., None] * u
    I_domega = It * domega + (Ia - It) * np.einsum("nij,nij->ni", u, domega)[..., None] * u
    torque = I_domega + np.cross(omega, I_omega)
    force = design.rod_mass * (ac - g)
    rods = (np.einsum("nikp,nik->np", maps.V, force)
            + np.einsum("nikp,nik->np", maps.W, torque))
    platform = np.einsum("nkp,nk->np", maps.K, design.platform_mass * (a - g))
    arms = (design.arm_inertia * ddth
            - design.arm_first_moment / design.l_a * np.einsum("nik,k->ni", st.g, g))
    return arms + 2.0 * rods + platform


# ---- Codourey's lumped model -----------------------------------------------------------
def _lumped_masses(design: DeltaDesign, share: float) -> tuple[float, float, float]:
    """(arm inertia, arm first moment / l_a, platform mass) with each arm's two rods'
    mass `share` at the elbow and the rest on the platform."""
    if not 0.0 <= share <= 1.0:
        raise InvalidInputError(f"elbow share={share!r} is outside [0, 1]")
    elbow = 2.0 * share * design.rod_mass
    inertia = design.arm_inertia + elbow * design.l_a**2
    lever = design.arm_first_moment / design.l_a + elbow
    platform = design.platform_mass + 6.0 * (1.0 - share) * design.rod_mass
    return inertia, lever, platform


def lumped_mass_matrix(design: DeltaDesign, x: object,
                       share: float = LUMPED_ELBOW_SHARE) -> Array:
    """Codourey's M (N, 3, 3) [kg m²]: I_arm' 1 + m_platform' Kᵀ K (see module doc)."""
    _, st = _state(design, x)
    K = np.linalg.inv(jacobian_of(st))
    inertia, _, m_p = _lumped_masses(design, share)
    return inertia * np.eye(3) + m_p * np.einsum("nkp,nkq->npq", K, K)


def lumped_inverse_dynamics(design: DeltaDesign, x: object, v: object, a: object,
                            gravity: object, share: float = LUMPED_ELBOW_SHARE) -> Array:
    """Codourey's τ (N, 3) [N m]: I_arm' θ̈ - m' g · g_i + Kᵀ m_platform' (a - g)."""
    x, st = _state(design, x)
    v, a = _motion(x, v, a)
    g = _gravity(gravity)
    _, ddth = angle_rates(st, v, a)
    K = np.linalg.inv(jacobian_of(st))
    inertia, lever, m_p = _lumped_masses(design, share)
    return (inertia * ddth - lever * np.einsum("nik,k->ni", st.g, g)
            + np.einsum("nkp,nk->np", K, m_p * (a - g)))
