"""`hexa-pin cycle`'s binding limits: every grid interval whose torque reaches the peak, at
either end, is in the table, stops included (TOPP-RA holds the limit at both ends of an
interval, with the interval's s̈; at a stop the incoming tangent's coefficients)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hexa_pin.cycle.task import load_task
from hexa_pin.cycle.timing import BIND_TOL, cycle_time, path_dynamics, task_path
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

GRID = 100


@pytest.fixture(scope="module")
def design() -> Design:
    return Design.from_gamma(PAPER_DESIGN_60)


def _standard(blend: float | None):
    task = load_task("standard")
    return task if blend is None else replace(task, path=replace(task.path, blend_m=blend))


def _at_the_peak(design, task, result):
    """Per grid point, whether an interval on either side has a motor at the peak torque
    there: τ from the path's own coefficients (left of each end point: the incoming
    tangent), not from the result's torques."""
    path = task_path(task)
    s, x, u = result.s, result.sd**2, result.sdd
    start = path_dynamics(design, task, path.sample(s[:-1]))
    end = path_dynamics(design, task, path.sample(s[1:], side="left"))
    limit = task.motor.peak_torque_Nm * (1.0 - BIND_TOL)
    at = np.zeros(len(s), bool)
    at[:-1] |= np.any(np.abs(start.torque(u, x[:-1])) >= limit, axis=1)
    at[1:] |= np.any(np.abs(end.torque(u, x[1:])) >= limit, axis=1)
    return at


@pytest.mark.parametrize("blend", [None, 0.0], ids=["standard", "standard, corners stopped"])
def test_every_interval_at_the_peak_torque_is_listed(design, blend):
    task = _standard(blend)
    result = cycle_time(design, task, grid=GRID)
    assert result.feasible
    if blend == 0.0:
        assert len(task_path(task).corner_stops) == 2
    listed = np.zeros(len(result.s), bool)
    for seg in result.segments:
        if seg.limit == "torque":
            listed |= (result.s >= seg.s0) & (result.s <= seg.s1)
    missing = _at_the_peak(design, task, result) & ~listed
    assert not np.any(missing), (
        f"at the peak torque but not listed: s = {np.round(1e3 * result.s[missing], 3)} mm")
