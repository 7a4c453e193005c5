"""Smoke tests of tools/bench_dynamics.py and tools/neglected_terms.py on tiny runs."""

from __future__ import annotations

import json

import pytest

from hexa_pin.checks.dynamics import INVERSE_DYNAMICS_TOL


def test_every_route_timed_and_in_agreement(tool, capsys: pytest.CaptureFixture[str]) -> None:
    bench = tool("bench_dynamics")
    args = ["--designs", "3", "--grid", "3", "--pin-poses", "4", "--repeats", "1", "--json"]
    assert bench.main(args) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("torque_kernel", "pose_kernel", "torque_numpy", "torque_pinocchio"):
        assert out[f"us_per_pose_{key}"] > 0.0
    assert out["ratio_pinocchio_over_torque_kernel"] == pytest.approx(
        out["us_per_pose_torque_pinocchio"] / out["us_per_pose_torque_kernel"]
    )
    assert out["ratio_torque_kernel_over_pose_kernel"] == pytest.approx(
        out["us_per_pose_torque_kernel"] / out["us_per_pose_pose_kernel"]
    )
    # the kernel and Pinocchio compute the same torques at the same poses
    assert out["pinocchio_poses_regular_in_kernel"] == out["pinocchio_poses"] == 4
    assert out["torque_kernel_vs_pinocchio_max_rel_diff"] <= INVERSE_DYNAMICS_TOL
    assert bench.main(args[:-1]) == 0
    assert "target" in capsys.readouterr().out


@pytest.mark.slow
def test_neglected_terms_tool_agrees_with_pinocchio(tool, capsys) -> None:
    """tools/neglected_terms.py: the analytic figures are Pinocchio's to rounding."""
    neglected = tool("neglected_terms")
    assert neglected.main(["--samples", "5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["moves"]) == 2 * len(neglected.MOTIONS)
    assert out["analytic_vs_pinocchio_max_abs_diff"] <= INVERSE_DYNAMICS_TOL
    assert neglected.main(["--samples", "5"]) == 0
    assert "M J Ẍ (eq. 55)" in capsys.readouterr().out
