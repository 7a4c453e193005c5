"""Corners: no platform turns one at speed. As the blend shrinks the cycle time never falls,
an unblended corner is a stop, a blend below the smallest is refused, and the fine
phase-plane reference resolves small blends too (so it catches a TOPP grid that does not)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import hexa_pin.cycle.path as path_module
from hexa_pin.checks import cycle as checks
from hexa_pin.cli import main
from hexa_pin.cycle.task import load_task
from hexa_pin.cycle.timing import cycle_time, task_path
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

TASKS = Path(__file__).resolve().parents[1] / "tools" / "tasks"
#: Blends [m] from the standard task's down to none; each task takes those it fits.
BLENDS_M = (0.0125, 0.00375, 1e-3, 1e-4, 1e-5, 1e-6, 0.0)
#: TOPP-RA's time at the default grid against the fine-grid reference: its first-order
#: discretisation error, 0.7 % on the shipped blends, up to 1.5 % measured at small
#: blends and stops (tools/README.md); a corner turned at speed is 35 % off.
OPTIMALITY_TOL = 0.02
#: Limits at the grid points (both ends of each interval): rounding; between them: the
#: first-order scheme's excess, under 1 % measured at every blend.
GRID_TOL = 1e-9
BETWEEN_TOL = 0.01
#: The replay's platform drift bound [m], as in test_cycle.py (grid 40, 8 RK4 steps).
REPLAY_TOL = 1e-4


@pytest.fixture(scope="module")
def design() -> Design:
    return Design.from_gamma(PAPER_DESIGN_60)


def _blended(task, blend_m: float):
    return replace(task, path=replace(task.path, blend_m=blend_m))


def _corners(task) -> np.ndarray:
    """s [m] of the path's interior waypoints (its corners)."""
    return np.cumsum(task_path(task).lengths)[:-1]


@pytest.mark.parametrize("name", ["paper_cube.yaml", "standard.yaml"])
def test_cycle_time_never_falls_as_the_blend_shrinks(design, name):
    task = load_task(TASKS / name)
    blends = [b for b in BLENDS_M if b <= task.path.blend_m]
    times = [cycle_time(design, _blended(task, b)).cycle_time for b in blends]
    assert np.all(np.diff(times) >= 0.0), dict(zip(blends, times, strict=True))


@pytest.mark.parametrize("name", ["paper_cube.yaml", "standard.yaml"])
def test_an_unblended_corner_is_a_stop(design, name):
    task = _blended(load_task(TASKS / name), 0.0)
    result = cycle_time(design, task)
    corners = _corners(task)
    at = np.searchsorted(result.s, corners)
    np.testing.assert_array_equal(result.s[at], corners)  # the corners are grid points
    assert np.all(result.sd[at] == 0.0)
    over = checks.overshoot(design, task, result, sub=8)
    assert over.at_grid <= GRID_TOL and over.between <= BETWEEN_TOL


@pytest.mark.parametrize("blend_m", [1e-5, 1e-6])
def test_a_small_blend_is_turned_slowly(design, blend_m):
    """Through a blend of curvature ~1/d the platform's speed is at most ~sqrt(a d); the
    grid samples the blend, so TOPP-RA sees it and the limits hold between its points."""
    task = _blended(load_task(TASKS / "paper_cube.yaml"), blend_m)
    result = cycle_time(design, task)
    at = np.searchsorted(result.s, _corners(task))
    assert np.all(result.sd[at] < 0.1 * np.max(result.sd))
    over = checks.overshoot(design, task, result, sub=8)
    assert over.at_grid <= GRID_TOL and over.between <= BETWEEN_TOL


@pytest.mark.slow
@pytest.mark.parametrize("blend_m", [1e-4, 1e-5, 0.0])
def test_topp_matches_the_fine_reference_at_small_blends(design, blend_m):
    task = _blended(load_task(TASKS / "paper_cube.yaml"), blend_m)
    reference = checks.reference_time(design, task, grid=4000)
    result = cycle_time(design, task)
    assert abs(result.move_time / reference - 1.0) <= OPTIMALITY_TOL


def test_a_blend_below_the_smallest_is_refused(tmp_path, capsys):
    task = load_task(TASKS / "paper_cube.yaml")
    with pytest.raises(InvalidInputError, match=r"blend_m=1e-09 m .* 1e-06 m"):
        task_path(_blended(task, 1e-9))
    assert getattr(path_module, "MIN_BLEND_M", None) == 1e-6
    tiny = tmp_path / "tiny.yaml"
    tiny.write_text((TASKS / "paper_cube.yaml").read_text().replace(
        "blend_m: 0.00375", "blend_m: 1.0e-9"))
    assert main(["cycle", "--task", str(tiny)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "blend_m=1e-09 m" in err


def test_the_reference_catches_a_grid_that_skips_a_blend(design, monkeypatch):
    """A uniform grid of 100 steps 1.07 mm apart never lands in a 20 µm blend: TOPP-RA
    turns the corner at speed, and the fine reference, which samples every blend, says so."""
    from hexa_pin.cycle.path import BlendedPath

    task = _blended(load_task(TASKS / "paper_cube.yaml"), 1e-5)
    reference = checks.reference_time(design, task, grid=4000)
    monkeypatch.setattr(BlendedPath, "grid",
                        lambda self, n, *args: np.linspace(0.0, self.length, n + 1))
    blind = cycle_time(design, task)
    assert blind.move_time < (1.0 - 10 * OPTIMALITY_TOL) * reference


@pytest.mark.slow
def test_replay_in_pinocchio_stops_at_the_corners(design):
    """The planned torques, each interval's end from its own side of a stop, drive
    Pinocchio's closed chain along the path with its stops."""
    from hexa_pin.checks.cycle_replay import replay

    task = _blended(load_task(TASKS / "paper_cube.yaml"), 0.0)
    result = cycle_time(design, task, grid=40)
    assert replay(design, task, result, substeps=8).position_drift <= REPLAY_TOL
