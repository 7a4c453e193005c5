"""Full actuator torques along a straight move, checked by independent routes."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import assert_close

from hexa_pin.design import PAPER_DESIGN_60, Design
from hexa_pin.dynamics import mass_matrix
from hexa_pin.errors import InvalidInputError, UnreachablePoseError
from hexa_pin.kinematics import inverse_kinematics, jacobian
from hexa_pin.model.motion import CORNER_END, CORNER_START, straight_move_torques, trapezoid
from hexa_pin.model.pinocchio_model import assemble, build_hexa

#: Central differences in time with step H: truncation ~H² |d³/dt³| ~ 1e-8 of the scale.
H = 1e-5
FD_TOL = 1e-6


@pytest.fixture(scope="module")
def move():
    design = Design.from_gamma(PAPER_DESIGN_60)
    return design, straight_move_torques(build_hexa(design), samples=21)


def test_trapezoid_profile():
    p = trapezoid(0.2, 1.0, 10.0, 101)
    assert p.s[0] == 0.0 and p.s[-1] == pytest.approx(0.2, abs=1e-15)
    assert p.ds[0] == 0.0 and p.ds[-1] == pytest.approx(0.0, abs=1e-12)
    assert np.max(p.ds) == pytest.approx(1.0)
    assert np.all(np.diff(p.s) >= 0.0)
    short = trapezoid(0.01, 1.0, 10.0, 11)  # too short to cruise: triangular
    assert np.max(short.ds) <= np.sqrt(0.01 * 10.0) + 1e-12
    with pytest.raises(InvalidInputError, match="speed"):
        trapezoid(0.2, -1.0, 10.0, 11)


def _path(t: float, accel: float, u: np.ndarray):
    """The ramp phase: x(t) = start + ½ a t² u, ẋ = a t u."""
    return np.asarray(CORNER_START) + 0.5 * accel * t**2 * u, accel * t * u


def test_motor_motion_matches_analytic_kinematics(move):
    design, m = move
    u = np.subtract(CORNER_END, CORNER_START)
    u /= np.linalg.norm(u)
    x = np.asarray(CORNER_START) + m.profile.s[:, None] * u
    theta, _ = inverse_kinematics(design, x)
    np.testing.assert_allclose(m.theta, theta, atol=1e-12)
    rates = jacobian(design, x)[..., :3] @ u * m.profile.ds[:, None]
    assert_close(m.theta_dot, rates, 1e-12, "θ̇ vs J ẋ")
    # θ̈ in the ramp by central differences of the analytic θ̇ = J(x(t)) ẋ(t)
    k = 3
    t = m.profile.t[k]
    assert t < m.speed / m.accel
    ends = [_path(t + s * H, m.accel, u) for s in (1, -1)]
    rate = [jacobian(design, xe)[:, :3] @ ve for xe, ve in ends]
    assert_close(m.theta_ddot[k], (rate[0] - rate[1]) / (2 * H), FD_TOL, "θ̈ vs FD")


def test_constraint_dynamics_reproduces_the_motion(move):
    _, m = move
    assert m.roundtrip_max_err <= 1e-10


def test_power_balance(move):
    """τ·θ̇ = d/dt (kinetic + potential energy), energies from independent code paths."""
    design, m = move
    hexa = build_hexa(design)
    u = np.subtract(CORNER_END, CORNER_START)
    u /= np.linalg.norm(u)
    k = 3
    t = m.profile.t[k]
    energy = []
    for s in (1, -1):
        x, v = _path(t + s * H, m.accel, u)
        rate = jacobian(design, x)[:, :3] @ v
        kinetic = 0.5 * rate @ mass_matrix(design, x) @ rate
        q = assemble(hexa, x)
        potential = pin.computePotentialEnergy(hexa.model, hexa.chain.data, q)
        energy.append(kinetic + potential)
    power = m.tau[k] @ m.theta_dot[k]
    assert power == pytest.approx((energy[0] - energy[1]) / (2 * H), rel=FD_TOL)


def test_split_adds_up_and_ratios(move):
    _, m = move
    np.testing.assert_allclose(m.tau_inertial + m.tau_velocity + m.tau_gravity, m.tau,
                               atol=1e-12)
    # at rest (first sample) there is no velocity term
    assert np.max(np.abs(m.tau_velocity[0])) < 1e-12
    assert 0.0 < m.velocity_ratio and 0.0 < m.gravity_ratio
    assert m.neglected_ratio <= m.velocity_ratio + m.gravity_ratio + 1e-15


def test_gravity_scales_and_an_unreachable_move_raises():
    design = Design.from_gamma(PAPER_DESIGN_60)
    hexa = build_hexa(design)
    m0 = straight_move_torques(hexa, samples=5, gravity=(0.0, 0.0, 0.0))
    assert m0.gravity_ratio < 1e-12
    with pytest.raises(UnreachablePoseError):
        straight_move_torques(hexa, end=(0.0, 0.0, 1.5), samples=5)
