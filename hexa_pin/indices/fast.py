"""The compiled kernel behind the scores: settings and geometry unpacked into its flat arrays.

`hexa_pin.kernel` takes plain arrays only, so that it imports no settings classes; this module
is the one place that knows both sides.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa.constraints import CONSTRAINT_NAMES
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices.settings import IndexSettings
from hexa_pin.kernel.kernel import pose_kernel
from hexa_pin.kernel.lanes import slp_vectorizer

Array = NDArray[np.float64]


def _arg(a: object, dtype: type = np.float64) -> NDArray[Any]:
    """An argument for the kernel: C-contiguous and writable. numba compiles one version per
    array type, and a read-only array (a frozen Workspace's) is another type: without this the
    kernel would compile twice (about half a minute each)."""
    return np.require(a, dtype=dtype, requirements=["C", "W"])


def fast_local(
    geom: Geometry, positions: Array, rotations: Array | None, settings: IndexSettings
) -> tuple[Array, Array, Array]:
    """Per-pose 1/k_J, 1/k_M (D, N) and margins (D, N, len(CONSTRAINT_NAMES)) of D designs.

    geom: a Geometry of batch shape (D,); positions (N, 3) [m]; rotations (N, 3, 3) or None
    (identity). The same quantities as `hexa_pin.indices.reference.local_indices`, to 1e-10.
    """
    n = positions.shape[0]
    d = geom.l1.shape[0]
    rot = _arg(np.broadcast_to(np.eye(3), (n, 3, 3)) if rotations is None else rotations)
    length = geom.r_P if settings.length is None else np.full(d, settings.length)
    scalars = np.stack(
        [
            geom.l1,
            geom.l2,
            geom.r_P,
            geom.branch,
            geom.platform_mass,
            geom.arm_hinge_inertia,
            geom.rod_mass,
            geom.rod_inertia_transverse,
            geom.rod_inertia_axial,
            geom.link_radius,
            length,
        ],
        axis=-1,
    )
    lim = settings.limits
    options = np.array(
        [
            1.0 if settings.mass_model == "exact" else 0.0,
            settings.dynamic_length or 0.0,
            math.radians(lim.universal_min_deg),
            math.radians(lim.spherical_min_deg),
            lim.min_inv_kJ,
            lim.min_inv_kM,
            1.0 if lim.check_arms else 0.0,
        ]
    )
    out_kJ = np.empty((d, n))
    out_kM = np.empty((d, n))
    out_m = np.empty((d, n, len(CONSTRAINT_NAMES)))
    c = _arg
    with slp_vectorizer():  # takes effect on the first call, when numba compiles
        pose_kernel(
            c(geom.base),
            c(geom.platform),
            c(geom.arm_dir),
            c(geom.hinge),
            c(scalars),
            c(geom.platform_inertia),
            c(positions),
            rot,
            c(lim.rod_pairs, np.int64),
            options,
            out_kJ,
            out_kM,
            out_m,
        )
    return out_kJ, out_kM, out_m


def batch_of_one(geom: Geometry) -> Geometry:
    """A Geometry of batch shape () as `fast_local` takes designs: batch shape (1,)."""
    names = Geometry.__dataclass_fields__
    return Geometry(**{n: np.asarray(getattr(geom, n))[None] for n in names})


def design_geometry(design: Design) -> Geometry:
    """One design as `fast_local` takes designs, with its own layout, mode and bodies (as the
    numpy reference takes them)."""
    return batch_of_one(Geometry.of(design))


def fast_position_indices(
    design: Design, positions: Array, settings: IndexSettings
) -> tuple[Array, Array]:
    """`hexa_pin.indices.reference.position_indices` on the compiled kernel: 1/k_J and 1/k_M
    (N,) at positions (N, 3) [m], the worst over the settings' orientations (to 1e-10)."""
    ws = Workspace.tilted(positions, settings.max_tilt_deg, settings.tilt_steps)
    kJ, kM, _ = fast_local(settings.geometry(np.array([design.gamma])), ws.positions,
                           ws.rotations, settings)
    shape = (-1, settings.orientations)  # position-major, as Workspace.tilted lays them
    return kJ[0].reshape(shape).min(axis=1), kM[0].reshape(shape).min(axis=1)
