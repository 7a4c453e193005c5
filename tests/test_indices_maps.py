"""`hexa_pin.indices.maps`: the paper's plane maps of 1/k and what their summary finds."""

import numpy as np
from tolerances import FAST_TOL

from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import global_indices, settings_for
from hexa_pin.indices.maps import PlaneMaps, plane_maps


def test_plane_map_centre_equals_a_one_pose_evaluation():
    d = Design.from_gamma(PAPER_DESIGN_60, layout="tangential", mode="plus")
    s = settings_for(d)
    maps = plane_maps(d, s, n=5)
    for k, z in enumerate(paper.MAP_PLANES_Z):
        one = global_indices(d, Workspace(np.array([[0.0, 0.0, z]])), s)
        assert abs(maps.inv_kJ[k, 2, 2] - one.eta_J) <= FAST_TOL
        assert abs(maps.inv_kM[k, 2, 2] - one.eta_M) <= FAST_TOL
    corner = global_indices(d, Workspace(np.array([[-0.05, 0.05, 0.25]])), s)
    assert abs(maps.inv_kJ[0, 0, -1] - corner.eta_J) <= FAST_TOL

def test_map_summary_finds_extremes():
    d = Design.from_gamma(PAPER_DESIGN_60)
    kj = np.full((3, 5, 5), 0.5)
    kj[0, 0, 4] = 0.1  # smallest: a corner of the first plane
    kj[2, 2, 2] = 0.9  # largest: centre of the last plane
    km = np.stack([np.full((5, 5), v) for v in (0.3, 0.2, 0.1)])
    axis = np.linspace(-0.05, 0.05, 5)
    s = PlaneMaps(d, np.array(paper.MAP_PLANES_Z), axis, axis, kj, km).summary()
    assert s["min_inv_kJ"] == 0.1 and s["min_inv_kJ_at_corner"] and s["min_inv_kJ_z"] == 0.25
    assert s["min_inv_kJ_xy"] == [-0.05, 0.05]
    assert s["max_inv_kJ_at_centre"] and s["max_inv_kJ_z"] == 0.35
    assert s["centre_inv_kM_falls_with_height"]
    assert s["highest_mean_inv_kJ_z"] == 0.35
