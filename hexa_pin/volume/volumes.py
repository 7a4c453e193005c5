"""How much room a design has: its usable and reachable volumes, and the largest task box
and cylinder inside its usable set (`workspace_volume`)."""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.indices.settings import IndexSettings, settings_for
from hexa_pin.indices.symmetry import is_mirror_symmetric
from hexa_pin.io.budget import MEMORY_BUDGET_BYTES, check_memory, most_items, product
from hexa_pin.volume.field import ReachField, UsableField, orientations
from hexa_pin.volume.inscribed import Inscribed, largest_box, largest_cylinder
from hexa_pin.volume.measure import LOCATE_FINEST, SCAN_STEPS, Measured, Plan, measure
from hexa_pin.volume.surface import Bound, Surface

Array = NDArray[np.float64]

#: Steps across the usable set's widest extent by default: from the convergence table in
#: tools/README.md (`python tools/workspace_spread.py check`), against an independent
#: reference on a spread of designs (Table 2, random, the optimiser's fronts), tangential/
#: plus's necked sets apart: -0.13 % at worst, four times inside the 0.5 % promised (32 steps
#: give -0.41 %, too close to it).
DEFAULT_STEPS = 48
#: The optimiser's setting (`COARSE_STEPS` across, one falsi step per boundary edge, no scan
#: for components off the column, no reachable set): its error is in the same table.
COARSE_STEPS = 16
COARSE_REFINE_STEPS = 1
#: Orientations per position a measurement may take (11 tilt steps per axis): each one costs
#: a whole measurement's poses again, ~60 000 at the default steps, so 121 of them are about
#: 10 s on the compiled kernel.
MAX_ORIENTATIONS = 121
#: Centres tried for the largest box and cylinder before refining the best: grid points of
#: the usable set, every few along each axis when there are more.
MAX_CENTRES = 2000
#: Memory a point of the scan for components off the column holds per orientation [bytes]:
#: the scan evaluates them all in one call, whose reach screen holds several (M, T, 6)
#: float64 arrays (`hexa_pin.volume.field`). Measured ~280 B: the peak RSS of `hexa-pin
#: workspace --steps 96` and `--steps 160` on design 60 (no usable set: the scan is the
#: whole cost) less that of `--steps 24`, over the scan's points; rounded up.
SCAN_POINT_BYTES = 400
#: Memory a point of a fine grid holds [bytes]: its state, f and code (6 bytes), its flat
#: index and position while it is evaluated, with room for the surface's arrays.
LATTICE_POINT_BYTES = 64
#: Side ratios a box, and height/diameter a cylinder, may have: beyond 1:1000 the shape is
#: a plate or a needle, narrower than the grid step on any usable set.
MAX_ASPECT = 1000.0
#: The inscribed shapes `workspace_volume` can find.
INSCRIBED = ("box", "cylinder")


@dataclass(frozen=True)
class WorkspaceVolume:
    """How much room a design has (see `workspace_volume`). Lengths [m], volumes [m³].

    usable_volume: the components of the usable set connected to the central column;
    reachable_volume: the same for the reachable set; usable_volume_error /
    reachable_volume_error: their error bounds, from the measurement itself
    (`hexa_pin.volume.error`: the volume on the grid of twice the step, and the locator's
    brackets; 0 for an empty set or one not measured); components / component_volumes: those
    central components; other_volumes: components off the column (scan's step; empty
    without a scan); box_*: the largest box of side ratios `aspect` in the usable set
    (box_side its longest side); cylinder_*: the largest vertical cylinder of height/diameter
    `cylinder_aspect`; resolution / reachable_resolution: the fine grid steps; bounded_by:
    per constraint, its share of the usable set's surface, where and facing which way;
    reason: why the usable set is empty ("" if it is not); bounds: the design's box.
    """

    design: Design
    settings: IndexSettings
    usable_volume: float
    reachable_volume: float
    usable_volume_error: float
    reachable_volume_error: float
    component_volumes: tuple[float, ...]
    other_volumes: tuple[float, ...]
    box_side: float
    box_size: Array
    box_center: Array
    aspect: tuple[float, float, float]
    cylinder_radius: float
    cylinder_height: float
    cylinder_center: Array
    cylinder_aspect: float
    resolution: float | None
    reachable_resolution: float | None
    steps: int
    bounded_by: dict[str, Bound]
    reason: str
    bounds: tuple[Array, Array]
    evaluations: int
    surface: Surface = field(repr=False)

    @property
    def components(self) -> int:
        return len(self.component_volumes)

    def summary(self) -> dict[str, Any]:
        """Everything above but the surface, JSON-ready."""
        return {
            "gamma": list(self.design.gamma),
            "layout": self.design.layout,
            "mode": self.design.mode,
            "interference": self.settings.limits.interference,
            "max_tilt_deg": self.settings.max_tilt_deg,
            "orientations": self.settings.orientations,
            "usable_volume": self.usable_volume,
            "reachable_volume": self.reachable_volume,
            "usable_volume_error": self.usable_volume_error,
            "reachable_volume_error": self.reachable_volume_error,
            "components": self.components,
            "component_volumes": list(self.component_volumes),
            "other_components": len(self.other_volumes),
            "other_volumes": list(self.other_volumes),
            "box_side": self.box_side,
            "box_size": self.box_size.tolist(),
            "box_center": self.box_center.tolist(),
            "aspect": list(self.aspect),
            "cylinder_radius": self.cylinder_radius,
            "cylinder_height": self.cylinder_height,
            "cylinder_center": self.cylinder_center.tolist(),
            "cylinder_aspect": self.cylinder_aspect,
            "resolution": self.resolution,
            "reachable_resolution": self.reachable_resolution,
            "steps": self.steps,
            "bounded_by": {k: dataclasses.asdict(b) for k, b in self.bounded_by.items()},
            "reason": self.reason,
            "bounds": [b.tolist() for b in self.bounds],
            "evaluations": self.evaluations,
        }


def design_bounds(design: Design, settings: IndexSettings) -> tuple[Array, Array]:
    """A box [m] that holds every reachable platform position: per axis, the intersection of
    the boxes of the six balls |x + R p_i - B_i| <= l1 + l2 (no leg reaches farther than its
    arm and rod in a line), for each orientation R of the settings, and z from just below the
    base plane (the reachable set is cut there by z >= 0)."""
    rots = orientations(settings)
    rots = np.eye(3)[None] if rots is None else rots
    centres = design.base_points[None] - np.einsum("tij,kj->tki", rots, design.platform_points)
    reach = design.l1 + design.l2
    lower = np.max(centres - reach, axis=(0, 1))
    upper = np.min(centres + reach, axis=(0, 1))
    lower[2] = -float(np.max(upper - lower)) / LOCATE_FINEST
    return lower, upper


def _check_aspect(aspect: ArrayLike, cylinder_aspect: float) -> tuple[float, float, float]:
    a = np.asarray(aspect, float).ravel()
    if a.shape != (3,) or not np.all(np.isfinite(a)) or np.any(a <= 0.0) \
            or float(np.max(a)) > MAX_ASPECT * float(np.min(a)):
        raise InvalidInputError(f"aspect={np.ravel(aspect).tolist()}: need three side ratios > 0"
                                f" within 1:{MAX_ASPECT:g} of each other (--aspect)")
    if not (math.isfinite(cylinder_aspect)
            and 1.0 / MAX_ASPECT <= cylinder_aspect <= MAX_ASPECT):
        raise InvalidInputError(
            f"cylinder aspect={cylinder_aspect}: height/diameter must be in "
            f"[{1.0 / MAX_ASPECT:g}, {MAX_ASPECT:g}] (--cylinder-aspect)")
    return (float(a[0]), float(a[1]), float(a[2]))


def _check_resolution(resolution: float | None, steps: int, width: float) -> None:
    """A grid step in (0, width / 2] [m] (at least two steps across the design's box of
    widest side `width`), and an integer count of steps >= 2."""
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer):
        raise InvalidInputError(f"steps={steps!r} must be an integer >= 2")
    if steps < 2:
        raise InvalidInputError(f"steps={steps} must be >= 2")
    if resolution is None:
        return
    if isinstance(resolution, bool) or not isinstance(resolution, int | float | np.floating):
        raise InvalidInputError(f"resolution={resolution!r} must be a grid step [m]")
    if not 0.0 < resolution <= width / 2.0:  # NaN fails too
        raise InvalidInputError(
            f"resolution {resolution:g} m is outside (0, {width / 2.0:.4g}] m: at least two "
            "grid steps across the design's box; give a --resolution within it")


def _count(n: float) -> str:
    return f"{n:.3g}" if math.isfinite(n) else "more than 1e300"


def _check_budget(lower: Array, upper: Array, resolution: float | None, steps: int,
                  orientations: int, scan: bool) -> None:
    """Refuse, from the sizes alone, a measurement whose grids would exceed the memory
    budget (`hexa_pin.io.budget`): the scan of the design's box for components off the column
    (every one of its points evaluated at once), and a fine grid of the given resolution
    over the design's box. The fine passes check their own lattices again (`measure`)."""
    sides = [float(v) for v in upper - lower]
    width = max(sides)
    if resolution is not None:
        points = product([side / resolution + 5.0 for side in sides])
        least = width / (most_items(LATTICE_POINT_BYTES) ** (1 / 3) - 5.0)
        check_memory(points * LATTICE_POINT_BYTES,
                     f"resolution {resolution:g} m: a grid of {_count(points)} points over "
                     "the design's box", f"use --resolution >= {least:.2g} m")
    if scan:
        n = max(SCAN_STEPS, steps)
        points = product([side / (width / n) + 3.0 for side in sides])
        per_point = SCAN_POINT_BYTES * orientations
        shape = product([side / width for side in sides])  # the box's points over n**3
        most = max(SCAN_STEPS, int((most_items(per_point) / shape) ** (1 / 3)))
        while most > SCAN_STEPS and product(
                [side / (width / most) + 3.0 for side in sides]) * per_point > MEMORY_BUDGET_BYTES:
            most -= 1  # the estimate above ignores the +3; step down to the largest that fits
        check_memory(points * per_point,
                     f"steps {steps}: the scan for usable components off the column, "
                     f"{_count(points)} positions x {orientations} orientation(s),",
                     f"use --steps <= {most}" + (" or fewer --tilt-steps"
                                                 if orientations > 1 else ""))


def workspace_volume(
    design: Design,
    settings: IndexSettings | None = None,
    resolution: float | None = None,
    *,
    steps: int = DEFAULT_STEPS,
    aspect: ArrayLike = (1.0, 1.0, 1.0),
    cylinder_aspect: float = 1.0,
    scan: bool = True,
    reachable: bool = True,
    refine_steps: int | None = None,
    backend: str = "numba",
    inscribed: tuple[str, ...] = INSCRIBED,
    error: bool = True,
) -> WorkspaceVolume:
    """The usable and reachable workspace volumes of one design, and the largest task box
    and cylinder in its usable set.

    The usable set: platform positions where every constraint of `settings` holds — reach,
    the joint angles (eq. 62), the link clearances (eq. 63), the singularity limits
    1/k_J >= min and 1/k_M >= min (eq. 64) — at every orientation of the settings' tilt set
    (identity alone without tilts), with the platform centre on the platform's side of the
    base plane (z >= 0). The reachable set asks only that every leg reaches (eq. 13) and
    z >= 0. Only what is connected to the central column x = y = 0 is counted (components:
    face neighbours on the grid); components off it are reported apart.

    Method (hexa_pin.volume.measure): the sets are evaluated on grids by flood fill from the
    column, their boundary located between grid points along each grid edge that crosses it
    (regula falsi on the margin of the constraint failing at the edge's outside end), and the
    volume taken as that of the closed surface (marching cubes). The error bound: the volume
    again on the grid of twice the step, and what the locator left (hexa_pin.volume.error).

    Args:
        design: the design.
        settings: how it is scored (default `settings_for(design)`: every link pair checked
            for interference, the paper's limits, no tilt). Its workspace box and grid are not
            used.
        resolution: the fine grid step [m]; default: the usable set's widest extent over
            `steps` (the reachable set's over `steps` for that one).
        steps: grid steps across the widest extent when `resolution` is None (>= 2);
            DEFAULT_STEPS gives <= 0.5 % relative error on the designs of tools/README.md,
            COARSE_STEPS is the optimiser's.
        aspect: the box's side ratios x : y : z (default a cube); box_side is its longest.
        cylinder_aspect: the cylinder's height over its diameter (default 1).
        scan: also look for usable components off the column (a coarse scan of the box).
        reachable: also measure the reachable set (0.0 and None when not).
        refine_steps: field evaluations per boundary edge (default 3; 0: interpolation only).
        backend: "numba" (the compiled kernel) or "numpy" (the reference).
        inscribed: which of "box" and "cylinder" to find (default both); one left out has
            side / radius NaN (the optimiser asks only for what its objectives need).

    Returns:
        WorkspaceVolume, with volume 0 and a `reason` for a design with no usable position on
        the column.

    Raises:
        InvalidInputError: a resolution outside (0, half the design box's widest side], steps
            not an integer >= 2, aspect ratios beyond MAX_ASPECT, grids whose size would
            exceed the memory budget (`hexa_pin.io.budget`, checked from the sizes before any
            is made), or a tilt set over the caps (`MAX_ORIENTATIONS` here;
            `MAX_LATTICE_POINTS` grid points and `MAX_POSES` poses in hexa_pin.volume.measure).
    """
    settings = settings or settings_for(design)
    sides, lower, upper = _check_request(design, settings, resolution, steps, aspect,
                                         cylinder_aspect, inscribed, scan)
    from hexa_pin.volume.surface import REFINE_STEPS

    geom = Geometry.of(design)
    plan = Plan(steps, resolution, REFINE_STEPS if refine_steps is None else refine_steps, scan,
                mirror=is_mirror_symmetric(geom, settings.limits.rod_pairs), error=error)
    usable = UsableField(geom, settings, backend)
    used = measure(usable, usable.names, lower, upper, plan, settings.orientations)
    reach = None
    if reachable:
        field_r = ReachField(geom, settings)
        reach = measure(field_r, field_r.names, lower, upper,
                        Plan(steps, resolution, plan.refine_steps, False, plan.mirror, error),
                        settings.orientations)
    box, cylinder = _inscribed(used, sides, cylinder_aspect, inscribed)
    return WorkspaceVolume(
        design=design, settings=settings,
        usable_volume=used.volume,
        reachable_volume=0.0 if reach is None else reach.volume,
        usable_volume_error=used.error,
        reachable_volume_error=0.0 if reach is None else reach.error,
        component_volumes=used.central_volumes, other_volumes=used.other_volumes,
        box_side=float(box.size.max()), box_size=box.size, box_center=box.center, aspect=sides,
        cylinder_radius=float(cylinder.size[0] / 2.0), cylinder_height=float(cylinder.size[2]),
        cylinder_center=cylinder.center, cylinder_aspect=float(cylinder_aspect),
        resolution=used.step, reachable_resolution=None if reach is None else reach.step,
        steps=steps, bounded_by=used.surface.bounded_by(),
        reason=_reason(used, usable.names), bounds=(lower, upper),
        evaluations=used.evaluations + (0 if reach is None else reach.evaluations),
        surface=used.surface,
    )


def _check_request(design: Design, settings: IndexSettings, resolution: float | None,
                   steps: int, aspect: ArrayLike, cylinder_aspect: float,
                   inscribed: tuple[str, ...], scan: bool
                   ) -> tuple[tuple[float, float, float], Array, Array]:
    """`workspace_volume`'s arguments checked (its Raises), the grids against the memory
    budget before any is made; the box's side ratios and the design's box [m]."""
    if settings.orientations > MAX_ORIENTATIONS:
        raise InvalidInputError(
            f"tilt steps {settings.tilt_steps} give {settings.orientations} orientations per "
            f"position, over the cap of {MAX_ORIENTATIONS} (at most "
            f"{math.isqrt(MAX_ORIENTATIONS)} tilt steps per axis)")
    sides = _check_aspect(aspect, cylinder_aspect)
    lower, upper = design_bounds(design, settings)
    _check_resolution(resolution, steps, float(np.max(upper - lower)))
    _check_budget(lower, upper, resolution, steps, settings.orientations, scan)
    unknown = set(inscribed) - set(INSCRIBED)
    if unknown:
        raise InvalidInputError(f"inscribed={sorted(unknown)}: only {INSCRIBED} are found")
    return sides, lower, upper


def _inscribed(used: Measured, aspect: tuple[float, float, float], cylinder_aspect: float,
               which: tuple[str, ...]) -> tuple[Inscribed, Inscribed]:
    """The largest box and cylinder in the central components (those in `which`; a shape
    not asked for has size NaN)."""
    nothing = Inscribed(np.full(3, np.nan), np.zeros(3))
    if used.fine is None or used.step is None:
        return nothing, nothing
    lat = used.fine.lattice
    inside = used.fine.inside
    # every stride-th grid point along each axis, so that at most MAX_CENTRES are tried
    stride = max(1, math.ceil((len(inside) / MAX_CENTRES) ** (1 / 3)))
    if stride > 1:
        ijk = np.stack(np.unravel_index(inside, lat.shape), axis=-1)
        inside = inside[np.all(ijk % stride == 0, axis=1)]
    centres = lat.positions(inside)
    mesh = (used.surface.vertices, used.surface.faces)
    spacing = stride * used.step
    unasked = Inscribed(np.full(3, np.nan), np.full(3, np.nan))
    box = largest_box(mesh, centres, spacing, np.array(aspect), used.step) \
        if "box" in which else unasked
    cylinder = largest_cylinder(mesh, centres, spacing, cylinder_aspect, used.step) \
        if "cylinder" in which else unasked
    return box, cylinder


def _reason(used: Measured, names: tuple[str, ...]) -> str:
    """Why nothing is usable on the column, from the constraints failing along it."""
    if used.fine is not None:
        return ""
    failing = Counter(names[int(c)] for c in used.column_codes)
    counts = ", ".join(f"{n} at {k}" for n, k in failing.most_common())
    text = (f"no usable position on the central column x = y = 0 ({len(used.column_codes)} "
            f"heights checked; failing: {counts})")
    if used.other_volumes:
        text += (f"; {len(used.other_volumes)} usable component(s) off the column, "
                 f"{sum(used.other_volumes):.3g} m^3 in all")
    return text
