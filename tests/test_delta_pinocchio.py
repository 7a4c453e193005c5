"""The Delta's closed-form J, M and τ against Pinocchio built from its own URDF and closures
(`hexa_pin.families.delta.reference`), and Codourey's lumped model's departure measured."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hexa_pin.families.delta import dynamics, kinematics
from hexa_pin.families.delta.design import DeltaDesign
from hexa_pin.families.delta.model import DeltaModel
from hexa_pin.families.delta.reference import assemble, pinocchio_delta, reference

#: The closed-form model and Pinocchio's Sᵀ M S / Sᵀ rnea share only the design: both exact
#: to rounding (seen ≤ 2e-15 relative); the issue's bar is 1e-9.
PIN_REL_TOL = 1e-9
#: A closed level platform keeps its angular velocity zero: S's angular rows times θ̇, of
#: order |θ̇| × rounding.
OMEGA_TOL = 1e-12  # [rad/s]
N_POSES = 12


def rel(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| / max |b|: the one relative error used here."""
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@dataclasses.dataclass(frozen=True)
class Case:
    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    gravity: np.ndarray
    refs: list


def _case(model: DeltaModel, seed: int) -> Case:
    ref = pinocchio_delta(model.urdf)
    x, _ = model.sample_poses(N_POSES, seed=seed)
    rng = np.random.default_rng(seed)
    v = rng.normal(scale=2.0, size=x.shape)  # [m/s]: pick-and-place speeds
    a = rng.normal(scale=30.0, size=x.shape)  # [m/s²]
    theta = model.inverse_kinematics(x, None)
    st = kinematics.arm_state(model.design, x, theta)
    dth, ddth = kinematics.angle_rates(st, v, a)
    refs = [reference(ref, assemble(ref, model.design, x[n], theta[n]), dth[n], ddth[n])
            for n in range(len(x))]
    return Case(x, v, a, ref.gravity_base, refs)


@pytest.fixture(scope="module")
def model(tmp_path_factory: pytest.TempPathFactory) -> DeltaModel:
    return DeltaModel.build(folder=tmp_path_factory.mktemp("delta"))


@pytest.fixture(scope="module")
def case(model: DeltaModel) -> Case:
    return _case(model, seed=5)


def test_gravity_is_along_base_z_for_a_ceiling_mount(case: Case) -> None:
    assert np.allclose(case.gravity, [0.0, 0.0, 9.81], atol=1e-12)


def test_platform_stays_level(case: Case) -> None:
    assert max(np.max(np.abs(r.platform_omega)) for r in case.refs) < OMEGA_TOL


def test_jacobian_matches_the_null_space(model: DeltaModel, case: Case) -> None:
    J = model.jacobian(case.x, None)
    assert max(rel(J[n], r.J) for n, r in enumerate(case.refs)) < PIN_REL_TOL


def test_mass_matrix_matches_projected_crba(model: DeltaModel, case: Case) -> None:
    M = model.mass_matrix(case.x, None)
    assert max(rel(M[n], r.M) for n, r in enumerate(case.refs)) < PIN_REL_TOL


def test_kinetic_energy_is_half_theta_dot_m_theta_dot(model: DeltaModel, case: Case) -> None:
    M = model.mass_matrix(case.x, None)
    dth = np.einsum("nij,nj->ni", model.jacobian(case.x, None), case.v)
    mine = 0.5 * np.einsum("ni,nij,nj->n", dth, M, dth)
    pins = np.array([r.energy for r in case.refs])
    assert rel(mine, pins) < PIN_REL_TOL


def test_inverse_dynamics_matches_projected_rnea(model: DeltaModel, case: Case) -> None:
    tau = model.inverse_dynamics(case.x, None, case.v, None, case.a, None, case.gravity)
    assert max(rel(tau[n], r.tau) for n, r in enumerate(case.refs)) < PIN_REL_TOL


def test_a_second_design_on_the_floor_matches_too(tmp_path: object) -> None:
    design = DeltaDesign.from_vector([0.15, 0.07, 0.3, 0.65, 0.08], link_radius=0.006,
                                     density=1600.0)
    model = DeltaModel.build(design, folder=tmp_path, mount="floor")  # type: ignore[arg-type]
    case = _case(model, seed=9)
    assert np.allclose(case.gravity, [0.0, 0.0, -9.81], atol=1e-12)
    M = model.mass_matrix(case.x, None)
    tau = model.inverse_dynamics(case.x, None, case.v, None, case.a, None, case.gravity)
    assert max(rel(M[n], r.M) for n, r in enumerate(case.refs)) < PIN_REL_TOL
    assert max(rel(tau[n], r.tau) for n, r in enumerate(case.refs)) < PIN_REL_TOL


class _NoSpin(DeltaDesign):
    """The rods without their spin inertia: the check must see the missing term."""

    @property
    def rod_inertias(self) -> tuple[float, float]:
        return super().rod_inertias[0], 0.0


def test_the_rod_spin_is_seen(model: DeltaModel, case: Case) -> None:
    no_spin = _NoSpin(**dataclasses.asdict(model.design))
    M = dynamics.mass_matrix(no_spin, case.x)
    assert max(rel(M[n], r.M) for n, r in enumerate(case.refs)) > 100 * PIN_REL_TOL


def test_lumped_model_departs_and_is_measured(model: DeltaModel, case: Case) -> None:
    """Codourey's lumped model is reported, not required to pass: it must depart (else the
    check could not tell it from the exact one), by no more than its rods' share."""
    lumped = DeltaModel(model.design, model.urdf, model.closures, lumped=True)
    M = lumped.mass_matrix(case.x, None)
    tau = lumped.inverse_dynamics(case.x, None, case.v, None, case.a, None, case.gravity)
    m_err = max(rel(M[n], r.M) for n, r in enumerate(case.refs))
    t_err = max(rel(tau[n], r.tau) for n, r in enumerate(case.refs))
    assert 1e-3 < m_err < 1.0 and 1e-3 < t_err < 1.0


def test_reference_configuration_is_closed_at_home(model: DeltaModel) -> None:
    from hexa_pin.closedchain.constrained import closure_residual
    from hexa_pin.families.delta.reference import ASSEMBLY_TOL

    ref = pinocchio_delta(model.urdf)
    q = model.reference_configuration()
    assert q.shape == (ref.chain.model.nq,)
    assert np.max(np.abs(closure_residual(ref.chain, q))) < ASSEMBLY_TOL
    home = kinematics.home_position(model.design)
    assert np.allclose(q[ref.platform_q:ref.platform_q + 3], home, atol=ASSEMBLY_TOL)
    assert np.allclose(q[ref.chain.actuated_v], kinematics.HOME_THETA, atol=1e-12)
