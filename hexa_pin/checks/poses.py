"""What the checks compare at: sampled regular poses, finite differences, relative errors."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import inverse_kinematics, leg_state
from hexa_pin.families.hexa.paper import PAPER_BOX

Array = NDArray[np.float64]

#: Central-difference step of `fd_jacobian`: [m] for positions, [rad] for rotations.
FD_STEP = 1e-7

#: Sampled poses keep the serial measure (kinematics.LegState; ~ sine of how far a leg is
#: from stretched/folded) above POSE_MIN_SERIAL (about 3 degrees) and the parallel measure
#: above POSE_MIN_PARALLEL: the checks compare regular poses, and near singularities every
#: relative error grows like a power of 1/measure. Central differences the most: near the
#: serial singularity θ(x) behaves like the square root of the reach margin, so their
#: truncation error h² |θ‴| / 6 grows like 1/measure⁵; at measure 0.05 it is ~2e-8 for
#: h = 1e-7, where rounding (eps |θ| / h ~ 1e-8 rad/m) is of the same size, so the battery's
#: 1e-6 (`TOLERANCES["jacobian_fd"]`) holds with a margin of ~50.
POSE_MIN_SERIAL = 0.05
POSE_MIN_PARALLEL = 1e-3
POSE_BATCHES = 20


def rel_err(a: Array, b: Array, core: int = 2) -> Array:
    """max|a - b| / max|b| over the last `core` axes (2: matrices, 1: vectors)."""
    axes = tuple(range(-core, 0))
    return np.max(np.abs(a - b), axis=axes) / np.max(np.abs(b), axis=axes)


def random_rotations(rng: np.random.Generator, n: int, max_deg: float) -> Array:
    """n rotations about uniform random axes by angles uniform in [0, max_deg]."""
    from scipy.spatial.transform import Rotation

    axes = rng.normal(size=(n, 3))
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    angles = rng.uniform(0.0, math.radians(max_deg), size=(n, 1))
    return np.asarray(Rotation.from_rotvec(axes * angles).as_matrix())


def sample_poses(
    design: Design, n: int, rng: np.random.Generator, orientation_deg: float = 0.0
) -> tuple[Array, Array]:
    """Up to n reachable, regular poses (positions (k, 3), rotations (k, 3, 3)), k <= n."""
    geom = Geometry.of(design)
    got_x, got_R = [], []
    count = 0
    for _ in range(POSE_BATCHES):
        x = rng.uniform(*PAPER_BOX, size=(2 * n, 3))
        R = random_rotations(rng, 2 * n, orientation_deg)
        state = leg_state(geom, x, R)
        ok = state.reachable & (state.serial_measure(geom) >= POSE_MIN_SERIAL)
        ok &= state.parallel_measure(geom) >= POSE_MIN_PARALLEL
        got_x.append(x[ok])
        got_R.append(R[ok])
        count += int(ok.sum())
        if count >= n:
            break
    return np.concatenate(got_x)[:n], np.concatenate(got_R)[:n]


def fd_jacobian(design: Design, x: Array, R: Array, step: float = FD_STEP) -> Array:
    """Central differences of the IK: column k of θ̇ = J [v; ω] (ω by left rotations)."""
    from scipy.spatial.transform import Rotation

    n = len(x)
    eye = np.eye(3)
    cols = []
    for k in range(6):
        if k < 3:
            xs = np.stack([x + step * eye[k], x - step * eye[k]])
            Rs = np.stack([R, R])
        else:
            turn = [Rotation.from_rotvec(s * step * eye[k - 3]).as_matrix() for s in (1, -1)]
            xs = np.stack([x, x])
            Rs = np.stack([np.broadcast_to(t, (n, 3, 3)) @ R for t in turn])
        theta, _ = inverse_kinematics(design, xs, Rs)
        diff = np.angle(np.exp(1j * (theta[0] - theta[1])))
        cols.append(diff / (2.0 * step))
    return np.stack(cols, axis=-1)
