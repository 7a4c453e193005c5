"""The kernel's stages against the numpy reference, pose by pose.

`pose_kernel` runs each block of poses through one inlined helper per stage (legs, regularity,
J_d, the platform's and the rods' mass, M J, the two SVDs, the clearances, the outputs).
tests/test_indices.py holds the kernel to the reference on the scores, the worst over a
workspace, tests/test_kernel.py checks the SVD and the segment distance alone and
tests/test_indices_fast.py that a pose scores as if alone in its block. Here every pose's
outputs are compared, each the product of a chain of stages, over settings that switch each
stage's branches: both layouts and IK branches, the exact and the paper mass model, with and
without a dynamic length, the arm check on and off, tilted workspaces, poses out of reach.
"""

import numpy as np
import pytest
from test_indices import FAST_TOL

from hexa_pin.families.hexa.constraints import CONSTRAINT_NAMES, ConstraintLimits
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.indices import IndexSettings, local_indices
from hexa_pin.indices.fast import fast_local

#: A box reaching past the paper cube, where some legs no longer reach (reach < 0).
_WIDE_BOX = ((-0.12, -0.12, 0.12), (0.12, 0.12, 0.5))

_SETTINGS = {
    "radial-minus-exact": IndexSettings(grid=4),
    "tangential-plus-paper-dynamic-tilted": IndexSettings(
        grid=3,
        layout="tangential",
        mode="plus",
        mass_model="paper",
        dynamic_length=0.2,
        max_tilt_deg=10.0,
        tilt_steps=3,
    ),
    "radial-plus-paper-pairs-tilted": IndexSettings(
        grid=3,
        mode="plus",
        mass_model="paper",
        limits=ConstraintLimits(interference="paper"),
        max_tilt_deg=10.0,
        tilt_steps=3,
    ),
    "tangential-minus-exact-dynamic-paper-pairs-wide": IndexSettings(
        grid=4,
        layout="tangential",
        dynamic_length=0.2,
        limits=ConstraintLimits(interference="paper"),
        box=_WIDE_BOX,
    ),
    "radial-minus-exact-wide-tilted": IndexSettings(
        grid=3, box=_WIDE_BOX, max_tilt_deg=10.0, tilt_steps=3
    ),
}


@pytest.mark.parametrize("settings", list(_SETTINGS.values()), ids=list(_SETTINGS))
def test_every_pose_matches_the_reference(settings: IndexSettings) -> None:
    gammas = np.random.default_rng(21).uniform(PAPER_LOWER, PAPER_UPPER, (8, 5))
    geom = settings.geometry(gammas)
    ws = settings.workspace()
    kJ, kM, margins = fast_local(geom, ws.positions, ws.rotations, settings)
    g = geom.expand(1)
    ref = local_indices(g, leg_state(g, ws.positions, ws.rotations), settings)
    assert ref.regular.any()
    if settings.box == _WIDE_BOX:  # the cases are still the ones they were
        assert not ref.regular.all() and (ref.margins["reach"] < 0.0).any()
    # regularity gates both indices: 0 exactly where the reference finds the pose irregular
    assert np.array_equal(kJ > 0.0, ref.regular) and np.array_equal(kM > 0.0, ref.regular)
    assert np.abs(kJ - ref.inv_kJ).max() <= FAST_TOL
    assert np.abs(kM - ref.inv_kM).max() <= FAST_TOL
    for j, name in enumerate(CONSTRAINT_NAMES):
        got = margins[..., j]
        if name not in ref.margins:  # the arms, when not checked
            assert name == "arm_clearance" and not settings.limits.check_arms
            assert np.all(got == np.inf)
            continue
        assert np.all(np.isfinite(got)), name
        assert np.abs(got - ref.margins[name]).max() <= FAST_TOL, name
