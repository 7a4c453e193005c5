"""`hexa-pin optimize`: the paper's design problem, or one of the user's objectives, with the
Bees Algorithm, NSGA-II or NSGA-III.

Exit status: 0 a front was found, 1 the search found no feasible design (pareto.csv is
written with its header only), 2 bad input or a refused run folder / checkpoint.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from hexa_pin.cycle.task import shipped_tasks
from hexa_pin.errors import InvalidInputError, interruption
from hexa_pin.families.hexa.design import GAMMA_NAMES, LAYOUTS, MODES
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.optim.config import (
    ALGORITHMS,
    DEFAULT_EVALUATIONS,
    TUNED_BEES_UP_TO,
    RunConfig,
    default_algorithm,
    settings_dict,
)
from hexa_pin.optim.folder import CHECKPOINT_FILE, PARETO_FILE, RunState
from hexa_pin.optim.objectives import OBJECTIVES, Bound, parse_objectives
from hexa_pin.optim.run import RunSummary, resume_run, start_run

from ._common import (
    add_index_args,
    apply_index_options,
    index_options,
    path_arg,
    positive_int,
    workers_int,
)


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "optimize",
        help="multi-objective design optimisation (Bees Algorithm, NSGA-II, NSGA-III)",
        description="Optimise the design vector within the paper's ranges, subject to the "
        "paper's constraints: by default the global indices (eta_J, eta_M); with --objectives "
        "two or more of eta_J, eta_M, the usable workspace volume, the largest cube and "
        "cylinder in it, and the cycle time on a task. Writes into --out run.json at the "
        "start, history.csv after every iteration, a checkpoint after every iteration (or "
        "less often once writing it would cost more than 1/20 of the time, and at once on "
        "Ctrl-C), and pareto.csv with run.json's results at the end.",
    )
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", type=path_arg, metavar="DIR",
                       help="folder for a new run (new, empty, or one holding a run)")
    where.add_argument("--resume", type=path_arg, metavar="DIR", help="continue the run in DIR")
    p.add_argument("--algorithm", choices=ALGORITHMS, default=None,
                   help="default: the best front measured for the budget, the tuned Bees up "
                   f"to {TUNED_BEES_UP_TO} evaluations and NSGA-II beyond (--preset paper: "
                   "the paper's Table 1 Bees); nsga3: NSGA-III, for many objectives")
    goal = p.add_argument_group("objectives")
    goal.add_argument("--objectives", default=None, metavar="A,B[,...]",
                      help=f"two or more of {', '.join(OBJECTIVES)} (default eta_J,eta_M); "
                      "volume [m^3], box_side and cylinder_radius [m] at the coarse workspace "
                      "setting, cycle_time [s] with --task")
    goal.add_argument("--task", type=path_arg, default=None, metavar="NAME|FILE",
                      help="the task of cycle_time: a shipped task by name "
                      f"({', '.join(shipped_tasks())}) or a task file (YAML)")
    goal.add_argument("--constraint", action="append", default=None, metavar="NAME<=V",
                      help="bound an objective, e.g. cycle_time<=0.5 or volume>=0.01 "
                      "(units as above); repeatable")
    p.add_argument("--seed", type=int, default=None, help="random seed (default 1)")
    p.add_argument(
        "--evaluations",
        type=positive_int,
        default=None,
        help="evaluation budget, infeasible designs counted; the run stops after the "
        "iteration that reaches it, so it may spend up to one iteration more "
        f"(default {DEFAULT_EVALUATIONS})",
    )
    p.add_argument("--layout", choices=LAYOUTS, default=None, help="arm layout (default radial)")
    p.add_argument("--mode", choices=MODES, default=None, help="IK working mode (default minus)")
    p.add_argument(
        "--bounds",
        action="append",
        default=None,
        metavar="NAME=LO:HI",
        help=f"override a search range ({', '.join(GAMMA_NAMES)}; theta_P in deg); repeatable, "
        "once per variable",
    )
    add_index_args(p)
    bees = p.add_argument_group("Bees Algorithm (with --algorithm bees: the paper's Table 1)")
    bees.add_argument(
        "--preset",
        choices=("paper", "tuned"),
        default=None,
        help="paper: Table 1 (n=150, m=70, nsp=30); tuned: smaller sites drawn from the "
        "archive, shrinking and abandonment (measured in tools/compare_optimisers.py)",
    )
    bees.add_argument("--selection", choices=("random_nd", "dominance"), default=None)
    bees.add_argument("--shrink", type=float, default=None, help="neighbourhood shrink factor")
    bees.add_argument("--stlim", type=positive_int, default=None, help="site abandonment limit")
    p.add_argument("--force", action="store_true", help="replace a run already in --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--workers", type=workers_int, default=1, help="local evaluation processes")
    p.add_argument("--dask", metavar="ADDRESS", default=None, help="dask.distributed scheduler")
    p.set_defaults(func=run)


def parse_bounds(items: list[str] | None) -> tuple[tuple[float, ...], tuple[float, ...]]:
    lower, upper = [float(v) for v in PAPER_LOWER], [float(v) for v in PAPER_UPPER]
    given: dict[str, str] = {}
    for item in items or []:
        name, sep, rng = item.partition("=")
        if name in given:
            raise InvalidInputError(
                f"--bounds {name} is given twice ({given[name]!r} and {item!r}); give each "
                "variable once")
        given[name] = item
        lo_text, sep2, hi_text = rng.partition(":")
        if not sep or not sep2 or name not in GAMMA_NAMES:
            raise InvalidInputError(
                f"--bounds {item!r}: expected NAME=LO:HI with NAME one of {', '.join(GAMMA_NAMES)}"
            )
        try:
            lo, hi = float(lo_text), float(hi_text)
        except ValueError:
            raise InvalidInputError(f"--bounds {item!r}: LO and HI must be numbers") from None
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise InvalidInputError(f"--bounds {item!r}: LO and HI must be finite")
        i = GAMMA_NAMES.index(name)
        lower[i], upper[i] = lo, hi
    return tuple(lower), tuple(upper)


def _bees_params(args: argparse.Namespace) -> dict[str, Any]:
    from hexa_pin.optim.bees import TUNED_PARAMS

    params: dict[str, Any] = dict(TUNED_PARAMS) if args.preset == "tuned" else {}
    if args.selection is not None:
        params["selection"] = args.selection
    if args.shrink is not None:
        params["shrink"] = args.shrink
    if args.stlim is not None:
        params["stlim"] = args.stlim
    return params


def _goals(args: argparse.Namespace) -> dict[str, Any]:
    """The objectives, constraints and task the options give, as RunConfig fields."""
    out: dict[str, Any] = {}
    if args.objectives is not None:
        out["objectives"] = parse_objectives(args.objectives)
    if args.constraint:
        out["constraints"] = tuple(Bound.parse(c).text for c in args.constraint)
    if args.task is not None:
        from hexa_pin.cycle.task import load_task
        from hexa_pin.cycle.timing import task_path

        task = load_task(args.task)
        try:
            task_path(task)
        except InvalidInputError as exc:
            raise InvalidInputError(f"--task {args.task}: {exc}") from None
        out["task"] = task.to_dict()
    return out


def _config(args: argparse.Namespace) -> RunConfig:
    from hexa_pin.indices import IndexSettings

    evaluations = args.evaluations or DEFAULT_EVALUATIONS
    goals = _goals(args)
    params = _bees_params(args)
    bees_options = args.preset is not None or bool(params)
    if args.algorithm is None and not bees_options:
        algorithm, params = default_algorithm(evaluations)
    else:
        algorithm = args.algorithm or "bees"
    if bees_options and algorithm != "bees":
        raise InvalidInputError(
            "--preset/--selection/--shrink/--stlim apply to --algorithm bees only"
        )
    kw: dict[str, Any] = {
        k: getattr(args, k) for k in ("layout", "mode") if getattr(args, k) is not None
    }
    settings = apply_index_options(IndexSettings(**kw), index_options(args))
    lower, upper = parse_bounds(args.bounds)
    return RunConfig(
        algorithm=algorithm,
        seed=1 if args.seed is None else args.seed,
        evaluations=evaluations,
        lower=lower,
        upper=upper,
        settings=settings_dict(settings),
        algorithm_params=params,
        **goals,
    )


def _expected(args: argparse.Namespace) -> dict[str, Any]:
    """The options given with --resume, as configuration fields to check against the run."""
    expect: dict[str, Any] = {}
    for key in ("algorithm", "seed", "evaluations"):
        if getattr(args, key) is not None:
            expect[key] = getattr(args, key)
    for key in ("layout", "mode"):
        if getattr(args, key) is not None:
            expect[f"settings.{key}"] = getattr(args, key)
    for key, value in index_options(args).items():
        if key == "limits":
            expect["settings.limits.interference"] = value.interference
        else:
            expect[f"settings.{key}"] = value
    for key, value in _bees_params(args).items():
        expect[f"algorithm_params.{key}"] = value
    if args.bounds:
        lower, upper = parse_bounds(args.bounds)
        expect["lower"], expect["upper"] = list(lower), list(upper)
    for key, value in _goals(args).items():
        expect[key] = list(value) if isinstance(value, tuple) else value
    return expect


@contextlib.contextmanager
def _runner(args: argparse.Namespace) -> Iterator[Any]:
    if args.dask is not None:
        if args.workers != 1:
            raise InvalidInputError("--dask and --workers N exclude each other")
        from hexa_pin.optim.parallel import dask_runner

        with dask_runner(args.dask) as runner:
            yield runner
    elif args.workers > 1:
        from hexa_pin.optim.parallel import process_runner

        with process_runner(args.workers) as runner:
            yield runner
    else:
        yield None


class _Progress:
    """tqdm bar on stderr: evaluations, archive size, hypervolume."""

    def __init__(self, total: int) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=total, unit="eval", file=sys.stderr, dynamic_ncols=True)
        self.done = 0

    def __call__(self, state: RunState) -> None:
        n = int(state.algorithm.evaluator.n_eval)
        hv = f"{state.archive.hypervolume():.5f}"
        self.bar.set_postfix(archive=len(state.archive), hv=hv, refresh=False)
        self.bar.update(n - self.done)
        self.done = n

    def close(self) -> None:
        self.bar.close()


def run(args: argparse.Namespace) -> int:
    show = not args.quiet and sys.stderr.isatty()
    if args.resume is not None:
        from hexa_pin.optim.folder import load_config

        config = load_config(args.resume)
        expect = _expected(args)
    else:
        config = _config(args)
    progress = _Progress(config.evaluations) if show else None
    out = args.resume if args.resume is not None else args.out
    try:
        with _runner(args) as runner:
            if args.resume is not None:
                summary = resume_run(args.resume, expect=expect, runner=runner, progress=progress)
            else:
                summary = start_run(config, args.out, force=args.force, runner=runner,
                                    progress=progress)
    except KeyboardInterrupt as exc:
        status, word = interruption(exc)
        if (Path(out) / CHECKPOINT_FILE).exists():
            print(f"hexa-pin optimize: {word}; {out} holds the last iteration's "
                  f"checkpoint: continue with hexa-pin optimize --resume {out}", file=sys.stderr)
        else:
            print(f"hexa-pin optimize: {word} before the first checkpoint; "
                  f"hexa-pin optimize --resume {out} starts it afresh", file=sys.stderr)
        return status
    finally:
        if progress is not None:
            progress.close()
    assert summary is not None
    return _report(config, summary)


def _report(config: RunConfig, s: RunSummary) -> int:
    where = s.out / PARETO_FILE
    if s.already_finished:
        print(f"{s.out}: run already finished", file=sys.stderr)
    if s.archive_size == 0:
        print(
            f"hexa-pin optimize: no feasible design in {s.evaluations} evaluations; "
            f"{where} has its header only (widen --bounds or relax the settings"
            f"{' or the --constraint bounds' if config.constraints else ''})",
            file=sys.stderr,
        )
        return 1
    print(
        f"{config.algorithm}: {s.evaluations} evaluations, {s.archive_size} designs on the "
        f"front, hypervolume {s.hypervolume:.6g}, {s.wall_time:.1f} s -> {where}"
    )
    return 0
