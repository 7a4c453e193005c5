"""The analytic mass matrix against kinetic energy from finite differences of FK motions.

The finite-difference route shares nothing with `hexa_pin.families.hexa.mass_matrix` but the design
data: it
moves the motors along θ(t) = θ0 + t θ̇, solves the forward kinematics at t = ±h, and
differentiates every body's position and orientation. Pinocchio's check is in
test_model_pinocchio_model.py.
"""

import numpy as np
import pytest
from helpers import assert_close, sample_poses
from scipy.spatial.transform import Rotation

from hexa_pin import forward_kinematics, inverse_kinematics
from hexa_pin.errors import InvalidInputError, UnreachablePoseError
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.mass_matrix import mass_matrix

#: Energies from central differences at steps h and 2h, Richardson-extrapolated: truncation
#: ~h⁴ ≈ 1e-14 relative, FK rounding ~1e-13 m / h ≈ 1e-9. The tolerance sits above that and
#: below the paper's missing rod-spin energy (5e-7 to 2e-5 of the total on these designs), so
#: the test tells the two models apart.
FD_H = 1e-4
ENERGY_FD_TOL = 2e-8
#: The spin gap is the difference of two M's with entries up to ~2 kg m²: rounding leaves a
#: few eps·|M| ≈ 1e-15 in its eigenvalues, which may then dip just below 0.
GAP_PSD_TOL = 1e-15
#: "Small": the rod spin is 2e-6 to 2e-4 of max|M| on these designs (measured); 1e-3 says
#: the paper's model misses a correction only, not a term of M's own size.
SPIN_GAP_SMALL = 1e-3


def _frames(design, x, R):
    s = leg_state(design, x, R)
    n = s.lam / np.linalg.norm(s.lam, axis=-1, keepdims=True)
    a = (s.U - design.base_points) / design.l1
    h = design.hinge_axes
    y_rod = np.cross(h, n)
    y_rod /= np.linalg.norm(y_rod, axis=-1, keepdims=True)
    # body-fixed frames: the arm turns about h; the rod about h and h × n (universal joint)
    arm = np.stack([a, h, np.cross(a, h)], axis=-1)
    rod = np.stack([n, y_rod, np.cross(n, y_rod)], axis=-1)
    return {"U": s.U, "P": s.P, "arm": arm, "rod": rod}


def _omega(Rp, Rm, h):
    return Rotation.from_matrix(Rp @ np.swapaxes(Rm, -1, -2)).as_rotvec() / (2 * h)


def fd_kinetic_energy(design, x, R, theta_dot, with_spin=True):
    """Kinetic energy by central differences, Richardson-extrapolated from h and 2h."""
    e1 = _fd_energy(design, x, R, theta_dot, with_spin, FD_H)
    e2 = _fd_energy(design, x, R, theta_dot, with_spin, 2 * FD_H)
    return (4 * e1 - e2) / 3


def _fd_energy(design, x, R, theta_dot, with_spin, step):
    theta, ok = inverse_kinematics(design, x, R)
    assert ok
    poses = [forward_kinematics(design, theta + s * step * theta_dot, x, R) for s in (1, -1)]
    (xp, Rp), (xm, Rm) = poses
    fp, fm = _frames(design, xp, Rp), _frames(design, xm, Rm)
    ke = 0.5 * design.platform_mass * np.sum(((xp - xm) / (2 * step)) ** 2)
    w = _omega(Rp, Rm, step)
    ke += 0.5 * w @ (R @ design.platform_inertia @ R.T) @ w
    for body, length, ends in (("arm", design.l1, None), ("rod", design.l2, "UP")):
        it, ia = design.cylinder_inertia(length)
        m = design.density * np.pi * design.link_radius**2 * length
        if ends is None:
            cp = (design.base_points + fp["U"]) / 2
            cm = (design.base_points + fm["U"]) / 2
        else:
            cp, cm = (fp["U"] + fp["P"]) / 2, (fm["U"] + fm["P"]) / 2
        v = (cp - cm) / (2 * step)
        w = _omega(fp[body], fm[body], step)
        axis = 0.5 * (fp[body][..., 0] + fm[body][..., 0])
        axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
        spin = np.sum(w * axis, axis=-1)
        w_perp2 = np.sum(w * w, axis=-1) - spin**2
        ke += 0.5 * m * np.sum(v * v) + 0.5 * it * np.sum(w_perp2)
        if body == "arm" or with_spin:
            ke += 0.5 * ia * np.sum(spin**2)
    return ke


@pytest.mark.parametrize("tilt", [0.0, 6.0])
def test_mass_matrix_equals_finite_difference_energy(designs, tilt):
    rng = np.random.default_rng(11)
    for d in designs[:3]:
        pos, rot = sample_poses(d, rng, 3, tilt)
        M = mass_matrix(d, pos, rot)
        Mp = mass_matrix(d, pos, rot, model="paper")
        for k in range(len(pos)):
            for _ in range(3):
                qd = rng.normal(size=6)
                exact = fd_kinetic_energy(d, pos[k], rot[k], qd)
                paper = fd_kinetic_energy(d, pos[k], rot[k], qd, with_spin=False)
                assert_close(0.5 * qd @ M[k] @ qd, exact, ENERGY_FD_TOL, "exact model")
                assert_close(0.5 * qd @ Mp[k] @ qd, paper, ENERGY_FD_TOL, "paper model")


def test_mass_matrix_is_symmetric_positive_definite(designs):
    rng = np.random.default_rng(5)
    for d in designs:
        pos, rot = sample_poses(d, rng, 50, 5.0)
        for model in ("exact", "paper"):
            M = mass_matrix(d, pos, rot, model=model)
            assert np.array_equal(M, np.swapaxes(M, -1, -2))
            assert np.linalg.eigvalsh(M).min() > 0


def test_paper_model_misses_only_a_small_positive_term(designs):
    rng = np.random.default_rng(2)
    for d in designs:
        pos, rot = sample_poses(d, rng, 20, 5.0)
        gap = mass_matrix(d, pos, rot) - mass_matrix(d, pos, rot, model="paper")
        # the rod spin energy is a sum of squares: the gap is positive semi-definite
        assert np.linalg.eigvalsh(gap).min() > -GAP_PSD_TOL
        assert 0 < np.abs(gap).max() < SPIN_GAP_SMALL * np.abs(mass_matrix(d, pos, rot)).max()


def test_spin_term_grows_with_link_radius_squared():
    from hexa_pin import Design

    gaps = []
    for r in (0.005, 0.01, 0.02):
        d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38], link_radius=r)
        x = np.array([0.02, -0.01, 0.3])
        M, Mp = mass_matrix(d, x), mass_matrix(d, x, model="paper")
        gaps.append(np.abs(M - Mp).max() / np.abs(M).max())
    ratios = np.array(gaps[1:]) / np.array(gaps[:-1])
    # the axial inertia m r²/2 of a rod of mass ∝ r² goes as r⁴; the rest of M as r² to r⁰
    assert np.all(ratios > 4.0)


def test_bad_inputs():
    from hexa_pin import Design

    d = Design.from_gamma([0.2, 0.13, 100, 0.22, 0.38])
    with pytest.raises(InvalidInputError, match="mass model"):
        mass_matrix(d, [0, 0, 0.3], model="lumped")
    with pytest.raises(UnreachablePoseError):
        mass_matrix(d, [0, 0, 3.0])
