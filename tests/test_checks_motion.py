"""Full actuator torques along a straight move, checked by independent routes."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close

from hexa_pin.checks.motion import CORNER_END, CORNER_START, straight_move_torques, trapezoid
from hexa_pin.closedchain import constrained as cc
from hexa_pin.errors import InvalidInputError, UnreachablePoseError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.kinematics import inverse_kinematics, jacobian
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.model.pinocchio_model import assemble, build_hexa
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

#: Central differences in time with step H: truncation ~H² |d³/dt³| ~ 1e-8 of the scale.
H = 1e-5
FD_TOL = 1e-6
#: The profile's last sample is t = T exactly (linspace's end point), so s = d - ½ a (T - t)²
#: is d to the last bit of 0.2 m (exactly, as seen).
PROFILE_END_TOL = 1e-15
#: Profile speeds [m/s] are products a t: rounding of ~1 m/s values, ~1e-16 (0 seen).
SPEED_ROUNDING_TOL = 1e-12
#: The analytic route: `straight_move_torques` gets θ from the same IK (`assemble`) and θ̇
#: from the closures' null space; both agree with the analytic ones to rounding (1e-15 seen).
ANALYTIC_MOTION_TOL = 1e-12
#: constraintDynamics(τ) must give θ̈ back: a KKT solve whose rounding grows with the
#: dependent block's condition (as for `verify.FORWARD_DYNAMICS_TOL`); 6e-15 seen.
ROUNDTRIP_TOL = 1e-10
#: Torques of up to ~8 N m: the gravity part equals Sᵀ g(q) and at rest the velocity part
#: (rnea's less the inertial one) vanishes, to rounding (9e-16 seen).
TORQUE_ROUNDING_TOL = 1e-12
#: Ratios of peaks, O(1): the triangle inequality holds up to their rounding.
RATIO_ROUNDING_TOL = 1e-15
#: With zero gravity the torques with and without it are computed alike, so the gravity
#: part is rounding relative to peak |M θ̈| (exactly 0 seen).
NO_GRAVITY_RATIO_TOL = 1e-12
#: The model's gravity comes from the URDF's ceiling mount, rpy (pi, 0, 0): sin(pi) = 1.2e-16
#: in the rotation leaves 1.2e-15 m/s^2 of 9.81 across base z.
MOUNT_ROUNDING = 1e-14  # [m/s^2]


@pytest.fixture(scope="module")
def move():
    """Design 60, its model and its corner-to-corner move, built once for the module."""
    design = Design.from_gamma(PAPER_DESIGN_60)
    hexa = build_hexa(design)
    return design, hexa, straight_move_torques(hexa, samples=21)


def test_trapezoid_profile():
    p = trapezoid(0.2, 1.0, 10.0, 101)
    assert p.s[0] == 0.0 and p.s[-1] == pytest.approx(0.2, abs=PROFILE_END_TOL)
    assert p.ds[0] == 0.0 and p.ds[-1] == pytest.approx(0.0, abs=SPEED_ROUNDING_TOL)
    assert np.max(p.ds) == 1.0  # the cruise samples hold the speed itself
    assert np.all(np.diff(p.s) >= 0.0)
    short = trapezoid(0.01, 1.0, 10.0, 11)  # too short to cruise: triangular
    assert np.max(short.ds) <= np.sqrt(0.01 * 10.0) + SPEED_ROUNDING_TOL
    with pytest.raises(InvalidInputError, match="speed"):
        trapezoid(0.2, -1.0, 10.0, 11)


def _path(t: float, accel: float, u: np.ndarray):
    """The ramp phase: x(t) = start + ½ a t² u, ẋ = a t u."""
    return np.asarray(CORNER_START) + 0.5 * accel * t**2 * u, accel * t * u


def test_motor_motion_matches_analytic_kinematics(move):
    design, _, m = move
    u = np.subtract(CORNER_END, CORNER_START)
    u /= np.linalg.norm(u)
    x = np.asarray(CORNER_START) + m.profile.s[:, None] * u
    theta, _ = inverse_kinematics(design, x)
    np.testing.assert_allclose(m.theta, theta, atol=ANALYTIC_MOTION_TOL)
    rates = jacobian(design, x)[..., :3] @ u * m.profile.ds[:, None]
    assert_close(m.theta_dot, rates, ANALYTIC_MOTION_TOL, "θ̇ vs J ẋ")
    # θ̈ in the ramp by central differences of the analytic θ̇ = J(x(t)) ẋ(t)
    k = 3
    t = m.profile.t[k]
    assert t < m.speed / m.accel
    ends = [_path(t + s * H, m.accel, u) for s in (1, -1)]
    rate = [jacobian(design, xe)[:, :3] @ ve for xe, ve in ends]
    assert_close(m.theta_ddot[k], (rate[0] - rate[1]) / (2 * H), FD_TOL, "θ̈ vs FD")


def test_constraint_dynamics_reproduces_the_motion(move):
    _, _, m = move
    assert m.roundtrip_max_err <= ROUNDTRIP_TOL


def test_power_balance(move):
    """τ·θ̇ = d/dt (kinetic + potential energy), energies from independent code paths."""
    design, hexa, m = move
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


def test_gravity_part_is_pinocchios_generalised_gravity_and_ratios(move):
    # the gravity part is what is left of rnea's torques; Pinocchio's own generalised
    # gravity, reduced to the motors by the closures' null space, must be that remainder
    _, hexa, m = move
    chain = hexa.chain
    # the move's is the model's
    np.testing.assert_allclose(m.gravity, chain.model.gravity.linear, rtol=0, atol=MOUNT_ROUNDING)
    start, end = np.array(m.start), np.array(m.end)
    u = (end - start) / np.linalg.norm(end - start)
    for k, q in enumerate(assemble(hexa, start + m.profile.s[:, None] * u)):
        g = pin.computeGeneralizedGravity(chain.model, chain.data, q)
        np.testing.assert_allclose(
            m.tau_gravity[k], cc.null_space_map(chain, q).T @ g, rtol=0, atol=TORQUE_ROUNDING_TOL
        )
    # at rest (first sample) there is no velocity term
    assert np.max(np.abs(m.tau_velocity[0])) < TORQUE_ROUNDING_TOL
    assert 0.0 < m.velocity_ratio and 0.0 < m.gravity_ratio
    assert m.neglected_ratio <= m.velocity_ratio + m.gravity_ratio + RATIO_ROUNDING_TOL


def test_gravity_scales_and_an_unreachable_move_raises(move):
    _, hexa, _ = move
    m0 = straight_move_torques(hexa, samples=5, gravity=(0.0, 0.0, 0.0))
    assert m0.gravity_ratio < NO_GRAVITY_RATIO_TOL
    with pytest.raises(UnreachablePoseError):
        straight_move_torques(hexa, end=(0.0, 0.0, 1.5), samples=5)
