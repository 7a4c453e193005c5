"""The run loop: an iteration, a checkpoint, again; start, resume, finish.

Exactness of a resume: evaluation is deterministic, the only random numbers come from the
algorithm's Generator, and the checkpoint, taken between iterations, holds every evaluation
made; a resume runs the algorithm again from its seed over those iterations with the
recorded evaluations served back (`hexa_pin.optim.replay`), checks it reaches the recorded
history and Generator state, and continues live: the uninterrupted run, bit for bit.

The driver keeps its own archive of the feasible non-dominated designs among everything
evaluated, for any algorithm, and writes that one: for the Bees Algorithm it equals the
algorithm's archive; for NSGA-II it is at least as good as the final population's front.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.errors import InvalidInputError, ModelFileError
from hexa_pin.families.hexa.design import GAMMA_NAMES
from hexa_pin.io.files import check_replaceable, foreign_entries, output_folder, remove_stale_temps
from hexa_pin.io.locks import FOLDER_LOCK, hold_lock
from hexa_pin.optim.config import RunConfig, _json_default, make_algorithm, make_problem
from hexa_pin.optim.folder import (
    CHECKPOINT_FILE,
    FIGURES_DIR,
    HISTORY_FILE,
    HISTORY_HEADER,
    LEGACY_CHECKPOINT_FILE,
    PARETO_FILE,
    RUN_FILES,
    Checkpoint,
    RunState,
    Snapshot,
    _read_run_json,
    _write_csv,
    _write_run_json,
    load_checkpoint,
    load_config,
    pareto_header,
    pareto_rows,
    save_checkpoint,
)
from hexa_pin.optim.objectives import Bound, hv_reference, objective


@dataclass(frozen=True)
class RunSummary:
    out: Path
    evaluations: int
    archive_size: int
    hypervolume: float
    wall_time: float
    resumed: bool
    already_finished: bool = False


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
    objectives = [objective(n) for n in config.objectives]
    values = np.column_stack([o.from_minimise(state.archive.F[:, k])
                              for k, o in enumerate(objectives)])
    _write_csv(out / PARETO_FILE, pareto_header(config.objectives),
               pareto_rows(state.archive.X, values, layout, mode))
    _write_csv(out / HISTORY_FILE, HISTORY_HEADER, [list(map(str, r)) for r in state.history])
    n_eval = int(state.algorithm.evaluator.n_eval)
    hv = state.archive.hypervolume()
    reference = [float(o.from_minimise(np.array(r))) + 0.0
                 for o, r in zip(objectives, state.archive.reference, strict=True)]
    # the paper's objectives keep the key earlier run.json files had
    key = "hypervolume_reference_eta" if config.paper_objectives else "hypervolume_reference"
    _write_run_json(out, config, "finished", evaluations=n_eval,
                    iterations=len(state.history), archive_size=len(state.archive),
                    hypervolume=hv, wall_time_s=state.elapsed, **{key: reference})
    return RunSummary(out, n_eval, len(state.archive), hv, state.elapsed, resumed)


#: A checkpoint is written after an iteration once this many times the previous one's
#: writing time has passed since it, so that writing them takes at most about 1/20 of a run
#: however long its log grows (a log of 50 000 evaluations takes ~0.2 s to write); while
#: writes are quick, that is after every iteration. An interrupt (Ctrl-C, SIGTERM) writes
#: the last iteration's at once; after kill -9 a resume redoes the iterations since the
#: last one, to the same result.
CHECKPOINT_SPACING = 20.0


class _Checkpoints:
    """The checkpoints of one loop, spaced as `CHECKPOINT_SPACING` says."""

    def __init__(self, path: Path, digest: str, state: RunState) -> None:
        self.path, self.digest, self.state = path, digest, state
        self.pending: Snapshot | None = None
        self.cost = 0.0
        self.last = time.perf_counter()

    def iteration_done(self) -> None:
        self.pending = Snapshot.of(self.state)
        if time.perf_counter() - self.last >= CHECKPOINT_SPACING * self.cost:
            self.write()

    def write(self) -> None:
        """Write the last iteration's, unless written already."""
        if self.pending is None:
            return
        t0 = time.perf_counter()
        save_checkpoint(self.path, self.digest, self.state.log, self.pending)
        self.last = time.perf_counter()
        self.cost, self.pending = self.last - t0, None


def _loop(
    out: Path,
    config: RunConfig,
    state: RunState,
    progress: Callable[[RunState], None] | None,
    stop_after: int | None,
) -> None:
    checkpoints = _Checkpoints(out / CHECKPOINT_FILE, config.digest(), state)
    alg = state.algorithm
    done = 0
    try:
        while alg.has_next() and (stop_after is None or done < stop_after):
            t0 = time.perf_counter()
            alg.next()
            _record(state)
            state.elapsed += time.perf_counter() - t0
            checkpoints.iteration_done()
            _write_csv(out / HISTORY_FILE, HISTORY_HEADER,
                       [list(map(str, r)) for r in state.history])
            if progress is not None:
                progress(state)
            done += 1
    finally:  # the end, a stop or an interrupt: the last iteration is checkpointed
        checkpoints.write()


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

    The folder is owned for the run's life (`hexa_pin.io.locks`): another process writing
    there is refused. `stop_after` iterations (tests) leaves the run unfinished, as an
    interruption would, and returns None.
    """
    out = _folder_path(out, "--out")
    if out.exists() and not out.is_dir():
        raise ModelFileError(f"--out {out} exists and is not a folder")
    _refuse_foreign(out)  # before the lock file is made, too
    state = _new_state(config, runner)  # a bad configuration fails before any write
    output_folder(out, "--out")
    with hold_lock(out / FOLDER_LOCK, _owner(out)):
        return _start(config, out, state, force, progress, stop_after)


def _folder_path(out: Path | str, option: str) -> Path:
    if not str(out).strip():  # Path("") would be the current folder
        raise InvalidInputError(f"{option} '': an empty path names no folder; give one")
    return Path(out)


def _refuse_foreign(out: Path) -> None:
    """A run goes into a new or empty folder, or one holding a run (and its figures) only."""
    if not out.is_dir():
        return
    foreign = foreign_entries(out, (*RUN_FILES, FIGURES_DIR))
    if foreign:
        more = f" and {len(foreign) - 3} more" if len(foreign) > 3 else ""
        raise InvalidInputError(
            f"--out {str(out)!r} holds files that are not a run's "
            f"({', '.join(map(repr, foreign[:3]))}{more}); give a new or empty folder"
        )


def _new_state(config: RunConfig, runner: Any, checkpoint: Checkpoint | None = None) -> RunState:
    """A run at its start: the algorithm set up from the configuration and its seed, its
    evaluations logged (and served from `checkpoint`'s, if given, until they run out)."""
    from hexa_pin.optim.archive import FrontArchive
    from hexa_pin.optim.replay import EvaluationLog

    log = EvaluationLog(checkpoint.arrays if checkpoint is not None else None)
    algorithm = make_algorithm(config)
    algorithm.setup(make_problem(config, runner, log), termination=("n_eval", config.evaluations),
                    seed=config.seed)
    elapsed = checkpoint.elapsed if checkpoint is not None else 0.0
    return RunState(algorithm, FrontArchive.empty(len(GAMMA_NAMES), reference_point(config)), [],
                    log, elapsed)


def reference_point(config: RunConfig) -> tuple[float, ...]:
    """The run's hypervolume reference point in pymoo's F (`objectives.hv_reference`)."""
    bounds = [Bound.parse(c) for c in config.constraints]
    return tuple(float(objective(n).to_minimise(np.array(hv_reference(n, bounds))))
                 + 0.0 for n in config.objectives)  # + 0.0: no -0.0


def _owner(out: Path) -> str:
    return f"run folder {str(out)!r}"


def _start(
    config: RunConfig,
    out: Path,
    state: RunState,
    force: bool,
    progress: Callable[[RunState], None] | None,
    stop_after: int | None,
) -> RunSummary | None:
    """`start_run` in a folder this process owns."""
    _refuse_foreign(out)
    remove_stale_temps(out)  # of a write a kill interrupted
    # a link or anything else but a regular file is refused, --force or not
    present = [name for name in RUN_FILES if check_replaceable(out / name)]
    if present and not force:
        raise ModelFileError(
            f"{out} holds another run ({', '.join(present)}); use --resume {out} to continue it "
            f"or --force to replace it"
        )
    for name in present:
        (out / name).unlink()
    _write_run_json(out, config, "running")
    _loop(out, config, state, progress, stop_after)
    if stop_after is not None and state.algorithm.has_next():
        return None
    return _finish(out, config, state, resumed=False)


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
    out = _folder_path(out, "--resume")
    if not out.is_dir():
        raise ModelFileError(f"--resume {out}: no such folder")
    with hold_lock(out / FOLDER_LOCK, _owner(out)):
        return _resume(out, expect, runner, progress, stop_after)


def _resume(
    out: Path,
    expect: Mapping[str, Any] | None,
    runner: Any,
    progress: Callable[[RunState], None] | None,
    stop_after: int | None,
) -> RunSummary | None:
    """`resume_run` in a folder this process owns."""
    remove_stale_temps(out)  # of a write a kill interrupted
    config = load_config(out)
    _check_expected(out, config, expect or {})
    data = _read_run_json(out)
    if (out / LEGACY_CHECKPOINT_FILE).exists():
        raise ModelFileError(
            f"{out / LEGACY_CHECKPOINT_FILE} is a checkpoint of an earlier hexa-pin, a pickle, "
            f"which is never loaded (it could run code); start the run again with "
            f"--out {out} --force"
        )
    ckpt = out / CHECKPOINT_FILE
    if not ckpt.exists():
        if data.get("status") == "finished":
            raise ModelFileError(f"{out}: finished run without {CHECKPOINT_FILE}")
        return _start(config, out, _new_state(config, runner), True, progress, stop_after)
    state = _replay(ckpt, config, runner)
    if not state.algorithm.has_next():
        summary = _finish(out, config, state, resumed=True)
        return dataclasses.replace(summary, already_finished=data.get("status") == "finished")
    _loop(out, config, state, progress, stop_after)
    if stop_after is not None and state.algorithm.has_next():
        return None
    return _finish(out, config, state, resumed=True)


def _check_expected(out: Path, config: RunConfig, expect: Mapping[str, Any]) -> None:
    """Refuse configuration fields the caller asked for that differ from the run's."""
    stored = json.loads(json.dumps(dataclasses.asdict(config), default=_json_default))
    for key, value in expect.items():
        want = json.loads(json.dumps(value, default=_json_default))
        have: Any = stored
        for part in key.split("."):
            have = have.get(part) if isinstance(have, dict) else None
        if have != want:
            theirs = "the default" if have is None else repr(have)
            asked = f"{key}={want!r}"
            if len(asked) + len(theirs) > 120:  # a task: one line, not two documents
                asked, theirs = f"the {key} given", "none" if have is None else "one"
            raise ModelFileError(
                f"--resume {out}: {asked} differs from the run's {theirs}; "
                f"drop the option or start a new run"
            )


def _replay(path: Path, config: RunConfig, runner: Any) -> RunState:
    """The run's state at its checkpoint, reached by running it again over the recorded
    evaluations (module docstring); ModelFileError if it does not get there exactly."""
    from hexa_pin.optim.replay import CheckpointMismatch

    checkpoint = load_checkpoint(path, config.digest())
    try:
        state = _new_state(config, runner, checkpoint)
        for k, row in enumerate(checkpoint.history, start=1):
            if not state.algorithm.has_next():
                raise CheckpointMismatch(f"the run ends before iteration {k}")
            state.algorithm.next()
            _record(state)
            if state.history[-1] != row:
                raise CheckpointMismatch(f"iteration {k} gives {state.history[-1]}, not {row}")
        if state.log.replaying:
            raise CheckpointMismatch(f"{state.log.recorded - state.log.cursor} evaluations "
                                     "are left over")
        if state.algorithm.random_state.bit_generator.state != checkpoint.rng_state:
            raise CheckpointMismatch("the random generator ends in another state")
    except CheckpointMismatch as exc:
        raise ModelFileError(
            f"checkpoint {path} does not replay ({exc}): written by another version or "
            f"edited; left as is, --force starts the run afresh"
        ) from None
    return state


def load_state(out: Path | str, runner: Any = None) -> RunState:
    """The state of the run in `out` at its last checkpoint (the algorithm included)."""
    out = Path(out)
    return _replay(out / CHECKPOINT_FILE, load_config(out), runner)
