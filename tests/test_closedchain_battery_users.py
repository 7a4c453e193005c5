"""The closed-chain battery as a user's model meets it: zero poses, angles in [0, 2π), an
inexact IK, wide workspaces and tilts, a reference that does not close, dof-3 rotations."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexa_pin as hp
from hexa_pin.closedchain.battery import TOLERANCES
from hexa_pin.families.hexa.battery_model import HexaBatteryModel, hexa_battery_model

DESIGN = hp.Design.from_gamma(hp.PAPER_DESIGN_60)


@pytest.fixture(scope="module")
def hexa(tmp_path_factory) -> HexaBatteryModel:
    return hexa_battery_model(DESIGN, tmp_path_factory.mktemp("hexa"))


def _paper_box_poses(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    x = np.random.default_rng(seed).uniform([-0.05, -0.05, 0.25], [0.05, 0.05, 0.35], (n, 3))
    return x, np.broadcast_to(np.eye(3), (n, 3, 3)).copy()


def test_zero_poses_checked_is_never_a_pass(hexa):
    try:
        report = hp.verify_model(hexa, poses=(np.zeros((0, 3)), np.zeros((0, 3, 3))))
    except hp.HexaPinError:
        return  # refused in one line: what a user needs
    assert not report.passed, report.table()


@dataclasses.dataclass(frozen=True)
class NoPoses(HexaBatteryModel):
    """A user's `sample_poses` whose filter kept nothing (say, a workspace box in mm)."""

    def sample_poses(self, n, seed):
        return np.zeros((0, 3)), np.zeros((0, 3, 3))


def test_a_sample_poses_that_returns_nothing_is_not_a_pass(hexa):
    model = NoPoses(hexa.design, hexa.urdf, hexa.closures)
    try:
        report = hp.verify_model(model, n_poses=10)
    except hp.HexaPinError:
        return
    assert not report.passed, report.table()


@dataclasses.dataclass(frozen=True)
class ZeroToTwoPi(HexaBatteryModel):
    """The same joint angles reported in [0, 2π) (`np.mod(atan2(...), 2π)`): a revolute
    joint's angle is defined modulo 2π, and the battery's own IK error wraps it."""

    def inverse_kinematics(self, x, R):
        return np.mod(super().inverse_kinematics(x, R), 2.0 * np.pi)


def test_an_ik_reporting_angles_in_0_2pi_passes_closure(hexa):
    x, R = _paper_box_poses(10, 0)
    theta = hexa.inverse_kinematics(x, R)
    assert np.any(theta < 0) and np.any(theta > 0), "the poses must straddle angle 0"
    report = hp.verify_model(ZeroToTwoPi(hexa.design, hexa.urdf, hexa.closures), poses=(x, R))
    assert report.row("closure").passed, report.table()


class Protocol:
    """The protocol's members of `model` and nothing else (no `reference_configuration`), as
    `examples/hexa_model.py` gives them."""

    def __init__(self, model):
        self._model = model
        self.urdf, self.closures = model.urdf, model.closures
        self.base_frame, self.platform_frame, self.dof = "base", "platform", 6
        self.jacobian, self.mass_matrix = model.jacobian, model.mass_matrix

    def inverse_kinematics(self, x, R):
        return self._model.inverse_kinematics(x, R)


def _wide_poses(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Regular poses over a wider box with tilts up to 0.35 rad about each axis, kept where
    the analytic IK reaches them and J exists (the kind of set a user's `sample_poses`
    draws over a whole workspace)."""
    rng = np.random.default_rng(seed)
    xs, Rs = [], []
    while len(xs) < n:
        x = rng.uniform([-0.12, -0.12, 0.2], [0.12, 0.12, 0.42], (1, 3))
        R = Rotation.from_rotvec(rng.uniform(-0.35, 0.35, 3)).as_matrix()[None]
        if not hp.inverse_kinematics(DESIGN, x, R)[1][0]:
            continue
        try:
            hp.jacobian(DESIGN, x, R)
        except hp.HexaPinError:
            continue
        xs.append(x[0])
        Rs.append(R[0])
    return np.array(xs), np.array(Rs)


def test_a_correct_model_passes_closure_over_its_whole_workspace(hexa):
    x, R = _wide_poses(40, 0)
    report = hp.verify_model(Protocol(hexa), poses=(x, R))
    # every other row passes at every pose: each pose is reachable and regular
    assert report.row("mass").passed and report.row("jacobian").passed, report.table()
    assert report.row("closure").worst <= TOLERANCES["closure"], report.table()


@pytest.mark.parametrize(("tilt_deg", "seed"), [(45.0, 2), (60.0, 0)])
def test_hexa_verify_passes_closure_at_large_tilts(tilt_deg, seed):
    from hexa_pin.checks.verify import verify

    report = verify([DESIGN], 30, np.random.default_rng(seed), orientation_deg=tilt_deg)
    assert report.jacobian_max_rel_err <= TOLERANCES["jacobian"]
    assert report.passed, report.failures


@dataclasses.dataclass(frozen=True)
class OffByMilliradian(HexaBatteryModel):
    """An IK off by 1 mrad at every motor (an iterative IK with a loose tolerance, or a
    constant rounded in a derivation): J, M and τ are right."""

    def inverse_kinematics(self, x, R):
        return super().inverse_kinematics(x, R) + 1e-3


def test_an_ik_off_by_a_milliradian_is_measured_and_the_rest_still_checked(hexa):
    model = OffByMilliradian(hexa.design, hexa.urdf, hexa.closures)
    report = hp.verify_model(model, n_poses=5, seed=0)
    assert report.row("closure").worst == pytest.approx(1e-3, rel=1e-2), report.table()
    assert report.row("mass").passed and report.row("jacobian").passed, report.table()


@pytest.fixture(scope="module")
def delta(tmp_path_factory):
    from hexa_pin.families.delta.model import DeltaModel

    return DeltaModel.build(folder=tmp_path_factory.mktemp("delta"))


def test_rotations_given_to_a_dof_3_model_are_refused_not_dropped(delta):
    x, _ = delta.sample_poses(3, seed=0)
    tilted = np.broadcast_to(Rotation.from_rotvec([0.3, 0.0, 0.0]).as_matrix(), (3, 3, 3))
    with pytest.raises(hp.HexaPinError, match="R"):
        hp.verify_model(delta, poses=(x, tilted))


@dataclasses.dataclass(frozen=True)
class NeutralReference(HexaBatteryModel):
    """A correct model whose `reference_configuration` is the URDF's zero configuration,
    which does not close the loops (a natural first guess)."""

    def reference_configuration(self):
        import pinocchio as pin

        return pin.neutral(pin.buildModelFromUrdf(str(self.urdf)))


def test_an_unassembled_reference_configuration_is_named(hexa):
    model = NeutralReference(hexa.design, hexa.urdf, hexa.closures)
    with pytest.raises(hp.HexaPinError, match="reference_configuration"):
        hp.verify_model(model, n_poses=4)


@dataclasses.dataclass(frozen=True)
class Degrees(HexaBatteryModel):
    """The IK in degrees: no pose assembles at its angles."""

    def inverse_kinematics(self, x, R):
        return np.degrees(super().inverse_kinematics(x, R))


def test_unassembled_poses_are_not_reported_as_near_singular(hexa):
    x, R = _paper_box_poses(4, 0)
    report = hp.verify_model(Degrees(hexa.design, hexa.urdf, hexa.closures), poses=(x, R))
    assert not report.row("closure").passed
    worst_bin = report.row("closure").bins[-1]
    assert worst_bin.poses == 0, report.table()


def test_every_design_given_is_checked_or_the_pose_count_refused():
    from hexa_pin.checks.verify import verify

    designs = [DESIGN, DESIGN.replace(layout="tangential"),
               hp.Design.from_gamma([0.2999, 0.1499, 112.34, 0.1526, 0.3832])]
    try:
        report = verify(designs, 2, np.random.default_rng(0))
    except hp.HexaPinError:
        return
    assert report.designs == len(designs), (report.designs, report.poses)


@pytest.mark.slow
def test_the_default_verify_passes_for_another_seed(capsys):
    import json

    from hexa_pin.cli import main

    code = main(["verify", "--poses", "200", "--seed", "3", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0, out["failures"]


@pytest.mark.slow
def test_the_readmes_verify_keeps_the_power_balance_for_another_seed(capsys):
    import json

    from hexa_pin.cli import main

    main(["verify", "--orientations", "5", "--poses", "200", "--seed", "5", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert out["power_balance_max_rel_err"] <= TOLERANCES["power_balance"], out["failures"]
