"""The Hexa in Pinocchio against the analytic model: assembly, J, M, dynamics, energy."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close, sample_poses

from hexa_pin.checks.verify import (
    ENERGY_TOL,
    FORWARD_DYNAMICS_TOL,
    JACOBIAN_TOL,
    MASS_EXACT_TOL,
)
from hexa_pin.closedchain import constrained as cc
from hexa_pin.errors import UnreachablePoseError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.kinematics import forward_kinematics as analytic_fk
from hexa_pin.families.hexa.kinematics import jacobian
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.model.pinocchio_model import (
    assemble,
    build_hexa,
    forward_kinematics,
    null_space_and_twist_map,
    pinocchio_jacobian_and_mass,
    platform_pose,
    platform_twist_map,
)
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

TILT_DEG = 5.0
POSES = 6
#: The analytic assembly places every joint in closed form: the loops close to rounding of
#: ~1 m coordinates (3e-16 seen).
ASSEMBLY_GAP = 1e-12
#: IK then FK by projection: the projection stops at 1e-13 m gaps, so poses agree to ~1e-12.
FK_TOL = 1e-10
#: Universal-joint axes from Pinocchio's composed placements: their right angles and h vs
#: the design's, a few ulps of unit vectors (4e-16 seen).
AXES_TOL = 1e-14
#: The platform frame's Jacobian times S vs the free flyer's rows of S turned into base axes:
#: one twist two ways, rounding only (equal to the bit as seen).
TWIST_MAP_TOL = 1e-12
#: Σ over bodies of Sᵀ J_jᵀ I_j J_j S vs Sᵀ M S with M from crba: one matrix by two exact
#: algorithms, rounding only (5e-16 seen).
BODY_SUM_TOL = 1e-13
#: Analytic rod velocities vs Pinocchio's rod bodies, both exact. Pinocchio's spin n·ω is a
#: part ~c = h·n (down to 1e-3 here) of ω, so it keeps fewer digits: 5e-13 seen, the rest 3e-15.
ROD_VELOCITY_TOL = 1e-10


def test_assembled_configurations_close_every_loop(designs):
    rng = np.random.default_rng(0)
    for design in designs:
        hexa = build_hexa(design)
        x, R = sample_poses(design, rng, POSES, TILT_DEG)
        for q in assemble(hexa, x, R):
            assert np.max(np.abs(cc.closure_residual(hexa.chain, q))) <= ASSEMBLY_GAP


def test_universal_joint_axes_are_normal_to_the_rod(designs):
    rng = np.random.default_rng(1)
    design = designs[0]
    hexa = build_hexa(design)
    m, d = hexa.model, hexa.chain.data
    x, R = sample_poses(design, rng, 3, TILT_DEG)
    for q in assemble(hexa, x, R):
        pin.framesForwardKinematics(m, d, q)
        for i in range(1, 7):
            h = d.oMi[m.getJointId(f"ujoint_{i}_a")].rotation[:, 2]
            second = d.oMi[m.getJointId(f"ujoint_{i}_b")].rotation
            rod = second[:, 0]
            assert abs(h @ second[:, 1]) < AXES_TOL and abs(rod @ second[:, 1]) < AXES_TOL
            np.testing.assert_allclose(h, design.hinge_axes[i - 1], atol=AXES_TOL)


def test_jacobian_and_mass_match_the_analytic_model(designs):
    rng = np.random.default_rng(2)
    for design in designs:
        x, R = sample_poses(design, rng, POSES, TILT_DEG)
        J_pin, M_pin = pinocchio_jacobian_and_mass(design, x, R)
        J = jacobian(design, x, R)
        M = mass_matrix(design, x, R, model="exact")
        for k in range(len(x)):
            assert_close(J[k], J_pin[k], JACOBIAN_TOL, "analytic J vs Pinocchio")
            assert_close(M[k], M_pin[k], MASS_EXACT_TOL, "exact M vs SᵀMS")
        assert np.all(np.linalg.eigvalsh(M) > 0.0), "analytic M not positive definite"
        assert np.all(np.linalg.eigvalsh(M_pin) > 0.0), "SᵀMS not positive definite"
        np.testing.assert_array_equal(M, np.swapaxes(M, -1, -2))


def test_paper_mass_model_departs_only_in_the_rods():
    """The paper's M differs from SᵀMS (so the comparison can fail), and only in the rods."""
    from hexa_pin.checks.verify import check_design

    design = Design.from_gamma(PAPER_DESIGN_60)
    rng = np.random.default_rng(3)
    x, R = sample_poses(design, rng, 4, TILT_DEG)
    errors = check_design(design, x, R, rng)
    assert np.max(errors.mass_paper) > 1e3 * MASS_EXACT_TOL
    assert np.max(errors.departures_paper["rods"]) == pytest.approx(np.max(errors.mass_paper))
    for group in ("platform", "arms"):
        assert np.max(errors.departures_paper[group]) <= MASS_EXACT_TOL
    for group, err in errors.departures_exact.items():
        assert np.max(err) <= MASS_EXACT_TOL, group


def test_twist_map_from_the_free_flyer_agrees():
    """Frame Jacobian route vs the free flyer's LOCAL rates turned into base axes."""
    design = Design.from_gamma(PAPER_DESIGN_60, layout="tangential")
    hexa = build_hexa(design)
    x, R = sample_poses(design, np.random.default_rng(4), 3, TILT_DEG)
    qs = assemble(hexa, x, R)
    # the one-pass maps, poses in turn: a Jacobian left over from the pose before would show
    one_pass = [null_space_and_twist_map(hexa, q) for q in qs]
    for q, (S_one, twist) in zip(qs, one_pass, strict=True):
        S = cc.null_space_map(hexa.chain, q)
        _, rot = platform_pose(hexa, q)
        local = S[hexa.platform_v : hexa.platform_v + 6]
        base = np.vstack([rot @ local[:3], rot @ local[3:]])
        assert_close(platform_twist_map(hexa, q, S), base, TWIST_MAP_TOL, "twist maps")
        np.testing.assert_array_equal(S_one, S)
        assert_close(twist, base, TWIST_MAP_TOL, "twist map, one pass")


def test_forward_dynamics_and_energy(designs):
    rng = np.random.default_rng(5)
    for design in designs[:2]:
        hexa = build_hexa(design)
        chain = hexa.chain
        x, R = sample_poses(design, rng, 3, TILT_DEG)
        M = mass_matrix(design, x, R)
        for q, Mk in zip(assemble(hexa, x, R), M, strict=True):
            tau = rng.normal(size=6)
            a = cc.constrained_accelerations(
                chain, q, np.zeros(chain.model.nv), cc.actuated_torque_vector(chain, tau),
                with_gravity=False,
            )
            assert_close(a[chain.actuated_v], np.linalg.solve(Mk, tau), FORWARD_DYNAMICS_TOL,
                         "constraintDynamics vs M⁻¹τ")
            rate = rng.normal(size=6)
            S = cc.null_space_map(chain, q)
            ke = cc.kinetic_energy(chain, q, S @ rate)
            assert abs(0.5 * rate @ Mk @ rate - ke) <= ENERGY_TOL * ke


def test_ik_then_fk_by_projection_returns_the_pose(layout):
    design = Design.from_gamma(PAPER_DESIGN_60, layout=layout)
    hexa = build_hexa(design)
    x, R = sample_poses(design, np.random.default_rng(6), 3, TILT_DEG)
    for q, xk, Rk in zip(assemble(hexa, x, R), x, R, strict=True):
        pos, rot = forward_kinematics(hexa, q[hexa.motor_q])
        assert_close(pos, xk, FK_TOL, "FK position")
        assert_close(rot, Rk, FK_TOL, "FK rotation")
        pos_a, rot_a = analytic_fk(design, q[hexa.motor_q])
        assert_close(rot, rot_a, FK_TOL, "projection vs analytic Newton FK rotation")
        assert_close(pos, pos_a, FK_TOL, "projection vs analytic Newton FK")


def test_body_masses_sum_to_the_reduced_mass():
    design = Design.from_gamma(PAPER_DESIGN_60)
    hexa = build_hexa(design)
    q = assemble(hexa, [0.01, 0.02, 0.3])
    S = cc.null_space_map(hexa.chain, q)
    parts = cc.body_reduced_masses(hexa.chain, q, S)
    assert_close(parts.sum(axis=0), cc.reduced_mass(hexa.chain, q, S), BODY_SUM_TOL, "Σ bodies")


def test_unreachable_pose_raises():
    hexa = build_hexa(Design.from_gamma(PAPER_DESIGN_60))
    with pytest.raises(UnreachablePoseError, match="unreachable"):
        assemble(hexa, [0.0, 0.0, 1.5])


def test_rod_velocities_term_by_term(layout):
    """The analytic rod velocity maps (eq. 39's ω⊥, the spin, the centre velocity) against
    each rod body's velocity in Pinocchio: the spin is the part eq. 39 leaves out."""
    from hexa_pin.families.hexa.geometry import Geometry
    from hexa_pin.families.hexa.kinematics import leg_state
    from hexa_pin.families.hexa.mass_matrix import body_velocity_maps

    design = Design.from_gamma(PAPER_DESIGN_60, layout=layout)
    hexa = build_hexa(design)
    m, d = hexa.model, hexa.chain.data
    x, R = sample_poses(design, np.random.default_rng(8), 3, TILT_DEG)
    geom = Geometry.of(design)
    maps = body_velocity_maps(geom, leg_state(geom, x, R))
    for k, q in enumerate(assemble(hexa, x, R)):
        S = cc.null_space_map(hexa.chain, q)
        pin.computeJointJacobians(m, d, q)
        for i in range(6):
            j = m.getJointId(f"ujoint_{i + 1}_b")
            rot = d.oMi[j].rotation  # rod axes: x along the rod
            local = pin.getJointJacobian(m, d, j, pin.ReferenceFrame.LOCAL) @ S
            omega = rot @ local[3:]
            spin = rot[:, 0] @ omega
            assert_close(spin, maps["spin"][k, i], ROD_VELOCITY_TOL, "rod spin")
            w_perp = omega - np.outer(rot[:, 0], spin)
            assert_close(w_perp, maps["w_perp"][k, i], ROD_VELOCITY_TOL, "ω⊥")
            centre = rot @ (local[:3] + np.cross(local[3:].T, [design.l2 / 2, 0, 0]).T)
            assert_close(centre, maps["v_rod"][k, i], ROD_VELOCITY_TOL, "rod centre velocity")
