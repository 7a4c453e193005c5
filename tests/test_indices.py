import math

import numpy as np
import pytest
from helpers import paper_box_gammas
from scipy.optimize import minimize
from scipy.spatial.transform import Rotation
from tolerances import FAST_TOL

from hexa_pin import PAPER_DESIGN_60, Design
from hexa_pin.constraints import CONSTRAINT_NAMES, ConstraintLimits, segment_distance
from hexa_pin.dynamics import mass_matrix
from hexa_pin.errors import InvalidInputError, UnreachablePoseError
from hexa_pin.geometry import Geometry
from hexa_pin.indices import (
    IndexSettings,
    evaluate_gammas,
    global_indices,
    local_indices,
    settings_for,
)
from hexa_pin.indices.fast import fast_local
from hexa_pin.kinematics import jacobian, leg_state
from hexa_pin.workspace import MAX_POSES, Workspace

#: The workspace's Ry(b) Rx(a) and scipy's Euler rotation from the same angles in degrees:
#: a few ulps of entries of at most 1; a tilt by the wrong angle differs by ~1e-2.
TILT_MATRIX_TOL = 1e-15
#: The closed-form segment distance against rational arithmetic on coordinates of up to
#: ~4 m: a few ulps of them (ulp(4) = 8.9e-16; 8.9e-16 seen).
SEGMENT_EXACT_TOL = 4e-15
#: L-BFGS-B's ftol and gtol: it stops only when f's relative decrease and projected gradient
#: are this small, so its best of five starts is as close to the true distance as it gets.
MINIMIZE_TOL = 1e-14
#: The closed form may exceed a distance the optimiser found (an upper bound of the true
#: one) by rounding of O(1) coordinates only (4e-16 seen).
SEGMENT_ROUNDING = 1e-12
#: L-BFGS-B on the non-smooth norm may stop above the true minimum (7e-14 seen): generous
#: room, so this side only catches a distance shorter than any pair of points by > 1e-6.
OPTIMISER_GAP = 1e-6


@pytest.mark.parametrize(
    "settings",
    [
        IndexSettings(grid=4),
        IndexSettings(grid=3, layout="tangential", mass_model="paper"),
        IndexSettings(grid=3, max_tilt_deg=6.0, tilt_steps=2, mode="plus"),
        IndexSettings(
            grid=3,
            layout="tangential",
            dynamic_length=0.15,
            length=0.2,
            limits=ConstraintLimits(interference="paper"),
        ),
        IndexSettings(grid=3, box=((-0.04, -0.01, 0.26), (0.03, 0.05, 0.34)),
                      max_tilt_deg=4.0, tilt_steps=2),
    ],
    ids=["radial", "tangential-paper-mass", "tilted-plus", "homogenised-paper-pairs",
         "asymmetric-box-tilted"],
)
def test_fast_kernel_equals_numpy_reference(settings):
    g = paper_box_gammas(40, 1)
    g[0, :3] = (0.05, 0.15, 100.0)  # no theta_B: not a design
    fast = evaluate_gammas(g, settings, backend="numba")
    ref = evaluate_gammas(g, settings, backend="numpy")
    assert fast.constraint_names == ref.constraint_names
    for name in ("eta_J", "eta_M", "margins"):
        a, b = getattr(fast, name), getattr(ref, name)
        assert np.all(np.isfinite(a))
        assert np.abs(a - b).max() <= FAST_TOL, name
    assert np.array_equal(fast.feasible, ref.feasible)
    assert np.all(fast.margins[0] == -1.0) and fast.eta_J[0] == 0.0


def test_batched_path_equals_per_pose_public_functions(layout):
    rng = np.random.default_rng(4)
    for gamma in paper_box_gammas(5, 2):
        d = Design.from_gamma(gamma, layout=layout)
        ws = Workspace.paper_cube(3, max_tilt_deg=4.0, tilt_steps=2)
        res = global_indices(d, ws)
        for k in rng.choice(ws.size, 6, replace=False):
            x, R = ws.positions[k], ws.rotations[k]
            J = jacobian(d, x, R)  # every pose drawn here is regular
            Jd = J.copy()
            Jd[:, 3:] /= d.r_P
            s = np.linalg.svd(Jd, compute_uv=False)
            assert abs(res.inv_kJ[k] - s[-1] / s[0]) <= FAST_TOL
            s = np.linalg.svd(mass_matrix(d, x, R) @ J, compute_uv=False)
            assert abs(res.inv_kM[k] - s[-1] / s[0]) <= FAST_TOL
        fast = evaluate_gammas(gamma[None], settings_for(d, grid=3, max_tilt_deg=4.0, tilt_steps=2))
        assert abs(fast.eta_J[0] - res.eta_J) <= FAST_TOL
        assert abs(fast.eta_M[0] - res.eta_M) <= FAST_TOL
    # a pose out of reach: the per-pose function refuses it by name, the batch scores it 0
    far = Workspace(np.array([[0.0, 0.0, 2.0]]))
    with pytest.raises(UnreachablePoseError, match="unreachable"):
        jacobian(d, far.positions[0])
    out = global_indices(d, far)
    assert out.inv_kJ[0] == 0.0 and out.inv_kM[0] == 0.0


def _segment_pairs(n: int, parallel: int) -> np.ndarray:
    """n random segment pairs (n, 4, 3) as a1, b1, a2, b2 in general position, the first
    `parallel` of them parallel."""
    pts = np.random.default_rng(8).normal(size=(n, 4, 3))
    pts[:parallel, 3] = pts[:parallel, 2] + (pts[:parallel, 1] - pts[:parallel, 0])
    return pts


def test_segment_distance_against_exact_arithmetic(tool):
    # rational arithmetic on the same float inputs (tools/capsule_distances.py): the only
    # rounding left in the reference is the final square root
    exact_sq = tool("capsule_distances")._exact_sq
    pts = _segment_pairs(100, 10)
    d = segment_distance(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3])
    exact = np.array([math.sqrt(exact_sq(*p)) for p in pts])
    assert np.abs(d - exact).max() <= SEGMENT_EXACT_TOL


def test_segment_distance_against_numerical_minimum():
    # a method that shares nothing with the closed form: L-BFGS-B from five starts
    pts = _segment_pairs(20, 2)
    d = segment_distance(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3])
    for k in range(len(pts)):
        a1, b1, a2, b2 = pts[k]

        def f(st, a1=a1, b1=b1, a2=a2, b2=b2):
            return np.linalg.norm(a1 + st[0] * (b1 - a1) - a2 - st[1] * (b2 - a2))

        best = min(
            minimize(f, s0, bounds=[(0, 1), (0, 1)], method="L-BFGS-B", tol=MINIMIZE_TOL).fun
            for s0 in ([0.5, 0.5], [0, 0], [1, 1], [0, 1], [1, 0])
        )
        assert d[k] <= best + SEGMENT_ROUNDING
        assert d[k] >= best - OPTIMISER_GAP


def test_paper_interference_pairs_ignore_meeting_joints():
    d = Design.from_gamma(PAPER_DESIGN_60)
    every = global_indices(d, settings=settings_for(d, grid=3))
    paper = global_indices(
        d, settings=settings_for(d, grid=3, limits=ConstraintLimits(interference="paper"))
    )
    # the joints of legs 2 and 3 are 28 µm apart: every-pair checking must fail there
    assert every.margins["rod_clearance"] < 0 and "rod_clearance" in every.failing
    assert paper.margins["rod_clearance"] > 0 and "arm_clearance" not in paper.margins


def test_infeasible_designs_are_named_and_finite():
    # arms too short to reach the top of the cube; a tiny platform near the singular limit
    g = np.array([[0.30, 0.10, 20.0, 0.15, 0.20], [0.15, 0.15, 120.0, 0.25, 0.45]])
    res = evaluate_gammas(g, IndexSettings(grid=5))
    assert np.all(np.isfinite(res.eta_J)) and np.all(np.isfinite(res.margins))
    names = dict(zip(res.constraint_names, res.margins[0], strict=True))
    assert names["reach"] < 0 and not res.feasible[0]
    d = Design.from_gamma(g[0])
    r = global_indices(d, settings=settings_for(d, grid=5))
    assert "reach" in r.failing and not r.feasible
    assert np.all(np.isfinite(r.inv_kJ))


@pytest.mark.parametrize(
    "gamma",
    [
        (0.15, 0.15, 119.0, 0.2, 0.2),  # l1 = l2: at z = 0 each leg reaches at every θ
        (0.2, 0.2, 60.0, 0.25, 0.4),  # l1 != l2: at z = 0 no leg reaches
    ],
)
def test_platform_joints_on_the_motor_axes_score_alike_and_never_nan(gamma):
    # r_P = r_B and θ_B = θ_P: at the box's z = 0 poses the platform joints lie on the motor
    # axes (ρ = 0 in eq. 13), where the kernel gave NaN margins and the numpy route raised
    settings = IndexSettings(box=((-0.05, -0.05, 0.0), (0.05, 0.05, 0.3)), grid=3)
    g = np.array([gamma])
    fast, ref = (evaluate_gammas(g, settings, backend=b) for b in ("numba", "numpy"))
    assert not np.isnan(fast.margins).any() and not fast.feasible[0]
    for a, b in ((fast.eta_J, ref.eta_J), (fast.eta_M, ref.eta_M), (fast.margins, ref.margins)):
        assert np.allclose(a, b, rtol=0.0, atol=FAST_TOL)
        assert np.array_equal(np.isinf(a), np.isinf(b))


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


def test_workspace_grid_and_cap():
    ws = Workspace.paper_cube(11)
    assert ws.size == 1331 and ws.grid == (11, 11, 11)
    assert ws.positions[:, 2].min() == 0.25 and ws.positions[:, 2].max() == 0.35
    assert np.isclose(ws.positions[:, 0].max(), 0.05)
    n = round(MAX_POSES ** (1 / 3)) + 2
    with pytest.raises(InvalidInputError, match="over the cap"):
        Workspace.paper_cube(n)
    tilted = Workspace.paper_cube(2, max_tilt_deg=5, tilt_steps=3)
    assert tilted.size == 8 * 9
    # each of the 8 positions at the 9 tilts R = Ry(b) Rx(a), a, b in {-5, 0, 5} deg, built
    # here by scipy as intrinsic Y-X Euler angles
    grid = [(b, a) for b in (-5, 0, 5) for a in (-5, 0, 5)]
    tilts = Rotation.from_euler("YX", grid, degrees=True).as_matrix()
    match = np.abs(tilted.rotations[:, None] - tilts[None]).max(axis=(-2, -1)) <= TILT_MATRIX_TOL
    assert np.all(match.sum(axis=1) == 1) and np.all(match.sum(axis=0) == 8)


def test_bad_settings():
    with pytest.raises(InvalidInputError, match="interference"):
        ConstraintLimits(interference="some")
    with pytest.raises(InvalidInputError, match="mass_model"):
        IndexSettings(mass_model="lumped")
    with pytest.raises(InvalidInputError, match="backend"):
        evaluate_gammas(paper_box_gammas(1, 0), backend="fortran")


#: The box is off-centre in y, so few poses have their mirror image in it: the optimiser's
#: loop must score the rest pose by pose and still give what scoring every pose gives.
OFF_CENTRE_BOX = ((-0.04, -0.01, 0.26), (0.03, 0.05, 0.34))


def test_a_box_workspace_scores_alike_on_every_path():
    settings = IndexSettings(grid=4, box=OFF_CENTRE_BOX)
    ws = settings.workspace()
    assert ws.size == 64 and np.allclose(ws.bounds, OFF_CENTRE_BOX)
    g = paper_box_gammas(6, 3)
    loop = evaluate_gammas(g, settings)
    every = evaluate_gammas(g, settings, mirror=False, backend="numpy")
    assert np.abs(loop.eta_J - every.eta_J).max() <= FAST_TOL
    d = Design.from_gamma(g[1])
    one = global_indices(d, settings=settings_for(d, grid=4, box=OFF_CENTRE_BOX))
    assert np.allclose(one.workspace.positions, ws.positions)
    assert abs(one.eta_M - loop.eta_M[1]) <= FAST_TOL
    assert one.summary()["box"] == [list(OFF_CENTRE_BOX[0]), list(OFF_CENTRE_BOX[1])]


def test_box_settings_read_back_from_json_are_equal_and_hashable():
    import json
    from dataclasses import asdict

    settings = IndexSettings(box=OFF_CENTRE_BOX)
    back = json.loads(json.dumps(asdict(settings)))
    back["limits"] = ConstraintLimits(**back["limits"])
    again = IndexSettings(**back)  # the box arrives as lists
    assert again == settings and hash(again) == hash(settings)


@pytest.mark.parametrize(
    ("box", "fragment"),
    [
        (((0, 0, 0.3), (0, 0, 0.2)), "need finite lower <= upper"),
        (((0, 0), (0, 0)), "need three coordinates"),
        (((0, 0, float("nan")), (0, 0, 0.3)), "need finite lower <= upper"),
        ((0.1, 0.2, 0.3), "need (lower, upper) corners"),
    ],
)
def test_bad_box_is_named(box, fragment):
    with pytest.raises(InvalidInputError) as err:
        IndexSettings(box=box)
    assert fragment in str(err.value)


def test_position_indices_take_the_worst_orientation_pose_by_pose():
    from hexa_pin.indices import position_indices
    from hexa_pin.workspace import tilt_set

    design = Design.from_gamma(PAPER_DESIGN_60)
    pos = np.array([[0.0, 0.0, 0.3], [0.04, -0.02, 0.26], [-0.05, 0.05, 0.35]])
    flat = IndexSettings(grid=3)
    kj0, km0 = position_indices(design, pos, flat)
    at_identity = global_indices(design, Workspace(pos), flat, backend="numpy")
    np.testing.assert_array_equal(kj0, at_identity.inv_kJ)
    np.testing.assert_array_equal(km0, at_identity.inv_kM)

    tilted = IndexSettings(grid=3, max_tilt_deg=8.0, tilt_steps=3)
    assert tilted.orientations == 9 and flat.orientations == 1
    kj, km = position_indices(design, pos, tilted)
    per_rotation = [global_indices(design, Workspace(pos, np.broadcast_to(r, (3, 3, 3))), flat,
                                   backend="numpy") for r in tilt_set(8.0, 3)]
    np.testing.assert_array_equal(kj, np.min([g.inv_kJ for g in per_rotation], axis=0))
    np.testing.assert_array_equal(km, np.min([g.inv_kM for g in per_rotation], axis=0))
    # the odd tilt grid holds identity: the worst is at most, and here below, its value
    assert np.all(kj <= kj0) and np.any(kj < kj0) and np.all(km <= km0)
