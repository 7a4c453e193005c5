"""The compiled inner loop: indices and constraints of many designs × many poses.

This is `hexa_pin.indices.local_indices` written for numba, because the numpy version spends
most of its time in temporaries and per-matrix LAPACK calls (tools/README.md,
"bench_indices.py"). It computes the same quantities by the same formulas — IK (eq. 13), J_X
and J_q, K = J⁻¹, the `exact` or `paper` mass matrix, the two inverse condition numbers (by
a one-sided Jacobi SVD, accurate to rounding) and the margins — and the test suite checks it
against the numpy reference and the Pinocchio route to 1e-10. The numpy modules remain the
specification.

Poses go through in blocks of `LANES`: every quantity is a lane array (last axis = the
block's poses) and every loop runs over the lanes innermost, branch-free, so that LLVM packs
it into SIMD instructions (`hexa_pin.kernel.lanes` says what that takes). Data-dependent choices —
the pivot row, whether a Jacobi pair still rotates, where two segments' closest points clamp —
are made per lane by selection. Lanes never read each other's data; only block-wide choices
look across them (whether a Jacobi pair or column needs work at all, whether a pair of
segments needs the five candidates), and the same pose in another lane may meet differently
contracted instructions, so a pose scores the same in any block to rounding (1e-14, tested).

`pose_kernel` is a short driver: it allocates the lane arrays (`_Lanes`) and runs each block
through helpers that numba inlines into it (`inline="always"`), one per stage: the legs (IK
and J_X), regularity and J⁻¹, J and J_d, the platform's and each rod's mass, M J, the two
SVDs, the clearances, the outputs. Inlined, they compile into one function, to the same
results bit for bit as the stages written out in place. That is checked, not given: with
contraction on, which product LLVM fuses into an FMA follows the code around it (see
`_inverse_condition`).

All of them stay in this one file, which is why it is over the package's 400-line guide:
numba's on-disk cache (`cache=True`) keys a compiled function on its own source file only,
so it does not see a change in a helper imported from another file, and a kernel compiled
with the old helper would keep loading from the cache. (`hexa_pin.kernel.lanes`, the
intrinsics and LANES, is the exception, with that caveat written next to LANES.)
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import ALL_PAIRS
from hexa_pin.families.hexa.kinematics import SINGULAR_TOL
from hexa_pin.kernel.lanes import LANES, fdiv, fsqrt, slp_vectorizer, stack_buffer

Array = NDArray[np.float64]

#: One-sided Jacobi skips a column pair when |a_p·a_q| <= JACOBI_EPS |a_p||a_q| (orthogonal
#: to rounding; this alone decides for equal or close singular values, e.g. the centred poses
#: of the 3-fold symmetric Hexa), or when the rotation would move the squared norms by at most
#: JACOBI_GAP_EPS of the smaller one (γ² <= JACOBI_GAP_EPS |α-β| min(α, β), since a 2×2
#: rotation moves them by tγ <= γ²/|α-β|): below rounding, and it saves about half a sweep.
#: Against 40-digit SVDs of 3200 kernel matrices σ_min/σ_max is within 3.2e-15 relative
#: (2.7e-15 with the old rule alone).
JACOBI_EPS = 1e-15
JACOBI_GAP_EPS = 1e-16
JACOBI_MAX_SWEEPS = 40
#: After each sweep, a carried squared norm is recomputed from its column if it has fallen
#: below this fraction of its value when last computed. Carried as α - tγ, it keeps an
#: absolute error of a few ε times that value, so a column collapsing toward a small
#: singular value has its rotations steered by rounding: without the recompute 1/k was off
#: by 4e-11 at condition 4e8 and 9e-10 at 1e10, against LAPACK's 1e-16. Above the fraction
#: the relative error stays near 1e-14; the check costs ~1 % of the kernel.
JACOBI_RENORM = 1e-2

#: The 15 column pairs of a 6×6 matrix in round-robin order: 5 rounds of 3 disjoint pairs.
#: The three rotations of a round touch different columns, so the CPU overlaps their
#: sqrt/div chains; in the cyclic row order (0,1), (0,2), ... each waits for the previous
#: one. ~25 % faster for the same number of rotations in the scalar kernel this one replaced;
#: fusing the three pairs into one lane loop on top of that was measured slower.
_JACOBI_ROUNDS = np.array(
    [
        [0, 1, 2, 5, 3, 4],
        [0, 2, 3, 1, 4, 5],
        [0, 3, 4, 2, 5, 1],
        [0, 4, 5, 3, 1, 2],
        [0, 5, 1, 4, 2, 3],
    ],
    dtype=np.int64,
)

#: Bit masks over the 15 pairs (bit 3k + m is round k, pair m): the pairs that touch column c.
#: A pair found orthogonal is marked clean and skipped until a rotation changes one of its
#: columns, since it would be found orthogonal again from the same numbers: the results are
#: bit for bit those of checking every pair in every sweep, and most of the last sweep goes.
_COLUMN_PAIRS = np.array(
    [
        sum(1 << i for i, pq in enumerate(_JACOBI_ROUNDS.reshape(15, 2)) if c in pq)
        for c in range(6)
    ],
    dtype=np.int64,
)

_ARM_PAIRS = np.array(ALL_PAIRS, dtype=np.int64)

#: Reassociation and contraction (FMA) only: ~15 % faster here, results still within 1e-12
#: of the numpy reference; no `nnan`/`ninf`, since the kernel relies on inf as a start value.
_FASTMATH = {"reassoc", "contract", "arcp", "nsz"}

# error_model="numpy": a division by zero gives inf/nan instead of Python's
# ZeroDivisionError. Inside the lane loops every data-dependent division is `fdiv`, which
# has no branch at all; a lane that divides by zero is irregular and its results are masked.
_JIT: dict[str, Any] = {"cache": True, "fastmath": _FASTMATH, "error_model": "numpy"}


# Lane arrays: the last axis runs over the LANES poses of a block (see `hexa_pin.kernel.lanes`).
# Their sizes must be compile-time constants.
W = LANES
_W3 = 3 * W
_W6 = 6 * W
_W9 = 9 * W
_W12 = 12 * W
_W18 = 18 * W
_W36 = 36 * W
_W72 = 72 * W


@nb.njit(**_JIT, inline="always")
def _squared_norm(work: Array, c: int, out: Array) -> None:
    """out[w] = |work[c, :, w]|²."""
    for w in range(W):
        out[w] = 0.0
    for r in range(6):
        for w in range(W):
            out[w] += work[c, r, w] * work[c, r, w]


@nb.njit(**_JIT, inline="always")
def _load_columns(a: Array, work: Array, norms: Array) -> None:
    """work[c] = column c of a (6, 6, W); norms rows c and 6 + c = its squared norm."""
    for c in range(6):
        for w in range(W):
            norms[c, w] = 0.0
        for r in range(6):
            for w in range(W):
                work[c, r, w] = a[r, c, w]
                norms[c, w] += a[r, c, w] * a[r, c, w]
        for w in range(W):
            norms[6 + c, w] = norms[c, w]


@nb.njit(**_JIT, inline="always")
def _renormalise(work: Array, norms: Array, scratch: Array) -> int:
    """Recompute each carried squared norm that fell below JACOBI_RENORM of its last computed
    value in some lane; returns the pairs (a mask over `_COLUMN_PAIRS`) to look at again,
    since they were judged with the carried value."""
    stale = 0
    for c in range(6):
        shrunk = 0.0
        for w in range(W):
            shrunk = min(shrunk, norms[c, w] - JACOBI_RENORM * norms[6 + c, w])
        if shrunk < 0.0:
            stale |= _COLUMN_PAIRS[c]
            _squared_norm(work, c, scratch)
            for w in range(W):
                norms[c, w] = scratch[w]
                norms[6 + c, w] = scratch[w]
    return stale


@nb.njit(**_JIT, inline="always")
def _norm_ratio(work: Array, scratch: Array, least: Array, most: Array, out: Array) -> None:
    """out[w] = √(min / max) of the squared column norms of `work`, recomputed: the carried
    ones drift by rounding. 0 for a zero matrix."""
    for w in range(W):
        least[w] = np.inf
        most[w] = 0.0
    for c in range(6):
        _squared_norm(work, c, scratch)
        for w in range(W):
            least[w] = min(least[w], scratch[w])
            most[w] = max(most[w], scratch[w])
    for w in range(W):
        out[w] = fsqrt(fdiv(least[w], most[w])) if most[w] > 0.0 else 0.0


@nb.njit(**_JIT, inline="always")
def _inverse_condition(a: Array, out: Array, work: Array, norms: Array, aux: Array) -> None:
    """out[w] = σ_min/σ_max of the 6×6 matrices a[:, :, w], by one-sided Jacobi on columns.

    a (6, 6, W); scratch: work (6, 6, W), norms (12, W), aux (6, W). The columns are stored
    as the rows of `work`. Squared column norms are carried through each rotation
    (α' = α - tγ, β' = β + tγ) instead of recomputed, so a rotation costs one dot product,
    and recomputed after a sweep in which one fell below JACOBI_RENORM of its last computed
    value (`norms` rows 6-11 hold those). All lanes rotate together, each by its own angle; a
    lane whose pair is already orthogonal gets the identity rotation, so its result is
    exactly what it would be alone, and the sweeps stop when no lane rotates. A pair no lane
    rotates is not looked at again until one of its columns moves (`_COLUMN_PAIRS`).
    """
    gam = aux[0]
    cs = aux[1]
    sn = aux[2]
    al = aux[3]
    be = aux[4]
    _load_columns(a, work, norms)
    clean = 0  # pairs found orthogonal whose columns have not moved since (_COLUMN_PAIRS)
    for _ in range(JACOBI_MAX_SWEEPS):
        moved = 0.0
        for k in range(5):
            for m in range(3):
                bit = 1 << (3 * k + m)
                if clean & bit:
                    continue
                p = _JACOBI_ROUNDS[k, 2 * m]
                q = _JACOBI_ROUNDS[k, 2 * m + 1]
                # the pair's rotation is written out here: as a helper of its own, inlined,
                # LLVM contracts other products into FMAs and 1/k_J moves in its last bits
                for w in range(W):
                    gam[w] = 0.0
                    al[w] = norms[p, w]
                    be[w] = norms[q, w]
                for r in range(6):
                    for w in range(W):
                        gam[w] += work[p, r, w] * work[q, r, w]
                for w in range(W):
                    alpha = al[w]
                    beta = be[w]
                    gamma = gam[w]
                    d = beta - alpha
                    g2 = gamma * gamma
                    rotate = (g2 > JACOBI_EPS**2 * alpha * beta) & (
                        g2 > JACOBI_GAP_EPS * abs(d) * min(alpha, beta)
                    )
                    # t = tan of the rotation angle = sign(d) 2γ / (|d| + h), h = √(d² + 4γ²),
                    # and cos = 1/√(1 + t²) = (|d| + h) rs with rs = 1/√(2h(|d| + h)): two
                    # square roots and one division in a row. The norms move by tγ, with
                    # 1/(|d| + h) = 2h rs². The floor on |d| + h keeps a lane that does not
                    # rotate (γ = d = 0) free of NaN.
                    h = fsqrt(d * d + 4.0 * g2)
                    two_g = math.copysign(2.0, d) * gamma
                    s2 = max(abs(d) + h, 1e-300)
                    rs = fdiv(1.0, fsqrt(2.0 * h * s2))
                    tg = two_g * gamma * (2.0 * h * rs * rs) if rotate else 0.0
                    cs[w] = s2 * rs if rotate else 1.0
                    sn[w] = two_g * rs if rotate else 0.0
                    al[w] = alpha - tg
                    be[w] = beta + tg
                pair_moved = 0.0
                for w in range(W):
                    norms[p, w] = al[w]
                    norms[q, w] = be[w]
                    pair_moved = max(pair_moved, abs(sn[w]))
                if pair_moved == 0.0:
                    clean |= bit
                    continue  # no lane rotates this pair: late in the sweeps, most pairs
                clean &= ~(_COLUMN_PAIRS[p] | _COLUMN_PAIRS[q])
                moved = max(moved, pair_moved)
                for r in range(6):
                    for w in range(W):
                        wp = work[p, r, w]
                        wq = work[q, r, w]
                        work[p, r, w] = cs[w] * wp - sn[w] * wq
                        work[q, r, w] = sn[w] * wp + cs[w] * wq
        if moved == 0.0:
            break
        # checked per sweep, since the same check per rotation cost 10 % of the kernel
        clean &= ~_renormalise(work, norms, aux[0])
    _norm_ratio(work, aux[0], aux[3], aux[4], out)


@nb.njit(**_JIT)
def _inverse_condition_blocks(a: Array, out: Array) -> None:
    work = nb.carray(stack_buffer(_W36), (6, 6, W))
    norms = nb.carray(stack_buffer(_W12), (12, W))
    aux = nb.carray(stack_buffer(_W6), (6, W))
    blk = nb.carray(stack_buffer(_W36), (6, 6, W))
    res = nb.carray(stack_buffer(W), (W,))
    for b in range(a.shape[0]):
        # into a stack buffer first, as the kernel's matrices are
        for r in range(6):
            for c in range(6):
                for w in range(W):
                    blk[r, c, w] = a[b, r, c, w]
        _inverse_condition(blk, res, work, norms, aux)
        for w in range(W):
            out[b, w] = res[w]


def inverse_condition_blocks(a: Array) -> Array:
    """σ_min/σ_max of 6×6 matrices (B, 6, 6, LANES), by the kernel's own lane Jacobi SVD.

    The kernel's SVD on its own: tested against LAPACK, and timed apart from the rest of the
    kernel by tools/bench_indices.py.
    """
    a = np.ascontiguousarray(a, dtype=float)
    if a.ndim != 4 or a.shape[1:] != (6, 6, W):
        raise InvalidInputError(f"matrices must have shape (B, 6, 6, {W}), got {a.shape}")
    out = np.empty((a.shape[0], W))
    with slp_vectorizer():  # as for the kernel: takes effect when numba compiles
        _inverse_condition_blocks(a, out)
    return out


@nb.njit(**_JIT, inline="always")
def _cross(
    ux: float, uy: float, uz: float, vx: float, vy: float, vz: float
) -> tuple[float, float, float]:
    return uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx


@nb.njit(**_JIT, inline="always")
def _cross_norm_dot(
    ux: float, uy: float, uz: float, vx: float, vy: float, vz: float
) -> tuple[float, float]:
    """|u × v| and u · v: the sine and cosine of the angle between u and v, times |u||v|."""
    cx, cy, cz = _cross(ux, uy, uz, vx, vy, vz)
    return fsqrt(cx * cx + cy * cy + cz * cz), ux * vx + uy * vy + uz * vz


@nb.njit(**_JIT, inline="always")
def _point_segment_sq(
    px: float,
    py: float,
    pz: float,
    ax: float,
    ay: float,
    az: float,
    dx: float,
    dy: float,
    dz: float,
    inv_dd: float,
) -> float:
    """Squared distance from p to the segment a + s d, s in [0, 1]; inv_dd = 1/|d|²."""
    s = ((px - ax) * dx + (py - ay) * dy + (pz - az) * dz) * inv_dd
    s = min(max(s, 0.0), 1.0)
    vx = px - ax - s * dx
    vy = py - ay - s * dy
    vz = pz - az - s * dz
    return vx * vx + vy * vy + vz * vz


@nb.njit(**_JIT, inline="always")
def _pair_terms(
    S: Array, D: Array, dd: Array, i: int, j: int, w: int
) -> tuple[float, float, float, float, float, float, float]:
    """r = S[i] - S[j] and the coefficients of |r + s d1 - t d2|² (d1 = D[i], d2 = D[j]):
    (rx, ry, rz, b = d1·d2, c = d1·r, f = d2·r, den = |d1|²|d2|² - b²), lane w."""
    rx = S[i, 0, w] - S[j, 0, w]
    ry = S[i, 1, w] - S[j, 1, w]
    rz = S[i, 2, w] - S[j, 2, w]
    b = D[i, 0, w] * D[j, 0, w] + D[i, 1, w] * D[j, 1, w] + D[i, 2, w] * D[j, 2, w]
    c = D[i, 0, w] * rx + D[i, 1, w] * ry + D[i, 2, w] * rz
    f = D[j, 0, w] * rx + D[j, 1, w] * ry + D[j, 2, w] * rz
    return rx, ry, rz, b, c, f, dd[i, w] * dd[j, w] - b * b


#: Segment pairs with sin² of their angle at most this are "near parallel" (see
#: `_segments_min_sq`). Above it the clamped closest points are exact to rounding: 1.8e-15
#: against the five-candidate minimum on 10⁶ random pairs with sin² in [1e-6, 1e-3]. Below
#: it the first estimate of s loses digits and one clamping pass can end off the minimum
#: (by 3.9e-7 at sin² ~ 1e-14), so a block with such a lane also takes the five candidates.
NEAR_PARALLEL = 1e-6


@nb.njit(**_JIT, inline="always")
def _segments_min_sq(
    S: Array,
    D: Array,
    dd: Array,
    inv_dd: Array,
    pairs: NDArray[np.int64],
    out: Array,
    flag: Array,
) -> None:
    """out[w] = least squared distance over `pairs` of segments S[i] + s D[i] (s in [0, 1]);
    `flag` is scratch.

    |r + s d1 - t d2|² is a convex quadratic in (s, t). Its minimum over [0, 1]² is found by
    clamping: s from the stationary point, t as the best for that s, and when t had to be
    clamped, s again as the best for that t (s = 0 first for parallel segments). That is
    fewer than a third of the operations of the five candidates of
    `hexa_pin.families.hexa.constraints.segment_distance`, the reference it is tested against; for
    a pair
    that is near parallel in any lane (`NEAR_PARALLEL`) the block also takes those five, and
    keeps the least. The square root is left to the caller.
    """
    for w in range(W):
        out[w] = np.inf
    for pr in range(pairs.shape[0]):
        i = pairs[pr, 0]
        j = pairs[pr, 1]
        for w in range(W):
            d1x, d1y, d1z = D[i, 0, w], D[i, 1, w], D[i, 2, w]
            d2x, d2y, d2z = D[j, 0, w], D[j, 1, w], D[j, 2, w]
            a = dd[i, w]
            e = dd[j, w]
            rx, ry, rz, b, c, f, den = _pair_terms(S, D, dd, i, j, w)
            s = min(max((b * f - c * e) * fdiv(1.0, den), 0.0), 1.0)
            s = s if den > 1e-12 * a * e else 0.0
            t = (b * s + f) * inv_dd[j, w]
            tc = min(max(t, 0.0), 1.0)
            s = min(max((b * tc - c) * inv_dd[i, w], 0.0), 1.0) if t != tc else s
            vx = rx + s * d1x - tc * d2x
            vy = ry + s * d1y - tc * d2y
            vz = rz + s * d1z - tc * d2z
            out[w] = min(out[w], vx * vx + vy * vy + vz * vz)
            flag[w] = 1.0 if den <= NEAR_PARALLEL * a * e else 0.0
        near_parallel = 0.0
        for w in range(W):  # a loop of its own: inside the one above, it stops SLP
            near_parallel = max(near_parallel, flag[w])
        if near_parallel == 0.0:
            continue
        for w in range(W):
            a1x, a1y, a1z = S[i, 0, w], S[i, 1, w], S[i, 2, w]
            a2x, a2y, a2z = S[j, 0, w], S[j, 1, w], S[j, 2, w]
            d1x, d1y, d1z = D[i, 0, w], D[i, 1, w], D[i, 2, w]
            d2x, d2y, d2z = D[j, 0, w], D[j, 1, w], D[j, 2, w]
            rx, ry, rz, b, _, f, _ = _pair_terms(S, D, dd, i, j, w)
            # the stationary s through cross products and t the best for it, as in the
            # reference: accurate however near parallel
            nx, ny, nz = _cross(d1x, d1y, d1z, d2x, d2y, d2z)
            mx, my, mz = _cross(d2x, d2y, d2z, rx, ry, rz)
            n2 = nx * nx + ny * ny + nz * nz
            s = fdiv(nx * mx + ny * my + nz * mz, n2)
            t = (b * s + f) * inv_dd[j, w]
            vx = rx + s * d1x - t * d2x
            vy = ry + s * d1y - t * d2y
            vz = rz + s * d1z - t * d2z
            inside = (n2 > 0.0) & (s >= 0.0) & (s <= 1.0) & (t >= 0.0) & (t <= 1.0)
            q = vx * vx + vy * vy + vz * vz if inside else np.inf
            q = min(q, _point_segment_sq(a1x, a1y, a1z, a2x, a2y, a2z, d2x, d2y, d2z, inv_dd[j, w]))
            q = min(
                q,
                _point_segment_sq(
                    a1x + d1x, a1y + d1y, a1z + d1z, a2x, a2y, a2z, d2x, d2y, d2z, inv_dd[j, w]
                ),
            )
            q = min(q, _point_segment_sq(a2x, a2y, a2z, a1x, a1y, a1z, d1x, d1y, d1z, inv_dd[i, w]))
            q = min(
                q,
                _point_segment_sq(
                    a2x + d2x, a2y + d2y, a2z + d2z, a1x, a1y, a1z, d1x, d1y, d1z, inv_dd[i, w]
                ),
            )
            out[w] = min(out[w], q)


@nb.njit(**_JIT, inline="always")
def _pseudo_angle(ux: float, uy: float, uz: float, vx: float, vy: float, vz: float) -> float:
    """A function of the angle between two vectors, increasing from 0 at 0 to 2 at π:
    t = s/(s + |c|) for c ≥ 0 and 2 - t for c < 0, with s = |u × v| and c = u · v.

    It orders angles as atan2 does, to rounding, at a square root and a division. The
    cosine, which is cheaper, is flat at 0 and π: it chose a leg 1.5e-8 rad off the worst.
    """
    s, c = _cross_norm_dot(ux, uy, uz, vx, vy, vz)
    t = fdiv(s, s + abs(c))
    return t if c >= 0.0 else 2.0 - t


@nb.njit(**_JIT)
def _angle(ux: float, uy: float, uz: float, vx: float, vy: float, vz: float) -> float:
    """Angle between two vectors, by atan2 of |u × v| and u · v (accurate near 0 and π)."""
    return math.atan2(*_cross_norm_dot(ux, uy, uz, vx, vy, vz))


@nb.njit(**_JIT, inline="always")
def _solve_columns(A: Array, jq: Array, K: Array, det: Array, piv: Array, pval: Array) -> None:
    """K = A⁻¹ diag(jq) and det[w] = |det A| per lane, by Gauss-Jordan elimination with
    partial pivoting on [A | diag(jq)] (A is 6×12 and overwritten). The pivot row differs
    per lane, so rows are exchanged by selection, not by branching."""
    for w in range(W):
        det[w] = 1.0
    for i in range(6):
        for j in range(6):
            for w in range(W):
                A[i, 6 + j, w] = jq[i, w] if i == j else 0.0
    for k in range(6):
        for w in range(W):
            pval[w] = abs(A[k, k, w])
            piv[w] = k
        for r in range(k + 1, 6):
            for w in range(W):
                v = abs(A[r, k, w])
                take = v > pval[w]
                pval[w] = v if take else pval[w]
                piv[w] = r if take else piv[w]
        for r in range(k + 1, 6):
            for c in range(k, 12):
                for w in range(W):
                    swap = piv[w] == r
                    x = A[k, c, w]
                    y = A[r, c, w]
                    A[k, c, w] = y if swap else x
                    A[r, c, w] = x if swap else y
        for w in range(W):
            det[w] *= abs(A[k, k, w])
            pval[w] = fdiv(1.0, A[k, k, w])
        for c in range(k + 1, 12):
            for w in range(W):
                A[k, c, w] *= pval[w]
        for r in range(6):
            if r != k:
                for c in range(k + 1, 12):
                    for w in range(W):
                        A[r, c, w] -= A[r, k, w] * A[k, c, w]
    for r in range(6):
        for c in range(6):
            for w in range(W):
                K[r, c, w] = A[r, 6 + c, w]


class _Design(NamedTuple):
    """One design's constants, as the kernel uses them (`pose_kernel` says what `scalars`
    holds); computed once per design, outside the pose blocks."""

    l1: float  # arm length [m]
    branch: float  # IK branch, ±1
    m_p: float  # platform mass [kg]
    i_arm: float  # arm inertia about its hinge [kg m²]
    i_ax: float  # rod inertia about its axis [kg m²]
    diameter: float  # link diameter [m]
    inv_len: float  # 1 / homogenising length [1/m]
    inv_rP: float  # 1 / r_P [1/m]
    inv_2l1: float  # 1 / (2 l1)
    dl2: float  # l1² - l2² [m²]
    inv_l2: float  # 1 / l2
    inv_l1l2: float  # 1 / (l1 l2)
    it_l22: float  # I_rod_transverse / l2² [kg]
    quarter: float  # m_rod / 4 [kg]


@nb.njit(**_JIT, inline="always")
def _design_constants(scalars: Array, d: int) -> _Design:
    """The constants of design d from its row of `scalars` (D, 11)."""
    l1 = scalars[d, 0]
    l2 = scalars[d, 1]
    # l1² - l2² as a product, so that l1 = l2 gives exactly 0 as in the numpy route: the
    # kernel's contraction would turn l1 * l1 - l2 * l2 into an FMA that keeps l2²'s
    # rounding error, and on the motor axis (ρ = 0) that decides reachability
    dl2 = (l1 - l2) * (l1 + l2)
    return _Design(
        l1=l1,
        branch=scalars[d, 3],
        m_p=scalars[d, 4],
        i_arm=scalars[d, 5],
        i_ax=scalars[d, 8],
        diameter=2.0 * scalars[d, 9],
        inv_len=1.0 / scalars[d, 10],
        inv_rP=1.0 / scalars[d, 2],
        inv_2l1=1.0 / (2.0 * l1),
        dl2=dl2,
        inv_l2=1.0 / l2,
        inv_l1l2=1.0 / (l1 * l2),
        it_l22=scalars[d, 7] / (l2 * l2),
        quarter=0.25 * scalars[d, 6],
    )


class _Lanes(NamedTuple):
    """A block's lane arrays: the last axis runs over its W poses. Each is a stack buffer of
    `pose_kernel` (`hexa_pin.kernel.lanes`), allocated once and reused by every block; the
    helpers unpack the ones they use. Lengths in m."""

    pos: Array  # (3, W) platform position
    R: Array  # (3, 3, W) platform rotation
    Rp: Array  # (6, 3, W) R p_i, the platform joints about the platform centre
    U: Array  # (6, 3, W) universal joints (arm tips)
    dU: Array  # (6, 3, W) dU_i/dθ_i
    lam: Array  # (6, 3, W) rods λ_i, U_i → P_i
    armv: Array  # (6, 3, W) arms, B_i → U_i
    Bl: Array  # (6, 3, W) base joints B_i, the same in every lane
    JX: Array  # (6, 6, W) J_X, rows [λ_i, Rp_i × λ_i]
    aug: Array  # (6, 12, W) [J_X | diag(λ_q)] under elimination
    K: Array  # (6, 6, W) J⁻¹ = J_X⁻¹ diag(λ_q)
    J: Array  # (6, 6, W) diag(1/λ_q) J_X
    Jd: Array  # (6, 6, W) J homogenised; the identity in irregular lanes
    M: Array  # (6, 6, W) mass matrix
    MJ: Array  # (6, 6, W) M J, rotation columns / dynamic length; identity if irregular
    work: Array  # (6, 6, W) SVD: the columns being rotated
    jq: Array  # (6, W) λ_q,i = λ_i · dU_i/dθ_i
    norms: Array  # (12, W) SVD: squared column norms, carried and last computed
    aux: Array  # (6, W) SVD scratch
    dd: Array  # (6, W) squared lengths of the segments checked (rods, then arms)
    inv_dd: Array  # (6, W) their inverses
    Iw: Array  # (3, 3, W) platform inertia in the base frame, R I Rᵀ
    Qm: Array  # (3, 3, W) R I for the platform, then a rod's transverse inertia term Q
    tmp36: Array  # (3, 6, W) Iw K[3:6]
    vP: Array  # (3, 6, W) a rod's platform-end velocity per unit joint speed
    SvP: Array  # (3, 6, W) S v_P
    nv: Array  # (3, W) a rod's unit direction
    hv: Array  # (3, W) hinge axis × rod direction
    gv: Array  # (3, W) g of a rod (row 0 first holds the axial inertia coefficient)
    reach: Array  # (W,) reachability margin, least over the legs
    serial: Array  # (W,) least |λ_q| / (l1 l2)
    best_u: Array  # (W,) least pseudo-angle at a universal joint (`_pseudo_angle`)
    best_s: Array  # (W,) least pseudo-angle at a spherical joint
    leg_u: Array  # (W,) the leg of best_u
    leg_s: Array  # (W,) the leg of best_s
    det: Array  # (W,) |det J_X|
    prod_rows: Array  # (W,) product of J_X's row norms, rotation columns / r_P
    regular: Array  # (W,) 1.0 where the pose is regular, else 0.0
    inv_kJ: Array  # (W,) 1/k of J_d
    inv_kM: Array  # (W,) 1/k of M J
    piv: Array  # (W,) elimination: pivot row
    pval: Array  # (W,) scratch: pivot value, 1/λ_q, the segments' near-parallel flag
    sdu: Array  # (W,) dUᵀ S dU of a rod
    rods: Array  # (W,) least squared rod-rod distance
    arms: Array  # (W,) least squared arm-arm distance


@nb.njit(**_JIT, inline="always")
def _base_lanes(base: Array, d: int, lanes: _Lanes) -> None:
    """lanes.Bl = design d's base joints (base (D, 6, 3)), the same in every lane."""
    Bl = lanes.Bl
    for i in range(6):
        for r in range(3):
            for w in range(W):
                Bl[i, r, w] = base[d, i, r]


@nb.njit(**_JIT, inline="always")
def _load_block(positions: Array, rotations: Array, k0: int, lanes: _Lanes) -> None:
    """Poses k0 .. k0 + W - 1 into lanes.pos, lanes.R (positions (N, 3) [m], rotations
    (N, 3, 3)); a last block repeats the last pose in its spare lanes, whose results are
    dropped."""
    pos, R = lanes.pos, lanes.R
    n_poses = positions.shape[0]
    for w in range(W):
        kk = min(k0 + w, n_poses - 1)
        for r in range(3):
            pos[r, w] = positions[kk, r]
            for c in range(3):
                R[r, c, w] = rotations[kk, r, c]


@nb.njit(**_JIT, inline="always")
def _leg(
    plat: Array, base: Array, arm_dir: Array, d: int, i: int, dz: _Design, lanes: _Lanes
) -> None:
    """Leg i of design d in every lane: IK (eq. 13) into Rp, U, dU, lam, armv; row i of J_X
    and λ_q; its rod's squared length; and the reach, serial and joint-angle trackers
    updated with this leg. plat, base, arm_dir (D, 6, 3)."""
    pos, R, Rp, U, dU = lanes.pos, lanes.R, lanes.Rp, lanes.U, lanes.dU
    lam, armv, JX, jq, dd, inv_dd = (
        lanes.lam,
        lanes.armv,
        lanes.JX,
        lanes.jq,
        lanes.dd,
        lanes.inv_dd,
    )
    reach, serial, best_u, best_s = lanes.reach, lanes.serial, lanes.best_u, lanes.best_s
    leg_u, leg_s = lanes.leg_u, lanes.leg_s
    l1, branch = dz.l1, dz.branch
    px0, py0, pz0 = plat[d, i, 0], plat[d, i, 1], plat[d, i, 2]
    bx, by, bz = base[d, i, 0], base[d, i, 1], base[d, i, 2]
    ax, ay, az = arm_dir[d, i, 0], arm_dir[d, i, 1], arm_dir[d, i, 2]
    for w in range(W):
        rpx = R[0, 0, w] * px0 + R[0, 1, w] * py0 + R[0, 2, w] * pz0
        rpy = R[1, 0, w] * px0 + R[1, 1, w] * py0 + R[1, 2, w] * pz0
        rpz = R[2, 0, w] * px0 + R[2, 1, w] * py0 + R[2, 2, w] * pz0
        Px = pos[0, w] + rpx
        Py = pos[1, w] + rpy
        Pz = pos[2, w] + rpz
        D0 = Px - bx
        D1 = Py - by
        D2 = Pz - bz
        a = D0 * ax + D1 * ay + D2 * az
        b = D2
        c = (D0 * D0 + D1 * D1 + D2 * D2 + dz.dl2) * dz.inv_2l1
        rho2 = a * a + b * b
        inv_rho = fdiv(1.0, fsqrt(rho2))
        # ρ = 0, the joint on the motor axis, as in `kinematics.leg_state`: c/ρ is ±inf, or
        # 0 for c = 0, and the direction φ is 0
        on_axis = rho2 == 0.0
        ratio = c * inv_rho if c != 0.0 else 0.0
        reach[w] = min(reach[w], 1.0 - abs(ratio))
        # θ = atan2(b, a) + branch·acos(ratio), through its cosine and sine only
        cpsi = min(max(ratio, -1.0), 1.0)
        spsi = fsqrt(1.0 - cpsi * cpsi)
        cphi = 1.0 if on_axis else a * inv_rho
        sphi = 0.0 if on_axis else b * inv_rho
        ct = cphi * cpsi - branch * sphi * spsi
        st = sphi * cpsi + branch * cphi * spsi
        hx = l1 * ct * ax
        hy = l1 * ct * ay
        hz = l1 * (ct * az + st)
        dux = -l1 * st * ax
        duy = -l1 * st * ay
        duz = l1 * (ct - st * az)
        lx = Px - bx - hx
        ly = Py - by - hy
        lz = Pz - bz - hz
        Rp[i, 0, w] = rpx
        Rp[i, 1, w] = rpy
        Rp[i, 2, w] = rpz
        U[i, 0, w] = bx + hx
        U[i, 1, w] = by + hy
        U[i, 2, w] = bz + hz
        armv[i, 0, w] = hx
        armv[i, 1, w] = hy
        armv[i, 2, w] = hz
        dU[i, 0, w] = dux
        dU[i, 1, w] = duy
        dU[i, 2, w] = duz
        lam[i, 0, w] = lx
        lam[i, 1, w] = ly
        lam[i, 2, w] = lz
        # J_X row [λ, Rp × λ], and λ_q = λ · dU/dθ
        JX[i, 0, w] = lx
        JX[i, 1, w] = ly
        JX[i, 2, w] = lz
        JX[i, 3, w] = rpy * lz - rpz * ly
        JX[i, 4, w] = rpz * lx - rpx * lz
        JX[i, 5, w] = rpx * ly - rpy * lx
        q = lx * dux + ly * duy + lz * duz
        jq[i, w] = q
        serial[w] = min(serial[w], abs(q) * dz.inv_l1l2)
        # joint angles: only the worst leg's angle is computed (`_write_block`), the leg
        # found by the pseudo-angle
        ll = lx * lx + ly * ly + lz * lz
        inv_ln = fdiv(1.0, fsqrt(ll))
        dd[i, w] = ll
        inv_dd[i, w] = inv_ln * inv_ln
        q_u = _pseudo_angle(hx, hy, hz, lx, ly, lz)
        q_s = _pseudo_angle(lx, ly, lz, -R[0, 2, w], -R[1, 2, w], -R[2, 2, w])
        take_u = q_u < best_u[w]
        best_u[w] = q_u if take_u else best_u[w]
        leg_u[w] = i if take_u else leg_u[w]
        take_s = q_s < best_s[w]
        best_s[w] = q_s if take_s else best_s[w]
        leg_s[w] = i if take_s else leg_s[w]


@nb.njit(**_JIT, inline="always")
def _legs(plat: Array, base: Array, arm_dir: Array, d: int, dz: _Design, lanes: _Lanes) -> None:
    """The six legs of design d (`_leg`), their trackers started afresh."""
    for w in range(W):
        lanes.reach[w] = np.inf
        lanes.serial[w] = np.inf
        lanes.best_u[w] = np.inf
        lanes.best_s[w] = np.inf
        lanes.leg_u[w] = 0.0
        lanes.leg_s[w] = 0.0
    for i in range(6):
        _leg(plat, base, arm_dir, d, i, dz, lanes)


@nb.njit(**_JIT, inline="always")
def _regularity(dz: _Design, lanes: _Lanes) -> None:
    """lanes.K = J⁻¹ (`_solve_columns`), and lanes.regular: every leg reaches, and the serial
    measure and the parallel one, |det| / Π|rows| of J_X with its rotation columns / r_P,
    are both at least SINGULAR_TOL."""
    JX, aug, prod_rows, inv_rP = lanes.JX, lanes.aug, lanes.prod_rows, dz.inv_rP
    for w in range(W):
        prod_rows[w] = 1.0
    for i in range(6):
        for w in range(W):
            s = 0.0
            for r in range(3):
                s += JX[i, r, w] * JX[i, r, w]
            for r in range(3, 6):
                s += JX[i, r, w] * JX[i, r, w] * (inv_rP * inv_rP)
            prod_rows[w] *= fsqrt(s)
        for r in range(6):
            for w in range(W):
                aug[i, r, w] = JX[i, r, w]
    det, reach, serial, regular = lanes.det, lanes.reach, lanes.serial, lanes.regular
    _solve_columns(aug, lanes.jq, lanes.K, det, lanes.piv, lanes.pval)
    for w in range(W):
        parallel = fdiv(det[w] * (inv_rP * inv_rP * inv_rP), prod_rows[w])
        ok = (reach[w] >= 0.0) & (serial[w] >= SINGULAR_TOL) & (parallel >= SINGULAR_TOL)
        regular[w] = 1.0 if ok else 0.0


@nb.njit(**_JIT, inline="always")
def _jacobians(dz: _Design, lanes: _Lanes) -> None:
    """lanes.J = diag(1/λ_q) J_X, and lanes.Jd = J homogenised (rotation columns / L).
    Irregular lanes get the identity as Jd: their index is 0 whatever the SVD says, and the
    identity keeps it NaN-free."""
    JX, jq, J, Jd, pval, regular = lanes.JX, lanes.jq, lanes.J, lanes.Jd, lanes.pval, lanes.regular
    for i in range(6):
        for w in range(W):
            pval[w] = fdiv(1.0, jq[i, w])
        for r in range(6):
            scale = 1.0 if r < 3 else dz.inv_len
            eye = 1.0 if i == r else 0.0
            for w in range(W):
                v = JX[i, r, w] * pval[w]
                J[i, r, w] = v
                Jd[i, r, w] = v * scale if regular[w] > 0.0 else eye


@nb.njit(**_JIT, inline="always")
def _platform_mass(inertia_p: Array, d: int, dz: _Design, lanes: _Lanes) -> None:
    """Upper triangle of lanes.M = the platform's and the arms' share: m_p K_vᵀ K_v + K_ωᵀ Iw K_ω
    with Iw = R I Rᵀ (lanes.Qm holds R I), plus the arm inertia on the diagonal. inertia_p
    (D, 3, 3) [kg m²] in the platform frame."""
    R, K, Qm, Iw, tmp36, M, m_p = lanes.R, lanes.K, lanes.Qm, lanes.Iw, lanes.tmp36, lanes.M, dz.m_p
    for r in range(3):
        for c in range(3):
            for w in range(W):
                Qm[r, c, w] = (
                    R[r, 0, w] * inertia_p[d, 0, c]
                    + R[r, 1, w] * inertia_p[d, 1, c]
                    + R[r, 2, w] * inertia_p[d, 2, c]
                )
    for r in range(3):
        for c in range(3):
            for w in range(W):
                Iw[r, c, w] = (
                    Qm[r, 0, w] * R[c, 0, w] + Qm[r, 1, w] * R[c, 1, w] + Qm[r, 2, w] * R[c, 2, w]
                )
    for r in range(3):
        for c in range(6):
            for w in range(W):
                tmp36[r, c, w] = (
                    Iw[r, 0, w] * K[3, c, w] + Iw[r, 1, w] * K[4, c, w] + Iw[r, 2, w] * K[5, c, w]
                )
    for i in range(6):
        for j in range(i, 6):
            for w in range(W):
                s = 0.0
                for r in range(3):
                    s += m_p * K[r, i, w] * K[r, j, w] + K[3 + r, i, w] * tmp36[r, j, w]
                M[i, j, w] = s + (dz.i_arm if i == j else 0.0)


@nb.njit(**_JIT, inline="always")
def _rods_mass(hinge: Array, d: int, exact: bool, dz: _Design, lanes: _Lanes) -> None:
    """The rods' share added to the upper triangle of lanes.M, rod by rod; the `exact` model
    adds each rod's axial inertia, turning about hinge[d, i] (D, 6, 3), to its transverse one.

    M += (m/4) wᵀw + uᵀ Q u with w = v_P + v_U, u = v_P - v_U. v_U is dU in column i and
    zero elsewhere, so with S = (m/4) I + Q this is v_Pᵀ S v_P, plus g·v_P in row and column
    i (g = ((m/4) I - Q) dU), plus dUᵀ S dU at (i, i): one 3×3 by 3×6 product per leg
    instead of two, and no w, u. The loop over the rods is here, not around a helper per rod:
    `hinge` passed to a helper called in a loop costs an atomic reference count per call,
    a call around which the vector registers are spilled.
    """
    Rp, K, lam, dU, M = lanes.Rp, lanes.K, lanes.lam, lanes.dU, lanes.M
    vP, SvP, nv, hv, gv = lanes.vP, lanes.SvP, lanes.nv, lanes.hv, lanes.gv
    Qm, sdu = lanes.Qm, lanes.sdu
    quarter = dz.quarter
    for i in range(6):
        for c in range(6):
            for w in range(W):
                rx, ry, rz = Rp[i, 0, w], Rp[i, 1, w], Rp[i, 2, w]
                wx, wy, wz = K[3, c, w], K[4, c, w], K[5, c, w]
                vP[0, c, w] = K[0, c, w] - (ry * wz - rz * wy)
                vP[1, c, w] = K[1, c, w] - (rz * wx - rx * wz)
                vP[2, c, w] = K[2, c, w] - (rx * wy - ry * wx)
        for r in range(3):
            for w in range(W):
                nv[r, w] = lam[i, r, w] * dz.inv_l2
        for r in range(3):
            for c in range(3):
                for w in range(W):
                    Qm[r, c, w] = dz.it_l22 * ((1.0 if r == c else 0.0) - nv[r, w] * nv[c, w])
        if exact:
            h0, h1, h2 = hinge[d, i, 0], hinge[d, i, 1], hinge[d, i, 2]
            for w in range(W):
                ch = h0 * nv[0, w] + h1 * nv[1, w] + h2 * nv[2, w]
                hv[0, w] = h1 * nv[2, w] - h2 * nv[1, w]
                hv[1, w] = h2 * nv[0, w] - h0 * nv[2, w]
                hv[2, w] = h0 * nv[1, w] - h1 * nv[0, w]
                coef = fdiv(ch, 1.0 - ch * ch) * dz.inv_l2
                gv[0, w] = dz.i_ax * coef * coef
            for r in range(3):
                for c in range(3):
                    for w in range(W):
                        Qm[r, c, w] += gv[0, w] * hv[r, w] * hv[c, w]
        for w in range(W):
            sdu[w] = 0.0  # dUᵀ S dU
        for r in range(3):
            for w in range(W):
                qd = (
                    Qm[r, 0, w] * dU[i, 0, w]
                    + Qm[r, 1, w] * dU[i, 1, w]
                    + Qm[r, 2, w] * dU[i, 2, w]
                )
                gv[r, w] = quarter * dU[i, r, w] - qd
                sdu[w] += dU[i, r, w] * (quarter * dU[i, r, w] + qd)
            for c in range(6):
                for w in range(W):
                    SvP[r, c, w] = (
                        quarter * vP[r, c, w]
                        + Qm[r, 0, w] * vP[0, c, w]
                        + Qm[r, 1, w] * vP[1, c, w]
                        + Qm[r, 2, w] * vP[2, c, w]
                    )
        for a1 in range(6):
            for b1 in range(a1, 6):
                for w in range(W):
                    M[a1, b1, w] += (
                        vP[0, a1, w] * SvP[0, b1, w]
                        + vP[1, a1, w] * SvP[1, b1, w]
                        + vP[2, a1, w] * SvP[2, b1, w]
                    )
        for a1 in range(6):
            # row and column i of the upper triangle
            r0, c0 = (a1, i) if a1 < i else (i, a1)
            twice = 2.0 if a1 == i else 1.0  # (i, i) is in both
            for w in range(W):
                g = gv[0, w] * vP[0, a1, w] + gv[1, w] * vP[1, a1, w] + gv[2, w] * vP[2, a1, w]
                M[r0, c0, w] += twice * g
        for w in range(W):
            M[i, i, w] += sdu[w]


@nb.njit(**_JIT, inline="always")
def _mass_times_jacobian(inv_dyn: float, lanes: _Lanes) -> None:
    """lanes.M's lower triangle from its upper one, then lanes.MJ = M J with its rotation
    columns times inv_dyn (1 / dynamic length, or 1); the identity in irregular lanes, as
    for Jd."""
    M, J, MJ, regular = lanes.M, lanes.J, lanes.MJ, lanes.regular
    for i in range(6):
        for j in range(i):
            for w in range(W):
                M[i, j, w] = M[j, i, w]
    for i in range(6):
        for j in range(6):
            scale = inv_dyn if j >= 3 else 1.0
            eye = 1.0 if i == j else 0.0
            for w in range(W):
                s = 0.0
                for r in range(6):
                    s += M[i, r, w] * J[r, j, w]
                MJ[i, j, w] = s * scale if regular[w] > 0.0 else eye


@nb.njit(**_JIT, inline="always")
def _clearances(rod_pairs: NDArray[np.int64], check_arms: bool, lanes: _Lanes) -> None:
    """lanes.rods = the least squared distance of the rods U → P over `rod_pairs` (P, 2);
    lanes.arms = that of the arms B → U over all pairs when `check_arms` (else left as it
    is, and not read). Distances in m²."""
    armv, dd, inv_dd = lanes.armv, lanes.dd, lanes.inv_dd
    _segments_min_sq(lanes.U, lanes.lam, dd, inv_dd, rod_pairs, lanes.rods, lanes.pval)
    if check_arms:
        for i in range(6):
            for w in range(W):
                ll = armv[i, 0, w] ** 2 + armv[i, 1, w] ** 2 + armv[i, 2, w] ** 2
                dd[i, w] = ll
                inv_dd[i, w] = fdiv(1.0, ll)
        _segments_min_sq(lanes.Bl, armv, dd, inv_dd, _ARM_PAIRS, lanes.arms, lanes.pval)


@nb.njit(**_JIT, inline="always")
def _write_block(
    d: int,
    k0: int,
    n_poses: int,
    check_arms: bool,
    options: Array,
    dz: _Design,
    lanes: _Lanes,
    out_kJ: Array,
    out_kM: Array,
    out_margins: Array,
) -> None:
    """The block's poses k0 .. into row d of the outputs (`pose_kernel`; the spare lanes of
    a last block are dropped): 1/k, 0 where irregular, and the margins. The worst legs'
    joint angles are computed here, for those poses only."""
    armv, lam, R, regular = lanes.armv, lanes.lam, lanes.R, lanes.regular
    for w in range(min(W, n_poses - k0)):
        k = k0 + w
        # atan2(|u × v|, u · v) does not depend on the lengths: no normalising
        iu = int(lanes.leg_u[w])
        ux, uy, uz = armv[iu, 0, w], armv[iu, 1, w], armv[iu, 2, w]
        uj = _angle(ux, uy, uz, lam[iu, 0, w], lam[iu, 1, w], lam[iu, 2, w])
        js = int(lanes.leg_s[w])
        sx, sy, sz = lam[js, 0, w], lam[js, 1, w], lam[js, 2, w]
        sj = _angle(sx, sy, sz, -R[0, 2, w], -R[1, 2, w], -R[2, 2, w])
        kj = lanes.inv_kJ[w] if regular[w] > 0.0 else 0.0
        km = lanes.inv_kM[w] if regular[w] > 0.0 else 0.0
        out_kJ[d, k] = kj
        out_kM[d, k] = km
        out_margins[d, k, 0] = lanes.reach[w]
        out_margins[d, k, 1] = uj - options[2]
        out_margins[d, k, 2] = sj - options[3]
        out_margins[d, k, 3] = math.sqrt(lanes.rods[w]) - dz.diameter
        out_margins[d, k, 4] = (math.sqrt(lanes.arms[w]) if check_arms else np.inf) - dz.diameter
        out_margins[d, k, 5] = kj - options[4]
        out_margins[d, k, 6] = km - options[5]


@nb.njit(**_JIT)
def pose_kernel(
    base: Array,
    plat: Array,
    arm_dir: Array,
    hinge: Array,
    scalars: Array,
    inertia_p: Array,
    positions: Array,
    rotations: Array,
    rod_pairs: Array,
    options: Array,
    out_kJ: Array,
    out_kM: Array,
    out_margins: Array,
) -> None:
    """Fill per-pose outputs for designs (D) × poses (N), LANES poses at a time.

    base, plat, arm_dir, hinge (D, 6, 3): base joints B_i and platform joints p_i [m] (the
    latter in the platform frame), arm and hinge unit axes. scalars (D, 11): l1, l2, r_P,
    branch, m_platform, I_arm_hinge, m_rod, I_rod_transverse, I_rod_axial, link_radius,
    length (homogenising L); SI units. inertia_p (D, 3, 3) platform inertia [kg m²].
    positions (N, 3) [m], rotations (N, 3, 3). rod_pairs (P, 2) rods checked for
    interference. options (7,): exact mass model (1/0), dynamic length (0: none), universal
    min [rad], spherical min [rad], min 1/kJ, min 1/kM, check arms (1/0). Outputs: out_kJ,
    out_kM (D, N), out_margins (D, N, 7) in the order of `CONSTRAINT_NAMES`.
    """
    n_poses = positions.shape[0]
    exact = options[0] > 0.5
    dyn_len = options[1]
    inv_dyn = 1.0 / dyn_len if dyn_len > 0.0 else 1.0  # M J's rotation columns
    check_arms = options[6] > 0.5
    # one stack buffer each, allocated here (`hexa_pin.kernel.lanes`), reused by every block
    lanes = _Lanes(
        pos=nb.carray(stack_buffer(_W3), (3, W)),
        R=nb.carray(stack_buffer(_W9), (3, 3, W)),
        Rp=nb.carray(stack_buffer(_W18), (6, 3, W)),
        U=nb.carray(stack_buffer(_W18), (6, 3, W)),
        dU=nb.carray(stack_buffer(_W18), (6, 3, W)),
        lam=nb.carray(stack_buffer(_W18), (6, 3, W)),
        armv=nb.carray(stack_buffer(_W18), (6, 3, W)),
        Bl=nb.carray(stack_buffer(_W18), (6, 3, W)),
        JX=nb.carray(stack_buffer(_W36), (6, 6, W)),
        aug=nb.carray(stack_buffer(_W72), (6, 12, W)),
        K=nb.carray(stack_buffer(_W36), (6, 6, W)),
        J=nb.carray(stack_buffer(_W36), (6, 6, W)),
        Jd=nb.carray(stack_buffer(_W36), (6, 6, W)),
        M=nb.carray(stack_buffer(_W36), (6, 6, W)),
        MJ=nb.carray(stack_buffer(_W36), (6, 6, W)),
        work=nb.carray(stack_buffer(_W36), (6, 6, W)),
        jq=nb.carray(stack_buffer(_W6), (6, W)),
        norms=nb.carray(stack_buffer(_W12), (12, W)),
        aux=nb.carray(stack_buffer(_W6), (6, W)),
        dd=nb.carray(stack_buffer(_W6), (6, W)),
        inv_dd=nb.carray(stack_buffer(_W6), (6, W)),
        Iw=nb.carray(stack_buffer(_W9), (3, 3, W)),
        Qm=nb.carray(stack_buffer(_W9), (3, 3, W)),
        tmp36=nb.carray(stack_buffer(_W18), (3, 6, W)),
        vP=nb.carray(stack_buffer(_W18), (3, 6, W)),
        SvP=nb.carray(stack_buffer(_W18), (3, 6, W)),
        nv=nb.carray(stack_buffer(_W3), (3, W)),
        hv=nb.carray(stack_buffer(_W3), (3, W)),
        gv=nb.carray(stack_buffer(_W3), (3, W)),
        reach=nb.carray(stack_buffer(W), (W,)),
        serial=nb.carray(stack_buffer(W), (W,)),
        best_u=nb.carray(stack_buffer(W), (W,)),
        best_s=nb.carray(stack_buffer(W), (W,)),
        leg_u=nb.carray(stack_buffer(W), (W,)),
        leg_s=nb.carray(stack_buffer(W), (W,)),
        det=nb.carray(stack_buffer(W), (W,)),
        prod_rows=nb.carray(stack_buffer(W), (W,)),
        regular=nb.carray(stack_buffer(W), (W,)),
        inv_kJ=nb.carray(stack_buffer(W), (W,)),
        inv_kM=nb.carray(stack_buffer(W), (W,)),
        piv=nb.carray(stack_buffer(W), (W,)),
        pval=nb.carray(stack_buffer(W), (W,)),
        sdu=nb.carray(stack_buffer(W), (W,)),
        rods=nb.carray(stack_buffer(W), (W,)),
        arms=nb.carray(stack_buffer(W), (W,)),
    )
    for d in range(base.shape[0]):
        dz = _design_constants(scalars, d)
        _base_lanes(base, d, lanes)
        for k0 in range(0, n_poses, W):
            _load_block(positions, rotations, k0, lanes)
            _legs(plat, base, arm_dir, d, dz, lanes)
            _regularity(dz, lanes)
            _jacobians(dz, lanes)
            _inverse_condition(lanes.Jd, lanes.inv_kJ, lanes.work, lanes.norms, lanes.aux)
            _platform_mass(inertia_p, d, dz, lanes)
            _rods_mass(hinge, d, exact, dz, lanes)
            _mass_times_jacobian(inv_dyn, lanes)
            _inverse_condition(lanes.MJ, lanes.inv_kM, lanes.work, lanes.norms, lanes.aux)
            _clearances(rod_pairs, check_arms, lanes)
            _write_block(
                d, k0, n_poses, check_arms, options, dz, lanes, out_kJ, out_kM, out_margins
            )
