"""Batched inverse kinematics, Jacobian and forward kinematics of the Hexa (eqs. 3-25).

Poses are positions (..., 3) [m] of the platform centre and rotations (..., 3, 3) (platform
axes in base axes). The velocity is Ẋ = [v; ω]: v of the platform centre and ω the true
angular velocity, both in base axes, so θ̇ = J Ẋ. Everything broadcasts over leading axes;
there are no per-pose Python loops.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import (
    ConvergenceError,
    InvalidInputError,
    SingularPoseError,
    UnreachablePoseError,
)
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry

Array = NDArray[np.float64]

#: A rotation must satisfy |RᵀR - I| and |det R - 1| below this. Real data is rounded: over
#: 100 000 random rotations the worst |RᵀR - I| was 1.0e-7 stored as float32 and 1.9e-6
#: written with 6 decimals (1.9e-5 with 5), so 1e-5 admits both with a margin of 5, while a
#: matrix off by more is not one a user meant as a rotation.
ROTATION_TOL = 1e-5
#: An accepted rotation off by more than this (float64 arithmetic leaves ~1e-15) is replaced
#: by the nearest rotation (U Vᵀ of its SVD), so that a rounded one moves no platform point
#: off its rigid place; below it a rotation is used bit for bit as given.
ROTATION_EXACT_TOL = 1e-12

#: Poses whose serial measure |λ_qi|/(l1 l2) or parallel measure (Hadamard ratio of the
#: homogenised J_X) fall below this are singular: J's entries there exceed ~1e8 of their
#: scale, beyond what any index or verification can use.
SINGULAR_TOL = 1e-8

#: Forward kinematics stops when every leg's closure |λ_i| - l2 is below this [m].
FK_TOL = 1e-13
FK_MAX_ITER = 50


def as_geometry(design: Design | Geometry) -> Geometry:
    return design if isinstance(design, Geometry) else Geometry.of(design)


def check_positions(positions: ArrayLike) -> Array:
    p = np.asarray(positions, dtype=float)
    if p.ndim < 1 or p.shape[-1] != 3:
        raise InvalidInputError(f"positions must have shape (..., 3), got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise InvalidInputError("positions contain a non-finite value")
    return p


def check_rotations(rotations: ArrayLike | None, batch: tuple[int, ...]) -> Array:
    if rotations is None:
        return np.broadcast_to(np.eye(3), (*batch, 3, 3))
    r = np.asarray(rotations, dtype=float)
    if r.ndim < 2 or r.shape[-2:] != (3, 3):
        raise InvalidInputError(f"rotations must have shape (..., 3, 3), got {r.shape}")
    if not np.all(np.isfinite(r)):
        raise InvalidInputError("rotations contain a non-finite value")
    ortho = np.abs(np.swapaxes(r, -1, -2) @ r - np.eye(3)).max(axis=(-1, -2))
    det = np.linalg.det(r)
    bad = (ortho > ROTATION_TOL) | (np.abs(det - 1.0) > ROTATION_TOL)
    if np.any(bad):
        k = int(np.flatnonzero(bad.ravel())[0])
        raise InvalidInputError(
            f"rotation #{k} is not a proper rotation: |RᵀR-I|={ortho.ravel()[k]:.3g}, "
            f"det={det.ravel()[k]:.12g} (need both within {ROTATION_TOL:g} of I and 1)"
        )
    rounded = ortho > ROTATION_EXACT_TOL
    if np.any(rounded):
        r = r.copy()
        u, _, vt = np.linalg.svd(r[rounded])
        r[rounded] = u @ vt
    return r


def homogenise(jac: Array, length: ArrayLike) -> Array:
    """[J_T, J_R / L] (eq. 50): the rotation columns of (..., 6, 6) matrices divided by L [m].

    `length` broadcasts against the batch axes of `jac` (one L per design or per pose).
    """
    scale = np.ones((*jac.shape[:-2], 1, 6))
    scale[..., 3:] = 1.0 / np.asarray(length, dtype=float)[..., None, None]
    return jac * scale


@dataclass(frozen=True)
class LegState:
    """Everything the IK computes at a batch of poses; arrays finite even where unreachable.

    Shapes: per leg (..., 6) or (..., 6, 3), per pose (...). `reachable` marks poses where
    all six legs close; `reach_margin` (..., 6) is 1 - |c|/sqrt(a²+b²) (>= 0 reachable).
    """

    theta: Array  # (..., 6) motor angles [rad]
    reach_margin: Array  # (..., 6)
    P: Array  # spherical joints, base frame
    Rp: Array  # R p_i
    U: Array  # universal joints
    dU: Array  # ∂U_i/∂θ_i
    lam: Array  # λ_i = P_i - U_i, |λ_i| = l2 where reachable
    JX: Array  # (..., 6, 6) rows [λ_iᵀ, (R p_i × λ_i)ᵀ]
    jq: Array  # (..., 6) λ_qi = λ_i · ∂U_i/∂θ_i
    rotation: Array  # (..., 3, 3)

    @property
    def reachable(self) -> NDArray[np.bool_]:
        return np.all(self.reach_margin >= 0.0, axis=-1)

    def serial_measure(self, geom: Geometry) -> Array:
        """min_i |λ_qi| / (l1 l2) in [0, 1]; 0 at a serial (inverse) singularity."""
        return np.min(np.abs(self.jq), axis=-1) / (geom.l1 * geom.l2)

    def parallel_measure(self, geom: Geometry) -> Array:
        """|det| / Π|rows| of J_X with rotation columns scaled by 1/r_P, in [0, 1]."""
        jx = homogenise(self.JX, geom.r_P)
        return np.abs(np.linalg.det(jx)) / np.prod(np.linalg.norm(jx, axis=-1), axis=-1)

    @property
    def J(self) -> Array:
        """θ̇ = J Ẋ. Callers check singularity first (see `jacobian`)."""
        return self.JX / self.jq[..., None]


def leg_state(
    design: Design | Geometry, positions: ArrayLike, rotations: ArrayLike | None = None
) -> LegState:
    """Solve the IK (eq. 13) and build J_X, J_q at every pose, without raising.

    With a `Geometry` of batch shape G, positions must broadcast as (*G, ..., 3); use
    `Geometry.expand` to line the axes up.
    """
    g = as_geometry(design)
    x = check_positions(positions)
    R = check_rotations(rotations, x.shape[:-1])
    Rp = np.einsum("...ij,...kj->...ki", R, g.platform)  # (..., 6, 3)
    P = x[..., None, :] + Rp
    D = P - g.base
    a = np.einsum("...k,...k->...", D, g.arm_dir)
    b = D[..., 2]
    l1 = g.l1[..., None]
    l2 = g.l2[..., None]
    c = (np.einsum("...k,...k->...", D, D) + l1**2 - l2**2) / (2.0 * l1)
    rho = np.hypot(a, b)
    # ρ = 0: the platform joint is on the motor axis, at distance √(|D|² + l1²) from every
    # point of the elbow circle: reachable at every θ if c = 0 (a serial singularity), at
    # none otherwise. arctan2(0, 0) = 0 then picks θ = 0 or π.
    degenerate = np.where(c == 0.0, 0.0, np.copysign(np.inf, c))
    ratio = np.divide(c, rho, out=degenerate, where=rho > 0.0)
    margin = 1.0 - np.abs(ratio)
    theta = np.arctan2(b, a) + g.branch[..., None] * np.arccos(np.clip(ratio, -1.0, 1.0))
    theta = np.mod(theta + np.pi, 2.0 * np.pi) - np.pi
    ct, st = np.cos(theta)[..., None], np.sin(theta)[..., None]
    z = np.array([0.0, 0.0, 1.0])
    U = g.base + l1[..., None] * (ct * g.arm_dir + st * z)
    dU = l1[..., None] * (-st * g.arm_dir + ct * z)
    lam = P - U
    JX = np.concatenate([lam, np.cross(Rp, lam)], axis=-1)
    jq = np.einsum("...k,...k->...", lam, dU)
    return LegState(theta, margin, P, Rp, U, dU, lam, JX, jq, R)


def _first(mask: NDArray[np.bool_]) -> int:
    return int(np.flatnonzero(np.asarray(mask).ravel())[0])


def require_regular(state: LegState, geom: Geometry, positions: Array) -> None:
    """Raise a typed error naming the first unreachable or singular pose, if any."""
    pos = np.broadcast_to(positions, (*state.theta.shape[:-1], 3)).reshape(-1, 3)
    bad = ~state.reachable
    if np.any(bad):
        k = _first(bad)
        leg = int(np.argmin(state.reach_margin.reshape(-1, 6)[k]))
        raise UnreachablePoseError(
            f"pose #{k} at x={pos[k].round(6).tolist()} m is unreachable: leg {leg + 1} "
            f"has no real IK solution (|c|/sqrt(a²+b²) > 1, eq. 13)"
        )
    serial = state.serial_measure(geom)
    parallel = state.parallel_measure(geom)
    for name, measure in (("serial", serial), ("parallel", parallel)):
        sing = measure < SINGULAR_TOL
        if np.any(sing):
            k = _first(sing)
            raise SingularPoseError(
                f"pose #{k} at x={pos[k].round(6).tolist()} m is at a {name} singularity "
                f"(measure {np.ravel(measure)[k]:.3g} < {SINGULAR_TOL:g})"
            )


def inverse_kinematics(
    design: Design | Geometry, positions: ArrayLike, rotations: ArrayLike | None = None
) -> tuple[Array, NDArray[np.bool_]]:
    """Motor angles of the Hexa at platform poses: the closed-form IK of eq. 13.

    Args:
        design: a Design, or a Geometry of many designs (batch axes broadcast with the poses).
        positions: (..., 3) platform centre in base axes [m].
        rotations: (..., 3, 3) platform orientation in base axes, or None for the identity.

    Returns:
        theta (..., 6) motor angles [rad] in the design's working mode, and the reachable
        mask (...,). Unreachable poses still get finite angles (the closest real solution);
        use the mask.

    Raises:
        InvalidInputError: positions or rotations of the wrong shape, not finite, or not
        rotations.
    """
    state = leg_state(design, positions, rotations)
    return state.theta, state.reachable


def jacobian(
    design: Design | Geometry, positions: ArrayLike, rotations: ArrayLike | None = None
) -> Array:
    """The Jacobian J = -J_q⁻¹ J_X of eqs. 14-25, mapping the platform twist to motor rates.

    Args:
        design: a Design, or a Geometry of many designs.
        positions: (..., 3) platform centre [m]; rotations: (..., 3, 3) or None (identity).

    Returns:
        J (..., 6, 6) with θ̇ = J [v; ω]: v [m/s] the platform centre's velocity and ω
        [rad/s] its angular velocity, both in base axes; θ̇ [rad/s].

    Raises:
        UnreachablePoseError, SingularPoseError: at a pose some leg cannot reach, or at a
        serial or parallel singularity (measure below `SINGULAR_TOL`); InvalidInputError
        for malformed poses.
    """
    g = as_geometry(design)
    x = check_positions(positions)
    state = leg_state(g, x, rotations)
    require_regular(state, g, x)
    return state.J


def rotation_from_rpy_deg(rpy: ArrayLike) -> Array:
    """Rotation from roll, pitch, yaw [deg] about the fixed x, y, z axes (R = Rz Ry Rx)."""
    from scipy.spatial.transform import Rotation

    return np.asarray(Rotation.from_euler("xyz", np.asarray(rpy, float), degrees=True).as_matrix())


def _so3_exp(w: Array) -> Array:
    angle = np.linalg.norm(w, axis=-1)[..., None, None]
    k = np.zeros((*w.shape[:-1], 3, 3))
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    k = k - np.swapaxes(k, -1, -2)
    small = angle < 1e-8
    safe = np.where(small, 1.0, angle)
    s = np.where(small, 1.0 - angle**2 / 6.0, np.sin(safe) / safe)
    c = np.where(small, 0.5 - angle**2 / 24.0, (1.0 - np.cos(safe)) / safe**2)
    return np.eye(3) + s * k + c * (k @ k)


def forward_kinematics(
    design: Design,
    theta: ArrayLike,
    position0: ArrayLike = (0.0, 0.0, 0.3),
    rotation0: ArrayLike | None = None,
    tol: float = FK_TOL,
    max_iter: int = FK_MAX_ITER,
) -> tuple[Array, Array]:
    """Platform pose for motor angles: Newton iteration on the six closures |P_i - U_i|² = l2².

    Args:
        design: the Design.
        theta: (..., 6) motor angles [rad].
        position0, rotation0: the start of the iteration, (3,) [m] and (3, 3) (default the
            centre of the paper's workspace, identity); it selects the assembly mode.
        tol: closure residual [m] at which a pose has converged; max_iter: Newton steps.

    Returns:
        positions (..., 3) [m] and rotations (..., 3, 3) in base axes.

    Raises:
        ConvergenceError: a pose does not converge, e.g. from a start in another assembly
        mode; InvalidInputError for malformed angles.
    """
    g = Geometry.of(design)
    th = np.asarray(theta, dtype=float)
    if th.ndim < 1 or th.shape[-1] != 6 or not np.all(np.isfinite(th)):
        raise InvalidInputError(f"theta must be finite with shape (..., 6), got {th.shape}")
    batch = th.shape[:-1]
    x = np.broadcast_to(check_positions(position0), (*batch, 3)).copy()
    R = np.broadcast_to(check_rotations(rotation0, ()), (*batch, 3, 3)).copy()
    ct, st = np.cos(th)[..., None], np.sin(th)[..., None]
    U = g.base + design.l1 * (ct * g.arm_dir + st * np.array([0.0, 0.0, 1.0]))
    for _ in range(max_iter):
        Rp = np.einsum("...ij,kj->...ki", R, g.platform)
        lam = x[..., None, :] + Rp - U
        f = np.einsum("...k,...k->...", lam, lam) - design.l2**2
        if np.all(np.abs(f) < 2.0 * design.l2 * tol):
            return x, R
        JX = np.concatenate([lam, np.cross(Rp, lam)], axis=-1)
        try:
            step = np.linalg.solve(2.0 * JX, -f[..., None])[..., 0]
        except np.linalg.LinAlgError:
            raise ConvergenceError("forward kinematics met a parallel singularity") from None
        x = x + step[..., :3]
        R = _so3_exp(step[..., 3:]) @ R
    worst = float(np.max(np.abs(f)) / (2.0 * design.l2))
    raise ConvergenceError(
        f"forward kinematics did not converge in {max_iter} iterations "
        f"(worst closure error {worst:.3g} m > {tol:g} m); try another start pose"
    )
