"""Wall time of the closed-chain battery (`hexa_pin.verify_model`) on the Hexa, one run.

    python tools/bench_battery.py [--poses 200] [--seed 0] [--json]

The model is the Hexa's analytic one of the paper's design 60
(`hexa_pin.families.hexa.battery_model`)
on its URDF and robot.yaml written to a temporary folder; the time covers loading both files
into Pinocchio, the reference configuration, every row at every pose and the MuJoCo rows
(when MuJoCo is installed). The table the battery prints follows.
"""

from __future__ import annotations

import argparse
import json
import platform
import tempfile
import time

import hexa_pin as hp
from hexa_pin.families.hexa.battery_model import hexa_battery_model


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        model = hexa_battery_model(hp.Design.from_gamma(hp.PAPER_DESIGN_60), folder)
        start = time.perf_counter()
        report = hp.verify_model(model, n_poses=args.poses, seed=args.seed)
        seconds = time.perf_counter() - start
    if args.json:
        print(json.dumps({"poses": report.poses, "seconds": seconds,
                          "ms_per_pose": 1e3 * seconds / report.poses,
                          "passed": report.passed, "machine": platform.processor()}))
    else:
        print(f"{report.poses} poses in {seconds:.1f} s "
              f"({1e3 * seconds / report.poses:.0f} ms per pose)")
        print(report.table())
    return 0 if report.passed else 1


if __name__ == "__main__":
    raise SystemExit(main())
