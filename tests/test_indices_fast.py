"""`hexa_pin.indices.fast`, the compiled kernel behind the index API: against the Pinocchio
route (J and M from the closed-chain model), pose by pose in its blocks, at a hard pose."""

import numpy as np
from helpers import paper_box_gammas, sample_poses
from tolerances import FAST_TOL, PIN_TOL

from hexa_pin.families.hexa.constraints import CONSTRAINT_NAMES, ConstraintLimits
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.model.pinocchio_model import pinocchio_jacobian_and_mass
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import IndexSettings, inverse_condition, local_indices, settings_for
from hexa_pin.indices.fast import fast_local
from hexa_pin.kernel.lanes import LANES

#: The same pose in another lane may meet differently contracted or reassociated
#: instructions (the kernel's fastmath flags allow both), so it can differ in the last bits;
#: a lane that read its neighbour's data would be off by far more.
LANE_TOL = 1e-14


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


def test_each_pose_scores_as_if_alone():
    # A block mixes regular and irregular poses and its spare lanes repeat the last pose; a
    # lane must not see its neighbours.
    gammas = paper_box_gammas(6, 3)
    settings = IndexSettings(grid=3, max_tilt_deg=8.0, tilt_steps=2)
    geom = Geometry.from_gammas(gammas, settings.layout, settings.mode)
    ws = Workspace.paper_cube(3, max_tilt_deg=8.0, tilt_steps=2)
    assert ws.size % LANES != 0  # a partial last block
    kJ, kM, m = fast_local(geom, ws.positions, ws.rotations, settings)
    regular = kJ > 0.0
    assert regular.any() and not regular.all()  # the test needs both kinds in the blocks
    worst = 0.0
    for k in range(ws.size):
        alone = fast_local(geom, ws.positions[k : k + 1], ws.rotations[k : k + 1], settings)
        for a, b in zip(alone, (kJ, kM, m), strict=True):
            worst = max(worst, float(np.abs(a[:, 0] - b[:, k]).max()))
    assert worst <= LANE_TOL


def test_the_worst_joint_angle_is_found_where_the_cosine_is_flat():
    # A pose whose smallest spherical-joint angle is 2e-9 rad: near 0 the cosine cannot
    # tell the legs apart, and the kernel, which computes only the worst leg's angle, took
    # one 1.5e-8 rad off when it chose the leg by the cosine (found by a random search)
    settings = IndexSettings(
        layout="tangential", limits=ConstraintLimits(spherical_min_deg=0.0)
    )
    geom = Geometry.from_gammas(np.array([[0.2, 0.12, 60.0, 0.25, 0.35]]), "tangential")
    pos = np.array([[0.33615383020451817, -1.6051513667942798e-09, -0.08491600352387181]])
    rot = np.array(
        [
            [
                [0.7660444430582997, -1.6216846319454418e-09, -0.6427876097588529],
                [4.3002562220833545e-10, 1.0, -2.010408841210961e-09],
                [0.6427876097588529, 1.2636473792505727e-09, 0.7660444430582997],
            ]
        ]
    )
    _, _, margins = fast_local(geom, pos, rot, settings)
    ref = local_indices(geom.expand(1), leg_state(geom.expand(1), pos, rot), settings)
    spherical = ref.margins["spherical_joint"][0, 0]
    assert 1e-9 < spherical < 1e-8  # the case is still the one it was
    assert abs(margins[0, 0, CONSTRAINT_NAMES.index("spherical_joint")] - spherical) <= FAST_TOL
