"""The report's building blocks: the paper's data, the comparisons, the claims."""

from __future__ import annotations

import numpy as np
import pytest

from hexa_pin import paper
from hexa_pin.design import Design
from hexa_pin.indices import IndexSettings, evaluate_gammas, global_indices, settings_for
from hexa_pin.indices.maps import PlaneMaps, plane_maps
from hexa_pin.paper import PAPER_DESIGN_60
from hexa_pin.report import claims, compare
from hexa_pin.workspace import Workspace

#: Two independent evaluations of the same local index (the map's batched numpy path and a
#: one-pose call; the numba kernel and the numpy path) agree to rounding.
SAME_NUMBER_TOL = 1e-9


def test_paper_data_is_self_consistent():
    assert [r.rank for r in paper.TABLE2] == [1, 2, 3, 59, 60, 61, 118, 119, 120]
    assert paper.map_design().gamma == PAPER_DESIGN_60  # two copies of the paper's numbers
    eta_j = [r.eta_J for r in paper.TABLE2]
    assert eta_j == sorted(eta_j)  # Table 2 is sorted by eta_J
    assert paper.table2_ranges()["eta_M"] == (0.0695, 0.0802)


def test_paper_trend_statements_hold_on_table2():
    """The statistics we apply to our fronts confirm the paper's words on its own rows."""
    checks = compare.trend_checks(compare.paper_front_trends())
    assert all(checks.values()), checks


def test_plane_map_centre_equals_a_one_pose_evaluation():
    d = Design.from_gamma(PAPER_DESIGN_60, layout="tangential", mode="plus")
    s = settings_for(d)
    maps = plane_maps(d, s, n=5)
    for k, z in enumerate(paper.MAP_PLANES_Z):
        one = global_indices(d, Workspace(np.array([[0.0, 0.0, z]])), s)
        assert abs(maps.inv_kJ[k, 2, 2] - one.eta_J) <= SAME_NUMBER_TOL
        assert abs(maps.inv_kM[k, 2, 2] - one.eta_M) <= SAME_NUMBER_TOL
    corner = global_indices(d, Workspace(np.array([[-0.05, 0.05, 0.25]])), s)
    assert abs(maps.inv_kJ[0, 0, -1] - corner.eta_J) <= SAME_NUMBER_TOL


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


def test_variants_change_what_they_name():
    gamma = paper.map_design().gamma
    base = compare.settings_of(IndexSettings(), "radial", "minus", compare.variant("baseline"),
                               gamma)
    assert base == IndexSettings()
    rb = compare.settings_of(IndexSettings(grid=3), "tangential", "plus",
                             compare.variant("length_rB"), gamma)
    assert rb.length == gamma[0] and rb.grid == 3 and rb.layout == "tangential"
    ip = compare.settings_of(IndexSettings(), "radial", "minus",
                             compare.variant("interference_paper"), gamma)
    assert ip.limits.interference == "paper"


def test_table2_matches_a_direct_evaluation():
    rows = compare.table2("tangential", "plus", compare.variant("length_none"),
                          IndexSettings(grid=3))
    direct = evaluate_gammas(paper.table2_gammas(),
                             IndexSettings(layout="tangential", mode="plus", grid=3, length=1.0),
                             backend="numpy")
    got = np.array([r.eta_J for r in rows])
    assert np.max(np.abs(got - direct.eta_J)) <= SAME_NUMBER_TOL
    assert [r.feasible for r in rows] == list(direct.feasible)


def test_touching_pairs_sees_meeting_platform_joints():
    """At θ_P ≈ 120° the platform joints of legs 2 and 3 are 28 µm apart, so their rods touch."""
    d = Design.from_gamma(PAPER_DESIGN_60, layout="radial", mode="minus")
    pairs = compare.touching_pairs(d, Workspace.paper_cube(3))
    rods = {tuple(p["legs"]) for p in pairs if p["link"] == "rod"}
    assert {(1, 6), (2, 3), (4, 5)} <= rods
    assert not any(p["checked_by_paper"] for p in pairs if tuple(p["legs"]) == (2, 3))
    far = Design.from_gamma((0.25, 0.12, 60.0, 0.2, 0.4), layout="radial", mode="minus")
    assert compare.touching_pairs(far, Workspace.paper_cube(3)) == []


def test_front_trends_on_a_synthetic_front():
    n = 8
    t = np.linspace(0.0, 1.0, n)
    gammas = np.column_stack([0.15 + 0.1 * t, np.full(n, 0.149), np.full(n, 119.9),
                              np.full(n, 0.25), 0.3 + 0.1 * t])
    eta_j, eta_m = 0.5 - 0.1 * t, 0.06 + 0.02 * t
    tr = compare.front_trends(gammas, eta_j, eta_m)
    assert tr["size"] == n and tr["eta_J"] == pytest.approx([0.4, 0.5])
    assert tr["parameters"]["r_B"]["spearman_eta_M"] == pytest.approx(1.0)
    assert tr["parameters"]["r_P"]["spearman_eta_M"] is None  # constant column
    assert all(compare.trend_checks(tr).values())
    tr["parameters"]["l2"]["spearman_eta_M"] = -1.0
    assert compare.trend_checks(tr)["l2 raises eta_M, lowers eta_J"] is False


def _rows(scale: float) -> list[dict]:
    return [{"rank": r.rank, "paper_eta_J": r.eta_J, "paper_eta_M": r.eta_M,
             "eta_J": r.eta_J * scale, "eta_M": r.eta_M * scale, "feasible": True,
             "failing": []} for r in paper.TABLE2]


def _maps(scale: float) -> dict:
    return {"centre_inv_kJ": [v * scale for v in paper.CENTRE_INV_KJ],
            "centre_inv_kM": [v * scale for v in paper.CENTRE_INV_KM],
            "min_inv_kJ": paper.MIN_INV_KJ * scale, "min_inv_kJ_z": 0.25,
            "min_inv_kJ_at_corner": True, "max_inv_kJ_z": 0.25, "max_inv_kJ_at_centre": True,
            "highest_mean_inv_kJ_z": 0.35, "centre_inv_kM_falls_with_height": True}


def test_claims_hold_for_the_papers_own_numbers_and_fail_beyond_tolerance():
    assert all(c.holds for c in claims.value_checks(_rows(1.0), _maps(1.0)))
    inside = 1.0 + 0.5 * compare.AGREEMENT_REL_TOL
    assert all(c.holds for c in claims.value_checks(_rows(inside), _maps(inside)))
    outside = 1.0 + 2.0 * compare.AGREEMENT_REL_TOL
    numeric = [c for c in claims.value_checks(_rows(outside), _maps(outside))
               if c.worst_rel_diff is not None]
    assert numeric and not any(c.holds for c in numeric)
    assert all(c.worst_rel_diff == pytest.approx(outside - 1.0) for c in numeric)


def test_front_checks_without_a_front_are_not_applicable():
    trend = {k: None for k in compare.trend_checks(compare.paper_front_trends())}
    assert all(c.holds is None for c in claims.front_checks(None, trend))


def test_selected_rows_pick_like_table2():
    n = 20
    g = np.arange(n * 5, dtype=float).reshape(n, 5)
    rows = compare.selected_rows(g, np.arange(n) / n, np.arange(n) / n)
    assert [r["rank"] for r in rows] == [1, 2, 3, 10, 11, 12, 18, 19, 20]
    assert rows[3]["gamma"] == g[9].tolist()
    assert [r["rank"] for r in compare.selected_rows(g[:2], np.zeros(2), np.zeros(2))] == [1, 2]
