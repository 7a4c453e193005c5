"""Cycle time: the coefficients against the full inverse dynamics, the three independent
checks (replay in Pinocchio, optimality, refinement) on small grids, infeasible designs."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hexa_pin.checks import cycle as checks
from hexa_pin.cycle.task import load_task
from hexa_pin.cycle.timing import (
    cycle_time,
    path_dynamics,
    task_path,
    task_payload,
)
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.motion import motor_motion
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

TASKS = Path(__file__).resolve().parents[1] / "tools" / "tasks"
#: A, B, C come from the same inverse dynamics, linear in acceleration and quadratic in
#: velocity: they give its torque back to rounding (torques ~10 N m, 1e-15 relative).
COEFFICIENT_TOL = 1e-10
#: The replay's platform drift bound [m] over the way there at grid 40 with 8 RK4 steps per
#: interval: 1e-8 m measured (1.8e-6 m turning, 2e-8 m at the default grid,
#: tools/README.md), the integration's error grown along the open-loop chain. A torque off
#: by the payload (0.5 kg) drifts by 15 mm.
REPLAY_TOL = 1e-4
#: TOPP-RA's time at 100 intervals against the fine-grid reference: its first-order
#: discretisation error there, 0.9 % measured (refinement table, tools/README.md).
OPTIMALITY_TOL = 0.02
#: Limits may be exceeded between the grid points of 100 intervals by at most this: 0.3-0.4 %
#: measured on the shipped tasks (tools/README.md); at the grid points, rounding.
BETWEEN_TOL = 0.01
GRID_TOL = 1e-9


@pytest.fixture(scope="module")
def design() -> Design:
    return Design.from_gamma(PAPER_DESIGN_60)


@pytest.fixture(scope="module")
def task():
    return load_task(TASKS / "paper_cube.yaml")


@pytest.fixture(scope="module")
def result(design, task):
    return cycle_time(design, task, grid=100)


def test_coefficients_give_the_full_torque(design, task):
    path = task_path(task)
    rng = np.random.default_rng(23)
    s = rng.uniform(0.0, path.length, 40)
    sd, sdd = rng.uniform(0.0, 2.0, 40), rng.uniform(-30.0, 30.0, 40)
    p = path.sample(s)
    dyn = path_dynamics(design, task, p)
    v, a = p.dx * sd[:, None], p.dx * sdd[:, None] + p.ddx * (sd**2)[:, None]
    full = inverse_dynamics(design, p.x, v, a, rotations=p.rotation, gravity=task.gravity_m_s2,
                            payload=task_payload(task))
    _, _, ddth = motor_motion(design, p.x, v, a, rotations=p.rotation)
    full = full + task.motor.rotor_inertia_kg_m2 * ddth
    scale = np.max(np.abs(full))
    assert np.max(np.abs(dyn.torque(sdd, sd**2) - full)) <= COEFFICIENT_TOL * scale


def test_result_is_consistent(result, task):
    assert result.feasible and result.reason == ""
    assert result.cycle_time == pytest.approx(2 * result.move_time)
    assert result.picks_per_minute == pytest.approx(60.0 / result.cycle_time)
    assert np.all(result.peak_torque <= task.motor.peak_torque_Nm * (1 + GRID_TOL))
    assert np.all(result.peak_speed <= task.motor.max_speed_rad_s * (1 + GRID_TOL))
    assert result.segments and all(s.limit == "torque" for s in result.segments)
    assert result.sd[0] == 0.0 and result.sd[-1] == 0.0


def test_limits_hold_at_the_grid_and_between(design, task, result):
    over = checks.overshoot(design, task, result, sub=8)
    assert over.at_grid <= GRID_TOL
    assert over.between <= BETWEEN_TOL


def test_no_uniform_time_scaling_is_faster(design, task, result):
    # a fixed smooth law, as fast as the limits let it: slower than the optimum
    quintic = checks.scaling_bisection(design, task, samples=801)
    assert quintic >= result.move_time
    # TOPP's own profile, sped up: breaks a limit beyond the between-points tolerance
    assert checks.profile_speedup(design, task, result, sub=8) >= 1.0 - BETWEEN_TOL


def test_topp_matches_the_fine_grid_reference(design, task, result):
    reference = checks.reference_time(design, task, grid=4000)
    assert abs(result.move_time / reference - 1.0) <= OPTIMALITY_TOL


def test_refinement_converges(design, task):
    times = [cycle_time(design, task, grid=n).move_time for n in (25, 50, 100, 200)]
    steps = np.abs(np.diff(times))
    assert steps[-1] < steps[0]
    assert abs(times[-1] / times[-2] - 1.0) < OPTIMALITY_TOL


def test_way_back_takes_as_long(design, task):
    from hexa_pin.checks.cycle import reference_time  # the same solver either way round

    there = reference_time(design, task, grid=2000)
    back_task = replace(task, path=replace(
        task.path, waypoints_m=task.path.waypoints_m[::-1],
        orientations_deg=task.path.orientations_deg[::-1]))
    assert reference_time(design, back_task, grid=2000) == pytest.approx(there, rel=1e-3)


@pytest.mark.slow
def test_replay_in_pinocchio_follows_the_path(design, task):
    from hexa_pin.checks.cycle_replay import replay, task_model

    result = cycle_time(design, task, grid=40)
    run = replay(design, task, result, substeps=8)
    assert run.position_drift <= REPLAY_TOL
    # the same torques on a model without the payload: the check can fail
    light = replace(task, payload=replace(task.payload, mass_kg=0.0))
    wrong = replay(design, task, result, substeps=2, model=task_model(design, light))
    assert wrong.position_drift > 10 * REPLAY_TOL


def test_gravity_beyond_the_peak_is_infeasible(design, task):
    weak = replace(task, motor=replace(task.motor, peak_torque_Nm=1.0))
    r = cycle_time(design, weak, grid=20)
    assert not r.feasible and r.cycle_time == math.inf and r.picks_per_minute == 0.0
    assert "gravity alone needs" in r.reason and "peak torque 1 N m" in r.reason


def test_path_out_of_reach_is_infeasible(design, task):
    far = replace(task, path=replace(task.path, waypoints_m=tuple(
        (x + 1.0, y, z) for x, y, z in task.path.waypoints_m)))
    r = cycle_time(design, far, grid=20)
    assert not r.feasible and "unreachable" in r.reason
    assert not np.isnan(r.cycle_time)


def test_rms_limit_slows_the_cycle_uniformly(design, task, result):
    limit = 0.8 * float(np.max(result.rms_torque))
    r = cycle_time(design, replace(task, motor=replace(task.motor, rms_torque_Nm=limit)),
                   grid=100)
    assert r.feasible and r.time_scale > 1.0
    assert np.max(r.rms_torque) == pytest.approx(limit, rel=1e-9)
    assert r.cycle_time == pytest.approx(result.cycle_time * r.time_scale)
    hold = cycle_time(design, replace(task, motor=replace(task.motor, rms_torque_Nm=0.1)),
                      grid=20)
    assert not hold.feasible and "holding against gravity" in hold.reason


@pytest.mark.slow
def test_replay_follows_a_turning_path(design, task):
    """The platform turns 30° about z across the move: ω and ω̇ from the path's rotation
    vector (left Jacobian, complex step) drive Pinocchio's model along it."""
    from hexa_pin.checks.cycle_replay import replay

    turning = replace(task, path=replace(
        task.path, orientations_deg=((0, 0, 0), (0, 0, 0), (0, 0, 30), (0, 0, 30))))
    result = cycle_time(design, turning, grid=40)
    assert result.feasible
    assert replay(design, turning, result, substeps=8).position_drift <= REPLAY_TOL
