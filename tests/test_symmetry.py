import numpy as np
import pytest
from helpers import paper_box_gammas

from hexa_pin import Design
from hexa_pin.families.hexa.constraints import ALL_PAIRS, PAPER_ROD_PAIRS, ConstraintLimits
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import IndexSettings, evaluate_gammas, global_indices, settings_for
from hexa_pin.indices.symmetry import MIRROR, is_mirror_symmetric, mirror_classes

#: A pose and its mirror image are computed by different roundings of the same formulas:
#: their 1/k and margins agree to ~1e-13 (1/k_M of near-singular poses, where M J's
#: conditioning amplifies rounding, is the worst); this leaves a factor 100.
MIRROR_TOL = 1e-11
#: The grid's middle y [m], linspace's middle value of [-0.05, 0.05], is 0 or a few 1e-17 m
#: off (see `symmetry.POSE_TOL`); the next plane of poses is 0.1/(n - 1) m away.
ON_PLANE_TOL = 1e-15
#: y → -y moves the poses on the faces y = ±0.05 m by 0.1 m: a largest move above 0.09 m
#: says the mirrored workspace is another set of poses, not the same one.
MIRROR_MOVES_M = 0.09


def test_paper_cube_is_scored_on_half_its_planes():
    for n in (1, 2, 9, 10):
        ws = Workspace.paper_cube(n)
        c = mirror_classes(ws)
        assert c.weights.sum() == ws.size
        assert c.poses.size == n * n * ((n + 1) // 2)
        # the pose of lower index of each pair, in the meshgrid's order: y <= 0
        assert np.all(ws.positions[c.poses, 1] <= ON_PLANE_TOL)
        on_plane = np.abs(ws.positions[c.poses, 1]) < ON_PLANE_TOL
        assert np.array_equal(c.weights == 1.0, on_plane)


def test_workspace_without_mirror_images_is_scored_pose_by_pose():
    ws = Workspace.box([-0.05, -0.02, 0.25], [0.05, 0.05, 0.35], 4)
    c = mirror_classes(ws)
    assert np.array_equal(c.poses, np.arange(ws.size)) and np.all(c.weights == 1.0)
    # a tilt about x turns into the opposite tilt: a tilted cube pairs (y, a) with (-y, -a)
    tilted = Workspace.paper_cube(3, max_tilt_deg=5.0, tilt_steps=3)
    c = mirror_classes(tilted)
    fixed = 9 * 3  # on y = 0 and not tilted about x
    assert c.weights.sum() == tilted.size and c.poses.size == (tilted.size + fixed) // 2


def test_repeated_poses_are_not_paired_unevenly():
    p, q = [0.01, 0.02, 0.30], [0.01, -0.02, 0.30]
    c = mirror_classes(Workspace(np.array([p, p, q])))
    assert np.array_equal(c.poses, [0, 1, 2]) and np.all(c.weights == 1.0)
    c = mirror_classes(Workspace(np.array([p, q, [0.0, 0.0, 0.3]])))
    assert np.array_equal(c.poses, [0, 2]) and np.array_equal(c.weights, [2.0, 1.0])


def test_mirrored_poses_score_alike(layout):
    # the claim the reduction rests on, checked on the numpy reference, pose by pose
    ws = Workspace.paper_cube(3, max_tilt_deg=6.0, tilt_steps=2)
    mirrored = Workspace(ws.positions @ MIRROR, MIRROR @ ws.rotations @ MIRROR)
    for gamma in paper_box_gammas(4, 3):
        d = Design.from_gamma(gamma, layout=layout)
        a, b = global_indices(d, ws), global_indices(d, mirrored)
        assert np.abs(a.inv_kJ - b.inv_kJ).max() <= MIRROR_TOL
        assert np.abs(a.inv_kM - b.inv_kM).max() <= MIRROR_TOL
        for name, m in a.pose_margins.items():
            assert np.abs(m - b.pose_margins[name]).max() <= MIRROR_TOL, name
    # and it is not vacuous: the mirrored workspace is a different set of poses
    assert np.abs(ws.positions[:, 1] - mirrored.positions[:, 1]).max() > MIRROR_MOVES_M


@pytest.mark.slow
@pytest.mark.parametrize(
    "settings",
    [
        IndexSettings(grid=5),
        IndexSettings(grid=4, layout="tangential", mass_model="paper"),
        IndexSettings(grid=3, max_tilt_deg=6.0, tilt_steps=3, mode="plus"),
        IndexSettings(grid=3, limits=ConstraintLimits(interference="paper")),
    ],
    ids=["radial", "tangential-paper-mass", "tilted-plus", "paper-pairs"],
)
@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_mirror_reduction_equals_every_pose(settings, backend):
    g = paper_box_gammas(30, 5)
    half = evaluate_gammas(g, settings, backend=backend)
    full = evaluate_gammas(g, settings, backend=backend, mirror=False)
    for name in ("eta_J", "eta_M", "margins"):
        assert np.abs(getattr(half, name) - getattr(full, name)).max() <= MIRROR_TOL, name
    assert np.array_equal(half.feasible, full.feasible)


def test_symmetry_check_of_designs_and_pairs():
    for layout in ("radial", "tangential"):
        geom = Geometry.from_gammas(paper_box_gammas(5, 7), layout)
        assert is_mirror_symmetric(geom, ALL_PAIRS)
        assert is_mirror_symmetric(geom, PAPER_ROD_PAIRS)
        assert not is_mirror_symmetric(geom, [(0, 2)])  # its image (1, 5) is not checked
    base = geom.base.copy()
    base[3, 2, 0] += 1e-6
    moved = Geometry(**{**geom.__dict__, "base": base})
    assert not is_mirror_symmetric(moved, ALL_PAIRS)
    d = Design.from_gamma(paper_box_gammas(1, 8)[0])
    assert is_mirror_symmetric(Geometry.of(d), settings_for(d).limits.rod_pairs)
