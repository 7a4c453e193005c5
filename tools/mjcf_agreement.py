"""Print how well MuJoCo and Pinocchio-from-MJCF agree with the analytic mass matrix.

    python tools/mjcf_agreement.py [--designs 10] [--poses 20] [--seed 0]

Per layout: the paper's design 60 and `--designs` random designs of the paper's box, each
written as MJCF at the workspace centre and evaluated at `--poses` random poses of the
paper's cube with tilts up to 10 degrees (seeded). Unreachable or singular draws are skipped.
"""

from __future__ import annotations

import argparse

import numpy as np

from hexa_pin.checks.mjcf_agreement import MjcfAgreement, check_mjcf, rotation_from_rpy_deg
from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import int_at_least, positive_int, seed_int
from hexa_pin.errors import SingularPoseError, UnreachablePoseError
from hexa_pin.families.hexa.design import Design, random_designs
from hexa_pin.families.hexa.kinematics import jacobian
from hexa_pin.families.hexa.paper import PAPER_CENTER, PAPER_DESIGN_60, PAPER_SIDE

#: Draws per wanted pose before a design counts as not reaching the cube and is dropped.
MAX_DRAWS_PER_POSE = 50


def reachable_poses(design: Design, rng: np.random.Generator, count: int) -> list:
    poses: list = []
    for _ in range(MAX_DRAWS_PER_POSE * count):
        if len(poses) == count:
            break
        x = np.asarray(PAPER_CENTER) + rng.uniform(-0.5, 0.5, 3) * PAPER_SIDE
        rpy = rng.uniform(-10.0, 10.0, 3)
        try:
            jacobian(design, x, rotation_from_rpy_deg(rpy))
        except (UnreachablePoseError, SingularPoseError):
            continue
        poses.append((tuple(x), tuple(rpy)))
    return poses


def main(argv: list[str] | None = None) -> int:
    """Exit status 0 when every case agrees within tolerance, 1 otherwise."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int_at_least(0), default=10,
                        help="random designs per layout, beside the paper's design 60")
    parser.add_argument(
        "--poses", type=positive_int, default=20, help="random poses per design (default 20)"
    )
    parser.add_argument("--seed", type=seed_int, default=0, help="of designs and poses (default 0)")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    every = []
    for layout in ("radial", "tangential"):
        designs = [Design.from_gamma(PAPER_DESIGN_60, layout=layout)]
        designs += random_designs(rng, args.designs, layout)
        cases = []
        for design in designs:
            poses = reachable_poses(design, rng, args.poses)
            if poses:
                cases += check_mjcf([design], poses).cases
        report = MjcfAgreement(tuple(cases))
        every += cases
        print(f"{layout:>10}: {report.summary()}")
    total = MjcfAgreement(tuple(every))
    print(f"{'all':>10}: {total.summary()}  -> {'agree' if total.ok else 'DISAGREE'}")
    return 0 if total.ok else 1


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
