"""`hexa_pin.checks.verify`: the report of the analytic model against Pinocchio."""

import numpy as np

from hexa_pin.checks.verify import Tolerances, verify
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60


def test_same_seed_same_report():
    designs = [Design.from_gamma(PAPER_DESIGN_60)]
    a = verify(designs, 8, np.random.default_rng(3), orientation_deg=3.0).to_dict()
    b = verify(designs, 8, np.random.default_rng(3), orientation_deg=3.0).to_dict()
    assert a == b and a["passed"] and a["poses"] == 8

def test_tolerance_breach_fails_the_report():
    strict = Tolerances(jacobian=0.0)
    report = verify([Design.from_gamma(PAPER_DESIGN_60)], 4, np.random.default_rng(0),
                    tolerances=strict)
    assert not report.passed
    assert report.failures[0].startswith("jacobian_max_rel_err=")
