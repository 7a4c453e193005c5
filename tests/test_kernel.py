"""`hexa_pin.kernel.kernel`: its pieces alone, the segment distance and the two SVDs, against
independent references (the lane helpers are in test_kernel_lanes.py)."""

import math

import numpy as np
import pytest

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import segment_distance
from hexa_pin.indices import inverse_condition
from hexa_pin.kernel.kernel import _segments_min_sq, inverse_condition_blocks
from hexa_pin.kernel.lanes import LANES

#: Kernel segment distances against the five-candidate reference: both are distances of
#: points on the segments, so neither is below the minimum; on unit-size segments rounding
#: alone puts them ~1e-15 apart, a wrong clamp or candidate by far more (3.9e-7 seen).
SEGMENT_TOL = 1e-13

#: The kernel's Jacobi SVD against LAPACK's: both backward stable, so σ_min/σ_max (in
#: [0, 1]) agree to a few ε; 9e-16 seen. Carried column norms never recomputed put it off by
#: 4e-11 on these matrices; a sweep stopped early moves it by far more.
SVD_TOL = 1e-14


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
