"""The backtracking line search of the Gauss–Newton solves on a closed chain (projection
onto the closures, assembly at a pose)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Halvings of a Gauss–Newton step before it counts as making no progress (2⁻³⁰ of it).
BACKTRACK_HALVINGS = 30


def backtrack(model: pin.Model, q: Array, step: Array, r: Array,
              residual: Callable[[Array], Array]) -> tuple[Array, Array] | None:
    """The first of step, step/2, step/4, ... (`BACKTRACK_HALVINGS` at most) from q whose
    residual is smaller than r's (2-norm): (the new q, its residual), or None if none is."""
    norm = float(np.linalg.norm(r))
    step = np.array(step, dtype=float)
    for _ in range(BACKTRACK_HALVINGS):
        trial = pin.integrate(model, q, step)
        r_trial = residual(trial)
        if np.linalg.norm(r_trial) < norm:
            return trial, r_trial
        step *= 0.5
    return None
