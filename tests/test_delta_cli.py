"""`export-urdf --family delta`: the files, the package, and one-line refusals (exit 2)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from hexa_pin.cli import main
from hexa_pin.families.delta.design import CLOSED_LOOP, MOTORS
from hexa_pin.families.delta.package import PACKAGE_FILES


def test_export_writes_urdf_and_robot_yaml(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "d.urdf"
    assert main(["export-urdf", "--family", "delta", "--gamma", "0.25,0.06,0.3,0.7,0.09",
                 "-o", str(out)]) == 0
    text = out.read_text()
    assert '<robot name="delta">' in text and 'name="platform_joint" type="floating"' in text
    doc = yaml.safe_load((tmp_path / "robot.yaml").read_text())
    assert doc["closed_loop"] == [list(p) for p in CLOSED_LOOP]
    assert doc["name_mot"] == list(MOTORS)
    assert main(["export-urdf", "--family", "delta", "-o", str(out)]) == 2  # exists
    assert "--force" in capsys.readouterr().err
    assert main(["export-urdf", "--family", "delta", "-o", str(out), "--force"]) == 0


def test_export_package_has_the_layout(tmp_path: Path) -> None:
    folder = tmp_path / "my_delta"
    assert main(["export-urdf", "--family", "delta", "--package", str(folder)]) == 0
    for name in PACKAGE_FILES:
        assert (folder / name).is_file(), name
    assert "<name>my_delta</name>" in (folder / "package.xml").read_text()
    assert main(["export-urdf", "--family", "delta", "--package", str(folder)]) == 2
    assert main(["export-urdf", "--family", "delta", "--package", str(folder),
                 "--force"]) == 0


@pytest.mark.parametrize("extra,word", [
    (["--gamma", "0.2,0.05,-1,0.8,0.1"], "l_a=-1.0"),
    (["--gamma", "0.2,0.05"], "need 5"),
    (["--gamma", "a,b,c,d,e"], "5 numbers"),
    (["--layout", "radial"], "--layout"),
    (["--density", "1e9"], "density"),
])
def test_bad_delta_options_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                        extra: list[str], word: str) -> None:
    assert main(["export-urdf", "--family", "delta", "-o", str(tmp_path / "x.urdf"),
                 *extra]) == 2
    err = capsys.readouterr().err
    assert word in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.urdf").exists()


def test_view_writes_a_static_scene(tmp_path: Path) -> None:
    html = tmp_path / "delta.html"
    assert main(["view", "--family", "delta", "--sweep", "workspace", "--html", str(html)]) == 0
    text = html.read_text()
    assert "MeshCat.Viewer" in text and len(text) > 100_000  # viewer inlined


def test_scene_rods_end_on_the_platform_anchors() -> None:
    import numpy as np

    from hexa_pin.families.delta.design import DEFAULT_DELTA as d
    from hexa_pin.families.delta.kinematics import home_position
    from hexa_pin.families.delta.scene import DeltaScene

    x = home_position(d) + np.array([0.1, -0.05, 0.02])
    scene = DeltaScene.__new__(DeltaScene)  # the transforms need no visualizer
    scene.design = d
    T = dict(scene._transforms(x))
    e, a = d.arm_axes()
    for k in range(6):
        i, side = divmod(k, 2)
        anchor = x + d.r_P * e[i] + (side - 0.5) * d.w * a[i]
        tip = T[f"rod_{k + 1}"][:3, 3] + 0.5 * d.l_b * T[f"rod_{k + 1}"][:3, 1]
        assert np.allclose(tip, anchor, atol=1e-12)


@pytest.mark.parametrize("extra,word", [(["--pose", "0,0,3"], "out of reach"),
                                        (["--rpy", "0,5,0"], "only translates"),
                                        (["--color", "inv_kJ"], "--color")])
def test_view_refusals_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                    extra: list[str], word: str) -> None:
    html = tmp_path / "x.html"
    assert main(["view", "--family", "delta", "--html", str(html), *extra]) == 2
    err = capsys.readouterr().err
    assert word in err and len(err.strip().splitlines()) == 1
    assert not html.exists()


def test_a_design_that_does_not_assemble_is_not_exported(tmp_path, capsys):
    # rods too short for the arms: the files would describe a robot no loader can close
    out = tmp_path / "d.urdf"
    argv = ["export-urdf", "--family", "delta", "--gamma", "0.2,0.05,0.3,0.2,0.1", "-o", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "does not assemble" in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
