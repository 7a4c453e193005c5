"""The Delta package's MJCF as someone else loads it: `mujoco.MjModel.from_xml_path` on
MuJoCo's defaults holds the closed-form model's static torques, for both mounts."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from tolerances import MJCF_TORQUE_TOL

from hexa_pin.closedchain.mjcf_file import static_torques
from hexa_pin.closedchain.mujoco_route import mjcf_spec
from hexa_pin.families.delta.design import DEFAULT_DELTA, MOTORS
from hexa_pin.families.delta.dynamics import inverse_dynamics
from hexa_pin.families.delta.model import DeltaModel
from hexa_pin.families.delta.package import MJCF, ROBOT_YAML, URDF, write_package

#: Gravity in base axes per mount, as the xacro places the base in a z-up `world`: the
#: ceiling turns it by pi about x (base z down), the floor leaves it.
GRAVITY_IN_BASE = {"ceiling": (0.0, 0.0, 9.81), "floor": (0.0, 0.0, -9.81)}


def _package(tmp_path: Path, mount: str) -> tuple[mujoco.MjModel, DeltaModel]:
    folder = write_package(DEFAULT_DELTA, tmp_path / f"delta_{mount}", mount=mount)
    model = DeltaModel(DEFAULT_DELTA, folder / URDF, folder / ROBOT_YAML)
    return mujoco.MjModel.from_xml_path(str(folder / MJCF)), model


def _worst(tau: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.max(np.abs(tau - ref), axis=1) / np.max(np.abs(ref), axis=1)))


@pytest.mark.parametrize("mount", ["ceiling", "floor"])
def test_loaded_mjcf_holds_the_closed_form_static_torques(tmp_path: Path, mount: str) -> None:
    mj_model, model = _package(tmp_path, mount)
    assert np.allclose(mj_model.opt.gravity, [0.0, 0.0, -9.81])  # MuJoCo's default, kept
    x, _ = model.sample_poses(4, seed=0)
    rest = np.zeros_like(x)
    ref = inverse_dynamics(DEFAULT_DELTA, x, rest, rest, np.array(GRAVITY_IN_BASE[mount]))
    assert _worst(static_torques(mj_model, model, x, None), ref) < MJCF_TORQUE_TOL
    mj_model.opt.gravity *= -1.0  # the wrong mount: the same check fails
    assert _worst(static_torques(mj_model, model, x, None), ref) > 1.0


def test_mjcf_is_the_compiled_model_at_full_precision(tmp_path: Path) -> None:
    mj_model, model = _package(tmp_path, "ceiling")
    compiled = mjcf_spec(model.urdf, model.closures).compile()
    for field in ("body_pos", "body_quat", "body_ipos", "body_iquat", "body_mass",
                  "body_inertia", "jnt_axis", "jnt_range", "geom_size", "geom_pos",
                  "site_pos"):
        # repr round-trips a double exactly; MuJoCo's own six digits move these by ~1e-7
        assert np.array_equal(getattr(mj_model, field), getattr(compiled, field)), field
    assert not np.any(mj_model.geom_contype) and not np.any(mj_model.geom_conaffinity)


def test_mjcf_drives_the_motors_and_starts_assembled(tmp_path: Path) -> None:
    mj_model, _ = _package(tmp_path, "floor")
    text = (tmp_path / "delta_floor" / MJCF).read_text()
    assert all(f'<motor name="{m}" joint="{m}" />' in text for m in MOTORS)
    joints = [mj_model.joint(m).id for m in MOTORS]
    assert mj_model.actuator_trnid[:, 0].tolist() == joints
    assert np.all(mj_model.actuator_gear[:, 0] == 1.0)
    data = mujoco.MjData(mj_model)
    mujoco.mj_resetDataKeyframe(mj_model, data, mj_model.key("home").id)
    mujoco.mj_kinematics(mj_model, data)
    gaps = [data.site_xpos[mj_model.eq_obj1id[e]] - data.site_xpos[mj_model.eq_obj2id[e]]
            for e in range(mj_model.neq)]
    assert mj_model.neq == 6 and np.max(np.abs(gaps)) < 1e-11  # the assembly's 1e-12 m
    readme = (tmp_path / "delta_floor" / "README.md").read_text()
    assert MJCF in readme and "from_xml_path" in readme


def test_export_writes_the_mjcf_beside_the_urdf(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    from hexa_pin.cli import main

    urdf, xml = tmp_path / "d.urdf", tmp_path / "d.xml"
    assert main(["export-urdf", "--family", "delta", "-o", str(urdf), "--mjcf", str(xml)]) == 0
    mj_model = mujoco.MjModel.from_xml_path(str(xml))
    assert mj_model.nu == 3 and mj_model.neq == 6 and (tmp_path / "robot.yaml").is_file()
    assert main(["export-urdf", "--family", "delta", "--package", str(tmp_path / "p"),
                 "--mjcf", str(tmp_path / "e.xml")]) == 2
    err = capsys.readouterr().err
    assert "drop --mjcf" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "p").exists() and not (tmp_path / "e.xml").exists()
