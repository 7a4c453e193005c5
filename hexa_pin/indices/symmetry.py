"""The Hexa's mirror symmetry, used to score each mirror pair of poses once.

Every design of the paper's family is symmetric under the mirror y → -y: the leg pair at 0°
lies across the xz-plane and the pairs at ±120° trade places, so the mirror maps leg i to
leg `MIRROR_LEGS[i]`. A pose and its mirror image then have the same local indices and the
same constraint margins in exact arithmetic: the mirror changes J and M J only by a
relabelling of the legs and an orthogonal change of twist coordinates, neither of which
moves a singular value, and it maps joint angles and link distances onto themselves, pair
for pair. (Computed, the two differ by rounding: see `tests/test_symmetry.py`.)

The paper's cube, like any box centred on y = 0 with the tilt grid of
`hexa_pin.families.hexa.workspace`, is closed under that mirror, and at n points per axis only
⌈n/2⌉ of
the n planes y = const need scoring: 405 of the 729 poses of the default grid.
`evaluate_gammas` scores those with the weights below. Nothing is assumed: the workspace's
pairs are found by search, the designs and the link pairs checked are tested for the
symmetry, and anything not symmetric is scored pose by pose.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.workspace import Workspace

Array = NDArray[np.float64]

#: The reflection y → -y.
MIRROR = np.diag([1.0, -1.0, 1.0])
#: Leg i of a design maps to leg MIRROR_LEGS[i] under the mirror (pairs at 0°, 120°, -120°).
MIRROR_LEGS = np.array([1, 0, 5, 4, 3, 2])

#: Two poses are each other's mirror image when their positions [m] and rotation entries
#: agree to this after mirroring. `numpy.linspace` places mirrored grid values within a few
#: 1e-17 m of each other; distinct poses of a usable grid are more than 1e-6 apart.
POSE_TOL = 1e-12
#: A design is mirror-symmetric when its mirrored leg vectors match its own to this [m]
#: (relative, for a design larger than a metre): the construction from γ makes them equal
#: to rounding.
DESIGN_TOL = 1e-12


@dataclass(frozen=True)
class MirrorClasses:
    """The poses of a workspace to score (`poses`, indices) and how many poses each
    stands for (`weights`: 2 for one of a mirror pair, 1 on the plane y = 0 or when the
    mirror image is not in the workspace). `weights` sums to the workspace's size."""

    poses: NDArray[np.int64]
    weights: Array

    @classmethod
    def each_pose(cls, n: int) -> MirrorClasses:
        """Every one of n poses scored, each standing for itself."""
        return cls(np.arange(n), np.ones(n))

    def positions(self, ws: Workspace) -> Array:
        return ws.positions[self.poses]

    def rotations(self, ws: Workspace) -> Array | None:
        return None if ws.rotations is None else ws.rotations[self.poses]

    def mean(self, values: Array) -> Array:
        """The workspace mean of per-pose values (..., len(poses))."""
        return (values @ self.weights) / self.weights.sum()


def _pose_features(positions: Array, rotations: Array | None) -> Array:
    n = positions.shape[0]
    rot = np.broadcast_to(np.eye(3), (n, 3, 3)) if rotations is None else rotations
    return np.concatenate([positions, rot.reshape(n, 9)], axis=1)


def mirror_classes(ws: Workspace) -> MirrorClasses:
    """Group the workspace's poses with their mirror images (the identity grouping if the
    workspace has none): the pose of lower index of each pair is kept, with weight 2."""
    feats = _pose_features(ws.positions, ws.rotations)
    mirrored = _pose_features(
        ws.positions @ MIRROR, None if ws.rotations is None else MIRROR @ ws.rotations @ MIRROR
    )
    from scipy.spatial import cKDTree  # here: scipy.spatial costs 0.2 s to import

    dist, image = cKDTree(feats).query(mirrored, distance_upper_bound=POSE_TOL)
    index = np.arange(ws.size)
    partner = np.where(dist <= POSE_TOL, image, index)  # image = size where none was found
    if not np.array_equal(partner[partner], index):
        # repeated poses can pair unevenly: score everything rather than guess
        return MirrorClasses.each_pose(ws.size)
    keep = np.flatnonzero(partner >= index)
    weights = np.where(partner[keep] == keep, 1.0, 2.0)
    return MirrorClasses(keep, weights)


def is_mirror_symmetric(geom: Geometry, rod_pairs: Iterable[tuple[int, int]]) -> bool:
    """Whether every design of the batch, with these rod pairs checked for interference,
    scores a pose and its mirror image alike (the arms' pairs are always all of them)."""
    pairs = {tuple(sorted(p)) for p in rod_pairs}
    if {tuple(sorted(int(MIRROR_LEGS[i]) for i in p)) for p in pairs} != pairs:
        return False
    scale = DESIGN_TOL * np.max(np.abs(geom.base), initial=1.0)

    def same(v: Array, sign: float = 1.0) -> bool:
        return bool(np.all(np.abs(sign * v[..., MIRROR_LEGS, :] - v @ MIRROR) <= scale))

    inertia = geom.platform_inertia
    inertia_error = np.abs(MIRROR @ inertia @ MIRROR - inertia)
    return (
        same(geom.base)
        and same(geom.platform)
        and same(geom.arm_dir)
        # the hinge axis h = e × z flips under a reflection; the mass matrix has it squared
        and (same(geom.hinge) or same(geom.hinge, -1.0))
        and bool(np.all(inertia_error <= DESIGN_TOL * np.abs(inertia).max(initial=1.0)))
    )
