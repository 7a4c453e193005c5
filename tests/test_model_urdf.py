"""The xacro model and its URDF (Pinocchio and yourdfpy), written with its closures file."""

from __future__ import annotations

import xml.dom.minidom

import numpy as np
import pinocchio as pin
import pytest

from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa.design import Design, random_designs
from hexa_pin.families.hexa.model.pinocchio_model import chain_from_files, in_base_axes
from hexa_pin.families.hexa.model.urdf import (
    closures_path_for,
    render_urdf,
    render_xacro,
    write_model,
    xacro_path,
)
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

#: Links that carry no mass on purpose: the universal-joint crosses (massless joints, as in
#: the paper) and the frame links that only name the closure points.
MASSLESS_PREFIXES = ("cross_", "rod_tip_", "platform_anchor_", "base", "world")
#: xacro re-derives the joint angles and their cos/sin from the repr'd γ (θ_P through degrees
#: and back); Pinocchio turns rpy into matrices and composes frames: a few ulps of 0.1-0.3 m
#: points and unit axes (6e-16 seen).
FRAME_TOL = 1e-15
#: xacro computes the masses as ρ π r² l from the repr'd inputs, as `Design` does, and prints
#: them with full digits: equal to the bit as seen.
URDF_MASS_TOL = 1e-14
#: eigvalsh's rounding relative to the largest moment: for a rod the two transverse moments
#: are equal (b = c), and a + b >= c then holds by the axial moment a alone.
EIGVALSH_ROUNDING = 1e-12
#: The xacro's defaults are design 60's γ in the same decimals as PAPER_DESIGN_60's repr, so
#: both renders give the same numbers (equal to the bit as seen); a changed default fails.
DEFAULTS_TOL = 1e-12


def several_designs() -> list[Design]:
    rng = np.random.default_rng(7)
    return [
        Design.from_gamma(PAPER_DESIGN_60),
        *random_designs(rng, 2, "radial"),
        *random_designs(rng, 2, "tangential"),
        Design.from_gamma(PAPER_DESIGN_60, layout="tangential", link_radius=0.02, density=7800),
    ]


@pytest.mark.parametrize("mount", ["ceiling", "floor"])
@pytest.mark.parametrize("design", several_designs(), ids=lambda d: d.layout)
def test_urdf_matches_design(design, mount):
    raw = pin.buildModelFromXML(render_urdf(design, mount))
    # REP 103: world z up; the ceiling turns the base by pi about x (its z points down)
    base = raw.frames[raw.getFrameId("base")]
    assert base.parentJoint == 0 and not np.any(base.placement.translation)
    flip = np.diag([1.0, -1.0, -1.0]) if mount == "ceiling" else np.eye(3)
    np.testing.assert_allclose(base.placement.rotation, flip, atol=FRAME_TOL)
    model = in_base_axes(raw)  # every number below is in base axes, whatever the mount
    # a free flyer (7 q, 6 v) and six legs of three revolutes
    assert (model.nq, model.nv, model.njoints) == (25, 24, 20)
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    anchors = [data.oMf[model.getFrameId(f"platform_anchor_{i}")].translation for i in range(1, 7)]
    np.testing.assert_allclose(anchors, design.platform_points, atol=FRAME_TOL)
    for i in range(1, 7):
        placement = model.jointPlacements[model.getJointId(f"motor_{i}")]
        np.testing.assert_allclose(placement.translation, design.base_points[i - 1], atol=FRAME_TOL)
        axes = placement.rotation
        np.testing.assert_allclose(axes[:, 0], design.arm_directions[i - 1], atol=FRAME_TOL)
        np.testing.assert_allclose(axes[:, 2], design.hinge_axes[i - 1], atol=FRAME_TOL)
    masses = {model.names[j]: model.inertias[j].mass for j in range(1, model.njoints)}
    assert masses["platform_joint"] == pytest.approx(design.platform_mass, rel=URDF_MASS_TOL)
    assert masses["motor_1"] == pytest.approx(design.arm_mass, rel=URDF_MASS_TOL)
    assert masses["ujoint_1_b"] == pytest.approx(design.rod_mass, rel=URDF_MASS_TOL)
    assert masses["ujoint_1_a"] == 0.0


def test_every_massive_link_is_physical():
    """example-robot-data style: real masses and inertias that satisfy the triangle rule."""
    import io

    import yourdfpy

    for design in several_designs()[:3]:
        robot = yourdfpy.URDF.load(io.StringIO(render_urdf(design)))
        assert robot.validate()
        links = robot.robot.links
        # world, base, platform, arm/cross/rod/tip/anchor per leg
        assert len(links) == 1 + 1 + 1 + 6 * 5
        for link in links:
            if link.name == "world":  # the fixed root: ROS tools refuse an inertia there
                assert link.inertial is None
                continue
            if link.name.startswith(MASSLESS_PREFIXES):
                # explicit, so a loader's default mass (pybullet: 1 kg) never applies
                assert link.inertial is not None and link.inertial.mass == 0.0, link.name
                assert not np.any(link.inertial.inertia), link.name
                continue
            assert link.inertial is not None and link.inertial.mass > 0.0, link.name
            eig = np.linalg.eigvalsh(link.inertial.inertia)
            assert np.all(eig > 0.0), link.name
            a, b, c = eig
            triangle = a + b >= c * (1 - EIGVALSH_ROUNDING)
            assert triangle, f"{link.name} violates the triangle inequality"
        assert {j.type for j in robot.robot.joints} == {"revolute", "fixed", "floating"}


def test_standalone_xacro_defaults_are_design_60():
    """The xacro renders without hexa-pin's arguments; its defaults are design 60 (radial)."""
    bare = pin.buildModelFromXML(render_xacro(xacro_path(), {}))
    ours = pin.buildModelFromXML(render_urdf(Design.from_gamma(PAPER_DESIGN_60)))
    for j in range(1, ours.njoints):
        assert bare.names[j] == ours.names[j]
        assert bare.jointPlacements[j].isApprox(ours.jointPlacements[j], DEFAULTS_TOL)
        assert bare.inertias[j].isApprox(ours.inertias[j], DEFAULTS_TOL)


def test_xacro_rejects_unknown_layout():
    with pytest.raises(ModelFileError, match="layout"):
        render_xacro(xacro_path(), {"layout": "diagonal"})


def test_visual_geometry_loads_from_string():
    design = Design.from_gamma(PAPER_DESIGN_60)
    text = render_urdf(design)
    model = pin.buildModelFromXML(text)
    visual = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.VISUAL)
    assert visual.ngeoms == 1 + 12


def test_write_model_is_complete_and_refuses_overwrite(tmp_path):
    design = Design.from_gamma(PAPER_DESIGN_60, layout="tangential")
    urdf, yaml_path = write_model(design, tmp_path / "hexa.urdf")
    assert yaml_path == closures_path_for(urdf) == tmp_path / "hexa.closures.yaml"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hexa.closures.yaml", "hexa.urdf"]
    xml.dom.minidom.parse(str(urdf))
    chain = chain_from_files(urdf)
    assert chain.residual_size == 18 and len(chain.actuated_v) == 6
    from hexa_pin.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match="--force"):
        write_model(design, urdf)
    write_model(design, urdf, force=True)


def test_missing_closures_file_is_reported(tmp_path):
    (tmp_path / "x.urdf").write_text(render_urdf(Design.from_gamma(PAPER_DESIGN_60)))
    with pytest.raises(ModelFileError, match=r"x\.closures\.yaml"):
        chain_from_files(tmp_path / "x.urdf")
