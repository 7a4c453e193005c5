"""The fast index path against the Pinocchio route: J and M from the closed-chain model."""

import numpy as np
from helpers import sample_poses
from tolerances import PIN_TOL

from hexa_pin.geometry import Geometry
from hexa_pin.indices import inverse_condition, settings_for
from hexa_pin.indices.fast import fast_local
from hexa_pin.model.pinocchio_model import pinocchio_jacobian_and_mass


def test_fast_indices_equal_pinocchio_route(designs):
    rng = np.random.default_rng(21)
    for d in designs[:2]:
        pos, rot = sample_poses(d, rng, 8, 5.0)
        J, M = pinocchio_jacobian_and_mass(d, pos, rot)
        Jd = J.copy()
        Jd[..., 3:] /= d.r_P
        kJ, kM, _ = fast_local(Geometry.stack([d]), pos, rot, settings_for(d))
        assert np.abs(kJ[0] - inverse_condition(Jd)).max() <= PIN_TOL
        assert np.abs(kM[0] - inverse_condition(M @ J)).max() <= PIN_TOL
