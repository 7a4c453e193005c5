"""Milliseconds per design of `hexa_pin.cycle_time` at the default grid, split into IK and
dynamics (the path's coefficients) and the solver (TOPP-RA).

    OMP_NUM_THREADS=1 python tools/bench_cycle.py [--designs 20] [--rounds 5] [--seed 0]

Designs: the paper's design 60 and seeded random designs of the paper's ranges, both
layouts, on the shipped task scaled into the paper's cube. Each design's cycle time, then
its IK and dynamics alone and its solver alone, run `--rounds` times after a warm-up; the
least CPU time (process time, one core: numpy's threads set to one) of each is kept, then
the median and the worst over the designs are printed.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import int_at_least, positive_int, seed_int
from hexa_pin.cycle import timing as cycle
from hexa_pin.cycle import topp
from hexa_pin.cycle.task import load_task
from hexa_pin.cycle.timing import DEFAULT_GRID
from hexa_pin.families.hexa.design import Design, random_designs
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

TASK = Path(__file__).resolve().parent / "tasks" / "paper_cube.yaml"


def _best(fn: Callable[[], object], rounds: int) -> float:
    """The least CPU time [ms] of `rounds` calls of fn (process time: what this process ran,
    not the wall clock, which other processes on a shared machine stretch)."""
    best = float("inf")
    for _ in range(rounds):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return 1e3 * best


def measure(designs: list[Design], task_path: Path, grid: int, rounds: int) -> np.ndarray:
    """(designs, 3) best-round CPU [total, IK and dynamics, solver] ms of each feasible
    design: `cycle_time` whole, then its two parts alone on the same grid."""
    task = load_task(task_path)
    path = cycle.task_path(task)
    s = path.grid(grid, cycle.BLEND_DENSITY, cycle.MIN_BLEND_INTERVALS)
    rows = []
    for design in designs:
        if not cycle.cycle_time(design, task, grid=grid).feasible:  # also the warm-up
            continue
        total = _best(lambda d=design: cycle.cycle_time(d, task, grid=grid), rounds)
        dyn_ms = _best(lambda d=design: cycle.path_dynamics(d, task, path.sample(s)), rounds)
        dyn = cycle.path_dynamics(design, task, path.sample(s))
        xmax = cycle.speed_bound(dyn, task.motor.max_speed_rad_s)
        solver_ms = _best(lambda y=dyn, x=xmax: topp.solve(s, y.A, y.B, y.C,
                                                       task.motor.peak_torque_Nm, x), rounds)
        rows.append((total, dyn_ms, solver_ms))
    return np.array(rows)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--designs", type=int_at_least(0), default=20,
                   help="random designs per layout besides design 60 (default 20)")
    p.add_argument("--rounds", type=positive_int, default=5,
                   help="timed runs per design, the best kept (default 5)")
    p.add_argument("--grid", type=int_at_least(2), default=DEFAULT_GRID,
                   help=f"solver grid intervals (default {DEFAULT_GRID}, the library's)")
    p.add_argument("--seed", type=seed_int, default=0, help="random designs' seed (default 0)")
    p.add_argument("--task", type=Path, default=TASK,
                   help="task file (default tools/tasks/paper_cube.yaml)")
    args = p.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    designs = [Design.from_gamma(PAPER_DESIGN_60, layout=layout)
               for layout in ("radial", "tangential")]
    for layout in ("radial", "tangential"):
        designs += random_designs(rng, args.designs, layout=layout)
    ms = measure(designs, args.task, args.grid, args.rounds)
    print(f"cycle_time per design, grid {args.grid}, {len(ms)} feasible of {len(designs)} "
          f"designs, best of {args.rounds} rounds each [CPU ms]")
    print("| part | median | worst |")
    print("|---|---|---|")
    for k, name in enumerate(("total", "IK and dynamics", "solver (TOPP-RA)")):
        print(f"| {name} | {np.median(ms[:, k]):.2f} | {np.max(ms[:, k]):.2f} |")
    rest = ms[:, 0] - ms[:, 1] - ms[:, 2]
    print(f"| rest (path, profiles, binding) | {np.median(rest):.2f} | {np.max(rest):.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
