"""The run loop: an iteration, a checkpoint, again; start, resume, finish.

Exactness of a resume: evaluation is deterministic, the only random numbers come from the
algorithm's Generator, and the checkpoint is taken between iterations, so continuing from it
replays the uninterrupted run bit for bit.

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

from hexa_pin.design import GAMMA_NAMES
from hexa_pin.errors import ModelFileError
from hexa_pin.files import check_replaceable, output_folder
from hexa_pin.locks import FOLDER_LOCK, hold_lock
from hexa_pin.optim.config import RunConfig, _json_default, make_algorithm, make_problem
from hexa_pin.optim.folder import (
    CHECKPOINT_FILE,
    HISTORY_FILE,
    HISTORY_HEADER,
    PARETO_FILE,
    PARETO_HEADER,
    RUN_FILES,
    RunState,
    _read_run_json,
    _write_csv,
    _write_run_json,
    load_checkpoint,
    load_config,
    pareto_rows,
    save_checkpoint,
)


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

    The folder is owned for the run's life (`hexa_pin.locks`): another process writing
    there is refused. `stop_after` iterations (tests) leaves the run unfinished, as an
    interruption would, and returns None.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ModelFileError(f"--out {out} exists and is not a folder")
    algorithm = _new_algorithm(config, runner)  # a bad configuration fails before any write
    output_folder(out, "--out")
    with hold_lock(out / FOLDER_LOCK, _owner(out)):
        return _start(config, out, algorithm, force, progress, stop_after)


def _new_algorithm(config: RunConfig, runner: Any) -> Any:
    algorithm = make_algorithm(config)
    algorithm.setup(make_problem(config, runner), termination=("n_eval", config.evaluations),
                    seed=config.seed)
    return algorithm


def _owner(out: Path) -> str:
    return f"run folder {str(out)!r}"


def _start(
    config: RunConfig,
    out: Path,
    algorithm: Any,
    force: bool,
    progress: Callable[[RunState], None] | None,
    stop_after: int | None,
) -> RunSummary | None:
    """`start_run` in a folder this process owns."""
    # a link or anything else but a regular file is refused, --force or not
    present = [name for name in RUN_FILES if check_replaceable(out / name)]
    if present and not force:
        raise ModelFileError(
            f"{out} holds another run ({', '.join(present)}); use --resume {out} to continue it "
            f"or --force to replace it"
        )
    for name in present:
        (out / name).unlink()
    from hexa_pin.optim.archive import FrontArchive

    state = RunState(algorithm, FrontArchive.empty(len(GAMMA_NAMES)), [])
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
    out = Path(out)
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
        return _start(config, out, _new_algorithm(config, runner), True, progress, stop_after)
    state = load_checkpoint(ckpt, config.digest())
    state.algorithm.problem.runner = runner
    if not state.algorithm.has_next():
        summary = _finish(out, config, state, resumed=True)
        return dataclasses.replace(summary, already_finished=data.get("status") == "finished")
    _loop(out, config, state, progress, stop_after)
    if stop_after is not None and state.algorithm.has_next():
        return None
    return _finish(out, config, state, resumed=True)
