"""The compiled inverse dynamics: motor torques of many designs × many platform motions.

`hexa_pin.families.hexa.inverse_dynamics` written for numba in the pose kernel's lane style
(`hexa_pin.kernel.lanes`):
the same IK (eq. 13) as `hexa_pin.kernel.kernel`, then per leg the closed-form motor rates and
accelerations (`hexa_pin.families.hexa.motion`), the rod's end forces from its Newton-Euler terms
with the
universal joint's spin, the arm's hinge inertia and weight, and the platform's and payload's
wrench; finally Kᵀ W = diag(λ_q) J_X⁻ᵀ W by one Gauss-Jordan solve per lane. The numpy
module is the specification; the tests hold this kernel to it at 1e-10.

Samples go through in blocks of `LANES`, every quantity a lane array (last axis the block's
samples), every loop over the lanes innermost and branch-free; a lane's result does not
depend on its block's other lanes. The kernel keeps its helpers in this file, repeating the
pose kernel's IK lines rather than importing them: numba's on-disk cache keys on a kernel's
own file, so a helper imported from another file could change without recompiling this one.
"""

from __future__ import annotations

from typing import Any

import numba as nb
import numpy as np
from numpy.typing import NDArray

from hexa_pin.kernel.lanes import LANES, fdiv, fsqrt, stack_buffer

Array = NDArray[np.float64]

#: Per design, in this order: l1, l2, r_P, branch, platform mass, arm hinge inertia, rod
#: mass, rod transverse and axial inertia, arm mass.
SCALARS = ("l1", "l2", "r_P", "branch", "m_p", "I_h", "m_r", "I_t", "I_ax", "m_a")
#: The load vector: gravity (3) [m/s²], payload mass [kg], its centre (3) [m] and inertia
#: (3×3 row-major) [kg m²] in platform axes.
LOAD_SIZE = 16

_FASTMATH = {"reassoc", "contract", "arcp", "nsz"}  # as the pose kernel's, same reasons
_JIT: dict[str, Any] = {"cache": True, "fastmath": _FASTMATH, "error_model": "numpy"}

W = LANES
_W3 = 3 * W
_W6 = 6 * W
_W9 = 9 * W
_W12 = 12 * W
_W36 = 36 * W
_W42 = 42 * W


@nb.njit(**_JIT, inline="always")
def _solve_transposed(JX: Array, rhs: Array, A: Array, y: Array, det: Array, pval: Array,
                      piv: Array) -> None:
    """y = J_X⁻ᵀ rhs and det[w] = |det J_X| per lane, by Gauss-Jordan with partial pivoting
    on [J_Xᵀ | rhs] (A is 6×7 scratch); rows are exchanged by selection, not branching."""
    for r in range(6):
        for c in range(6):
            for w in range(W):
                A[r, c, w] = JX[c, r, w]
        for w in range(W):
            A[r, 6, w] = rhs[r, w]
    for w in range(W):
        det[w] = 1.0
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
            for c in range(k, 7):
                for w in range(W):
                    swap = piv[w] == r
                    a = A[k, c, w]
                    b = A[r, c, w]
                    A[k, c, w] = b if swap else a
                    A[r, c, w] = a if swap else b
        for w in range(W):
            det[w] *= abs(A[k, k, w])
            pval[w] = fdiv(1.0, A[k, k, w])
        for c in range(k + 1, 7):
            for w in range(W):
                A[k, c, w] *= pval[w]
        for r in range(6):
            if r != k:
                for c in range(k + 1, 7):
                    for w in range(W):
                        A[r, c, w] -= A[r, k, w] * A[k, c, w]
    for r in range(6):
        for w in range(W):
            y[r, w] = A[r, 6, w]


@nb.njit(**_JIT, inline="always")
def _rigid_wrench(R: Array, inertia: Array, mass: float, cx: float, cy: float, cz: float,
                  motion: Array, g: Array, out: Array) -> None:
    """out += Newton-Euler wrench about the platform centre (lanes) of a body fixed to the
    platform: centre R c, inertia R I Rᵀ (I in platform axes); motion rows v, ω, a, α."""
    for w in range(W):
        rx = R[0, 0, w] * cx + R[0, 1, w] * cy + R[0, 2, w] * cz
        ry = R[1, 0, w] * cx + R[1, 1, w] * cy + R[1, 2, w] * cz
        rz = R[2, 0, w] * cx + R[2, 1, w] * cy + R[2, 2, w] * cz
        ox, oy, oz = motion[3, w], motion[4, w], motion[5, w]
        ex, ey, ez = motion[9, w], motion[10, w], motion[11, w]
        # a + α × r + ω × (ω × r) - g
        ux = oy * rz - oz * ry
        uy = oz * rx - ox * rz
        uz = ox * ry - oy * rx
        fx = mass * (motion[6, w] + ey * rz - ez * ry + oy * uz - oz * uy - g[0])
        fy = mass * (motion[7, w] + ez * rx - ex * rz + oz * ux - ox * uz - g[1])
        fz = mass * (motion[8, w] + ex * ry - ey * rx + ox * uy - oy * ux - g[2])
        # ω and α in platform axes (Rᵀ), I times them, back to base axes: R I Rᵀ x
        bo0 = R[0, 0, w] * ox + R[1, 0, w] * oy + R[2, 0, w] * oz
        bo1 = R[0, 1, w] * ox + R[1, 1, w] * oy + R[2, 1, w] * oz
        bo2 = R[0, 2, w] * ox + R[1, 2, w] * oy + R[2, 2, w] * oz
        be0 = R[0, 0, w] * ex + R[1, 0, w] * ey + R[2, 0, w] * ez
        be1 = R[0, 1, w] * ex + R[1, 1, w] * ey + R[2, 1, w] * ez
        be2 = R[0, 2, w] * ex + R[1, 2, w] * ey + R[2, 2, w] * ez
        io0 = inertia[0, 0] * bo0 + inertia[0, 1] * bo1 + inertia[0, 2] * bo2
        io1 = inertia[1, 0] * bo0 + inertia[1, 1] * bo1 + inertia[1, 2] * bo2
        io2 = inertia[2, 0] * bo0 + inertia[2, 1] * bo1 + inertia[2, 2] * bo2
        ie0 = inertia[0, 0] * be0 + inertia[0, 1] * be1 + inertia[0, 2] * be2
        ie1 = inertia[1, 0] * be0 + inertia[1, 1] * be1 + inertia[1, 2] * be2
        ie2 = inertia[2, 0] * be0 + inertia[2, 1] * be1 + inertia[2, 2] * be2
        Iox = R[0, 0, w] * io0 + R[0, 1, w] * io1 + R[0, 2, w] * io2
        Ioy = R[1, 0, w] * io0 + R[1, 1, w] * io1 + R[1, 2, w] * io2
        Ioz = R[2, 0, w] * io0 + R[2, 1, w] * io1 + R[2, 2, w] * io2
        Iex = R[0, 0, w] * ie0 + R[0, 1, w] * ie1 + R[0, 2, w] * ie2
        Iey = R[1, 0, w] * ie0 + R[1, 1, w] * ie1 + R[1, 2, w] * ie2
        Iez = R[2, 0, w] * ie0 + R[2, 1, w] * ie1 + R[2, 2, w] * ie2
        out[0, w] += fx
        out[1, w] += fy
        out[2, w] += fz
        out[3, w] += ry * fz - rz * fy + Iex + oy * Ioz - oz * Ioy
        out[4, w] += rz * fx - rx * fz + Iey + oz * Iox - ox * Ioz
        out[5, w] += rx * fy - ry * fx + Iez + ox * Ioy - oy * Iox


@nb.njit(**_JIT, inline="always")
def _ik(R: Array, pos: Array, w: int, p0: Array, b0: Array, e0: Array, l1: float, branch: float,
        inv_2l1: float, dl2: float) -> tuple[float, float, float, float, float, float, float,
                                             float, float, float, float, float, float]:
    """Lane w of one leg, as the pose kernel's IK (eq. 13): R p_i, λ = P - U, the arm vector
    b = U - B, ∂U/∂θ and the reach margin 1 - |c|/ρ."""
    rpx = R[0, 0, w] * p0[0] + R[0, 1, w] * p0[1] + R[0, 2, w] * p0[2]
    rpy = R[1, 0, w] * p0[0] + R[1, 1, w] * p0[1] + R[1, 2, w] * p0[2]
    rpz = R[2, 0, w] * p0[0] + R[2, 1, w] * p0[1] + R[2, 2, w] * p0[2]
    D0 = pos[0, w] + rpx - b0[0]
    D1 = pos[1, w] + rpy - b0[1]
    D2 = pos[2, w] + rpz - b0[2]
    a = D0 * e0[0] + D1 * e0[1] + D2 * e0[2]
    b = D2
    c = (D0 * D0 + D1 * D1 + D2 * D2 + dl2) * inv_2l1
    rho2 = a * a + b * b
    inv_rho = fdiv(1.0, fsqrt(rho2))
    on_axis = rho2 == 0.0  # the joint on the motor axis: as `kinematics.leg_state`
    ratio = c * inv_rho if c != 0.0 else 0.0
    cpsi = min(max(ratio, -1.0), 1.0)
    spsi = fsqrt(1.0 - cpsi * cpsi)
    cphi = 1.0 if on_axis else a * inv_rho
    sphi = 0.0 if on_axis else b * inv_rho
    ct = cphi * cpsi - branch * sphi * spsi
    st = sphi * cpsi + branch * cphi * spsi
    hx = l1 * ct * e0[0]
    hy = l1 * ct * e0[1]
    hz = l1 * (ct * e0[2] + st)
    dux = -l1 * st * e0[0]
    duy = -l1 * st * e0[1]
    duz = l1 * (ct - st * e0[2])
    return (rpx, rpy, rpz, D0 - hx, D1 - hy, D2 - hz, hx, hy, hz, dux, duy, duz,
            1.0 - abs(ratio))


@nb.njit(**_JIT, inline="always")
def _rod_torque_force(
    nx: float, ny: float, nz: float, ndx: float, ndy: float, ndz: float, nnx: float,
    nny: float, nnz: float, h: Array, i_t: float, i_ax: float, inv_l2: float,
) -> tuple[float, float, float, float]:
    """The rod's rotational Newton-Euler term as the force F_r on λ̇
    (`hexa_pin.families.hexa.inverse_dynamics`),
    from n, ṅ, n̈; and 1 - (h·n)², the universal joint's distance from its singularity."""
    # ω_⊥ = n × ṅ, its rate n × n̈, the universal joint's spin s and ṡ
    wpx = ny * ndz - nz * ndy
    wpy = nz * ndx - nx * ndz
    wpz = nx * ndy - ny * ndx
    wdx = ny * nnz - nz * nny
    wdy = nz * nnx - nx * nnz
    wdz = nx * nny - ny * nnx
    c = h[0] * nx + h[1] * ny + h[2] * nz
    cd = h[0] * ndx + h[1] * ndy + h[2] * ndz
    hw = h[0] * wpx + h[1] * wpy + h[2] * wpz
    gap = 1.0 - c * c
    inv_gap = fdiv(1.0, gap)
    k = c * inv_gap
    s = k * hw
    sd = (cd * hw + c * (h[0] * wdx + h[1] * wdy + h[2] * wdz) + 2.0 * s * c * cd) * inv_gap
    # N = Ḣ = I_t n × n̈ + I_ax (ṡ n + s ṅ); on λ̇ it is F_r = (N + k (n·N) h) × n / l2
    Nx = i_t * wdx + i_ax * (sd * nx + s * ndx)
    Ny = i_t * wdy + i_ax * (sd * ny + s * ndy)
    Nz = i_t * wdz + i_ax * (sd * nz + s * ndz)
    kn = k * (nx * Nx + ny * Ny + nz * Nz)
    mx = Nx + kn * h[0]
    my = Ny + kn * h[1]
    mz = Nz + kn * h[2]
    return (my * nz - mz * ny) * inv_l2, (mz * nx - mx * nz) * inv_l2, (
        mx * ny - my * nx) * inv_l2, gap


@nb.njit(**_JIT, inline="always")
def _leg(i: int, p0: Array, b0: Array, e0: Array, h: Array, pos: Array, R: Array, mot: Array,
         g: Array, body: Array, JX: Array, jq: Array, direct: Array, wr: Array,
         checks: Array) -> None:
    """Leg i in every lane: J_X's row and λ_q, the motor rate and acceleration, the rod's end
    forces; adds its force at P_i to the wrench `wr` and its direct torque to `direct`.
    body: l1, 1/l2, branch, 1/(2 l1), l1² - l2², 1/(l1 l2), I_h, m_r/2, I_t, I_ax, m_a/2.
    checks rows: reach, serial measure, universal joint's 1 - (h·n)², least over legs."""
    l1, inv_l2, branch, inv_2l1, dl2, inv_l1l2 = body[0], body[1], body[2], body[3], body[4], \
        body[5]
    i_h, half_mr, i_t, i_ax, half_ma = body[6], body[7], body[8], body[9], body[10]
    for w in range(W):
        rpx, rpy, rpz, lx, ly, lz, hx, hy, hz, dux, duy, duz, margin = _ik(
            R, pos, w, p0, b0, e0, l1, branch, inv_2l1, dl2
        )
        JX[i, 0, w] = lx
        JX[i, 1, w] = ly
        JX[i, 2, w] = lz
        JX[i, 3, w] = rpy * lz - rpz * ly
        JX[i, 4, w] = rpz * lx - rpx * lz
        JX[i, 5, w] = rpx * ly - rpy * lx
        q = lx * dux + ly * duy + lz * duz
        jq[i, w] = q
        inv_q = fdiv(1.0, q)
        # v_P = v + ω × Rp, a_P = a + α × Rp + ω × (ω × Rp)
        ox, oy, oz = mot[3, w], mot[4, w], mot[5, w]
        ux = oy * rpz - oz * rpy
        uy = oz * rpx - ox * rpz
        uz = ox * rpy - oy * rpx
        vpx = mot[0, w] + ux
        vpy = mot[1, w] + uy
        vpz = mot[2, w] + uz
        apx = mot[6, w] + mot[10, w] * rpz - mot[11, w] * rpy + oy * uz - oz * uy
        apy = mot[7, w] + mot[11, w] * rpx - mot[9, w] * rpz + oz * ux - ox * uz
        apz = mot[8, w] + mot[9, w] * rpy - mot[10, w] * rpx + ox * uy - oy * ux
        # θ̇ = λ·v_P/λ_q, λ̇ = v_P - ∂U/∂θ θ̇, θ̈ = (λ·a_P + θ̇² λ·b + |λ̇|²)/λ_q
        td = (lx * vpx + ly * vpy + lz * vpz) * inv_q
        ldx = vpx - dux * td
        ldy = vpy - duy * td
        ldz = vpz - duz * td
        td2 = td * td
        tdd = (
            lx * apx + ly * apy + lz * apz
            + td2 * (lx * hx + ly * hy + lz * hz)
            + ldx * ldx + ldy * ldy + ldz * ldz
        ) * inv_q
        # a_U = ∂U/∂θ θ̈ - b θ̇²; n, ṅ, n̈ = λ, λ̇, λ̈ = a_P - a_U over l2
        aux = dux * tdd - hx * td2
        auy = duy * tdd - hy * td2
        auz = duz * tdd - hz * td2
        frx, fry, frz, gap = _rod_torque_force(
            lx * inv_l2, ly * inv_l2, lz * inv_l2, ldx * inv_l2, ldy * inv_l2, ldz * inv_l2,
            (apx - aux) * inv_l2, (apy - auy) * inv_l2, (apz - auz) * inv_l2,
            h, i_t, i_ax, inv_l2,
        )
        # F_t = (m_r/2)(a_c - g) at each end, a_c = (a_P + a_U)/2
        ftx = half_mr * (0.5 * (apx + aux) - g[0])
        fty = half_mr * (0.5 * (apy + auy) - g[1])
        ftz = half_mr * (0.5 * (apz + auz) - g[2])
        fpx, fpy, fpz = ftx + frx, fty + fry, ftz + frz
        direct[i, w] = i_h * tdd + (
            dux * (ftx - frx - half_ma * g[0])
            + duy * (fty - fry - half_ma * g[1])
            + duz * (ftz - frz - half_ma * g[2])
        )
        wr[0, w] += fpx
        wr[1, w] += fpy
        wr[2, w] += fpz
        wr[3, w] += rpy * fpz - rpz * fpy
        wr[4, w] += rpz * fpx - rpx * fpz
        wr[5, w] += rpx * fpy - rpy * fpx
        checks[0, w] = min(checks[0, w], margin)
        checks[1, w] = min(checks[1, w], abs(q) * inv_l1l2)
        checks[2, w] = min(checks[2, w], gap)


@nb.njit(**_JIT, inline="always")
def _parallel_measure(JX: Array, det: Array, inv_rP: float, out: Array) -> None:
    """out[w] = |det| / Π|rows| of J_X with its rotation columns / r_P (as the pose kernel)."""
    for w in range(W):
        out[w] = det[w] * (inv_rP * inv_rP * inv_rP)
    for i in range(6):
        for w in range(W):
            s = 0.0
            for r in range(3):
                s += JX[i, r, w] * JX[i, r, w]
            for r in range(3, 6):
                s += JX[i, r, w] * JX[i, r, w] * (inv_rP * inv_rP)
            out[w] = fdiv(out[w], fsqrt(s))


@nb.njit(**_JIT)
def torque_kernel(
    base: Array,
    plat: Array,
    arm_dir: Array,
    hinge: Array,
    scalars: Array,
    inertia_p: Array,
    positions: Array,
    rotations: Array,
    motions: Array,
    load: Array,
    tolerances: Array,
    out_tau: Array,
    out_regular: Array,
) -> None:
    """Motor torques out_tau (D, N, 6) [N m] of designs (D) × samples (N), LANES at a time.

    scalars (D, 10) in the order of `SCALARS`; inertia_p (D, 3, 3) the platform's; samples:
    positions (N, 3), rotations (N, 3, 3), motions (N, 12) = v, ω, a, α in base axes; load
    (`LOAD_SIZE`,); tolerances (2,): the singular measure (serial and parallel, as the pose
    kernel's) and the universal joint's 1 - (h·n)². out_regular (D, N) is 1 where the sample
    is reachable and regular, else 0 (and its torques 0).
    """
    n_samples = positions.shape[0]
    g = load[0:3]
    pay_I = load[7:16].reshape(3, 3)
    carries = load[3] > 0.0 or np.any(pay_I != 0.0)
    pos = nb.carray(stack_buffer(_W3), (3, W))
    R = nb.carray(stack_buffer(_W9), (3, 3, W))
    mot = nb.carray(stack_buffer(_W12), (12, W))
    JX = nb.carray(stack_buffer(_W36), (6, 6, W))
    A = nb.carray(stack_buffer(_W42), (6, 7, W))
    jq = nb.carray(stack_buffer(_W6), (6, W))
    direct = nb.carray(stack_buffer(_W6), (6, W))
    wr = nb.carray(stack_buffer(_W6), (6, W))
    y = nb.carray(stack_buffer(_W6), (6, W))
    checks = nb.carray(stack_buffer(_W3), (3, W))
    parallel = nb.carray(stack_buffer(W), (W,))
    det = nb.carray(stack_buffer(W), (W,))
    pval = nb.carray(stack_buffer(W), (W,))
    piv = nb.carray(stack_buffer(W), (W,))
    body = np.empty(11)
    for d in range(base.shape[0]):
        l1, l2 = scalars[d, 0], scalars[d, 1]
        body[0] = l1
        body[1] = 1.0 / l2
        body[2] = scalars[d, 3]
        body[3] = 1.0 / (2.0 * l1)
        body[4] = (l1 - l2) * (l1 + l2)  # as the pose kernel: exactly 0 at l1 = l2
        body[5] = 1.0 / (l1 * l2)
        body[6] = scalars[d, 5]
        body[7] = 0.5 * scalars[d, 6]
        body[8] = scalars[d, 7]
        body[9] = scalars[d, 8]
        body[10] = 0.5 * scalars[d, 9]
        for k0 in range(0, n_samples, W):
            # the last block repeats its last sample in the spare lanes (results dropped)
            for w in range(W):
                kk = min(k0 + w, n_samples - 1)
                for r in range(3):
                    pos[r, w] = positions[kk, r]
                    for c in range(3):
                        R[r, c, w] = rotations[kk, r, c]
                for r in range(12):
                    mot[r, w] = motions[kk, r]
                for r in range(3):
                    checks[r, w] = np.inf
                for r in range(6):
                    wr[r, w] = 0.0
            _rigid_wrench(R, inertia_p[d], scalars[d, 4], 0.0, 0.0, 0.0, mot, g, wr)
            if carries:
                _rigid_wrench(R, pay_I, load[3], load[4], load[5], load[6], mot, g, wr)
            for i in range(6):
                _leg(i, plat[d, i], base[d, i], arm_dir[d, i], hinge[d, i], pos, R, mot, g,
                     body, JX, jq, direct, wr, checks)
            _solve_transposed(JX, wr, A, y, det, pval, piv)
            _parallel_measure(JX, det, 1.0 / scalars[d, 2], parallel)
            for w in range(min(W, n_samples - k0)):
                ok = (
                    (checks[0, w] >= 0.0)
                    & (checks[1, w] >= tolerances[0])
                    & (parallel[w] >= tolerances[0])
                    & (checks[2, w] >= tolerances[1])
                )
                out_regular[d, k0 + w] = 1.0 if ok else 0.0
                for i in range(6):
                    out_tau[d, k0 + w, i] = direct[i, w] + jq[i, w] * y[i, w] if ok else 0.0
