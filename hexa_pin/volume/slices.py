"""The usable set on planes z = const, with the constraint that fails at each point: what
`hexa-pin workspace --plot` draws."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.indices.settings import IndexSettings
from hexa_pin.volume.field import UsableField
from hexa_pin.volume.volumes import design_bounds

Array = NDArray[np.float64]

#: Points per axis of each plane by default.
SLICE_GRID = 81
#: Planes drawn by default.
SLICE_COUNT = 6
#: Positions (points x planes x orientations) a set of slices may take: ~6 s on the kernel.
MAX_SLICE_POSES = 5_000_000


@dataclass(frozen=True)
class Slices:
    """The usable set on planes: z (P,) [m], x (n,), y (n,) [m]; code (P, n, n), indexed
    [plane, ix, iy]: -1 where usable, else the index into `names` of the constraint that
    fails there (the most violated, each scaled by its limit; reach where a leg cannot
    reach); f (P, n, n) the least scaled margin."""

    design: Design
    z: Array
    x: Array
    y: Array
    code: NDArray[np.int8]
    f: Array
    names: tuple[str, ...]
    orientations: int = 1
    max_tilt_deg: float = 0.0

    def usable_fraction(self) -> Array:
        """The share of each plane's points that are usable (P,)."""
        return np.mean(self.code < 0, axis=(1, 2))


def default_planes(lower: Array, upper: Array, z_range: tuple[float, float] | None,
                   count: int = SLICE_COUNT) -> Array:
    """`count` planes evenly inside the usable set's z range (or the design box's)."""
    lo, hi = z_range if z_range is not None else (max(float(lower[2]), 0.0), float(upper[2]))
    return np.linspace(lo, hi, count + 2)[1:-1]


def usable_slices(design: Design, settings: IndexSettings, planes: Array,
                  n: int = SLICE_GRID) -> Slices:
    """The usable set and the failing constraints on n × n points of each plane z in
    `planes` [m], over the x-y extent of the design's box (`design_bounds`)."""
    planes = np.asarray(planes, float).ravel()
    poses = n * n * planes.size * settings.orientations
    if poses > MAX_SLICE_POSES:
        raise InvalidInputError(
            f"{planes.size} planes of {n}x{n} points with {settings.orientations} "
            f"orientation(s) is {poses} poses, over the cap of {MAX_SLICE_POSES}"
        )
    lower, upper = design_bounds(design, settings)
    x, y = np.linspace(lower[0], upper[0], n), np.linspace(lower[1], upper[1], n)
    xs, ys, zs = np.meshgrid(x, y, planes, indexing="ij")
    field = UsableField(Geometry.of(design), settings)
    values = field(np.stack([xs, ys, zs], axis=-1).reshape(-1, 3))
    shape = (n, n, planes.size)
    code = np.where(values.f >= 0.0, -1, values.code).reshape(shape).transpose(2, 0, 1)
    f = values.f.reshape(shape).transpose(2, 0, 1)
    return Slices(design, planes, x, y, code.astype(np.int8), f, field.names,
                  settings.orientations, settings.max_tilt_deg)
