"""The Gauss–Newton solve on a closed chain (projection onto the closures, assembly at a
pose): its backtracking line search and its final polish."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Halvings of a Gauss–Newton step before it counts as making no progress (2⁻³⁰ of it).
BACKTRACK_HALVINGS = 30
#: Full Gauss–Newton steps taken once the gaps are below a solve's tolerance, each kept only
#: if it shrinks the residual: convergence is quadratic there, so from the 1e-13 m the
#: solves stop at one step reaches rounding (~1e-16 m; a second changed no row's worst
#: error at 200 poses), and what is compared at a configuration is exact to rounding.
POLISH_STEPS = 1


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


def polish(model: pin.Model, q: Array, r: Array, step_at: Callable[[Array, Array], Array],
           residual: Callable[[Array], Array]) -> tuple[Array, Array]:
    """Up to `POLISH_STEPS` full steps `step_at(q, r)` from a converged q, each kept only if
    it shrinks the residual (2-norm): the final (q, r)."""
    for _ in range(POLISH_STEPS):
        trial = pin.integrate(model, q, step_at(q, r))
        r_trial = residual(trial)
        if not np.linalg.norm(r_trial) < np.linalg.norm(r):
            break
        q, r = trial, r_trial
    return q, r


def solve(model: pin.Model, q: Array, step_at: Callable[[Array, Array], Array],
          residual: Callable[[Array], Array], tol: float, max_iter: int,
          polished: bool = True) -> tuple[Array, Array, bool]:
    """Gauss–Newton from q with `backtrack`ed steps `step_at(q, r)` until every entry of the
    residual is below `tol` (then `polish`ed unless `polished` is False), or `max_iter`
    steps, or no step shrinks it: (the last q, its residual, whether it converged)."""
    r = residual(q)
    for _ in range(max_iter):
        if np.max(np.abs(r)) < tol:
            return (*polish(model, q, r, step_at, residual), True) if polished else (q, r, True)
        found = backtrack(model, q, step_at(q, r), r, residual)
        if found is None:
            break
        q, r = found
    return q, r, False
