"""What cycle time says about the paper: design 60's cycle time and picks per minute, and
whether the dexterity indices rank designs as the cycle time does.

    python tools/cycle_paper.py [--samples 200] [--seed 0] [--grid 100] [--runs RUN ...]

Design 60 on both shipped tasks, both arm layouts, with the tasks' motor and payload. Then,
per layout, the paper's Table 2 designs, `--samples` seeded random designs of the paper's
ranges (eq. 65) and as many that meet its constraints on its cube: η_J, η_M (hexa-pin's
default index settings) and the picks per minute on the cube task; Spearman's ρ between each index
and the picks per minute (ρ > 0: the index ranks designs as the cycle does). With
`--runs`, the same over the Pareto front of each run folder (`optimize`, `reproduce`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import int_at_least, positive_int, seed_int
from hexa_pin.cycle.task import load_task
from hexa_pin.cycle.timing import DEFAULT_GRID, cycle_time
from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa.design import LAYOUTS, Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60, PAPER_LOWER, PAPER_UPPER, table2_gammas
from hexa_pin.indices import IndexSettings, evaluate_gammas

TASKS = Path(__file__).resolve().parent / "tasks"
#: Random draws per wanted design meeting the paper's constraints (about 1 in 40 radial
#: designs of the ranges meets them with hexa-pin's default settings).
FEASIBLE_DRAWS = 100


def design_60(grid: int) -> None:
    print("| task | layout | cycle [s] | picks/min | each way [s] | binding |")
    print("|---|---|---|---|---|---|")
    for name in ("standard.yaml", "paper_cube.yaml"):
        task = load_task(TASKS / name)
        for layout in LAYOUTS:
            r = cycle_time(Design.from_gamma(PAPER_DESIGN_60, layout=layout), task, grid=grid)
            if not r.feasible:
                print(f"| {name} | {layout} | infeasible: {r.reason} | | | |")
                continue
            kinds = sorted({s.limit for s in r.segments})
            print(f"| {name} | {layout} | {r.cycle_time:.4f} | {r.picks_per_minute:.1f} | "
                  f"{r.move_time:.4f} | {', '.join(kinds)} |")


def picks(gammas: np.ndarray, layout: str, grid: int) -> np.ndarray:
    task = load_task(TASKS / "paper_cube.yaml")
    return np.array([cycle_time(Design.from_gamma(g, layout=layout), task,
                                grid=grid).picks_per_minute for g in gammas])


def correlations(samples: int, seed: int, grid: int) -> None:
    rng = np.random.default_rng(seed)
    print("| layout | designs | ρ(η_J, picks/min) | ρ(η_M, picks/min) | ρ(η_J, η_M) | "
          "picks/min range |")
    print("|---|---|---|---|---|---|")
    for layout in LAYOUTS:
        settings = IndexSettings(layout=layout)
        drawn = rng.uniform(PAPER_LOWER, PAPER_UPPER, size=(FEASIBLE_DRAWS * samples, 5))
        feasible = drawn[evaluate_gammas(drawn, settings).feasible][:samples]
        sets = (("Table 2", table2_gammas()), ("random", drawn[:samples]),
                ("random, meeting the constraints", feasible))
        for label, gammas in sets:
            if len(gammas) < 3:
                print(f"| {layout} | {label}: {len(gammas)} designs, too few | | | | |")
                continue
            ev = evaluate_gammas(gammas, settings)
            print(_rho_row(f"{layout} | {label}", ev.eta_J, ev.eta_M,
                           picks(gammas, layout, grid)))


def _rho_row(label: str, eta_j: np.ndarray, eta_m: np.ndarray, ppm: np.ndarray) -> str:
    ok = ppm > 0
    rj = spearmanr(eta_j[ok], ppm[ok]).statistic
    rm = spearmanr(eta_m[ok], ppm[ok]).statistic
    rjm = spearmanr(eta_j[ok], eta_m[ok]).statistic
    return (f"| {label} ({ok.sum()} of {len(ppm)} do the cycle) | {rj:+.3f} | {rm:+.3f} | "
            f"{rjm:+.3f} | {ppm[ok].min():.0f} .. {ppm[ok].max():.0f} |")


def fronts(runs: list[Path], grid: int) -> None:
    """ρ over the Pareto front of each run folder (`optimize --out`, `reproduce`), with the
    front's own η_J, η_M and its designs' layout and physical data."""
    from hexa_pin.optim.results import load_pareto

    task = load_task(TASKS / "paper_cube.yaml")
    for run in runs:
        try:
            front = load_pareto(run)
        except ModelFileError as exc:
            if "holds no designs" not in str(exc):
                raise
            print(f"| - | front of {run.name}: no feasible design | | | | |")
            continue
        ppm = np.array([cycle_time(d, task, grid=grid).picks_per_minute for d in front.designs])
        print(_rho_row(f"{front.layout} | front of {run.name}", front.eta_J, front.eta_M, ppm))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--samples", type=positive_int, default=200,
                   help="random feasible designs per layout (default 200)")
    p.add_argument("--seed", type=seed_int, default=0, help="random designs' seed (default 0)")
    p.add_argument("--runs", type=Path, nargs="*", default=[], metavar="RUN",
                   help="run folders whose fronts to rank as well (default none)")
    p.add_argument("--grid", type=int_at_least(2), default=DEFAULT_GRID,
                   help=f"solver grid intervals (default {DEFAULT_GRID})")
    args = p.parse_args(argv)
    print("Design 60, the shipped tasks' motor and payload:")
    design_60(args.grid)
    print()
    print("Indices against picks per minute on paper_cube.yaml (Spearman's rho):")
    correlations(args.samples, args.seed, args.grid)
    try:
        fronts(args.runs, args.grid)
    except ModelFileError as exc:
        print(f"cycle_paper: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
