"""A reference for the workspace volume that shares nothing with `hexa_pin.volume`'s estimator
but the constraint margins: an adaptive count of cells.

Cells of side h tile a box, the central column x = y = 0 a line of their centres. Each cell
counts as in the set when its centre is (f >= 0); the central set is the face-connected
components holding a column cell. Then, `levels` times, every cell whose state (central or
not) differs from a face neighbour's is split in eight and its children's centres classified
the same way; the other cells keep their state. The volume is the central cells' count times
their volume at the finest level. No surface, no interpolation, no locator: a cell is in or
out by its centre alone, whose error on a smooth boundary averages out to O(h²) of the area
(the counts at each level are kept, to show the convergence). A piece thinner than the first
cells that no centre falls in is not seen.

`reference_volume` first locates the central set over a whole box at a coarse step, then
counts over that set's extent, widened until the set does not touch the counting box.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
Inside = Callable[[Array], NDArray[np.bool_]]

#: Positions per call of the classifier (bounds its temporaries).
CHUNK = 200_000
#: Steps across the whole box of the locating pass.
LOCATE_STEPS = 48
#: Cells across the located extent at the first level of the count, and levels of splitting:
#: the finest cells are 1/256 of the extent (a few mm on the designs measured).
COUNT_STEPS = 64
COUNT_LEVELS = 2
#: Times the counting box may be widened when the central set touches its faces.
MAX_WIDENINGS = 3


@dataclass(frozen=True)
class CellCount:
    """A cell count: volumes [m³] at each level (the first cells, then each split; the
    last is the answer), the finest cells' side `step` [m], classified `evaluations`, the
    counting box [m], whether the central set touched that box's faces, and the least box
    [m] holding its finest cells (None when empty)."""

    volumes: tuple[float, ...]
    step: float
    evaluations: int
    lower: Array
    upper: Array
    touches_box: bool
    extent: tuple[Array, Array] | None

    @property
    def volume(self) -> float:
        return self.volumes[-1]


def classify(inside: Inside, positions: Array) -> NDArray[np.bool_]:
    """`inside` over positions (M, 3) [m], CHUNK at a time."""
    out = np.empty(len(positions), bool)
    for i in range(0, len(positions), CHUNK):
        out[i : i + CHUNK] = inside(positions[i : i + CHUNK])
    return out


def cell_count(inside: Inside, lower: Array, upper: Array, steps: int = COUNT_STEPS,
               levels: int = COUNT_LEVELS) -> CellCount:
    """The central set's volume [m³] within the box [lower, upper] [m] by an adaptive count
    of cells (module docstring), `steps` cells across the box's widest side at first."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    h = float(np.max(upper - lower)) / steps
    first = np.array([math.ceil(lower[0] / h), math.ceil(lower[1] / h), 0.0])
    first = first * h
    first[2] = lower[2] + h / 2.0
    last = np.array([math.floor(upper[0] / h) * h, math.floor(upper[1] / h) * h, upper[2]])
    shape = tuple(int(n) for n in np.floor((last - first) / h + 1e-9) + 1)
    edge = first - h / 2.0  # the cells' lower corner

    def centres(flat: NDArray[np.int64], size: float, grid: tuple[int, ...]) -> Array:
        ijk = np.stack(np.unravel_index(flat, grid), axis=-1)
        return edge + (ijk + 0.5) * size

    state = classify(inside, centres(np.arange(math.prod(shape)), h, shape)).reshape(shape)
    column = np.zeros(shape, bool)
    i0, j0 = (round(float(-first[k]) / h) for k in range(2))
    if 0 <= i0 < shape[0] and 0 <= j0 < shape[1]:
        column[i0, j0, :] = True
    central = _central(state, column)
    volumes, evaluations, size = [float(central.sum()) * h**3], math.prod(shape), h
    for _ in range(levels):
        split = _differs(central)
        central, state = (_twice(a) for a in (central, state))
        size /= 2.0
        todo = np.flatnonzero(_twice(split))
        state.flat[todo] = classify(inside, centres(todo, size, state.shape))
        evaluations += len(todo)
        central = _central(state, central & state)
        volumes.append(float(central.sum()) * size**3)
    touches = any(bool(np.any(np.take(central, end, axis=a))) for a in range(3) for end in (0, -1))
    ijk = np.argwhere(central)
    extent = None if ijk.size == 0 else (edge + ijk.min(axis=0) * size,
                                         edge + (ijk.max(axis=0) + 1) * size)
    return CellCount(tuple(volumes), size, evaluations, edge, edge + np.array(shape) * h,
                     touches, extent)


def reference_volume(inside: Inside, lower: Array, upper: Array, steps: int = COUNT_STEPS,
                     levels: int = COUNT_LEVELS) -> CellCount:
    """The central set's volume [m³] in the box [lower, upper] [m]: located by a count of
    LOCATE_STEPS across the box, then counted over its extent widened by two locating cells
    (and again, wider, while the set touches the counting box's faces)."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    located = cell_count(inside, lower, upper, LOCATE_STEPS, 0)
    coarse = float(np.max(upper - lower)) / LOCATE_STEPS
    if located.extent is None:
        return located
    lo, hi = located.extent
    lo, hi = np.maximum(lo - 2 * coarse, lower), np.minimum(hi + 2 * coarse, upper)
    for _ in range(MAX_WIDENINGS):
        count = cell_count(inside, lo, hi, steps, levels)
        if not count.touches_box or (np.all(lo <= lower) and np.all(hi >= upper)):
            break
        half = (hi - lo) / 2.0
        lo, hi = np.maximum(lo - half, lower), np.minimum(hi + half, upper)
    return count


def _central(state: NDArray[np.bool_], seed: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The face-connected components of `state` that hold a cell of `seed`."""
    from scipy import ndimage

    labels, _ = ndimage.label(state)
    keep = np.unique(labels[seed & state])
    keep = keep[keep > 0]
    return np.isin(labels, keep)


def _differs(mask: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Cells whose value differs from one of their face neighbours'."""
    out = np.zeros_like(mask)
    for axis in range(3):
        a = np.moveaxis(mask, axis, 0)
        o = np.moveaxis(out, axis, 0)
        d = a[1:] != a[:-1]
        o[1:] |= d
        o[:-1] |= d
    return out


def _twice(a: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Each cell as its eight children."""
    return np.repeat(np.repeat(np.repeat(a, 2, axis=0), 2, axis=1), 2, axis=2)
