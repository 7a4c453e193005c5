"""µs per pose of the index-and-constraint evaluation, five routes, one process, one run.

    python tools/bench_indices.py [--designs 200] [--grid 9] [--pin-poses N] [--json]

Routes, all single-threaded (BLAS pinned to one thread before numpy loads):
- the compiled kernel (`hexa_pin.fast`) on every pose of --designs random designs;
- the optimiser's loop (`evaluate_gammas`): the same kernel on one pose of each mirror pair
  (`hexa_pin.symmetry`), timed per pose of the workspace;
- the numpy reference (`backend="numpy"`), on a tenth of the designs, every pose;
- the Pinocchio route: J and M from the closed-chain model (`pinocchio_jacobian_and_mass`:
  assembly, constraint Jacobian, null space, crba) and the same two SVDs, for the paper's
  design 60 over the grid (or its first --pin-poses poses);
- the same, and the constraints measured on the model (`pinocchio_margins`: reach from its
  elbow circles, joint angles from its frames, clearances from coal's capsule distances):
  the kernel's whole job.
Each keeps its best of --repeats rounds in which the routes take turns. The Pinocchio model
is built outside that timing; building one for a new design (rendering the xacro, building
the closed chain and the links' capsules) is timed on its own, on fresh designs, and also
shown spread over the grid's poses, since scoring a new design that way needs both.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from hexa_pin.cli import pipe_safe  # noqa: E402
from hexa_pin.commands._common import positive_int, seed_int  # noqa: E402
from hexa_pin.design import PAPER_DESIGN_60, PAPER_LOWER, PAPER_UPPER, Design  # noqa: E402
from hexa_pin.fast import fast_local  # noqa: E402
from hexa_pin.geometry import Geometry  # noqa: E402
from hexa_pin.indices import IndexSettings, evaluate_gammas, inverse_condition  # noqa: E402
from hexa_pin.kinematics import homogenise  # noqa: E402
from hexa_pin.model.margins import LinkCollisions, link_collisions, pinocchio_margins  # noqa: E402
from hexa_pin.model.pinocchio_model import (  # noqa: E402
    HexaModel,
    assemble,
    build_hexa,
    jacobian_and_mass_at,
    pinocchio_jacobian_and_mass,
)


def _best_of(fns, repeats: int) -> list[float]:
    """Best time of each function over `repeats` rounds, the functions taking turns within a
    round: a burst of load from the machine's neighbours then slows every route, not one, and
    the ratios stay fair."""
    best = [np.inf] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - t)
    return best


def _indices(hexa: HexaModel, J: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return inverse_condition(homogenise(J, hexa.design.r_P)), inverse_condition(M @ J)


def pinocchio_route(hexa: HexaModel, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return _indices(hexa, *pinocchio_jacobian_and_mass(hexa, positions))


def pinocchio_whole_job(
    hexa: HexaModel, links: LinkCollisions, positions: np.ndarray
) -> dict[str, np.ndarray]:
    """The indices and every margin the kernel computes, from one assembly of the poses."""
    qs = assemble(hexa, positions)
    inv_kJ, inv_kM = _indices(hexa, *jacobian_and_mass_at(hexa, qs))
    return {**pinocchio_margins(hexa, qs, collisions=links), "inv_kJ": inv_kJ, "inv_kM": inv_kM}


def _build(design: Design, settings: IndexSettings) -> None:
    link_collisions(build_hexa(design), settings.limits)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--designs", type=positive_int, default=200)
    p.add_argument("--grid", type=positive_int, default=9)
    p.add_argument(
        "--pin-poses", type=positive_int, default=None,
        help="Pinocchio route poses (default: the grid)",
    )
    p.add_argument("--repeats", type=positive_int, default=3)
    p.add_argument("--seed", type=seed_int, default=0)
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)

    rng = np.random.default_rng(args.seed)
    gammas = rng.uniform(PAPER_LOWER, PAPER_UPPER, (args.designs, 5))
    settings = IndexSettings(grid=args.grid)
    ws = settings.workspace()
    grid_poses = ws.size
    poses = args.designs * grid_poses
    evaluate_gammas(gammas[:2], settings)  # compile (cached on disk after the first run)
    few = gammas[: max(1, args.designs // 10)]
    few_poses = len(few) * grid_poses
    d = Design.from_gamma(PAPER_DESIGN_60)
    pos = ws.positions[: args.pin_poses]  # None: all of them
    hexa = build_hexa(d)
    links = link_collisions(hexa, settings.limits)
    pinocchio_whole_job(hexa, links, pos[:2])  # first-call costs
    fresh = iter(rng.uniform(PAPER_LOWER, PAPER_UPPER, (args.repeats, 5)))
    (t_build,) = _best_of([lambda: _build(Design.from_gamma(next(fresh)), settings)], args.repeats)
    t_fast, t_mirror, t_numpy, t_pin, t_job = _best_of(
        [
            lambda: evaluate_gammas(gammas, settings, mirror=False),
            lambda: evaluate_gammas(gammas, settings),
            lambda: evaluate_gammas(few, settings, backend="numpy", mirror=False),
            lambda: pinocchio_route(hexa, pos),
            lambda: pinocchio_whole_job(hexa, links, pos),
        ],
        args.repeats,
    )
    t_fast /= poses
    t_mirror /= poses
    t_numpy /= few_poses
    t_pin /= len(pos)
    t_job /= len(pos)
    t_pin_built = t_job + t_build / grid_poses
    # the Pinocchio routes do the kernel's job: the same 1/k and geometric margins
    job = pinocchio_whole_job(hexa, links, pos)
    kJ, kM, margins = fast_local(Geometry.stack([d]), pos, None, settings)
    agree = float(max(np.abs(kJ[0] - job.pop("inv_kJ")).max(),
                      np.abs(kM[0] - job.pop("inv_kM")).max()))
    names = settings.constraint_names
    margins_agree = max(float(np.abs(margins[0, :, names.index(k)] - v).max())
                        for k, v in job.items())

    out = {
        "machine": f"{platform.processor() or platform.machine()}, 1 thread",
        "grid": args.grid,
        "designs": args.designs,
        "us_per_pose_numba": t_fast * 1e6,
        "us_per_workspace_pose_mirror": t_mirror * 1e6,
        "us_per_pose_numpy": t_numpy * 1e6,
        "us_per_pose_pinocchio": t_pin * 1e6,
        "ms_pinocchio_model_build": t_build * 1e3,
        "ratio_pinocchio_over_numba": t_pin / t_fast,
        "ratio_pinocchio_over_mirror": t_pin / t_mirror,
        "us_per_pose_pinocchio_whole_job": t_job * 1e6,
        "ratio_pinocchio_whole_job_over_numba": t_job / t_fast,
        "ratio_pinocchio_whole_job_over_mirror": t_job / t_mirror,
        "us_per_pose_pinocchio_with_build": t_pin_built * 1e6,
        "ratio_pinocchio_with_build_over_numba": t_pin_built / t_fast,
        "ratio_pinocchio_with_build_over_mirror": t_pin_built / t_mirror,
        "ratio_numpy_over_numba": t_numpy / t_fast,
        "pinocchio_vs_numba_max_abs_diff": agree,
        "pinocchio_whole_job_vs_numba_margins_max_abs_diff": margins_agree,
    }
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
        return 0
    print(
        f"{args.designs} designs x {grid_poses} poses (grid {args.grid}), "
        "indices + all constraints, 1 thread"
    )
    print("| route | µs per pose | vs compiled | vs optimiser's loop |")
    print("|---|---|---|---|")
    print(f"| compiled kernel (numba), every pose | {t_fast * 1e6:.2f} | 1 | |")
    print(
        f"| optimiser's loop: the kernel on one pose per mirror pair | {t_mirror * 1e6:.2f} | "
        f"{t_mirror / t_fast:.2f}× | 1 |"
    )
    print(f"| numpy reference, every pose | {t_numpy * 1e6:.2f} | {t_numpy / t_fast:.1f}× | |")
    print(
        f"| Pinocchio route (J, M + SVDs), every pose | {t_pin * 1e6:.0f} | "
        f"{t_pin / t_fast:.0f}× | {t_pin / t_mirror:.0f}× |"
    )
    print(
        f"| … and the constraints on the model, coal's distances (the kernel's whole job) | "
        f"{t_job * 1e6:.0f} | {t_job / t_fast:.0f}× | {t_job / t_mirror:.0f}× |"
    )
    print(
        f"| … and its model built per design ({t_build * 1e3:.0f} ms) over {grid_poses} poses "
        f"| {t_pin_built * 1e6:.0f} | {t_pin_built / t_fast:.0f}× | "
        f"{t_pin_built / t_mirror:.0f}× |"
    )
    print(
        f"largest |1/k| difference, Pinocchio vs compiled, {len(pos)} poses: {agree:.1e}; "
        f"largest margin difference, whole job vs compiled: {margins_agree:.1e} (rad, m)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
