"""`hexa_pin.optim.archive`: the constrained domination the archive keeps its front by."""

from __future__ import annotations

import numpy as np

from hexa_pin.optim.archive import constraint_dominates


def test_constraint_domination_is_feasibility_first() -> None:
    good, bad = np.array([0.0, 0.0]), np.array([-1.0, -1.0])
    assert constraint_dominates(good, 0.0, bad, 0.1)  # feasible beats better-but-infeasible
    assert constraint_dominates(bad, 0.1, good, 0.2)  # less violation wins
    assert constraint_dominates(bad, 0.0, good, 0.0)
    assert not constraint_dominates(good, 0.0, good, 0.0)
