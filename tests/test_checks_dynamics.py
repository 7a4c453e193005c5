"""The analytic inverse dynamics against Pinocchio (rnea, constraintDynamics, the straight-move
route of checks/motion.py) and MuJoCo (mj_inverse on the exported MJCF), and verify's rows."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close, sample_poses

from hexa_pin.checks.dynamics import (
    INVERSE_DYNAMICS_TOL,
    compare_inverse_dynamics,
    random_motions,
)
from hexa_pin.checks.motion import straight_move_torques
from hexa_pin.checks.mujoco_dynamics import MUJOCO_DYNAMICS_TOL, mujoco_torques
from hexa_pin.checks.poses import sample_poses as verify_poses
from hexa_pin.checks.power import POWER_BALANCE_TOL
from hexa_pin.checks.verify import verify
from hexa_pin.families.hexa.design import Design, random_designs
from hexa_pin.families.hexa.inverse_dynamics import torque_terms
from hexa_pin.families.hexa.kinematics import inverse_kinematics
from hexa_pin.families.hexa.loads import CEILING_GRAVITY, FLOOR_GRAVITY, Payload
from hexa_pin.families.hexa.model.pinocchio_model import build_hexa
from hexa_pin.families.hexa.motion import motor_motion
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

#: Seed of every random draw here.
SEED = 5556
PAYLOAD = Payload(0.6, (-0.01, 0.02, 0.03), ((4e-4, 3e-5, 0.0), (3e-5, 5e-4, -2e-5),
                                             (0.0, -2e-5, 6e-4)))
#: The straight move's torques from Pinocchio (Sᵀ rnea, split by Sᵀ M S θ̈ and a gravity-free
#: rnea) against the analytic terms: both exact (4e-15 seen), as INVERSE_DYNAMICS_TOL says.
MOVE_TOL = INVERSE_DYNAMICS_TOL


def _designs(layout: str, count: int = 2) -> list[Design]:
    rng = np.random.default_rng(SEED)
    out: list[Design] = []
    while len(out) < count:
        mode = ("minus", "plus")[len(out) % 2]
        d = random_designs(rng, 1, layout=layout)[0].replace(mode=mode)
        if inverse_kinematics(d, [0.0, 0.0, 0.3])[1]:
            out.append(d)
    return out


@pytest.mark.slow
@pytest.mark.parametrize("layout", ["radial", "tangential"])
@pytest.mark.parametrize("payload", [None, PAYLOAD], ids=["bare", "payload"])
@pytest.mark.parametrize("gravity", [CEILING_GRAVITY, FLOOR_GRAVITY], ids=["ceiling", "floor"])
def test_pinocchio_rnea_and_constraint_dynamics(layout, payload, gravity):
    """Sᵀ rnea(q, q̇, q̈) = τ and constraintDynamics(τ) gives the commanded platform acceleration
    back, at tilts up to 10°, ω ≠ 0, random designs of both working modes."""
    rng = np.random.default_rng(SEED)
    for d in _designs(layout):
        x, R = sample_poses(d, rng, 4, tilt_deg=10.0)
        v, w, a, al = random_motions(rng, 4, 1.0, 10.0)
        e = compare_inverse_dynamics(build_hexa(d), x, v, a, R, w, al, gravity, payload)
        assert e.worst <= INVERSE_DYNAMICS_TOL, (e.torque, e.linear, e.angular)
        assert np.min(np.abs(e.tau_pinocchio).max(axis=1)) > 0.1  # torques of substance


@pytest.mark.parametrize("layout", ["radial", "tangential"])
def test_the_pinocchio_straight_move_route_is_the_analytic_path(layout):
    """checks/motion.py's torques (the reference route) term by term at its own samples."""
    d = Design.from_gamma(PAPER_DESIGN_60, layout=layout)
    for gravity in (CEILING_GRAVITY, FLOOR_GRAVITY):
        m = straight_move_torques(build_hexa(d), samples=9, gravity=gravity)
        start, end = np.array(m.start), np.array(m.end)
        u = (end - start) / np.linalg.norm(end - start)
        x = start + m.profile.s[:, None] * u
        v, a = m.profile.ds[:, None] * u, m.profile.dds[:, None] * u
        terms = torque_terms(d, x, v, a, gravity=gravity)
        _, thd, thdd = motor_motion(d, x, v, a)
        assert_close(thd, m.theta_dot, MOVE_TOL, "θ̇")
        assert_close(thdd, m.theta_ddot, MOVE_TOL, "θ̈")
        for name, ref in (("total", m.tau), ("inertial", m.tau_inertial),
                          ("velocity", m.tau_velocity), ("gravity", m.tau_gravity)):
            assert_close(getattr(terms, name), ref, MOVE_TOL, name)


@pytest.mark.parametrize("layout", ["radial", "tangential"])
def test_mujoco_inverse_dynamics_reduced_by_the_closures(layout):
    """MuJoCo's mj_inverse on the MJCF (payload as a body), reduced by the connect equalities'
    null space, gives the analytic τ; unreduced it is not the motor torques."""
    pytest.importorskip("mujoco")
    rng = np.random.default_rng(SEED)
    checked = 0
    for k, d in enumerate(_designs(layout, 3)):
        x, R = verify_poses(d, 3, rng, 10.0)  # away from singularities: MUJOCO_DYNAMICS_TOL
        if len(x) == 0:
            continue  # a design with no pose that far from them
        checked += 1
        v, w, a, al = random_motions(rng, len(x), 1.0, 10.0)
        gravity = (CEILING_GRAVITY, FLOOR_GRAVITY)[k % 2]
        r = mujoco_torques(d, x, v, a, R, w, al, gravity, PAYLOAD)
        assert r.rel_err.max() <= MUJOCO_DYNAMICS_TOL, r.rel_err
        assert r.twist_err.max() <= MUJOCO_DYNAMICS_TOL  # MuJoCo's q̇ moves the platform so
        assert r.passive.min() > 1.0  # forces left on the passive dofs: not motor torques
    assert checked >= 2


def test_verify_reports_the_dynamics_rows():
    rng = np.random.default_rng(SEED)
    designs = [_designs("radial", 1)[0], _designs("tangential", 1)[0]]
    report = verify(designs, 8, rng, orientation_deg=10.0)
    out = report.to_dict()
    assert 0.0 < out["inverse_dynamics_max_rel_err"] <= INVERSE_DYNAMICS_TOL
    assert 0.0 < out["power_balance_max_rel_err"] <= POWER_BALANCE_TOL
    assert out["tolerances"]["inverse_dynamics"] == INVERSE_DYNAMICS_TOL
    assert out["tolerances"]["power_balance"] == POWER_BALANCE_TOL
    assert report.passed
