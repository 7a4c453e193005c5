import json

import numpy as np
import pytest
from tolerances import FAST_TOL, FOUR_DECIMALS_TOL

from hexa_pin.cli import main
from hexa_pin.families.hexa.design import Design
from hexa_pin.indices import IndexSettings, evaluate_gammas, global_indices, settings_for

GAMMA = "0.1912,0.1498,119.9891,0.25,0.4162"
GAMMA_VALUES = [float(v) for v in GAMMA.split(",")]
#: Design 60 (radial, minus) as `python tools/grid_convergence.py` prints it, to four
#: decimals: η_J and η_M at grid 5 and at grid 3 (the compiled kernel over mirror pairs).
GRID5_ETA_J, GRID5_ETA_M = 0.1927, 0.0465
GRID3_ETA_J, GRID3_ETA_M = "0.1875", "0.0460"
#: Half a unit of the fourth decimal: the printed figures' rounding.
PRINTED_4DP_TOL = 5e-5


def _reference_scores(settings: IndexSettings):
    """Design 60's per-pose 1/k_J, 1/k_M and margins from the numpy reference, which shares
    none of the compiled kernel that `indices` reports from."""
    ref = global_indices(Design.from_gamma(GAMMA_VALUES), settings=settings, backend="numpy")
    return ref.inv_kJ, ref.inv_kM, ref.pose_margins


def test_indices_json_of_design_60_is_the_references(capsys):
    assert main(["indices", "--gamma", GAMMA, "--layout", "radial", "--grid", "5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["grid"] == [5, 5, 5] and out["poses"] == 125
    assert abs(out["eta_J"] - GRID5_ETA_J) <= PRINTED_4DP_TOL
    assert abs(out["eta_M"] - GRID5_ETA_M) <= PRINTED_4DP_TOL
    kJ, kM, margins = _reference_scores(settings_for(Design.from_gamma(GAMMA_VALUES), grid=5))
    for key, per_pose in (("eta_J", kJ.mean()), ("min_inv_kJ", kJ.min()), ("max_inv_kJ", kJ.max()),
                          ("eta_M", kM.mean()), ("min_inv_kM", kM.min()), ("max_inv_kM", kM.max())):
        assert abs(out[key] - per_pose) <= FAST_TOL, key
    assert out["margins"].keys() == margins.keys()
    for name, m in margins.items():
        assert abs(out["margins"][name] - m.min()) <= FAST_TOL, name
    failing = {k: int((m < 0).sum()) for k, m in margins.items() if m.min() < 0}
    assert out["failing_poses"] == failing
    assert out["failing"] == ["rod_clearance", "inv_kJ", "inv_kM"] and out["feasible"] is False
    assert abs(out["theta_B_deg"] - 85.4484) < FOUR_DECIMALS_TOL


def test_failing_constraints_say_at_how_many_poses(capsys):
    # the paper's design 60 with every link pair checked: its rods 2-3 meet at every pose
    argv = ["indices", "--gamma", GAMMA, "--grid", "5"]
    assert main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    r = global_indices(Design.from_gamma(GAMMA_VALUES), settings=IndexSettings(grid=5))
    assert out["failing_poses"] == {
        k: int((r.pose_margins[k] < 0).sum()) for k in r.failing
    }
    assert out["failing_poses"]["rod_clearance"] == 125
    assert 0 < out["failing_poses"]["inv_kJ"] < 125 and out["outside_paper_ranges"] == []
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert f"FAILS at {out['failing_poses']['inv_kJ']} of 125 poses" in text
    assert "outside the paper's ranges" not in text


def test_a_design_outside_the_papers_ranges_is_scored_with_a_note(capsys):
    assert main(["indices", "--gamma", "0.25,0.12,60,0.2,0.5", "--grid", "3"]) == 0
    text = capsys.readouterr().out
    assert "note: outside the paper's ranges (eq. 65)" in text
    assert "l2=0.5 not in [0.2, 0.45] m" in text and "r_B=" not in text.split("note:")[1]


def test_indices_over_a_box_with_tilts(capsys):
    box = ((-0.02, -0.03, 0.27), (0.02, 0.03, 0.31))
    argv = ["--box=" + ",".join(str(v) for c in box for v in c), "--grid", "3", "--tilt", "5"]
    assert main(["indices", *argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["box"] == [list(c) for c in box]
    assert out["grid"] == [3, 3, 3, 9] and out["poses"] == 27 * 9  # 3 tilts per axis by default
    assert out["workspace"] == "box with tilts"
    # the same box and tilts through the numpy reference (the command runs the kernel)
    settings = IndexSettings(grid=3, box=box, max_tilt_deg=5.0, tilt_steps=3)
    ref = evaluate_gammas(np.array([GAMMA_VALUES]), settings, backend="numpy", mirror=False)
    assert abs(out["eta_J"] - ref.eta_J[0]) <= FAST_TOL
    assert abs(out["eta_M"] - ref.eta_M[0]) <= FAST_TOL


def test_indices_table(capsys):
    assert main(["indices", "--grid", "3", "--interference", "paper"]) == 0
    text = capsys.readouterr().out
    # the default design is design 60; its paper-pairs margins drop the arm pairs
    assert f"eta_J   {GRID3_ETA_J}" in text and f"eta_M   {GRID3_ETA_M}" in text
    assert "rod_clearance" in text and "arm_clearance" not in text


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["--gamma", "0.2,0.1,60"], "needs 5 comma-separated numbers"),
        (["--gamma", "0.2,0.1,sixty,0.2,0.3"], "theta_P='sixty' is not a number"),
        (["--gamma", "0.2,0.1,nan,0.2,0.3"], "theta_P=nan"),
        (["--gamma", "0.2,0.1,60,0,0.3"], "l1=0.0 m is outside [0.0001, 100]"),
        (["--gamma", "0.2,0.1,150,0.2,0.3"], "outside (0, 120] deg"),
        (["--gamma", "0.1,0.15,120,0.2,0.3"], "no theta_B"),
        (["--layout", "diagonal"], "layout='diagonal'"),
        (["--grid", "80"], "over the cap"),
        (["--grid", "0"], "must be >= 1"),
        (["--box", "-0.02,-0.02,0.28,0.02,0.02,0.32"], "attach it: --box=VALUE"),
        (["--box=0,0,0.3,0.1,0.1"], "need 6 finite comma-separated numbers"),
        (["--box=0,0,0.3,0.1,0.1,0.2"], "need finite lower <= upper"),
        (["--tilt-steps", "4"], "--tilt-steps 4 needs --tilt DEG > 0"),
        (["--tilt=-5"], "max tilt=-5.0 deg is outside [0, 90) deg"),
        (["--tilt", "5", "--tilt-steps", "1"], "tilt steps=1 must be >= 2 for a tilt of 5 deg"),
        (["--tilt", "5", "--tilt-steps", "1000"], "use at most 19 tilt steps"),
        (["--plate-thickness", "1e308"], "plate_thickness=1e+308 m is outside [0.0001, 100]"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(capsys, argv, fragment):
    assert main(["indices", *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err

