"""The closed-chain battery (`hexa_pin.verify_model`) on the Hexa's analytic model, and on
deliberately wrong models: each must fail on its own row, by name."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import hexa_pin as hp
from hexa_pin.closedchain.battery import TOLERANCES
from hexa_pin.families.hexa.battery_model import HexaBatteryModel, hexa_battery_model

POSES = 8
DESIGN = hp.Design.from_gamma(hp.PAPER_DESIGN_60)
#: What a wrong model must not disturb: the rows that do not depend on the wrong method.
ROWS = tuple(TOLERANCES)


@pytest.fixture(scope="module")
def hexa(tmp_path_factory) -> HexaBatteryModel:
    return hexa_battery_model(DESIGN, tmp_path_factory.mktemp("hexa"))


def failed(report) -> set[str]:
    return set(report.failures)


def test_the_hexa_passes_every_row(hexa):
    report = hp.verify_model(hexa, n_poses=POSES, seed=1)
    assert report.passed, report.table()
    assert {r.name for r in report.rows} == set(ROWS)
    given = {r.name: r for r in report.rows if r.status != "not run"}
    assert all(r.passed for r in given.values()), report.table()
    assert report.row("jacobian").worst_pose["index"] in range(POSES)
    assert sum(b.poses for b in report.row("mass").bins) == POSES


@dataclasses.dataclass(frozen=True)
class JacobianOffByOne(HexaBatteryModel):
    def jacobian(self, x, R):
        J = super().jacobian(x, R).copy()
        J[..., 2, 4] *= 1.0 + 1e-6
        return J


@dataclasses.dataclass(frozen=True)
class NoGravity(HexaBatteryModel):
    def inverse_dynamics(self, x, R, v, omega, a, alpha, gravity):
        return super().inverse_dynamics(x, R, v, omega, a, alpha, np.zeros(3))


@dataclasses.dataclass(frozen=True)
class OwnGravity(HexaBatteryModel):
    """Torques at the ceiling mount's gravity whatever gravity it is asked for: right at the
    URDF's one gravity, wrong as soon as gravity changes."""

    def inverse_dynamics(self, x, R, v, omega, a, alpha, gravity):
        return super().inverse_dynamics(x, R, v, omega, a, alpha, np.array([0.0, 0.0, 9.81]))


@dataclasses.dataclass(frozen=True)
class OtherBranch(HexaBatteryModel):
    def inverse_kinematics(self, x, R):
        theta, ok = hp.inverse_kinematics(self.design.replace(mode="plus"), x, R)
        assert np.all(ok)
        return theta


@dataclasses.dataclass(frozen=True)
class MotorsSwapped(HexaBatteryModel):
    def inverse_kinematics(self, x, R):
        return super().inverse_kinematics(x, R)[..., [1, 0, 2, 3, 4, 5]]


def _wrong(kind, hexa: HexaBatteryModel, **extra):
    return kind(hexa.design, hexa.urdf, hexa.closures, **extra)


def test_a_jacobian_off_by_1e_6_in_one_entry_fails_the_jacobian_row(hexa):
    report = hp.verify_model(_wrong(JacobianOffByOne, hexa), n_poses=POSES)
    assert "jacobian" in failed(report)
    # 1e-6 of one entry is that times |J_ij| / max|J| of the matrix: 7.7e-8 here
    assert report.row("jacobian").worst > 10 * TOLERANCES["jacobian"]
    assert report.row("closure").passed and report.row("mass").passed


def test_the_papers_mass_matrix_fails_the_mass_row(hexa):
    report = hp.verify_model(_wrong(HexaBatteryModel, hexa, mass_model="paper"),
                             n_poses=POSES)
    assert {"mass", "energy"} <= failed(report)
    assert report.row("jacobian").passed and report.row("inverse_dynamics").passed


def test_torques_without_gravity_fail_the_inverse_dynamics_row(hexa):
    report = hp.verify_model(_wrong(NoGravity, hexa), n_poses=POSES)
    assert "inverse_dynamics" in failed(report)
    assert report.row("mass").passed and report.row("closure").passed


def test_torques_that_ignore_the_gravity_argument_fail_the_inverse_dynamics_row(hexa):
    report = hp.verify_model(_wrong(OwnGravity, hexa), n_poses=POSES)
    assert failed(report) == {"inverse_dynamics"}, report.table()


def test_ik_on_the_other_branch_fails_the_closure_row(hexa):
    report = hp.verify_model(_wrong(OtherBranch, hexa), n_poses=POSES)
    assert "closure" in failed(report)


def test_two_motors_swapped_fail_the_closure_row(hexa):
    report = hp.verify_model(_wrong(MotorsSwapped, hexa), n_poses=POSES)
    assert "closure" in failed(report)


@dataclasses.dataclass(frozen=True)
class InexactIk(HexaBatteryModel):
    """An IK off by `offset` [rad] at every motor, as an iterative IK stopped early is."""

    offset: float = 0.0

    def inverse_kinematics(self, x, R):
        return super().inverse_kinematics(x, R) + self.offset


@pytest.mark.parametrize("offset", [1e-11, 1e-7])
def test_an_inexact_ik_is_measured_by_the_closure_row_alone(hexa, offset):
    """Pinocchio assembles at the pose, not at the IK's angles: the closure row reports how far
    the IK is off (passing below its tolerance, failing above), the other rows are unmoved."""
    report = hp.verify_model(_wrong(InexactIk, hexa, offset=offset), n_poses=POSES)
    assert report.row("closure").worst == pytest.approx(offset, rel=1e-3)
    assert failed(report) == ({"closure"} if offset > TOLERANCES["closure"] else set())
    assert report.row("mass").worst <= TOLERANCES["mass"]


@dataclasses.dataclass(frozen=True)
class IkOnly:
    """The protocol's minimum: files, frames, IK; the battery samples poses by FK."""

    urdf: Path
    closures: Path
    reference: np.ndarray
    base_frame: str = "base"
    platform_frame: str = "platform"
    dof: int = 6

    def inverse_kinematics(self, x, R):
        return hp.inverse_kinematics(DESIGN, x, R)[0]

    def reference_configuration(self):
        return self.reference


def test_a_missing_method_is_not_given_never_passed(hexa):
    model = IkOnly(hexa.urdf, hexa.closures, hexa.reference_configuration())
    report = hp.verify_model(model, n_poses=4, seed=3)
    for name in ("jacobian", "mass", "energy", "inverse_dynamics", "forward_dynamics",
                 "power_balance", "mujoco_mass", "mujoco_inverse_dynamics"):
        row = report.row(name)
        assert row.passed is None and row.status in ("not given", "not run"), row
    # the poses came from FK of random angles: IK gives them back, and agrees with
    # Pinocchio's J by finite differences
    assert report.row("closure").passed and report.row("jacobian_fd").passed
    assert report.passed


def test_given_poses_are_checked_and_the_report_is_frozen(hexa):
    x = np.array([[0.0, 0.0, 0.3], [0.02, -0.01, 0.28]])
    report = hp.verify_model(hexa, poses=(x, np.broadcast_to(np.eye(3), (2, 3, 3))))
    assert report.poses == 2 and report.passed
    with pytest.raises(dataclasses.FrozenInstanceError):
        report.poses = 3  # type: ignore[misc]
    out = report.to_dict()
    assert out["passed"] is True
    assert {"name", "worst", "tolerance", "passed", "worst_pose"} <= out["rows"][0].keys()


def test_without_mujoco_its_rows_are_not_run(hexa, monkeypatch):
    import hexa_pin.closedchain

    # as if `import mujoco` had failed: the route's module cannot be imported
    monkeypatch.delattr(hexa_pin.closedchain, "mujoco_route", raising=False)
    monkeypatch.setitem(__import__("sys").modules, "hexa_pin.closedchain.mujoco_route", None)
    report = hp.verify_model(hexa, n_poses=2)
    for name in ("mujoco_mass", "mujoco_inverse_dynamics"):
        assert report.row(name).status == "not run" and report.row(name).passed is None
    assert report.passed and report.row("mass").passed


@dataclasses.dataclass(frozen=True)
class JacobianTransposed(HexaBatteryModel):
    def jacobian(self, x, R):
        return super().jacobian(x, R)[:, :5]


@pytest.mark.parametrize("poses, word", [
    ((np.zeros((2, 2)), None), "shape"),
    ((np.full((1, 3), np.nan), np.eye(3)[None]), "finite"),
    ((np.zeros((1, 3)), np.eye(3)), "R must be"),
])
def test_bad_poses_and_shapes_are_refused_by_name(hexa, poses, word):
    with pytest.raises(hp.HexaPinError, match=word):
        hp.verify_model(hexa, poses=poses)


def test_a_method_of_the_wrong_shape_is_named(hexa):
    with pytest.raises(hp.HexaPinError, match=r"JacobianTransposed.jacobian returned shape"):
        hp.verify_model(_wrong(JacobianTransposed, hexa), n_poses=2)


@pytest.mark.parametrize("kwargs", [{"n_poses": 2.5}, {"n_poses": True}, {"seed": -1},
                                    {"seed": "1"}])
def test_counts_and_seeds_are_checked_by_name(hexa, kwargs):
    with pytest.raises(hp.HexaPinError, match=next(iter(kwargs))):
        hp.verify_model(hexa, **kwargs)
