"""`export-urdf --package DIR`: a description package that other tools load from its own path."""

from __future__ import annotations

import xml.dom.minidom
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from conftest import assert_close, sample_poses

from hexa_pin.cli import main
from hexa_pin.closedchain import constrained as cc
from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.model.package import PACKAGE_FILES, ROBOT_YAML, URDF, write_package
from hexa_pin.families.hexa.model.pinocchio_model import assemble, build_hexa
from hexa_pin.indices import global_indices, settings_for
from hexa_pin.io.package_files import MANIFEST

#: The package's URDF against the analytic exact mass matrix: the same bar as the model's own
#: Pinocchio check (both are exact; what is left is rounding through the null space, ~1e-13).
MASS_TOL = 1e-9
GAMMA = ",".join(f"{v:.10g}" for v in paper.map_design().gamma)


def _package(tmp_path: Path, name: str = "hexa_description") -> tuple[Design, Path]:
    design = Design.from_gamma(paper.map_design().gamma)
    settings = settings_for(design)
    folder = write_package(design, tmp_path / name, global_indices(design, settings=settings),
                           settings, source="the paper's design 60")
    return design, folder


def test_package_has_the_layout_and_loads_with_the_analytic_mass(tmp_path: Path) -> None:
    design, folder = _package(tmp_path)
    files = sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())
    assert files == sorted([*PACKAGE_FILES, MANIFEST])  # and hexa-pin's list of them
    assert [p.name for p in tmp_path.iterdir()] == ["hexa_description"]  # no temporary left
    pkg = xml.dom.minidom.parse(str(folder / "package.xml"))
    assert pkg.getElementsByTagName("name")[0].firstChild.data == "hexa_description"
    # from its own path: Pinocchio's file parser, the closures as robot.yaml gives them
    model = pin.buildModelFromUrdf(str(folder / URDF))
    spec = yaml.safe_load((folder / ROBOT_YAML).read_text())
    assert spec["type"] == ["3d"] * 6 and len(spec["closed_loop"]) == 6
    for a, b in spec["closed_loop"]:
        assert model.existFrame(a) and model.existFrame(b), (a, b)
    assert all(model.existJointName(n) for n in spec["name_mot"])
    chain = cc.closed_chain(model, [tuple(p) for p in spec["closed_loop"]], spec["name_mot"])
    x, R = sample_poses(design, np.random.default_rng(7), 3, 10.0)
    M = mass_matrix(design, x, R, model="exact")
    for k, q in enumerate(assemble(build_hexa(design), x, R)):
        assert np.max(np.abs(cc.closure_residual(chain, q))) < 1e-12
        S = cc.null_space_map(chain, q)
        assert_close(cc.reduced_mass(chain, q, S), M[k], MASS_TOL, "package SᵀMS vs analytic M")


def test_readme_states_gamma_scores_and_binding(tmp_path: Path) -> None:
    design, folder = _package(tmp_path)
    text = (folder / "README.md").read_text()
    scores = global_indices(design)
    assert f"{design.gamma[0]:.10g}" in text and f"eta_J = {scores.eta_J:.6f}" in text
    assert "Binding constraint" in text and "completeRobotLoader" in text
    assert "`radial`" in text


def test_mjcf_of_the_package_loads_in_mujoco(tmp_path: Path) -> None:
    mujoco = pytest.importorskip("mujoco")
    _, folder = _package(tmp_path)
    model = mujoco.MjModel.from_xml_path(str(folder / "mjcf" / "hexa.xml"))
    assert model.neq == 6


def test_cli_package_from_a_run_refuses_to_overwrite(tmp_path: Path, capsys) -> None:
    out = tmp_path / "pkg"
    argv = ["export-urdf", "--gamma", GAMMA, "--package", str(out)]
    assert main(argv) == 0
    assert sorted(p.name for p in out.iterdir()) == [
        ".hexa-pin-manifest.json", "CMakeLists.txt", "README.md", "mjcf", "package.xml", "urdf"]
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--force" in err, err
    assert main([*argv, "--force"]) == 0  # a package of ours: replaced
    (out / "notes.txt").write_text("mine")
    assert main([*argv, "--force"]) == 0  # our files replaced, the user's kept
    assert (out / "notes.txt").read_text() == "mine"
    assert main(["export-urdf", "--gamma", GAMMA, "--package", str(tmp_path / "no" / "p")]) == 2
    assert main(["export-urdf", "--gamma", GAMMA, "--package", str(tmp_path / "p2"),
                 "--mjcf", str(tmp_path / "x.xml")]) == 2
    assert not (tmp_path / "p2").exists()
