"""What a user's analytic model of a closed-chain robot gives the verification battery.

The battery (`hexa_pin.closedchain.battery`) checks each quantity a model gives against
Pinocchio (and MuJoCo) built from the model's own URDF and closures; a quantity the model
does not give is reported as "not given", never as passed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: The methods a model may leave out, with what each returns (N poses, n actuated joints):
#: jacobian(x, R) -> (N, n, dof): θ̇ = J t, t = v (dof 3) or [v; ω] (dof 6), base axes, v of
#:     the platform frame's origin;
#: mass_matrix(x, R) -> (N, n, n): kinetic energy ½ θ̇ᵀ M θ̇;
#: inverse_dynamics(x, R, v, omega, a, alpha, gravity) -> (N, n) motor torques [N m], gravity
#:     (3,) [m/s²] in base axes (v, omega, a, alpha (N, 3) in base axes; omega, alpha None
#:     for dof 3);
#: sample_poses(n, seed) -> (x (n, 3), R (n, 3, 3) or None): poses the battery checks.
OPTIONAL_METHODS = ("jacobian", "mass_matrix", "inverse_dynamics", "sample_poses")


@runtime_checkable
class ClosedChainModel(Protocol):
    """A closed-chain robot and its analytic model, as the battery takes it.

    Attributes:
        urdf: path of the tree URDF (the loops cut open at point closures).
        closures: path of a Gepetto `robot.yaml`: `closed_loop` (the frame pairs whose
            origins coincide), `type` (per closure, e.g. "3D"), `name_mot` (the actuated
            joints, in the order of the model's θ).
        base_frame: the frame poses are expressed in.
        platform_frame: the frame whose pose x, R is the platform's.
        dof: 3 (translations only: R is the identity, passed as None) or 6.

    A pose is the platform frame's origin x (N, 3) [m] and rotation R (N, 3, 3) in the base
    frame's axes. Optional methods: `OPTIONAL_METHODS`.

    Beyond the protocol the battery reads one optional attribute, `reference_configuration`:
    a configuration q (nq,) of the URDF's Pinocchio model that closes the loops on the
    branch (working mode) the robot is meant to keep (or a function of no arguments
    returning one). Pinocchio's assembly at each pose is tracked from there, so that IK on
    another branch fails `closure`. Without it the branch is the IK's own: the battery
    starts from the assembly at the IK's angles at the first pose checked or, sampling poses
    itself, at a pose it searches for (`hexa_pin.closedchain.branch`); an IK on a branch its
    J, M or τ are not of then fails those rows.
    """

    urdf: Path
    closures: Path
    base_frame: str
    platform_frame: str
    dof: int

    def inverse_kinematics(self, x: Array, R: Array | None) -> Array:
        """Actuated joint angles (N, n) [rad] in `name_mot` order for poses x (N, 3) [m],
        R (N, 3, 3) or None (dof 3), as float64 (an array or nested lists; the battery
        refuses float32, good to ~1e-7 rad only); raises
        `hexa_pin.errors.UnreachablePoseError` for a pose out of reach."""
        ...
