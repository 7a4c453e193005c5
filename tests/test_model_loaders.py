"""One gravity for every loader: the package of each mount, read by Pinocchio, MuJoCo and
pybullet on their own defaults, holds the platform with hexa-pin's static motor torques."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import sample_poses

from hexa_pin.checks import loaders
from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.loads import MOUNT_GRAVITY, MOUNTS
from hexa_pin.families.hexa.model.package import write_package
from hexa_pin.indices import global_indices, settings_for

#: Plain Pinocchio and MuJoCo against the analytic torques: all exact, what is left is the
#: rounding through the closures' null space (1.1e-15 seen, both mounts).
EXACT_LOADER_TOL = 1e-9
#: pybullet's default solver iterates (sequential impulses, ERP-corrected): at `loaders`'
#: settings its held torques were off by up to 2.2e-4 relative (design 60, 16 poses per
#: layout and mount; with its default residual threshold, by up to 5e-3).
PYBULLET_TOL = 1e-3
#: Its Dantzig solver solves the constraints directly: 1.8e-11 seen.
PYBULLET_DANTZIG_TOL = 1e-9


@pytest.fixture(scope="module", params=MOUNTS)
def package(request, tmp_path_factory) -> tuple[str, Design, Path]:
    design = Design.from_gamma(paper.map_design().gamma)
    settings = settings_for(design)
    folder = write_package(design, tmp_path_factory.mktemp(request.param) / "hexa_description",
                           global_indices(design, settings=settings), settings,
                           mount=request.param)
    return request.param, design, folder


def _relative(tau: np.ndarray, mount: str, design: Design, x: np.ndarray,
              R: np.ndarray) -> float:
    rest = np.zeros_like(x)
    ref = inverse_dynamics(design, x, rest, rest, R, gravity=MOUNT_GRAVITY[mount])
    return float(np.max(np.max(np.abs(tau - ref), axis=-1) / np.max(np.abs(ref), axis=-1)))


def test_plain_pinocchio_and_mujoco_give_hexa_pins_torques(package) -> None:
    mount, design, folder = package
    x, R = sample_poses(design, np.random.default_rng(11), 5, 10.0)
    for load in (loaders.pinocchio_static_torques, loaders.mujoco_static_torques):
        tau = load(folder, design, x, R)
        assert _relative(tau, mount, design, x, R) <= EXACT_LOADER_TOL, load.__name__
        # and not the other mount's: the mount is what sets the sign
        other = "floor" if mount == "ceiling" else "ceiling"
        assert _relative(tau, other, design, x, R) > 1.0, load.__name__


def test_pybullet_holds_the_platform_with_hexa_pins_torques(package) -> None:
    pytest.importorskip("pybullet")
    mount, design, folder = package
    x, R = sample_poses(design, np.random.default_rng(12), 2, 10.0)
    tau = loaders.pybullet_static_torques(folder, design, x, R)
    assert _relative(tau, mount, design, x, R) <= PYBULLET_TOL
    tau = loaders.pybullet_static_torques(folder, design, x, R, solver="dantzig")
    assert _relative(tau, mount, design, x, R) <= PYBULLET_DANTZIG_TOL


def test_pybullet_sees_every_mass_and_a_free_platform(package) -> None:
    pb = pytest.importorskip("pybullet")
    _, design, folder = package
    client = pb.connect(pb.DIRECT)
    try:
        flags = pb.URDF_USE_INERTIA_FROM_FILE
        legs = pb.loadURDF(str(folder / "urdf/hexa_legs.urdf"), useFixedBase=True, flags=flags,
                           physicsClientId=client)
        platform = pb.loadURDF(str(folder / "urdf/hexa_platform.urdf"), flags=flags,
                               physicsClientId=client)
        def masses(body: int) -> list[float]:
            return [pb.getDynamicsInfo(body, j, physicsClientId=client)[0]
                    for j in range(pb.getNumJoints(body, physicsClientId=client))]
        # no default 1 kg anywhere: the links' masses sum to the design's moving mass
        moving = sum(masses(legs)) + pb.getDynamicsInfo(platform, -1, physicsClientId=client)[0]
        moving += sum(masses(platform))
        expected = 6 * (design.arm_mass + design.rod_mass) + design.platform_mass
        assert moving == pytest.approx(expected, rel=1e-12)
        # the platform is a body of its own: it falls when nothing holds it
        pb.setGravity(0, 0, -9.81, physicsClientId=client)
        for _ in range(10):
            pb.stepSimulation(physicsClientId=client)
        assert pb.getBasePositionAndOrientation(platform, physicsClientId=client)[0][2] < 0.0
    finally:
        pb.disconnect(client)


def test_every_urdf_of_the_package_parses_with_yourdfpy_and_urdfdom(package) -> None:
    import shutil
    import subprocess

    import yourdfpy

    _, _, folder = package
    for name in ("hexa.urdf", "hexa_legs.urdf", "hexa_platform.urdf"):
        path = folder / "urdf" / name
        robot = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False)
        assert robot.validate(), name
        check_urdf = shutil.which("check_urdf")  # urdfdom's, where installed
        if check_urdf is not None:
            run = subprocess.run([check_urdf, str(path)], capture_output=True, text=True,
                                 timeout=60, check=False)
            assert run.returncode == 0 and "Successfully Parsed" in run.stdout, run.stderr


def test_the_readme_says_the_mount_and_what_each_loader_needs(package) -> None:
    mount, _, folder = package
    text = (folder / "README.md").read_text()
    assert f"Mounted `{mount}`" in text and "REP 103" in text
    assert "pinocchio.casadi" in text and "not tested" in text  # Gepetto's loader
    for loader in ("Pinocchio (tested", "MuJoCo (tested", "pybullet (tested", "yourdfpy",
                   "check_urdf"):
        assert loader in text, loader


#: The ceiling's rpy (pi, 0, 0) in the URDF: sin(pi) = 1.2e-16 leaves 1.2e-15 m/s^2 across.
MOUNT_ROUNDING = 1e-14  # [m/s^2]


@pytest.mark.parametrize("mount", MOUNTS)
def test_hexa_pins_model_takes_its_gravity_from_the_file(mount: str) -> None:
    from hexa_pin.families.hexa.model.pinocchio_model import build_hexa

    hexa = build_hexa(Design.from_gamma(paper.map_design().gamma), mount)
    np.testing.assert_allclose(hexa.model.gravity.linear, MOUNT_GRAVITY[mount], rtol=0,
                               atol=MOUNT_ROUNDING)
    assert not np.any(hexa.model.gravity.angular)


def test_cli_mount_reaches_both_files(tmp_path: Path, capsys) -> None:
    import xml.etree.ElementTree as ET

    from hexa_pin.cli import main

    gamma = ",".join(f"{v:.10g}" for v in paper.map_design().gamma)
    for mount, rpy, quat in (("floor", "0 0 0", "1.0 0.0 0.0 0.0"),
                             ("ceiling", f"{np.pi!r} 0 0", "0.0 1.0 0.0 0.0")):
        urdf, mjcf = tmp_path / f"{mount}.urdf", tmp_path / f"{mount}.xml"
        argv = ["export-urdf", "--gamma", gamma, "-o", str(urdf), "--mjcf", str(mjcf)]
        assert main([*argv, "--mount", mount] if mount == "floor" else argv) == 0
        joint = ET.parse(urdf).getroot().find("joint[@name='world_joint']")
        assert joint.find("parent").get("link") == "world"
        assert joint.find("origin").get("rpy") == rpy
        assert ET.parse(mjcf).getroot().find("worldbody/body").get("quat") == quat
    capsys.readouterr()
    assert main(["export-urdf", "--gamma", gamma, "-o", str(tmp_path / "x.urdf"),
                 "--mount", "wall"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--mount" in err and "ceiling" in err, err


def test_zero_inertials_and_the_floor_mount_change_no_number_in_pinocchio() -> None:
    """The frame links' explicit zero inertials (for pybullet) and the world link at the
    identity leave Pinocchio's model as it was without them, to the bit."""
    import xml.etree.ElementTree as ET

    import pinocchio as pin

    from hexa_pin.families.hexa.model.urdf import render_urdf

    text = render_urdf(Design.from_gamma(paper.map_design().gamma), "floor")
    root = ET.fromstring(text)
    for link in root.findall("link"):
        inertial = link.find("inertial")
        if inertial is not None and float(inertial.find("mass").get("value")) == 0.0 \
                and not link.get("name").startswith("cross_"):
            link.remove(inertial)
    root.remove(root.find("link[@name='world']"))
    root.remove(root.find("joint[@name='world_joint']"))
    bare, ours = pin.buildModelFromXML(ET.tostring(root, encoding="unicode")), \
        pin.buildModelFromXML(text)
    assert bare.njoints == ours.njoints
    for j in range(bare.njoints):
        assert np.array_equal(bare.inertias[j].toDynamicParameters(),
                              ours.inertias[j].toDynamicParameters())
        assert np.array_equal(bare.jointPlacements[j].homogeneous,
                              ours.jointPlacements[j].homogeneous)
    for frame in bare.frames:
        if frame.name != "universe":
            placed = ours.frames[ours.getFrameId(frame.name)].placement
            assert np.array_equal(frame.placement.homogeneous, placed.homogeneous), frame.name
