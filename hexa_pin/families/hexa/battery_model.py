"""The Hexa's analytic model as a `ClosedChainModel`, for the generic battery.

`HexaBatteryModel` wraps the closed-form IK and J (`hexa_pin.families.hexa.kinematics`), the mass
matrix
(`hexa_pin.families.hexa.mass_matrix`, "exact" or the paper's) and the full inverse dynamics
(`hexa_pin.families.hexa.inverse_dynamics`) of a design whose tree URDF and Gepetto `robot.yaml`
were written by
`write_battery_files`. The battery then checks them against Pinocchio and MuJoCo built from
those files alone: `hexa_pin.verify_model(hexa_battery_model(design, folder))`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray

from hexa_pin.errors import UnreachablePoseError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.kinematics import inverse_kinematics, jacobian
from hexa_pin.families.hexa.loads import DEFAULT_MOUNT
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.model.package import robot_yaml
from hexa_pin.families.hexa.model.pinocchio_model import BASE_FRAME, PLATFORM_FRAME
from hexa_pin.families.hexa.paper import PAPER_CENTER
from hexa_pin.io.files import Output, write_together

Array = NDArray[np.float64]
URDF_NAME = "hexa.urdf"
ROBOT_YAML_NAME = "robot.yaml"
#: Platform tilts of the sampled poses, up to this [deg] (as `hexa-pin verify --orientations`).
SAMPLE_TILT_DEG = 5.0


def battery_outputs(design: Design, folder: Path, mount: str = DEFAULT_MOUNT,
                    check: bool = True) -> list[Output]:
    """`hexa.urdf`, its closures YAML and Gepetto's `robot.yaml` in `folder`, as one set's
    outputs (`hexa_pin.families.hexa.model.urdf.model_outputs`, `check` as there)."""
    from hexa_pin.families.hexa.model.urdf import model_outputs

    folder = Path(folder)
    text = yaml.safe_dump(robot_yaml(), sort_keys=False, default_flow_style=None)
    return [*model_outputs(design, folder / URDF_NAME, mount, check),
            Output(folder / ROBOT_YAML_NAME, text.encode("utf-8"), "robot.yaml")]


def write_battery_files(design: Design, folder: Path, force: bool = False,
                        mount: str = DEFAULT_MOUNT) -> tuple[Path, Path]:
    """Write `battery_outputs` into `folder` as one set (`hexa_pin.io.files.write_together`:
    all or none, never overwriting unless `force`); returns (urdf, robot.yaml)."""
    outputs = battery_outputs(design, folder, mount)
    write_together(outputs, force)
    return outputs[0].path, outputs[-1].path


@dataclass(frozen=True)
class HexaBatteryModel:
    """The Hexa's analytic model of `design` on the files at `urdf` and `closures`.

    Attributes:
        design: the design the files were rendered from.
        urdf, closures: the tree URDF and its `robot.yaml`.
        mass_model: "exact" or "paper" (`hexa_pin.families.hexa.mass_matrix.mass_matrix`).
        base_frame, platform_frame, dof: as the protocol (`ClosedChainModel`).
    """

    design: Design
    urdf: Path
    closures: Path
    mass_model: str = "exact"
    base_frame: str = BASE_FRAME
    platform_frame: str = PLATFORM_FRAME
    dof: int = 6

    def inverse_kinematics(self, x: Array, R: Array | None) -> Array:
        """Motor angles (N, 6) [rad]; raises `UnreachablePoseError` out of reach."""
        theta, ok = inverse_kinematics(self.design, x, R)
        if not np.all(ok):
            k = int(np.flatnonzero(~np.asarray(ok))[0])
            raise UnreachablePoseError(f"pose #{k} at x={np.asarray(x)[k].tolist()} m is "
                                       "out of the legs' reach")
        return np.asarray(theta)

    def jacobian(self, x: Array, R: Array | None) -> Array:
        """θ̇ = J [v; ω] (N, 6, 6), base axes."""
        return jacobian(self.design, x, R)

    def mass_matrix(self, x: Array, R: Array | None) -> Array:
        """M (N, 6, 6) [kg m²] of `mass_model`."""
        return mass_matrix(self.design, x, R, model=self.mass_model)

    def inverse_dynamics(self, x: Array, R: Array | None, v: Array, omega: Array | None,
                         a: Array, alpha: Array | None, gravity: Array) -> Array:
        """τ (N, 6) [N m] with gravity (3,) [m/s²] in base axes
        (`hexa_pin.families.hexa.inverse_dynamics`)."""
        return inverse_dynamics(self.design, x, v, a, R, omega, alpha, gravity)

    def sample_poses(self, n: int, seed: int) -> tuple[Array, Array]:
        """n regular poses in the paper's box, tilted up to `SAMPLE_TILT_DEG`."""
        from hexa_pin.checks.poses import sample_poses

        return sample_poses(self.design, n, np.random.default_rng(seed), SAMPLE_TILT_DEG)

    def reference_configuration(self) -> Array:
        """The assembly at the workspace centre on the design's working mode: the branch
        the battery's IK-then-FK must keep (the URDF does not fix it)."""
        from hexa_pin.families.hexa.model.pinocchio_model import assemble, build_hexa

        return assemble(build_hexa(self.design), PAPER_CENTER)


def hexa_battery_model(design: Design, folder: Path, mass_model: str = "exact",
                       force: bool = False) -> HexaBatteryModel:
    """Write the design's files into `folder` (`write_battery_files`) and wrap its model."""
    urdf, closures = write_battery_files(design, folder, force)
    return HexaBatteryModel(design, urdf, closures, mass_model)
