"""The workspace volume: its convergence with the grid, its speed, and its independent checks.

    python tools/workspace_volume.py convergence [--steps 12,16,24,32,48,64,96] [--reference 192]
    python tools/workspace_volume.py speed [--repeats 7]
    python tools/workspace_volume.py checks [--samples 200000] [--seed 1]

`convergence` measures the usable and reachable volumes of the paper's Table 2 designs in
every layout and working mode (the paper's interference pairs: with every rod pair checked
no Table 2 design has a usable position) at each number of steps across the set, and prints
the largest and median relative error against the finest. `speed` times one design (design
60, tangential/minus, the paper's pairs) at the default and at the optimiser's coarse setting,
best of the repeats, with the kernel's own µs per pose measured in the same run (the machine
is shared: read the times against it). `checks` compares the grid's volumes with a Monte-Carlo
estimate on the numpy reference, one leg's reachable volume with its closed form, and the
largest box and cylinder with samples of them.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import positive_int, seed_int
from hexa_pin.families.hexa.constraints import ConstraintLimits
from hexa_pin.families.hexa.design import LAYOUTS, MODES, Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60, TABLE2
from hexa_pin.indices import settings_for
from hexa_pin.indices.batch import evaluate_gammas
from hexa_pin.volume import COARSE_STEPS, DEFAULT_STEPS, design_bounds, workspace_volume
from hexa_pin.volume.volumes import COARSE_REFINE_STEPS

PAPER_PAIRS = ConstraintLimits(interference="paper")


def _cases(ranks: list[int]) -> list[tuple[int, Design]]:
    rows = [r for r in TABLE2 if not ranks or r.rank in ranks]
    return [(r.rank, Design.from_gamma(r.gamma, layout, mode))
            for r in rows for layout in LAYOUTS for mode in MODES]


def _measure(design: Design, steps: int) -> tuple[float, float, float, float, float]:
    """Usable and reachable volume [m^3], box side and cylinder radius [m], CPU s."""
    settings = settings_for(design, limits=PAPER_PAIRS)
    start = time.process_time()
    r = workspace_volume(design, settings, steps=steps, scan=False)
    return (r.usable_volume, r.reachable_volume, r.box_side, r.cylinder_radius,
            time.process_time() - start)


def _error(value: float, reference: float) -> float:
    return abs(value / reference - 1.0)


def convergence(args: argparse.Namespace) -> int:
    steps = [int(s) for s in args.steps.split(",")]
    cases = _cases([int(r) for r in args.ranks.split(",")] if args.ranks else [])
    rows: dict[int, list[tuple[float, ...]]] = {n: [] for n in steps}
    reference = []
    for rank, design in cases:
        with _caps_lifted():  # the finest grid may need more points than a user's default
            ref = _measure(design, args.reference)
        reference.append(ref)
        for n in steps:
            rows[n].append(_measure(design, n))
        print(f"# design {rank} {design.layout}/{design.mode}: usable {ref[0]:.6g} m^3, "
              f"reachable {ref[1]:.6g} m^3, cube {ref[2]:.4g} m, cylinder r {ref[3]:.4g} m "
              f"at {args.reference} steps ({ref[4]:.1f} s)", flush=True)
    used = [k for k, ref in enumerate(reference) if ref[0] > 0.0]
    print(f"\n{len(cases)} cases (Table 2 designs x layouts x modes, the paper's pairs), "
          f"{len(used)} with a usable set; error = |value(steps) / value({args.reference}) - 1|"
          "; largest (median)\n")
    print("| steps | usable volume | reachable volume | cube side | cylinder radius "
          "| CPU ms per design, median (largest) |")
    print("|---|---|---|---|---|---|")
    for n in steps:
        cells = []
        for col, which in ((0, used), (1, range(len(cases))), (2, used), (3, used)):
            e = [_error(rows[n][k][col], reference[k][col]) for k in which]
            cells.append(f"{max(e):.2%} ({np.median(e):.2%})")
        cpu = [1e3 * v[4] for v in rows[n]]
        print(f"| {n} | {' | '.join(cells)} | {np.median(cpu):.0f} ({max(cpu):.0f}) |")
    groups = sorted({(d.layout, d.mode) for _, d in cases})
    print("\nusable volume by layout and mode, largest error over the Table 2 designs:\n")
    print("| steps | " + " | ".join(f"{lay}/{mode}" for lay, mode in groups) + " |")
    print("|---" * (len(groups) + 1) + "|")
    for n in steps:
        cells = []
        for lay, mode in groups:
            e = [_error(rows[n][k][0], reference[k][0]) for k in used
                 if (cases[k][1].layout, cases[k][1].mode) == (lay, mode)]
            cells.append(f"{max(e):.2%}" if e else "empty")
        print(f"| {n} | " + " | ".join(cells) + " |")
    return 0


@contextlib.contextmanager
def _caps_lifted() -> Iterator[None]:
    from hexa_pin.volume import measure

    caps = measure.MAX_LATTICE_POINTS, measure.MAX_POSES
    measure.MAX_LATTICE_POINTS, measure.MAX_POSES = 10 * caps[0], 10 * caps[1]
    try:
        yield
    finally:
        measure.MAX_LATTICE_POINTS, measure.MAX_POSES = caps


def _kernel_us_per_pose(design: Design) -> float:
    from hexa_pin.families.hexa.workspace import Workspace
    from hexa_pin.indices.fast import fast_local

    settings = settings_for(design, limits=PAPER_PAIRS)
    geom = settings.geometry(np.array([design.gamma]))
    poses = Workspace.paper_cube(21).positions
    fast_local(geom, poses, None, settings)
    start = time.perf_counter()
    fast_local(geom, poses, None, settings)
    return 1e6 * (time.perf_counter() - start) / len(poses)


def _best(run: Any, repeats: int) -> tuple[float, float, Any]:
    wall, cpu, out = math.inf, math.inf, None
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        out = run()
        wall, cpu = min(wall, time.perf_counter() - w), min(cpu, time.process_time() - c)
    return wall, cpu, out


def speed(args: argparse.Namespace) -> int:
    design = Design.from_gamma(PAPER_DESIGN_60, args.layout, args.mode)
    settings = settings_for(design, limits=PAPER_PAIRS)
    workspace_volume(design, settings, steps=COARSE_STEPS)  # compile and import first
    coarse = dict(steps=COARSE_STEPS, refine_steps=COARSE_REFINE_STEPS, scan=False,
                  reachable=False, error=False)  # as the optimiser measures
    settings_list = {
        f"default ({DEFAULT_STEPS} steps): usable volume and its bound": dict(
            reachable=False, scan=False, inscribed=()),
        f"default ({DEFAULT_STEPS} steps): usable volume, no bound": dict(
            reachable=False, scan=False, inscribed=(), error=False),
        f"default ({DEFAULT_STEPS} steps): usable and reachable volumes, bounds": dict(
            scan=False, inscribed=()),
        f"default ({DEFAULT_STEPS} steps): usable, box, cylinder": dict(reachable=False,
                                                                        scan=False),
        f"default ({DEFAULT_STEPS} steps): usable, reachable, box, cylinder, scan": {},
        f"optimiser ({COARSE_STEPS} steps, {COARSE_REFINE_STEPS} falsi step): usable volume":
            dict(coarse, inscribed=()),
        "optimiser: usable volume and box": dict(coarse, inscribed=("box",)),
        "optimiser: usable volume, box, cylinder": coarse,
    }
    print(f"design 60, {args.layout}/{args.mode}, the paper's pairs; best of {args.repeats}")
    print(f"kernel here now: {_kernel_us_per_pose(design):.2f} µs per pose")
    scoring = _best(lambda: evaluate_gammas(np.array([design.gamma]), settings), args.repeats)[1]
    print(f"one 729-pose scoring (evaluate_gammas, one design): {1e3 * scoring:.2f} CPU ms; "
          f"the bar for the default, 320 times that: {320e3 * scoring:.0f} ms\n")
    print("| setting | usable volume [m^3] | field evaluations | wall ms | CPU ms |")
    print("|---|---|---|---|---|")
    for name, kw in settings_list.items():
        wall, cpu, r = _best(lambda kw=kw: workspace_volume(design, settings, **kw), args.repeats)
        print(f"| {name} | {r.usable_volume:.6g} | {r.evaluations} | {1e3 * wall:.0f} | "
              f"{1e3 * cpu:.0f} |")
    print(f"\nkernel afterwards: {_kernel_us_per_pose(design):.2f} µs per pose")
    return 0


def checks(args: argparse.Namespace) -> int:
    from hexa_pin.checks.volume import (
        box_samples,
        measure_one_leg,
        monte_carlo_volume,
        one_leg_volume,
    )

    rng = np.random.default_rng(args.seed)
    design = Design.from_gamma(PAPER_DESIGN_60)
    exact = one_leg_volume(design.l1, design.l2)
    print(f"one leg's reachable set, z >= 0, design 60 (l1={design.l1}, l2={design.l2}): "
          f"closed form {exact:.6g} m^3")
    for n in (16, 32, DEFAULT_STEPS, 96):
        v = measure_one_leg(design, settings_for(design), n).volume
        print(f"  grid, {n} steps: {v:.6g} m^3 ({v / exact - 1:+.3%})")
    for layout, mode in ((lay, m) for lay in LAYOUTS for m in MODES):
        d = Design.from_gamma(PAPER_DESIGN_60, layout, mode)
        s = settings_for(d, limits=PAPER_PAIRS)
        r = workspace_volume(d, s)
        lower, upper = design_bounds(d, s)
        mc = monte_carlo_volume(d, s, lower, upper, args.samples, rng)
        total = r.usable_volume + sum(r.other_volumes)
        verdict = "inside" if mc.contains(total) else "OUTSIDE"
        print(f"design 60 {layout}/{mode}: grid {total:.6g} m^3 (usable {r.usable_volume:.6g}"
              f" + off the column {sum(r.other_volumes):.3g}); Monte Carlo on the numpy "
              f"reference, {args.samples} points: {mc.estimate:.6g} "
              f"[{mc.low:.6g}, {mc.high:.6g}] (95 %): {verdict}")
        if r.usable_volume > 0.0:
            ok, n = box_samples(d, s, r.box_center, r.box_size, 15)
            grown, _ = box_samples(d, s, r.box_center, r.box_size + r.resolution, 15)
            print(f"  box {r.box_side:.4f} m: {ok}/{n} sampled points usable; grown by the "
                  f"resolution {r.resolution:.4g} m: {n - grown}/{n} not usable")
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="what", required=True)
    c = sub.add_parser("convergence", help="volume against steps across the set")
    c.add_argument("--steps", default="12,16,24,32,48,64,96",
                   help="steps across the set to compare (default 12,16,24,32,48,64,96)")
    c.add_argument("--reference", type=positive_int, default=192,
                   help="steps of the reference measurement (default 192)")
    c.add_argument("--ranks", default="", help="Table 2 ranks to use (default all nine)")
    c.set_defaults(func=convergence)
    s = sub.add_parser("speed", help="ms per design at the default and coarse settings")
    s.add_argument("--repeats", type=positive_int, default=7, help="timed runs (default 7)")
    s.add_argument("--layout", choices=LAYOUTS, default="tangential",
                   help="(default tangential)")
    s.add_argument("--mode", choices=MODES, default="minus", help="(default minus)")
    s.set_defaults(func=speed)
    k = sub.add_parser("checks", help="Monte Carlo, the known answer, the inscribed box")
    k.add_argument("--samples", type=positive_int, default=200_000,
                   help="Monte-Carlo points per layout and mode (default 200000)")
    k.add_argument("--seed", type=seed_int, default=1, help="Monte-Carlo seed (default 1)")
    k.set_defaults(func=checks)
    args = p.parse_args(argv)
    return int(args.func(args))


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
