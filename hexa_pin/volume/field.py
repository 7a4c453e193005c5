"""What the volume is made of: at each platform position, is it usable, reachable, and if
not, which constraint fails.

A field maps positions (M, 3) [m] to one value per position, `f`, with f >= 0 exactly where
the position belongs to the set, and the constraint that decides it, `code` (an index into
the field's `names`). `f` is the least of the constraint margins, each divided by the size of
its own limit (`margin_scales`) so that they compare, taken over every orientation of the
tilt set: f is continuous wherever the margins are, which is what lets the boundary be
located between grid points by interpolation (`hexa_pin.volume.surface`).

Two fields:
- `UsableField`: every constraint of `IndexSettings` (reach, joint angles, clearances and
  the singularity limits 1/k_J >= min, 1/k_M >= min) at every orientation, on the compiled
  kernel (`hexa_pin.indices.fast.fast_local`) or the numpy reference;
- `ReachField`: every leg reaches (eq. 13's discriminant), nothing else.
Both also ask that the platform centre stays on the platform's side of the base plane
(`base_plane`, z >= 0): a leg's reachable set is symmetric about that plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa.constraints import CONSTRAINT_NAMES
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.workspace import tilt_set
from hexa_pin.indices.batch import CHUNK_POSES
from hexa_pin.indices.settings import IndexSettings

Array = NDArray[np.float64]

#: The half-space constraint z >= 0 (the platform centre below the base plane, in this
#: project's frame where z points from the base toward the platform).
BASE_PLANE = "base_plane"


@dataclass(frozen=True)
class FieldValues:
    """f (M,): the least scaled margin, >= 0 inside; code (M,): the index of the deciding
    constraint in the field's names (the failing one where f < 0, the tightest where not);
    margins (M, K): every scaled margin in the order of the names (+inf where not computed),
    or None for a field that has only f (then f stands for its one margin)."""

    f: Array
    code: NDArray[np.int8]
    margins: Array | None = None

    def all_margins(self) -> Array:
        """The margins (M, K), or f as (M, 1) for a field without them."""
        return self.f[:, None] if self.margins is None else self.margins


def orientations(settings: IndexSettings) -> Array | None:
    """The settings' platform orientations (T, 3, 3), or None for the identity alone."""
    if settings.max_tilt_deg <= 0.0:
        return None
    return tilt_set(settings.max_tilt_deg, settings.tilt_steps)


def margin_scales(settings: IndexSettings, geom: Geometry) -> dict[str, float]:
    """The size of each constraint's limit, in its margin's unit: a margin divided by it is
    -1 when violated by as much as the limit itself. A limit set to 0 scales by 1."""
    lim = settings.limits
    diameter = 2.0 * float(np.ravel(geom.link_radius)[0])

    def size(value: float) -> float:
        return value if value > 0.0 else 1.0

    return {
        "reach": 1.0,  # 1 - |c|/sqrt(a²+b²), dimensionless, of order 1
        "universal_joint": size(math.radians(lim.universal_min_deg)),
        "spherical_joint": size(math.radians(lim.spherical_min_deg)),
        "rod_clearance": diameter,
        "arm_clearance": diameter,
        "inv_kJ": size(lim.min_inv_kJ),
        "inv_kM": size(lim.min_inv_kM),
        BASE_PLANE: diameter,
    }


def reach_margins(geom: Geometry, positions: Array, rotations: Array | None) -> Array:
    """The worst leg's reach margin 1 - |c|/sqrt(a²+b²) (eq. 13, >= 0 reaches) at each
    position (M, 3) [m] and orientation (T, 3, 3) (None: identity): (M, T).

    The same quantity as `LegState.reach_margin` (tested), without the rest of the inverse
    kinematics: the reachable set's boundary needs nothing else, and this costs a few percent
    of `leg_state`. `geom` is one design (batch shape ()).
    """
    rots = np.eye(3)[None] if rotations is None else rotations
    rp = np.einsum("tij,kj->tki", rots, geom.platform)  # (T, 6, 3)
    off = rp - geom.base  # P_i - B_i = x + R p_i - B_i
    l1, l2 = float(geom.l1), float(geom.l2)
    ex, ey = geom.arm_dir[:, 0], geom.arm_dir[:, 1]  # arms are horizontal at θ = 0
    x = positions[:, 0, None, None] + off[None, :, :, 0]  # (M, T, 6)
    y = positions[:, 1, None, None] + off[None, :, :, 1]
    z = positions[:, 2, None, None] + off[None, :, :, 2]
    a = x * ex + y * ey
    c = (x * x + y * y + z * z + (l1 - l2) * (l1 + l2)) / (2.0 * l1)
    rho = np.hypot(a, z)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(rho > 0.0, np.abs(c) / rho, np.where(c == 0.0, 0.0, np.inf))
    return np.min(1.0 - ratio, axis=-1)


class ReachField:
    """Every leg reaches at every orientation, and z >= 0: names ("reach", "base_plane")."""

    def __init__(self, geom: Geometry, settings: IndexSettings) -> None:
        self.geom = geom
        self.rotations = orientations(settings)
        self.names: tuple[str, ...] = ("reach", BASE_PLANE)
        self.scale_base = margin_scales(settings, geom)[BASE_PLANE]

    def margins(self, positions: Array) -> Array:
        """Scaled margins (M, 2) in the order of `names`."""
        reach = reach_margins(self.geom, positions, self.rotations).min(axis=1)
        return np.column_stack([reach, positions[:, 2] / self.scale_base])

    def __call__(self, positions: Array) -> FieldValues:
        return _reduce(self.margins(positions))


class UsableField:
    """Every constraint of `settings` at every orientation, and z >= 0.

    names: the settings' constraint names, then "base_plane". Positions where some leg
    cannot reach are decided by the reach margin alone (the other margins mean nothing
    there) without calling the kernel: reach is screened first in numpy.
    """

    def __init__(self, geom: Geometry, settings: IndexSettings, backend: str = "numba") -> None:
        self.geom = geom
        self.settings = settings
        self.backend = backend
        self.rotations = orientations(settings)
        self.names: tuple[str, ...] = (*settings.constraint_names, BASE_PLANE)
        scales = margin_scales(settings, geom)
        self.scales = np.array([scales[n] for n in self.names])
        self.columns = [CONSTRAINT_NAMES.index(n) for n in settings.constraint_names]
        self.reach = ReachField(geom, settings)
        if backend == "numba":
            from hexa_pin.indices.fast import batch_of_one  # numba: imported when used

            self.kernel_geom = batch_of_one(geom)

    @property
    def orientation_count(self) -> int:
        return 1 if self.rotations is None else len(self.rotations)

    def margins(self, positions: Array) -> Array:
        """Scaled margins (M, len(names)), each the worst over the orientations."""
        # +inf where not computed: outside reach or below the base plane, those two decide
        m = np.full((positions.shape[0], len(self.names)), np.inf)
        coarse = self.reach.margins(positions)
        inside = np.flatnonzero((coarse[:, 0] >= 0.0) & (coarse[:, 1] >= 0.0))
        if inside.size:
            m[inside, :-1] = self._constraint_margins(positions[inside]) / self.scales[:-1]
        m[:, 0] = coarse[:, 0]  # the kernel's reach to rounding; one source for it
        m[:, -1] = coarse[:, 1]
        return m

    def _constraint_margins(self, positions: Array) -> Array:
        per_call = max(1, CHUNK_POSES // self.orientation_count)
        return np.concatenate([self._chunk_margins(positions[i : i + per_call])
                               for i in range(0, len(positions), per_call)])

    def _chunk_margins(self, positions: Array) -> Array:
        t = self.orientation_count
        pos = np.repeat(positions, t, axis=0)
        rots = None if self.rotations is None else np.tile(self.rotations, (len(positions), 1, 1))
        if self.backend == "numba":
            from hexa_pin.indices.fast import fast_local

            _, _, m = fast_local(self.kernel_geom, pos, rots, self.settings)
            per_pose = m[0][:, self.columns]
        else:
            from hexa_pin.families.hexa.kinematics import leg_state
            from hexa_pin.indices.reference import local_indices

            local = local_indices(self.geom, leg_state(self.geom, pos, rots), self.settings)
            per_pose = np.column_stack([local.margins[n] for n in self.settings.constraint_names])
        return per_pose.reshape(len(positions), t, -1).min(axis=1)

    def __call__(self, positions: Array) -> FieldValues:
        return _reduce(self.margins(positions))


def _reduce(scaled: Array) -> FieldValues:
    """The least scaled margin, and its constraint; where reach (column 0) fails, reach is
    named, since that pose has no real solution for the others to be computed from."""
    code = np.argmin(scaled, axis=1).astype(np.int8)
    f = scaled[np.arange(len(scaled)), code]
    code[scaled[:, 0] < 0.0] = 0
    return FieldValues(f, code, scaled)
