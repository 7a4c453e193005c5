"""Smoke test of tools/compare_optimisers.py on a tiny budget (the real runs are in tools/)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import hypervolume_2d

#: pymoo's 2-D hypervolume and the test's sweep add the same rectangles in another order:
#: rounding of a sum of products of values of order 1.
HV_TOL = 1e-12


@pytest.fixture()
def compare(tool):  # type: ignore[no-untyped-def]
    return tool("compare_optimisers")


def test_table_json_and_plot(tmp_path: Path, compare, capsys: pytest.CaptureFixture) -> None:  # type: ignore[no-untyped-def]
    args = ["--evaluations", "700", "--seeds", "2", "--grid", "2", "--jobs", "1",
            "--variants", "bees-tuned,nsga2", "--out", str(tmp_path)]
    assert compare.main(args) == 0
    table = capsys.readouterr().out
    rows = [line for line in table.splitlines() if line.startswith("| bees-tuned") or
            line.startswith("| nsga2")]
    assert len(rows) == 2
    doc = json.loads((tmp_path / "results.json").read_text())
    assert len(doc["runs"]) == 4 and doc["reference_point_normalised"] == [1.1, 1.1]
    for run in doc["runs"]:
        # fronts are judged after exactly the budget, and curves never fall
        assert run["curve"] == sorted(run["curve"])
    # one run again (runs are seeded): its hypervolume from its own evaluations, normalised
    # by the union's ideal and nadir, swept here without pymoo
    first = doc["runs"][0]
    again = compare.one_run(first["variant"], first["seed"], 700, 2)
    ok = again["CV"][:700] <= 0.0
    F = again["F"][:700][ok]
    ideal, nadir = np.array(doc["ideal_F"]), np.array(doc["nadir_F"])
    span = np.where(nadir > ideal, nadir - ideal, 1.0)  # as the tool: a flat axis kept as is
    hv = hypervolume_2d((F - ideal) / span, doc["reference_point_normalised"])
    assert abs(first["hv"] - hv) <= HV_TOL * hv
    assert (tmp_path / "hv_vs_evaluations.png").stat().st_size > 10_000
    assert (tmp_path / "table.md").read_text() == table


def test_runs_are_cut_at_the_budget(compare) -> None:  # type: ignore[no-untyped-def]
    run = compare.one_run("bees", 1, 2400, 2)  # the Bees Algorithm overshoots to 4510
    assert len(run["F"]) == len(run["CV"]) == 2400
    assert sys.modules["compare_optimisers"] is compare


@pytest.mark.slow
def test_three_objectives_compare_on_three_axes(tmp_path: Path, compare, capsys) -> None:  # type: ignore[no-untyped-def]
    args = ["--evaluations", "300", "--seeds", "1", "--grid", "2", "--jobs", "1",
            "--objectives", "eta_J,eta_M,volume", "--interference", "paper",
            "--variants", "bees-tuned,nsga3", "--out", str(tmp_path)]
    assert compare.main(args) == 0
    doc = json.loads((tmp_path / "results.json").read_text())
    assert doc["objectives"] == ["eta_J", "eta_M", "volume"]
    assert doc["reference_point_normalised"] == [1.1] * 3 and len(doc["ideal_F"]) == 3
    run = compare.one_run("nsga3", doc["seeds"][0], 300, 2, ("eta_J", "eta_M", "volume"),
                          "paper")
    assert run["F"].shape == (300, 3)
    assert 0.0 < next(r["hv"] for r in doc["runs"] if r["variant"] == "nsga3") <= 1.1 ** 3
