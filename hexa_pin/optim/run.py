"""The run driver: an output folder, a checkpoint after every iteration, resume, history.

A run folder holds

- `run.json`: the configuration (algorithm and its parameters, seed, budget, bounds, the
  evaluator's settings), its hash, package versions, status, evaluations, wall time and the
  final hypervolume;
- `checkpoint.pkl`: the pickled algorithm (its population and numpy Generator included) and
  the driver's archive and history, behind a header carrying the configuration hash and a
  SHA-256 of the payload, rewritten atomically after every iteration;
- `history.csv`: iteration, evaluations, archive size, hypervolume;
- `pareto.csv`: the archive, the paper's Table 2 columns plus θ_B, sorted by η_J.

Exactness of a resume: evaluation is deterministic, the only random numbers come from the
algorithm's Generator, and the checkpoint is taken between iterations, so continuing from it
replays the uninterrupted run bit for bit.

The driver keeps its own archive of the feasible non-dominated designs among everything
evaluated, for any algorithm, and writes that one: for the Bees Algorithm it equals the
algorithm's archive; for NSGA-II it is at least as good as the final population's front.
"""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import importlib
import io
import json
import math
import pickle
import platform
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexa_pin.design import GAMMA_NAMES, PAPER_LOWER, PAPER_UPPER, Design, check_bounds
from hexa_pin.errors import InvalidInputError, ModelFileError
from hexa_pin.files import atomic_write_bytes, output_folder

if TYPE_CHECKING:  # pymoo behind these takes 0.3 s to import: not for `hexa-pin --help`
    from hexa_pin.optim.archive import FrontArchive
    from hexa_pin.optim.problem import HexaProblem

RUN_FILE = "run.json"
CHECKPOINT_FILE = "checkpoint.pkl"
HISTORY_FILE = "history.csv"
PARETO_FILE = "pareto.csv"
RUN_FILES = (RUN_FILE, CHECKPOINT_FILE, HISTORY_FILE, PARETO_FILE)

PARETO_HEADER = ("rank", "eta_J", "eta_M", "r_B", "r_P", "theta_P_deg", "l1", "l2", "theta_B_deg")
HISTORY_HEADER = ("iteration", "evaluations", "archive_size", "hypervolume")
ALGORITHMS = ("bees", "nsga2")

#: Default budget: 50 000 evaluations, 24 Table 1 iterations (150 + 23 x 2180 = 50 290 are
#: spent: a run stops after the iteration that reaches the budget). At the default workspace
#: grid that is a minute or two on one core of this project's 2-core reference machine.
DEFAULT_EVALUATIONS = 50_000

_MAGIC = b"hexa-pin checkpoint v1\n"
DEFAULT_EVALUATOR = "hexa_pin.indices:evaluate_gammas"
DEFAULT_SETTINGS = "hexa_pin.indices:IndexSettings"


# ---- configuration --------------------------------------------------------------------------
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


# ---- files ------------------------------------------------------------------------------------
def _write_csv(path: Path, header: tuple[str, ...], rows: list[list[Any]]) -> None:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    atomic_write_bytes(path, buf.getvalue().encode())


def _num(x: float) -> str:
    return repr(float(x))  # shortest text that reads back to the same float


def pareto_rows(archive: FrontArchive, layout: str, mode: str) -> list[list[str]]:
    """Table 2 rows: η_J ascending (ties by η_M descending), rank 1..N."""
    eta = -archive.F
    order = np.lexsort((-eta[:, 1], eta[:, 0]))
    rows = []
    for rank, i in enumerate(order, start=1):
        g = archive.X[i]
        theta_b = math.degrees(Design.from_gamma(g, layout=layout, mode=mode).theta_B)
        rows.append([str(rank), *(_num(v) for v in (*eta[i], *g, theta_b))])
    return rows


def package_versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": platform.python_version()}
    for name in ("hexa-pin", "numpy", "pymoo", "scipy"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "unknown"
    return out


# ---- checkpoints ------------------------------------------------------------------------------
@dataclass
class RunState:
    """What a checkpoint holds besides the configuration."""

    algorithm: Any
    archive: FrontArchive
    history: list[list[float]]
    elapsed: float = 0.0


def save_checkpoint(path: Path, digest: str, state: RunState) -> None:
    payload = pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)
    header = _MAGIC + digest.encode() + b"\n" + hashlib.sha256(payload).hexdigest().encode()
    atomic_write_bytes(path, header + b"\n" + payload)


def load_checkpoint(path: Path, digest: str) -> RunState:
    """The state in `path`; ModelFileError if it is corrupt or from another configuration."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ModelFileError(f"cannot read checkpoint {path}: {exc.strerror}") from None
    if not data.startswith(_MAGIC):
        raise ModelFileError(f"{path} is not a hexa-pin checkpoint (bad header); left as is")
    parts = data[len(_MAGIC) :].split(b"\n", 2)
    if len(parts) != 3:
        raise ModelFileError(f"checkpoint {path} is truncated; left as is")
    stored_digest, payload_hash, payload = parts[0].decode(errors="replace"), parts[1], parts[2]
    if hashlib.sha256(payload).hexdigest().encode() != payload_hash:
        raise ModelFileError(f"checkpoint {path} is corrupt (checksum mismatch); left as is")
    if stored_digest != digest:
        raise ModelFileError(
            f"checkpoint {path} belongs to another configuration (hash {stored_digest[:12]} "
            f"!= {digest[:12]} of {RUN_FILE}); left as is"
        )
    try:
        state = pickle.loads(payload)
    except Exception as exc:  # any unpickling failure means the file is unusable
        raise ModelFileError(f"checkpoint {path} cannot be loaded: {exc}; left as is") from None
    if not isinstance(state, RunState):
        raise ModelFileError(f"checkpoint {path} holds no run state; left as is")
    return state


# ---- the run ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class RunSummary:
    out: Path
    evaluations: int
    archive_size: int
    hypervolume: float
    wall_time: float
    resumed: bool
    already_finished: bool = False


def _read_run_json(out: Path) -> dict[str, Any]:
    path = out / RUN_FILE
    if not out.is_dir():
        found = "a file" if out.exists() else "no such folder"
        raise ModelFileError(f"{out} is not a run folder ({found})")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ModelFileError(f"{out} holds no run ({RUN_FILE} missing){_runs_below(out)}") from None
    except (OSError, ValueError) as exc:
        raise ModelFileError(f"{path} is unreadable: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("config"), dict):
        raise ModelFileError(f"{path} has no 'config' object")
    return data


def _runs_below(folder: Path) -> str:
    """A hint naming the runs one or two levels down (`reproduce` keeps them in runs/)."""
    found = sorted({p.parent for pattern in (f"*/{RUN_FILE}", f"*/*/{RUN_FILE}")
                    for p in folder.glob(pattern)})
    if not found:
        return ""
    more = f" and {len(found) - 1} more" if len(found) > 1 else ""
    return f"; it has runs below it, e.g. {found[0]}{more}"


def _write_run_json(out: Path, config: RunConfig, status: str, **extra: Any) -> None:
    layout, mode = config.layout_mode()
    doc = {
        "status": status,
        "config": config.to_json(),
        "config_hash": config.digest(),
        "layout": layout,
        "mode": mode,
        "variables": list(GAMMA_NAMES),
        "objectives": ["eta_J", "eta_M"],
        "algorithm_parameters": algorithm_parameters(config),
        "versions": package_versions(),
        **extra,
    }
    text = json.dumps(doc, indent=2, default=_json_default, allow_nan=False) + "\n"
    atomic_write_bytes(out / RUN_FILE, text.encode())


def _record(state: RunState) -> None:
    alg = state.algorithm
    off = alg.off
    if off is not None and len(off):
        state.archive.add(off.get("X"), off.get("F"), off.get("CV"))
    state.history.append(
        [len(state.history) + 1, int(alg.evaluator.n_eval), len(state.archive),
         state.archive.hypervolume()]
    )


def _finish(out: Path, config: RunConfig, state: RunState, resumed: bool) -> RunSummary:
    layout, mode = config.layout_mode()
    _write_csv(out / PARETO_FILE, PARETO_HEADER, pareto_rows(state.archive, layout, mode))
    _write_csv(out / HISTORY_FILE, HISTORY_HEADER, [list(map(str, r)) for r in state.history])
    n_eval = int(state.algorithm.evaluator.n_eval)
    hv = state.archive.hypervolume()
    _write_run_json(
        out,
        config,
        "finished",
        evaluations=n_eval,
        iterations=len(state.history),
        archive_size=len(state.archive),
        hypervolume=hv,
        hypervolume_reference_eta=[0.0, 0.0],
        wall_time_s=state.elapsed,
    )
    return RunSummary(out, n_eval, len(state.archive), hv, state.elapsed, resumed)


def _loop(
    out: Path,
    config: RunConfig,
    state: RunState,
    progress: Callable[[RunState], None] | None,
    stop_after: int | None,
) -> None:
    digest = config.digest()
    alg = state.algorithm
    done = 0
    while alg.has_next():
        t0 = time.perf_counter()
        alg.next()
        _record(state)
        state.elapsed += time.perf_counter() - t0
        save_checkpoint(out / CHECKPOINT_FILE, digest, state)
        _write_csv(out / HISTORY_FILE, HISTORY_HEADER, [list(map(str, r)) for r in state.history])
        if progress is not None:
            progress(state)
        done += 1
        if stop_after is not None and done >= stop_after:
            return


def start_run(
    config: RunConfig,
    out: Path | str,
    *,
    force: bool = False,
    runner: Any = None,
    progress: Callable[[RunState], None] | None = None,
    stop_after: int | None = None,
) -> RunSummary | None:
    """Run `config` into folder `out` (refused if it holds another run, unless `force`).

    `stop_after` iterations (tests) leaves the run unfinished, as an interruption would,
    and returns None.
    """
    out = Path(out)
    present = [name for name in RUN_FILES if (out / name).exists()] if out.is_dir() else []
    if out.exists() and not out.is_dir():
        raise ModelFileError(f"--out {out} exists and is not a folder")
    if present and not force:
        raise ModelFileError(
            f"{out} holds another run ({', '.join(present)}); use --resume {out} to continue it "
            f"or --force to replace it"
        )
    # Build everything first: a bad configuration must fail before any file is touched.
    algorithm = make_algorithm(config)
    algorithm.setup(
        make_problem(config, runner),
        termination=("n_eval", config.evaluations),
        seed=config.seed,
    )
    output_folder(out, "--out")
    for name in present:
        (out / name).unlink()
    from hexa_pin.optim.archive import FrontArchive

    state = RunState(algorithm, FrontArchive.empty(len(GAMMA_NAMES)), [])
    _write_run_json(out, config, "running")
    _loop(out, config, state, progress, stop_after)
    if stop_after is not None and state.algorithm.has_next():
        return None
    return _finish(out, config, state, resumed=False)


def load_config(out: Path | str) -> RunConfig:
    data = _read_run_json(Path(out))
    try:
        config = RunConfig.from_json(data["config"])
    except (TypeError, InvalidInputError) as exc:
        raise ModelFileError(f"{Path(out) / RUN_FILE}: bad configuration: {exc}") from None
    if data.get("config_hash") not in (None, config.digest()):
        raise ModelFileError(f"{Path(out) / RUN_FILE}: config_hash does not match its config")
    return config


def resume_run(
    out: Path | str,
    *,
    expect: Mapping[str, Any] | None = None,
    runner: Any = None,
    progress: Callable[[RunState], None] | None = None,
    stop_after: int | None = None,
) -> RunSummary | None:
    """Continue the run in `out` from its checkpoint (from the start if it was stopped
    before the first one). `expect`: configuration fields the caller asked for; any that
    differ from the run's are refused rather than silently ignored."""
    out = Path(out)
    if not out.is_dir():
        raise ModelFileError(f"--resume {out}: no such folder")
    config = load_config(out)
    stored = config.to_json()
    for key, value in (expect or {}).items():
        want = json.loads(json.dumps(value, default=_json_default))
        have: Any = stored
        for part in key.split("."):
            have = have.get(part) if isinstance(have, dict) else None
        if have != want:
            theirs = "the default" if have is None else repr(have)
            raise ModelFileError(
                f"--resume {out}: {key}={want!r} differs from the run's {theirs}; "
                f"drop the option or start a new run"
            )
    data = _read_run_json(out)
    ckpt = out / CHECKPOINT_FILE
    if not ckpt.exists():
        if data.get("status") == "finished":
            raise ModelFileError(f"{out}: finished run without {CHECKPOINT_FILE}")
        return start_run(config, out, force=True, runner=runner, progress=progress,
                         stop_after=stop_after)
    state = load_checkpoint(ckpt, config.digest())
    state.algorithm.problem.runner = runner
    if not state.algorithm.has_next():
        summary = _finish(out, config, state, resumed=True)
        return dataclasses.replace(summary, already_finished=data.get("status") == "finished")
    _loop(out, config, state, progress, stop_after)
    if stop_after is not None and state.algorithm.has_next():
        return None
    return _finish(out, config, state, resumed=True)


def stderr_is_terminal() -> bool:
    return sys.stderr.isatty()
