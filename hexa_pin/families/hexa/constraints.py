"""Design constraints at each pose (the paper's eqs. 62-64), as signed margins (>= 0 holds).

Angles in radians, distances in metres. The joint-angle limits and link clearance are the
paper's; what the paper leaves open (which link pairs it checked for interference) is a
parameter: `all` checks every rod pair and every arm pair; `paper` checks the rod pairs the
paper evidently checked — not the pairs (2,3), (4,5), (6,1) whose platform joints nearly
coincide at its optimum θ_P ≈ 120°, and no arms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import combinations

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import LegState

Array = NDArray[np.float64]

INTERFERENCE_MODES: tuple[str, ...] = ("all", "paper")

#: Every constraint margin hexa-pin reports, in this order (`arm_clearance` only with
#: interference `all`; `inv_kJ`, `inv_kM` are added by `hexa_pin.indices`).
CONSTRAINT_NAMES: tuple[str, ...] = (
    "reach",
    "universal_joint",
    "spherical_joint",
    "rod_clearance",
    "arm_clearance",
    "inv_kJ",
    "inv_kM",
)
ALL_PAIRS: tuple[tuple[int, int], ...] = tuple(combinations(range(6), 2))
#: Rod pairs whose platform joints meet at θ_P = 120° (legs 2-3, 4-5, 6-1, zero-based).
_MEETING_PAIRS = {(1, 2), (3, 4), (0, 5)}
PAPER_ROD_PAIRS: tuple[tuple[int, int], ...] = tuple(
    p for p in ALL_PAIRS if p not in _MEETING_PAIRS
)


@dataclass(frozen=True)
class ConstraintLimits:
    """The limits of the paper's constraints (eqs. 62-64), at the user's edge in degrees.

    Fields:
        universal_min_deg, spherical_min_deg: the smallest angle [deg] allowed at the
            elbow's universal joint and at the platform's spherical joint, in [0, 180].
        min_inv_kJ, min_inv_kM: the singularity limits, the smallest local 1/k_J and
            1/k_M allowed at any pose, in [0, 1].
        interference: which link pairs must keep a link diameter apart, one of
            INTERFERENCE_MODES ("all" pairs of rods and of arms, or the paper's rod pairs).

    Raises:
        InvalidInputError: a value outside its range or an unknown interference mode.
    """

    universal_min_deg: float = 30.0
    spherical_min_deg: float = 90.0
    min_inv_kJ: float = 0.2
    min_inv_kM: float = 0.04
    interference: str = "all"

    def __post_init__(self) -> None:
        if self.interference not in INTERFERENCE_MODES:
            raise InvalidInputError(
                f"interference={self.interference!r} is not one of {INTERFERENCE_MODES}"
            )
        for name in ("universal_min_deg", "spherical_min_deg"):
            v = getattr(self, name)
            if not 0.0 <= v <= 180.0:
                raise InvalidInputError(f"{name}={v} is outside [0, 180] deg")
        for name in ("min_inv_kJ", "min_inv_kM"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise InvalidInputError(f"{name}={v} is outside [0, 1]")

    @property
    def rod_pairs(self) -> tuple[tuple[int, int], ...]:
        return ALL_PAIRS if self.interference == "all" else PAPER_ROD_PAIRS

    @property
    def check_arms(self) -> bool:
        return self.interference == "all"


def _unit(v: Array) -> Array:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _angle(u: Array, v: Array) -> Array:
    """Angle [rad] between unit vectors, accurate near 0 and π (atan2 form)."""
    return np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), np.sum(u * v, axis=-1))


def _point_segment(p: Array, a: Array, d: Array) -> Array:
    """Distance from points p to segments a + s d, s in [0, 1]."""
    s = np.clip(np.sum((p - a) * d, -1) / np.sum(d * d, -1), 0.0, 1.0)
    return np.linalg.norm(p - a - s[..., None] * d, axis=-1)


def segment_distance(a1: Array, b1: Array, a2: Array, b2: Array) -> Array:
    """Minimum distance between segments [a1, b1] and [a2, b2] (batched, exact).

    The minimum is either at an interior stationary point of both parameters, or on a
    boundary, where it is a point-to-segment distance; take the least of the five.

    The stationary s is (b f - c e)/(a e - b²), computed as (d1 × d2)·(d2 × r)/|d1 × d2|²:
    the same in exact arithmetic, but a e - b² loses 1/sin² θ to cancellation where the
    cross product loses 1/sin θ, so near-parallel segments keep their interior candidate
    (crossing links had been taken as parallel below 1e-6 rad and their distance
    overstated by up to 5e-7 of their length). t is the best for that s, so what error s
    has runs along the segments, where the distance changes only at second order.
    """
    d1, d2, r = b1 - a1, b2 - a2, a1 - a2
    e = np.sum(d2 * d2, -1)
    b = np.sum(d1 * d2, -1)
    f = np.sum(d2 * r, -1)
    n = np.cross(d1, d2)
    den = np.sum(n * n, -1)
    ok = den > 0.0  # not parallel; for parallel segments the ends give the minimum
    s = np.sum(n * np.cross(d2, r), -1) / np.where(ok, den, 1.0)
    t = (b * s + f) / e
    inside = ok & (s >= 0) & (s <= 1) & (t >= 0) & (t <= 1)
    interior = np.linalg.norm(r + s[..., None] * d1 - t[..., None] * d2, axis=-1)
    best = np.minimum.reduce(
        [
            _point_segment(a1, a2, d2),
            _point_segment(b1, a2, d2),
            _point_segment(a2, a1, d1),
            _point_segment(b2, a1, d1),
        ]
    )
    return np.where(inside, np.minimum(best, interior), best)


def _pair_clearance(start: Array, end: Array, pairs: tuple[tuple[int, int], ...]) -> Array:
    i = np.array([p[0] for p in pairs])
    j = np.array([p[1] for p in pairs])
    dist = segment_distance(start[..., i, :], end[..., i, :], start[..., j, :], end[..., j, :])
    return np.min(dist, axis=-1)


def joint_angle_margins(
    n_arm: Array, n_rod: Array, n_plate: Array, limits: ConstraintLimits
) -> dict[str, Array]:
    """Worst universal- and spherical-joint margins [rad] over the legs, at each pose (...,).

    From unit directions (..., 6, 3) of the arms (motor to elbow) and the rods (elbow to
    platform), and the platform's unit normal facing the base (..., 3).
    """
    universal = _angle(n_arm, n_rod) - math.radians(limits.universal_min_deg)
    spherical = _angle(n_rod, n_plate[..., None, :]) - math.radians(limits.spherical_min_deg)
    return {
        "universal_joint": np.min(universal, axis=-1),
        "spherical_joint": np.min(spherical, axis=-1),
    }


def pose_margins(geom: Geometry, state: LegState, limits: ConstraintLimits) -> dict[str, Array]:
    """Geometric margins at each pose (...,), worst over the legs or link pairs.

    `reach` is dimensionless (1 - |c|/sqrt(a²+b²)), angles are [rad], clearances [m].
    The index margins (singularity avoidance) are added by `hexa_pin.indices`.
    """
    n_plate = -state.rotation[..., :, 2]  # platform normal facing the base
    diameter = 2.0 * geom.link_radius
    out = {
        "reach": np.min(state.reach_margin, axis=-1),
        **joint_angle_margins(_unit(state.U - geom.base), _unit(state.lam), n_plate, limits),
        "rod_clearance": _pair_clearance(state.U, state.P, limits.rod_pairs) - diameter,
    }
    if limits.check_arms:
        arm = _pair_clearance(np.broadcast_to(geom.base, state.U.shape), state.U, ALL_PAIRS)
        out["arm_clearance"] = arm - diameter
    return out
