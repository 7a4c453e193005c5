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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.kinematics import rotation_from_rpy_deg

Array = NDArray[np.float64]

#: Path metres per radian of platform turn: a 0.1 m lever, the size of a Hexa's platform.
ROTATION_LENGTH_M = 0.1
#: Waypoints a path may have, checked before it is built: a pick-and-place path has a
#: handful; the cycle's solver grid (at most `hexa_pin.cycle.MAX_GRID` intervals) resolves
#: no more than a few thousand segments, and `grid` compares every grid knot with every
#: corner (250 000 waypoints asked for 466 GiB there).
MAX_WAYPOINTS = 2000
#: Consecutive waypoints closer than this (in P) [m] are one point: a zero-length segment.
MIN_SEGMENT_M = 1e-6
#: A blend may exceed half a segment by this (relative): the rounding of waypoints read as
#: decimals (0.35 - 0.325 m is 0.02499999... m), far below any length that matters.
BLEND_TOL = 1e-9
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
                "(hexa_pin.path.MAX_WAYPOINTS)")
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

    def grid(self, intervals: int, blend_density: float = 1.0) -> Array:
        """Grid points (intervals + 1,) [m] over [0, length], `blend_density` times as dense
        in the corner blends (where the curvature, hence the torque, changes) as elsewhere."""
        cum = np.concatenate([[0.0], np.cumsum(self.lengths)])
        corners = cum[1:-1]
        d = self.blend_m
        knots = np.unique(np.clip(np.concatenate([cum, corners - d, corners + d]), 0.0,
                                  self.length))
        mids = 0.5 * (knots[1:] + knots[:-1])
        inside = np.any(np.abs(mids[:, None] - corners[None, :]) < d, axis=1) \
            if corners.size else np.zeros(len(mids), bool)
        weight = np.concatenate([[0.0], np.cumsum(np.diff(knots) *
                                                  np.where(inside, blend_density, 1.0))])
        s = np.interp(np.linspace(0.0, weight[-1], intervals + 1), weight, knots)
        s[0], s[-1] = 0.0, self.length
        return s

    def _pose_vector(self, s: Array) -> tuple[Array, Array, Array]:
        """P(s), P'(s), P''(s) (M, 6) of the blended polyline."""
        cum = np.concatenate([[0.0], np.cumsum(self.lengths)])
        dirs = np.diff(self.points, axis=0) / self.lengths[:, None]
        k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(dirs) - 1)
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

    def sample(self, s: ArrayLike) -> PathSamples:
        """The path at parameters s (M,) [m] in [0, length] (see `PathSamples`)."""
        from scipy.spatial.transform import Rotation

        sv = np.atleast_1d(np.asarray(s, dtype=float))
        if sv.ndim != 1 or not np.all(np.isfinite(sv)):
            raise InvalidInputError(f"path parameters must be a finite 1-D array, got {sv.shape}")
        p, dp, ddp = self._pose_vector(sv)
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
