"""verify's MuJoCo rows: the exported MJCF in MuJoCo against the analytic model.

At the first `MUJOCO_POSES` of each design's verify poses, the design's MJCF (written at its
first pose, which is regular) is compiled by MuJoCo and gives (1) the reduced mass matrix
Sᵀ M S (`hexa_pin.checks.mjcf_agreement.mujoco_reduced`) against the exact analytic M, and
(2) the motor torques of a random motion with the payload, ceiling-mounted, from
`mj_inverse` reduced by the loop equalities (`hexa_pin.checks.mujoco_dynamics`) against
`hexa_pin.inverse_dynamics`. Both are relative errors, worst pose. MuJoCo is the optional
a dependency; where it does not import (a broken install) the rows are absent and
`MUJOCO_HINT` says so.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa.design import Design

Array = NDArray[np.float64]

#: Poses per design MuJoCo checks: each compiles the model once more (~10 ms), and MuJoCo
#: agreed to rounding at all 420 poses of tools/README.md, "mjcf_agreement.py", so a few per
#: design cover the designs without slowing verify.
MUJOCO_POSES = 4
#: The line verify prints when MuJoCo is not installed.
MUJOCO_HINT = ("MuJoCo rows (the MJCF export in MuJoCo) not run: mujoco, a dependency of "
               'hexa-pin, does not import; reinstall it: pip install "mujoco>=3.2"')


def mujoco_available() -> bool:
    """Whether the `mujoco` package can be imported."""
    return importlib.util.find_spec("mujoco") is not None


@dataclass(frozen=True)
class MujocoRows:
    """Worst relative errors over the checked poses: reduced M in MuJoCo vs the exact
    analytic M, and MuJoCo's motor torques vs `inverse_dynamics`."""

    mass_max_rel_err: float
    inverse_dynamics_max_rel_err: float


def mujoco_rows(checked: Sequence[tuple[Design, Array, Array]]) -> MujocoRows:
    """The MuJoCo rows for each (design, positions (N, 3) [m], rotations (N, 3, 3)).

    Args:
        checked: the designs verify checked, each with its regular poses (N >= 1).

    Returns:
        the worst errors over the first `MUJOCO_POSES` poses of every design.

    Raises:
        MissingDependencyError: MuJoCo is not installed.
        VerificationError: MuJoCo's model lacks the closures or gives a non-finite torque.
    """
    from hexa_pin.checks.dynamics import VERIFY_MOTION, VERIFY_PAYLOAD, random_motions
    from hexa_pin.checks.mjcf_agreement import mujoco_reduced
    from hexa_pin.checks.mujoco_dynamics import mujoco_torques
    from hexa_pin.families.hexa.loads import CEILING_GRAVITY
    from hexa_pin.families.hexa.mass_matrix import mass_matrix
    from hexa_pin.families.hexa.model.mjcf import assembled_pose, mjcf_string

    rng = np.random.default_rng(0)  # its own stream: the rows leave verify's poses as they are
    mass, torque = [0.0], [0.0]
    for design, x, R in checked:
        x, R = x[:MUJOCO_POSES], R[:MUJOCO_POSES]
        xml = mjcf_string(design, x[0], R[0])
        for xk, Rk in zip(x, R, strict=True):
            M_mj, _ = mujoco_reduced(xml, assembled_pose(design, xk, Rk, x[0], R[0]))
            M = mass_matrix(design, xk, Rk, model="exact")
            mass.append(float(np.max(np.abs(M_mj - M)) / np.max(np.abs(M))))
        v, w, a, al = random_motions(rng, len(x), *VERIFY_MOTION.values())
        found = mujoco_torques(design, x, v, a, R, w, al, CEILING_GRAVITY, VERIFY_PAYLOAD)
        torque.append(float(np.max(found.rel_err)))
    return MujocoRows(mass_max_rel_err=max(mass), inverse_dynamics_max_rel_err=max(torque))
