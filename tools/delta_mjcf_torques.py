"""The Delta package's MJCF loaded by MuJoCo, both mounts: static motor torques against the
closed-form inverse dynamics.

    python tools/delta_mjcf_torques.py [--poses 50] [--seed 0]

For each mount a description package of the default Delta is written into a temporary
folder (`export-urdf --family delta --package`) and its `mjcf/delta.xml` loaded by
`mujoco.MjModel.from_xml_path`, on MuJoCo's defaults; at `--poses` poses
(`DeltaModel.sample_poses`) the torques that hold the platform at rest
(`hexa_pin.closedchain.mjcf_file.static_torques`) are compared with
`families.delta.dynamics.inverse_dynamics` under that mount's gravity: max_i |Δτ_i| /
max_i |τ_i| per pose, the worst and the median. The row `six digits` is the same MJCF as
MuJoCo's XML writer prints it (`mjcf_text(..., full_precision=False)`).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import mujoco
import numpy as np

from hexa_pin.cli import pipe_safe
from hexa_pin.closedchain.mjcf_file import mjcf_text, static_torques
from hexa_pin.commands._common import positive_int, seed_int
from hexa_pin.families.delta.design import DEFAULT_DELTA
from hexa_pin.families.delta.dynamics import inverse_dynamics
from hexa_pin.families.delta.model import DeltaModel
from hexa_pin.families.delta.package import MJCF, ROBOT_YAML, URDF, write_package

#: Gravity in base axes per mount (the xacro's: `world` z up, the ceiling turns the base by
#: pi about x).
GRAVITY_IN_BASE = {"ceiling": (0.0, 0.0, 9.81), "floor": (0.0, 0.0, -9.81)}


def _worst_median(mj_path: Path, model: DeltaModel, x: np.ndarray,
                  ref: np.ndarray) -> tuple[float, float]:
    tau = static_torques(mujoco.MjModel.from_xml_path(str(mj_path)), model, x, None)
    rel = np.max(np.abs(tau - ref), axis=1) / np.max(np.abs(ref), axis=1)
    return float(rel.max()), float(np.median(rel))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--poses", type=positive_int, default=50)
    p.add_argument("--seed", type=seed_int, default=0)
    args = p.parse_args()
    print(f"default Delta {DEFAULT_DELTA.vector.tolist()} m, {args.poses} poses, seed "
          f"{args.seed}: max|dtau| / max|tau| against the closed-form inverse dynamics")
    print(f"{'mount':8s} {'mjcf':12s} {'worst':>10s} {'median':>10s}")
    with tempfile.TemporaryDirectory() as tmp:
        for mount, gravity in GRAVITY_IN_BASE.items():
            folder = write_package(DEFAULT_DELTA, Path(tmp) / mount, mount=mount)
            model = DeltaModel(DEFAULT_DELTA, folder / URDF, folder / ROBOT_YAML)
            x, _ = model.sample_poses(args.poses, seed=args.seed)
            rest = np.zeros_like(x)
            ref = inverse_dynamics(DEFAULT_DELTA, x, rest, rest, np.array(gravity))
            six = Path(tmp) / f"{mount}_six_digits.xml"
            six.write_text(mjcf_text(model, full_precision=False))
            for name, path in (("package", folder / MJCF), ("six digits", six)):
                worst, median = _worst_median(path, model, x, ref)
                print(f"{mount:8s} {name:12s} {worst:10.2e} {median:10.2e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
