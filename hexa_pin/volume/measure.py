"""Measuring a set given by a field: the column, a coarse locating pass, the fine pass.

1. **Column.** The central column (x = y = 0) is evaluated at `COLUMN_POINTS` heights over
   the design's box. The middle of its longest inside run anchors the grids' z lines, so the
   run cannot fall between grid points; no inside run, no central component.
2. **Locate.** A flood fill from the column (`hexa_pin.volume.lattice`) at a coarse step —
   the run's length over `LOCATE_STEPS`, within [box / LOCATE_FINEST, box / LOCATE_COARSEST]
   — finds the central components' extent.
3. **Fine.** A flood fill from the column at step h (given, or that extent's widest side over
   `steps`) over the located box widened by two coarse steps; while the set reaches the
   box's edge (joined to more through something thinner than the coarse step), again over a
   box twice as wide, at a step for the extent seen. Then the boundary is located between
   its grid points (`hexa_pin.volume.surface`) and each component's volume measured.
4. **Scan** (optional). Every point of a lattice `steps` (at least `SCAN_STEPS`) steps
   across the design's box is evaluated, and the components found there that the fine pass
   did not reach are reported with their volumes at the scan's step. A component with no
   scan point inside it, thinner than the scan's step, is not seen.

The central components are those connected to the column (face neighbours on the grid).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.volume.error import volume_error
from hexa_pin.volume.field import FieldValues
from hexa_pin.volume.lattice import (
    INSIDE,
    OUTSIDE,
    UNKNOWN,
    Evaluated,
    Field,
    Lattice,
    empty_arrays,
    evaluate_once,
    flood_fill,
    outside_margins,
)
from hexa_pin.volume.surface import REFINE_STEPS, Surface, boundary_surface

Array = NDArray[np.float64]

#: Heights at which the central column is first evaluated.
COLUMN_POINTS = 257
#: The locating pass's step: the column's inside run over LOCATE_STEPS, kept between the
#: design box's widest side over LOCATE_FINEST and over LOCATE_COARSEST.
LOCATE_STEPS = 6
LOCATE_FINEST = 64
LOCATE_COARSEST = 16
#: The fewest steps across the design's box of the scan for components off the column
#: (~14 000 points; the unreachable ~60 % cost only the numpy reach screen); it takes the
#: fine pass's `steps` when more: at 24 the necked pieces of design 60 tangential/plus came
#: out 20 % short of the Monte-Carlo estimate, at 48 inside its interval (tools/README.md).
SCAN_STEPS = 24
#: Grid points the fine lattice may have (about 6 bytes each: state, code, f as float32):
#: 20 million is ~120 MB. The outside points evaluated also keep their margins (4 bytes per
#: constraint and an 8-byte index each): the set's shell, a few per boundary edge.
MAX_LATTICE_POINTS = 20_000_000
#: Field evaluations (positions x orientations) a fine pass may need, estimated from the
#: locating pass before it starts: 20 million poses are ~25 s on the compiled kernel.
MAX_POSES = 20_000_000


@dataclass(frozen=True)
class Plan:
    """How finely to measure: `steps` across the set's widest extent, or a `resolution`
    [m]; `refine_steps` evaluations per boundary edge; `scan` for components off the column;
    `mirror` when the field is symmetric under y -> -y (each mirror pair evaluated once);
    `error` for each central volume's error bound (`hexa_pin.volume.error`)."""

    steps: int
    resolution: float | None = None
    refine_steps: int = REFINE_STEPS
    scan: bool = True
    mirror: bool = False
    error: bool = True


@dataclass(frozen=True)
class Measured:
    """One set measured.

    surface: the central components' refined boundary; central_volumes [m³]: each one's
    volume; other_volumes [m³]: those of the components off the column (at the scan's step;
    empty without a scan); fine: the fine pass (None if the column has no inside point);
    column_codes: the deciding constraint at each column height; evaluations: field
    evaluations spent (positions; each costs one pose per orientation); central_errors
    [m³]: each central volume's error bound (empty without `Plan.error`)."""

    surface: Surface
    central_volumes: tuple[float, ...]
    other_volumes: tuple[float, ...]
    fine: Evaluated | None
    column_codes: NDArray[np.int8]
    evaluations: int
    central_errors: tuple[float, ...] = ()

    @property
    def volume(self) -> float:
        return float(sum(self.central_volumes))

    @property
    def error(self) -> float:
        """The error bound [m³] of `volume` (`hexa_pin.volume.error`; 0 if not asked for)."""
        return float(sum(self.central_errors))

    @property
    def step(self) -> float | None:
        return None if self.fine is None else self.fine.lattice.step


def measure(field: Field, names: tuple[str, ...], lower: Array, upper: Array, plan: Plan,
            orientations: int = 1) -> Measured:
    """Measure the set {f >= 0} of `field` within the box [lower, upper] [m] (see module).

    Raises InvalidInputError if the fine pass would exceed MAX_LATTICE_POINTS or MAX_POSES
    (naming what would fit); a set with no inside point is not an error."""
    field = _Counted(field)
    heights = np.linspace(lower[2], upper[2], COLUMN_POINTS)
    column = field(np.column_stack([np.zeros((COLUMN_POINTS, 2)), heights]))
    runs = _runs(column.f >= 0.0)
    if not runs:
        empty = Surface(np.empty((0, 3)), np.empty((0, 3), np.int64), np.empty(0, np.int8), names)
        others = _other_volumes(field, names, lower, upper, None, plan)
        return Measured(empty, (), others, None, column.code, field.count, ())
    longest = max(runs, key=len)
    anchor = float(np.mean(heights[[longest.start, longest.stop - 1]]))
    width = float(np.max(upper - lower))
    length = heights[1] - heights[0] + heights[longest.stop - 1] - heights[longest.start]
    coarse = float(np.clip(length / LOCATE_STEPS, width / LOCATE_FINEST, width / LOCATE_COARSEST))
    located = flood_fill(field, _lattice(lower, upper, coarse, anchor, plan))
    lo, hi = _extent(located)
    step = plan.resolution or float(np.max(hi - lo)) / plan.steps
    lo, hi = np.maximum(lo - 2 * coarse, lower), np.minimum(hi + 2 * coarse, upper)
    inside = len(located.inside)
    while True:
        _check_cost(step, lo, hi, coarse, inside, orientations)
        fine = flood_fill(field, _lattice(lo, hi, step, anchor, plan))
        if not (_reaches_edge(fine) and np.any((lo > lower) | (hi < upper))):
            break
        # joined beyond the box through something thinner than the coarse step: a box
        # twice as wide, and a step for the extent seen so far
        seen_lo, seen_hi = _extent(fine)
        step = plan.resolution or max(step, float(np.max(seen_hi - seen_lo)) / plan.steps)
        half = (hi - lo) / 2.0
        lo, hi = np.maximum(lo - half, lower), np.minimum(hi + half, upper)
    members = fine.components()
    parts = [boundary_surface(fine, part, field, names, plan.refine_steps) for part in members]
    errors = tuple(volume_error(fine, m, p, field, names, plan.refine_steps)
                   for m, p in zip(members, parts, strict=True)) if plan.error else ()
    others = _other_volumes(field, names, lower, upper, fine, plan)
    return Measured(_join(parts), tuple(p.volume for p in parts), others, fine, column.code,
                    field.count, errors)


class _Counted:
    """A field that counts the positions it evaluates."""

    def __init__(self, field: Field) -> None:
        self.field = field
        self.count = 0

    def __call__(self, positions: Array) -> FieldValues:
        self.count += len(positions)
        return self.field(positions)


def _lattice(lower: Array, upper: Array, step: float, anchor: float, plan: Plan) -> Lattice:
    return Lattice.covering(lower, upper, step, anchor, plan.mirror)


def _other_volumes(field: Field, names: tuple[str, ...], lower: Array, upper: Array,
                   fine: Evaluated | None, plan: Plan) -> tuple[float, ...]:
    """Volumes [m³] of the scan's components that hold no point of the fine pass's set."""
    if not plan.scan:
        return ()
    steps = max(SCAN_STEPS, plan.steps)
    scan = _scan(field, _lattice(lower, upper, float(np.max(upper - lower)) / steps, 0.0, plan))
    parts = scan.components()
    if fine is not None:  # drop the components that the fine pass measured
        measured = []
        for part in parts:
            near = fine.lattice.index_of(scan.lattice.positions(part))
            ok = np.all((near >= 0) & (near < fine.lattice.shape), axis=1)
            flat = np.ravel_multi_index(near[ok].T, fine.lattice.shape)
            measured.append(bool(np.any(fine.state[flat] == INSIDE)))
        parts = [p for p, m in zip(parts, measured, strict=True) if not m]
    return tuple(boundary_surface(scan, p, field, names, 1).volume for p in parts)


def _extent(ev: Evaluated) -> tuple[Array, Array]:
    """The least box [m] holding a pass's inside points, widened by half a step each way."""
    ijk = ev.ijk()
    lat = ev.lattice
    return (lat.origin + (ijk.min(axis=0) - 0.5) * lat.step,
            lat.origin + (ijk.max(axis=0) + 0.5) * lat.step)


def _runs(inside: NDArray[np.bool_]) -> list[range]:
    """Maximal runs of True, as index ranges."""
    edges = np.diff(np.concatenate([[0], inside.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [range(int(a), int(b)) for a, b in zip(starts, ends, strict=True)]


def _scan(field: Field, lattice: Lattice) -> Evaluated:
    """Every interior point of the lattice evaluated."""
    state, f, code = empty_arrays(lattice)
    idx = np.flatnonzero(state == UNKNOWN)
    values = evaluate_once(field, lattice, idx)
    state[idx] = np.where(values.f >= 0.0, INSIDE, OUTSIDE)
    f[idx], code[idx] = values.f, values.code
    return Evaluated(lattice, state, f, code, idx[values.f >= 0.0],
                     *outside_margins(idx, values))


def _reaches_edge(ev: Evaluated) -> bool:
    """Whether an inside point lies next to the lattice's border."""
    ijk = ev.ijk()
    return bool(np.any(ijk <= 1) or np.any(ijk >= np.array(ev.lattice.shape) - 2))


def _check_cost(step: float, lo: Array, hi: Array, coarse: float, coarse_inside: int,
                orientations: int) -> None:
    """Refuse a fine pass over the caps, before anything is allocated."""
    points = float(np.prod(np.ceil((hi - lo) / step) + 3))
    if points > MAX_LATTICE_POINTS:
        least = float(np.max(hi - lo)) / (MAX_LATTICE_POINTS ** (1 / 3) - 3)
        raise InvalidInputError(
            f"resolution {step:.3g} m needs a grid of {points:.3g} points over the box "
            f"{np.round(lo, 3).tolist()}..{np.round(hi, 3).tolist()} m, over the cap of "
            f"{MAX_LATTICE_POINTS:g}; use --resolution >= {least:.2g} m, or fewer --steps"
        )
    # the fine pass evaluates the inside and a shell: the coarse inside count, scaled
    poses = (coarse_inside + 1) * (coarse / step) ** 3 * 1.5 * orientations
    if poses > MAX_POSES:
        raise InvalidInputError(
            f"resolution {step:.3g} m with {orientations} orientation(s) needs about "
            f"{poses:.3g} poses, over the cap of {MAX_POSES:g}; use a coarser resolution "
            "or fewer tilt steps"
        )


def _join(parts: list[Surface]) -> Surface:
    """Surfaces as one mesh."""
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts])
    return Surface(
        np.vstack([p.vertices for p in parts]),
        np.vstack([p.faces + o for p, o in zip(parts, offsets, strict=False)]),
        np.concatenate([p.code for p in parts]),
        parts[0].names,
        sum(p.locator_slack for p in parts),
    )
