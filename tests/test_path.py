"""The C² path: derivatives against central differences, continuity of the second one,
straight where it should be, the same backwards, rotations' ω from R itself."""

from __future__ import annotations

import numpy as np
import pytest

from hexa_pin.cycle.path import BlendedPath
from hexa_pin.errors import InvalidInputError

CYCLE = [[-0.1525, 0, 0.35], [-0.1525, 0, 0.325], [0.1525, 0, 0.325], [0.1525, 0, 0.35]]
BLEND = 0.0125
#: Central differences with step H [m] are exact to ~H² |X'''| + eps/H; X''' jumps at the
#: blends' ends (C², not C³), so samples keep 2 H away from them.
H = 1e-5
FD_TOL = 1e-6
#: A C² path's second derivative changes by at most |X'''| Δs between samples Δs apart;
#: a C¹ corner would jump by |u2 - u1| / (2 d) ≈ 113 /m here.
JUMP_BOUND = 1.0  # [1/m] for Δs ≈ 5e-5 m (|X'''| <= 6 sqrt(2)/(2d)² ≈ 1.4e4 /m²)


def _away_from_knots(path: BlendedPath, s: np.ndarray) -> np.ndarray:
    cum = np.concatenate([[0.0], np.cumsum(path.lengths)])
    knots = np.concatenate([cum, cum[1:-1] - path.blend_m, cum[1:-1] + path.blend_m])
    return s[np.min(np.abs(s[:, None] - knots[None, :]), axis=1) > 2 * H]


def test_derivatives_match_central_differences():
    path = BlendedPath.build(CYCLE, blend_m=BLEND)
    s = _away_from_knots(path, np.linspace(0.0, path.length, 3001))
    p, plus, minus = path.sample(s), path.sample(s + H), path.sample(s - H)
    np.testing.assert_allclose((plus.x - minus.x) / (2 * H), p.dx, atol=FD_TOL)
    np.testing.assert_allclose((plus.dx - minus.dx) / (2 * H), p.ddx, atol=FD_TOL * 1e3)


def test_second_derivative_is_continuous_and_the_path_c2():
    path = BlendedPath.build(CYCLE, blend_m=BLEND)
    s = np.linspace(0.0, path.length, 7101)  # Δs = 5e-5 m
    ddx = path.sample(s).ddx
    assert np.max(np.linalg.norm(np.diff(ddx, axis=0), axis=1)) < JUMP_BOUND
    assert np.max(np.linalg.norm(ddx, axis=1)) > 50.0  # the corners do curve


def test_straight_parts_and_ends():
    path = BlendedPath.build(CYCLE, blend_m=BLEND)
    ends = path.sample([0.0, path.length])
    np.testing.assert_allclose(ends.x, np.array(CYCLE)[[0, -1]], atol=1e-15)
    np.testing.assert_allclose(ends.dx, [[0, 0, -1], [0, 0, 1]], atol=1e-15)
    mid = path.sample([path.length / 2])  # on the straight part at the top
    np.testing.assert_allclose(mid.x, [[0.0, 0.0, 0.325]], atol=1e-15)
    np.testing.assert_allclose(mid.ddx, 0.0, atol=0.0)
    assert path.length == pytest.approx(0.355)


def test_reversed_is_the_same_path_backwards():
    path = BlendedPath.build(CYCLE, blend_m=BLEND)
    back = path.reversed()
    s = np.linspace(0.0, path.length, 501)
    a, b = path.sample(s), back.sample(path.length - s)
    np.testing.assert_allclose(b.x, a.x, atol=1e-15)
    np.testing.assert_allclose(b.dx, -a.dx, atol=1e-14)
    np.testing.assert_allclose(b.ddx, a.ddx, atol=1e-9)


def test_rotations_angular_rates_from_the_rotation_itself():
    path = BlendedPath.build([[0, 0, 0.3], [0.05, 0, 0.3], [0.05, 0.05, 0.28]],
                             [[0, 0, 0], [10, 0, 30], [0, 20, -40]], blend_m=0.01)
    assert path.rotates
    s = _away_from_knots(path, np.linspace(0.0, path.length, 401))
    p, plus, minus = path.sample(s), path.sample(s + H), path.sample(s - H)
    dR = (plus.rotation - minus.rotation) / (2 * H)
    W = dR @ np.swapaxes(p.rotation, 1, 2)
    w = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=1)
    np.testing.assert_allclose(w, p.dw, atol=FD_TOL * 10)
    np.testing.assert_allclose((plus.dw - minus.dw) / (2 * H), p.ddw, atol=FD_TOL * 1e3)
    back = path.reversed().sample(path.length - s)
    np.testing.assert_allclose(back.rotation, p.rotation, atol=1e-14)


def test_bad_paths_are_refused():
    with pytest.raises(InvalidInputError, match="exceeds half the shorter segment"):
        BlendedPath.build(CYCLE, blend_m=0.02)
    with pytest.raises(InvalidInputError, match="waypoints 2 and 3 coincide"):
        BlendedPath.build([[0, 0, 0.3], [0.1, 0, 0.3], [0.1, 0, 0.3]], blend_m=0.0)


def _intervals_within(s: np.ndarray, lo: float, hi: float) -> int:
    return int(np.sum((s[:-1] >= lo - 1e-15) & (s[1:] <= hi + 1e-15)))


def test_grid_holds_every_knot_and_is_denser_in_the_blends():
    path = BlendedPath.build(CYCLE, blend_m=BLEND)
    s = path.grid(100, blend_density=4.0, min_blend_intervals=16)
    assert len(s) == 101 and s[0] == 0.0 and s[-1] == path.length and np.all(np.diff(s) > 0)
    corners = np.cumsum(path.lengths)[:-1]
    for knot in np.concatenate([corners, corners - BLEND, corners + BLEND]):
        assert np.min(np.abs(s - knot)) <= 1e-15  # waypoints, blend ends and midpoints
    step = np.diff(s)
    inside = np.any(np.abs(0.5 * (s[1:] + s[:-1])[:, None] - corners) < BLEND, axis=1)
    # 4 times as dense, to the rounding of whole intervals per piece
    assert 3.0 < step[~inside].mean() / step[inside].mean() < 5.0
    assert path.corner_stops.size == 0


def test_every_blend_however_small_gets_its_intervals():
    """The grid's bug: a 1 µm blend (curvature ~1e6 /m) fell between two grid points."""
    for blend in (1e-4, 1e-6):
        path = BlendedPath.build(CYCLE, blend_m=blend)
        s = path.grid(100, blend_density=4.0, min_blend_intervals=16)
        for c in np.cumsum(path.lengths)[:-1]:
            assert _intervals_within(s, c - blend, c) == 8
            assert _intervals_within(s, c, c + blend) == 8


def test_an_unblended_corner_is_a_stop_on_the_grid():
    path = BlendedPath.build(CYCLE, blend_m=0.0)
    corners = np.cumsum(path.lengths)[:-1]
    np.testing.assert_array_equal(path.corner_stops, corners)
    s = path.grid(100, blend_density=4.0, min_blend_intervals=16)
    assert np.all(np.isin(corners, s))
    # the two sides of a stop: the segment before it and the one after
    left, right = path.sample(corners, side="left"), path.sample(corners, side="right")
    np.testing.assert_allclose(left.dx, [[0, 0, -1], [1, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(right.dx, [[1, 0, 0], [0, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(left.x, right.x, atol=1e-15)
    # collinear waypoints are no corner
    line = BlendedPath.build([[0, 0, 0.3], [0.05, 0, 0.3], [0.1, 0, 0.3]], blend_m=0.0)
    assert line.corner_stops.size == 0


def test_a_grid_too_coarse_for_the_pieces_is_refused():
    path = BlendedPath.build(CYCLE, blend_m=BLEND)
    with pytest.raises(InvalidInputError, match=r"grid=5 intervals is too few .* at least 10"):
        path.grid(5, blend_density=4.0, min_blend_intervals=16)
    with pytest.raises(InvalidInputError, match="blend_m=1e-07 m is below the smallest"):
        BlendedPath.build(CYCLE, blend_m=1e-7)
