"""`hexa_pin.checks.verify`: the report of the analytic model against Pinocchio."""

import numpy as np
import pytest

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


def test_the_rows_are_the_batterys_on_the_analytic_model(monkeypatch):
    """verify runs the battery on the Hexa's analytic model: the paper's M given as the model's
    fails the exact-M and energy rows (by ~1e-4, the rods' spin) and nothing else moves."""
    from hexa_pin.families.hexa import battery_model
    from hexa_pin.families.hexa.mass_matrix import mass_matrix

    designs = [Design.from_gamma(PAPER_DESIGN_60)]
    good = verify(designs, 6, np.random.default_rng(1))
    monkeypatch.setattr(battery_model.HexaBatteryModel, "mass_matrix",
                        lambda self, x, R: mass_matrix(self.design, x, R, model="paper"))
    bad = verify(designs, 6, np.random.default_rng(1))
    assert good.passed and not bad.passed
    failed = {f.split("=")[0] for f in bad.failures}
    assert failed == {"mass_exact_max_rel_err", "energy_max_rel_err"}, bad.failures
    assert bad.mass_exact_max_rel_err > 1e-6
    assert bad.jacobian_max_rel_err == good.jacobian_max_rel_err


def test_an_ik_off_by_a_microradian_fails_the_closure_row(monkeypatch):
    """The closure row holds the model's IK against Pinocchio's own assembly at each pose,
    which starts from the closed-form assembly but is not it."""
    from hexa_pin.families.hexa import battery_model

    original = battery_model.HexaBatteryModel.inverse_kinematics
    monkeypatch.setattr(battery_model.HexaBatteryModel, "inverse_kinematics",
                        lambda self, x, R: original(self, x, R) + 1e-6)
    report = verify([Design.from_gamma(PAPER_DESIGN_60)], 6, np.random.default_rng(1))
    assert {f.split("=")[0] for f in report.failures} == {"closure_residual_max"}
    assert report.closure_residual_max == pytest.approx(1e-6, rel=1e-3)
