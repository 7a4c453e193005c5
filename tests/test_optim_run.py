"""Run folders, checkpoints and exact resume (driver API, analytic stub evaluator)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from optim_stub import evaluate

from hexa_pin.errors import ModelFileError
from hexa_pin.optim import RunConfig, load_pareto, resume_run, start_run
from hexa_pin.optim.archive import nondominated
from hexa_pin.optim.folder import CHECKPOINT_FILE, PARETO_HEADER, RUN_FILE
from hexa_pin.optim.parallel import process_runner

BEES_SMALL = {"n_scouts": 30, "n_sites": 10, "n_recruits": 8}


def config(algorithm: str = "bees", seed: int = 5, evaluations: int = 1000) -> RunConfig:
    params = BEES_SMALL if algorithm == "bees" else {"pop_size": 40}
    return RunConfig(
        algorithm=algorithm,
        seed=seed,
        evaluations=evaluations,
        settings={},
        algorithm_params=params,
        evaluator="stub",
    )


def files(d: Path) -> tuple[bytes, bytes]:
    return (d / "pareto.csv").read_bytes(), (d / "history.csv").read_bytes()


@pytest.mark.parametrize("algorithm", ["bees", "nsga2"])
def test_resume_is_exact(tmp_path: Path, algorithm: str) -> None:
    cfg = config(algorithm)
    whole = start_run(cfg, tmp_path / "whole")
    assert whole is not None and whole.archive_size > 0
    again = start_run(cfg, tmp_path / "again")
    assert again is not None
    assert files(tmp_path / "whole") == files(tmp_path / "again")
    assert start_run(cfg, tmp_path / "cut", stop_after=2) is None
    assert json.loads((tmp_path / "cut" / RUN_FILE).read_text())["status"] == "running"
    assert resume_run(tmp_path / "cut", stop_after=1) is None  # interrupted twice
    resumed = resume_run(tmp_path / "cut")
    assert resumed is not None and resumed.resumed
    assert files(tmp_path / "whole") == files(tmp_path / "cut")
    assert resumed.evaluations == whole.evaluations


def test_pareto_csv_is_the_front(tmp_path: Path) -> None:
    start_run(config(), tmp_path)
    lines = (tmp_path / "pareto.csv").read_text().splitlines()
    assert lines[0] == ",".join(PARETO_HEADER)
    front = load_pareto(tmp_path)
    assert len(front) == len(lines) - 1
    assert np.all(np.diff(front.eta_J) >= 0.0)
    ref = evaluate(front.gammas)
    # gammas round-trip through the CSV exactly (shortest repr of each float)
    np.testing.assert_array_equal(ref.eta_J, front.eta_J)
    np.testing.assert_array_equal(ref.eta_M, front.eta_M)
    assert np.all(ref.feasible)
    F = -np.column_stack([front.eta_J, front.eta_M])
    assert len(nondominated(F)) == len(F)
    meta = json.loads((tmp_path / RUN_FILE).read_text())
    assert meta["status"] == "finished" and meta["archive_size"] == len(front)
    assert meta["config"]["seed"] == 5 and meta["algorithm_parameters"]["n_scouts"] == 30


def test_bees_archive_equals_driver_archive(tmp_path: Path) -> None:
    from hexa_pin.optim.run import load_state

    start_run(config(), tmp_path)
    state = load_state(tmp_path)
    np.testing.assert_array_equal(state.algorithm.front.get("F"), state.archive.F)


def test_refuses_existing_run_then_force(tmp_path: Path) -> None:
    start_run(config(), tmp_path)
    before = files(tmp_path)
    with pytest.raises(ModelFileError, match="holds another run"):
        start_run(config(seed=6), tmp_path)
    assert files(tmp_path) == before
    start_run(config(seed=6), tmp_path, force=True)
    assert files(tmp_path) != before


def test_refuses_corrupt_checkpoint(tmp_path: Path) -> None:
    start_run(config(), tmp_path, stop_after=1)
    ckpt = tmp_path / CHECKPOINT_FILE
    data = bytearray(ckpt.read_bytes())
    data[-10] ^= 0xFF
    ckpt.write_bytes(bytes(data))
    with pytest.raises(ModelFileError, match="corrupt"):
        resume_run(tmp_path)
    assert ckpt.read_bytes() == bytes(data)  # left as is
    ckpt.write_bytes(bytes(data[:100]))
    with pytest.raises(ModelFileError, match=r"truncated|corrupt"):
        resume_run(tmp_path)
    ckpt.write_bytes(b"not a checkpoint")
    with pytest.raises(ModelFileError, match="not a hexa-pin checkpoint"):
        resume_run(tmp_path)


def test_refuses_checkpoint_of_another_configuration(tmp_path: Path) -> None:
    start_run(config(seed=1), tmp_path / "a", stop_after=1)
    start_run(config(seed=2), tmp_path / "b", stop_after=1)
    other = (tmp_path / "b" / CHECKPOINT_FILE).read_bytes()
    (tmp_path / "a" / CHECKPOINT_FILE).write_bytes(other)
    with pytest.raises(ModelFileError, match="another configuration"):
        resume_run(tmp_path / "a")
    with pytest.raises(ModelFileError, match="differs"):
        resume_run(tmp_path / "b", expect={"seed": 3})
    with pytest.raises(ModelFileError, match="differs"):
        resume_run(tmp_path / "b", expect={"algorithm_params.n_sites": 11})
    assert (tmp_path / "a" / CHECKPOINT_FILE).read_bytes() == other


def test_load_pareto_refusals(tmp_path: Path) -> None:
    with pytest.raises(ModelFileError, match="no such folder"):
        load_pareto(tmp_path / "missing")
    (tmp_path / "REPORT.md").write_text("# not a run\n")
    with pytest.raises(ModelFileError, match="not a run folder \\(a file\\)"):
        load_pareto(tmp_path / "REPORT.md")
    (tmp_path / "REPORT.md").unlink()
    with pytest.raises(ModelFileError, match=r"holds no run \(run.json missing\)$"):
        load_pareto(tmp_path)
    start_run(config(), tmp_path / "runs" / "one")
    with pytest.raises(ModelFileError, match=r"runs below it, e\.g\. .*runs/one$"):
        load_pareto(tmp_path)
    shutil.rmtree(tmp_path / "runs")  # a run is made only in a folder of its own
    start_run(config(), tmp_path)
    p = tmp_path / "pareto.csv"
    p.write_text(p.read_text().splitlines()[0] + "\n")
    with pytest.raises(ModelFileError, match="no feasible design"):
        load_pareto(tmp_path)
    p.write_text("eta_J,eta_M\n1,2\n")
    with pytest.raises(ModelFileError, match="header"):
        load_pareto(tmp_path)
    (tmp_path / RUN_FILE).write_text("{not json")
    with pytest.raises(ModelFileError, match="unreadable"):
        load_pareto(tmp_path)


def test_processes_give_the_same_result(tmp_path: Path) -> None:
    cfg = config(evaluations=400)
    start_run(cfg, tmp_path / "one")
    with process_runner(2) as pool:
        start_run(cfg, tmp_path / "two", runner=pool)
    assert files(tmp_path / "one") == files(tmp_path / "two")


def test_dask_gives_the_same_result(tmp_path: Path) -> None:
    from dask.distributed import LocalCluster

    from hexa_pin.optim.parallel import dask_runner

    cfg = config(evaluations=300)
    start_run(cfg, tmp_path / "one")
    with (
        LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster,
        dask_runner(cluster.scheduler_address) as runner,
    ):
        start_run(cfg, tmp_path / "dask", runner=runner)
    assert files(tmp_path / "one") == files(tmp_path / "dask")
