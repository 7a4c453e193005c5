import dataclasses

import numpy as np
import pytest
from helpers import assert_close, sample_poses
from scipy.spatial.transform import Rotation

from hexa_pin import Design, forward_kinematics, inverse_kinematics, jacobian
from hexa_pin.errors import (
    ConvergenceError,
    InvalidInputError,
    SingularPoseError,
    UnreachablePoseError,
)
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state, require_regular

#: Central differences with step FD_STEP have truncation error ~ h² |θ'''| and rounding error
#: ~ eps/h; at h = 1e-6 both are ~1e-10 relative to J, so 1e-7 leaves margin without hiding
#: a wrong term (which would show at the 1e-2 level).
FD_STEP = 1e-6
FD_TOL = 1e-7
#: IK then FK returns the pose to Newton's tolerance, amplified by J's condition (< 1e3 here).
ROUND_TRIP_TOL = 1e-10
#: |P_i - U_i| - l2 [m] at the FK's pose, elbows from the given motor angles: Newton stops at
#: FK_TOL on the closures, and rounding of ~0.4 m lengths adds ulps (9e-15 seen).
LEG_LENGTH_TOL = 1e-12
#: Eq. 13's half-angle form and the code's atan2 + acos are two closed forms of one angle:
#: they differ by rounding only (6e-14 rad seen at these poses).
EQ13_TOL = 1e-12
#: The two working modes are the two roots of eq. 13, 2 acos(c/ρ) apart: over 2.4 rad at
#: these regular poses, so 1e-3 rad tells "different roots" from rounding.
MODES_APART_RAD = 1e-3
#: The serial measure falls like √(distance to the reach boundary): 0.37 at 1e-2 m below it,
#: 3.7e-7 at 1e-14 m. 1e-6 separates "vanishing" at the last sample from the first.
VANISHING_MEASURE = 1e-6


def fd_jacobian(design, pos, rot, h=FD_STEP):
    """Central differences of the IK along the six twist directions (ω in base axes)."""
    cols = []
    for k in range(6):
        step = np.zeros(6)
        step[k] = h
        dr = Rotation.from_rotvec(step[3:]).as_matrix()
        tp, _ = inverse_kinematics(design, pos + step[:3], dr @ rot)
        tm, _ = inverse_kinematics(design, pos - step[:3], dr.T @ rot)
        cols.append((tp - tm) / (2 * h))
    return np.stack(cols, axis=-1)


@pytest.mark.parametrize("tilt", [0.0, 8.0])
def test_jacobian_matches_finite_differences(designs, tilt):
    rng = np.random.default_rng(7)
    for d in designs:
        pos, rot = sample_poses(d, rng, 20, tilt)
        J = jacobian(d, pos, rot)
        Jfd = fd_jacobian(d, pos, rot)
        for k in range(len(pos)):
            assert_close(J[k], Jfd[k], FD_TOL, f"{d.layout} pose {k}")


@pytest.mark.parametrize("tilt", [0.0, 8.0])
def test_ik_then_fk_returns_the_pose(designs, tilt):
    rng = np.random.default_rng(3)
    for d in designs:
        pos, rot = sample_poses(d, rng, 20, tilt)
        theta, ok = inverse_kinematics(d, pos, rot)
        assert ok.all()
        x, R = forward_kinematics(d, theta, position0=pos + 0.003, rotation0=None)
        assert np.abs(x - pos).max() < ROUND_TRIP_TOL
        assert np.abs(R - rot).max() < ROUND_TRIP_TOL
        # and the closures hold with the motor angles FK was given (elbows from theta, not
        # from a new IK at the pose FK found)
        ct, st = np.cos(theta)[..., None], np.sin(theta)[..., None]
        elbows = d.base_points + d.l1 * (ct * d.arm_directions + st * np.array([0, 0, 1.0]))
        anchors = x[:, None, :] + np.einsum("nij,kj->nki", R, d.platform_points)
        assert np.abs(np.linalg.norm(anchors - elbows, axis=-1) - d.l2).max() < LEG_LENGTH_TOL


def test_minus_mode_is_the_minus_sign_of_eq_13(layout):
    d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38], layout=layout)
    rng = np.random.default_rng(0)
    pos, rot = sample_poses(d, rng, 30, 5.0)
    s = leg_state(d, pos, rot)
    D = s.P - d.base_points
    a = np.einsum("...k,...k", D, np.broadcast_to(d.arm_directions, D.shape))
    b = D[..., 2]
    c = (np.einsum("...k,...k", D, D) + d.l1**2 - d.l2**2) / (2 * d.l1)
    theta13 = 2 * np.arctan((b - np.sqrt(a**2 + b**2 - c**2)) / (a + c))
    wrapped = np.angle(np.exp(1j * (theta13 - s.theta)))
    assert np.abs(wrapped).max() < EQ13_TOL
    plus = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38], layout=layout, mode="plus")
    assert np.abs(leg_state(plus, pos, rot).theta - s.theta).min() > MODES_APART_RAD


def test_radial_minus_is_knee_out():
    d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38])
    s = leg_state(d, [0.0, 0.0, 0.3])
    radial_U = np.linalg.norm(s.U[:, :2], axis=1)
    assert np.all(radial_U > d.r_B)


def test_unreachable_pose_is_reported():
    d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38])
    theta, ok = inverse_kinematics(d, [[0, 0, 0.3], [0, 0, 2.0]])
    assert ok.tolist() == [True, False] and np.all(np.isfinite(theta))
    with pytest.raises(UnreachablePoseError, match=r"pose #1 at x=\[0.0, 0.0, 2.0\]"):
        jacobian(d, [[0, 0, 0.3], [0, 0, 2.0]])


def test_serial_measure_vanishes_at_the_reach_boundary():
    # at the centre the six legs are alike; raising the platform stretches every leg
    d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38])
    g = Geometry.of(d)
    lo, hi = 0.3, 0.6  # reachable, unreachable
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if leg_state(d, [0.0, 0.0, mid]).reachable else (lo, mid)
    zs = lo - np.logspace(-2, -14, 13)
    measure = leg_state(d, np.stack([0 * zs, 0 * zs, zs], -1)).serial_measure(g)
    assert np.all(np.diff(measure) < 0)
    assert measure[-1] < VANISHING_MEASURE < measure[0]


def _with(state, **changes):
    return dataclasses.replace(state, **changes)


def test_singular_states_raise_typed_errors():
    d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38])
    g = Geometry.of(d)
    x = np.array([[0.0, 0.0, 0.3], [0.01, 0.0, 0.3]])
    s = leg_state(d, x)
    require_regular(s, g, x)
    jq = s.jq.copy()
    jq[1, 4] = 0.0
    with pytest.raises(SingularPoseError, match=r"pose #1 .* serial"):
        require_regular(_with(s, jq=jq), g, x)
    JX = s.JX.copy()
    JX[0, 5] = JX[0, 4]
    with pytest.raises(SingularPoseError, match=r"pose #0 .* parallel"):
        require_regular(_with(s, JX=JX), g, x)


@pytest.mark.parametrize(
    ("rotation", "fragment"),
    [
        (np.diag([1.0, 1.0, 1.001]), "not a proper rotation"),
        (np.diag([1.0, 1.0, -1.0]), "det="),
        (np.full((3, 3), np.nan), "non-finite"),
        (np.eye(2), "shape"),
    ],
)
def test_bad_rotations(rotation, fragment):
    d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38])
    with pytest.raises(InvalidInputError, match=fragment):
        jacobian(d, [0, 0, 0.3], rotation)


def test_fk_reports_non_convergence():
    d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38])
    with pytest.raises(ConvergenceError):
        forward_kinematics(d, np.full(6, 3.0), max_iter=3)
