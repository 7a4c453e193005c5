"""What a run optimises: the objectives a user can name, bounds on them, and the batched
evaluator that scores designs on them (`evaluate_objectives`).

Every design is scored first by the run's evaluator (the paper's indices η_J, η_M and the
constraint margins over the run's workspace, eqs. 53, 60, 62-64): the paper's constraints
hold for every objective set, so a design must serve the run's task cube whatever else it
is asked for. The costlier objectives — the workspace volume and the shapes inside it
(`hexa_pin.volume`, at the coarse setting), the cycle time on a task (`hexa_pin.cycle.timing`) —
are computed only for designs that meet those constraints: the others are infeasible
already, pymoo and the Bees Algorithm never compare an infeasible design's objectives, and
the time goes where the front is. Their values are NaN in the log and their bound margins 0
(neutral, so the paper's constraints alone rank them).

A bound `NAME<=V` or `NAME>=V` is a constraint with margin (V - x)/|V| or (x - V)/|V| (|V|
= 1 for V = 0): one unit means "off by the bound itself", the problem's scale convention
(`hexa_pin.optim.problem`). A design that cannot do the cycle at all (unreachable path,
singular on it, gravity beyond the motors) fails the constraint `cycle feasible` (margin -1)
with cycle_time NaN: infeasible, never NaN in the optimiser's comparisons, never an error.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.cycle.timing import DEFAULT_GRID
from hexa_pin.errors import InvalidInputError
from hexa_pin.volume.volumes import COARSE_REFINE_STEPS, COARSE_STEPS

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Objective:
    """A quantity a run can optimise or bound.

    name: as `--objectives` and pareto.csv spell it; unit: of its values ("" plain);
    sense: "max" or "min"; label: for figures; hv_reference: the worst value the run's
    hypervolume counts [unit] (fixed, so every run's history is on one scale); source:
    "indices", "volume" or "cycle" (what computes it); doc: one line; low, high: the
    values it can take (a bound outside them is refused), `low_open` if low itself cannot.
    """

    name: str
    unit: str
    sense: str
    label: str
    hv_reference: float
    source: str
    doc: str
    low: float = 0.0
    high: float = math.inf
    low_open: bool = False

    @property
    def range_text(self) -> str:
        low = f"{'>' if self.low_open else '>='} {self.low:g}"
        high = "" if math.isinf(self.high) else f" and <= {self.high:g}"
        return f"{self.name} is {low}{high}{f' [{self.unit}]' if self.unit else ''}"

    def to_minimise(self, values: Array) -> Array:
        """pymoo's F (minimised) of values of this objective."""
        return -values if self.sense == "max" else values

    def from_minimise(self, F: Array) -> Array:
        return -F if self.sense == "max" else F


#: The cycle time the run's hypervolume counts up to [s]: ten times the paper's design 60
#: on the shipped cube task (0.17-0.19 s, tools/README.md), so every design a user would
#: consider counts and the scale stays one for all runs.
CYCLE_TIME_HV_REFERENCE = 2.0

OBJECTIVES: dict[str, Objective] = {o.name: o for o in (
    Objective("eta_J", "", "max", "η_J (global kinematic index) [-]", 0.0, "indices",
              "the paper's global kinematic index: mean 1/k_J over the workspace (eq. 53)",
              high=1.0),
    Objective("eta_M", "", "max", "η_M (global dynamic index) [-]", 0.0, "indices",
              "the paper's global dynamic index: mean 1/k_M over the workspace (eq. 60)",
              high=1.0),
    Objective("volume", "m^3", "max", "usable volume [m³]", 0.0, "volume",
              "usable workspace volume connected to the central column (hexa-pin workspace)"),
    Objective("box_side", "m", "max", "largest cube side [m]", 0.0, "volume",
              "side of the largest axis-aligned cube inside the usable workspace"),
    Objective("cylinder_radius", "m", "max", "largest cylinder radius [m]", 0.0, "volume",
              "radius of the largest vertical cylinder (height = diameter) inside it"),
    Objective("cycle_time", "s", "min", "cycle time [s]", CYCLE_TIME_HV_REFERENCE, "cycle",
              "minimum cycle time on --task with its motors (hexa-pin cycle)", low_open=True),
)}

#: The most objectives a run takes: the run's exact hypervolume, computed every iteration,
#: takes milliseconds in 5 dimensions for 1000 designs and 2 s in 6 (pymoo, measured).
MAX_OBJECTIVES = 5
#: Bounds smaller than this in magnitude scale their margin by 1 instead of |V|: dividing
#: by a subnormal number overflows.
SMALLEST_SCALE = 1e-9

#: The paper's two objectives: what a run optimises when none are named.
DEFAULT_OBJECTIVES = ("eta_J", "eta_M")

#: The name of the constraint a design that cannot do the cycle fails.
CYCLE_FEASIBLE = "cycle feasible"

_OPS = ("<=", ">=")


def objective(name: str) -> Objective:
    """The registered objective `name`; InvalidInputError naming the known ones."""
    try:
        return OBJECTIVES[name]
    except KeyError:
        raise InvalidInputError(
            f"objective {name!r} is not one of {', '.join(OBJECTIVES)}") from None


def parse_objectives(names: str | Sequence[str]) -> tuple[str, ...]:
    """Objective names from "a,b,c" or a sequence: two or more, known, none twice."""
    items = [n.strip() for n in names.split(",")] if isinstance(names, str) else list(names)
    for name in items:
        objective(name)
    if not 2 <= len(items) <= MAX_OBJECTIVES:
        raise InvalidInputError(
            f"objectives {','.join(items)!r}: name two to {MAX_OBJECTIVES} of "
            f"{', '.join(OBJECTIVES)}")
    twice = sorted({n for n in items if items.count(n) > 1})
    if twice:
        raise InvalidInputError(f"objectives: {', '.join(twice)} named twice")
    return tuple(items)


@dataclass(frozen=True)
class Bound:
    """A constraint on an objective's value: `name op value` with op "<=" or ">=" [unit]."""

    name: str
    op: str
    value: float

    @classmethod
    def parse(cls, text: str) -> Bound:
        """`NAME<=V` or `NAME>=V` (spaces allowed); InvalidInputError otherwise."""
        for op in _OPS:
            name, sep, value = text.partition(op)
            if sep:
                break
        else:
            raise InvalidInputError(
                f"constraint {text!r}: expected NAME<=VALUE or NAME>=VALUE with NAME one of "
                f"{', '.join(OBJECTIVES)}")
        name = name.strip()
        o = objective(name)
        try:
            if "_" in value:  # float() takes 1_0 for 10: not a number a user means
                raise ValueError(value)
            v = float(value)
        except ValueError:
            raise InvalidInputError(f"constraint {text!r}: {value.strip()!r} is not a number") \
                from None
        if not math.isfinite(v):
            raise InvalidInputError(f"constraint {text!r}: the bound must be finite")
        below = v < o.low or (o.low_open and v <= o.low)
        if (op == "<=" and below) or (op == ">=" and v > o.high):
            raise InvalidInputError(f"constraint {text!r} can never hold: {o.range_text}")
        return cls(name, op, v)

    @property
    def text(self) -> str:
        return f"{self.name}{self.op}{self.value!r}"

    def margin(self, values: Array) -> Array:
        """(N,) margins of values (N,) [unit]: >= 0 holds, in units of |value|."""
        scale = abs(self.value) if abs(self.value) >= SMALLEST_SCALE else 1.0
        gap = self.value - values if self.op == "<=" else values - self.value
        return gap / scale


@dataclass(frozen=True)
class ObjectiveSettings:
    """What `evaluate_objectives` needs, picklable (it travels to worker processes).

    evaluate, settings: the run's evaluator and its settings (η_J, η_M, margins);
    objectives: names, in pareto.csv's order; bounds: constraints on them; task: the cycle's
    (`hexa_pin.cycle.task.Task`), needed by cycle_time; volume_steps / volume_refine_steps: the
    workspace measurement's (hexa_pin.volume's coarse setting by default); cycle_grid: the
    cycle solver's intervals.
    """

    evaluate: Callable[..., Any]
    settings: Any
    objectives: tuple[str, ...]
    bounds: tuple[Bound, ...] = ()
    task: Any = None
    volume_steps: int = COARSE_STEPS
    volume_refine_steps: int = COARSE_REFINE_STEPS
    cycle_grid: int = DEFAULT_GRID

    def __post_init__(self) -> None:
        check_objectives(self.objectives, self.bounds, self.task)
        if self.sources - {"indices"}:
            from hexa_pin.indices import IndexSettings

            if not isinstance(self.settings, IndexSettings):
                raise InvalidInputError(
                    f"{', '.join(sorted(self.sources - {'indices'}))} objectives need "
                    f"hexa-pin's own index settings, not a {type(self.settings).__name__}")

    @property
    def sources(self) -> set[str]:
        return {objective(n).source for n in (*self.objectives, *(b.name for b in self.bounds))}

    @property
    def constraint_names(self) -> tuple[str, ...]:
        extra = (CYCLE_FEASIBLE,) if "cycle" in self.sources else ()
        return extra + tuple(b.text for b in self.bounds)


def check_objectives(objectives: Sequence[str], bounds: Sequence[Bound], task: Any) -> None:
    """InvalidInputError if the objectives and bounds cannot be computed with `task`, a
    bound is given twice, or two bounds leave no value."""
    parse_objectives(objectives)
    sources = {objective(n).source for n in (*objectives, *(b.name for b in bounds))}
    if "cycle" in sources and task is None:
        from hexa_pin.cycle.task import shipped_tasks

        raise InvalidInputError("cycle_time needs a task: give --task NAME or FILE (shipped: "
                                f"{', '.join(shipped_tasks())})")
    if "cycle" not in sources and task is not None:
        raise InvalidInputError("a task is used by cycle_time only: name it in --objectives "
                                "or --constraint, or leave out --task")
    texts = [b.text for b in bounds]
    twice = sorted({t for t in texts if texts.count(t) > 1})
    if twice:
        raise InvalidInputError(f"constraint {twice[0]} is given twice")
    for upper in (b for b in bounds if b.op == "<="):
        for lower in (b for b in bounds if b.op == ">=" and b.name == upper.name):
            if lower.value > upper.value:
                raise InvalidInputError(
                    f"constraints {lower.text} and {upper.text} leave no value")


def hv_reference(name: str, bounds: Sequence[Bound]) -> float:
    """The worst value of objective `name` the run's hypervolume counts [unit]: its
    `hv_reference`, or for a minimised one the tightest `<=` bound on it when one is given
    (every design that meets it then counts, whatever the task's time scale)."""
    o = objective(name)
    caps = [b.value for b in bounds if b.name == name and b.op == "<="]
    return min(caps) if caps and o.sense == "min" else o.hv_reference


@dataclass(frozen=True)
class ObjectiveValues:
    """Scores of N designs: values (N, K) in the objectives' order and units (NaN where not
    computed), margins (N, C) (>= 0 holds) named by constraint_names."""

    values: Array
    margins: Array
    constraint_names: tuple[str, ...]


def evaluate_objectives(gammas: Array, spec: ObjectiveSettings) -> ObjectiveValues:
    """Score design vectors (N, 5) [user units] on `spec`'s objectives (module docstring)."""
    base = spec.evaluate(gammas, spec.settings)
    n = len(np.atleast_2d(gammas))
    known: dict[str, Array] = {"eta_J": np.asarray(base.eta_J, float),
                               "eta_M": np.asarray(base.eta_M, float)}
    margins = np.reshape(np.asarray(base.margins, float), (n, -1))
    rows = np.flatnonzero(np.all(margins >= 0.0, axis=1))
    extra: list[Array] = []
    if "volume" in spec.sources:
        known.update(_volume_values(np.atleast_2d(gammas), rows, spec))
    if "cycle" in spec.sources:
        times, feasible = _cycle_values(np.atleast_2d(gammas), rows, spec)
        known["cycle_time"] = times
        extra.append(feasible)
    for bound in spec.bounds:
        m = bound.margin(known[bound.name])
        extra.append(np.where(np.isnan(m), 0.0, m))
    values = np.column_stack([known[name] for name in spec.objectives])
    all_margins = np.column_stack([margins, *extra]) if extra else margins
    return ObjectiveValues(values, all_margins,
                           tuple(base.constraint_names) + spec.constraint_names)


def _volume_values(gammas: Array, rows: NDArray[np.intp], spec: ObjectiveSettings
                   ) -> dict[str, Array]:
    """volume, box_side, cylinder_radius (N,) for `rows` (NaN elsewhere); only the inscribed
    shapes an objective or bound names are searched for."""
    from hexa_pin.volume import workspace_volume

    names = {*spec.objectives, *(b.name for b in spec.bounds)}
    shapes = tuple(s for s, key in (("box", "box_side"), ("cylinder", "cylinder_radius"))
                   if key in names)
    out = {key: np.full(len(gammas), np.nan) for key in ("volume", "box_side",
                                                         "cylinder_radius")}
    for i in rows:
        w = workspace_volume(spec.settings.design(gammas[i]), spec.settings,
                             steps=spec.volume_steps, refine_steps=spec.volume_refine_steps,
                             scan=False, reachable=False, inscribed=shapes, error=False)
        out["volume"][i] = w.usable_volume
        out["box_side"][i] = w.box_side
        out["cylinder_radius"][i] = w.cylinder_radius
    return out


def _cycle_values(gammas: Array, rows: NDArray[np.intp], spec: ObjectiveSettings
                  ) -> tuple[Array, Array]:
    """cycle_time (N,) [s] (NaN where not computed or infeasible) and the `cycle feasible`
    margins (N,): +1 does the cycle, -1 cannot, 0 not computed."""
    from hexa_pin.cycle.timing import cycle_time

    times = np.full(len(gammas), np.nan)
    feasible = np.zeros(len(gammas))
    for i in rows:
        r = cycle_time(spec.settings.design(gammas[i]), spec.task, grid=spec.cycle_grid)
        feasible[i] = 1.0 if r.feasible else -1.0
        if r.feasible:
            times[i] = r.cycle_time
    return times, feasible
