"""A design as a robot description package, laid out like example-robot-data's `*_description`.

    DIR/
      package.xml, CMakeLists.txt   a ROS 2 (ament_cmake) package installing urdf/ and mjcf/
      README.md                     γ, layout, the scores, how to load it
      urdf/hexa.urdf                the tree URDF (`hexa_pin.families.hexa.model.urdf`)
      urdf/hexa.closures.yaml       its six 3D loop closures and motors
      (`hexa_pin.families.hexa.model.closures`)
      urdf/hexa_legs.urdf,          the same robot in two bodies, for pybullet (which fixes a
      urdf/hexa_platform.urdf       floating joint): the tree without the platform, the platform
      urdf/robot.yaml               the same closures in the form Gepetto's example-parallel-robots
                                    and toolbox-parallel-robots read: `closed_loop` (frame pairs),
                                    `type` ('3d' point contacts), `name_mot` (actuated joints)
      mjcf/hexa.xml                 the MJCF model, loops closed by <connect> (`model.mjcf`)

The files are written as one set, under the package's lock, with hexa-pin's manifest of
them (`hexa_pin.io.package_files`). `force` replaces the files the manifest lists and
deletes nothing; a file of anyone else's at a path the package writes is refused.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.loads import DEFAULT_MOUNT
from hexa_pin.families.hexa.model.closures import hexa_closures
from hexa_pin.indices import GlobalIndices
from hexa_pin.indices.binding import binding_constraint
from hexa_pin.indices.settings import IndexSettings
from hexa_pin.io.files import Output
from hexa_pin.io.package_files import (
    check_package_dir,
    cmake_lists,
    package_xml,
    write_package_set,
)

URDF = "urdf/hexa.urdf"
CLOSURES = "urdf/hexa.closures.yaml"
ROBOT_YAML = "urdf/robot.yaml"
MJCF = "mjcf/hexa.xml"
LEGS_URDF = "urdf/hexa_legs.urdf"
PLATFORM_URDF = "urdf/hexa_platform.urdf"
PACKAGE_FILES: tuple[str, ...] = (
    "package.xml", "CMakeLists.txt", "README.md", URDF, CLOSURES, ROBOT_YAML, MJCF,
    LEGS_URDF, PLATFORM_URDF,
)
#: The mark package.xml carries: what tells a package of ours from any other folder.
MARK = "<!-- written by hexa-pin (export-urdf with a package folder) -->"  # no "--" in XML comments
DEFAULT_NAME = "hexa_description"
_ROS_NAME = re.compile(r"^[a-z][a-z0-9_]*$")  # REP 144 package names

_UNITS = {"universal_joint": "deg", "spherical_joint": "deg", "rod_clearance": "m",
          "arm_clearance": "m"}


def package_name(folder: Path) -> str:
    """The ROS package name: the folder's name when it is a valid one (REP 144), else
    `hexa_description`."""
    name = Path(folder).name
    return name if _ROS_NAME.match(name) else DEFAULT_NAME


def robot_yaml() -> dict[str, Any]:
    """The closures as Gepetto's parallel-robot loaders read them (frames of `urdf/hexa.urdf`)."""
    spec = hexa_closures()
    return {
        "closed_loop": [[c.frame_a, c.frame_b] for c in spec.closures],
        "type": ["3d" for _ in spec.closures],  # the origins coincide: a spherical joint
        "name_mot": list(spec.actuated_joints),
    }


def _package_xml(name: str, design: Design) -> str:
    gamma = ", ".join(f"{v:.10g}" for v in design.gamma)
    return package_xml(name, MARK, f"Hexa parallel robot, gamma = [{gamma}] ({design.layout} "
                       f"arms, mode\n    {design.mode}): URDF with loop closures and MJCF, "
                       "exported by hexa-pin.")


def _cmake(name: str) -> str:
    return cmake_lists(name, "urdf mjcf")


def _margin_rows(margins: Mapping[str, float], failing: Mapping[str, int]) -> list[str]:
    rows = ["| constraint | worst margin (>= 0 holds) | status |", "|---|---|---|"]
    for key, value in margins.items():
        unit = _UNITS.get(key, "")
        shown = math.degrees(value) if unit == "deg" else value
        status = f"fails at {failing[key]} poses" if key in failing else "holds"
        rows.append(f"| {key} | {shown:+.6g} {unit} | {status} |")
    return rows


_MOUNTED = {
    "ceiling": "turned by pi about x, so base z points down (the base above, the platform "
    "hanging below it) and gravity is +9.81 m/s^2 along base z.",
    "floor": "not turned, so base z points up (the base below, the platform above it) and "
    "gravity is -9.81 m/s^2 along base z.",
}


def _loading(mount: str) -> list[str]:
    """The README's lines on the mount and on each loader: tested how, and what each needs."""
    return [
        "## Mounting and gravity",
        "",
        f"Mounted `{mount}`. As REP 103 has it, the world's z points up and every loader's "
        "default gravity (-9.81 m/s^2 along world z) is the right one: leave it. The URDF's "
        "root link `world` holds `base` by the fixed joint `world_joint`, the MJCF places its "
        "`base` body the same way: " + _MOUNTED[mount] + " The base frame has z from the "
        "base toward the platform; hexa-pin's poses are in it.",
        "",
        "## Load it",
        "",
        "Each loader below was run on this package by hexa-pin's tests, on its own defaults: "
        "the torques that hold the platform at rest agree with hexa-pin's inverse dynamics "
        "for this mount.",
        "",
        "Pinocchio (tested: `buildModelFromUrdf`, the closures of `robot.yaml` as 3D "
        "contacts, the static torques Sᵀ g(q) with S the contacts' null space in the motor "
        "rates; agree to 1e-9):",
        "",
        "```python",
        "import pinocchio as pin, yaml",
        f'model = pin.buildModelFromUrdf("{URDF}")',
        f'spec = yaml.safe_load(open("{ROBOT_YAML}"))',
        "loops = [pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model,",
        "                                  model.frames[model.getFrameId(a)].parentJoint,",
        "                                  model.frames[model.getFrameId(a)].placement,",
        "                                  model.frames[model.getFrameId(b)].parentJoint,",
        "                                  model.frames[model.getFrameId(b)].placement,",
        "                                  pin.ReferenceFrame.LOCAL)",
        '         for a, b in spec["closed_loop"]]',
        "```",
        "",
        "hexa-pin: `hexa_pin.families.hexa.model.pinocchio_model.chain_from_files("
        "\"urdf/hexa.urdf\")` reads "
        "the URDF and `hexa.closures.yaml` beside it, in base axes (gravity turned with them).",
        "",
        'MuJoCo (tested: `mujoco.MjModel.from_xml_path("mjcf/hexa.xml")`, `mj_inverse` at '
        "rest reduced by the null space of the six `connect` rows; agree to 1e-9). The file "
        "is written at the workspace centre; `qpos` of the motors is the motor angle.",
        "",
        "pybullet (tested: agree to 1e-3 with its default solver, to 1e-9 with "
        "`constraintSolverType=p.CONSTRAINT_SOLVER_LCP_DANTZIG`). pybullet turns a "
        "`floating` joint into a fixed one, so `hexa.urdf` would weld the platform to the "
        "base: load the two-body files instead, with the platform where the legs hold it, "
        "and close the loops yourself:",
        "",
        "```python",
        "import pybullet as p",
        "p.connect(p.DIRECT); p.setGravity(0, 0, -9.81)",
        "p.setPhysicsEngineParameter(fixedTimeStep=1e-3, numSolverIterations=100,",
        "                            solverResidualThreshold=0)",
        "flags = p.URDF_USE_INERTIA_FROM_FILE",
        f'legs = p.loadURDF("{LEGS_URDF}", useFixedBase=True, flags=flags)',
        f'platform = p.loadURDF("{PLATFORM_URDF}", basePosition=..., baseOrientation=..., '
        "flags=flags)",
        "link = {p.getJointInfo(b, j)[12].decode(): (b, j)",
        "        for b in (legs, platform) for j in range(p.getNumJoints(b))}",
        "for i in range(1, 7):  # the six spherical joints",
        '    (b1, l1), (b2, l2) = link[f"rod_tip_{i}"], link[f"platform_anchor_{i}"]',
        "    p.createConstraint(b1, l1, b2, l2, p.JOINT_POINT2POINT, [0, 0, 0], [0, 0, 0], "
        "[0, 0, 0])",
        "for a in range(-1, p.getNumJoints(legs)):  # the rods' ends overlap the disc",
        "    for b in range(-1, p.getNumJoints(platform)):",
        "        p.setCollisionFilterPair(legs, platform, a, b, 0)",
        "```",
        "",
        "Set the legs' joints to an assembled pose (`resetJointState`) before the first step, "
        "and free the universal joints of pybullet's default velocity motors "
        "(`VELOCITY_CONTROL` with `forces=0`). What pybullet cannot do: hold a free joint "
        "inside a tree (hence two bodies), and, with its default solver, close a loop "
        "exactly: its point-to-point constraints are solved by iterations and corrected by "
        "ERP, and its default residual threshold stops them early (the torques were then off "
        "by up to 5e-3; with the threshold 0 as above, by up to 2.2e-4).",
        "",
        "yourdfpy reads and validates `hexa.urdf` (hexa-pin reads every URDF it writes back "
        "with it); urdfdom's `check_urdf` accepts all three URDFs (tested where installed).",
        "",
        "Gepetto's example-parallel-robots: `robot.yaml` follows the keys of their parser "
        "(`closed_loop`, `type`, `name_mot`), and their loader would be called as "
        '`completeRobotLoader("urdf", name_urdf="hexa.urdf", name_yaml="robot.yaml")`. '
        "That loader is not tested here: their toolbox needs `pinocchio.casadi`, which the "
        "`pin` wheels on PyPI do not build, so it does not run with PyPI's packages.",
        "",
    ]


def readme(name: str, design: Design, scores: GlobalIndices, settings: IndexSettings,
           source: str, mount: str = DEFAULT_MOUNT) -> str:
    """The package's README: γ, layout, the scores and the binding constraint, the mount,
    which loaders were tested and how to load it in each."""
    r_B, r_P, theta_P, l1, l2 = design.gamma
    ws = scores.workspace
    binding = binding_constraint(scores.margins, settings)
    verdict = ("feasible" if scores.feasible
               else f"infeasible: {', '.join(scores.failing)} fail")
    lines = [
        f"# {name}",
        "",
        f"A Hexa parallel robot (six R-U-S legs) exported by hexa-pin from {source}.",
        "",
        "## Design",
        "",
        "| r_B [m] | r_P [m] | theta_P [deg] | l1 [m] | l2 [m] | theta_B [deg] |",
        "|---|---|---|---|---|---|",
        f"| {r_B:.10g} | {r_P:.10g} | {theta_P:.10g} | {l1:.10g} | {l2:.10g} | "
        f"{math.degrees(design.theta_B):.10g} |",
        "",
        f"Arm layout `{design.layout}`, working mode `{design.mode}`; links are solid "
        f"cylinders of radius {design.link_radius:g} m, the plates {design.plate_thickness:g} "
        f"m thick, density {design.density:g} kg/m^3.",
        "",
        "## Scores",
        "",
        f"Over the workspace ({ws.description}): "
        f"eta_J = {scores.eta_J:.6f} (1/k_J in [{scores.min_inv_kJ:.4f}, "
        f"{scores.max_inv_kJ:.4f}]), eta_M = {scores.eta_M:.6f} (1/k_M in "
        f"[{scores.min_inv_kM:.4f}, {scores.max_inv_kM:.4f}]); {verdict}. Binding "
        f"constraint (least room left, as a fraction of its allowed range): `{binding}`.",
        "",
        *_margin_rows(scores.margins, scores.failing_poses),
        "",
        "## Files",
        "",
        f"- `{URDF}`: the kinematic tree (motors `motor_1..6`, universal joints as two "
        "revolute joints, the platform on a free joint);",
        f"- `{CLOSURES}`: the six spherical joints the tree cannot hold, as 3D point "
        "closures `rod_tip_i` = `platform_anchor_i`, and the actuated joints;",
        f"- `{ROBOT_YAML}`: the same closures for Gepetto's example-parallel-robots and "
        "toolbox-parallel-robots (`closed_loop`, `type`, `name_mot`);",
        f"- `{LEGS_URDF}`, `{PLATFORM_URDF}`: the same robot as two bodies, the tree "
        "without the platform and the platform alone with its anchor frames (for pybullet);",
        f"- `{MJCF}`: the MuJoCo model, each loop closed by a `<connect>` equality;",
        "- `package.xml`, `CMakeLists.txt`: a ROS 2 package installing `urdf/` and `mjcf/`.",
        "",
        *_loading(mount),
        f"ROS 2: put this folder in a workspace's `src/`, `colcon build`, then "
        f"`package://{name}/urdf/hexa.urdf`.",
        "",
    ]
    return "\n".join(lines)


def check_package_folder(folder: Path, force: bool, option: str = "--package") -> None:
    """Refuse a package folder we may not write: missing parent, a file, or one where a file
    the package writes exists and is not one of ours (its manifest's), or is ours without
    `force` (`hexa_pin.io.package_files.check_package_dir`)."""
    check_package_dir(folder, PACKAGE_FILES, force, option)


def write_package(design: Design, folder: Path, scores: GlobalIndices,
                  settings: IndexSettings, source: str = "a design vector",
                  force: bool = False, mount: str = DEFAULT_MOUNT, lock: bool = True) -> Path:
    """Write `design` as a description package in `folder` (layout: the module's doc).

    Args:
        design: the design exported.
        folder: the package folder; its parent must exist.
        scores: the design's `global_indices` (for the README), with `settings`.
        source: where the design comes from, for the README (e.g. "runs/x, rank 3").
        force: replace the files of an existing package of ours (those its manifest lists).
        mount: "ceiling" or "floor", how the URDF's and the MJCF's base sits in the world.
        lock: hold the package's lock while writing (`package_files.package_lock`); False
            when the caller holds it already.

    Returns:
        The folder written.

    Raises:
        InvalidInputError: the folder is refused (`check_package_folder`) or cannot be written.
        OutputInUseError: another process writes the package.
        UnreachablePoseError, SingularPoseError: the MJCF's reference pose cannot be assembled
            (raised before anything is written).
    """
    from hexa_pin.families.hexa.model.mjcf import mjcf_string
    from hexa_pin.families.hexa.model.urdf import model_outputs, render_urdf

    folder = Path(folder)
    check_package_folder(folder, force)
    name = package_name(folder)
    texts = {
        "package.xml": _package_xml(name, design),
        "CMakeLists.txt": _cmake(name),
        "README.md": readme(name, design, scores, settings, source, mount),
        ROBOT_YAML: yaml.safe_dump(robot_yaml(), sort_keys=False,
                                   default_flow_style=None),
        MJCF: mjcf_string(design, model_name="hexa", mount=mount),
        LEGS_URDF: render_urdf(design, mount, "legs"),
        PLATFORM_URDF: render_urdf(design, mount, "platform"),
    }
    outputs = [*model_outputs(design, folder / URDF, mount),
               *(Output(folder / rel, text.encode("utf-8"), "--package")
                 for rel, text in texts.items())]
    write_package_set(folder, outputs, force, lock)
    return folder
