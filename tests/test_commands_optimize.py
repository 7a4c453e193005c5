"""`hexa-pin optimize` end to end with the real evaluator on a small workspace grid."""

from __future__ import annotations

import importlib.metadata
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from helpers import hypervolume_2d

from hexa_pin.cli import main
from hexa_pin.families.hexa.design import Design
from hexa_pin.indices import IndexSettings, evaluate_gammas, global_indices
from hexa_pin.optim import load_pareto
from hexa_pin.optim.archive import RUN_HV_REFERENCE, nondominated

GRID = "2"  # 8 poses per design: ~0.05 ms a design, enough to exercise every path
SMALL = ["--grid", GRID, "--quiet"]

#: global_indices (one design, θ_P through radians and back) and evaluate_gammas (a batch)
#: run the same formulas on inputs that may differ in the last bit, so they agree to
#: rounding only; η values are means of 8 numbers in [0, 1], a few ulps each.
ETA_AGREEMENT = 1e-12

#: pymoo's 2-D hypervolume and the test's sweep add the same rectangles in another order:
#: rounding of a sum of ~10 products of values below 1 (1e-16 seen).
HV_TOL = 1e-12

#: Seconds to wait for the first checkpoint of the subprocess (imports and JIT included).
FIRST_CHECKPOINT_TIMEOUT_S = 120.0

#: The run several tests share (`shared_run`), with optimize's default algorithm for this
#: budget (the tuned Bees Algorithm, 160 evaluations an iteration: 4680 in all). Checkpoints
#: come at most a twentieth of the run apart, so a run killed at its first still has nearly
#: all of its ~1 s of work to go: room for the kill to land before it finishes.
SHARED_EVALUATIONS = 4600
SHARED_ARGS = ["optimize", "--evaluations", str(SHARED_EVALUATIONS), *SMALL]


def one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("hexa-pin optimize: error:"), err
    return err


@pytest.fixture(scope="module")
def shared_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One finished run of SHARED_ARGS, the reference of every test that needs such a run
    (tests that change a run work on a copy)."""
    out = tmp_path_factory.mktemp("optimize") / "run"
    assert main([*SHARED_ARGS, "--out", str(out)]) == 0
    return out


def test_front_is_feasible_and_nondominated_when_reevaluated(shared_run: Path) -> None:
    out = shared_run
    front = load_pareto(out)
    assert len(front) >= 2 and front.layout == "radial" and front.mode == "minus"
    res = evaluate_gammas(front.gammas, IndexSettings(grid=int(GRID)))
    assert np.all(res.feasible)
    np.testing.assert_array_equal(res.eta_J, front.eta_J)
    np.testing.assert_array_equal(res.eta_M, front.eta_M)
    F = -np.column_stack([res.eta_J, res.eta_M])
    assert len(nondominated(F)) == len(F)
    # ... and from scratch, one design at a time, through the public single-design path
    settings = IndexSettings(grid=int(GRID))
    again = [global_indices(d, settings=settings) for d in front.designs]
    assert all(g.feasible for g in again)
    eta = np.array([[g.eta_J, g.eta_M] for g in again])
    np.testing.assert_allclose(eta[:, 0], front.eta_J, rtol=0, atol=ETA_AGREEMENT)
    np.testing.assert_allclose(eta[:, 1], front.eta_M, rtol=0, atol=ETA_AGREEMENT)
    assert len(nondominated(-eta)) == len(eta)
    meta = json.loads((out / "run.json").read_text())
    assert meta["config"]["settings"]["grid"] == int(GRID)
    assert meta["evaluations"] >= SHARED_EVALUATIONS and meta["wall_time_s"] > 0
    assert meta["versions"]["pymoo"] == importlib.metadata.version("pymoo")
    rows = (out / "history.csv").read_text().splitlines()
    assert rows[0] == "iteration,evaluations,archive_size,hypervolume"
    hv = [float(r.split(",")[3]) for r in rows[1:]]
    # the run's hypervolume is its front's area up to η = 0, swept here without pymoo
    area = hypervolume_2d(-np.column_stack([front.eta_J, front.eta_M]), RUN_HV_REFERENCE)
    assert abs(meta["hypervolume"] - area) <= HV_TOL * area
    assert hv == sorted(hv) and hv[-1] == meta["hypervolume"]


def test_nsga2_same_seed_same_front(tmp_path: Path) -> None:
    args = ["optimize", "--algorithm", "nsga2", "--evaluations", "1500", "--seed", "3", *SMALL]
    assert main([*args, "--out", str(tmp_path / "a")]) == 0
    assert main([*args, "--out", str(tmp_path / "b")]) == 0
    a, b = (tmp_path / name / "pareto.csv" for name in ("a", "b"))
    assert a.read_bytes() == b.read_bytes()


def test_tuned_preset_and_paper_interference(tmp_path: Path) -> None:
    from hexa_pin.optim.bees import TUNED_PARAMS

    out = tmp_path / "tuned"
    args = ["--preset", "tuned", "--interference", "paper", "--evaluations", "600"]
    assert main(["optimize", "--out", str(out), *args, *SMALL]) == 0
    meta = json.loads((out / "run.json").read_text())
    assert meta["config"]["algorithm_params"] == TUNED_PARAMS
    assert meta["config"]["settings"]["limits"]["interference"] == "paper"
    res = evaluate_gammas(load_pareto(out).gammas, IndexSettings(grid=int(GRID)))
    assert not np.all(res.feasible)  # all rod pairs checked: some of these designs collide
    assert main(["optimize", "--resume", str(out), "--preset", "tuned", "--quiet"]) == 0


def test_a_box_and_tilts_reach_the_run_its_resume_check_and_its_maps(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    from hexa_pin.indices.maps import plane_maps
    from hexa_pin.optim.folder import load_config

    out = tmp_path / "box"
    box = "--box=-0.03,-0.03,0.27,0.03,0.03,0.33"
    args = [box, "--tilt", "4", "--tilt-steps", "2", "--mass-model", "paper"]
    assert main(["optimize", "--out", str(out), *args, "--evaluations", "600", *SMALL]) == 0
    settings = load_config(out).build_settings()
    assert settings.box == ((-0.03, -0.03, 0.27), (0.03, 0.03, 0.33))
    assert (settings.max_tilt_deg, settings.tilt_steps, settings.mass_model) == (4.0, 2, "paper")
    assert settings.workspace().size == 8 * 4
    assert main(["optimize", "--resume", str(out), box, "--quiet"]) == 0  # the same box: fine
    capsys.readouterr()
    assert main(["optimize", "--resume", str(out), "--box=-0.03,-0.03,0.27,0.03,0.03,0.34",
                 "--quiet"]) == 2
    assert "settings.box" in one_line_error(capsys)
    capsys.readouterr()
    # A front design scored by `indices --from` as the run scored it: the run's own eta.
    assert main(["indices", "--from", str(out), "--rank", "1", "--json"]) == 0
    scored = json.loads(capsys.readouterr().out)
    front = load_pareto(out)
    assert scored["poses"] == 8 * 4 and scored["box"] == [list(c) for c in settings.box]
    assert abs(scored["eta_J"] - front.eta_J[0]) <= ETA_AGREEMENT
    assert abs(scored["eta_M"] - front.eta_M[0]) <= ETA_AGREEMENT
    assert main(["indices", "--from", str(out), "--rank", "1", "--tilt", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["poses"] == 8  # an option given wins
    maps = plane_maps(Design.from_gamma(front.gammas[0]), settings, n=3)
    assert np.allclose(maps.z, [0.27, 0.30, 0.33]) and np.allclose(maps.x, [-0.03, 0.0, 0.03])
    # the maps of a tilted run show what it scored: the worst of its 4 orientations per point
    assert maps.orientations == 4 and maps.summary()["max_tilt_deg"] == 4.0
    flat = plane_maps(Design.from_gamma(front.gammas[0]), replace(settings, max_tilt_deg=0.0), n=3)
    assert not np.allclose(maps.inv_kJ, flat.inv_kJ)  # 2 steps: ±4°, identity is not one
    from hexa_pin.viz.figures import map_figure

    title = map_figure(maps, "inv_kJ").get_suptitle()
    assert "worst over 4 orientations (tilts up to 4 deg)" in title


@pytest.mark.slow
def test_kill_between_iterations_then_resume(shared_run: Path, tmp_path: Path) -> None:
    cut = tmp_path / "cut"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.Popen(
        [sys.executable, "-m", "hexa_pin.cli", *SHARED_ARGS, "--out", str(cut)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + FIRST_CHECKPOINT_TIMEOUT_S
        while not (cut / "checkpoint.npz").exists():
            assert proc.poll() is None, "the run ended before its first checkpoint was seen"
            assert time.monotonic() < deadline
            time.sleep(0.005)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    meta = json.loads((cut / "run.json").read_text())
    assert meta["status"] == "running", "killed too late to test a resume"
    assert main(["optimize", "--resume", str(cut), "--quiet"]) == 0
    for name in ("pareto.csv", "history.csv"):
        assert (cut / name).read_bytes() == (shared_run / name).read_bytes()


@pytest.mark.slow
def test_workers_and_dask_match_one_process(shared_run: Path, tmp_path: Path) -> None:
    from dask.distributed import LocalCluster

    assert main([*SHARED_ARGS, "--out", str(tmp_path / "two"), "--workers", "2"]) == 0
    with LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster:
        addr = cluster.scheduler_address
        assert main([*SHARED_ARGS, "--out", str(tmp_path / "dask"), "--dask", addr]) == 0
    ref = (shared_run / "pareto.csv").read_bytes()
    assert (tmp_path / "two" / "pareto.csv").read_bytes() == ref
    assert (tmp_path / "dask" / "pareto.csv").read_bytes() == ref


def test_infeasible_space_gives_empty_front(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "none"
    bounds = ["--bounds", "l1=0.15:0.151", "--bounds", "l2=0.2:0.201"]
    assert main(["optimize", "--out", str(out), "--evaluations", "300", *bounds, *SMALL]) == 1
    err = capsys.readouterr().err
    assert "no feasible design" in err
    assert (out / "pareto.csv").read_text() == (
        "rank,eta_J,eta_M,r_B,r_P,theta_P_deg,l1,l2,theta_B_deg\n"
    )
    assert json.loads((out / "run.json").read_text())["archive_size"] == 0


def test_refusals_are_one_line(shared_run: Path, tmp_path: Path,
                               capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "run"
    shutil.copytree(shared_run, out)  # this test writes into the run
    before = (out / "pareto.csv").read_bytes()
    capsys.readouterr()
    assert main(["optimize", "--out", str(out), "--evaluations", "150", *SMALL]) == 2
    assert "holds another run" in one_line_error(capsys)
    assert (out / "pareto.csv").read_bytes() == before
    assert main(["optimize", "--resume", str(out), "--seed", "9", "--quiet"]) == 2
    assert "differs" in one_line_error(capsys)
    assert main(["optimize", "--resume", str(tmp_path / "nowhere")]) == 2
    one_line_error(capsys)
    assert main(["optimize", "--resume", str(out), "--quiet"]) == 0  # finished: nothing to do
    assert "already finished" in capsys.readouterr().err
    (out / "checkpoint.npz").write_bytes(b"garbage")
    assert main(["optimize", "--resume", str(out), "--quiet"]) == 2
    assert "not a hexa-pin checkpoint" in one_line_error(capsys)
    assert (out / "checkpoint.npz").read_bytes() == b"garbage"


@pytest.mark.parametrize(
    "bad",
    [
        ["--bounds", "l3=0.1:0.2"],
        ["--bounds", "theta_P=10:130"],
        ["--bounds", "l1=0.2:0.1"],
        ["--bounds", "l1=a:b"],
        ["--algorithm", "nsga2", "--stlim", "3"],
        ["--shrink", "1.5"],
    ],
)
def test_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture, bad: list[str]) -> None:
    assert main(["optimize", "--out", str(tmp_path / "x"), *bad, *SMALL]) == 2
    one_line_error(capsys)
    assert not (tmp_path / "x" / "run.json").exists()


def test_an_output_folder_that_cannot_be_made_is_one_line(tmp_path, capsys) -> None:
    (tmp_path / "a_file").write_text("")
    assert main(["optimize", "--out", str(tmp_path / "a_file" / "sub"), *SMALL]) == 2
    assert "cannot make the folder" in one_line_error(capsys)


def test_argparse_rejects_bad_numbers(tmp_path: Path) -> None:
    assert main(["optimize", "--out", str(tmp_path), "--evaluations", "0"]) == 2
    assert main(["optimize", "--out", str(tmp_path), "--algorithm", "cmaes"]) == 2
