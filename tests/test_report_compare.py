"""`hexa_pin.report.compare`: the paper's tables and trends set beside ours."""

from __future__ import annotations

import numpy as np
import pytest
from tolerances import FAST_TOL

from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import IndexSettings, evaluate_gammas
from hexa_pin.report import compare


def test_paper_trend_statements_hold_on_table2():
    """The statistics we apply to our fronts confirm the paper's words on its own rows."""
    checks = compare.trend_checks(compare.paper_front_trends())
    assert all(checks.values()), checks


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
    assert np.max(np.abs(got - direct.eta_J)) <= FAST_TOL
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


def test_selected_rows_pick_like_table2():
    n = 20
    g = np.arange(n * 5, dtype=float).reshape(n, 5)
    rows = compare.selected_rows(g, np.arange(n) / n, np.arange(n) / n)
    assert [r["rank"] for r in rows] == [1, 2, 3, 10, 11, 12, 18, 19, 20]
    assert rows[3]["gamma"] == g[9].tolist()
    assert [r["rank"] for r in compare.selected_rows(g[:2], np.zeros(2), np.zeros(2))] == [1, 2]
