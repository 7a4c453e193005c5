"""The compiled inverse dynamics (`hexa_pin.kernel.torque_kernel`) behind Python arrays.

The kernel takes flat arrays only; this module unpacks a Geometry, a Payload and gravity into
them, as `hexa_pin.indices.fast` does for the pose kernel. Same torques as
`hexa_pin.families.hexa.inverse_dynamics.inverse_dynamics`, to 1e-10 (tested), for many designs at
once.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.inverse_dynamics import UJOINT_SINGULAR_TOL
from hexa_pin.families.hexa.kinematics import SINGULAR_TOL
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY, NO_PAYLOAD, Payload, check_gravity
from hexa_pin.kernel.lanes import slp_vectorizer
from hexa_pin.kernel.torque_kernel import LOAD_SIZE, torque_kernel

Array = NDArray[np.float64]


def load_vector(gravity: ArrayLike, payload: Payload) -> Array:
    """The kernel's load (`LOAD_SIZE`,): gravity, payload mass, centre, inertia."""
    out = np.concatenate(
        [check_gravity(gravity), [payload.mass], payload.com_array, payload.inertia_array.ravel()]
    )
    assert out.shape == (LOAD_SIZE,)
    return out


def kernel_scalars(geom: Geometry) -> Array:
    """(D, 10) per design in the order of `hexa_pin.kernel.torque_kernel.SCALARS`."""
    return np.stack(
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
            geom.arm_mass,
        ],
        axis=-1,
    )


def fast_torques(
    geom: Geometry,
    positions: Array,
    rotations: Array | None,
    motions: Array,
    gravity: ArrayLike = DEFAULT_GRAVITY,
    payload: Payload | None = None,
) -> tuple[Array, NDArray[np.bool_]]:
    """Motor torques (D, N, 6) [N m] of D designs at N samples, and where they hold (D, N).

    geom: a Geometry of batch shape (D,); positions (N, 3) [m]; rotations (N, 3, 3) or None
    (identity); motions (N, 12): v [m/s], ω [rad/s], a [m/s²], α [rad/s²] in base axes;
    gravity, payload as for `hexa_pin.inverse_dynamics`. A sample that is unreachable or
    singular (pose or universal joint) is False in the mask, with torques 0; the inputs are
    the caller's to check (`hexa_pin.families.hexa.motion.platform_motion`).
    """
    if geom.l1.ndim != 1:
        raise InvalidInputError(f"geometry must have one batch axis (D,), got {geom.shape}")
    n = positions.shape[0]
    if motions.shape != (n, 12):
        raise InvalidInputError(f"motions must have shape ({n}, 12), got {motions.shape}")
    def c(a: ArrayLike, dtype: type = float) -> Array:
        # C order and writeable: a read-only array (a broadcast, a workspace's positions)
        # would be another type to numba, compiled apart
        return np.require(a, dtype=dtype, requirements=["C", "W"])

    rot = c(np.broadcast_to(np.eye(3), (n, 3, 3)) if rotations is None else rotations)
    tau = np.empty((geom.l1.shape[0], n, 6))
    regular = np.empty((geom.l1.shape[0], n))
    with slp_vectorizer():  # takes effect on the first call, when numba compiles
        torque_kernel(
            c(geom.base),
            c(geom.platform),
            c(geom.arm_dir),
            c(geom.hinge),
            c(kernel_scalars(geom)),
            c(geom.platform_inertia),
            c(positions),
            rot,
            c(motions),
            load_vector(gravity, NO_PAYLOAD if payload is None else payload),
            np.array([SINGULAR_TOL, UJOINT_SINGULAR_TOL]),
            tau,
            regular,
        )
    return tau, regular > 0.5
