"""`hexa-pin verify --model FILE.py:NAME` on model files as a user writes them, from a
folder of their own (the example's URDF and robot.yaml copied beside the file)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from hexa_pin.cli import main
from hexa_pin.errors import UnreachablePoseError

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

#: The example's model as a frozen dataclass, in the style the project itself writes.
DATACLASS_MODEL = '''\
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import hexa_pin as hp

DESIGN = hp.Design.from_gamma(hp.PAPER_DESIGN_60)
HERE = Path(__file__).parent / "hexa60"


@dataclass(frozen=True)
class Hexa:
    urdf: Path = HERE / "hexa.urdf"
    closures: Path = HERE / "robot.yaml"
    base_frame: str = "base"
    platform_frame: str = "platform"
    dof: int = 6

    def inverse_kinematics(self, x, R):
        return hp.inverse_kinematics(DESIGN, x, R)[0]
'''


@pytest.fixture()
def folder(tmp_path: Path) -> Path:
    shutil.copytree(EXAMPLES / "hexa60", tmp_path / "hexa60")
    shutil.copy(EXAMPLES / "hexa_model.py", tmp_path / "hexa_model.py")
    return tmp_path


def test_a_dataclass_model_with_postponed_annotations_loads(folder, capsys):
    (folder / "m.py").write_text(DATACLASS_MODEL)
    code = main(["verify", "--model", f"{folder / 'm.py'}:Hexa", "--poses", "2"])
    captured = capsys.readouterr()
    assert code == 0, captured.err


def test_a_model_file_can_import_its_neighbour(folder, capsys):
    (folder / "m.py").write_text(
        "from hexa_model import Design60\n\n\nclass Mine(Design60):\n    pass\n")
    code = main(["verify", "--model", f"{folder / 'm.py'}:Mine", "--poses", "2"])
    captured = capsys.readouterr()
    assert code == 0, captured.err


#: The Delta wrapped by a user: its closed-form IK, which raises a plain ValueError out of
#: reach (as `math.acos` does), and no sample_poses or reference_configuration.
VALUE_ERROR_DELTA = '''\
import numpy as np
from hexa_pin.families.delta.model import default_model

_D = default_model()


class Delta:
    urdf, closures = _D.urdf, _D.closures
    base_frame, platform_frame, dof = "base", "platform", 3

    def inverse_kinematics(self, x, R):
        try:
            return _D.inverse_kinematics(x, R)
        except Exception as exc:
            raise ValueError(f"out of reach: {exc}") from None
'''


def test_an_ik_raising_value_error_out_of_reach_is_verified_or_told_the_protocol(folder,
                                                                                 capsys):
    (folder / "d.py").write_text(VALUE_ERROR_DELTA)
    code = main(["verify", "--model", f"{folder / 'd.py'}:Delta", "--poses", "3"])
    err = capsys.readouterr().err
    assert code == 0 or (code == 2 and "UnreachablePoseError" in err), err


#: A link's visual and collision meshes as a CAD export writes them: ROS package URIs.
MESHES = ('<visual><geometry><mesh filename="package://my_robot/meshes/platform.stl"/>'
          '</geometry></visual><collision><geometry>'
          '<mesh filename="package://my_robot/meshes/platform.stl"/></geometry></collision>')


def test_a_urdf_with_package_meshes_still_gets_its_pinocchio_rows(folder, capsys):
    urdf = folder / "hexa60" / "hexa.urdf"
    text = urdf.read_text()
    start = text.index('<link name="platform"')
    end = text.index(">", start) + 1
    urdf.write_text(text[:end] + MESHES + text[end:])
    code = main(["verify", "--model", f"{folder / 'hexa_model.py'}:Design60", "--poses", "2"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "jacobian" in captured.out and "PASSED" in captured.out


def test_continuous_motor_joints_are_checked_or_refused_by_name(folder, capsys):
    urdf = folder / "hexa60" / "hexa.urdf"
    text = urdf.read_text()
    for k in range(1, 7):
        text = text.replace(f'<joint name="motor_{k}" type="revolute">',
                            f'<joint name="motor_{k}" type="continuous">')
    urdf.write_text(text)
    code = main(["verify", "--model", f"{folder / 'hexa_model.py'}:Design60", "--poses", "2"])
    captured = capsys.readouterr()
    assert code == 0 or (code == 2 and "continuous" in captured.err), (captured.out,
                                                                       captured.err)


def test_a_malformed_urdf_is_one_line_naming_the_fault(folder, capfd):
    urdf = folder / "hexa60" / "hexa.urdf"
    text = urdf.read_text()
    start = text.index('<joint name="motor_1"')
    at = text.index('xyz="', start) + len('xyz="')
    urdf.write_text(text[:at] + "0.14m " + text[text.index('"', at):])
    code = main(["verify", "--model", f"{folder / 'hexa_model.py'}:Design60", "--poses", "2"])
    err = capfd.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and "motor_1" in err, err


def test_the_examples_ik_says_when_a_pose_is_out_of_reach():
    import importlib.util

    import numpy as np

    spec = importlib.util.spec_from_file_location("user_example", EXAMPLES / "hexa_model.py")
    assert spec is not None and spec.loader is not None
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    far = np.array([[0.0, 0.0, 5.0]])
    try:
        theta = example.Design60().inverse_kinematics(far, np.eye(3)[None])
    except UnreachablePoseError:
        return
    assert not np.all(np.isfinite(theta)), theta
