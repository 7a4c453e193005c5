import numpy as np
import pytest
from helpers import paper_box_gammas
from tolerances import FAST_TOL

from hexa_pin import PAPER_DESIGN_60, Design
from hexa_pin.errors import InvalidInputError, UnreachablePoseError
from hexa_pin.families.hexa.constraints import ConstraintLimits
from hexa_pin.families.hexa.kinematics import jacobian
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import (
    IndexSettings,
    evaluate_gammas,
    global_indices,
    settings_for,
)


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


def test_an_unknown_backend_is_refused():
    # the settings' own refusals are in test_indices_settings.py and test_constraints.py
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


def test_position_indices_take_the_worst_orientation_pose_by_pose():
    from hexa_pin.families.hexa.workspace import tilt_set
    from hexa_pin.indices import position_indices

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
