"""The constraint margins measured on the Pinocchio model equal the analytic ones."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import sample_poses
from scipy.spatial.transform import Rotation

from hexa_pin.checks.margins import link_collisions, pinocchio_margins, pinocchio_reach
from hexa_pin.checks.verify import CLEARANCES_TOL, JOINT_ANGLES_TOL, REACH_TOL
from hexa_pin.families.hexa.constraints import ConstraintLimits, pose_margins
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.model.pinocchio_model import assemble, build_hexa, place_platform
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

TILT_DEG = 10.0
POSES = 12
#: Coal's capsule distance is exact but where it takes two links as parallel, within ~1e-6
#: to 1e-4 rad (`verify.CLEARANCES_TOL`); these poses have none (asserted), so rounding is
#: the bound.
CLEARANCE_EXACT_TOL = 1e-12
PARALLEL_RAD = 1e-3


def _analytic(design: Design, x, R, limits: ConstraintLimits):
    geom = Geometry.of(design)
    return pose_margins(geom, leg_state(geom, x, R), limits)


def _least_angle_between_links(design: Design, x, R) -> float:
    geom = Geometry.of(design)
    state = leg_state(geom, x, R)
    i, j = np.triu_indices(6, 1)
    worst = np.pi
    for v in (state.lam, state.U - geom.base):
        u = v / np.linalg.norm(v, axis=-1, keepdims=True)
        cos = np.abs(np.einsum("...id,...jd->...ij", u, u))[..., i, j]
        worst = min(worst, float(np.arccos(np.clip(cos, 0.0, 1.0)).min()))
    return worst


@pytest.mark.slow
@pytest.mark.parametrize("interference", ["all", "paper"])
def test_margins_on_the_model_equal_the_analytic_ones(designs, interference):
    rng = np.random.default_rng(7)
    limits = ConstraintLimits(interference=interference)
    for design in designs:
        x, R = sample_poses(design, rng, POSES, TILT_DEG)
        assert _least_angle_between_links(design, x, R) > PARALLEL_RAD
        hexa = build_hexa(design)
        got = pinocchio_margins(hexa, assemble(hexa, x, R), limits)
        want = _analytic(design, x, R, limits)
        assert set(got) == set(want)
        for key in ("reach", "universal_joint", "spherical_joint"):
            assert np.max(np.abs(got[key] - want[key])) <= JOINT_ANGLES_TOL, key
        for key in set(got) & {"rod_clearance", "arm_clearance"}:
            assert np.max(np.abs(got[key] - want[key])) <= CLEARANCE_EXACT_TOL, key


def test_reach_on_the_model_holds_out_of_reach_too(designs):
    # the platform alone placed, legs open: poses far out of reach as well as within it
    rng = np.random.default_rng(8)
    x = rng.uniform([-0.3, -0.3, 0.0], [0.3, 0.3, 0.8], (300, 3))
    R = Rotation.from_rotvec(rng.normal(scale=0.1, size=(300, 3))).as_matrix()
    for design in designs:
        hexa = build_hexa(design)
        placed = place_platform(hexa, x, R)
        got = pinocchio_margins(hexa, placed)
        want = _analytic(design, x, R, ConstraintLimits())["reach"]
        assert 0.1 < np.mean(want < 0.0) < 0.99  # both sides of the reach boundary
        err = np.abs(got["reach"] - want) / np.maximum(1.0, np.abs(want))
        assert err.max() <= REACH_TOL
        # reach alone (what verify uses out of reach) is the same computation, without coal
        np.testing.assert_array_equal(pinocchio_reach(hexa, placed), got["reach"])


def test_interfering_rods_are_measured_through_the_overlap():
    # design 60's rods of legs 2-3, 4-5, 6-1 meet (README): coal's penetration depth is the
    # negative clearance, pose by pose, as the analytic margin has it
    design = Design.from_gamma(PAPER_DESIGN_60)
    x = np.array([[0.0, 0.0, 0.25], [0.05, -0.05, 0.35], [-0.03, 0.02, 0.3]])
    R = np.broadcast_to(np.eye(3), (3, 3, 3))
    hexa = build_hexa(design)
    got = pinocchio_margins(hexa, assemble(hexa, x))["rod_clearance"]
    want = _analytic(design, x, R, ConstraintLimits())["rod_clearance"]
    assert np.all(want < 0.0)
    np.testing.assert_allclose(got, want, rtol=0, atol=CLEARANCE_EXACT_TOL)


def test_the_checked_link_pairs_follow_the_limits():
    hexa = build_hexa(Design.from_gamma(PAPER_DESIGN_60))
    every = link_collisions(hexa, ConstraintLimits(interference="all"))
    paper = link_collisions(hexa, ConstraintLimits(interference="paper"))
    assert len(every.geometry.collisionPairs) == 15 + 15
    assert len(paper.geometry.collisionPairs) == 12 and paper.arm_pairs.stop == 12
    shapes = {type(o.geometry).__name__ for o in every.geometry.geometryObjects
              if o.name.startswith(("arm_", "rod_"))}
    assert shapes == {"Capsule"}


#: The analytic segment distance against rational arithmetic on the same inputs: a few ulps
#: of coordinates of ~0.1-1 m.
SEGMENT_EXACT_TOL = 1e-15


def test_segment_distance_is_exact_where_coal_takes_links_as_parallel(tool):
    rows = tool("capsule_distances").measure(pairs=440, seed=1)
    assert all(n > 0 for n, _, _, _ in rows.values())
    assert max(ours for _, _, ours, _ in rows.values()) <= SEGMENT_EXACT_TOL
    # coal, a reference only away from parallel: exact wherever it solves for both ends,
    # and within what verify's CLEARANCES_TOL allows for where it takes the pair as parallel
    assert np.nanmax([solved for _, _, _, solved in rows.values()]) <= CLEARANCE_EXACT_TOL
    assert max(c for k, (_, c, _, _) in rows.items() if k >= -4) <= CLEARANCE_EXACT_TOL
    assert max(c for _, c, _, _ in rows.values()) <= CLEARANCES_TOL
    assert max(c for _, c, _, _ in rows.values()) > CLEARANCE_EXACT_TOL  # and it is not
