"""The battery on a model that gives only the protocol's members (no `reference_configuration`,
no `sample_poses`): it finds an assembly on the model's own IK branch and samples there; and
a model's IK of another precision than float64 is named, never a bare "closure inf"."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import hexa_pin as hp
from hexa_pin.errors import ConvergenceError, InvalidInputError, UnreachablePoseError
from hexa_pin.families.delta.model import DeltaModel
from hexa_pin.families.hexa.battery_model import HexaBatteryModel, hexa_battery_model

POSES = 6
DESIGN = hp.Design.from_gamma(hp.PAPER_DESIGN_60)
GIVEN = ("jacobian", "mass_matrix", "inverse_dynamics")


class Bare:
    """Forwards the protocol's members of `model` and nothing else: the battery must find
    its own start (no `reference_configuration`) and sample its own poses (no
    `sample_poses`)."""

    def __init__(self, model, given=GIVEN):
        self._model = model
        self.urdf, self.closures = model.urdf, model.closures
        self.base_frame, self.platform_frame, self.dof = (model.base_frame,
                                                          model.platform_frame, model.dof)
        for name in given:
            setattr(self, name, getattr(model, name))

    def inverse_kinematics(self, x, R):
        return self._model.inverse_kinematics(x, R)


@pytest.fixture(scope="module")
def hexa(tmp_path_factory) -> HexaBatteryModel:
    return hexa_battery_model(DESIGN, tmp_path_factory.mktemp("hexa"))


@pytest.fixture(scope="module")
def delta(tmp_path_factory) -> DeltaModel:
    return DeltaModel.build(folder=tmp_path_factory.mktemp("delta"))


def _all_given_pass(report) -> None:
    run = [r for r in report.rows if r.passed is not None]
    assert report.passed and all(r.passed for r in run), report.table()
    for name in ("closure", "jacobian", "jacobian_fd", "mass", "energy", "inverse_dynamics",
                 "forward_dynamics", "power_balance"):
        assert report.row(name).passed, report.table()


@pytest.mark.parametrize("family", ["hexa", "delta"])
def test_a_correct_model_without_reference_or_poses_passes(family, request):
    model = request.getfixturevalue(family)
    bare = Bare(model)
    assert not hasattr(bare, "reference_configuration") and not hasattr(bare, "sample_poses")
    _all_given_pass(hp.verify_model(bare, n_poses=POSES, seed=2))


def test_the_search_is_seeded(delta):
    one, two = (hp.verify_model(Bare(delta, ()), n_poses=3, seed=5) for _ in range(2))
    assert one.to_dict() == two.to_dict()


@dataclasses.dataclass(frozen=True)
class OtherBranch(HexaBatteryModel):
    """IK on the other working mode ("plus"), J, M and τ on the design's."""

    def inverse_kinematics(self, x, R):
        theta, ok = hp.inverse_kinematics(self.design.replace(mode="plus"), x, R)
        if not np.all(ok):
            raise UnreachablePoseError("out of reach on the plus branch")
        return theta


@dataclasses.dataclass(frozen=True)
class MotorsSwapped(HexaBatteryModel):
    def inverse_kinematics(self, x, R):
        return super().inverse_kinematics(x, R)[..., [1, 0, 2, 3, 4, 5]]


def _wrong(kind, hexa):
    return Bare(kind(hexa.design, hexa.urdf, hexa.closures))


def test_ik_on_the_other_branch_still_fails_without_a_reference(hexa):
    # the battery samples on the IK's branch, where the closure holds; the model's J and M
    # are of the other branch, and say so
    report = hp.verify_model(_wrong(OtherBranch, hexa), n_poses=POSES, seed=2)
    assert {"jacobian", "jacobian_fd", "mass"} <= set(report.failures), report.table()


def test_two_motors_swapped_without_a_reference_are_named(hexa):
    # the swapped angles assemble only at poses where the swapped motors agree, and the IK
    # leaves that branch about them: nothing to sample about, and one line says what was tried
    with pytest.raises(ConvergenceError, match=r"Bare.inverse_kinematics.*tried") \
            as caught:
        hp.verify_model(_wrong(MotorsSwapped, hexa), n_poses=POSES, seed=2)
    assert "\n" not in str(caught.value) and "name_mot" in str(caught.value)


class _Listed(Bare):
    """The Delta's IK as a Python list of floats."""

    def inverse_kinematics(self, x, R):
        return np.asarray(self._model.inverse_kinematics(x, R)).tolist()


def test_an_ik_that_returns_a_list_is_checked_as_its_floats(delta):
    _all_given_pass(hp.verify_model(_Listed(delta), n_poses=3, seed=2))


@pytest.mark.parametrize("convert", [
    lambda theta: theta.astype(np.float32),
    lambda theta: list(theta.astype(np.float32)),
    lambda theta: theta.astype(np.float16),
], ids=["float32", "list of float32", "float16"])
def test_an_ik_of_single_precision_is_named_not_closure_inf(hexa, convert):
    """float32 angles are good to ~1e-7 rad: no assembly closes at them to 1e-13, which
    once gave `closure inf` and every other row "no pose assembled"."""

    @dataclasses.dataclass(frozen=True)
    class Single(HexaBatteryModel):
        def inverse_kinematics(self, x, R):
            return convert(np.asarray(super().inverse_kinematics(x, R)))

    model = Single(hexa.design, hexa.urdf, hexa.closures)
    with pytest.raises(InvalidInputError, match=r"Single.inverse_kinematics returned"
                       r" float(32|16) angles") as caught:
        hp.verify_model(model, n_poses=2, seed=2)
    assert "\n" not in str(caught.value)


def test_the_command_says_so_in_one_line(tmp_path, capsys):
    from hexa_pin.cli import main

    example = Path(__file__).resolve().parent.parent / "examples" / "hexa_model.py"
    single = tmp_path / "single.py"
    single.write_text(
        "import importlib.util\nimport numpy as np\n"
        f"spec = importlib.util.spec_from_file_location('ex', {str(example)!r})\n"
        "ex = importlib.util.module_from_spec(spec); spec.loader.exec_module(ex)\n"
        "class Single(ex.Design60):\n"
        "    def inverse_kinematics(self, x, R):\n"
        "        return super().inverse_kinematics(x, R).astype(np.float32)\n")
    assert main(["verify", "--model", f"{single}:Single", "--poses", "2"]) == 2
    err = capsys.readouterr().err
    assert "float32 angles" in err and len(err.strip().splitlines()) == 1, err


def test_the_battery_samples_near_singular_poses_too(delta):
    """A quarter of the poses the battery samples walk toward a singularity: the report's
    poorly conditioned bins are not empty, and a correct model still passes there."""
    report = hp.verify_model(Bare(delta), n_poses=80, seed=0)
    _all_given_pass(report)
    bins = report.row("mass").bins
    assert sum(b.poses for b in bins if b.label.startswith(("0.0001", "1e-05"))) >= 1, bins
