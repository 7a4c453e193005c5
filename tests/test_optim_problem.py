"""`hexa_pin.optim.problem`: the pymoo problem's signs, scales, chunks and bounds."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import stub_problem
from optim_stub import evaluate

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.optim import HexaProblem
from hexa_pin.optim.problem import CHUNK_ROWS

#: G is the same division -margin / scale the test does (scales 0.2 and 30° in radians):
#: equal to the bit as seen; 1e-15 allows a few ulps of difference in the scale.
G_SCALE_TOL = 1e-15

def test_problem_signs_and_scales() -> None:
    p = stub_problem()
    rng = np.random.default_rng(0)
    X = rng.uniform(PAPER_LOWER, PAPER_UPPER, size=(3 * CHUNK_ROWS + 5, 5))
    out = p.evaluate(X, return_as_dictionary=True)
    ref = evaluate(X)
    np.testing.assert_array_equal(out["F"], -np.column_stack([ref.eta_J, ref.eta_M]))
    np.testing.assert_array_equal(out["G"] <= 0.0, ref.margins >= 0.0)
    # inv_kJ scaled by its 0.2 limit, the joint angle by 30°
    np.testing.assert_allclose(out["G"][:, 0], -ref.margins[:, 0] / 0.2, rtol=G_SCALE_TOL)
    np.testing.assert_allclose(
        out["G"][:, 1], -ref.margins[:, 1] / np.radians(30.0), rtol=G_SCALE_TOL
    )

def test_chunked_real_evaluation_is_exact() -> None:
    from hexa_pin.indices import IndexSettings, evaluate_gammas

    settings = IndexSettings(grid=2)
    p = HexaProblem(settings=settings)
    X = np.random.default_rng(1).uniform(PAPER_LOWER, PAPER_UPPER, size=(2 * CHUNK_ROWS + 3, 5))
    values, margins = p.evaluate_raw(X)
    ref = evaluate_gammas(X, settings)
    np.testing.assert_array_equal(values[:, 0], ref.eta_J)
    np.testing.assert_array_equal(values[:, 1], ref.eta_M)
    np.testing.assert_array_equal(margins, ref.margins)
    assert p.constraint_names == ref.constraint_names

@pytest.mark.parametrize(
    ("lower", "upper"),
    [
        (PAPER_LOWER, PAPER_LOWER),  # empty box
        (PAPER_LOWER, np.r_[PAPER_UPPER[:2], 130.0, PAPER_UPPER[3:]]),  # θ_P > 120°
        (np.r_[-0.1, PAPER_LOWER[1:]], PAPER_UPPER),  # negative length
    ],
)
def test_bad_bounds(lower: np.ndarray, upper: np.ndarray) -> None:
    with pytest.raises(InvalidInputError):
        stub_problem(lower=lower, upper=upper)
