"""The user's objectives in the optimiser: parsed and refused as data, scored by the same
engines the single-design commands use, written, resumed and plotted in the chosen ones."""

from __future__ import annotations

import io
import json
import re
import zipfile
from pathlib import Path

import numpy as np
import pytest
from helpers import TOOLS, hypervolume_2d

import hexa_pin as hp
from hexa_pin.cli import main
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa import paper
from hexa_pin.indices import IndexSettings, evaluate_gammas
from hexa_pin.optim import load_pareto
from hexa_pin.optim.config import RunConfig, make_algorithm, nsga3_partitions
from hexa_pin.optim.folder import CHECKPOINT_FILE, PARETO_FILE
from hexa_pin.optim.objectives import (
    CYCLE_FEASIBLE,
    Bound,
    ObjectiveSettings,
    evaluate_objectives,
    parse_objectives,
)
from hexa_pin.optim.run import resume_run, start_run
from hexa_pin.volume import COARSE_STEPS
from hexa_pin.volume.volumes import COARSE_REFINE_STEPS

TASK = TOOLS / "tasks" / "paper_cube.yaml"
GRID = 2  # 8 poses per design: the paper's constraints cheaply; the objectives cost the rest
SMALL = ["--grid", str(GRID), "--quiet", "--interference", "paper"]
#: pymoo's N-D hypervolume against the test's slice sweep: the same boxes summed in another
#: order (rounding of sums of a few dozen products).
HV_TOL = 1e-12


def one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("hexa-pin optimize: error:"), err
    return err


@pytest.mark.parametrize(("names", "says"), [
    ("eta_J", "two to 5"),
    ("eta_J,eta_M,volume,box_side,cylinder_radius,cycle_time", "two to 5"),
    ("eta_J,speed", "'speed' is not one of"),
    ("eta_J,volume,eta_J", "eta_J named twice"),
])
def test_bad_objectives_are_refused_naming_the_value(names: str, says: str) -> None:
    with pytest.raises(InvalidInputError, match=says):
        parse_objectives(names)


@pytest.mark.parametrize(("text", "says"), [
    ("cycle_time<0.5", "expected NAME<=VALUE"),
    ("speed<=1", "'speed' is not one of"),
    ("volume>=big", "'big' is not a number"),
    ("volume>=inf", "must be finite"),
    ("volume>=1_0", "'1_0' is not a number"),
    ("volume<=-1", "can never hold: volume is >= 0 [m^3]"),
    ("cycle_time<=0", "can never hold: cycle_time is > 0 [s]"),
    ("eta_M>=1.5", "can never hold: eta_M is >= 0 and <= 1"),
])
def test_bad_bounds_are_refused_naming_the_value(text: str, says: str) -> None:
    with pytest.raises(InvalidInputError, match=re.escape(says)):
        Bound.parse(text)


def test_a_bound_margin_is_relative_to_its_value() -> None:
    x = np.array([0.25, 0.5, 1.0])
    np.testing.assert_allclose(Bound.parse("cycle_time <= 0.5").margin(x), [0.5, 0.0, -1.0])
    np.testing.assert_allclose(Bound.parse("volume>=0.5").margin(x), [-0.5, 0.0, 1.0])
    np.testing.assert_allclose(Bound.parse("volume>=0").margin(x), x)  # |0| -> scale 1
    with np.errstate(over="raise"):  # a subnormal bound scales by 1, never overflows
        assert np.all(np.isfinite(Bound.parse("eta_J>=1e-320").margin(x)))


def test_nsga3_takes_about_100_directions() -> None:
    assert nsga3_partitions(3) == 12  # C(14, 2) = 91, C(15, 2) = 105
    assert nsga3_partitions(4) == 6  # C(9, 3) = 84, C(10, 3) = 120
    config = RunConfig(algorithm="nsga3", objectives=("eta_J", "eta_M", "volume"))
    assert len(make_algorithm(config).ref_dirs) == 91


def test_paper_objective_configs_keep_their_digest() -> None:
    """Runs from before objectives existed resume: their configuration hashes the same."""
    plain = RunConfig(evaluations=10)
    assert "objectives" not in plain.to_json() and "task" not in plain.to_json()
    assert RunConfig(evaluations=10, objectives=("eta_J", "eta_M")).digest() == plain.digest()
    assert RunConfig(evaluations=10, objectives=("eta_J", "volume")).digest() != plain.digest()


def _designs() -> np.ndarray:
    """Three designs that meet the paper's constraints on the grid-2 cube with the paper's
    pairs (from a front), design 60 (which fails 1/k_J there) and a random one."""
    rng = np.random.default_rng(3)
    return np.vstack([[0.2491, 0.1402, 118.3026, 0.2207, 0.412],
                      [0.2147, 0.1047, 117.4949, 0.2204, 0.4392],
                      [0.2504, 0.1047, 118.5942, 0.1763, 0.4094], paper.PAPER_DESIGN_60,
                      rng.uniform(paper.PAPER_LOWER, paper.PAPER_UPPER, size=(1, 5))])


def test_objective_values_are_what_the_single_design_engines_give() -> None:
    """Each column against `workspace_volume` / `cycle_time` called on its own; designs that
    fail the paper's constraints are not scored (NaN) and their bound margins are neutral."""
    settings = IndexSettings(grid=GRID, limits=hp.ConstraintLimits(interference="paper"))
    task = hp.load_task(TASK)
    spec = ObjectiveSettings(evaluate_gammas, settings, ("eta_J", "volume", "cycle_time"),
                             (Bound.parse("box_side>=0.05"),), task)
    gammas = _designs()
    got = evaluate_objectives(gammas, spec)
    base = evaluate_gammas(gammas, settings)
    np.testing.assert_array_equal(got.values[:, 0], base.eta_J)
    assert got.constraint_names == (*base.constraint_names, CYCLE_FEASIBLE, "box_side>=0.05")
    assert base.feasible.tolist() == [True, True, True, False, False]
    for i, g in enumerate(gammas):
        if not base.feasible[i]:
            assert np.isnan(got.values[i, 1:]).all() and (got.margins[i, -2:] == 0).all()
            continue
        d = hp.Design.from_gamma(g, layout="radial", mode="minus")
        w = hp.workspace_volume(d, settings, steps=COARSE_STEPS, scan=False, reachable=False,
                                refine_steps=COARSE_REFINE_STEPS)
        c = hp.cycle_time(d, task)
        assert got.values[i, 1] == w.usable_volume
        assert got.margins[i, -1] == pytest.approx((w.box_side - 0.05) / 0.05, rel=1e-12)
        assert got.margins[i, -2] == (1.0 if c.feasible else -1.0)
        assert got.values[i, 2] == c.cycle_time if c.feasible else np.isnan(got.values[i, 2])


def test_a_design_the_motors_cannot_carry_is_infeasible_never_nan_in_F() -> None:
    task = hp.load_task(TASK)
    weak = type(task)(task.path, type(task.motor)(0.01, task.motor.max_speed_rad_s),
                      task.payload, task.gravity_m_s2, "too weak")
    settings = IndexSettings(grid=GRID, limits=hp.ConstraintLimits(interference="paper"))
    spec = ObjectiveSettings(evaluate_gammas, settings, ("eta_J", "cycle_time"), (), weak)
    problem = hp.optim.HexaProblem(evaluate_objectives, spec)
    out: dict = {}
    problem._evaluate(_designs()[:1], out)
    assert np.all(np.isfinite(out["F"])) and out["G"][0, -1] > 0  # `cycle feasible` fails
    assert hp.cycle_time(hp.Design.from_gamma(_designs()[0]), weak).feasible is False


@pytest.fixture(scope="module")
def cycle_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("objectives") / "fast"
    args = ["optimize", "--objectives", "eta_J,cycle_time", "--task", str(TASK),
            "--constraint", "cycle_time<=0.2", "--evaluations", "500", *SMALL, "--out", str(out)]
    assert main(args) == 0
    return out


def test_a_cycle_time_front_is_what_hexa_pin_cycle_gives_and_nondominated(cycle_run) -> None:
    header = (cycle_run / PARETO_FILE).read_text().splitlines()[0]
    assert header.startswith("rank,eta_J,cycle_time,r_B,")
    front = load_pareto(cycle_run)
    assert front.objectives == ("eta_J", "cycle_time") and len(front) >= 2
    task = hp.load_task(TASK)
    times = np.array([hp.cycle_time(d, task).cycle_time for d in front.designs])
    np.testing.assert_array_equal(times, front.value("cycle_time"))
    assert np.all(times <= 0.2)
    eta = front.eta_J
    for i in range(len(front)):  # nobody is better in one objective and no worse in the other
        better = (eta >= eta[i]) & (times <= times[i]) & ((eta > eta[i]) | (times < times[i]))
        assert not better.any()
    meta = json.loads((cycle_run / "run.json").read_text())
    assert meta["objectives"] == ["eta_J", "cycle_time"]
    assert meta["objective_senses"] == ["max", "min"]
    ref = meta["hypervolume_reference"]
    F = np.column_stack([-eta, times])
    assert abs(meta["hypervolume"] - hypervolume_2d(F, [-ref[0], ref[1]])) <= HV_TOL


def test_the_plot_of_a_cycle_run_draws_its_objectives(cycle_run, tmp_path) -> None:
    from hexa_pin.report.plots import run_figures
    from hexa_pin.viz.figures import plotted_points

    made = dict(run_figures(cycle_run))
    assert "fig06_front" not in made  # the paper's figure is for the paper's objectives
    fig = made["front"]
    assert plotted_points(fig, "front") == len(load_pareto(cycle_run))
    assert [fig.axes[0].get_xlabel(), fig.axes[0].get_ylabel()][1] == "cycle time [s]"


def test_resuming_with_other_objectives_is_refused(cycle_run, capsys) -> None:
    assert main(["optimize", "--resume", str(cycle_run), "--objectives", "eta_J,volume"]) == 2
    assert "objectives=['eta_J', 'volume'] differs" in one_line_error(capsys)


@pytest.mark.parametrize(("args", "says"), [
    (["--objectives", "eta_J,cycle_time"], "cycle_time needs a task"),
    (["--objectives", "eta_J,speed"], "'speed' is not one of"),
    (["--constraint", "volume=>1"], "expected NAME<=VALUE"),
    (["--objectives", "eta_J,cycle_time", "--task", str(TOOLS / "tasks")], "tasks"),
    (["--task", str(TASK)], "a task is used by cycle_time only"),
    (["--constraint", "eta_J>=0.5", "--constraint", "eta_J<=0.1"], "leave no value"),
    (["--constraint", "eta_J>=0.1", "--constraint", "eta_J >= 0.1"], "given twice"),
])
def test_bad_objective_options_exit_2_in_one_line(args, says, tmp_path, capsys) -> None:
    assert main(["optimize", *args, "--evaluations", "10", *SMALL,
                 "--out", str(tmp_path / "r")]) == 2
    assert says in one_line_error(capsys)
    assert not (tmp_path / "r").exists()


def test_a_task_whose_path_is_no_path_is_refused_before_any_folder(tmp_path, capsys) -> None:
    task = tmp_path / "zero.yaml"
    task.write_text(TASK.read_text().replace("blend_m:", "blend_m: 0.5 #"))
    assert main(["optimize", "--objectives", "eta_J,cycle_time", "--task", str(task),
                 "--evaluations", "10", *SMALL, "--out", str(tmp_path / "r")]) == 2
    assert f"--task {task}: blend_m=0.5" in one_line_error(capsys)
    assert not (tmp_path / "r").exists()


def test_cycle_from_a_run_takes_the_run_s_task(cycle_run, capsys) -> None:
    assert main(["cycle", "--from", str(cycle_run), "--rank", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["cycle_time"] == load_pareto(cycle_run).value("cycle_time")[0]


def test_run_json_objectives_that_disagree_with_its_config_are_refused(cycle_run, tmp_path,
                                                                       capsys) -> None:
    import shutil

    run = tmp_path / "edited"
    shutil.copytree(cycle_run, run)
    meta = json.loads((run / "run.json").read_text())
    meta["objectives"] = ["eta_J", "volume"]
    (run / "run.json").write_text(json.dumps(meta))
    assert main(["plot", str(run), "--map-grid", "3"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "differ from its configuration's" in err


@pytest.mark.slow
def test_workers_do_not_change_a_costly_run(tmp_path) -> None:
    base = ["optimize", "--objectives", "eta_J,volume", "--evaluations", "200", *SMALL]
    assert main([*base, "--out", str(tmp_path / "one")]) == 0
    assert main([*base, "--workers", "2", "--out", str(tmp_path / "two")]) == 0
    for name in (PARETO_FILE, "history.csv"):
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes()


def _slices_hypervolume(F: np.ndarray, ref: np.ndarray) -> float:
    """3-D hypervolume (all minimised) swept along the third objective: between successive
    values, the 2-D area of the points at or below it. Shares nothing with pymoo."""
    F = F[np.all(F < ref, axis=1)]
    z = np.append(np.sort(np.unique(F[:, 2])), ref[2])
    return float(sum((z[k + 1] - z[k]) * hypervolume_2d(F[F[:, 2] <= z[k], :2], ref[:2])
                     for k in range(len(z) - 1)))


@pytest.mark.slow
def test_three_objectives_run_resume_exactly_with_an_nd_hypervolume(tmp_path) -> None:
    config = RunConfig(algorithm="nsga3", evaluations=400, seed=4,
                       settings={"grid": GRID, "limits": {"interference": "paper"}},
                       objectives=("eta_J", "eta_M", "volume"),
                       algorithm_params={"n_partitions": 6})
    whole = start_run(config, tmp_path / "whole")
    assert start_run(config, tmp_path / "cut", stop_after=2) is None
    resumed = resume_run(tmp_path / "cut")
    assert resumed is not None and whole is not None
    for name in (PARETO_FILE, "history.csv"):
        assert (tmp_path / "cut" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes()
    front = load_pareto(tmp_path / "whole")
    assert front.values.shape[1] == 3 and len(front) >= 3
    F = np.column_stack([-front.values[:, 0], -front.values[:, 1], -front.values[:, 2]])
    assert abs(whole.hypervolume - _slices_hypervolume(F, np.zeros(3))) <= HV_TOL


def test_a_format_2_checkpoint_of_the_paper_objectives_still_resumes(tmp_path) -> None:
    """A checkpoint written before objectives were chosen (eta_J and eta_M arrays) resumes
    to the same front as the checkpoint of today's format."""
    from hexa_pin.optim import folder

    config = RunConfig(evaluations=300, seed=2, settings={"grid": GRID})
    start_run(config, tmp_path / "new", stop_after=1)
    cut = tmp_path / "old"
    start_run(config, cut, stop_after=1)
    with np.load(cut / CHECKPOINT_FILE, allow_pickle=False) as npz:
        arrays = {k: npz[k] for k in npz.files}
    meta = json.loads(arrays.pop("meta").tobytes())
    values = arrays.pop("values")
    arrays["eta_J"], arrays["eta_M"] = values[:, 0].copy(), values[:, 1].copy()
    old_keys = ("X", "eta_J", "eta_M", "margins")
    meta["format"] = "hexa-pin checkpoint 2"
    meta["arrays_sha256"] = folder._arrays_digest(arrays, old_keys)
    buf = io.BytesIO()
    np.savez(buf, **arrays, meta=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8))
    (cut / CHECKPOINT_FILE).write_bytes(buf.getvalue())
    assert zipfile.is_zipfile(cut / CHECKPOINT_FILE)
    resume_run(cut)
    resume_run(tmp_path / "new")
    assert (cut / PARETO_FILE).read_bytes() == (tmp_path / "new" / PARETO_FILE).read_bytes()
