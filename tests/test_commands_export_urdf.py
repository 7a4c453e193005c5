"""`hexa-pin export-urdf ... --mjcf`: a design from a run's front, written and read back."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from helpers import write_front

from hexa_pin.checks.mjcf_agreement import MJCF_REL_TOL, mujoco_reduced, pinocchio_reduced
from hexa_pin.checks.verify import JACOBIAN_TOL, MASS_EXACT_TOL
from hexa_pin.cli import main
from hexa_pin.closedchain import constrained as cc
from hexa_pin.families.hexa.design import Design, random_designs
from hexa_pin.families.hexa.kinematics import jacobian
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.model.closures import parse_closures
from hexa_pin.families.hexa.model.mjcf import assembled_pose
from hexa_pin.families.hexa.model.pinocchio_model import (
    assemble,
    build_hexa,
    chain_from_files,
    pinocchio_jacobian_and_mass,
    platform_twist_map,
)
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

GAMMA = ",".join(str(v) for v in PAPER_DESIGN_60)
POSES = np.array([[0.0, 0.0, 0.30], [0.03, -0.02, 0.27], [-0.04, 0.04, 0.34]])


@pytest.fixture
def run_60(tmp_path: Path) -> Path:
    """A run whose front has 60 rows, the paper's design 60 at rank 60."""
    others = random_designs(np.random.default_rng(60), 59, "radial")
    return write_front(tmp_path / "paper", [d.gamma for d in others] + [PAPER_DESIGN_60])


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.linalg.norm(a - b, axis=(-2, -1)) / np.linalg.norm(b, axis=(-2, -1))))


def test_rank_60_round_trips_through_the_files(run_60: Path, tmp_path: Path) -> None:
    urdf, xml = tmp_path / "hexa_60.urdf", tmp_path / "hexa_60.xml"
    argv = ["export-urdf", "--from", str(run_60), "--rank", "60", "-o", str(urdf)]
    assert main([*argv, "--mjcf", str(xml)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "hexa_60.closures.yaml", "hexa_60.urdf", "hexa_60.xml", "paper"]
    design = Design.from_gamma(PAPER_DESIGN_60)

    # URDF + closures file -> Pinocchio: J and M as from gamma directly, and as the analytic
    hexa = dataclasses.replace(build_hexa(design), chain=chain_from_files(urdf))
    J_file, M_file = [], []
    for q in assemble(hexa, POSES):
        S = cc.null_space_map(hexa.chain, q)
        J_file.append(np.linalg.inv(platform_twist_map(hexa, q, S)))
        M_file.append(cc.reduced_mass(hexa.chain, q, S))
    J_gamma, M_gamma = pinocchio_jacobian_and_mass(design, POSES)
    assert _rel(np.array(J_file), J_gamma) <= JACOBIAN_TOL
    assert _rel(np.array(M_file), M_gamma) <= MASS_EXACT_TOL
    assert _rel(np.array(J_file), jacobian(design, POSES)) <= JACOBIAN_TOL
    assert _rel(np.array(M_file), mass_matrix(design, POSES)) <= MASS_EXACT_TOL

    # the MJCF file, read by MuJoCo and by Pinocchio's MJCF parser
    text = xml.read_text()
    for x in POSES:
        pose = assembled_pose(design, x)
        exact = mass_matrix(design, x)
        for reduced in (mujoco_reduced, pinocchio_reduced):
            assert _rel(reduced(text, pose)[0], exact) <= MJCF_REL_TOL


def test_no_overwrite_without_force(tmp_path: Path, capsys) -> None:
    urdf, xml = tmp_path / "h.urdf", tmp_path / "h.xml"
    argv = ["export-urdf", "-o", str(urdf), "--mjcf", str(xml)]
    assert main(argv) == 0
    xml.write_text("mine")
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--force" in err[0]
    assert xml.read_text() == "mine"
    assert main([*argv, "--force"]) == 0
    assert xml.read_text().startswith('<mujoco model="h">')


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--from", "RUN", "--rank", "61"], "outside the front"),
        (["--from", "NOFRONT", "--rank", "1"], "pareto.csv"),
        (["--from", "MISSING", "--rank", "1"], "no such folder"),
        (["--mjcf", "OUT/missing/h.xml"], "does not exist"),
        (["--mjcf", "OUT"], "is a folder"),
        (["--gamma", "0.1912,0.1498,119.9891,0.25,0.4162", "--from", "RUN", "--rank", "1"],
         "not both"),
        # an MJCF whose reference pose is out of reach: refused before the URDF is written
        (["--gamma", "1,0.15,120,0.25,0.4", "--mjcf", "OUT/h.xml"], "unreachable"),
        (["--mjcf", "OUT/h.urdf", "--force"], "is the same file as the -o output"),
        (["--mjcf", "OUT/h.closures.yaml"], "is the same file as the closures output"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(
    extra: list[str], needle: str, run_60: Path, tmp_path: Path, capsys
) -> None:
    out = tmp_path / "out"
    out.mkdir()
    nofront = tmp_path / "nofront"
    nofront.mkdir()
    (nofront / "run.json").write_text(json.dumps({"config": {}, "status": "running"}))
    subs = {"RUN": str(run_60), "NOFRONT": str(nofront), "MISSING": str(tmp_path / "nope"),
            "OUT": str(out)}
    extra = [subs.get(a, a) if not a.startswith("OUT/") else str(out) + a[3:] for a in extra]
    code = main(["export-urdf", "-o", str(out / "h.urdf"), *extra])
    captured = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(captured) == 1 and needle in captured[-1], captured
    assert list(out.iterdir()) == []


def test_design_options_given_with_from_take_precedence(run_60: Path, capsys) -> None:
    # a front design with another link radius scores as that design given by --gamma does
    scored = {}
    for source in (["--from", str(run_60), "--rank", "60"], ["--gamma", GAMMA]):
        assert main(["indices", *source, "--grid", "3", "--link-radius", "0.005", "--json"]) == 0
        scored[source[0]] = json.loads(capsys.readouterr().out)
    assert scored["--from"]["eta_M"] == scored["--gamma"]["eta_M"]
    assert main(["indices", "--from", str(run_60), "--rank", "60", "--grid", "3", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["eta_M"] != scored["--from"]["eta_M"]
    assert main(["indices", "--from", str(run_60), "--rank", "60", "--grid", "3",
                 "--layout", "tangential", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["layout"] == "tangential"


def test_export_urdf_writes_both_files(tmp_path, capsys):
    out = tmp_path / "hexa.urdf"
    assert main(["export-urdf", "--gamma", GAMMA, "--layout", "radial", "-o", str(out)]) == 0
    spec = parse_closures((tmp_path / "hexa.closures.yaml").read_text())
    assert spec.urdf == "hexa.urdf" and spec.design["layout"] == "radial"
    assert main(["export-urdf", "--gamma", GAMMA, "-o", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["export-urdf", "--gamma", GAMMA, "-o", str(out), "--force"]) == 0
