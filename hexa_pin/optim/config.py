"""A run's configuration: everything that determines its result, as JSON-ready data."""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from hexa_pin.design import check_bounds
from hexa_pin.errors import InvalidInputError, ModelFileError
from hexa_pin.paper import PAPER_LOWER, PAPER_UPPER

if TYPE_CHECKING:  # pymoo behind this takes 0.3 s to import: not for `hexa-pin --help`
    from hexa_pin.optim.problem import HexaProblem

ALGORITHMS = ("bees", "nsga2")

#: Default budget: 50 000 evaluations, 24 Table 1 iterations (150 + 23 x 2180 = 50 290 are
#: spent: a run stops after the iteration that reaches the budget). At the default workspace
#: grid that is a minute or two on one core of this project's 2-core reference machine.
DEFAULT_EVALUATIONS = 50_000

DEFAULT_EVALUATOR = "hexa_pin.indices:evaluate_gammas"
DEFAULT_SETTINGS = "hexa_pin.indices:IndexSettings"


@dataclass(frozen=True)
class RunConfig:
    """Everything that determines a run's result (not how it is executed: workers, Dask,
    progress bar). `settings` are keyword arguments of `settings_factory`."""

    algorithm: str = "bees"
    seed: int = 1
    evaluations: int = DEFAULT_EVALUATIONS
    lower: tuple[float, ...] = tuple(float(v) for v in PAPER_LOWER)
    upper: tuple[float, ...] = tuple(float(v) for v in PAPER_UPPER)
    settings: Mapping[str, Any] = field(default_factory=dict)
    algorithm_params: Mapping[str, Any] = field(default_factory=dict)
    evaluator: str = DEFAULT_EVALUATOR
    settings_factory: str = DEFAULT_SETTINGS

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise InvalidInputError(f"algorithm={self.algorithm!r} is not one of {ALGORITHMS}")
        if not isinstance(self.seed, int) or self.seed < 0:
            raise InvalidInputError(f"seed={self.seed!r} must be an integer >= 0")
        if not isinstance(self.evaluations, int) or self.evaluations < 1:
            raise InvalidInputError(f"evaluations={self.evaluations!r} must be an integer >= 1")
        lo, hi = check_bounds(self.lower, self.upper)
        object.__setattr__(self, "lower", tuple(float(v) for v in lo))
        object.__setattr__(self, "upper", tuple(float(v) for v in hi))

    def to_json(self) -> dict[str, Any]:
        return json.loads(json.dumps(dataclasses.asdict(self), default=_json_default))

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> RunConfig:
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = set(data) - names
        if unknown:
            raise ModelFileError(f"run configuration has unknown keys {sorted(unknown)}")
        kw = dict(data)
        for key in ("lower", "upper"):
            if key in kw:
                kw[key] = tuple(kw[key])
        return cls(**kw)

    def digest(self) -> str:
        text = json.dumps(self.to_json(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def build_settings(self) -> Any:
        factory = _resolve(self.settings_factory)
        kw = dict(self.settings)
        if self.settings_factory == DEFAULT_SETTINGS and isinstance(kw.get("limits"), Mapping):
            from hexa_pin.constraints import ConstraintLimits

            kw["limits"] = ConstraintLimits(**kw["limits"])
        return factory(**kw)

    def layout_mode(self) -> tuple[str, str]:
        s = self.build_settings()
        return str(getattr(s, "layout", "radial")), str(getattr(s, "mode", "minus"))


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"not JSON serialisable: {obj!r}")


def _resolve(spec: str) -> Any:
    module, _, attr = spec.partition(":")
    try:
        return getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as exc:
        raise ModelFileError(f"cannot import {spec!r}: {exc}") from None


def settings_dict(settings: Any) -> dict[str, Any]:
    """A settings dataclass as JSON-ready keyword arguments (nested dataclasses as dicts)."""
    return json.loads(json.dumps(dataclasses.asdict(settings), default=_json_default))


def make_algorithm(config: RunConfig) -> Any:
    """The pymoo algorithm a configuration names, with its parameters."""
    params = dict(config.algorithm_params)
    if config.algorithm == "bees":
        from hexa_pin.optim.bees import BeesAlgorithm

        return BeesAlgorithm(**params)
    from pymoo.algorithms.moo.nsga2 import NSGA2

    return NSGA2(**params)


def algorithm_parameters(config: RunConfig) -> dict[str, Any]:
    """Every parameter of the algorithm, defaults included, for run.json."""
    alg = make_algorithm(config)
    if config.algorithm == "bees":
        return dict(alg.params())
    return {
        "pop_size": alg.pop_size,
        "n_offsprings": alg.n_offsprings,
        "crossover": type(alg.mating.crossover).__name__,
        "crossover_eta": float(alg.mating.crossover.eta.value),
        "crossover_prob": float(alg.mating.crossover.prob.value),
        "mutation": type(alg.mating.mutation).__name__,
        "mutation_eta": float(alg.mating.mutation.eta.value),
        "eliminate_duplicates": type(alg.eliminate_duplicates).__name__,
        **{k: v for k, v in config.algorithm_params.items()},
    }


def make_problem(config: RunConfig, runner: Any = None) -> HexaProblem:
    from hexa_pin.optim.problem import HexaProblem

    return HexaProblem(
        evaluator=_resolve(config.evaluator),
        settings=config.build_settings(),
        lower=config.lower,
        upper=config.upper,
        runner=runner,
    )
