"""The lane-parallel kernel: poses scored in blocks are scored as if alone."""

import math
import platform

import numba as nb
import numpy as np
import pytest

from hexa_pin.constraints import segment_distance
from hexa_pin.errors import InvalidInputError
from hexa_pin.geometry import Geometry
from hexa_pin.indices import IndexSettings, inverse_condition
from hexa_pin.indices.fast import fast_local
from hexa_pin.kernel.kernel import _segments_min_sq, inverse_condition_blocks
from hexa_pin.kernel.lanes import LANES, fdiv, fsqrt, slp_vectorizer, stack_buffer
from hexa_pin.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.workspace import Workspace

#: The same pose in another lane may meet differently contracted or reassociated
#: instructions (the kernel's fastmath flags allow both), so it can differ in the last bits;
#: a lane that read its neighbour's data would be off by far more.
LANE_TOL = 1e-14

#: Kernel segment distances against the five-candidate reference: both are distances of
#: points on the segments, so neither is below the minimum; on unit-size segments rounding
#: alone puts them ~1e-15 apart, a wrong clamp or candidate by far more (3.9e-7 seen).
SEGMENT_TOL = 1e-13

#: The kernel's Jacobi SVD against LAPACK's: both backward stable, so σ_min/σ_max (in
#: [0, 1]) agree to a few ε; 9e-16 seen. Carried column norms never recomputed put it off by
#: 4e-11 on these matrices; a sweep stopped early moves it by far more.
SVD_TOL = 1e-14


def test_each_pose_scores_as_if_alone():
    # A block mixes regular and irregular poses and its spare lanes repeat the last pose; a
    # lane must not see its neighbours.
    gammas = np.random.default_rng(3).uniform(PAPER_LOWER, PAPER_UPPER, (6, 5))
    settings = IndexSettings(grid=3, max_tilt_deg=8.0, tilt_steps=2)
    geom = Geometry.from_gammas(gammas, settings.layout, settings.mode)
    ws = Workspace.paper_cube(3, max_tilt_deg=8.0, tilt_steps=2)
    assert ws.size % LANES != 0  # a partial last block
    kJ, kM, m = fast_local(geom, ws.positions, ws.rotations, settings)
    regular = kJ > 0.0
    assert regular.any() and not regular.all()  # the test needs both kinds in the blocks
    worst = 0.0
    for k in range(ws.size):
        alone = fast_local(geom, ws.positions[k : k + 1], ws.rotations[k : k + 1], settings)
        for a, b in zip(alone, (kJ, kM, m), strict=True):
            worst = max(worst, float(np.abs(a[:, 0] - b[:, k]).max()))
    assert worst <= LANE_TOL


@nb.njit
def _div(x, y):
    return fdiv(x, y)


@nb.njit
def _sqrt(x):
    return fsqrt(x)


def test_bare_division_and_square_root_are_ieee():
    assert _div(1.0, 0.0) == math.inf and _div(-1.0, 0.0) == -math.inf
    assert math.isnan(_div(0.0, 0.0)) and math.isnan(_sqrt(-1.0))
    x = np.random.default_rng(0).uniform(1e-3, 1e3, 50)
    assert all(
        _div(a, b) == a / b and _sqrt(a) == math.sqrt(a) for a, b in zip(x, x[::-1], strict=True)
    )


_N = 3 * LANES


@nb.njit(fastmath=True)
def _lane_kernel(a, out):
    buf = nb.carray(stack_buffer(_N), (3, LANES))
    for r in range(3):
        for w in range(LANES):
            buf[r, w] = a[r, w]
    for w in range(LANES):
        out[w] = fdiv(fsqrt(buf[0, w] * buf[1, w]), buf[2, w])


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86 SIMD check")
def test_slp_vectorizer_packs_lane_loops():
    # what the kernel's speed rests on: a lane loop over stack buffers, compiled with the
    # SLP vectoriser, uses packed square roots. The setting is restored afterwards.
    from numba.core import config

    before = config.SLP_VECTORIZE
    a = np.random.default_rng(1).uniform(1.0, 2.0, (3, LANES))
    out = np.empty(LANES)
    with slp_vectorizer():
        _lane_kernel(a, out)
    assert config.SLP_VECTORIZE == before
    assert np.array_equal(out, np.sqrt(a[0] * a[1]) / a[2])
    asm = _lane_kernel.inspect_asm(_lane_kernel.signatures[0])
    assert "vsqrtpd" in asm


def _segment_pairs(rng: np.random.Generator, n: int, sin2: float | None) -> np.ndarray:
    """n segment pairs (n, 4, 3) as end points a1, b1, a2, b2; with `sin2`, the second is
    turned from the first's direction by an angle of that squared sine (0: parallel)."""
    pts = rng.normal(size=(n, 4, 3))
    if sin2 is not None:
        d1 = pts[:, 1] - pts[:, 0]
        u = rng.normal(size=(n, 3))
        u -= np.sum(u * d1, 1, keepdims=True) * d1 / np.sum(d1 * d1, 1, keepdims=True)
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        s = math.sqrt(sin2)
        d = d1 / np.linalg.norm(d1, axis=1, keepdims=True) * math.sqrt(1 - sin2) + u * s
        pts[:, 3] = pts[:, 2] + d * rng.uniform(0.2, 3.0, (n, 1))
    return pts


def _kernel_segments(pts: np.ndarray) -> np.ndarray:
    """The kernel's distance for each pair, LANES pairs to a block."""
    out = np.empty(len(pts))
    pairs = np.array([[0, 1]], dtype=np.int64)
    for k0 in range(0, len(pts), LANES):
        blk = pts[k0 : k0 + LANES]
        S = np.ascontiguousarray(np.stack([blk[:, 0], blk[:, 2]], axis=1).transpose(1, 2, 0))
        D = np.ascontiguousarray(
            np.stack([blk[:, 1] - blk[:, 0], blk[:, 3] - blk[:, 2]], axis=1).transpose(1, 2, 0)
        )
        dd = np.einsum("irw,irw->iw", D, D)
        best, flag = np.empty(LANES), np.empty(LANES)
        _segments_min_sq(S, D, dd, 1.0 / dd, pairs, best, flag)
        out[k0 : k0 + LANES] = np.sqrt(best)
    return out


@pytest.mark.parametrize(
    "sin2s",
    [
        [None],  # general position: clamping alone
        [0.0, 1e-14, 1e-9, 1e-7],  # parallel and near parallel: the five candidates too
        [None, 1e-5, 1e-3, 1e-14],  # mixed blocks
    ],
)
def test_segment_distance_matches_the_reference(sin2s: list[float | None]) -> None:
    rng = np.random.default_rng(11)
    pts = np.concatenate([_segment_pairs(rng, 4000, s) for s in sin2s])
    pts = pts[rng.permutation(len(pts))]
    ref = segment_distance(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3])
    assert np.abs(_kernel_segments(pts) - ref).max() <= SEGMENT_TOL


def _hard_matrices(rng: np.random.Generator, n: int) -> np.ndarray:
    """6×6 matrices U diag(σ) Vᵀ whose singular values are spread (σ_min down to 1e-9),
    repeated (the Hexa's centred poses have double ones) or equal, as (n, 6, 6)."""
    u = np.linalg.qr(rng.normal(size=(n, 6, 6)))[0]
    v = np.linalg.qr(rng.normal(size=(n, 6, 6)))[0]
    kind = rng.integers(0, 4, n)
    s = np.exp(rng.uniform(np.log(1e-9), 0.0, (n, 6)))
    s[kind == 1, 1:3] = s[kind == 1, :1]  # a triple singular value
    s[kind == 2, 4] = s[kind == 2, 5]  # double smallest
    s[kind == 3] = 1.0  # orthogonal
    return np.einsum("nij,nj,nkj->nik", u, s, v)


def test_the_kernels_svd_equals_lapack():
    # the two SVDs are most of the kernel's time; they are checked here alone, on matrices
    # harder than the Hexa's, the lanes of a block each of a different kind
    rng = np.random.default_rng(5)
    a = np.concatenate([_hard_matrices(rng, 40 * LANES), rng.normal(size=(8 * LANES, 6, 6))])
    a = a[rng.permutation(len(a))]
    blocks = a.reshape(-1, LANES, 6, 6).transpose(0, 2, 3, 1)
    got = inverse_condition_blocks(blocks).ravel()
    assert np.abs(got - inverse_condition(a)).max() <= SVD_TOL


def test_the_kernels_svd_refuses_another_shape():
    with pytest.raises(InvalidInputError, match=r"\(B, 6, 6, 8\)"):
        inverse_condition_blocks(np.zeros((2, 6, 6, 4)))


def _crossing_pairs(rng: np.random.Generator, n: int, angle: float, gap: float) -> np.ndarray:
    """n pairs of 0.4 m segments (n, 4, 3) as a1, b1, a2, b2, at `angle` to each other, whose
    closest points are inside both, `gap` apart (their common normal through each one's
    interior): links that cross, the case random placements almost never give."""
    mid = rng.normal(size=(n, 3))
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    normal = np.cross(u, rng.normal(size=(n, 3)))
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    u2 = math.cos(angle) * u + math.sin(angle) * np.cross(normal, u)
    s1, s2 = rng.uniform(0.2, 0.8, (2, n, 1))
    a1 = mid - 0.4 * s1 * u
    a2 = mid + gap * normal - 0.4 * s2 * u2
    return np.stack([a1, a1 + 0.4 * u, a2, a2 + 0.4 * u2], axis=1)


@pytest.mark.parametrize("gap", [0.0, 1e-4])
def test_crossing_near_parallel_segments_keep_their_interior_minimum(gap: float) -> None:
    # taken as parallel below 1e-6 rad, they had lost their interior candidate: the distance
    # of the end points overstated theirs by up to 5e-7 of their length
    rng = np.random.default_rng(12)
    pts = np.concatenate(
        [_crossing_pairs(rng, 200, angle, gap) for angle in (1e-5, 1e-7, 1e-9, 1e-12, 1e-14)]
    )
    ref = segment_distance(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3])
    assert np.abs(ref - gap).max() <= SEGMENT_TOL
    assert np.abs(_kernel_segments(pts) - gap).max() <= SEGMENT_TOL
