"""Smoke test of tools/compare_optimisers.py on a tiny budget (the real runs are in tools/)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest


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
        assert 0.0 <= run["hv"] <= 1.1 * 1.1
    assert (tmp_path / "hv_vs_evaluations.png").stat().st_size > 10_000
    assert (tmp_path / "table.md").read_text() == table


def test_runs_are_cut_at_the_budget(compare) -> None:  # type: ignore[no-untyped-def]
    run = compare.one_run("bees", 1, 2400, 2)  # the Bees Algorithm overshoots to 4510
    assert len(run["F"]) == len(run["CV"]) == 2400
    assert sys.modules["compare_optimisers"] is compare
