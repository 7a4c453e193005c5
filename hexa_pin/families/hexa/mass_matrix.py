"""Mass matrix of the Hexa in actuated joint rates, from kinetic energy (eqs. 26-49).

Every body's velocity is written as a linear map of θ̇ through K = J⁻¹ (Ẋ = K θ̇); the mass
matrix is the sum over bodies of m AᵀA + Bᵀ I B, with A the centre-velocity map and B the
angular-velocity map. Two models:

- `paper`: the derivation as the paper prints it. The rod's angular velocity is eq. 39,
  ω_⊥ = n × (v_P - v_U) / l2, the part normal to the rod only.
- `exact`: adds the rod's spin about its own axis, which the universal joint fixes: the rod
  turns about the joint's two axes only (h_i, fixed in the arm, and one normal to h_i and the
  rod), so its full angular velocity ω = A h_i + B u lies in their span. With n the rod
  direction and c = h_i·n, matching ω's normal part to ω_⊥ gives the spin
  ω·n = c (h_i·ω_⊥) / (1 - c²). Its energy is ½ I_axial (ω·n)².
  The comparison with Pinocchio (`hexa_pin.checks.verify`) finds no other omission.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import (
    LegState,
    as_geometry,
    check_positions,
    leg_state,
    require_regular,
)

Array = NDArray[np.float64]
MassModel = Literal["exact", "paper"]
MASS_MODELS: tuple[str, ...] = ("exact", "paper")


def _gram(a: Array) -> Array:
    """Σ over legs of Aᵀ A for A (..., 6 legs, 3, 6) -> (..., 6, 6)."""
    return np.einsum("...lki,...lkj->...ij", a, a)


def body_velocity_maps(geom: Geometry, state: LegState) -> dict[str, Array]:
    """Linear maps from θ̇ to each body's velocities, at regular poses.

    Keys: `K` (..., 6, 6) = J⁻¹; `v_platform`, `w_platform` (..., 3, 6); per leg (..., 6, 3, 6):
    `v_U`, `v_P`, `v_rod` (rod centre), `w_perp` (eq. 39), and `spin` (..., 6, 6), the rod's
    angular velocity about its own axis per unit θ̇.
    """
    K = np.linalg.solve(state.JX, np.eye(6) * state.jq[..., None, :])
    Kv, Kw = K[..., :3, :], K[..., 3:, :]
    # v_P_i = v + ω × (R p_i) = Kv θ̇ - (R p_i) × (Kw θ̇), column by column
    vP = Kv[..., None, :, :] - np.cross(state.Rp[..., :, :, None], Kw[..., None, :, :], axis=-2)
    vU = np.zeros_like(vP)
    legs = np.arange(6)
    vU[..., legs, :, legs] = np.moveaxis(state.dU, -2, 0)
    l2 = geom.l2[..., None, None, None]
    n = state.lam / geom.l2[..., None, None]
    w_perp = np.cross(n[..., :, :, None], vP - vU, axis=-2) / l2
    c = np.einsum("...lk,...lk->...l", geom.hinge * np.ones_like(n), n)
    h_dot_w = np.einsum("...lk,...lkj->...lj", geom.hinge * np.ones_like(n), w_perp)
    spin = (c / (1.0 - c**2))[..., None] * h_dot_w
    return {
        "K": K,
        "v_platform": Kv,
        "w_platform": Kw,
        "v_U": vU,
        "v_P": vP,
        "v_rod": 0.5 * (vU + vP),
        "w_perp": w_perp,
        "spin": spin,
    }


def mass_matrix_from_state(
    geom: Geometry, state: LegState, model: MassModel | str = "exact"
) -> Array:
    """M (..., 6, 6) at regular poses (the caller has checked reachability/singularity)."""
    if model not in MASS_MODELS:
        raise InvalidInputError(f"mass model {model!r} is not one of {MASS_MODELS}")
    maps = body_velocity_maps(geom, state)
    Kv, Kw = maps["v_platform"], maps["w_platform"]
    R = state.rotation
    I_world = R @ geom.platform_inertia @ np.swapaxes(R, -1, -2)
    m_p = geom.platform_mass[..., None, None]
    M = m_p * np.swapaxes(Kv, -1, -2) @ Kv + np.swapaxes(Kw, -1, -2) @ I_world @ Kw
    M = M + np.eye(6) * geom.arm_hinge_inertia[..., None, None]
    M = M + geom.rod_mass[..., None, None] * _gram(maps["v_rod"])
    M = M + geom.rod_inertia_transverse[..., None, None] * _gram(maps["w_perp"])
    if model == "exact":
        s = maps["spin"]
        M = M + geom.rod_inertia_axial[..., None, None] * np.einsum("...li,...lj->...ij", s, s)
    return 0.5 * (M + np.swapaxes(M, -1, -2))


def mass_matrix(
    design: Design | Geometry,
    positions: ArrayLike,
    rotations: ArrayLike | None = None,
    model: MassModel | str = "exact",
) -> Array:
    """The mass matrix in motor rates, from the bodies' kinetic energy (eqs. 26-49).

    Args:
        design: a Design, or a Geometry of many designs.
        positions: (..., 3) platform centre [m]; rotations: (..., 3, 3) or None (identity).
        model: "exact" (every body's energy, the rods' spin about their axis included) or
            "paper" (the paper's eqs. 26-49 as printed, which drop that spin term).

    Returns:
        M (..., 6, 6) [kg m²], symmetric positive definite, with kinetic energy
        T = ½ θ̇ᵀ M θ̇ for motor rates θ̇ [rad/s]; the paper's dynamic index is built on M J.

    Raises:
        UnreachablePoseError, SingularPoseError: at an unreachable or singular pose;
        InvalidInputError for malformed poses or an unknown model.
    """
    g = as_geometry(design)
    x = check_positions(positions)
    state = leg_state(g, x, rotations)
    require_regular(state, g, x)
    return mass_matrix_from_state(g, state, model)
