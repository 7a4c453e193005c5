"""A user's analytic model checked by hexa-pin's battery (`hexa-pin verify --model
examples/hexa_model.py:Design60`): the Hexa of the paper's design 60 through hexa-pin's
public functions, on the URDF and Gepetto robot.yaml beside this file. Any closed chain
plugs in the same way: its files, its frames, its IK, and whichever of J, M, τ it has."""

from pathlib import Path

import numpy as np

import hexa_pin as hp

DESIGN = hp.Design.from_gamma(hp.PAPER_DESIGN_60)
HERE = Path(__file__).parent / "hexa60"


class Design60:
    urdf, closures = HERE / "hexa.urdf", HERE / "robot.yaml"
    base_frame, platform_frame, dof = "base", "platform", 6

    def inverse_kinematics(self, x, R):
        theta, reachable = hp.inverse_kinematics(DESIGN, x, R)
        return np.where(reachable[:, None], theta, np.nan)  # NaN: out of reach

    def jacobian(self, x, R):
        return hp.jacobian(DESIGN, x, R)

    def mass_matrix(self, x, R):
        return hp.mass_matrix(DESIGN, x, R)

    def inverse_dynamics(self, x, R, v, omega, a, alpha, gravity):
        return hp.inverse_dynamics(DESIGN, x, v, a, R, omega, alpha, gravity)

    def sample_poses(self, n, seed):
        x = np.random.default_rng(seed).uniform([-0.05, -0.05, 0.25], [0.05, 0.05, 0.35],
                                                (n, 3))
        return x, np.broadcast_to(np.eye(3), (n, 3, 3))
