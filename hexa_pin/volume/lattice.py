"""The grid the set is evaluated on, and the flood fill that evaluates only what it needs.

A `Lattice` is a cubic grid of step h whose lines x = 0 and y = 0 are grid lines, so the
design's central column (the z axis, x = y = 0, the axis of its three-fold symmetry) is a
column of grid points. `flood_fill` evaluates a field at seed points and then, round by
round, at every not yet evaluated 6-neighbour of a point inside the set, until no point
inside has an unevaluated neighbour: it evaluates the connected components that contain a
seed and the one-point shell around them, nothing else. Two points are connected when a
chain of inside points joins them, each a grid step from the next along x, y or z (face
neighbours): the component of a point is what the flood fill from it reaches.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.volume.field import FieldValues

Array = NDArray[np.float64]
Field = Callable[[Array], FieldValues]

#: States of a lattice point during the flood fill.
UNKNOWN, INSIDE, OUTSIDE, BORDER = 0, 1, 2, 3


@dataclass(frozen=True)
class Lattice:
    """Grid points origin + (i, j, k) h, 0 <= (i, j, k) < shape; origin [m], step h [m].

    Its outermost layer is a border that is never evaluated and counts as outside, so that
    every point evaluated has its six neighbours in the arrays."""

    origin: Array
    step: float
    shape: tuple[int, int, int]
    mirror: bool = False  # closed under y -> -y, and the field is symmetric under it

    def canonical(self, flat: NDArray[np.int64]) -> NDArray[np.int64]:
        """Each point's representative under the mirror: itself, or its image if that has
        the larger y (the points themselves without a mirror)."""
        if not self.mirror:
            return flat
        sz = self.shape[2]
        j = (flat // sz) % self.shape[1]
        image = flat + (self.shape[1] - 1 - 2 * j) * sz
        return np.maximum(flat, image)

    @classmethod
    def covering(cls, lower: Array, upper: Array, step: float, z_anchor: float = 0.0,
                 mirror: bool = False) -> Lattice:
        """The least lattice of step h with x = 0, y = 0 and z = z_anchor on grid lines whose
        interior covers the box [lower, upper] [m]; with `mirror`, closed under y -> -y."""
        anchor = np.array([0.0, 0.0, z_anchor])
        lo = np.floor((np.asarray(lower) - anchor) / step) - 1
        hi = np.ceil((np.asarray(upper) - anchor) / step) + 1
        if mirror:
            lo[1] = -max(-lo[1], hi[1])
            hi[1] = -lo[1]
        shape = tuple(int(n) for n in hi - lo + 1)
        return cls(lo * step + anchor, step, shape, mirror)  # type: ignore[arg-type]

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    def index_of(self, positions: Array) -> NDArray[np.int64]:
        """The nearest grid point (M, 3) of positions (M, 3) [m]."""
        return np.rint((np.asarray(positions) - self.origin) / self.step).astype(np.int64)

    def positions(self, flat: NDArray[np.int64]) -> Array:
        """Positions (M, 3) [m] of grid points given by flat indices."""
        ijk = np.stack(np.unravel_index(flat, self.shape), axis=-1)
        return self.origin + ijk * self.step

    def column(self) -> NDArray[np.int64]:
        """Flat indices of the central column's interior grid points, x = y = 0."""
        i, j = (int(v) for v in self.index_of(np.zeros((1, 3)))[0, :2])
        k = np.arange(1, self.shape[2] - 1)
        return np.ravel_multi_index((np.full_like(k, i), np.full_like(k, j), k), self.shape)


@dataclass(frozen=True)
class Evaluated:
    """What a pass learnt, per grid point (flat, lattice.size): its state, and where it was
    evaluated its f and code; `inside` lists the inside points (sorted flat indices);
    `shell` (E,) the evaluated points outside the set (sorted flat indices) and `margins`
    (E, K) the field's scaled margins there, which the boundary's locator reads at the
    outside ends of its edges (`margins_at`). Only the outside points' are kept: they are the
    set's surface, a few per boundary edge, where the inside points are its volume.

    The per-point arrays are allocated as zeros, which the operating system provides lazily:
    a pass touches the pages of the points it evaluates, not the whole lattice."""

    lattice: Lattice
    state: NDArray[np.int8]
    f: NDArray[np.float32]
    code: NDArray[np.int8]
    inside: NDArray[np.int64]
    shell: NDArray[np.int64]
    margins: NDArray[np.float32]

    def margins_at(self, flat: NDArray[np.int64]) -> Array:
        """The scaled margins (M, K) at evaluated outside points (flat indices)."""
        at = np.searchsorted(self.shell, flat)
        return self.margins[at].astype(np.float64)

    def ijk(self, flat: NDArray[np.int64] | None = None) -> NDArray[np.int64]:
        """Grid indices (M, 3) of flat indices (default: the inside points)."""
        flat = self.inside if flat is None else flat
        return np.stack(np.unravel_index(flat, self.lattice.shape), axis=-1)

    def components(self) -> list[NDArray[np.int64]]:
        """The inside points split into components (face neighbours), as flat indices."""
        from scipy import ndimage

        if self.inside.size == 0:
            return []
        ijk = self.ijk()
        lo = ijk.min(axis=0)
        grid = np.zeros(tuple(ijk.max(axis=0) - lo + 1), bool)
        grid[tuple((ijk - lo).T)] = True
        labels, n = ndimage.label(grid)
        of = labels[tuple((ijk - lo).T)]
        order = np.argsort(of, kind="stable")
        cuts = np.searchsorted(of[order], np.arange(1, n + 2))
        return [self.inside[np.sort(order[a:b])] for a, b in itertools.pairwise(cuts)]


def empty_arrays(lattice: Lattice) -> tuple[NDArray[np.int8], NDArray[np.float32],
                                             NDArray[np.int8]]:
    """State (the border marked, the rest UNKNOWN), f and code arrays for a lattice."""
    state = np.zeros(lattice.size, np.int8)
    grid = state.reshape(lattice.shape)
    for axis in range(3):
        index: list[slice | int] = [slice(None)] * 3
        for end in (0, -1):
            index[axis] = end
            grid[tuple(index)] = BORDER
    return state, np.zeros(lattice.size, np.float32), np.zeros(lattice.size, np.int8)


def evaluate_once(field: Field, lattice: Lattice, flat: NDArray[np.int64]) -> FieldValues:
    """The field at grid points, each mirror pair evaluated once when the lattice has one."""
    if not lattice.mirror:
        return field(lattice.positions(flat))
    keys, inverse = np.unique(lattice.canonical(flat), return_inverse=True)
    values = field(lattice.positions(keys))
    return FieldValues(values.f[inverse], values.code[inverse], values.all_margins()[inverse])


def shell_margins(flats: list[NDArray[np.int64]], margins: list[NDArray[np.float32]]
                  ) -> tuple[NDArray[np.int64], NDArray[np.float32]]:
    """The outside points of a pass's rounds, sorted, and their margins (E, K)."""
    if not flats:
        return np.empty(0, np.int64), np.empty((0, 1), np.float32)
    flat = np.concatenate(flats)
    order = np.argsort(flat, kind="stable")
    return flat[order], np.concatenate(margins)[order]


def outside_margins(flat: NDArray[np.int64], values: FieldValues
                    ) -> tuple[NDArray[np.int64], NDArray[np.float32]]:
    """The outside points among `flat` and their margins as float32 (the locator's
    interpolation needs a few digits, not sixteen)."""
    out = values.f < 0.0
    return flat[out], values.all_margins()[out].astype(np.float32)


def _neighbour_offsets(shape: tuple[int, int, int]) -> NDArray[np.int64]:
    sy, sz = shape[1] * shape[2], shape[2]
    return np.array([sy, -sy, sz, -sz, 1, -1], dtype=np.int64)


def flood_fill(field: Field, lattice: Lattice, seeds: NDArray[np.int64] | None = None
               ) -> Evaluated:
    """Evaluate `field` at the seeds (flat indices; default the central column) and flood
    the set from those inside.

    Each round is one batched call of the field on every new neighbour, so a round costs
    what the points in it cost and the number of rounds is about the set's width in steps.
    """
    state, f, code = empty_arrays(lattice)
    offsets = _neighbour_offsets(lattice.shape)
    seeds = lattice.column() if seeds is None else seeds
    todo = np.unique(seeds[state[seeds] == UNKNOWN])
    found = []
    shell: list[NDArray[np.int64]] = []
    shell_m: list[NDArray[np.float32]] = []
    while todo.size:
        values = evaluate_once(field, lattice, todo)
        out, margins = outside_margins(todo, values)
        shell.append(out)
        shell_m.append(margins)
        inside = values.f >= 0.0
        state[todo] = np.where(inside, INSIDE, OUTSIDE)
        f[todo] = values.f
        code[todo] = values.code
        found.append(todo[inside])
        near = (found[-1][:, None] + offsets).ravel()
        todo = np.unique(near[state[near] == UNKNOWN])
    inside_all = np.sort(np.concatenate(found)) if found else np.empty(0, np.int64)
    return Evaluated(lattice, state, f, code, inside_all, *shell_margins(shell, shell_m))
