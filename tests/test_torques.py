"""The analytic inverse dynamics (numpy reference): motor motion, the split into terms, the
payload, the power balance, and bad input. Pinocchio and MuJoCo: tests/test_checks_dynamics.py."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers import assert_close, sample_poses

import hexa_pin as hp
from hexa_pin.checks.dynamics import random_motions
from hexa_pin.checks.power import POWER_BALANCE_TOL, power_balance, smooth_motion
from hexa_pin.errors import InvalidInputError, SingularPoseError, UnreachablePoseError
from hexa_pin.families.hexa.design import Design, random_designs
from hexa_pin.families.hexa.energy import mechanical_energy
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.inverse_dynamics import torque_terms
from hexa_pin.families.hexa.kinematics import inverse_kinematics, jacobian
from hexa_pin.families.hexa.loads import CEILING_GRAVITY, FLOOR_GRAVITY, Payload
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

#: Seed of every random draw in this module.
SEED = 22
#: Central time differences of the IK, step H [s]: truncation H² |θ'''| / 6 ~ 1e-9 of θ̇'s
#: scale for motions of a few hertz, rounding ε |θ| / H ~ 1e-11.
H = 1e-5
FD_TOL = 1e-7
#: Two exact routes to one number (the terms' sum and the total, M θ̈ from `mass_matrix`,
#: the kinetic energy from the bodies and from M, a payload and the same mass in the
#: platform): rounding of a few operations, amplified by J_X's conditioning (< 1e3 here).
EXACT_TOL = 1e-12
#: A payload off the platform's centre with a full inertia.
PAYLOAD = Payload(0.8, (0.02, -0.01, 0.04), ((3e-4, 2e-5, -1e-5), (2e-5, 4e-4, 3e-5),
                                              (-1e-5, 3e-5, 5e-4)))


def _designs(layout: str) -> list[Design]:
    rng = np.random.default_rng(SEED)
    out: list[Design] = []
    while len(out) < 4:
        d = random_designs(rng, 1, layout=layout)[0].replace(mode=("minus", "plus")[len(out) % 2])
        if inverse_kinematics(d, [0.0, 0.0, 0.3])[1]:
            out.append(d)
    return out


def _motion(d: Design, n: int, seed: int = SEED):
    rng = np.random.default_rng(seed)
    x, R = sample_poses(d, rng, n, tilt_deg=10.0)
    v, w, a, al = random_motions(rng, n, 1.0, 10.0)
    return x, R, v, w, a, al


@pytest.mark.parametrize("layout", ["radial", "tangential"])
def test_motor_motion_is_the_derivative_of_the_ik(layout):
    """θ̇ = J Ẋ and θ̈ against central differences of θ(t), θ̇(t) along smooth motions."""
    rng = np.random.default_rng(SEED)
    for d in _designs(layout):
        motion = smooth_motion(rng, [0.01, -0.01, 0.3], amplitude=0.02, angle_deg=8.0)

        def at(t, d=d, motion=motion):
            x, R, v, w, a, al = motion.at(t)
            return hp.motor_motion(d, x, v, a, R, w, al)

        t = np.linspace(0.0, 1.0, 7)
        x, R, v, w, _, _ = motion.at(t)
        th, thd, thdd = at(t)
        assert_close(th, inverse_kinematics(d, x, R)[0], 0.0, "θ is the IK's")
        assert_close(thd, np.einsum("nij,nj->ni", jacobian(d, x, R), np.c_[v, w]), EXACT_TOL,
                     "θ̇ = J Ẋ")
        up, down = at(t + H), at(t - H)
        assert_close(thd, (up[0] - down[0]) / (2 * H), FD_TOL, "θ̇ vs FD of θ")
        assert_close(thdd, (up[1] - down[1]) / (2 * H), FD_TOL, "θ̈ vs FD of θ̇")


@pytest.mark.parametrize("layout", ["radial", "tangential"])
def test_terms_split_the_total_and_the_inertial_term_is_M_theta_ddot(layout):
    for k, d in enumerate(_designs(layout)):
        x, R, v, w, a, al = _motion(d, 6, SEED + k)
        terms = torque_terms(d, x, v, a, R, w, al)
        assert_close(terms.inertial + terms.velocity + terms.gravity, terms.total, EXACT_TOL,
                     "sum of terms")
        assert_close(terms.total, hp.inverse_dynamics(d, x, v, a, R, w, al), 0.0, "total")
        thdd = hp.motor_motion(d, x, v, a, R, w, al)[2]
        M = mass_matrix(d, x, R)
        assert_close(terms.inertial, np.einsum("nij,nj->ni", M, thdd), EXACT_TOL, "M θ̈")
        # τ_v is quadratic in the rates, τ_g linear in g and free of the motion
        twice = torque_terms(d, x, 2 * v, a, R, 2 * w, al)
        assert_close(twice.velocity, 4 * terms.velocity, EXACT_TOL, "τ_v(2 θ̇)")
        flipped = torque_terms(d, x, v, a, R, w, al, gravity=FLOOR_GRAVITY)
        assert_close(flipped.gravity, -terms.gravity, EXACT_TOL, "τ_g(-g)")


def test_payload_at_the_centre_is_platform_mass_and_inertia():
    """A payload centred on the platform is the platform made heavier: two code paths."""
    d = Design.from_gamma(PAPER_DESIGN_60, layout="tangential")
    x, R, v, w, a, al = _motion(d, 8)
    inertia = np.diag([2e-3, 3e-3, 4e-3])
    heavy = Geometry.of(d)
    heavy = dataclasses.replace(heavy, platform_mass=heavy.platform_mass + 0.6,
                                platform_inertia=heavy.platform_inertia + inertia)
    tau = hp.inverse_dynamics(d, x, v, a, R, w, al, payload=hp.Payload(0.6, inertia=inertia))
    assert_close(tau, hp.inverse_dynamics(heavy, x, v, a, R, w, al), EXACT_TOL, "payload")
    point = hp.inverse_dynamics(d, x, v, a, R, w, al, payload=hp.Payload(mass=0.5))
    bare = hp.inverse_dynamics(d, x, v, a, R, w, al)
    assert np.max(np.abs(point - bare)) > 0.1  # 0.5 kg at 10 m/s² and g: newtons at the arms


@pytest.mark.parametrize("layout", ["radial", "tangential"])
def test_kinetic_energy_from_the_bodies_is_half_theta_dot_M_theta_dot(layout):
    for k, d in enumerate(_designs(layout)):
        x, R, v, w, _, _ = _motion(d, 6, SEED + k)
        kinetic, _ = mechanical_energy(d, x, v, R, w)
        thd = hp.motor_motion(d, x, v, None, R, w)[1]
        expected = 0.5 * np.einsum("ni,nij,nj->n", thd, mass_matrix(d, x, R), thd)
        assert_close(kinetic, expected, EXACT_TOL, "T")


@pytest.mark.parametrize("layout", ["radial", "tangential"])
@pytest.mark.parametrize("payload", [None, PAYLOAD], ids=["bare", "payload"])
@pytest.mark.parametrize("gravity", [CEILING_GRAVITY, FLOOR_GRAVITY], ids=["ceiling", "floor"])
def test_power_balance(layout, payload, gravity):
    """τ·θ̇ = d(T + V)/dt along smooth tilting motions (ω ∦ α), energies from the bodies."""
    rng = np.random.default_rng(SEED)
    for d in _designs(layout)[:2]:
        motion = smooth_motion(rng, [0.0, 0.01, 0.3], amplitude=0.02, angle_deg=8.0)
        err = power_balance(d, motion, np.linspace(0.0, 1.0, 9), gravity, payload)
        assert err.max() <= POWER_BALANCE_TOL, err.max()


def test_valid_input_never_gives_nan():
    rng = np.random.default_rng(SEED)
    for layout in ("radial", "tangential"):
        for d in random_designs(rng, 3, layout=layout):
            x = rng.uniform([-0.05, -0.05, 0.25], [0.05, 0.05, 0.35], (200, 3))
            ok = inverse_kinematics(d, x)[1]
            try:
                tau = hp.inverse_dynamics(d, x[ok], rng.normal(size=(ok.sum(), 3)),
                                          rng.normal(size=(ok.sum(), 3)), payload=PAYLOAD)
            except SingularPoseError:
                continue
            assert np.all(np.isfinite(tau))


BAD_ARRAYS = [
    ("x", dict(x=np.full((2, 3), np.nan)), "positions"),
    ("x shape", dict(x=np.zeros((2, 4))), "shape"),
    ("v shape", dict(v=np.zeros((3, 3))), "v must have the shape"),
    ("v inf", dict(v=np.array([[0.0, np.inf, 0.0]] * 2)), "v #0"),
    ("a nan", dict(a=np.array([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]])), "a #1"),
    ("omega shape", dict(omega=np.zeros(3)), "omega must have the shape"),
    ("alpha nan", dict(alpha=np.full((2, 3), np.nan)), "alpha #0"),
    ("rotation", dict(rotations=np.full((2, 3, 3), 2.0)), "not a proper rotation"),
    ("rotations shape", dict(rotations=np.eye(3)[None]), "rotations must have shape"),
    ("gravity", dict(gravity=(0.0, 9.81)), "gravity"),
    ("gravity nan", dict(gravity=(0.0, 0.0, np.nan)), "gravity"),
    ("payload type", dict(payload=0.5), "Payload"),
]


@pytest.mark.parametrize("name, change, match", BAD_ARRAYS, ids=[b[0] for b in BAD_ARRAYS])
def test_bad_input_is_a_typed_error_naming_it(name, change, match):
    d = Design.from_gamma(PAPER_DESIGN_60)
    args = dict(x=np.array([[0.0, 0.0, 0.3], [0.01, 0.0, 0.3]]), v=np.zeros((2, 3)),
                a=np.zeros((2, 3)))
    args.update(change)
    with pytest.raises(InvalidInputError, match=match):
        hp.inverse_dynamics(d, **args)


BAD_PAYLOADS = [
    (dict(mass=-0.1), "mass"),
    (dict(mass=float("nan")), "mass"),
    (dict(mass=float("inf")), "mass"),
    (dict(mass="heavy"), "mass"),
    (dict(com=(0.0, 0.0)), "com"),
    (dict(com=(0.0, np.nan, 0.0)), "com"),
    (dict(inertia=np.eye(2)), "3x3"),
    (dict(inertia=[[1e-3, 1e-4, 0], [0, 1e-3, 0], [0, 0, 1e-3]]), "not symmetric"),
    (dict(inertia=np.diag([1e-3, 1e-3, -1e-4])), "negative principal moment"),
    (dict(inertia=np.diag([1e-3, 1e-3, 5e-3])), "triangle inequality"),
    (dict(inertia=np.full((3, 3), np.nan)), "finite"),
]


@pytest.mark.parametrize("change, match", BAD_PAYLOADS)
def test_bad_payload_is_refused(change, match):
    with pytest.raises(InvalidInputError, match=match):
        Payload(**change)


def test_unreachable_and_singular_poses_raise():
    d = Design.from_gamma(PAPER_DESIGN_60)
    z = np.zeros((1, 3))
    with pytest.raises(UnreachablePoseError, match="unreachable"):
        hp.inverse_dynamics(d, [[0.0, 0.0, 1.5]], z, z)
    # at the edge of reach a leg is stretched (λ ∥ ∂U/∂θ): a serial singularity. Bisecting the
    # height where reach ends, 2 mm off the axis, ends on a pose whose reach margin rounds to
    # exactly 0 (on the axis it ends one ulp short, at a measure of 3e-8)
    geom = Geometry.of(d)
    lo, hi = 0.3, 1.5
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if inverse_kinematics(geom, [0.002, 0.0, mid])[1] else (lo, mid)
    with pytest.raises(SingularPoseError, match="serial"):
        hp.inverse_dynamics(d, [[0.002, 0.0, lo]], z, z)


def test_the_dynamics_is_math_with_the_engines_blocked():
    """The torque modules import no Pinocchio, MuJoCo or viewer (the package's direction)."""
    import subprocess
    import sys

    blocked = ("pinocchio", "meshcat", "mujoco", "matplotlib", "yourdfpy", "xacro")
    modules = ("hexa_pin.families.hexa.loads", "hexa_pin.families.hexa.motion",
               "hexa_pin.families.hexa.inverse_dynamics", "hexa_pin.families.hexa.energy",
               "hexa_pin.kernel.torque_kernel", "hexa_pin.indices.torque",
               "hexa_pin.indices.fast_torque", "hexa_pin.checks.power")
    code = (
        "import sys\n"
        f"for name in {blocked!r}: sys.modules[name] = None\n"
        f"import importlib\nfor m in {modules!r}: importlib.import_module(m)\n"
        "import numpy as np, hexa_pin as hp\n"
        "d = hp.Design.from_gamma(hp.PAPER_DESIGN_60)\n"
        "t = hp.inverse_dynamics(d, [[0, 0, 0.3]], [[1, 0, 0]], [[0, 0, 5]])\n"
        "assert np.isfinite(t).all()\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
