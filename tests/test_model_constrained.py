"""The generic closed-chain algorithms on a robot that is not the Hexa.

A UR5 from example-robot-data (model file only) with its tool point pinned to a fixed point
in the world by a CONTACT_3D closure: three wrist joints actuated, the arm joints dependent.
constraintDynamics is checked against a hand-built KKT solve and against the reduced model
Sᵀ M S; the torques of `actuator_forces` against constraintDynamics; energy three ways.
"""

from __future__ import annotations

import importlib.metadata

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close

from hexa_pin.closedchain import constrained as cc
from hexa_pin.errors import ConvergenceError, ModelFileError, SingularPoseError

#: Two exact methods on a well-conditioned 6-DOF arm: rounding only (4e-16 seen; 1e-12
#: leaves room for another BLAS's summation order, not for a wrong term).
EXACT_TOL = 1e-12
#: |Jc S| for S from an LU solve of the dependent block: rounding of O(1) Jacobian entries
#: times |S| up to ~10 (1.2e-15 seen on the random blocks, 2e-17 on the UR5).
NULL_SPACE_TOL = 1e-14
#: The anchor is placed where FK puts tool0 at q0, by the same computation: the gap is zero
#: to the last bit of ~1 m coordinates (exactly 0 seen).
ANCHORED_GAP_TOL = 1e-15
#: J q̈ + J̇ q̇ [m/s²] for q̈ from a 3×3 solve of the dependent rows: rounding of O(1) terms
#: (5e-16 seen).
ACCEL_CLOSURE_TOL = 1e-12
#: Central second difference of the gap with step DRIFT_FD_STEP: truncation ~h² |d⁴gap/dt⁴|,
#: rounding ~eps/h² ~ 1e-8 (4e-7 relative seen).
DRIFT_FD_STEP = 1e-4
DRIFT_FD_TOL = 1e-5
#: computeKineticEnergy (spatial inertias times joint twists) and the sum of ½ (m v_c² +
#: ωᵀ I_c ω) over bodies are one energy two ways: rounding only (equal to the bit as seen).
ENERGY_SUM_TOL = 1e-12
#: `project` stops once every gap is below `constrained.PROJECTION_TOL` (1e-13 m); the check
#: allows ten times that, so it tests that the loop closed, not the stopping rule's value.
PROJECTED_GAP_TOL = 10 * cc.PROJECTION_TOL
ACTUATED = ("wrist_1_joint", "wrist_2_joint", "wrist_3_joint")


def example_robot_urdf(name: str) -> str:
    """A URDF shipped by example-robot-data, located through its installed files."""
    dist = importlib.metadata.distribution("example-robot-data")
    for f in dist.files or ():
        if str(f).endswith(f"_description/urdf/{name}") and "/robots/" in str(f):
            return str(dist.locate_file(f))
    # a test dependency ([test] extra): its model missing is a broken install, not a skip
    pytest.fail(f"example-robot-data installs no {name}")


@pytest.fixture(scope="module")
def ur5():
    model = pin.buildModelFromUrdf(example_robot_urdf("ur5_robot.urdf"))
    q0 = np.array([0.3, -1.0, 1.2, -0.8, 1.1, 0.4])
    data = model.createData()
    tool = model.getFrameId("tool0")
    pin.framesForwardKinematics(model, data, q0)
    where = pin.SE3(np.eye(3), data.oMf[tool].translation.copy())
    model.addFrame(pin.Frame("anchor", 0, where, pin.FrameType.OP_FRAME))
    chain = cc.closed_chain(model, [("tool0", "anchor")], ACTUATED)
    return chain, q0


def consistent_state(chain, q0, rng):
    S = cc.null_space_map(chain, q0)
    return S, S @ rng.normal(size=S.shape[1])


def test_a_singular_dependent_block_is_refused_and_a_regular_one_solved():
    rng = np.random.default_rng(4)
    Jc = rng.normal(size=(3, 5))
    independent = [1, 3]
    S = cc.null_space_from_jacobian(Jc, independent)
    assert np.max(np.abs(Jc @ S)) < NULL_SPACE_TOL and np.allclose(S[independent], np.eye(2))
    near = Jc.copy()
    near[:, 4] = near[:, 0] + near[:, 2] + 1e-15  # the dependent columns 0, 2, 4: rank 2
    with pytest.raises(SingularPoseError, match=r"dependent block is singular \(rcond"):
        cc.null_space_from_jacobian(near, independent)
    exact = Jc.copy()
    exact[:, 2] = 0.0  # exactly singular: LU stops at a zero pivot
    with pytest.raises(SingularPoseError, match=r"rcond 0 "):
        cc.null_space_from_jacobian(exact, independent)


def test_null_spaces_of_other_index_sets_share_nothing_they_should_not():
    # the index splits are worked out once per set and shared: another set must get its
    # own, and a caller writing into its S must not change the next one
    rng = np.random.default_rng(5)
    Jc = rng.normal(size=(3, 5))
    for independent in ([1, 3], [0, 4], np.array([4, 0])):
        S = cc.null_space_from_jacobian(Jc, independent)
        assert np.max(np.abs(Jc @ S)) < NULL_SPACE_TOL
        assert np.allclose(S[independent], np.eye(2))
        S[:] = np.nan
    assert np.isfinite(cc.null_space_from_jacobian(Jc, [1, 3])).all()


def test_closure_and_null_space(ur5):
    chain, q = ur5
    assert np.max(np.abs(cc.closure_residual(chain, q))) < ANCHORED_GAP_TOL
    S = cc.null_space_map(chain, q)
    assert S.shape == (6, 3)
    assert np.max(np.abs(cc.constraint_jacobian(chain, q) @ S)) < NULL_SPACE_TOL
    assert np.max(np.abs(cc.closure_jacobian(chain, q) @ S)) < NULL_SPACE_TOL
    assert np.allclose(S[chain.actuated_v], np.eye(3))


def test_constraint_dynamics_matches_kkt(ur5):
    chain, q = ur5
    rng = np.random.default_rng(1)
    _, v = consistent_state(chain, q, rng)
    tau = rng.normal(size=6)
    a = cc.constrained_accelerations(chain, q, v, tau)
    m, d = chain.model, chain.data
    M = cc.joint_space_mass(chain, q)
    b = pin.nonLinearEffects(m, d, q, v)
    J = cc.closure_jacobian(chain, q)
    gamma = cc.acceleration_drift(chain, q, v)
    kkt = np.block([[M, J.T], [J, np.zeros((3, 3))]])
    sol = np.linalg.solve(kkt, np.concatenate([tau - b, -gamma]))
    assert_close(a, sol[:6], EXACT_TOL, "constraintDynamics vs KKT")


def test_reduced_model_matches_constraint_dynamics(ur5):
    chain, q = ur5
    rng = np.random.default_rng(2)
    tau = rng.normal(size=6)
    S = cc.null_space_map(chain, q)
    a = cc.constrained_accelerations(chain, q, np.zeros(6), tau, with_gravity=False)
    reduced = np.linalg.solve(cc.reduced_mass(chain, q, S), S.T @ tau)
    assert_close(a[chain.actuated_v], reduced, EXACT_TOL, "(SᵀMS)⁻¹ Sᵀτ")
    assert_close(a, S @ reduced, EXACT_TOL, "q̈ = S u̇ at rest")


def test_actuator_forces_reproduce_the_motion(ur5):
    chain, q = ur5
    rng = np.random.default_rng(3)
    _, v = consistent_state(chain, q, rng)
    du = rng.normal(size=3)
    a = cc.consistent_acceleration(chain, q, v, du, chain.actuated_v)
    J = cc.closure_jacobian(chain, q)
    assert np.max(np.abs(J @ a + cc.acceleration_drift(chain, q, v))) < ACCEL_CLOSURE_TOL
    tau_a = cc.actuator_forces(chain, q, v, a)
    back = cc.constrained_accelerations(chain, q, v, cc.actuated_torque_vector(chain, tau_a))
    assert_close(back, a, EXACT_TOL, "constraintDynamics(τ_a)")


def test_acceleration_drift_is_the_second_derivative_of_the_gap(ur5):
    chain, q = ur5
    rng = np.random.default_rng(4)
    _, v = consistent_state(chain, q, rng)
    h = DRIFT_FD_STEP
    gap = [cc.closure_residual(chain, pin.integrate(chain.model, q, s * h * v)) for s in (-1, 0, 1)]
    second = (gap[0] - 2 * gap[1] + gap[2]) / h**2
    assert_close(second, cc.acceleration_drift(chain, q, v), DRIFT_FD_TOL, "d²gap/dt² at q̈ = 0")


def test_energy_three_ways(ur5):
    chain, q = ur5
    rng = np.random.default_rng(5)
    S, v = consistent_state(chain, q, rng)
    u = v[chain.actuated_v]
    reduced = 0.5 * u @ cc.reduced_mass(chain, q, S) @ u
    bodies = cc.kinetic_energy(chain, q, v)
    assert abs(bodies - reduced) <= EXACT_TOL * reduced
    pinocchio = pin.computeKineticEnergy(chain.model, chain.data, q, v)
    assert abs(pinocchio - bodies) <= ENERGY_SUM_TOL * bodies


def test_projection_closes_the_loop_with_actuators_locked(ur5):
    chain, q = ur5
    rng = np.random.default_rng(6)
    start = q + 0.05 * rng.normal(size=6)
    closed = cc.project(chain, start, locked_v=chain.actuated_v)
    assert np.max(np.abs(cc.closure_residual(chain, closed))) <= PROJECTED_GAP_TOL
    assert np.array_equal(closed[chain.actuated_v], start[chain.actuated_v])


def test_projection_failure_raises(ur5):
    chain, q = ur5
    start = q.copy()
    start[chain.actuated_v] += 0.5
    with pytest.raises(ConvergenceError, match="did not converge"):
        cc.project(chain, start, locked_v=chain.actuated_v, max_iter=1)


def test_unknown_names_are_model_file_errors(ur5):
    chain, _ = ur5
    with pytest.raises(ModelFileError, match="nowhere"):
        cc.closed_chain(chain.model, [("tool0", "nowhere")], ACTUATED)
    with pytest.raises(ModelFileError, match="no_joint"):
        cc.closed_chain(chain.model, [("tool0", "anchor")], ["no_joint"])
