"""The Delta family on its own: design checks, the xacro's refusals, IK/FK/J in closed form
against each other and finite differences, and the protocol's surface."""

from __future__ import annotations

import math
import xml.dom.minidom

import numpy as np
import pytest
import yaml

from hexa_pin.closedchain import ClosedChainModel
from hexa_pin.errors import (
    InvalidDesignError,
    InvalidInputError,
    ModelFileError,
    UnreachablePoseError,
)
from hexa_pin.families.delta import kinematics
from hexa_pin.families.delta.design import CLOSED_LOOP, DEFAULT_DELTA, MOTORS, DeltaDesign
from hexa_pin.families.delta.model import (
    DeltaModel,
    default_model,
    render_urdf,
    xacro_args,
    xacro_path,
)

#: IK then FK in closed form: both exact, one acos/sqrt each; positions of order 1 m agree
#: to a few ulps (seen ~2e-16 m).
FK_TOL = 1e-12  # [m]
#: Central differences of IK at step FD_STEP: truncation ~ h² θ''' (1e-12) and rounding
#: ~ ulp / h (1e-10) against J of order 1-10 rad/m.
FD_STEP = 1e-6  # [m]
FD_TOL = 1e-7


@pytest.fixture(scope="module")
def model(tmp_path_factory: pytest.TempPathFactory) -> DeltaModel:
    return DeltaModel.build(folder=tmp_path_factory.mktemp("delta"))


@pytest.fixture(scope="module")
def poses(model: DeltaModel) -> np.ndarray:
    return model.sample_poses(50, seed=3)[0]


@pytest.mark.parametrize("field,value", [("l_a", -0.1), ("r_B", math.nan), ("w", 1e3),
                                          ("density", 0.0), ("link_radius", 0.06)])
def test_design_refuses_bad_values(field: str, value: float) -> None:
    with pytest.raises(InvalidDesignError, match=field):
        DeltaDesign(**{field: value})


def test_design_vector_round_trip() -> None:
    d = DeltaDesign.from_vector([0.3, 0.06, 0.4, 0.9, 0.12], density=1500.0)
    assert d.vector.tolist() == [0.3, 0.06, 0.4, 0.9, 0.12]
    assert d.density == 1500.0
    with pytest.raises(InvalidDesignError, match="5"):
        DeltaDesign.from_vector([0.3, 0.06])


@pytest.mark.parametrize("name,value", [("l_a", "-1"), ("density", "nan"),
                                        ("link_radius", "0.2"), ("mount", "wall")])
def test_xacro_refuses_what_the_design_refuses(name: str, value: str) -> None:
    import xacro

    args = {**xacro_args(DEFAULT_DELTA), name: value}
    doc = xml.dom.minidom.parse(str(xacro_path()))
    xacro.init_stacks(str(xacro_path()))
    with pytest.raises(xacro.XacroException, match=name):
        xacro.process_doc(doc, mappings=args)


def test_xacro_refuses_an_unknown_argument() -> None:
    import xacro

    doc = xml.dom.minidom.parse(str(xacro_path()))
    xacro.init_stacks(str(xacro_path()))
    with pytest.raises(xacro.XacroException, match="gamma"):
        xacro.process_doc(doc, mappings={**xacro_args(DEFAULT_DELTA), "gamma": "1"})


def test_urdf_has_the_frames_joints_and_real_inertias() -> None:
    import pinocchio as pin

    pm = pin.buildModelFromXML(render_urdf(DEFAULT_DELTA))
    assert (pm.nq, pm.nv) == (3 + 12 + 7, 3 + 12 + 6)  # motors, universal joints, platform
    for a, b in CLOSED_LOOP:
        assert pm.existFrame(a) and pm.existFrame(b)
    for name in (*MOTORS, "platform_joint"):
        assert pm.existJointName(name)
    assert pm.existFrame("base") and pm.existFrame("world")
    masses = sorted(float(pm.inertias[j].mass) for j in range(1, pm.njoints))
    d = DEFAULT_DELTA
    total = 3 * (d.arm_mass + d.elbow_mass) + 6 * d.rod_mass + d.platform_mass
    assert math.isclose(sum(masses), total, rel_tol=1e-12)


def test_files_and_robot_yaml(model: DeltaModel) -> None:
    assert isinstance(model, ClosedChainModel)
    doc = yaml.safe_load(model.closures.read_text())
    assert doc["closed_loop"] == [list(p) for p in CLOSED_LOOP]
    assert doc["type"] == ["3d"] * 6 and doc["name_mot"] == list(MOTORS)
    with pytest.raises(InvalidInputError, match="exists"):
        DeltaModel.build(folder=model.urdf.parent)


def test_default_model_is_the_default_design() -> None:
    m = default_model()
    assert m.design == DEFAULT_DELTA and m.dof == 3 and m.urdf.is_file()


def test_ik_then_fk_gives_the_pose_back(model: DeltaModel, poses: np.ndarray) -> None:
    theta = model.inverse_kinematics(poses, None)
    back = kinematics.forward_kinematics(model.design, theta)
    assert np.max(np.abs(back - poses)) < FK_TOL


def test_jacobian_against_central_differences(model: DeltaModel, poses: np.ndarray) -> None:
    J = model.jacobian(poses, None)
    fd = np.empty_like(J)
    for k in range(3):
        step = np.zeros(3)
        step[k] = FD_STEP
        fd[:, :, k] = (model.inverse_kinematics(poses + step, None)
                       - model.inverse_kinematics(poses - step, None)) / (2 * FD_STEP)
    assert np.max(np.abs(J - fd)) / np.max(np.abs(J)) < FD_TOL


def test_a_wrong_jacobian_entry_is_seen_by_the_differences(model: DeltaModel,
                                                           poses: np.ndarray) -> None:
    J = model.jacobian(poses[:1], None)
    h = FD_STEP
    e = np.array([h, 0.0, 0.0])
    fd = (model.inverse_kinematics(poses[:1] + e) - model.inverse_kinematics(poses[:1] - e))
    wrong = J[0, :, 0] * (1 + 1e-5)
    assert np.max(np.abs(wrong - fd[0] / (2 * h))) / np.max(np.abs(J)) > FD_TOL


def test_out_of_reach_and_rotations_are_refused(model: DeltaModel) -> None:
    with pytest.raises(UnreachablePoseError, match="out of reach"):
        model.inverse_kinematics(np.array([[0.0, 0.0, 5.0]]), None)
    R = np.array([[[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]])
    with pytest.raises(InvalidInputError, match="identity"):
        model.jacobian(np.array([[0.0, 0.0, 0.7]]), R)
    with pytest.raises(InvalidInputError, match="shape"):
        model.inverse_kinematics(np.zeros((2, 2)), None)


def test_sample_poses_are_seeded(model: DeltaModel) -> None:
    a, R = model.sample_poses(7, seed=11)
    b, _ = model.sample_poses(7, seed=11)
    c, _ = model.sample_poses(7, seed=12)
    assert R is None and a.shape == (7, 3)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_bad_urdf_folder_is_refused(tmp_path: object) -> None:
    with pytest.raises(InvalidInputError, match="does not exist"):
        DeltaModel.build(folder=tmp_path / "nope")  # type: ignore[operator]


def test_missing_xacro_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    from hexa_pin.families.delta import model as mod

    monkeypatch.setattr(mod, "XACRO_NAME", "absent.urdf.xacro")
    with pytest.raises(ModelFileError, match="absent"):
        mod.xacro_path()


def test_the_math_needs_no_engine() -> None:
    """The closed form runs with Pinocchio, meshcat, MuJoCo and xacro blocked."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "for n in ('pinocchio', 'meshcat', 'mujoco', 'xacro', 'yourdfpy'): sys.modules[n] = None\n"
        "import numpy as np\n"
        "from hexa_pin.families.delta import dynamics, kinematics, model\n"
        "from hexa_pin.families.delta.design import DEFAULT_DELTA as d\n"
        "x = kinematics.home_position(d)[None]\n"
        "M = dynamics.mass_matrix(d, x)\n"
        "tau = dynamics.inverse_dynamics(d, x, x * 0, x * 0, np.array([0, 0, 9.81]))\n"
        "assert np.isfinite(M).all() and np.isfinite(tau).all()\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
