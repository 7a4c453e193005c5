"""The Delta as a `hexa_pin.closedchain.ClosedChainModel`: a rendered URDF, its robot.yaml,
and the closed-form model (`kinematics`, `dynamics`) behind the protocol's methods.

Files (`write_files`): `delta.urdf` (from `models/delta.urdf.xacro`) and `robot.yaml`
(Gepetto's keys: `closed_loop` frame pairs, `type` per closure, `name_mot` the motors).
"""

from __future__ import annotations

import atexit
import functools
import shutil
import tempfile
import xml.dom.minidom
import xml.parsers.expat
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from hexa_pin.errors import (
    InvalidInputError,
    ModelFileError,
    SingularPoseError,
    UnreachablePoseError,
)
from hexa_pin.families.delta import dynamics, kinematics
from hexa_pin.families.delta.design import CLOSED_LOOP, DEFAULT_DELTA, MOTORS, DeltaDesign
from hexa_pin.io.files import Output, write_together
from hexa_pin.io.resources import model_file

Array = NDArray[np.float64]

XACRO_NAME = "delta.urdf.xacro"
URDF_NAME = "delta.urdf"
ROBOT_YAML_NAME = "robot.yaml"
MOUNTS: tuple[str, ...] = ("ceiling", "floor")
#: `sample_poses` draws each θ_i uniformly in this range [rad] (arms from 0.3 rad above the
#: horizontal to 1.2 rad below it: the working range of a pick-and-place Delta) ...
SAMPLE_THETA = (-0.3, 1.2)
#: ... and keeps a pose only if it is this far from singular: every rod's sine to its arm's
#: motion (serial) and to its elbow axis (the universal joint's own singularity), and
#: |det| of the three unit rod directions (the parallel singularity), all above 0.2.
SAMPLE_MARGIN = 0.2
_MAX_DRAWS = 100


def xacro_path() -> Path:
    """The Delta's xacro: `models/` of a source checkout, else the package's data folder."""
    return model_file(XACRO_NAME)


def xacro_args(design: DeltaDesign, mount: str = "ceiling") -> dict[str, str]:
    """The xacro arguments (strings, `repr` precision) that render `design`."""
    if mount not in MOUNTS:
        raise InvalidInputError(f"mount={mount!r} is not one of {', '.join(MOUNTS)}")
    values = {"r_B": design.r_B, "r_P": design.r_P, "l_a": design.l_a, "l_b": design.l_b,
              "w": design.w, "link_radius": design.link_radius,
              "plate_thickness": design.plate_thickness, "density": design.density}
    return {**{k: repr(float(v)) for k, v in values.items()}, "mount": mount}


@functools.lru_cache(maxsize=16)
def render_urdf(design: DeltaDesign, mount: str = "ceiling") -> str:
    """The tree URDF of `design` (xacro processed in-process; cached, designs are frozen).

    Raises:
        ModelFileError: the xacro failed (its first line).
    """
    import xacro  # lazy: only the model files need it

    path = xacro_path()
    try:
        doc = xml.dom.minidom.parse(str(path))
        xacro.init_stacks(str(path))
        xacro.process_doc(doc, mappings=xacro_args(design, mount))
    except (OSError, xml.parsers.expat.ExpatError, xacro.XacroException) as exc:
        line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ModelFileError(f"{path.name}: xacro failed: {line}") from None
    return doc.toprettyxml(indent="  ")


def robot_yaml() -> dict[str, Any]:
    """The closures as Gepetto's parallel-robot loaders read them (frames of delta.urdf)."""
    return {"closed_loop": [list(pair) for pair in CLOSED_LOOP],
            "type": ["3d" for _ in CLOSED_LOOP],  # the origins coincide: spherical joints
            "name_mot": list(MOTORS)}


def model_outputs(design: DeltaDesign, folder: Path, mount: str = "ceiling",
                  option: str = "folder") -> list[Output]:
    """delta.urdf and robot.yaml of `design` in `folder`, as one set of outputs."""
    folder = Path(folder)
    text = yaml.safe_dump(robot_yaml(), sort_keys=False, default_flow_style=None)
    return [Output(folder / URDF_NAME, render_urdf(design, mount).encode("utf-8"), option),
            Output(folder / ROBOT_YAML_NAME, text.encode("utf-8"), option)]


def write_files(design: DeltaDesign, folder: Path | None = None, mount: str = "ceiling",
                force: bool = False) -> tuple[Path, Path]:
    """Write delta.urdf and robot.yaml of `design` into `folder` (default: a new temporary
    folder, removed when the process ends); (urdf, robot.yaml) paths.

    Raises:
        InvalidInputError: a file exists (without `force`) or the folder is refused.
        OutputInUseError: another process writes them.
    """
    if folder is None:
        folder = Path(tempfile.mkdtemp(prefix="hexa-pin-delta-"))
        atexit.register(shutil.rmtree, folder, True)
    elif not Path(folder).is_dir():
        raise InvalidInputError(f"folder {str(folder)!r} does not exist")
    paths = write_together(model_outputs(design, Path(folder), mount), force)
    return paths[0], paths[1]


def _no_rotation(R: object, n: int) -> None:
    if R is None:
        return
    arr = np.asarray(R, dtype=float)
    if arr.shape != (n, 3, 3) or not np.allclose(arr, np.eye(3), atol=1e-12):
        raise InvalidInputError("R must be None or the identity (n, 3, 3): the Delta only "
                                "translates (dof 3)")


@dataclass(frozen=True)
class DeltaModel:
    """The Delta's closed-form model of `design`, with its files (protocol attributes).

    Attributes:
        design: the robot.
        urdf: path of its tree URDF; closures: path of its robot.yaml.
        lumped: give Codourey's lumped mass matrix and torques instead of the exact ones.
        base_frame, platform_frame, dof: "base", "platform", 3.

    Poses are platform positions x (N, 3) [m] in base axes; R is None (or the identity).
    """

    design: DeltaDesign
    urdf: Path
    closures: Path
    lumped: bool = False
    base_frame: str = "base"
    platform_frame: str = "platform"
    dof: int = 3

    @classmethod
    def build(cls, design: DeltaDesign = DEFAULT_DELTA, folder: Path | None = None,
              lumped: bool = False, mount: str = "ceiling", force: bool = False) -> DeltaModel:
        """Render `design`'s files into `folder` (`write_files`) and return its model."""
        urdf, closures = write_files(design, folder, mount, force)
        return cls(design, urdf, closures, lumped)

    def reference_configuration(self) -> Array:
        """A closed configuration q (nq,) of the URDF's Pinocchio model at the home pose
        (`kinematics.home_position`), on the knee-out branch IK keeps: where the battery
        starts forward kinematics (the URDF's zero configuration, every rod along its arm,
        is far from any assembly). Needs Pinocchio."""
        from hexa_pin.families.delta.reference import assemble, pinocchio_delta

        x = kinematics.home_position(self.design)
        theta = kinematics.inverse_kinematics(self.design, x[None])[0]
        return assemble(pinocchio_delta(self.urdf, self.base_frame), self.design, x, theta)

    def inverse_kinematics(self, x: Array, R: Array | None = None) -> Array:
        """Motor angles (N, 3) [rad], knee-out branch (`kinematics.inverse_kinematics`)."""
        x = kinematics.as_positions(x)
        _no_rotation(R, len(x))
        return kinematics.inverse_kinematics(self.design, x)

    def jacobian(self, x: Array, R: Array | None = None) -> Array:
        """J (N, 3, 3) [rad/m], θ̇ = J v."""
        x = kinematics.as_positions(x)
        _no_rotation(R, len(x))
        return kinematics.jacobian(self.design, x)

    def mass_matrix(self, x: Array, R: Array | None = None) -> Array:
        """M (N, 3, 3) [kg m²], kinetic energy ½ θ̇ᵀ M θ̇ (lumped: Codourey's)."""
        x = kinematics.as_positions(x)
        _no_rotation(R, len(x))
        if self.lumped:
            return dynamics.lumped_mass_matrix(self.design, x)
        return dynamics.mass_matrix(self.design, x)

    def inverse_dynamics(self, x: Array, R: Array | None, v: Array, omega: Array | None,
                         a: Array, alpha: Array | None, gravity: Array) -> Array:
        """Motor torques (N, 3) [N m] for the platform motion x, v, a (N, 3) under gravity
        (3,) [m/s²], base axes; omega and alpha must be None or zero (dof 3)."""
        x = kinematics.as_positions(x)
        _no_rotation(R, len(x))
        for name, w in (("omega", omega), ("alpha", alpha)):
            if w is not None and np.any(np.asarray(w, dtype=float) != 0.0):
                raise InvalidInputError(f"{name} must be None or zero: the Delta only translates")
        if self.lumped:
            return dynamics.lumped_inverse_dynamics(self.design, x, v, a, gravity)
        return dynamics.inverse_dynamics(self.design, x, v, a, gravity)

    def sample_poses(self, n: int, seed: int = 0) -> tuple[Array, None]:
        """n positions (n, 3) [m] by forward kinematics from angles drawn uniformly in
        `SAMPLE_THETA`, each `SAMPLE_MARGIN` from every singularity; R None.

        Raises:
            InvalidInputError: n < 1.
            SingularPoseError: too few poses kept after many draws (a design that barely
                moves).
        """
        if n < 1:
            raise InvalidInputError(f"n={n} poses; need at least 1")
        rng = np.random.default_rng(seed)
        kept: list[Array] = []
        count = 0
        for _ in range(_MAX_DRAWS):
            theta = rng.uniform(*SAMPLE_THETA, size=(2 * n, 3))
            x = _assemble(self.design, theta)
            x = x[_far_from_singular(self.design, x)]
            kept.append(x)
            count += len(x)
            if count >= n:
                return np.concatenate(kept)[:n], None
        raise SingularPoseError(f"found {count} of {n} poses away from singularities in "
                                f"{_MAX_DRAWS} draws of {2 * n}")


def _assemble(design: DeltaDesign, theta: Array) -> Array:
    """FK of the angles that assemble (the rest dropped), positions (k, 3) [m]."""
    out = []
    for row in theta:  # FK refuses a batch on its first failure; few rows fail
        try:
            out.append(kinematics.forward_kinematics(design, row[None])[0])
        except UnreachablePoseError:
            continue
    return np.array(out).reshape(-1, 3)


def _far_from_singular(design: DeltaDesign, x: Array) -> NDArray[np.bool_]:
    if len(x) == 0:
        return np.zeros(0, dtype=bool)
    st = kinematics.arm_state(design, x, kinematics.inverse_kinematics(design, x))
    u = st.d / design.l_b
    _, a = design.arm_axes()
    serial = np.abs(st.dg).min(axis=1) / (design.l_a * design.l_b)
    elbow = np.sqrt(1.0 - np.einsum("nij,ij->ni", u, a) ** 2).min(axis=1)
    parallel = np.abs(np.linalg.det(u))
    return np.asarray((serial > SAMPLE_MARGIN) & (elbow > SAMPLE_MARGIN)
                      & (parallel > SAMPLE_MARGIN))


def default_model() -> DeltaModel:
    """The default design's exact model, its files in a temporary folder (for `verify`)."""
    return DeltaModel.build(DEFAULT_DELTA)


def lumped_model() -> DeltaModel:
    """The default design with Codourey's lumped dynamics (the textbook model, sized)."""
    return DeltaModel.build(DEFAULT_DELTA, lumped=True)
