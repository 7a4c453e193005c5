"""`hexa-pin verify` (and the design arguments it shares with export-urdf), bad input included."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import hexa_pin.commands.verify as verify_command
from hexa_pin.checks.poses import fd_jacobian, rel_err, sample_poses
from hexa_pin.checks.verify import JACOBIAN_TOL, MASS_EXACT_TOL, Tolerances
from hexa_pin.cli import main
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.kinematics import jacobian
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

GAMMA = ",".join(str(v) for v in PAPER_DESIGN_60)
#: The paper's M misses the rod spin, ~4e-6 of M on design 60 at these poses: a reported
#: error above 1e-7 is that omission measured, not a value clamped to a tolerance.
PAPER_MODEL_ERR_FLOOR = 1e-7
#: mass_paper_max_rel_err is against Pinocchio's Sᵀ M S, the test's against the exact analytic
#: M; the two references differ by at most MASS_EXACT_TOL of max|M| (3e-15 seen), so the two
#: errors by at most about twice that (2e-15 seen); other seeds' poses give 3.06e-6 to 3.32e-6.
PAPER_VS_ANALYTIC_TOL = 2 * MASS_EXACT_TOL
KEYS = {
    "poses", "jacobian_max_rel_err", "jacobian_fd_max_rel_err", "mass_exact_max_rel_err",
    "mass_paper_max_rel_err", "forward_dynamics_max_rel_err", "energy_max_rel_err",
    "closure_residual_max", "reach_max_err", "joint_angles_max_abs_err",
    "clearances_max_abs_err", "neglected_term_ratio", "passed", "tolerances",
}


def test_cli_json_for_one_design(capsys):
    code = main(["verify", "--gamma", GAMMA, "--poses", "12", "--seed", "0", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and KEYS <= out.keys()
    assert out["poses"] == 12 and out["designs"] == 1 and out["layouts"] == ["radial"]
    assert out["passed"] is True and out["failures"] == []
    assert out["tolerances"] == dataclasses.asdict(Tolerances())
    assert out["jacobian_max_rel_err"] <= JACOBIAN_TOL
    assert out["mass_exact_max_rel_err"] <= MASS_EXACT_TOL
    assert out["mass_paper_max_rel_err"] > PAPER_MODEL_ERR_FLOOR
    # the same poses (seed 0, one design: its 12 are the generator's first draws), checked
    # here without Pinocchio: the paper's M against the exact analytic one, which stands in
    # for Pinocchio's Sᵀ M S to within mass_exact_max_rel_err
    design = Design.from_gamma(PAPER_DESIGN_60)
    x, R = sample_poses(design, 12, np.random.default_rng(0), 0.0)
    exact = mass_matrix(design, x, R)
    paper = float(np.max(rel_err(mass_matrix(design, x, R, model="paper"), exact)))
    assert abs(out["mass_paper_max_rel_err"] - paper) <= PAPER_VS_ANALYTIC_TOL
    # it departs in the rods alone (spin), each group's share normalised by max|M|
    assert abs(out["departures_paper"]["rods"] - paper) <= PAPER_VS_ANALYTIC_TOL
    assert max(out["departures_paper"]["platform"], out["departures_paper"]["arms"]) <= (
        MASS_EXACT_TOL)
    # and its finite-difference Jacobian error is the one the Python API gives there
    fd = np.max(rel_err(fd_jacobian(design, x, R), jacobian(design, x, R)))
    assert out["jacobian_fd_max_rel_err"] == fd


def test_cli_random_designs_both_layouts_table(capsys):
    code = main(["verify", "--designs", "1", "--poses", "10", "--orientations", "5",
                 "--radius-sweep", "0.005,0.02"])
    out = capsys.readouterr().out
    assert code == 0
    assert "radial,tangential" in out and "PASSED" in out and "link radius 0.02 m" in out


def test_cli_exit_1_when_a_tolerance_is_exceeded(monkeypatch, capsys):
    real = verify_command.verify
    monkeypatch.setattr(verify_command, "verify",
                        lambda *a, **k: real(*a, **k, tolerances=Tolerances(energy=0.0)))
    assert main(["verify", "--gamma", GAMMA, "--poses", "3", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["passed"] is False


BAD = [
    (["--gamma", "0.2,0.15,100,0.25"], "5 comma-separated"),
    (["--gamma", "0.2,0.15,abc,0.25,0.4"], "theta_P='abc' is not a number"),
    (["--gamma", "0.2,nan,100,0.25,0.4"], "r_P=nan"),
    (["--gamma", "0.2,0.15,100,-0.25,0.4"], "l1=-0.25 m is outside [0.0001, 100]"),
    (["--gamma", "0.2,0.15,0,0.25,0.4"], "outside (0, 120]"),
    (["--gamma", "0.2,0.15,130,0.25,0.4"], "outside (0, 120]"),
    (["--gamma", "0.05,0.15,120,0.25,0.4"], "no theta_B"),
    (["--gamma", GAMMA, "--layout", "diagonal"], "layout='diagonal'"),
    (["--gamma", "0.2,0.15,100,0.25,1e308"], "l2=1e+308 m is outside [0.0001, 100]"),
    (["--gamma", GAMMA, "--density", "1e308"], "density=1e+308 kg/m^3 is outside [0.001, 100000]"),
]


@pytest.mark.parametrize(("extra", "match"), BAD)
@pytest.mark.parametrize("command", ["verify", "export-urdf"])
def test_bad_input_is_one_line_exit_2(command, extra, match, tmp_path, capsys):
    argv = [command, *extra] + (["-o", str(tmp_path / "x.urdf")] if command != "verify" else [])
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert match in err
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--speed", "0"], "speed=0.0 of the move must be a finite number > 0"),
        (["--accel", "nan"], "accel=nan of the move"),
        (["--poses", "10000000"], "poses=10000000 is outside [1, 100000]"),
        (["--designs", "600"], "1200 designs is over the cap of 1000"),
    ],
)
def test_verify_refuses_what_it_cannot_do_in_one_line(extra, match, capsys):
    assert main(["verify", *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match in err, err


def test_unreachable_design_is_exit_2(capsys):
    # arms and rods far too short for the workspace cube (z >= 0.25 m)
    assert main(["verify", "--gamma", "0.2,0.12,100,0.05,0.1", "--poses", "5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "reach" in err


def test_random_layout_must_be_known():
    from argparse import Namespace

    with pytest.raises(InvalidInputError, match="layout"):
        verify_command._designs(Namespace(gamma=None, layout="diagonal", designs=1, mode="minus",
                                          link_radius=0.01, plate_thickness=0.01,
                                          density=2700.0, run=None, rank=None),
                                np.random.default_rng(0))


def test_command_modules_load_without_pinocchio():
    """The CLI registers `verify` and `export-urdf` without importing Pinocchio (start-up)."""
    import subprocess
    import sys

    code = (
        "import sys; sys.modules['pinocchio'] = None\n"
        "import hexa_pin.checks.verify, hexa_pin.checks.motion, hexa_pin.families.hexa.model.urdf\n"
        "import hexa_pin.commands.verify, hexa_pin.commands.export_urdf\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_mujoco_rows_when_installed(capsys):
    pytest.importorskip("mujoco")
    from hexa_pin.checks.mjcf_agreement import MJCF_REL_TOL
    from hexa_pin.checks.mujoco_dynamics import MUJOCO_DYNAMICS_TOL

    assert main(["verify", "--gamma", GAMMA, "--poses", "6", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert 0 < out["mujoco_mass_max_rel_err"] <= MJCF_REL_TOL
    assert 0 < out["mujoco_inverse_dynamics_max_rel_err"] <= MUJOCO_DYNAMICS_TOL
    assert main(["verify", "--gamma", GAMMA, "--poses", "6"]) == 0
    text = capsys.readouterr().out
    assert "M exact vs MuJoCo (MJCF)" in text and "inverse dynamics (MuJoCo)" in text
    assert "pip install" not in text


def test_mujoco_rows_count_as_checks():
    pytest.importorskip("mujoco")
    from hexa_pin.checks.verify import verify

    design = Design.from_gamma(PAPER_DESIGN_60)
    strict = Tolerances(mujoco_mass=1e-30, mujoco_inverse_dynamics=1e-30)
    report = verify([design], 4, np.random.default_rng(0), tolerances=strict)
    assert not report.passed
    assert {f.split("=")[0] for f in report.failures} == {
        "mujoco_mass_max_rel_err", "mujoco_inverse_dynamics_max_rel_err"}


def test_without_mujoco_one_line_says_how_to_get_the_rows(monkeypatch, capsys):
    import hexa_pin.checks.verify as checks_verify
    from hexa_pin.checks.verify_mujoco import MUJOCO_HINT

    monkeypatch.setattr(checks_verify, "mujoco_available", lambda: False)
    assert main(["verify", "--gamma", GAMMA, "--poses", "6"]) == 0
    text = capsys.readouterr().out
    assert "MuJoCo (MJCF)" not in text and text.count(MUJOCO_HINT) == 1
    assert 'pip install "mujoco>=3.2"' in MUJOCO_HINT
    assert main(["verify", "--gamma", GAMMA, "--poses", "6", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["mujoco_mass_max_rel_err"] is None and out["passed"] is True
