"""A Delta design as a robot description package, in the Hexa's layout:

    DIR/
      package.xml, CMakeLists.txt   a ROS 2 (ament_cmake) package installing urdf/ and mjcf/
      README.md                     the design and how to load it
      urdf/delta.urdf               the tree URDF (`model.render_urdf`)
      urdf/robot.yaml               its closures as Gepetto's loaders read them: `closed_loop`
                                    (frame pairs), `type` ('3d'), `name_mot` (motors)
      mjcf/delta.xml                the MJCF, written by MuJoCo's compiler from those two
                                    files (`hexa_pin.closedchain.mjcf_file.mjcf_text`): loops
                                    closed by <connect>, a <motor> per motor, keyframe `home`

Written as one set under the package's lock, with hexa-pin's manifest of its files
(`hexa_pin.io.package_files`): `force` replaces only the files the manifest lists.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

from hexa_pin.families.delta.design import DeltaDesign
from hexa_pin.families.delta.model import (
    ROBOT_YAML_NAME,
    URDF_NAME,
    DeltaModel,
    model_outputs,
)
from hexa_pin.io.files import Output
from hexa_pin.io.package_files import (
    check_package_dir,
    cmake_lists,
    package_xml,
    write_package_set,
)

URDF = f"urdf/{URDF_NAME}"
ROBOT_YAML = f"urdf/{ROBOT_YAML_NAME}"
MJCF = "mjcf/delta.xml"
PACKAGE_FILES: tuple[str, ...] = ("package.xml", "CMakeLists.txt", "README.md", URDF,
                                  ROBOT_YAML, MJCF)
MARK = "<!-- written by hexa-pin (export-urdf --family delta with a package folder) -->"
DEFAULT_NAME = "delta_description"
_ROS_NAME = re.compile(r"^[a-z][a-z0-9_]*$")  # REP 144 package names


def package_name(folder: Path) -> str:
    """The folder's name when it is a valid ROS package name, else `delta_description`."""
    name = Path(folder).name
    return name if _ROS_NAME.match(name) else DEFAULT_NAME


def _vector(design: DeltaDesign) -> str:
    return ", ".join(f"{v:.10g}" for v in design.vector)


def _package_xml(name: str, design: DeltaDesign) -> str:
    return package_xml(name, MARK, "Clavel Delta robot, [r_B, r_P, l_a, l_b, w] = "
                       f"[{_vector(design)}] m: URDF\n    with its loop closures (robot.yaml) and "
                       "MJCF, exported by hexa-pin.")


def _cmake(name: str) -> str:
    return cmake_lists(name, "urdf mjcf")


def readme(name: str, design: DeltaDesign, mount: str) -> str:
    """The package's README: the design, the files, and how to load them."""
    return f"""# {name}

A Clavel Delta robot exported by hexa-pin: three rotary arms, each driving a parallelogram
of two rods, so six spherical-joint loop closures and three translational freedoms.

- design [r_B, r_P, l_a, l_b, w] = [{_vector(design)}] m; link radius {design.link_radius:g}
  m, platform thickness {design.plate_thickness:g} m, density {design.density:g} kg/m^3
- mount: {mount} (the URDF's `world` and the MJCF's world have z up, and every loader's
  default gravity, -9.81 m/s^2 along it, is the right one: leave it)

Files: `{URDF}`, the robot as a tree (each rod hangs from its elbow by a universal
joint and is cut open at the platform); `{ROBOT_YAML}`, the six closures in the form
Gepetto's example-parallel-robots and toolbox-parallel-robots read (`closed_loop`: frame
pairs whose origins coincide; `type`: '3d'; `name_mot`: the motors); `{MJCF}`, the
same robot written by MuJoCo's own compiler from those two files, each loop closed by an
`<equality><connect>` between two sites, a `<motor>` per motor (`ctrl` is its torque
[N m], held to the URDF's effort limit), a keyframe `home` where the loops close (the zero
`qpos` leaves them open), and geoms that never collide.

With Pinocchio, close the loops with one `RigidConstraintModel(CONTACT_3D, ...)` per pair
of `closed_loop` between the two frames' parent joints and placements.

MuJoCo (tested: `mujoco.MjModel.from_xml_path("{MJCF}")` on MuJoCo's defaults; qpos
from Pinocchio's assembly, `mj_inverse` at rest reduced by the null space of the six
`connect` rows: the torques that hold the platform agree with hexa-pin's inverse dynamics
for this mount to 1e-8). Start a simulation from the keyframe: `mujoco.mj_resetDataKeyframe(
model, data, model.key("home").id)`; the loop equalities are soft at MuJoCo's default
`solref`/`solimp`, and the static torques are an equilibrium, not a controller: held open
loop, the platform drifts (0.1 mm in 4 s ceiling-mounted, centimetres floor-mounted). The platform's
six freedoms are three slides and a ball below the base (qpos as Pinocchio's free flyer:
x, y, z, then the quaternion w, x, y, z), so `pinocchio.buildModelFromMJCF("{MJCF}")` reads
the same joints (tested).
"""


def check_package_folder(folder: Path, force: bool, option: str = "--package") -> None:
    """Refuse a package folder (its parent missing, not a folder, files not ours)."""
    check_package_dir(folder, PACKAGE_FILES, force, option)


def write_package(design: DeltaDesign, folder: Path, force: bool = False,
                  mount: str = "ceiling", lock: bool = True) -> Path:
    """Write `design` as a description package in `folder` (layout: the module's doc).

    Args:
        design: the Delta exported.
        folder: the package folder; its parent must exist.
        force: replace the files of an existing package of ours (its manifest's).
        mount: "ceiling" or "floor".
        lock: hold the package's lock (False when the caller holds it).

    Returns:
        The folder written.

    Raises:
        InvalidInputError: the folder is refused or cannot be written.
        OutputInUseError: another process writes the package.
        ModelFileError: MuJoCo cannot compile the MJCF (raised before anything is written).
    """
    folder = Path(folder)
    check_package_folder(folder, force)
    name = package_name(folder)
    model_files = model_outputs(design, folder / "urdf", mount, "--package")
    texts = {"package.xml": _package_xml(name, design), "CMakeLists.txt": _cmake(name),
             "README.md": readme(name, design, mount), MJCF: mjcf(design, model_files)}
    outputs = [*model_files, *(Output(folder / rel, text.encode("utf-8"), "--package")
                               for rel, text in texts.items())]
    write_package_set(folder, outputs, force, lock)
    return folder


def mjcf(design: DeltaDesign, model_files: list[Output]) -> str:
    """The MJCF text of the package's URDF and robot.yaml (`model_files`, the outputs of
    `model_outputs`), compiled by MuJoCo from copies of them in a temporary folder.

    Raises:
        ModelFileError: MuJoCo cannot compile them.
    """
    from hexa_pin.closedchain.mjcf_file import mjcf_text

    with tempfile.TemporaryDirectory(prefix="hexa-pin-delta-mjcf-") as tmp:
        for out in model_files:
            (Path(tmp) / out.path.name).write_bytes(out.data)
        model = DeltaModel(design, Path(tmp) / URDF_NAME, Path(tmp) / ROBOT_YAML_NAME)
        return mjcf_text(model)
