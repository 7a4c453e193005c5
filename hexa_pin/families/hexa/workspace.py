"""Workspaces: sets of platform poses over which the global indices are averaged.

The paper's workspace (section 5) is a cube of side 0.1 m centred on the axis, from
z = 0.25 to 0.35 m, at identity orientation. The grid size and orientation set are open in
the paper; both are parameters here. Grids include the faces (`numpy.linspace` per axis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.kinematics import check_positions, check_rotations
from hexa_pin.families.hexa.paper import PAPER_BOX
from hexa_pin.io.budget import most_items

Array = NDArray[np.float64]

#: Default grid points per axis, from the convergence study in tools/README.md
#: (`python tools/grid_convergence.py`). The grid mean converges as 1/n (the faces weigh as
#: much as the interior); at n = 9 the paper's designs are within 3.1e-3 (η_J) and 2.1e-4
#: (η_M) of their n = 21 values, about a tenth of the spread of the paper's front, while
#: n = 11 would cost 1.8× more in the optimiser's inner loop.
DEFAULT_GRID = 9

#: Poses per design beyond which a workspace is refused: the evaluation holds about
#: `BYTES_PER_POSE` of intermediates per pose, and this cap keeps one design within half of
#: the memory budget (`hexa_pin.io.budget`; the other half for the optimiser around it).
BYTES_PER_POSE = 8_000
MAX_POSES = most_items(BYTES_PER_POSE, share=0.5)


#: A workspace box's corners lie within this of the base centre [m]: a design's lengths are
#: at most `hexa_pin.families.hexa.design.MAX_LENGTH`; beyond, the grid's steps overflow (1e308).
MAX_BOX_M = 100.0


def check_tilts(max_tilt_deg: float, steps: int) -> None:
    """A tilt in [0, 90) deg and its steps per axis: >= 1, and >= 2 for a tilt > 0 (one step
    is the untilted pose alone, which a tilt given would silently not mean)."""
    if not 0.0 <= max_tilt_deg < 90.0:  # NaN fails too
        raise InvalidInputError(f"max tilt={max_tilt_deg} deg is outside [0, 90) deg")
    if steps < 1 or (max_tilt_deg > 0.0 and steps < 2):
        least = 2 if max_tilt_deg > 0.0 else 1
        raise InvalidInputError(
            f"tilt steps={steps} must be >= {least} for a tilt of {max_tilt_deg:g} deg"
        )


def tilt_set(max_tilt_deg: float, steps: int) -> Array:
    """Rotations R = Ry(b) Rx(a) for a, b on a `steps` grid in [-max, max] (both axes)."""
    check_tilts(max_tilt_deg, steps)
    angles = np.deg2rad(np.linspace(-max_tilt_deg, max_tilt_deg, steps)) if steps > 1 else [0.0]
    out = []
    for b in angles:
        for a in angles:
            ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
            rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
            ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
            out.append(ry @ rx)
    return np.array(out)


def orientation_count(max_tilt_deg: float, steps: int) -> int:
    """Platform orientations per position: the tilt grid's, or identity alone without tilt."""
    check_tilts(max_tilt_deg, steps)
    return steps**2 if max_tilt_deg > 0.0 else 1


def worst_over_note(orientations: int, max_tilt_deg: float) -> str:
    """How a map over tilted poses reads, for its labels: "" at identity orientation alone."""
    if orientations <= 1:
        return ""
    return f", worst over {orientations} orientations (tilts up to {max_tilt_deg:g} deg)"


def check_box(lower: ArrayLike, upper: ArrayLike) -> tuple[Array, Array]:
    """A box's corners as two finite 3-vectors [m] with lower <= upper, or one line why not."""
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    if lo.shape != (3,) or hi.shape != (3,):
        raise InvalidInputError(
            f"box lower={np.ravel(lo).tolist()} upper={np.ravel(hi).tolist()}: "
            "need three coordinates [m] each"
        )
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo <= hi)):
        raise InvalidInputError(
            f"box lower={lo.tolist()} upper={hi.tolist()}: need finite lower <= upper [m]"
        )
    if np.any(np.abs(lo) > MAX_BOX_M) or np.any(np.abs(hi) > MAX_BOX_M):
        raise InvalidInputError(
            f"box lower={lo.tolist()} upper={hi.tolist()}: corners must lie within "
            f"[-{MAX_BOX_M:g}, {MAX_BOX_M:g}] m")
    return lo, hi


@dataclass(frozen=True)
class Workspace:
    """A set of platform poses over which global indices are averaged (eqs. 53, 60).

    Fields:
        positions: (N, 3) platform centres in base axes [m].
        rotations: (N, 3, 3) orientations, or None for the identity at every pose.
        grid: points per axis when the poses are a grid (for reports); description: text.

    Build with `Workspace.paper_cube(n)` (the paper's 0.1 m cube, n points per axis) or
    `Workspace.box(lower, upper, n)`, both optionally with tilts.

    Raises:
        InvalidInputError: poses of the wrong shape, not finite, or not rotations.
    """

    positions: Array
    rotations: Array | None = None
    grid: tuple[int, ...] = ()
    description: str = ""

    def __post_init__(self) -> None:
        pos = check_positions(self.positions).reshape(-1, 3)
        object.__setattr__(self, "positions", pos)
        if self.rotations is not None:
            rot = check_rotations(self.rotations, ()).reshape(-1, 3, 3)
            if rot.shape[0] != pos.shape[0]:
                raise InvalidInputError(
                    f"{rot.shape[0]} rotations for {pos.shape[0]} positions; need one each"
                )
            object.__setattr__(self, "rotations", rot)
        if pos.shape[0] == 0:
            raise InvalidInputError("a workspace needs at least one pose")
        if pos.shape[0] > MAX_POSES:
            raise InvalidInputError(
                f"workspace of {pos.shape[0]} poses exceeds the cap of {MAX_POSES} "
                f"(~{MAX_POSES * BYTES_PER_POSE / 2**30:.1f} GiB); use a coarser grid"
            )

    @property
    def size(self) -> int:
        return int(self.positions.shape[0])

    @property
    def bounds(self) -> tuple[Array, Array]:
        """The least box holding every position: its lower and upper corners [m]."""
        return self.positions.min(axis=0), self.positions.max(axis=0)

    @classmethod
    def box(
        cls,
        lower: ArrayLike,
        upper: ArrayLike,
        n: int | tuple[int, int, int],
        max_tilt_deg: float = 0.0,
        tilt_steps: int = 1,
    ) -> Workspace:
        """An n×n×n grid (faces included) of the box [lower, upper], times a tilt set."""
        counts = (n, n, n) if isinstance(n, int) else tuple(n)
        if len(counts) != 3 or any(int(c) < 1 for c in counts):
            raise InvalidInputError(f"grid={n!r}: need one or three integers >= 1")
        # Python integers: numpy's int64 product of three large counts wraps around
        total = math.prod(int(c) for c in counts) * orientation_count(max_tilt_deg, tilt_steps)
        if total > MAX_POSES:
            orientations = orientation_count(max_tilt_deg, tilt_steps)
            positions = math.prod(int(c) for c in counts)
            advice = (f"use at most {int((MAX_POSES / positions) ** 0.5)} tilt steps"
                      if orientations > 1 and positions <= MAX_POSES else
                      f"use at most {int((MAX_POSES / orientations) ** (1 / 3))} points per axis")
            raise InvalidInputError(
                f"grid={counts} with {orientations} orientation(s) is {total} poses, over "
                f"the cap of {MAX_POSES} (~{MAX_POSES * BYTES_PER_POSE / 2**30:.1f} GiB per "
                f"design, half of hexa_pin.io.budget's); {advice}"
            )
        lo, hi = check_box(lower, upper)
        axes = [np.linspace(lo[k], hi[k], int(counts[k])) for k in range(3)]
        if any(c == 1 for c in counts):
            axes = [
                a if c > 1 else np.array([(lo[k] + hi[k]) / 2])
                for k, (a, c) in enumerate(zip(axes, counts, strict=True))
            ]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        return cls.tilted(grid, max_tilt_deg, tilt_steps, tuple(int(c) for c in counts), "box")

    @classmethod
    def tilted(
        cls,
        positions: ArrayLike,
        max_tilt_deg: float = 0.0,
        tilt_steps: int = 1,
        grid: tuple[int, ...] = (),
        description: str = "",
    ) -> Workspace:
        """Every position (N, 3) at every orientation of the tilt set, position-major
        (N × R poses); the positions alone, at identity orientation, without tilt."""
        pos = np.asarray(positions, dtype=float).reshape(-1, 3)
        if max_tilt_deg <= 0.0:
            return cls(pos, None, grid, description)
        rots = tilt_set(max_tilt_deg, tilt_steps)
        return cls(np.repeat(pos, len(rots), axis=0), np.tile(rots, (len(pos), 1, 1)),
                   (*grid, len(rots)) if grid else (),
                   f"{description} with tilts" if description else "")

    @classmethod
    def paper_cube(
        cls, n: int = DEFAULT_GRID, max_tilt_deg: float = 0.0, tilt_steps: int = 1
    ) -> Workspace:
        """The paper's cube: side 0.1 m, z from 0.25 to 0.35 m, n points per axis."""
        ws = cls.box(*PAPER_BOX, n, max_tilt_deg, tilt_steps)
        return cls(ws.positions, ws.rotations, ws.grid, f"paper cube, {n}^3 grid")
