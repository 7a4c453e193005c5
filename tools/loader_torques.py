"""The exported package in Pinocchio, MuJoCo and pybullet, both mounts: static motor torques
against `hexa_pin.inverse_dynamics`.

    python tools/loader_torques.py [--gamma ...] [--layout radial] [--poses 8] [--seed 0]
                                   [--tilt 10] [--json]

For each mount (ceiling, floor) a description package is written into a temporary folder and
loaded by each loader on its own default gravity (`hexa_pin.checks.loaders`); at `--poses`
regular poses (tilts up to `--tilt` degrees) the torques that hold the platform at rest are
compared with the analytic ones for that mount: max_i |Δτ_i| / max_i |τ_i| per pose, worst
pose. pybullet runs with its default solver and with its Dantzig solver; it is skipped (and
says so) when it is not installed.
"""

from __future__ import annotations

import argparse
import functools
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.checks import loaders
from hexa_pin.checks.poses import sample_poses
from hexa_pin.commands._common import positive_int, seed_int
from hexa_pin.errors import HexaPinError
from hexa_pin.families.hexa.design import LAYOUTS, Design, parse_gamma
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.loads import MOUNT_GRAVITY
from hexa_pin.families.hexa.model.package import write_package
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.indices import global_indices, settings_for

LOADERS = {
    "pinocchio": loaders.pinocchio_static_torques,
    "mujoco": loaders.mujoco_static_torques,
    "pybullet": loaders.pybullet_static_torques,
    "pybullet dantzig": functools.partial(loaders.pybullet_static_torques, solver="dantzig"),
}


def measure(design: Design, poses: int, seed: int, tilt: float) -> dict[str, Any]:
    """Worst relative error per (mount, loader), the poses' count and the settings."""
    x, R = sample_poses(design, poses, np.random.default_rng(seed), tilt)
    settings = settings_for(design)
    scores = global_indices(design, settings=settings)
    worst: dict[str, dict[str, float | None]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for mount, gravity in MOUNT_GRAVITY.items():
            folder = write_package(design, Path(tmp) / mount, scores, settings, mount=mount)
            rest = np.zeros_like(x)
            ref = inverse_dynamics(design, x, rest, rest, R, gravity=gravity)
            worst[mount] = {}
            for name, load in LOADERS.items():
                try:
                    tau = load(folder, design, x, R)
                except HexaPinError as exc:  # a loader not installed: say so, go on
                    print(f"{name}: skipped ({exc})", file=sys.stderr)
                    worst[mount][name] = None
                    continue
                rel = np.max(np.abs(tau - ref), axis=-1) / np.max(np.abs(ref), axis=-1)
                worst[mount][name] = float(np.max(rel))
    return {"gamma": list(design.gamma), "layout": design.layout, "poses": len(x),
            "tilt_deg": tilt, "seed": seed,
            "pybullet": {"step_s": loaders.PYBULLET_STEP,
                         "iterations": loaders.PYBULLET_ITERATIONS,
                         "steps": loaders.PYBULLET_STEPS},
            "worst_relative": worst}


def _tilt(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0.0 <= value <= 45.0:  # beyond it few poses of the paper's box are regular
        raise argparse.ArgumentTypeError(f"{value:g} deg is outside [0, 45]")
    return value


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--gamma", default=",".join(repr(v) for v in PAPER_DESIGN_60),
                   help="design vector rB,rP,thetaP_deg,l1,l2 (default: design 60)")
    p.add_argument("--layout", default="radial", choices=LAYOUTS)
    p.add_argument("--poses", type=positive_int, default=8, help="poses per mount (default 8)")
    p.add_argument("--seed", type=seed_int, default=0, help="seed of the poses (default 0)")
    p.add_argument("--tilt", type=_tilt, default=10.0,
                   help="largest tilt [deg] in [0, 45] (default 10)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)
    try:
        design = Design.from_gamma(parse_gamma(args.gamma), layout=args.layout)
        out = measure(design, args.poses, args.seed, args.tilt)
    except HexaPinError as exc:
        p.error(str(exc))  # one line, exit 2
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
        return 0
    print(f"design gamma={out['gamma']} ({out['layout']}), {out['poses']} poses, tilts up to "
          f"{out['tilt_deg']:g} deg: worst max|dtau| / max|tau| against inverse_dynamics")
    print("| mount | " + " | ".join(LOADERS) + " |")
    print("|---|" + "---|" * len(LOADERS))
    for mount, row in out["worst_relative"].items():
        cells = ["skipped" if row[n] is None else f"{row[n]:.1e}" for n in LOADERS]
        print(f"| {mount} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
