"""The compiled inner loop: indices and constraints of many designs × many poses.

This is `hexa_pin.indices.local_indices` written pose by pose for numba, because the numpy
version spends most of its time in temporaries and per-matrix LAPACK calls (README,
"Performance"). It computes the same quantities by the same formulas — IK (eq. 13), J_X and
J_q, K = J⁻¹, the `exact` or `paper` mass matrix, the two inverse condition numbers (by a
one-sided Jacobi SVD, accurate to rounding) and the margins — and the test suite checks it
against the numpy reference to 1e-10. The numpy modules remain the specification.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba as nb
import numpy as np
from numpy.typing import NDArray

from hexa_pin.constraints import ALL_PAIRS, CONSTRAINT_NAMES
from hexa_pin.kinematics import SINGULAR_TOL

if TYPE_CHECKING:
    from hexa_pin.geometry import Geometry
    from hexa_pin.indices import IndexSettings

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

#: The 15 column pairs of a 6×6 matrix in round-robin order: 5 rounds of 3 disjoint pairs.
#: The three rotations of a round touch different columns, so the CPU overlaps their
#: sqrt/div chains; in the cyclic row order (0,1), (0,2), ... each waits for the previous
#: one. ~25 % faster for the same number of rotations.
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

_ARM_PAIRS = np.array(ALL_PAIRS, dtype=np.int64)

#: Reassociation and contraction (FMA) only: ~15 % faster here, results still within 1e-12
#: of the numpy reference; no `nnan`/`ninf`, since the kernel relies on inf as a start value.
_FASTMATH = {"reassoc", "contract", "arcp", "nsz"}

# Every function here is compiled with error_model="numpy": a division by zero gives inf/nan
# instead of Python's ZeroDivisionError, which saves a test and branch at every division
# (~4 % here). The kernel divides only by quantities that are nonzero at any pose it scores
# (link lengths, rod and arm lengths, pivots it checked).


@nb.njit(cache=True, fastmath=_FASTMATH, error_model="numpy")
def _inverse_condition(a: Array, work: Array, norms: Array) -> float:
    """σ_min/σ_max of a 6×6 matrix by one-sided Jacobi on its columns.

    The columns are stored as the rows of `work` (contiguous). Squared column norms are
    carried through each rotation (α' = α - tγ, β' = β + tγ) instead of recomputed, so a
    rotation costs one dot product.
    """
    for r in range(6):
        for c in range(6):
            work[c, r] = a[r, c]
    for c in range(6):
        s = 0.0
        for r in range(6):
            s += work[c, r] * work[c, r]
        norms[c] = s
    for _ in range(JACOBI_MAX_SWEEPS):
        rotated = False
        for k in range(5):
            for m in range(3):
                p = _JACOBI_ROUNDS[k, 2 * m]
                q = _JACOBI_ROUNDS[k, 2 * m + 1]
                alpha = norms[p]
                beta = norms[q]
                gamma = 0.0
                for r in range(6):
                    gamma += work[p, r] * work[q, r]
                d = beta - alpha
                g2 = gamma * gamma
                if g2 <= JACOBI_EPS**2 * alpha * beta or g2 <= JACOBI_GAP_EPS * abs(d) * min(
                    alpha, beta
                ):
                    continue
                rotated = True
                # t = tan of the rotation angle = sign(d) 2γ / (|d| + h), h = √(d² + 4γ²), and
                # cos = 1/√(1 + t²) = (|d| + h) / √(2h(|d| + h)): two square roots and one
                # division in a row, against three divisions for the textbook ζ = d/2γ form
                h = math.sqrt(d * d + 4.0 * g2)
                two_g = math.copysign(2.0, d) * gamma
                s2 = abs(d) + h
                rs = 1.0 / math.sqrt(2.0 * h * s2)
                cs = s2 * rs
                sn = two_g * rs
                tg = two_g * gamma / s2
                for r in range(6):
                    wp = work[p, r]
                    wq = work[q, r]
                    work[p, r] = cs * wp - sn * wq
                    work[q, r] = sn * wp + cs * wq
                norms[p] = alpha - tg
                norms[q] = beta + tg
        if not rotated:
            break
    # recompute the norms at the end: the carried ones drift by rounding
    smin = np.inf
    smax = 0.0
    for c in range(6):
        s = 0.0
        for r in range(6):
            s += work[c, r] * work[c, r]
        smin = min(smin, s)
        smax = max(smax, s)
    return math.sqrt(smin / smax) if smax > 0.0 else 0.0


@nb.njit(cache=True, fastmath=_FASTMATH, inline="always")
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


@nb.njit(cache=True, fastmath=_FASTMATH, error_model="numpy")
def _segment_distance_sq(S: Array, D: Array, dd: Array, inv_dd: Array, i: int, j: int) -> float:
    """Squared distance between segments S[i] + s D[i] and S[j] + t D[j] (s, t in [0, 1]),
    the least of the five candidates of `hexa_pin.constraints.segment_distance`.

    dd = |D|² and its inverse come precomputed per segment (each is in five pairs), and the
    square root is left to the caller, taken once of the least of all pairs: that removes
    five sqrt and six divisions per pair, the bulk of the cost.
    """
    a1x, a1y, a1z = S[i, 0], S[i, 1], S[i, 2]
    a2x, a2y, a2z = S[j, 0], S[j, 1], S[j, 2]
    d1x, d1y, d1z = D[i, 0], D[i, 1], D[i, 2]
    d2x, d2y, d2z = D[j, 0], D[j, 1], D[j, 2]
    rx, ry, rz = a1x - a2x, a1y - a2y, a1z - a2z
    a = dd[i]
    e = dd[j]
    b = d1x * d2x + d1y * d2y + d1z * d2z
    c = d1x * rx + d1y * ry + d1z * rz
    f = d2x * rx + d2y * ry + d2z * rz
    # |r + s d1 - t d2|² is a convex quadratic in (s, t): when its stationary point lies in
    # [0, 1]², that is the minimum; otherwise the minimum is on an edge, a point-to-segment
    # distance from one of the four end points
    den = a * e - b * b
    if den > 1e-12 * a * e:
        s = (b * f - c * e) / den
        t = (a * f - b * c) / den
        if 0.0 <= s <= 1.0 and 0.0 <= t <= 1.0:
            vx = rx + s * d1x - t * d2x
            vy = ry + s * d1y - t * d2y
            vz = rz + s * d1z - t * d2z
            return vx * vx + vy * vy + vz * vz
    return min(
        _point_segment_sq(a1x, a1y, a1z, a2x, a2y, a2z, d2x, d2y, d2z, inv_dd[j]),
        _point_segment_sq(
            a1x + d1x, a1y + d1y, a1z + d1z, a2x, a2y, a2z, d2x, d2y, d2z, inv_dd[j]
        ),
        _point_segment_sq(a2x, a2y, a2z, a1x, a1y, a1z, d1x, d1y, d1z, inv_dd[i]),
        _point_segment_sq(
            a2x + d2x, a2y + d2y, a2z + d2z, a1x, a1y, a1z, d1x, d1y, d1z, inv_dd[i]
        ),
    )


@nb.njit(cache=True, error_model="numpy")
def _angle(u: Array, v: Array) -> float:
    cx = u[1] * v[2] - u[2] * v[1]
    cy = u[2] * v[0] - u[0] * v[2]
    cz = u[0] * v[1] - u[1] * v[0]
    return math.atan2(
        math.sqrt(cx * cx + cy * cy + cz * cz), u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
    )


@nb.njit(cache=True, error_model="numpy")
def _lu_solve_columns(
    A: Array, jq: Array, K: Array, piv: NDArray[np.int64], y: Array
) -> float:
    """K = A⁻¹ diag(jq) by LU with partial pivoting; returns det(A). A is overwritten."""
    n = 6
    for r in range(n):
        piv[r] = r
    det = 1.0
    for k in range(n):
        p = k
        for r in range(k + 1, n):
            if abs(A[r, k]) > abs(A[p, k]):
                p = r
        if A[p, k] == 0.0:
            return 0.0
        if p != k:
            for c in range(n):
                tmp = A[k, c]
                A[k, c] = A[p, c]
                A[p, c] = tmp
            tmp2 = piv[k]
            piv[k] = piv[p]
            piv[p] = tmp2
            det = -det
        det *= A[k, k]
        for r in range(k + 1, n):
            A[r, k] /= A[k, k]
            for c in range(k + 1, n):
                A[r, c] -= A[r, k] * A[k, c]
    for j in range(n):
        for r in range(n):
            y[r] = jq[j] if piv[r] == j else 0.0
            for c in range(r):
                y[r] -= A[r, c] * y[c]
        for r in range(n - 1, -1, -1):
            for c in range(r + 1, n):
                y[r] -= A[r, c] * y[c]
            y[r] /= A[r, r]
        for r in range(n):
            K[r, j] = y[r]
    return det


@nb.njit(cache=True, fastmath=_FASTMATH, error_model="numpy")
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
    """Fill per-pose outputs for designs (D) × poses (N).

    scalars (D, 11): l1, l2, r_P, branch, m_platform, I_arm_hinge, m_rod, I_rod_transverse,
    I_rod_axial, link_radius, length (homogenising L). options (7,): exact mass model (1/0),
    dynamic length (0: none), universal min [rad], spherical min [rad], min 1/kJ, min 1/kM,
    check arms (1/0). out_margins (D, N, 7) in the order of `CONSTRAINT_NAMES`.
    """
    n_designs = base.shape[0]
    n_poses = positions.shape[0]
    exact = options[0] > 0.5
    dyn_len = options[1]
    check_arms = options[6] > 0.5
    JX = np.empty((6, 6))
    A = np.empty((6, 6))
    K = np.empty((6, 6))
    J = np.empty((6, 6))
    Jd = np.empty((6, 6))
    M = np.empty((6, 6))
    MJ = np.empty((6, 6))
    work = np.empty((6, 6))
    norms = np.empty(6)
    Rp = np.empty((6, 3))
    P = np.empty((6, 3))
    U = np.empty((6, 3))
    dU = np.empty((6, 3))
    lam = np.empty((6, 3))
    jq = np.empty(6)
    R = np.empty((3, 3))
    vP = np.empty((3, 6))
    SvP = np.empty((3, 6))
    gvec = np.empty(3)
    Q = np.empty((3, 3))
    Iw = np.empty((3, 3))
    tmp36 = np.empty((3, 6))
    nvec = np.empty(3)
    hn = np.empty(3)
    piv = np.empty(6, dtype=np.int64)
    yv = np.empty(6)
    Bd = np.empty((6, 3))
    armv = np.empty((6, 3))
    rod_dd = np.empty(6)
    rod_inv = np.empty(6)
    arm_dd = np.empty(6)
    arm_inv = np.empty(6)
    for d in range(n_designs):
        for i in range(6):
            for r in range(3):
                Bd[i, r] = base[d, i, r]
        l1 = scalars[d, 0]
        l2 = scalars[d, 1]
        r_P = scalars[d, 2]
        branch = scalars[d, 3]
        m_p = scalars[d, 4]
        i_arm = scalars[d, 5]
        m_r = scalars[d, 6]
        i_t = scalars[d, 7]
        i_ax = scalars[d, 8]
        diameter = 2.0 * scalars[d, 9]
        length = scalars[d, 10]
        for k in range(n_poses):
            for r in range(3):
                for c in range(3):
                    R[r, c] = rotations[k, r, c]
            reach = np.inf
            serial = np.inf
            best_u = -np.inf
            best_s = -np.inf
            leg_u = 0
            leg_s = 0
            for i in range(6):
                for r in range(3):
                    Rp[i, r] = (
                        R[r, 0] * plat[d, i, 0] + R[r, 1] * plat[d, i, 1] + R[r, 2] * plat[d, i, 2]
                    )
                    P[i, r] = positions[k, r] + Rp[i, r]
                D0 = P[i, 0] - base[d, i, 0]
                D1 = P[i, 1] - base[d, i, 1]
                D2 = P[i, 2] - base[d, i, 2]
                a = D0 * arm_dir[d, i, 0] + D1 * arm_dir[d, i, 1] + D2 * arm_dir[d, i, 2]
                b = D2
                c = (D0 * D0 + D1 * D1 + D2 * D2 + l1 * l1 - l2 * l2) / (2.0 * l1)
                rho = math.sqrt(a * a + b * b)
                ratio = c / rho
                reach = min(reach, 1.0 - abs(ratio))
                # θ = atan2(b, a) + branch·acos(ratio), through its cosine and sine only
                cpsi = min(max(ratio, -1.0), 1.0)
                spsi = math.sqrt(1.0 - cpsi * cpsi)
                cphi = a / rho
                sphi = b / rho
                ct = cphi * cpsi - branch * sphi * spsi
                st = sphi * cpsi + branch * cphi * spsi
                for r in range(3):
                    ez = 1.0 if r == 2 else 0.0
                    U[i, r] = base[d, i, r] + l1 * (ct * arm_dir[d, i, r] + st * ez)
                    dU[i, r] = l1 * (-st * arm_dir[d, i, r] + ct * ez)
                    lam[i, r] = P[i, r] - U[i, r]
                # J_X row: [λ, Rp × λ] (written out: a view per leg costs refcounting)
                JX[i, 3] = Rp[i, 1] * lam[i, 2] - Rp[i, 2] * lam[i, 1]
                JX[i, 4] = Rp[i, 2] * lam[i, 0] - Rp[i, 0] * lam[i, 2]
                JX[i, 5] = Rp[i, 0] * lam[i, 1] - Rp[i, 1] * lam[i, 0]
                jqi = 0.0
                for r in range(3):
                    JX[i, r] = lam[i, r]
                    jqi += lam[i, r] * dU[i, r]
                jq[i] = jqi
                serial = min(serial, abs(jqi) / (l1 * l2))
                # joint angles: the smallest angle has the largest cosine, so only the
                # worst leg's angle is computed (after the loop)
                lnorm = math.sqrt(lam[i, 0] ** 2 + lam[i, 1] ** 2 + lam[i, 2] ** 2)
                cos_u = (
                    (U[i, 0] - base[d, i, 0]) * lam[i, 0]
                    + (U[i, 1] - base[d, i, 1]) * lam[i, 1]
                    + (U[i, 2] - base[d, i, 2]) * lam[i, 2]
                ) / (l1 * lnorm)
                cos_s = -(R[0, 2] * lam[i, 0] + R[1, 2] * lam[i, 1] + R[2, 2] * lam[i, 2]) / lnorm
                if cos_u > best_u:
                    best_u = cos_u
                    leg_u = i
                if cos_s > best_s:
                    best_s = cos_s
                    leg_s = i
            lnorm = math.sqrt(lam[leg_u, 0] ** 2 + lam[leg_u, 1] ** 2 + lam[leg_u, 2] ** 2)
            for r in range(3):
                nvec[r] = lam[leg_u, r] / lnorm
                hn[r] = (U[leg_u, r] - base[d, leg_u, r]) / l1
            uj = _angle(hn, nvec) - options[2]
            lnorm = math.sqrt(lam[leg_s, 0] ** 2 + lam[leg_s, 1] ** 2 + lam[leg_s, 2] ** 2)
            for r in range(3):
                nvec[r] = lam[leg_s, r] / lnorm
                hn[r] = -R[r, 2]
            sj = _angle(nvec, hn) - options[3]
            # parallel measure: |det| / Π|rows| of J_X with rotation columns / r_P
            prod_rows = 1.0
            for i in range(6):
                s = 0.0
                for r in range(6):
                    v = JX[i, r] if r < 3 else JX[i, r] / r_P
                    s += v * v
                    A[i, r] = JX[i, r]
                prod_rows *= math.sqrt(s)
            det = _lu_solve_columns(A, jq, K, piv, yv)
            parallel = abs(det) / (r_P**3) / prod_rows
            regular = reach >= 0.0 and serial >= SINGULAR_TOL and parallel >= SINGULAR_TOL
            inv_kJ = 0.0
            inv_kM = 0.0
            if regular:
                for i in range(6):
                    for r in range(6):
                        J[i, r] = JX[i, r] / jq[i]
                        Jd[i, r] = J[i, r] if r < 3 else J[i, r] / length
                inv_kJ = _inverse_condition(Jd, work, norms)
                # mass matrix: platform
                # Iw = R I Rᵀ in two 3×3 products (Q holds R I)
                for r in range(3):
                    for c in range(3):
                        Q[r, c] = (
                            R[r, 0] * inertia_p[d, 0, c]
                            + R[r, 1] * inertia_p[d, 1, c]
                            + R[r, 2] * inertia_p[d, 2, c]
                        )
                for r in range(3):
                    for c in range(3):
                        Iw[r, c] = Q[r, 0] * R[c, 0] + Q[r, 1] * R[c, 1] + Q[r, 2] * R[c, 2]
                for r in range(3):
                    for c in range(6):
                        s = 0.0
                        for b1 in range(3):
                            s += Iw[r, b1] * K[3 + b1, c]
                        tmp36[r, c] = s
                for i in range(6):
                    for j in range(i, 6):
                        s = 0.0
                        for r in range(3):
                            s += m_p * K[r, i] * K[r, j] + K[3 + r, i] * tmp36[r, j]
                        M[i, j] = s
                    M[i, i] += i_arm
                # rods: M += (m/4) wᵀw + uᵀ Q u with w = v_P + v_U, u = v_P - v_U. v_U is dU in
                # column i and zero elsewhere, so with S = (m/4) I + Q this is v_Pᵀ S v_P, plus
                # g·v_P in row and column i (g = ((m/4) I - Q) dU), plus dUᵀ S dU at (i, i):
                # one 3×3 by 3×6 product per leg instead of two, and no w, u
                quarter = 0.25 * m_r
                for i in range(6):
                    rx, ry, rz = Rp[i, 0], Rp[i, 1], Rp[i, 2]
                    for c in range(6):
                        wx, wy, wz = K[3, c], K[4, c], K[5, c]
                        vP[0, c] = K[0, c] - (ry * wz - rz * wy)
                        vP[1, c] = K[1, c] - (rz * wx - rx * wz)
                        vP[2, c] = K[2, c] - (rx * wy - ry * wx)
                    for r in range(3):
                        nvec[r] = lam[i, r] / l2
                    for r in range(3):
                        for c in range(3):
                            Q[r, c] = (
                                i_t / (l2 * l2) * ((1.0 if r == c else 0.0) - nvec[r] * nvec[c])
                            )
                    if exact:
                        ch = (
                            hinge[d, i, 0] * nvec[0]
                            + hinge[d, i, 1] * nvec[1]
                            + hinge[d, i, 2] * nvec[2]
                        )
                        hn[0] = hinge[d, i, 1] * nvec[2] - hinge[d, i, 2] * nvec[1]
                        hn[1] = hinge[d, i, 2] * nvec[0] - hinge[d, i, 0] * nvec[2]
                        hn[2] = hinge[d, i, 0] * nvec[1] - hinge[d, i, 1] * nvec[0]
                        coef = ch / (1.0 - ch * ch) / l2
                        for r in range(3):
                            for c in range(3):
                                Q[r, c] += i_ax * coef * coef * hn[r] * hn[c]
                    sdu = 0.0  # dUᵀ S dU
                    for r in range(3):
                        qd = Q[r, 0] * dU[i, 0] + Q[r, 1] * dU[i, 1] + Q[r, 2] * dU[i, 2]
                        gvec[r] = quarter * dU[i, r] - qd
                        sdu += dU[i, r] * (quarter * dU[i, r] + qd)
                        for c in range(6):
                            SvP[r, c] = (
                                quarter * vP[r, c]
                                + Q[r, 0] * vP[0, c]
                                + Q[r, 1] * vP[1, c]
                                + Q[r, 2] * vP[2, c]
                            )
                    for a1 in range(6):
                        for b1 in range(a1, 6):
                            M[a1, b1] += (
                                vP[0, a1] * SvP[0, b1]
                                + vP[1, a1] * SvP[1, b1]
                                + vP[2, a1] * SvP[2, b1]
                            )
                    for a1 in range(6):
                        gv = gvec[0] * vP[0, a1] + gvec[1] * vP[1, a1] + gvec[2] * vP[2, a1]
                        if a1 < i:
                            M[a1, i] += gv
                        elif a1 > i:
                            M[i, a1] += gv
                        else:
                            M[i, i] += 2.0 * gv + sdu
                for i in range(6):
                    for j in range(i):
                        M[i, j] = M[j, i]
                for i in range(6):
                    for j in range(6):
                        s = 0.0
                        for r in range(6):
                            s += M[i, r] * J[r, j]
                        MJ[i, j] = s if (dyn_len <= 0.0 or j < 3) else s / dyn_len
                inv_kM = _inverse_condition(MJ, work, norms)
            out_kJ[d, k] = inv_kJ
            out_kM[d, k] = inv_kM
            # segment directions and squared lengths, once per segment (rods U→P = λ)
            for i in range(6):
                rr2 = 0.0
                aa2 = 0.0
                for r in range(3):
                    armv[i, r] = U[i, r] - Bd[i, r]
                    rr2 += lam[i, r] * lam[i, r]
                    aa2 += armv[i, r] * armv[i, r]
                rod_dd[i] = rr2
                rod_inv[i] = 1.0 / rr2
                arm_dd[i] = aa2
                arm_inv[i] = 1.0 / aa2
            rods = np.inf
            for p in range(rod_pairs.shape[0]):
                i = rod_pairs[p, 0]
                j = rod_pairs[p, 1]
                rods = min(rods, _segment_distance_sq(U, lam, rod_dd, rod_inv, i, j))
            rods = math.sqrt(rods)
            arms = np.inf
            if check_arms:
                for p in range(_ARM_PAIRS.shape[0]):
                    i = _ARM_PAIRS[p, 0]
                    j = _ARM_PAIRS[p, 1]
                    arms = min(arms, _segment_distance_sq(Bd, armv, arm_dd, arm_inv, i, j))
                arms = math.sqrt(arms)
            out_margins[d, k, 0] = reach
            out_margins[d, k, 1] = uj
            out_margins[d, k, 2] = sj
            out_margins[d, k, 3] = rods - diameter
            out_margins[d, k, 4] = arms - diameter
            out_margins[d, k, 5] = inv_kJ - options[4]
            out_margins[d, k, 6] = inv_kM - options[5]


def fast_local(
    geom: Geometry, positions: Array, rotations: Array | None, settings: IndexSettings
) -> tuple[Array, Array, Array]:
    """Per-pose (1/k_J, 1/k_M, margins) for a Geometry of batch shape (D,) × N poses."""
    n = positions.shape[0]
    d = geom.l1.shape[0]
    rot = np.ascontiguousarray(
        np.broadcast_to(np.eye(3), (n, 3, 3)) if rotations is None else rotations, dtype=float
    )
    length = geom.r_P if settings.length is None else np.full(d, settings.length)
    scalars = np.stack(
        [
            geom.l1,
            geom.l2,
            geom.r_P,
            geom.branch,
            geom.platform_mass,
            geom.arm_hinge_inertia,
            geom.rod_mass,
            geom.rod_inertia_transverse,
            geom.rod_inertia_axial,
            geom.link_radius,
            length,
        ],
        axis=-1,
    )
    lim = settings.limits
    options = np.array(
        [
            1.0 if settings.mass_model == "exact" else 0.0,
            settings.dynamic_length or 0.0,
            math.radians(lim.universal_min_deg),
            math.radians(lim.spherical_min_deg),
            lim.min_inv_kJ,
            lim.min_inv_kM,
            1.0 if lim.check_arms else 0.0,
        ]
    )
    out_kJ = np.empty((d, n))
    out_kM = np.empty((d, n))
    out_m = np.empty((d, n, len(CONSTRAINT_NAMES)))
    c = np.ascontiguousarray
    pose_kernel(
        c(geom.base),
        c(geom.platform),
        c(geom.arm_dir),
        c(geom.hinge),
        c(scalars),
        c(geom.platform_inertia),
        c(positions, dtype=float),
        rot,
        np.array(lim.rod_pairs, dtype=np.int64),
        options,
        out_kJ,
        out_kM,
        out_m,
    )
    return out_kJ, out_kM, out_m
