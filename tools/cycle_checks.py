"""The checks of a cycle time, as tables: grid refinement, the fine-grid reference, uniform
time scaling, the limits between grid points and the replay in Pinocchio.

    python tools/cycle_checks.py [--task tools/tasks/paper_cube.yaml] [--layout radial]

For the paper's design 60 on the task: the way there's time by TOPP-RA on grids of 25 to
800 intervals (both of toppra's discretisations, the default blend-dense grid and one as
dense in the blends as elsewhere) against the forward-backward phase-plane reference on
`--reference-grid` intervals, with each profile's largest excess over the limits at the
grid points and between them; the same at the default grid for blends from the task's
down to none (a stop at each corner), with the speed at the corners; the fastest quintic
rest-to-rest law (bisection on its duration) and the least speed-up of TOPP's own
profile; the replay's drift against the RK4 steps per interval.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from hexa_pin.checks import cycle as checks
from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import int_at_least
from hexa_pin.cycle import timing as cycle
from hexa_pin.cycle.task import load_task
from hexa_pin.families.hexa.design import LAYOUTS, Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

TASK = Path(__file__).resolve().parent / "tasks" / "paper_cube.yaml"
GRIDS = (25, 50, 100, 200, 400, 800)
#: Blends [m] below the task's: down to none, where each corner is a stop.
BLENDS_M = (1e-3, 1e-4, 1e-5, 1e-6, 0.0)


def refinement(design: Design, task_file: Path, reference_grid: int) -> None:
    task = load_task(task_file)
    ref = checks.reference_time(design, task, grid=reference_grid)
    print(f"reference (forward-backward, {reference_grid} intervals): {ref:.6f} s each way")
    print("| intervals | scheme | grid | time [s] | vs reference | over limits at grid | "
          "between |")
    print("|---|---|---|---|---|---|---|")
    for scheme in ("interpolation", "collocation"):
        for density in (cycle.BLEND_DENSITY, 1.0):
            saved = cycle.BLEND_DENSITY
            cycle.BLEND_DENSITY = density
            try:
                for n in GRIDS:
                    r = cycle.cycle_time(design, task, grid=n, scheme=scheme)
                    over = checks.overshoot(design, task, r, sub=10)
                    kind = f"blends x{density:g}"
                    print(f"| {n} | {scheme} | {kind} | {r.move_time:.6f} | "
                          f"{100 * (r.move_time / ref - 1):+.2f} % | "
                          f"{100 * over.at_grid:+.3f} % | {100 * over.between:+.3f} % |")
            finally:
                cycle.BLEND_DENSITY = saved


def blends(design: Design, task_file: Path, reference_grid: int) -> None:
    task = load_task(task_file)
    print(f"blends at the default grid ({cycle.DEFAULT_GRID}), reference on {reference_grid} "
          "intervals and every blend")
    print("| blend [mm] | picks/min | way there [s] | vs reference | over limits between | "
          "ṡ at the corners [m/s] |")
    print("|---|---|---|---|---|---|")
    for blend in sorted({task.path.blend_m, *BLENDS_M}, reverse=True):
        if blend > task.path.blend_m:
            continue
        t = replace(task, path=replace(task.path, blend_m=blend))
        r = cycle.cycle_time(design, t)
        ref = checks.reference_time(design, t, grid=reference_grid)
        over = checks.overshoot(design, t, r, sub=10)
        corners = np.cumsum(cycle.task_path(t).lengths)[:-1]
        at = np.interp(corners, r.s, r.sd)  # grid points (the blends' midpoints, stops)
        print(f"| {1e3 * blend:g} | {r.picks_per_minute:.1f} | {r.move_time:.6f} | "
              f"{100 * (r.move_time / ref - 1):+.2f} % | {100 * over.between:+.2f} % | "
              f"{', '.join(f'{v:.3g}' for v in at)} |")


def scaling_and_replay(design: Design, task_file: Path) -> None:
    from hexa_pin.checks.cycle_replay import replay

    task = load_task(task_file)
    r = cycle.cycle_time(design, task)
    quintic = checks.scaling_bisection(design, task)
    speedup = checks.profile_speedup(design, task, r)
    print(f"TOPP-RA (default grid {cycle.DEFAULT_GRID}): {r.move_time:.6f} s each way; the "
          f"fastest quintic law: {quintic:.6f} s ({quintic / r.move_time:.3f} x); TOPP's "
          f"profile run x{speedup:.5f} as long is the fastest that keeps the limits")
    print("| RK4 steps per interval | platform drift [m] | motor-angle drift [rad] | "
          "closure gap [m] |")
    print("|---|---|---|---|")
    for sub in (1, 2, 4, 8, 16):
        run = replay(design, task, r, substeps=sub)
        print(f"| {sub} | {run.position_drift:.3e} | {run.angle_drift:.3e} | "
              f"{run.closure_gap:.3e} |")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", type=Path, default=TASK,
                   help="task file (default tools/tasks/paper_cube.yaml)")
    p.add_argument("--layout", choices=LAYOUTS, default="radial",
                   help="design 60's arm layout (default radial)")
    p.add_argument("--reference-grid", type=int_at_least(100), default=20000,
                   help="intervals of the phase-plane reference (default 20000)")
    args = p.parse_args(argv)
    design = Design.from_gamma(PAPER_DESIGN_60, layout=args.layout)
    print(f"design 60 ({args.layout}), task {args.task.name}")
    refinement(design, args.task, args.reference_grid)
    blends(design, args.task, args.reference_grid)
    scaling_and_replay(design, args.task)
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
