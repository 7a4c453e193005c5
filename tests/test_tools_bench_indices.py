"""Smoke test of tools/bench_indices.py on a tiny batch (the README's figures are full runs)."""

from __future__ import annotations

import json

import pytest
from tolerances import PIN_TOL


def test_every_route_timed_and_in_agreement(tool, capsys: pytest.CaptureFixture[str]) -> None:
    bench_indices = tool("bench_indices")

    args = ["--designs", "3", "--grid", "3", "--pin-poses", "4", "--repeats", "1", "--json"]
    assert bench_indices.main(args) == 0
    out = json.loads(capsys.readouterr().out)
    for key in (
        "us_per_pose_numba",
        "us_per_workspace_pose_mirror",
        "us_per_pose_numpy",
        "us_per_pose_pinocchio",
        "us_per_pose_pinocchio_whole_job",
        "us_per_pose_two_svds_alone",
    ):
        assert out[key] > 0.0
    assert out["ms_pinocchio_model_build"] > 0.0
    # the work timed is the work asked for: 3 designs on a 3^3 grid, 4 Pinocchio poses
    assert (out["designs"], out["grid"], out["pinocchio_poses"]) == (3, 3, 4)
    # the two routes score the same poses: the benchmark times equal work
    assert out["pinocchio_vs_numba_max_abs_diff"] <= PIN_TOL
    assert out["pinocchio_whole_job_vs_numba_margins_max_abs_diff"] <= PIN_TOL
    # the SVDs timed alone are the kernel's, on the kernel's matrices
    assert out["svds_alone_vs_numba_max_abs_diff"] <= PIN_TOL
    # the table a person reads (tools/README.md) comes from the same measurement
    assert bench_indices.main(args[:-1]) == 0
    table = capsys.readouterr().out
    assert table.startswith("3 designs x 27 poses (grid 3)")
    assert "Pinocchio vs compiled, 4 poses" in table
