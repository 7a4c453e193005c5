"""The global archive: feasible, non-dominated designs among everything evaluated so far.

Shared by the Bees Algorithm (its own archive, the paper's "global non-dominated archive")
and the run driver (which keeps the same archive for any algorithm, so NSGA-II's output and
the comparison are judged on the same footing: the best designs ever evaluated).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pymoo.indicators.hv import HV
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

#: Reference point of the run's own hypervolume for the paper's objectives, in objective
#: space F = -η: η_J = η_M = 0, the worst value an index can take. Fixed, so the history of
#: every run (and of a resumed one) is on one scale; other objectives take theirs from
#: `hexa_pin.optim.objectives` (`hv_reference`); the comparison tool uses its own
#: normalised reference.
RUN_HV_REFERENCE = (0.0, 0.0)


def nondominated(F: NDArray[np.float64]) -> NDArray[np.intp]:
    """Indices of the non-dominated rows of F (minimisation); equal rows all stay."""
    if len(F) == 0:
        return np.empty(0, dtype=np.intp)
    front = NonDominatedSorting().do(F, only_non_dominated_front=True)
    return np.sort(np.asarray(front, dtype=np.intp))


def best_set(F: NDArray[np.float64], CV: NDArray[np.float64]) -> NDArray[np.intp]:
    """Feasibility-first best rows: the non-dominated feasible ones if any are feasible,
    else those of least total violation."""
    feasible = np.flatnonzero(CV <= 0.0)
    if feasible.size:
        return feasible[nondominated(F[feasible])]
    return np.flatnonzero(CV == CV.min())


def constraint_dominates(
    fa: NDArray[np.float64], cva: float, fb: NDArray[np.float64], cvb: float
) -> bool:
    """Deb's constraint domination: feasible beats infeasible, less violation beats more,
    and among feasible designs Pareto dominance decides."""
    if cva > 0.0 or cvb > 0.0:
        return cva < cvb
    return bool(np.all(fa <= fb) and np.any(fa < fb))


def order_front(X: NDArray[np.float64], F: NDArray[np.float64]) -> NDArray[np.intp]:
    """A deterministic order for a front (F[:, 0] then F[:, 1] then X), duplicates in X
    removed: the indices to keep."""
    if len(X) == 0:
        return np.empty(0, dtype=np.intp)
    keys = np.column_stack([F, X])
    _, first = np.unique(keys, axis=0, return_index=True)  # sorted lexicographically
    return np.asarray(first, dtype=np.intp)


@dataclass
class FrontArchive:
    """Feasible non-dominated designs: X (k, n_var), F (k, n_obj); `reference` (n_obj,) the
    hypervolume's reference point in F. Picklable."""

    X: NDArray[np.float64]
    F: NDArray[np.float64]
    reference: tuple[float, ...] = RUN_HV_REFERENCE

    @classmethod
    def empty(cls, n_var: int, reference: tuple[float, ...] = RUN_HV_REFERENCE
              ) -> FrontArchive:
        return cls(np.empty((0, n_var)), np.empty((0, len(reference))), tuple(reference))

    def __len__(self) -> int:
        return len(self.X)

    def add(self, X: NDArray[np.float64], F: NDArray[np.float64], CV: NDArray[np.float64]) -> None:
        ok = np.asarray(CV).ravel() <= 0.0
        allX = np.concatenate([self.X, np.asarray(X)[ok]])
        allF = np.concatenate([self.F, np.asarray(F)[ok]])
        keep = nondominated(allF)
        allX, allF = allX[keep], allF[keep]
        order = order_front(allX, allF)
        self.X, self.F = allX[order], allF[order]

    def hypervolume(self) -> float:
        return run_hypervolume(self.F, self.reference)


def run_hypervolume(F: NDArray[np.float64],
                    reference: tuple[float, ...] = RUN_HV_REFERENCE) -> float:
    """Hypervolume dominated by F up to `reference` (pymoo's, any number of objectives), in
    the product of the objectives' units (at most 1 for the paper's η_J, η_M); points not
    better than the reference in every objective add nothing."""
    if len(F) == 0:
        return 0.0
    return float(HV(ref_point=np.array(reference, dtype=float))(np.asarray(F, dtype=float)))
