"""`hexa_pin.families.hexa.constraints`: the segment distance of the link clearances, the checked
pairs."""

import math

import numpy as np
import pytest
from scipy.optimize import minimize

from hexa_pin import PAPER_DESIGN_60, Design
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import ConstraintLimits, segment_distance
from hexa_pin.indices import global_indices, settings_for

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


def _general_pairs(n: int, parallel: int) -> np.ndarray:
    """n random segment pairs (n, 4, 3) as a1, b1, a2, b2 in general position, the first
    `parallel` of them parallel."""
    pts = np.random.default_rng(8).normal(size=(n, 4, 3))
    pts[:parallel, 3] = pts[:parallel, 2] + (pts[:parallel, 1] - pts[:parallel, 0])
    return pts


def test_segment_distance_against_exact_arithmetic(tool):
    # rational arithmetic on the same float inputs (tools/capsule_distances.py): the only
    # rounding left in the reference is the final square root
    exact_sq = tool("capsule_distances")._exact_sq
    pts = _general_pairs(100, 10)
    d = segment_distance(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3])
    exact = np.array([math.sqrt(exact_sq(*p)) for p in pts])
    assert np.abs(d - exact).max() <= SEGMENT_EXACT_TOL


def test_segment_distance_against_numerical_minimum():
    # a method that shares nothing with the closed form: L-BFGS-B from five starts
    pts = _general_pairs(20, 2)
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


def test_unknown_interference_pairs_are_refused():
    with pytest.raises(InvalidInputError, match="interference"):
        ConstraintLimits(interference="some")
