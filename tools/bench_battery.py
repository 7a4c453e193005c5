"""Wall time of the closed-chain battery (`hexa_pin.verify_model`) on the Hexa, one run.

    python tools/bench_battery.py [--poses 200] [--seed 0] [--json] [--threads]

The model is the Hexa's analytic one of the paper's design 60
(`hexa_pin.families.hexa.battery_model`)
on its URDF and robot.yaml written to a temporary folder; the time covers loading both files
into Pinocchio, the reference configuration, every row at every pose and the MuJoCo rows
(when MuJoCo is installed). The table the battery prints follows. `--threads` times the
same battery again with OpenBLAS's own thread count instead of the battery's one thread
(`hexa_pin.closedchain.battery.ONE_BLAS_THREAD`), and prints the ratio.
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
    ap.add_argument("--threads", action="store_true",
                    help="also time it with OpenBLAS's default threads")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        model = hexa_battery_model(hp.Design.from_gamma(hp.PAPER_DESIGN_60), folder)
        start = time.perf_counter()
        report = hp.verify_model(model, n_poses=args.poses, seed=args.seed)
        seconds = time.perf_counter() - start
        threaded = _threaded_seconds(model, args) if args.threads else None
    if threaded is not None:
        print(f"OpenBLAS's default threads: {threaded:.1f} s, {threaded / seconds:.2f} x "
              "the battery's one thread")
    if args.json:
        print(json.dumps({"poses": report.poses, "seconds": seconds,
                          "ms_per_pose": 1e3 * seconds / report.poses,
                          "passed": report.passed, "machine": platform.processor()}))
    else:
        print(f"{report.poses} poses in {seconds:.1f} s "
              f"({1e3 * seconds / report.poses:.0f} ms per pose)")
        print(report.table())
    return 0 if report.passed else 1


def _threaded_seconds(model: object, args: argparse.Namespace) -> float:
    from hexa_pin.closedchain import battery

    saved = battery.ONE_BLAS_THREAD
    battery.ONE_BLAS_THREAD = None  # type: ignore[assignment]  # no limit
    try:
        start = time.perf_counter()
        hp.verify_model(model, n_poses=args.poses, seed=args.seed)  # type: ignore[arg-type]
        return time.perf_counter() - start
    finally:
        battery.ONE_BLAS_THREAD = saved


if __name__ == "__main__":
    raise SystemExit(main())
