"""µs per pose of the index-and-constraint evaluation, five routes, one process, one run.

    python tools/bench_indices.py [--designs 200] [--grid 9] [--pin-poses N] [--json]

Routes, all single-threaded (BLAS pinned to one thread before numpy loads):
- the compiled kernel (`hexa_pin.kernel.kernel`) on every pose of --designs random designs;
- the optimiser's loop (`evaluate_gammas`): the same kernel on one pose of each mirror pair
  (`hexa_pin.indices.symmetry`), timed per pose of the workspace;
- the numpy reference (`backend="numpy"`), on a tenth of the designs, every pose;
- the Pinocchio route: J and M from the closed-chain model (`pinocchio_jacobian_and_mass`:
  assembly, constraint Jacobian, null space, crba) and the same two SVDs, for the paper's
  design 60 over the grid (or its first --pin-poses poses);
- the same, and the constraints measured on the model (`pinocchio_margins`: reach from its
  elbow circles, joint angles from its frames, clearances from coal's capsule distances):
  the kernel's whole job;
- the kernel's two SVDs alone (`inverse_condition_blocks`) on the kernel's own J_d and M J
  matrices of the same designs, in the kernel's blocks: the kernel less that is what it
  would cost with SVDs for free, and bounds the ratios any faster exact SVD could give.
Each keeps its best of --repeats rounds in which the routes take turns. The Pinocchio model
is built outside the routes' timing; building one for a new design (rendering the xacro,
building the closed chain and the links' capsules) takes its turn in the same rounds, on a
fresh design each round, and is also shown spread over the grid's poses, since scoring a
new design that way needs both.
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
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

from hexa_pin.checks.margins import LinkCollisions, link_collisions, pinocchio_margins  # noqa: E402
from hexa_pin.cli import pipe_safe  # noqa: E402
from hexa_pin.commands._common import positive_int, seed_int  # noqa: E402
from hexa_pin.families.hexa.design import Design  # noqa: E402
from hexa_pin.families.hexa.geometry import Geometry  # noqa: E402
from hexa_pin.families.hexa.kinematics import homogenise, leg_state  # noqa: E402
from hexa_pin.families.hexa.model.pinocchio_model import (  # noqa: E402
    HexaModel,
    assemble,
    build_hexa,
    jacobian_and_mass_at,
    pinocchio_jacobian_and_mass,
)
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60, PAPER_LOWER, PAPER_UPPER  # noqa: E402
from hexa_pin.indices import (  # noqa: E402
    IndexSettings,
    evaluate_gammas,
    index_matrices,
    inverse_condition,
)
from hexa_pin.indices.fast import fast_local  # noqa: E402
from hexa_pin.kernel.kernel import inverse_condition_blocks  # noqa: E402
from hexa_pin.kernel.lanes import LANES  # noqa: E402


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


def kernel_matrices(gammas: np.ndarray, settings: IndexSettings) -> tuple[np.ndarray, np.ndarray]:
    """The J_d and M J the kernel takes the SVDs of, at every pose of each design, laid out
    in its blocks as (B, 6, 6, LANES): a design's last block repeats its last pose, and an
    irregular pose has the identity. From the numpy reference, a few designs at a time."""
    ws = settings.workspace()
    order = np.minimum(np.arange(-(-ws.size // LANES) * LANES), ws.size - 1)
    rot = None if ws.rotations is None else ws.rotations[order]
    out: tuple[list[np.ndarray], list[np.ndarray]] = ([], [])
    for chunk in np.array_split(gammas, -(-len(gammas) // 20)):
        geom = settings.geometry(chunk).expand(1)
        regular, *mats = index_matrices(geom, leg_state(geom, ws.positions[order], rot), settings)
        for a, acc in zip(mats, out, strict=True):
            a = np.where(regular[..., None, None], a, np.eye(6))
            acc.append(a.reshape(-1, LANES, 6, 6).transpose(0, 2, 3, 1))
    return np.concatenate(out[0]), np.concatenate(out[1])


def svds_alone(Jd: np.ndarray, MJ: np.ndarray, per_design: int) -> None:
    """The kernel's two SVDs on `kernel_matrices`, a design at a time as the kernel meets
    them: all in one call the matrices (85 MB at the defaults) stream from memory, which
    the kernel's never do, and take ~15 % longer."""
    for i in range(0, len(Jd), per_design):
        inverse_condition_blocks(Jd[i : i + per_design])
        inverse_condition_blocks(MJ[i : i + per_design])


def _build(design: Design, settings: IndexSettings) -> None:
    link_collisions(build_hexa(design), settings.limits)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--designs", type=positive_int, default=200,
        help="random designs in the paper's ranges for the kernel's routes (default 200)",
    )
    p.add_argument("--grid", type=positive_int, default=9, help="poses per axis (default 9)")
    p.add_argument(
        "--pin-poses", type=positive_int, default=None,
        help="Pinocchio route poses (default: the grid)",
    )
    p.add_argument(
        "--repeats", type=positive_int, default=3,
        help="rounds, the routes taking turns; each keeps its best (default 3)",
    )
    p.add_argument("--seed", type=seed_int, default=0, help="of the random designs (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    return p.parse_args(argv)


def measure(args: argparse.Namespace) -> dict[str, Any]:
    """Every route timed in the same rounds, and how far the routes' outputs agree."""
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
    Jd, MJ = kernel_matrices(gammas, settings)
    inverse_condition_blocks(Jd[:1])  # compile
    t_fast, t_mirror, t_numpy, t_pin, t_job, t_svd, t_build = _best_of(
        [
            lambda: evaluate_gammas(gammas, settings, mirror=False),
            lambda: evaluate_gammas(gammas, settings),
            lambda: evaluate_gammas(few, settings, backend="numpy", mirror=False),
            lambda: pinocchio_route(hexa, pos),
            lambda: pinocchio_whole_job(hexa, links, pos),
            lambda: svds_alone(Jd, MJ, -(-grid_poses // LANES)),
            # a new design each round, taking its turn with the rest (timed apart, a burst
            # of load on the machine once took it from 24 to 40 ms)
            lambda: _build(Design.from_gamma(next(fresh)), settings),
        ],
        args.repeats,
    )
    t_fast /= poses
    t_mirror /= poses
    t_numpy /= few_poses
    t_pin /= len(pos)
    t_job /= len(pos)
    t_svd /= poses
    t_rest = t_fast - t_svd
    t_pin_built = t_job + t_build / grid_poses
    # the Pinocchio routes do the kernel's job: the same 1/k and geometric margins
    job = pinocchio_whole_job(hexa, links, pos)
    kJ, kM, margins = fast_local(Geometry.stack([d]), pos, None, settings)
    agree = float(max(np.abs(kJ[0] - job.pop("inv_kJ")).max(),
                      np.abs(kM[0] - job.pop("inv_kM")).max()))
    # the SVDs alone compute the kernel's 1/k_J (irregular poses aside: 0 in the kernel)
    kernel_kJ = fast_local(settings.geometry(gammas), ws.positions, ws.rotations, settings)[0]
    alone_kJ = inverse_condition_blocks(Jd).reshape(args.designs, -1)[:, :grid_poses]
    svd_agree = float(np.abs(alone_kJ - kernel_kJ)[kernel_kJ > 0.0].max())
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
        "us_per_pose_two_svds_alone": t_svd * 1e6,
        "us_per_pose_numba_without_svds": t_rest * 1e6,
        # a tiny batch can time the SVDs alone above the kernel: no bound then
        "ratio_pinocchio_over_numba_without_svds": t_pin / t_rest if t_rest > 0 else None,
        "ratio_pinocchio_whole_job_over_numba_without_svds": t_job / t_rest if t_rest > 0 else None,
        "svds_alone_vs_numba_max_abs_diff": svd_agree,
        "pinocchio_vs_numba_max_abs_diff": agree,
        "pinocchio_poses": len(pos),
        "pinocchio_whole_job_vs_numba_margins_max_abs_diff": margins_agree,
    }
    return out


def print_table(out: dict[str, Any], grid_poses: int) -> None:
    """The routes as a markdown table, then the like-for-like bound and the agreement."""
    t_fast = out["us_per_pose_numba"] / 1e6
    t_mirror = out["us_per_workspace_pose_mirror"] / 1e6
    t_numpy = out["us_per_pose_numpy"] / 1e6
    t_pin = out["us_per_pose_pinocchio"] / 1e6
    t_job = out["us_per_pose_pinocchio_whole_job"] / 1e6
    t_build = out["ms_pinocchio_model_build"] / 1e3
    t_pin_built = out["us_per_pose_pinocchio_with_build"] / 1e6
    t_svd = out["us_per_pose_two_svds_alone"] / 1e6
    t_rest = out["us_per_pose_numba_without_svds"] / 1e6
    agree = out["pinocchio_vs_numba_max_abs_diff"]
    svd_agree = out["svds_alone_vs_numba_max_abs_diff"]
    margins_agree = out["pinocchio_whole_job_vs_numba_margins_max_abs_diff"]
    print(
        f"{out['designs']} designs x {grid_poses} poses (grid {out['grid']}), "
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
        f"| the kernel's two SVDs alone, on its own matrices | {t_svd * 1e6:.2f} | "
        f"{t_svd / t_fast:.2f}× | |"
    )
    print(
        f"| the kernel less its SVDs (what free SVDs would leave) | {t_rest * 1e6:.2f} | "
        f"{t_rest / t_fast:.2f}× | |"
    )
    print()  # ends the markdown table
    if t_rest > 0:
        print(
            f"with SVDs for free, like for like: Pinocchio route / kernel {t_pin / t_rest:.0f}×, "
            f"its whole job / kernel {t_job / t_rest:.0f}×"
        )
    print(
        f"largest |1/k| difference, Pinocchio vs compiled, {out['pinocchio_poses']} poses: "
        f"{agree:.1e}; "
        f"largest margin difference, whole job vs compiled: {margins_agree:.1e} (rad, m); "
        f"largest 1/k_J difference, SVDs alone vs kernel: {svd_agree:.1e}"
    )


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    out = measure(args)
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
        return 0
    print_table(out, out["grid"] ** 3)
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
