"""A C² platform path through waypoints: straight segments with blended corners.

The pose is the 6-vector P = [x; ρ r]: the platform centre x [m] and its orientation as the
rotation vector r [rad] relative to the first waypoint's, R = exp([r]) R_0 (orientations are
interpolated linearly in r: smooth, not geodesic). ρ = ROTATION_LENGTH_M weighs a turn
against a move in the path parameter s [m], which is the arc length of P on the straight
parts.

Corner blend (C², so that the platform's acceleration, hence every torque, is continuous):
at a corner C between unit directions u1 (in) and u2 (out), the path from s_C - d to
s_C + d (d = `blend_m`) is X(u) = C - d u1 + u u1 + φ(u) (u2 - u1), u ∈ [0, 2d], with
φ'(u) = 3w² - 2w³ (w = u / 2d, the smoothstep) and φ(0) = 0: position, tangent and
curvature (zero) match the straight parts at both ends. The path cuts the corner (it does
not pass through the corner's waypoint) and reversing the waypoints gives the same path run
backwards (φ(2d - u) = d - u + φ(u)).

Unblended corners (blend_m = 0): the tangent jumps there, so the platform must stop (any
speed through one is a jump in velocity, an infinite force); `corner_stops` lists them and the
samples on either side of one differ (`sample(side=...)`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.kinematics import rotation_from_rpy_deg

Array = NDArray[np.float64]
#: Which segment a sample at a waypoint belongs to: the one after it or the one before.
Side = Literal["left", "right"]

#: Path metres per radian of platform turn: a 0.1 m lever, the size of a Hexa's platform.
ROTATION_LENGTH_M = 0.1
#: Waypoints a path may have, checked before it is built: a pick-and-place path has a
#: handful; the cycle's solver grid (at most `hexa_pin.cycle.timing.MAX_GRID` intervals) resolves
#: no more than a few thousand segments, and `grid` compares every grid knot with every
#: corner (250 000 waypoints asked for 466 GiB there).
MAX_WAYPOINTS = 2000
#: Consecutive waypoints closer than this (in P) [m] are one point: a zero-length segment.
MIN_SEGMENT_M = 1e-6
#: A blend may exceed half a segment by this (relative): the rounding of waypoints read as
#: decimals (0.35 - 0.325 m is 0.02499999... m), far below any length that matters.
BLEND_TOL = 1e-9
#: The smallest blend [m] but none: a blend of d has a curvature ~1/d that the grid must
#: resolve with points d apart; below the shortest segment a blend is no longer a length of
#: the path (and d ~ 1e-15 m would drown in the rounding of s). 0 stops at each corner.
MIN_BLEND_M = MIN_SEGMENT_M
#: A change of direction [unitless, |u2 - u1|] below this at a waypoint is the rounding of
#: collinear waypoints read as decimals, not a corner (a corner of 1e-9 rad at 2 m/s is a
#: velocity jump of 2 nm/s).
STRAIGHT_TOL = 1e-9
#: Knots of the grid (waypoints, blend ends) closer than this fraction of the path's length
#: are one (a blend of exactly half a segment meets the next at the same s to rounding).
KNOT_TOL = 1e-12
#: Grid intervals each corner blend gets at least, half on either side of its midpoint: the
#: curvature rises from 0 to ~1.06/d and back over it, whatever d; 8 a side hold the limits
#: between grid points to 0.65 % at any blend, 4 a side to 2.8 % (tools/README.md).
MIN_BLEND_INTERVALS = 16
#: The complex step of ω'' (exact to rounding for any step this small: no subtraction).
_COMPLEX_STEP = 1e-20
#: Below this θ² [rad²] the left Jacobian's coefficients come from their Taylor series
#: (five terms: the next is < 1e-22 there), above it from the closed form (error < 1e-14).
_SERIES_THETA2 = 1e-2


@dataclass(frozen=True)
class PathSamples:
    """The path and its derivatives in s at M parameters s (M,) [m].

    x (M, 3) [m], dx, ddx: dx/ds (unitless), d²x/ds² [1/m]; rotation (M, 3, 3);
    dw (M, 3) = ω / ṡ [rad/m] and ddw (M, 3) [rad/m²] with ω̇ = dw s̈ + ddw ṡ² (base axes).
    turning: False when the orientation is the same all along (dw = ddw = 0).
    """

    s: Array
    x: Array
    dx: Array
    ddx: Array
    rotation: Array
    dw: Array
    ddw: Array
    turning: bool = True


def _skew(w: Array) -> Array:
    k = np.zeros((*w.shape[:-1], 3, 3), dtype=w.dtype)
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    return k - np.swapaxes(k, -1, -2)


def _left_jacobian(r: Array) -> Array:
    """J_l(r) (..., 3, 3) with Ṙ Rᵀ = [J_l(r) ṙ] for R = exp([r]) R_0; analytic in r, so
    complex r gives its derivatives by the complex step."""
    t2 = np.sum(r * r, axis=-1)[..., None, None]
    small = np.abs(t2) < _SERIES_THETA2
    safe = np.where(small, 1.0, t2)
    t = np.sqrt(safe)
    a_series = 1 / 2 - t2 / 24 + t2**2 / 720 - t2**3 / 40320 + t2**4 / 3628800
    b_series = 1 / 6 - t2 / 120 + t2**2 / 5040 - t2**3 / 362880 + t2**4 / 39916800
    a = np.where(small, a_series, (1.0 - np.cos(t)) / safe)
    b = np.where(small, b_series, (t - np.sin(t)) / (safe * t))
    k = _skew(r)
    return np.eye(3) + a * k + b * (k @ k)


@dataclass(frozen=True)
class BlendedPath:
    """The C² path of the module doc. Build it with `BlendedPath.build`; `sample(s)`."""

    points: Array  # (K, 6) pose vectors [x; ρ r] of the waypoints
    rotation0: Array  # (3, 3) the first waypoint's orientation
    blend_m: float
    rotates: bool  # any waypoint turned from the first

    @classmethod
    def build(cls, waypoints_m: ArrayLike, orientations_deg: ArrayLike | None = None,
              blend_m: float = 0.0) -> BlendedPath:
        """The path through waypoints (K, 3) [m] with roll-pitch-yaw (K, 3) [deg] (None:
        identity) and corners blended over ±blend_m [m].

        Raises:
            InvalidInputError: more than MAX_WAYPOINTS waypoints, two consecutive waypoints
            coincide, or a blend longer than half of a segment next to its corner (the
            blends would overlap).
        """
        from scipy.spatial.transform import Rotation

        x = np.asarray(waypoints_m, dtype=float)
        if x.ndim != 2 or x.shape[1] != 3 or not 2 <= len(x) <= MAX_WAYPOINTS:
            raise InvalidInputError(
                f"waypoints of shape {x.shape}: need (K, 3) with 2 <= K <= {MAX_WAYPOINTS} "
                "(hexa_pin.cycle.path.MAX_WAYPOINTS)")
        rpy = np.zeros_like(x) if orientations_deg is None else np.asarray(orientations_deg,
                                                                           float)
        rot = rotation_from_rpy_deg(rpy)
        rel = rot @ rot[0].T
        r = Rotation.from_matrix(rel).as_rotvec()
        points = np.concatenate([x, ROTATION_LENGTH_M * r], axis=1)
        path = cls(points, rot[0], float(blend_m), bool(np.any(np.abs(r) > 0.0)))
        lengths = path.lengths
        for k, ell in enumerate(lengths):
            if ell < MIN_SEGMENT_M:
                raise InvalidInputError(f"waypoints {k + 1} and {k + 2} coincide (segment of "
                                        f"{ell:.3g} m < {MIN_SEGMENT_M:g} m): remove one")
        if 0.0 < blend_m < MIN_BLEND_M:
            raise InvalidInputError(f"blend_m={blend_m:g} m is below the smallest blend "
                                    f"{MIN_BLEND_M:g} m: at least that, or 0 to stop at "
                                    "each corner")
        for k in range(1, len(lengths)):
            half = 0.5 * min(lengths[k - 1], lengths[k])
            if blend_m > half * (1.0 + BLEND_TOL):
                raise InvalidInputError(f"blend_m={blend_m:g} m exceeds half the shorter "
                                        f"segment at corner {k + 1} ({half:.6g} m): at most that")
        return path

    @property
    def lengths(self) -> Array:
        """Segment lengths in the path parameter (K - 1,) [m]."""
        return np.linalg.norm(np.diff(self.points, axis=0), axis=1)

    @property
    def length(self) -> float:
        """The parameter's range [0, length] [m]."""
        return float(np.sum(self.lengths))

    def reversed(self) -> BlendedPath:
        """The same path run from its end to its start (the pose vectors in reverse order,
        against the same reference orientation R_0, so every pose is the same)."""
        return BlendedPath(self.points[::-1].copy(), self.rotation0, self.blend_m, self.rotates)

    @property
    def corner_stops(self) -> Array:
        """s [m] of the corners turned without a blend (blend_m = 0), where the platform must
        be at rest (empty when the corners are blended or the waypoints collinear)."""
        if self.blend_m > 0.0 or len(self.points) < 3:
            return np.zeros(0)
        dirs = np.diff(self.points, axis=0) / self.lengths[:, None]
        turn = np.linalg.norm(np.diff(dirs, axis=0), axis=1)
        return np.cumsum(self.lengths)[:-1][turn > STRAIGHT_TOL]

    def _pieces(self) -> tuple[Array, Array]:
        """The knots (R + 1,) [m] between which the path is one piece: waypoints, blend ends
        and midpoints; and which of the R pieces are in a blend. A stop's zone (MIN_BLEND_M
        either side of it) counts as its blend: the grid of a blend that shrinks to none
        tends to the stop's, so the cycle time's discretisation does not jump there."""
        length = self.length
        cum = np.concatenate([[0.0], np.cumsum(self.lengths)])
        corners, d = cum[1:-1], self.blend_m or MIN_BLEND_M
        knots = np.unique(np.clip(np.concatenate([cum, corners - d, corners + d]), 0.0, length))
        knots = knots[np.concatenate([[True], np.diff(knots) > KNOT_TOL * length])]
        knots[-1] = length
        mids = 0.5 * (knots[1:] + knots[:-1])
        inside = np.any(np.abs(mids[:, None] - corners[None, :]) < d, axis=1) \
            if corners.size else np.zeros(len(mids), bool)
        return knots, inside

    def grid(self, intervals: int, blend_density: float = 1.0,
             min_blend_intervals: int = 0) -> Array:
        """Grid points (intervals + 1,) [m] over [0, length] with a point at every waypoint,
        blend end and blend midpoint (the corner's peak curvature, or its stop), the
        intervals shared over the pieces between them by length, `blend_density` times as
        dense in the blends (where the curvature, hence the torque, changes) as elsewhere,
        each blend (or a stop's zone, see `_pieces`) given at least `min_blend_intervals` as
        far as the grid allows (one a side at least), each straight part two.

        Raises:
            InvalidInputError: fewer intervals than pieces need.
        """
        knots, inside = self._pieces()
        straight = 2  # it may run from rest to near rest: speed up and slow down
        halves = int(np.sum(inside))
        spare = intervals - straight * (len(inside) - halves)
        half = max(1, min(min_blend_intervals // 2, spare // halves)) if halves else 1
        low = np.where(inside, half, straight)
        if int(low.sum()) > intervals:
            raise InvalidInputError(
                f"grid={intervals} intervals is too few for the path's {len(low)} pieces "
                f"(straight parts and blend halves): at least {int(low.sum())}")
        counts = _allocate(np.diff(knots) * np.where(inside, blend_density, 1.0), low,
                           intervals)
        s = np.concatenate([np.linspace(a, b, n + 1)[:-1]
                            for a, b, n in zip(knots[:-1], knots[1:], counts, strict=True)]
                           + [knots[-1:]])
        return s

    def _pose_vector(self, s: Array, side: Side = "right") -> tuple[Array, Array, Array]:
        """P(s), P'(s), P''(s) (M, 6) of the blended polyline (at a waypoint, of the segment
        after it, or before it with side "left")."""
        cum = np.concatenate([[0.0], np.cumsum(self.lengths)])
        dirs = np.diff(self.points, axis=0) / self.lengths[:, None]
        k = np.clip(np.searchsorted(cum, s, side=side) - 1, 0, len(dirs) - 1)
        p = self.points[k] + (s - cum[k])[:, None] * dirs[k]
        dp = dirs[k].copy()
        ddp = np.zeros_like(p)
        d = self.blend_m
        for j in range(1, len(dirs)):  # interior corners; a task has few
            inside = np.abs(s - cum[j]) < d
            if not np.any(inside):
                continue
            u1, u2 = dirs[j - 1], dirs[j]
            u = s[inside] - (cum[j] - d)
            w = u / (2.0 * d)
            phi = 2.0 * d * (w**3 - 0.5 * w**4)
            p[inside] = self.points[j] - d * u1 + u[:, None] * u1 + phi[:, None] * (u2 - u1)
            dp[inside] = u1 + (3.0 * w**2 - 2.0 * w**3)[:, None] * (u2 - u1)
            ddp[inside] = ((6.0 * w - 6.0 * w**2) / (2.0 * d))[:, None] * (u2 - u1)
        return p, dp, ddp

    def sample(self, s: ArrayLike, side: Side = "right") -> PathSamples:
        """The path at parameters s (M,) [m] in [0, length] (see `PathSamples`); at an
        unblended corner, its segment after the corner (side "right") or before ("left")."""
        from scipy.spatial.transform import Rotation

        sv = np.atleast_1d(np.asarray(s, dtype=float))
        if sv.ndim != 1 or not np.all(np.isfinite(sv)):
            raise InvalidInputError(f"path parameters must be a finite 1-D array, got {sv.shape}")
        if side not in ("left", "right"):
            raise InvalidInputError(f"side {side!r} is not 'left' or 'right'")
        p, dp, ddp = self._pose_vector(sv, side)
        n = len(sv)
        if not self.rotates:
            zeros = np.zeros((n, 3))
            rot = np.broadcast_to(self.rotation0, (n, 3, 3))
            return PathSamples(sv, p[:, :3], dp[:, :3], ddp[:, :3], rot, zeros, zeros, False)
        r, dr, ddr = (q[:, 3:] / ROTATION_LENGTH_M for q in (p, dp, ddp))
        rot = Rotation.from_rotvec(r).as_matrix() @ self.rotation0
        jl = _left_jacobian(r)
        djl = _left_jacobian(r + 1j * _COMPLEX_STEP * dr).imag / _COMPLEX_STEP
        dw = np.einsum("nij,nj->ni", jl, dr)
        ddw = np.einsum("nij,nj->ni", jl, ddr) + np.einsum("nij,nj->ni", djl, dr)
        return PathSamples(sv, p[:, :3], dp[:, :3], ddp[:, :3], rot, dw, ddw)


def _allocate(weight: Array, low: Array, total: int) -> NDArray[np.intp]:
    """Integer counts (R,) >= low summing to `total` (>= low.sum()): the pieces whose share
    of `total` in proportion to `weight` (R,) falls below their `low` get it, the others
    share the rest in proportion (largest remainders)."""
    fixed = np.zeros(len(weight), bool)
    while True:
        free = total - np.sum(low[fixed])
        target = np.where(fixed, low, free * weight / max(np.sum(weight[~fixed]), 1e-300))
        short = ~fixed & (target < low)
        if not short.any() or short.sum() == (~fixed).sum():
            break
        fixed |= short
    n = np.maximum(low, np.floor(target)).astype(np.intp)
    while n.sum() < total:
        n[int(np.argmax(np.where(fixed, -np.inf, target - n)))] += 1
    return n
