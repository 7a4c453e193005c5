"""µs per pose of the full motor torques τ, against today's pose kernel and Pinocchio, one run.

    python tools/bench_dynamics.py [--designs 200] [--grid 9] [--pin-poses N] [--json]

Routes, all single-threaded (BLAS pinned to one thread before numpy loads), at the poses of
the workspace grid, each pose with its own random motion (|v| <= 1 m/s, |ω| <= 2 rad/s,
|a| <= 10 m/s², |α| <= 20 rad/s²), a payload off the platform's centre, gravity +z:
- the compiled inverse dynamics (`hexa_pin.kernel.torque_kernel`): τ at every pose of --designs
  random designs;
- today's pose kernel (`hexa_pin.kernel.kernel` through `fast_local`): IK, J, M, both
  indices and every constraint, on the same designs and poses: the cost τ is measured against;
- the numpy reference (`hexa_pin.inverse_dynamics`), for the paper's design 60 over the grid;
- the Pinocchio route to the same τ (`hexa_pin.checks.dynamics.pinocchio_torques`: assembly,
  the closures' null spaces, the consistent joint acceleration, Sᵀ rnea), for design 60 over
  the grid (or its first --pin-poses poses), its model built outside the timing.
Each keeps its best of --repeats rounds in which the routes take turns. The kernel's τ at
Pinocchio's poses is compared with Pinocchio's.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
from bench_indices import _best_of  # noqa: E402

from hexa_pin.checks.dynamics import VERIFY_PAYLOAD, pinocchio_torques, random_motions  # noqa: E402
from hexa_pin.cli import pipe_safe  # noqa: E402
from hexa_pin.commands._common import positive_int, seed_int  # noqa: E402
from hexa_pin.families.hexa.design import Design  # noqa: E402
from hexa_pin.families.hexa.geometry import Geometry  # noqa: E402
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics  # noqa: E402
from hexa_pin.families.hexa.loads import CEILING_GRAVITY  # noqa: E402
from hexa_pin.families.hexa.model.pinocchio_model import build_hexa  # noqa: E402
from hexa_pin.families.hexa.motion import platform_motion  # noqa: E402
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60, PAPER_LOWER, PAPER_UPPER  # noqa: E402
from hexa_pin.indices import IndexSettings  # noqa: E402
from hexa_pin.indices.fast import fast_local  # noqa: E402
from hexa_pin.indices.fast_torque import fast_torques  # noqa: E402

#: What the issue asks: τ at most this many times today's kernel per pose ...
KERNEL_TARGET = 1.5
#: ... and at least this many times faster than the Pinocchio route.
PINOCCHIO_TARGET = 100.0


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--designs", type=positive_int, default=200,
                   help="random designs in the paper's ranges for the kernels (default 200)")
    p.add_argument("--grid", type=positive_int, default=9, help="poses per axis (default 9)")
    p.add_argument("--pin-poses", type=positive_int, default=None,
                   help="Pinocchio route poses (default: the grid)")
    p.add_argument("--repeats", type=positive_int, default=3,
                   help="rounds, the routes taking turns; each keeps its best (default 3)")
    p.add_argument("--seed", type=seed_int, default=0,
                   help="of the random designs and motions (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    return p.parse_args(argv)


def measure(args: argparse.Namespace) -> dict[str, Any]:
    """Every route timed in the same rounds, and the kernel's τ against Pinocchio's."""
    rng = np.random.default_rng(args.seed)
    gammas = rng.uniform(PAPER_LOWER, PAPER_UPPER, (args.designs, 5))
    settings = IndexSettings(grid=args.grid)
    x = settings.workspace().positions
    n = len(x)
    v, w, a, al = random_motions(rng, n, 1.0, 10.0)
    motions = np.concatenate([v, w, a, al], axis=1)
    geom = settings.geometry(gammas)
    g = np.array(CEILING_GRAVITY)
    d60 = Design.from_gamma(PAPER_DESIGN_60)
    hexa = build_hexa(d60)
    k = n if args.pin_poses is None else min(args.pin_poses, n)
    pin_motion = platform_motion(x[:k], v[:k], a[:k], None, w[:k], al[:k])
    # first calls: numba compiles (cached on disk after the first run), Pinocchio warms up
    fast_torques(Geometry.stack([d60]), x[:2], None, motions[:2])
    fast_local(settings.geometry(gammas[:1]), x[:2], None, settings)
    pinocchio_torques(hexa, platform_motion(x[:2], v[:2], a[:2], None, w[:2], al[:2]), g)
    t_tau, t_kernel, t_numpy, t_pin = _best_of(
        [
            lambda: fast_torques(geom, x, None, motions, g, VERIFY_PAYLOAD),
            lambda: fast_local(geom, x, None, settings),
            lambda: inverse_dynamics(d60, x, v, a, None, w, al, g, VERIFY_PAYLOAD),
            lambda: pinocchio_torques(hexa, pin_motion, g, VERIFY_PAYLOAD),
        ],
        args.repeats,
    )
    poses = args.designs * n
    t_tau, t_kernel, t_numpy, t_pin = t_tau / poses, t_kernel / poses, t_numpy / n, t_pin / k
    tau_pin = pinocchio_torques(hexa, pin_motion, g, VERIFY_PAYLOAD)[0]
    tau_fast, ok = fast_torques(Geometry.stack([d60]), x[:k], None, motions[:k], g,
                                VERIFY_PAYLOAD)
    agree = float(np.max(np.abs(tau_fast[0] - tau_pin)) / np.max(np.abs(tau_pin)))
    return {
        "machine": f"{platform.processor() or platform.machine()}, 1 thread",
        "grid": args.grid,
        "designs": args.designs,
        "us_per_pose_torque_kernel": t_tau * 1e6,
        "us_per_pose_pose_kernel": t_kernel * 1e6,
        "us_per_pose_torque_numpy": t_numpy * 1e6,
        "us_per_pose_torque_pinocchio": t_pin * 1e6,
        "ratio_torque_kernel_over_pose_kernel": t_tau / t_kernel,
        "ratio_pinocchio_over_torque_kernel": t_pin / t_tau,
        "ratio_numpy_over_torque_kernel": t_numpy / t_tau,
        "target_torque_kernel_over_pose_kernel": KERNEL_TARGET,
        "target_pinocchio_over_torque_kernel": PINOCCHIO_TARGET,
        "pinocchio_poses": k,
        "pinocchio_poses_regular_in_kernel": int(ok.sum()),
        "torque_kernel_vs_pinocchio_max_rel_diff": agree,
    }


def print_table(out: dict[str, Any]) -> None:
    t_tau = out["us_per_pose_torque_kernel"]
    t_kernel = out["us_per_pose_pose_kernel"]
    t_numpy = out["us_per_pose_torque_numpy"]
    t_pin = out["us_per_pose_torque_pinocchio"]
    print(f"{out['designs']} designs x {out['grid'] ** 3} poses (grid {out['grid']}), "
          "one random motion per pose, payload, gravity +z; 1 thread")
    print("| route | µs per pose | vs τ kernel |")
    print("|---|---|---|")
    print(f"| τ, compiled kernel (numba) | {t_tau:.2f} | 1 |")
    print(f"| today's pose kernel: IK, J, M, both indices, all constraints | {t_kernel:.2f} | "
          f"{t_kernel / t_tau:.2f}× |")
    print(f"| τ, numpy reference (design 60) | {t_numpy:.2f} | {t_numpy / t_tau:.1f}× |")
    print(f"| τ, Pinocchio route (design 60: Sᵀ rnea with the closures' motion) | {t_pin:.0f} | "
          f"{t_pin / t_tau:.0f}× |")
    print()  # ends the markdown table
    ratio = out["ratio_torque_kernel_over_pose_kernel"]
    speedup = out["ratio_pinocchio_over_torque_kernel"]
    print(f"τ kernel / pose kernel: {ratio:.2f} (target <= {KERNEL_TARGET:g}: "
          f"{'met' if ratio <= KERNEL_TARGET else 'NOT met'}); Pinocchio / τ kernel: "
          f"{speedup:.0f}× (target >= {PINOCCHIO_TARGET:g}×: "
          f"{'met' if speedup >= PINOCCHIO_TARGET else 'NOT met'})")
    print(f"largest |τ| difference, kernel vs Pinocchio, {out['pinocchio_poses']} poses: "
          f"{out['torque_kernel_vs_pinocchio_max_rel_diff']:.1e} of the largest |τ|")


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    out = measure(args)
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
        return 0
    print_table(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
