"""`hexa_pin.checks.poses`: what the checks compare at (relative errors, finite differences)."""

import numpy as np

from hexa_pin.checks.poses import fd_jacobian, rel_err, sample_poses
from hexa_pin.checks.verify import FD_TOL
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.kinematics import jacobian
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60


def test_rel_err_is_max_over_max():
    a = np.array([[1.0, 2.0], [3.0, 4.0]])
    b = np.array([[1.0, 2.0], [3.0, 8.0]])
    assert rel_err(a, b) == 0.5  # 4 / 8, exactly
    assert rel_err(a[0], b[0], core=1) == 0.0

def test_fd_jacobian_matches_the_analytic_one():
    design = Design.from_gamma(PAPER_DESIGN_60, layout="tangential")
    x, R = sample_poses(design, 3, np.random.default_rng(0), 5.0)
    assert np.max(rel_err(fd_jacobian(design, x, R), jacobian(design, x, R))) < FD_TOL
