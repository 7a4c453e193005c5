"""`hexa_pin.report.claims`: the paper's statements checked against our numbers."""

import pytest

from hexa_pin.families.hexa import paper
from hexa_pin.report import claims, compare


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
