"""The paper's design problem (section 6) as a vectorised pymoo problem.

Variables are the design vector γ = [r_B, r_P, θ_P, l1, l2] in user units (lengths [m],
θ_P [deg]) within the paper's ranges (eq. 65) unless overridden. Objectives are the run's
(`hexa_pin.optim.objectives`; the paper's F = [-η_J, -η_M] by default): F = -value for one
maximised, +value for one minimised (pymoo minimises), `UNSCORED_F` where a value was not
computed (an infeasible design, whose F nothing compares); constraints are
G = -margin / scale, so G ≤ 0 exactly when a margin holds.

Why the scales: the evaluator's margins come in different units (radians, metres, plain
index values), and pymoo's constraint violation CV is their plain sum, which is what
"smaller violation wins" compares among infeasible designs. Dividing each margin by the
size of its own limit (30° for a joint angle, a rod diameter for interference, the 0.2 and
0.04 thresholds for the dexterity limits, ...) makes one unit of G mean "violated by as
much as the limit itself" for every constraint, so no unit dominates the sum. The scales
are fixed numbers (`DEFAULT_MARGIN_SCALES`, matched by name), never data-dependent, so the
problem is the same in every run and after a resume.

Evaluation is deterministic (no random numbers). Rows are evaluated in chunks of a fixed
size whatever the number of workers, so a batch is always split the same way and the
results are bit-identical for `workers=1`, `workers=N` and Dask.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray
from pymoo.core.problem import Problem

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import GAMMA_NAMES, check_bounds
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.optim.objectives import DEFAULT_OBJECTIVES, OBJECTIVES, Objective

#: Rows per evaluation task. Fixed so that the split of a batch never depends on the number
#: of workers (bit-identical results); large enough that a task's overhead (pickling the
#: settings, one process round trip) is small against the batched numpy work in it.
CHUNK_ROWS = 64
#: Rows per task when the objectives include the workspace volume or the cycle time (~20 ms
#: a design): small, so that a population of ~100 spreads evenly over the workers.
COSTLY_CHUNK_ROWS = 4

#: Scale [unit of the margin] of each constraint, matched against the constraint's name by
#: the first key that occurs in it (lower case). The value is the size of that limit.
DEFAULT_MARGIN_SCALES: tuple[tuple[str, float], ...] = (
    ("inv_kj", 0.2),  # 1/k_J >= 0.2 (eq. 64)
    ("inv_km", 0.04),  # 1/k_M >= 0.04 (eq. 64)
    ("clearance", 0.02),  # link distance > link diameter, 2 x 0.01 m (eq. 63) [m]
    ("spherical", math.radians(90.0)),  # rod vs platform normal >= 90° [rad]
    ("universal", math.radians(30.0)),  # arm vs rod >= 30° [rad]
    ("reach", 1.0),  # 1 - |c|/sqrt(a²+b²), already dimensionless and of order 1
)

#: Scale for constraint names no key above matches.
FALLBACK_SCALE = 1.0


#: F of a value not computed (NaN in the log): finite, so pymoo's arithmetic stays finite;
#: it only ever stands for infeasible designs, which are ranked by their violation alone.
UNSCORED_F = 1e12


class EvaluationResult(Protocol):
    """An evaluator's output: eta_J, eta_M (N,) — or values (N, K) in the objectives' order
    (`hexa_pin.optim.objectives.ObjectiveValues`) — margins (N, C), constraint_names."""

    margins: NDArray[np.float64]
    constraint_names: tuple[str, ...]


#: `evaluator(gammas (N, 5) user units, settings) -> EvaluationResult`; must be picklable
#: (a module-level function) to run in other processes.
Evaluator = Callable[[NDArray[np.float64], Any], EvaluationResult]


class Runner(Protocol):
    """Maps a function over chunks, returning results in order (an executor-like object)."""

    def map(self, fn: Callable[..., Any], *iterables: Iterable[Any]) -> Iterable[Any]: ...


def margin_scale(name: str, scales: Sequence[tuple[str, float]] = DEFAULT_MARGIN_SCALES) -> float:
    lowered = name.lower()
    for key, scale in scales:
        if key in lowered:
            return scale
    return FALLBACK_SCALE


def _evaluate_chunk(evaluator: Evaluator, settings: Any, gammas: NDArray) -> tuple:
    res = evaluator(gammas, settings)
    values = getattr(res, "values", None)
    if values is None:  # an evaluator of the paper's two indices
        values = np.column_stack([res.eta_J, res.eta_M])  # type: ignore[attr-defined]
    values = np.reshape(np.asarray(values, dtype=float), (len(gammas), -1))
    return values, np.asarray(res.margins, dtype=float), tuple(res.constraint_names)


class HexaProblem(Problem):
    """Optimise the objectives over γ subject to the evaluator's margins (module docstring).

    `evaluator` and `settings` default to `hexa_pin.indices.evaluate_gammas` and
    `IndexSettings()`; inject others (e.g. a cheap analytic function) for tests.
    `objectives` are the evaluator's values' (default the paper's η_J, η_M; their senses
    make F). `runner` is an executor-like object (`.map`) used to spread chunks over
    processes; it is not pickled with the problem (checkpoints re-attach one).
    """

    def __init__(
        self,
        evaluator: Evaluator | None = None,
        settings: Any = None,
        lower: Sequence[float] = tuple(PAPER_LOWER),
        upper: Sequence[float] = tuple(PAPER_UPPER),
        runner: Runner | Executor | None = None,
        margin_scales: Sequence[tuple[str, float]] = DEFAULT_MARGIN_SCALES,
        objectives: Sequence[Objective] | None = None,
        chunk_rows: int = CHUNK_ROWS,
    ) -> None:
        if evaluator is None or settings is None:
            from hexa_pin.indices import IndexSettings, evaluate_gammas

            evaluator = evaluator or evaluate_gammas  # type: ignore[assignment]
            settings = settings if settings is not None else IndexSettings()
        lo, hi = check_bounds(lower, upper)
        self.evaluator: Evaluator = evaluator  # type: ignore[assignment]
        self.settings = settings
        self.runner = runner
        self.chunk_rows = chunk_rows
        self.objectives = tuple(objectives or (OBJECTIVES[n] for n in DEFAULT_OBJECTIVES))
        # One evaluation at the box centre tells how many constraints there are.
        probe = _evaluate_chunk(self.evaluator, settings, ((lo + hi) / 2.0)[None, :])
        if probe[0].shape[1] != len(self.objectives):
            raise InvalidInputError(f"the evaluator gives {probe[0].shape[1]} values, the "
                                    f"problem has {len(self.objectives)} objectives")
        self.constraint_names: tuple[str, ...] = probe[2]
        self.scales = np.array([margin_scale(n, margin_scales) for n in self.constraint_names])
        super().__init__(
            n_var=len(GAMMA_NAMES),
            n_obj=len(self.objectives),
            n_ieq_constr=len(self.constraint_names),
            xl=lo,
            xu=hi,
            exclude_from_serialization=["runner"],
        )

    def evaluate_raw(self, X: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
        """(values (N, K), margins (N, C)) for rows of γ, chunked as documented."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        step = self.chunk_rows
        chunks = [X[i : i + step] for i in range(0, len(X), step)]
        n = len(chunks)
        if self.runner is None or n == 1:
            parts = [_evaluate_chunk(self.evaluator, self.settings, c) for c in chunks]
        else:
            parts = list(
                self.runner.map(_evaluate_chunk, [self.evaluator] * n, [self.settings] * n, chunks)
            )
        if not parts:
            return np.empty((0, len(self.objectives))), np.empty((0, len(self.scales)))
        values = np.concatenate([p[0] for p in parts])
        margins = np.concatenate([np.reshape(p[1], (len(p[0]), -1)) for p in parts])
        return values, margins

    def to_F(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        """pymoo's F (N, K) of objective values (N, K) (module docstring)."""
        F = np.column_stack([o.to_minimise(values[:, k]) for k, o in enumerate(self.objectives)])
        return np.where(np.isnan(F), UNSCORED_F, F)

    def _evaluate(self, x: NDArray, out: dict, *args: Any, **kwargs: Any) -> None:
        values, margins = self.evaluate_raw(x)
        out["F"] = self.to_F(values)
        out["G"] = -margins / self.scales
