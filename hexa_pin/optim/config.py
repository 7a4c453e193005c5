"""A run's configuration: everything that determines its result, as JSON-ready data."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from hexa_pin.cycle.timing import MAX_GRID
from hexa_pin.errors import HexaPinError, InvalidInputError, ModelFileError
from hexa_pin.families.hexa.design import check_bounds
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.optim.objectives import (
    DEFAULT_OBJECTIVES,
    Bound,
    check_objectives,
    objective,
    parse_objectives,
)

if TYPE_CHECKING:  # pymoo behind these takes 0.3 s to import: not for `hexa-pin --help`
    from hexa_pin.optim.problem import HexaProblem
    from hexa_pin.optim.replay import EvaluationLog

ALGORITHMS = ("bees", "nsga2", "nsga3")

#: Default budget: 50 000 evaluations, 24 Table 1 iterations (150 + 23 x 2180 = 50 290 are
#: spent: a run stops after the iteration that reaches the budget). At the default workspace
#: grid that is a minute or two on one core of this project's 2-core reference machine.
DEFAULT_EVALUATIONS = 50_000

#: The algorithm `optimize` takes when none is named: the one with the best front measured
#: for the budget (`python tools/compare_optimisers.py --evaluations 20000 --seeds 10 --grid 5
#: --variants bees,bees-tuned,nsga2 --jobs 2`, equal budgets, seeds 11-20): the tuned Bees
#: leads NSGA-II's hypervolume from about 1 500 to 14 500 evaluations, NSGA-II leads beyond,
#: and the paper's Table 1 Bees trails both (p = 0.0002). `--preset paper` is Table 1.
TUNED_BEES_UP_TO = 14_500

#: NSGA-III's population (`--algorithm nsga3`): about this many Das-Dennis reference
#: directions (`nsga3_partitions`), as NSGA-II's 100.
NSGA3_DIRECTIONS = 100
#: The most designs a generation may hold (a population, scouts, recruits, offspring or
#: NSGA-III's reference directions), checked before the algorithm is made: a thousand times
#: the paper's ~100; the algorithm's arrays hold a few kB per design, so a run.json asking
#: for 10**12 is refused instead of allocated.
MAX_POPULATION = 100_000
_POPULATION_PARAMS = ("n_scouts", "n_sites", "n_recruits", "pop_size", "n_offsprings",
                      "n_partitions")

#: The evaluator a run names in run.json by default: `hexa_pin.indices.evaluate_gammas`
#: scored with `IndexSettings`.
DEFAULT_EVALUATOR = "indices"

#: run.json of earlier versions named the evaluator and its settings by import path; these
#: pairs are read as the registered names they meant. Nothing named there is imported.
LEGACY_EVALUATORS = {
    ("hexa_pin.indices:evaluate_gammas", "hexa_pin.indices:IndexSettings"): DEFAULT_EVALUATOR,
}


@dataclass(frozen=True)
class EvaluatorEntry:
    """A nameable evaluator: `evaluate(gammas, settings)` and `settings(**run_json_settings)`."""

    evaluate: Callable[..., Any]
    settings: Callable[..., Any]


_REGISTRY: dict[str, EvaluatorEntry] = {}


def register_evaluator(name: str, evaluate: Callable[..., Any],
                       settings: Callable[..., Any]) -> None:
    """Make an evaluator nameable by a run (`RunConfig.evaluator`). Done in code, never from
    a file: a run folder is data, so it can only name what code has registered.

    Args:
        name: the name run.json stores.
        evaluate: `evaluate(gammas (N, 5) user units, settings) -> result` with eta_J, eta_M,
            margins and constraint_names (a module-level function, to run in other processes).
        settings: builds the settings from the keyword arguments run.json stores.
    """
    _REGISTRY[name] = EvaluatorEntry(evaluate, settings)


def evaluator_entry(name: str) -> EvaluatorEntry:
    """The registered evaluator `name`; ModelFileError naming the known ones otherwise."""
    if name == DEFAULT_EVALUATOR and name not in _REGISTRY:
        from hexa_pin.indices import evaluate_gammas

        register_evaluator(name, evaluate_gammas, _index_settings)
    try:
        return _REGISTRY[name]
    except KeyError:
        known = ", ".join(sorted({DEFAULT_EVALUATOR, *_REGISTRY}))
        raise ModelFileError(
            f"evaluator {name!r} is not a registered evaluator ({known}); a run folder names "
            "its evaluator, it never imports one"
        ) from None


def _index_settings(**kw: Any) -> Any:
    from hexa_pin.families.hexa.constraints import ConstraintLimits
    from hexa_pin.indices import IndexSettings

    if isinstance(kw.get("limits"), Mapping):
        kw["limits"] = ConstraintLimits(**kw["limits"])
    return IndexSettings(**kw)


@dataclass(frozen=True)
class RunConfig:
    """Everything that determines a run's result (not how it is executed: workers, Dask,
    progress bar). `evaluator` names a registered evaluator (`register_evaluator`);
    `settings` are the keyword arguments of its settings."""

    algorithm: str = "bees"
    seed: int = 1
    evaluations: int = DEFAULT_EVALUATIONS
    lower: tuple[float, ...] = tuple(float(v) for v in PAPER_LOWER)
    upper: tuple[float, ...] = tuple(float(v) for v in PAPER_UPPER)
    settings: Mapping[str, Any] = field(default_factory=dict)
    algorithm_params: Mapping[str, Any] = field(default_factory=dict)
    evaluator: str = DEFAULT_EVALUATOR
    objectives: tuple[str, ...] = DEFAULT_OBJECTIVES
    constraints: tuple[str, ...] = ()
    task: Mapping[str, Any] | None = None
    measurement: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise InvalidInputError(f"algorithm={self.algorithm!r} is not one of {ALGORITHMS}")
        if not isinstance(self.seed, int) or self.seed < 0:
            raise InvalidInputError(f"seed={self.seed!r} must be an integer >= 0")
        if not isinstance(self.evaluator, str):
            raise InvalidInputError(f"evaluator={self.evaluator!r} must be a name")
        if not isinstance(self.evaluations, int) or self.evaluations < 1:
            raise InvalidInputError(f"evaluations={self.evaluations!r} must be an integer >= 1")
        lo, hi = check_bounds(self.lower, self.upper)
        object.__setattr__(self, "lower", tuple(float(v) for v in lo))
        object.__setattr__(self, "upper", tuple(float(v) for v in hi))
        for key in ("objectives", "constraints"):
            value = getattr(self, key)
            if not isinstance(value, tuple | list) or not all(isinstance(v, str) for v in value):
                raise InvalidInputError(f"{key}={value!r} must be a list of texts")
        object.__setattr__(self, "objectives", parse_objectives(self.objectives))
        bounds = tuple(Bound.parse(c) for c in self.constraints)
        object.__setattr__(self, "constraints", tuple(b.text for b in bounds))
        check_objectives(self.objectives, bounds, self.task)
        if self.task is not None:
            from hexa_pin.cycle.timing import checked_task

            object.__setattr__(self, "task", checked_task(self.task).to_dict())
        object.__setattr__(self, "measurement", _measurement(self))
        _check_population(self)  # sizes from a run.json, before any algorithm is made

    @property
    def paper_objectives(self) -> bool:
        """The paper's two objectives, unbounded: the evaluator's output is the run's."""
        return self.objectives == DEFAULT_OBJECTIVES and not self.constraints

    def to_json(self) -> dict[str, Any]:
        """JSON-ready fields; objectives, constraints and task left out at their defaults,
        so that a run of the paper's objectives has the digest it had before they existed."""
        data = json.loads(json.dumps(dataclasses.asdict(self), default=_json_default))
        for key, default in (("objectives", list(DEFAULT_OBJECTIVES)), ("constraints", []),
                             ("task", None), ("measurement", {})):
            if data[key] == default:
                del data[key]
        return data

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> RunConfig:
        kw = dict(data)
        if "settings_factory" in kw:  # an earlier run.json: import paths, read as names
            pair = (kw.get("evaluator"), kw.pop("settings_factory"))
            if pair not in LEGACY_EVALUATORS:
                raise ModelFileError(
                    f"run configuration names its evaluator by import path {pair!r}, which "
                    f"hexa-pin never imports; only {sorted(LEGACY_EVALUATORS)} are understood")
            kw["evaluator"] = LEGACY_EVALUATORS[pair]
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = set(kw) - names
        if unknown:
            raise ModelFileError(f"run configuration has unknown keys {sorted(unknown)}")
        for key in ("lower", "upper", "objectives", "constraints"):
            if isinstance(kw.get(key), list):
                kw[key] = tuple(kw[key])
        return cls(**kw)

    def digest(self) -> str:
        return config_digest(self.to_json())

    def build_settings(self) -> Any:
        """The evaluator's settings; ModelFileError if run.json's do not make them."""
        factory = evaluator_entry(self.evaluator).settings
        try:
            return factory(**dict(self.settings))
        except (TypeError, ValueError, HexaPinError) as exc:
            raise ModelFileError(f"the run's settings are refused: {exc}") from None

    def layout_mode(self) -> tuple[str, str]:
        s = self.build_settings()
        return str(getattr(s, "layout", "radial")), str(getattr(s, "mode", "minus"))


#: How the costly objectives are measured, recorded in run.json (and its digest) for any
#: run beyond the paper's objectives, so that a resume measures as the run started: the
#: workspace volume's steps and falsi steps (`hexa_pin.volume`'s coarse setting) and the
#: cycle solver's grid intervals, each with its allowed range (256 steps: ~2 min a volume;
#: 10 falsi steps: far past rounding; the cycle grid up to `hexa_pin.cycle.timing.MAX_GRID`).
MEASUREMENT_RANGES = {"volume_steps": (2, 256), "volume_refine_steps": (0, 10),
                      "cycle_grid": (2, MAX_GRID)}


def _measurement(config: RunConfig) -> dict[str, int]:
    """The run's measurement settings: empty for the paper's objectives, else the given
    ones over the defaults; InvalidInputError for an unknown key or a value out of range."""
    if config.paper_objectives and not config.measurement:
        return {}
    from hexa_pin.optim.objectives import ObjectiveSettings

    defaults = {key: getattr(ObjectiveSettings, key) for key in MEASUREMENT_RANGES}
    unknown = sorted(set(config.measurement) - set(defaults))
    if unknown:
        raise InvalidInputError(f"measurement has unknown keys {unknown}; known: "
                                f"{', '.join(defaults)}")
    out = {**defaults, **config.measurement}
    for key, (low, high) in MEASUREMENT_RANGES.items():
        v = out[key]
        if not isinstance(v, int) or isinstance(v, bool) or not low <= v <= high:
            raise InvalidInputError(f"measurement {key}={v!r} must be an integer in "
                                    f"[{low}, {high}]")
    return out


def config_digest(data: Mapping[str, Any]) -> str:
    """SHA-256 of a configuration's JSON form (keys sorted, no spaces)."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=_json_default)
    return hashlib.sha256(text.encode()).hexdigest()


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"not JSON serialisable: {obj!r}")


def settings_dict(settings: Any) -> dict[str, Any]:
    """A settings dataclass as JSON-ready keyword arguments (nested dataclasses as dicts)."""
    return json.loads(json.dumps(dataclasses.asdict(settings), default=_json_default))


def default_algorithm(evaluations: int) -> tuple[str, dict[str, Any]]:
    """The algorithm and parameters with the best front measured for a budget of
    `evaluations` (`TUNED_BEES_UP_TO`): the tuned Bees, or NSGA-II (population 100, as
    measured). With three objectives (η_J, η_M, volume) at 4 000 evaluations the tuned Bees
    led NSGA-II and NSGA-III as well (tools/README.md), so the rule holds for any count."""
    if evaluations <= TUNED_BEES_UP_TO:
        from hexa_pin.optim.bees import TUNED_PARAMS

        return "bees", dict(TUNED_PARAMS)
    return "nsga2", {"pop_size": 100}


def nsga3_partitions(n_obj: int) -> int:
    """Das-Dennis partitions giving at most `NSGA3_DIRECTIONS` reference directions (at
    least 1): C(p + n_obj - 1, n_obj - 1) directions for p partitions."""
    p = 1
    while math.comb(p + n_obj, n_obj - 1) <= NSGA3_DIRECTIONS:
        p += 1
    return p


def _check_population(config: RunConfig) -> None:
    """Refuse generation sizes over MAX_POPULATION, from the numbers alone."""
    params = config.algorithm_params
    for key in _POPULATION_PARAMS:
        value = params.get(key)
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, int) \
                or not 1 <= value <= MAX_POPULATION:
            raise InvalidInputError(f"algorithm parameter {key}={str(value)[:40]} must be an "
                                    f"integer in [1, {MAX_POPULATION}]")
    if config.algorithm == "nsga3" and "n_partitions" in params:
        n_obj = len(config.objectives)
        directions = math.comb(int(params["n_partitions"]) + n_obj - 1, n_obj - 1)
        if directions > MAX_POPULATION:
            raise InvalidInputError(
                f"n_partitions={params['n_partitions']} gives {directions} reference "
                f"directions for {n_obj} objectives, over the cap of {MAX_POPULATION}")


def make_algorithm(config: RunConfig) -> Any:
    """The pymoo algorithm a configuration names, with its parameters."""
    params = dict(config.algorithm_params)
    if config.algorithm == "bees":
        from hexa_pin.optim.bees import BeesAlgorithm

        return BeesAlgorithm(**params)
    if config.algorithm == "nsga3":
        from pymoo.algorithms.moo.nsga3 import NSGA3
        from pymoo.util.ref_dirs import get_reference_directions

        n_obj = len(config.objectives)
        p = int(params.pop("n_partitions", nsga3_partitions(n_obj)))
        ref_dirs = get_reference_directions("das-dennis", n_obj, n_partitions=p)
        return NSGA3(ref_dirs=ref_dirs, **params)
    from pymoo.algorithms.moo.nsga2 import NSGA2

    return NSGA2(**params)


def algorithm_parameters(config: RunConfig) -> dict[str, Any]:
    """Every parameter of the algorithm, defaults included, for run.json."""
    alg = make_algorithm(config)
    if config.algorithm == "bees":
        return dict(alg.params())
    extra: dict[str, Any] = {}
    if config.algorithm == "nsga3":
        extra = {"reference_directions": "das-dennis", "n_directions": len(alg.ref_dirs),
                 "n_partitions": int(config.algorithm_params.get(
                     "n_partitions", nsga3_partitions(len(config.objectives))))}
    return {
        **extra,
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


def make_evaluation(config: RunConfig) -> tuple[Callable[..., Any], Any]:
    """(evaluator, settings) of a configuration's problem: the registered evaluator itself
    for the paper's objectives, else `evaluate_objectives` around it."""
    evaluate, settings = evaluator_entry(config.evaluator).evaluate, config.build_settings()
    if config.paper_objectives:
        return evaluate, settings
    from hexa_pin.cycle.timing import checked_task
    from hexa_pin.optim.objectives import ObjectiveSettings, evaluate_objectives

    task = None if config.task is None else checked_task(config.task)
    try:
        spec = ObjectiveSettings(evaluate, settings, config.objectives,
                                 tuple(Bound.parse(c) for c in config.constraints), task,
                                 **config.measurement)
    except InvalidInputError as exc:
        raise ModelFileError(f"the run's objectives are refused: {exc}") from None
    return evaluate_objectives, spec


def make_problem(config: RunConfig, runner: Any = None,
                 log: EvaluationLog | None = None) -> HexaProblem:
    """The configuration's problem; with `log`, one whose evaluations are logged and, while
    the log has recorded ones, served from it (`hexa_pin.optim.replay`)."""
    evaluator, settings = make_evaluation(config)
    kw: dict[str, Any] = {
        "evaluator": evaluator,
        "settings": settings,
        "lower": config.lower,
        "upper": config.upper,
        "runner": runner,
        "objectives": [objective(n) for n in config.objectives],
    }
    if getattr(settings, "sources", {"indices"}) != {"indices"}:  # volume or cycle time
        from hexa_pin.optim.problem import COSTLY_CHUNK_ROWS

        kw["chunk_rows"] = COSTLY_CHUNK_ROWS
    if log is None:
        from hexa_pin.optim.problem import HexaProblem

        return HexaProblem(**kw)
    from hexa_pin.optim.replay import LoggedProblem

    return LoggedProblem(log, **kw)
