"""The smaller items of the same promise: nothing silently ignored or silently odd."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from safety_util import TINY, one_line_error, tiny_run
from scipy.spatial.transform import Rotation

from hexa_pin import Design, IndexSettings, evaluate_gammas, mass_matrix
from hexa_pin.cli import main
from hexa_pin.errors import InvalidDesignError, InvalidInputError
from hexa_pin.families.hexa.kinematics import ROTATION_TOL

DESIGN = [0.2, 0.13, 100.0, 0.22, 0.38]


def test_bounds_given_twice_for_one_variable_is_refused(tmp_path, capsys) -> None:
    argv = ["optimize", "--out", str(tmp_path / "run"), "--bounds", "l1=0.15:0.2",
            "--bounds", "l1=0.16:0.3", *TINY]
    assert main(argv) == 2
    err = one_line_error(capsys, "optimize")
    assert "l1" in err and "twice" in err, err
    assert not (tmp_path / "run").exists()


def test_view_html_with_a_duration_is_refused(tmp_path, capsys) -> None:
    assert main(["view", "--html", str(tmp_path / "scene.html"), "--duration", "5"]) == 2
    assert "--duration" in one_line_error(capsys, "view")
    assert not (tmp_path / "scene.html").exists()


@pytest.mark.parametrize("column", ["eta_J", "theta_B_deg", "rank"])
def test_a_non_finite_value_in_pareto_csv_is_refused(column, tmp_path, capsys) -> None:
    run = tiny_run(tmp_path / "run")
    path = run / "pareto.csv"
    with path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    rows[0][column] = "nan"
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    capsys.readouterr()
    assert main(["indices", "--from", str(run), "--rank", "1", "--grid", "2"]) == 2
    err = one_line_error(capsys, "indices")
    assert "line 2" in err and column in err and "finite" in err, err


def test_export_urdf_warns_of_a_design_that_cannot_reach_its_workspace(tmp_path, capsys) -> None:
    assert main(["export-urdf", "-o", str(tmp_path / "h.urdf"),
                 "--gamma", "0.2,0.1,100,0.1,0.15"]) == 0  # legs far too short
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "warning" in err and "reaches 0 of the 729 poses" in err, err
    assert main(["export-urdf", "-o", str(tmp_path / "d60.urdf")]) == 0  # design 60 reaches all
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("gamma", [[True] * 5, np.ones(5, dtype=bool), [0.2, True, 100, 0.2, 0.4],
                                   ["0.2"] * 5])
def test_from_gamma_refuses_what_is_not_numbers(gamma) -> None:
    with pytest.raises(InvalidDesignError, match="numbers"):
        Design.from_gamma(gamma)


@pytest.mark.parametrize(("gammas", "settings", "needle"), [
    (np.array([["a"] * 5]), None, "must be numbers"),
    ([DESIGN], {"grid": 2}, "must be an IndexSettings, got a dict"),
    ([[True] * 5], None, "must be numbers"),
])
def test_evaluate_gammas_refuses_bad_arguments_as_hexa_pin_errors(gammas, settings,
                                                                  needle) -> None:
    with pytest.raises(InvalidInputError, match=needle):
        evaluate_gammas(gammas, settings)


@pytest.mark.parametrize("store", ["float32", "6 decimals"])
def test_mass_matrix_takes_rotations_as_real_data_stores_them(store) -> None:
    design = Design.from_gamma(DESIGN)
    exact = Rotation.from_rotvec([0.05, -0.03, 0.02]).as_matrix()
    stored = exact.astype(np.float32) if store == "float32" else np.round(exact, 6)
    assert np.abs(stored.T @ stored - np.eye(3)).max() > 1e-9  # the former tolerance
    M, M_exact = mass_matrix(design, [0, 0, 0.3], stored), mass_matrix(design, [0, 0, 0.3], exact)
    # the nearest rotation to the stored one differs from the exact one by the rounding
    rounding = float(np.abs(stored - exact).max())
    assert np.abs(M - M_exact).max() <= 100 * rounding * np.abs(M_exact).max()
    with pytest.raises(InvalidInputError, match="not a proper rotation"):
        mass_matrix(design, [0, 0, 0.3], exact + 10 * ROTATION_TOL * np.eye(3))


def test_theta_p_of_120_is_echoed_as_120(capsys) -> None:
    assert Design.from_gamma([0.2, 0.1, 120, 0.2, 0.4]).gamma[2] == 120.0
    assert main(["indices", "--gamma", "0.2,0.1,120,0.2,0.4", "--grid", "2"]) == 0
    assert "gamma=[0.2, 0.1, 120.0, 0.2, 0.4]" in capsys.readouterr().out
    # still the same radians, so the same design, to the bit
    for deg in (120.0, 100.0, 33.3, 1e-3, 119.99999999999999):
        theta = math.radians(deg)
        assert math.radians(Design(0.2, 0.1, theta, 0.2, 0.4).gamma[2]) == theta


def test_json_margins_name_their_units(capsys) -> None:
    assert main(["indices", "--grid", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc["margin_units"]) == set(doc["margins"])
    assert doc["margin_units"]["universal_joint"] == "rad"
    assert doc["margin_units"]["rod_clearance"] == "m"
    settings = IndexSettings(grid=2)
    worst = evaluate_gammas(np.array([Design.from_gamma(doc["gamma"]).gamma]), settings)
    k = settings.constraint_names.index("universal_joint")
    assert doc["margins"]["universal_joint"] == pytest.approx(worst.margins[0, k], abs=1e-12)


def test_help_says_what_happens(capsys) -> None:
    assert main(["verify", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "(default both for random designs, radial with --gamma)" in text
    assert main(["optimize", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "pareto.csv with run.json's results at the end" in text
    assert "pareto.csv, history.csv, run.json and a checkpoint after every iteration" not in text


def test_a_line_break_in_a_path_stays_on_one_line(tmp_path: Path, capsys) -> None:
    run = tmp_path / "two\nlines"
    assert main(["plot", str(run)]) == 2
    err = one_line_error(capsys, "plot")
    assert "two\\nlines" in err, err
