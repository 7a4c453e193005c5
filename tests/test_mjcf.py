"""The MJCF export, cross-checked by MuJoCo and by Pinocchio's MJCF parser."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from hexa_pin.checks.mjcf_agreement import (
    CLOSURE_TOL,
    MJCF_REL_TOL,
    check_mjcf,
    mujoco_reduced,
    pinocchio_reduced,
    rotation_from_rpy_deg,
)
from hexa_pin.errors import UnreachablePoseError
from hexa_pin.families.hexa.design import Design, random_designs
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.model.mjcf import assembled_pose, mjcf_string
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

#: The file writes every number with repr (round-trip digits) and MuJoCo parses them into
#: doubles, so masses and motor refs come back to the bit (as seen); 1e-15 is a few ulps.
READ_BACK_TOL = 1e-15


def _designs(layout: str) -> list[Design]:
    rng = np.random.default_rng(6)
    return [Design.from_gamma(PAPER_DESIGN_60, layout=layout), *random_designs(rng, 2, layout)]


@pytest.mark.parametrize("layout", ["radial", "tangential"])
def test_mujoco_and_pinocchio_agree_with_the_analytic_mass_matrix(layout: str) -> None:
    report = check_mjcf(_designs(layout))
    assert len(report.cases) == 3 * 4
    assert report.worst_mujoco <= MJCF_REL_TOL, report.summary()
    assert report.worst_pinocchio <= MJCF_REL_TOL, report.summary()
    assert report.worst_closure <= CLOSURE_TOL, report.summary()
    assert report.ok
    figures = report.to_dict()
    assert figures["ok"] and len(figures["cases"]) == len(report.cases)


def test_the_check_sees_the_rod_spin_the_paper_model_leaves_out() -> None:
    # The smallest inertia term separates the two analytic models; the MJCF check must resolve
    # it, or agreement within MJCF_REL_TOL would mean nothing.
    design = Design.from_gamma(PAPER_DESIGN_60)
    x, R = np.array([0.03, -0.02, 0.31]), rotation_from_rpy_deg([4.0, -3.0, 7.0])
    xml = mjcf_string(design)
    m_mj, _ = mujoco_reduced(xml, assembled_pose(design, x, R))
    paper = mass_matrix(design, x, R, model="paper")
    assert np.linalg.norm(m_mj - paper) / np.linalg.norm(paper) > 100 * MJCF_REL_TOL


def test_a_wrong_inertia_in_the_file_is_caught() -> None:
    design = Design.from_gamma(PAPER_DESIGN_60, layout="tangential")
    xml = mjcf_string(design)
    mass = repr(design.rod_mass)
    assert xml.count(f'mass="{mass}"') == 6
    tampered = xml.replace(f'mass="{mass}"', f'mass="{design.rod_mass * (1 + 1e-6)!r}"', 1)
    pose = assembled_pose(design, (0.01, 0.0, 0.3))
    exact = mass_matrix(design, [0.01, 0.0, 0.3])
    for reduced in (mujoco_reduced, pinocchio_reduced):
        m, _ = reduced(tampered, pose)
        assert np.linalg.norm(m - exact) / np.linalg.norm(exact) > MJCF_REL_TOL


def test_file_structure_suits_both_parsers() -> None:
    design = Design.from_gamma(PAPER_DESIGN_60)
    root = ET.fromstring(mjcf_string(design))
    assert root.find("compiler").get("inertiafromgeom") == "false"
    top = root.find("worldbody").findall("body")
    assert [b.get("name") for b in top] == ["base"]  # Pinocchio reads the first body only
    bodies = root.iter("body")
    assert all(b.find("inertial") is not None for b in bodies)
    assert len(root.find("equality").findall("connect")) == 6
    model = mujoco.MjModel.from_xml_string(mjcf_string(design))
    assert model.nv == 24 and model.neq == 6
    masses = {model.body(i).name: float(model.body_mass[i]) for i in range(model.nbody)}
    assert masses["arm_1"] == pytest.approx(design.arm_mass, rel=READ_BACK_TOL)
    assert masses["rod_6"] == pytest.approx(design.rod_mass, rel=READ_BACK_TOL)
    assert masses["platform"] == pytest.approx(design.platform_mass, rel=READ_BACK_TOL)


def test_motor_qpos_is_the_papers_motor_angle() -> None:
    design = Design.from_gamma(PAPER_DESIGN_60, layout="tangential")
    model = mujoco.MjModel.from_xml_string(mjcf_string(design))
    theta = assembled_pose(design, (0.0, 0.0, 0.3)).motor
    qpos0 = [model.qpos0[model.joint(f"motor_{k}").qposadr[0]] for k in range(1, 7)]
    np.testing.assert_allclose(qpos0, theta, rtol=0, atol=READ_BACK_TOL)


def test_unreachable_reference_pose_is_refused() -> None:
    with pytest.raises(UnreachablePoseError):
        mjcf_string(Design.from_gamma(PAPER_DESIGN_60), position=(0.0, 0.0, 0.9))
