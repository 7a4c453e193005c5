"""The largest axis-aligned box of a given aspect ratio, and the largest vertical cylinder of
a given height-to-diameter ratio, inside a measured set.

A box (or cylinder) centred inside a connected set lies inside it when no point of the
set's boundary is inside it; the boundary is known at the refined surface's vertices, a few
per grid cell. For a centre c, the largest box of half sides s (w_x, w_y, w_z) / 2 that
holds no vertex has s = 2 min_p max_k |p_k - c_k| / w_k: the distance to the nearest vertex
in a scaled Chebyshev norm, one k-d tree query (scipy's). The largest cylinder of radius r
and height 2 q r has r = min_p max(ρ_p, |z_p - c_z| / q), ρ the horizontal distance: the
k-d tree's Euclidean neighbours in (x, y, z / q) bound it (max(ρ, |dz|) >= |·|_2 / √2), and
the exact value comes from the neighbours inside that bound. Every centre in the set's grid
points is tried, then the best is refined on a finer lattice of centres around it
(`CENTRE_REFINEMENTS` rounds, halving the spacing each time): the answer is good to a
fraction of the grid step, the boundary's own accuracy.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Rounds of refining the best centre: each tries the 3³ centres around it at half the last
#: spacing, from half the centres' spacing down to 1/64 of it (reaching ±1 spacing in all).
CENTRE_REFINEMENTS = 6
#: Neighbours taken from the k-d tree per centre for the cylinder's bounds.
CYLINDER_NEIGHBOURS = 16
#: Centres per exact evaluation (centres x boundary points at a time, ~10 MB at 10 000).
EXACT_CHUNK = 64
#: Points per grid step along a triangle's edges when a shape is tightened against the
#: surface's triangles (`tighten`).
TRIANGLE_SAMPLES = 8
#: Where the surface bends into the set (concave, or a crease where two constraints meet)
#: its chords lie outside it, by ~h² κ / 8: shapes touching the triangles had sampled points
#: up to 0.08 step outside on design 60 (four layout-modes, the paper's pairs, 15³ samples of
#: each box; `python tools/workspace_volume.py checks`). Shapes are kept this far [steps]
#: inside the triangles.
CHORD_MARGIN = 0.15


@dataclass(frozen=True)
class Inscribed:
    """A box: centre (3,) [m] and size (3,) [m]; or a cylinder: centre, radius, height [m]."""

    center: Array
    size: Array

    @property
    def volume(self) -> float:
        return float(np.prod(self.size))


def normalised_aspect(aspect: Array) -> Array:
    """Side ratios scaled so that the longest is 1."""
    a = np.asarray(aspect, float)
    return a / a.max()


def largest_box(mesh: tuple[Array, NDArray[np.int64]], centres: Array, spacing: float,
                aspect: Array, step: float) -> Inscribed:
    """The largest box of side ratios `aspect` (3,) inside the closed surface `mesh`
    (vertices (V, 3) [m], faces (F, 3)) of grid step `step` [m], centred at one of `centres`
    (N, 3) [m] spaced `spacing` [m] apart, or near one (module docstring)."""
    from scipy.spatial import cKDTree

    w = normalised_aspect(aspect)
    tree = cKDTree(surface_points(*mesh) / w)

    def half_side(c: Array) -> Array:
        return np.asarray(tree.query(c / w, p=np.inf)[0])

    def bounds(c: Array) -> tuple[Array, Array]:
        exact = half_side(c)
        return exact, exact

    def norm(d: Array) -> Array:
        return np.max(np.abs(d) / w, axis=-1)

    best, half = _best_centre(half_side, bounds, norm, centres, spacing)
    shape, _ = tighten(Inscribed(best, 2.0 * half * w), half, norm, *mesh, step)
    return shape


def largest_cylinder(mesh: tuple[Array, NDArray[np.int64]], centres: Array, spacing: float,
                     aspect: float, step: float) -> Inscribed:
    """The largest vertical cylinder of height/diameter `aspect` inside the surface `mesh`,
    as `largest_box`. Its `size` is (2 r, 2 r, height) [m]."""
    from scipy.spatial import cKDTree

    scale = np.array([1.0, 1.0, 1.0 / aspect])  # a point is inside iff max(ρ, |dz|/aspect) < r
    pts = surface_points(*mesh) * scale
    tree = cKDTree(pts)
    k = min(CYLINDER_NEIGHBOURS, len(pts))

    def bounds(c: Array) -> tuple[Array, Array]:
        # the k nearest in the Euclidean norm: r <= the least cylinder norm among them, and
        # every other point is at least the k-th distance / √2 away in the cylinder norm
        dist, idx = tree.query(c * scale, k=k)
        dist, idx = dist.reshape(len(c), k), idx.reshape(len(c), k)
        upper = _cylinder_norm(pts[idx] - (c * scale)[:, None]).min(axis=1)
        return upper, np.minimum(upper, dist[:, -1] / math.sqrt(2.0))

    def exact(c: Array) -> Array:
        # only points within the upper bound in the max norm can be nearer: the cylinder
        # norm max(ρ, |dz|) is at least the max norm max(|dx|, |dy|, |dz|)
        cs = c * scale
        upper = bounds(c)[0]
        out = np.empty(len(c))
        for i, near in enumerate(tree.query_ball_point(cs, upper, p=np.inf)):
            out[i] = _cylinder_norm(pts[near] - cs[i]).min() if near else upper[i]
        return out

    def norm(d: Array) -> Array:
        return _cylinder_norm(d * scale)

    best, r = _best_centre(exact, bounds, norm, centres, spacing)
    shape, _ = tighten(Inscribed(best, np.array([2.0 * r, 2.0 * r, 2.0 * r * aspect])), r,
                       norm, *mesh, step)
    return shape


def surface_points(vertices: Array, faces: NDArray[np.int64]) -> Array:
    """The mesh's vertices, its edges' midpoints and its triangles' centroids: between them
    the surface can cut into a shape by about a quarter step, not half a step as between
    vertices alone, so that the centres are ranked nearly as `tighten` will settle them."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return np.vstack([vertices, (a + b) / 2, (b + c) / 2, (c + a) / 2, (a + b + c) / 3])


def _cylinder_norm(d: Array) -> Array:
    return np.maximum(np.hypot(d[..., 0], d[..., 1]), np.abs(d[..., 2]))


def _best_centre(
    exact: Callable[[Array], Array],
    bounds: Callable[[Array], tuple[Array, Array]],
    norm: Callable[[Array], Array],
    centres: Array,
    step: float,
) -> tuple[Array, float]:
    """The centre maximising the shape's size (its inradius in its own `norm`, `exact` for
    (N, 3) centres, `bounds` a cheap (upper, lower) for it) and that size.

    Centres are tried in order of their upper bound until no untried one can beat the best;
    the best is then refined on lattices of centres around it, halving the spacing. A trial
    centre is taken only inside the best shape so far, so that it is inside the set too."""
    upper, lower = bounds(centres)
    order = np.argsort(-upper, kind="stable")
    best, best_value = centres[order[0]], -np.inf
    for i in range(0, len(order), EXACT_CHUNK):
        chunk = order[i : i + EXACT_CHUNK]
        if upper[chunk[0]] <= best_value:
            break
        values = np.where(lower[chunk] == upper[chunk], upper[chunk], exact(centres[chunk]))
        k = int(np.argmax(values))
        if values[k] > best_value:
            best, best_value = centres[chunk[k]], float(values[k])
    spacing = step / 2.0
    offsets = np.stack(np.meshgrid(*[np.arange(-1, 2)] * 3, indexing="ij"), -1).reshape(-1, 3)
    for _ in range(CENTRE_REFINEMENTS):
        trial = best + offsets * spacing
        trial = trial[norm(trial - best) < best_value]
        values = exact(trial)
        k = int(np.argmax(values))
        if values[k] > best_value:
            best, best_value = trial[k], float(values[k])
        spacing /= 2.0
    return np.asarray(best), best_value



def tighten(shape: Inscribed, value: float, norm: Callable[[Array], Array],
            vertices: Array, faces: NDArray[np.int64], step: float) -> tuple[Inscribed, float]:
    """The shape, of size `value` in its own `norm` about its centre, shrunk so that no
    point of the surface's triangles near it is inside (each triangle within a step of the
    shape sampled `TRIANGLE_SAMPLES` per step along its edges), and kept CHORD_MARGIN steps
    inside them. The vertices alone leave the surface between them free to cut into the
    shape by up to about half a step; the triangles leave their chords' distance from the
    curved surface, which is second order in the step."""
    d = norm(vertices - shape.center)
    near = faces[np.min(d[faces], axis=1) < value + step]
    if near.size == 0 or value <= 0.0:
        return shape, value
    a, b, c = (vertices[near[:, k]] for k in range(3))
    longest = np.max([np.linalg.norm(b - a, axis=1), np.linalg.norm(c - b, axis=1),
                      np.linalg.norm(a - c, axis=1)])
    n = max(1, math.ceil(TRIANGLE_SAMPLES * longest / step))
    i, j = np.tril_indices(n + 1)  # j <= i: the barycentric lattice (i - j, j, n - i) / n
    u, v = (i - j) / n, j / n
    pts = a[:, None] * u[:, None] + b[:, None] * v[:, None] + c[:, None] * (1 - u - v)[:, None]
    least = min(value, float(np.min(norm(pts.reshape(-1, 3) - shape.center)))) - CHORD_MARGIN * step
    least = max(least, 0.0)
    return Inscribed(shape.center, shape.size * (least / value)), least
