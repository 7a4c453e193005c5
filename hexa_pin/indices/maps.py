"""Maps of the local indices over planes z = const of the workspace (the paper's Figs. 12-13)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_BOX
from hexa_pin.families.hexa.workspace import MAX_POSES, worst_over_note
from hexa_pin.indices.reference import position_indices
from hexa_pin.indices.settings import IndexSettings

Array = NDArray[np.float64]

#: Points per axis of each map plane (odd, so the plane centre is a grid point).
MAP_GRID = 21


@dataclass(frozen=True)
class PlaneMaps:
    """Local indices on three planes z = const (`z`): arrays (3, n, n) indexed [z, ix, iy]."""

    design: Design
    z: Array  # (3,) [m]
    x: Array  # (n,) [m]
    y: Array  # (n,) [m]
    inv_kJ: Array
    inv_kM: Array
    orientations: int = 1  # the worst over this many platform orientations at each point
    max_tilt_deg: float = 0.0

    @property
    def orientation_note(self) -> str:
        return worst_over_note(self.orientations, self.max_tilt_deg)

    @property
    def centre(self) -> int:
        return len(self.x) // 2

    def summary(self) -> dict[str, Any]:
        c = self.centre
        k_j, k_m = self.inv_kJ, self.inv_kM
        zi, ix, iy = np.unravel_index(int(np.argmin(k_j)), k_j.shape)
        zmax, jx, jy = np.unravel_index(int(np.argmax(k_j)), k_j.shape)
        last = len(self.x) - 1
        means = k_j.reshape(3, -1).mean(axis=1)
        centres_m = k_m[:, c, c]
        return {
            "z": self.z.tolist(),
            "orientations": self.orientations,
            "max_tilt_deg": self.max_tilt_deg,
            "centre_inv_kJ": k_j[:, c, c].tolist(),
            "centre_inv_kM": centres_m.tolist(),
            "min_inv_kJ": float(k_j[zi, ix, iy]),
            "min_inv_kJ_z": float(self.z[zi]),
            "min_inv_kJ_xy": [float(self.x[ix]), float(self.y[iy])],
            "min_inv_kJ_at_corner": bool(ix in (0, last) and iy in (0, last)),
            "max_inv_kJ": float(k_j[zmax, jx, jy]),
            "max_inv_kJ_z": float(self.z[zmax]),
            "max_inv_kJ_xy": [float(self.x[jx]), float(self.y[jy])],
            "max_inv_kJ_at_centre": bool(jx == c and jy == c),
            "plane_mean_inv_kJ": means.tolist(),
            "highest_mean_inv_kJ_z": float(self.z[int(np.argmax(means))]),
            "centre_inv_kM_falls_with_height": bool(np.all(np.diff(centres_m) < 0.0)),
        }


def plane_maps(design: Design, settings: IndexSettings, n: int = MAP_GRID,
               planes: tuple[float, ...] | None = None, backend: str = "numpy") -> PlaneMaps:
    """Local indices on n × n points of three planes z = const: the paper's planes over its
    cube, or the bottom, middle and top of the settings' box. At identity orientation, as in
    the paper, or the worst over the settings' tilts when they have some. `backend` "numba"
    scores them on the compiled kernel (to 1e-10), "numpy" with the reference."""
    lower, upper = (np.asarray(c) for c in (settings.box or PAPER_BOX))
    count = 3 * n * n * settings.orientations  # checked before anything is allocated
    if count > MAX_POSES:
        most = int(math.sqrt(MAX_POSES / (3 * settings.orientations)))
        raise InvalidInputError(
            f"map grid {n}: 3 planes of {n}x{n} points with {settings.orientations} "
            f"orientation(s) is {count} poses, over the cap of {MAX_POSES} (half of "
            f"hexa_pin.io.budget's, as a workspace); use at most {most}"
        )
    if planes is None:
        planes = paper.MAP_PLANES_Z if settings.box is None else (
            lower[2], (lower[2] + upper[2]) / 2.0, upper[2])
    x, y = np.linspace(lower[0], upper[0], n), np.linspace(lower[1], upper[1], n)
    xs, ys = np.meshgrid(x, y, indexing="ij")
    pos = np.concatenate([np.stack([xs, ys, np.full_like(xs, z)], -1).reshape(-1, 3)
                          for z in planes])
    if backend == "numba":
        from hexa_pin.indices.fast import fast_position_indices

        inv_kJ, inv_kM = fast_position_indices(design, pos, settings)
    else:
        inv_kJ, inv_kM = position_indices(design, pos, settings)
    shape = (len(planes), n, n)
    return PlaneMaps(design, np.asarray(planes, float), x, y,
                     inv_kJ.reshape(shape), inv_kM.reshape(shape),
                     orientations=settings.orientations, max_tilt_deg=settings.max_tilt_deg)
