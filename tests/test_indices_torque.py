"""The peak motor torque over a workspace (`hexa_pin.indices.torque`) and `indices --speed`."""

from __future__ import annotations

import json

import numpy as np
import pytest

import hexa_pin as hp
from hexa_pin.cli import main
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design, random_designs
from hexa_pin.families.hexa.kinematics import inverse_kinematics
from hexa_pin.families.hexa.loads import FLOOR_GRAVITY, Payload
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import IndexSettings
from hexa_pin.indices.torque import MotionSpec, peak_torque, torque_basis, worst_case

#: Seed of every random draw here.
SEED = 60
#: The basis reproduces τ exactly: τ is affine in a and quadratic in v, and polarisation
#: recovers Q from τ(e_j), τ(e_j + e_k) to rounding of torques ~10 N m (1e-14 seen).
BASIS_TOL = 1e-11
#: The kernel's basis against numpy's, relative (as tests/test_kernel_dynamics.py).
KERNEL_TOL = 1e-10
#: Directions per sphere of the dense sampling (velocity × acceleration: 16 384 motions per
#: speed): 128 Fibonacci points leave gaps of up to ~0.3 rad, so the grid's best motion comes
#: within 1 - cos(0.3) ~ 5 % of the peak, from below.
DIRECTIONS = 128
SAMPLING_GAP = 0.05
#: The local search from there: 60 rounds of 64 candidates, steps shrinking by 0.75 to
#: ~1e-8 of the scales, close the gap to below 1e-6 unless the closed form is wrong.
SEARCH_STEPS = 60
SEARCH_GAP = 1e-6
SPEC = MotionSpec(speed=1.5, accel=12.0, payload=Payload(0.5, (0.0, 0.01, 0.02)))


def _designs():
    rng = np.random.default_rng(SEED)
    out = []
    for layout in ("radial", "tangential"):
        while len(out) < (2 if layout == "radial" else 4):
            d = random_designs(rng, 1, layout=layout)[0]
            if inverse_kinematics(d, [0.0, 0.0, 0.3])[1]:
                out.append(d)
    return out


def test_basis_reproduces_the_torques_and_the_kernel_agrees():
    rng = np.random.default_rng(SEED)
    ws = Workspace.paper_cube(3, 10.0, 2)
    for d in _designs():
        basis = torque_basis(d, ws.positions, ws.rotations, SPEC.payload, SPEC.gravity)
        fast = torque_basis(d, ws.positions, ws.rotations, SPEC.payload, SPEC.gravity, "numba")
        assert np.array_equal(basis.regular, fast.regular)
        for name in ("inertial", "velocity", "gravity"):
            a, b = getattr(fast, name), getattr(basis, name)
            assert np.max(np.abs(a - b)) <= KERNEL_TOL * np.max(np.abs(b)), name
        k = basis.regular
        v = rng.normal(size=(k.sum(), 3))
        a = rng.normal(size=(k.sum(), 3)) * 10
        tau = hp.inverse_dynamics(d, ws.positions[k], v, a, ws.rotations[k],
                                  payload=SPEC.payload, gravity=SPEC.gravity)
        model = (np.einsum("pij,pj->pi", basis.inertial[k], a)
                 + np.einsum("pj,pijk,pk->pi", v, basis.velocity[k], v) + basis.gravity[k])
        assert np.max(np.abs(model - tau)) <= BASIS_TOL * np.max(np.abs(tau))


def _sphere(m: int) -> np.ndarray:
    """m nearly evenly spread unit vectors (a Fibonacci lattice), (m, 3)."""
    k = np.arange(m) + 0.5
    z = 1.0 - 2.0 * k / m
    phi = k * np.pi * (3.0 - np.sqrt(5.0))
    r = np.sqrt(1.0 - z**2)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def _unit(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


@pytest.mark.parametrize("gravity", [SPEC.gravity, FLOOR_GRAVITY], ids=["ceiling", "floor"])
def test_worst_direction_against_dense_sampling(gravity):
    """The closed-form worst case bounds every motion of a dense grid of directions (speeds 0
    and V; accelerations of magnitude A, where an affine |τ| peaks), and a local search from
    the grid's best motion climbs to it; the peak's own motion reaches it exactly."""
    spec = MotionSpec(SPEC.speed, SPEC.accel, SPEC.payload, gravity)
    ws = Workspace.paper_cube(3)
    dirs = _sphere(DIRECTIONS)
    rng = np.random.default_rng(SEED)
    for d in _designs()[::2]:
        peak = peak_torque(d, ws, spec)
        x = np.asarray(peak.position)

        def torque(v, a, d=d, x=x, motor=peak.motor - 1):
            tau = hp.inverse_dynamics(d, np.broadcast_to(x, v.shape), v, a,
                                      payload=spec.payload, gravity=gravity)
            return np.abs(tau[:, motor])

        best = (-1.0, None, None)
        for speed in (0.0, spec.speed):
            v = np.repeat(dirs * speed, len(dirs), axis=0)
            a = np.tile(dirs * spec.accel, (len(dirs), 1))
            t = torque(v, a)
            assert t.max() <= peak.torque * (1 + 1e-12)
            k = int(np.argmax(t))
            best = max(best, (t[k], v[k], a[k]), key=lambda b: b[0])
        assert best[0] >= peak.torque * (1 - SAMPLING_GAP)
        value, v, a = best
        step = 0.2
        for _ in range(SEARCH_STEPS):  # random local search, shrinking steps
            cand_v = v + step * spec.speed * rng.normal(size=(64, 3))
            norm = np.linalg.norm(cand_v, axis=1, keepdims=True)
            cand_v *= np.minimum(1.0, spec.speed / np.maximum(norm, 1e-300))
            cand_a = spec.accel * _unit(a + step * spec.accel * rng.normal(size=(64, 3)))
            t = torque(cand_v, cand_a)
            assert t.max() <= peak.torque * (1 + 1e-12)
            k = int(np.argmax(t))
            if t[k] > value:
                value, v, a = t[k], cand_v[k], cand_a[k]
            step *= 0.75
        assert value >= peak.torque * (1 - SEARCH_GAP)
        own = torque(np.asarray(peak.velocity)[None], np.asarray(peak.accel)[None])[0]
        assert abs(own - peak.torque) <= BASIS_TOL * peak.torque
        assert sum(peak.shares.values()) == pytest.approx(1.0, abs=1e-12)
        assert np.linalg.norm(peak.velocity) <= spec.speed * (1 + 1e-12)


def test_worst_case_is_the_maximum_at_every_pose():
    """At every pose and motor the closed form bounds the sampled |τ| (not just at the peak)."""
    rng = np.random.default_rng(SEED + 1)
    d = Design.from_gamma(PAPER_DESIGN_60, layout="tangential")
    ws = Workspace.paper_cube(2)
    basis = torque_basis(d, ws.positions, ws.rotations, SPEC.payload, SPEC.gravity)
    worst = worst_case(basis, SPEC).peak
    n = 4000
    for p, x in enumerate(ws.positions):
        u = rng.normal(size=(n, 3))
        u *= SPEC.speed / np.linalg.norm(u, axis=1)[:, None]
        w = rng.normal(size=(n, 3))
        w *= SPEC.accel / np.linalg.norm(w, axis=1)[:, None]
        tau = hp.inverse_dynamics(d, np.broadcast_to(x, (n, 3)), u, w, payload=SPEC.payload)
        assert np.all(np.max(np.abs(tau), axis=0) <= worst[p] * (1 + 1e-12))


def test_static_torque_is_gravity_alone():
    d = Design.from_gamma(PAPER_DESIGN_60)
    ws = Workspace.paper_cube(2)
    peak = peak_torque(d, ws, MotionSpec(payload=Payload(1.0)))
    assert peak.shares["gravity"] == pytest.approx(1.0, abs=1e-12)
    assert peak.velocity == (0.0, 0.0, 0.0) and peak.inertial == 0.0


@pytest.mark.parametrize("bad", [dict(speed=-1.0), dict(accel=float("nan")), dict(speed=1e9),
                                 dict(gravity=(0.0, 0.0)), dict(payload=0.5)])
def test_bad_spec_is_refused(bad):
    with pytest.raises(InvalidInputError):
        MotionSpec(**bad)


def test_indices_cli_reports_the_peak_torque(capsys):
    args = ["indices", "--grid", "3", "--speed", "1", "--accel", "10", "--payload", "0.5"]
    assert main([*args, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    settings = IndexSettings(grid=3)
    expected = peak_torque(Design.from_gamma(PAPER_DESIGN_60), settings.workspace(),
                           MotionSpec(1.0, 10.0, Payload(0.5)))
    assert out["peak_torque"] == pytest.approx(expected.torque, rel=1e-12)
    assert out["peak_torque_pose"]["motor"] == expected.motor
    assert set(out["peak_torque_shares"]) == {"inertial", "velocity", "gravity"}
    assert "eta_J" in out  # the indices are still there
    assert main(args) == 0
    assert "peak motor torque" in capsys.readouterr().out
    assert main(["indices", "--grid", "3", "--json"]) == 0
    assert "peak_torque" not in json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("bad, says", [
    (["--speed", "-1"], "speed"),
    (["--payload", "0.5"], "--payload needs --speed"),
    (["--speed", "1", "--payload", "-0.5"], "payload mass"),
    (["--speed", "1", "--payload", "nan"], "payload mass"),
    (["--speed", "1", "--payload-inertia", "1e-3,1e-3"], "--payload-inertia"),
    (["--speed", "1", "--payload-inertia", "1e-3,1e-3,-1e-3"], "negative principal"),
    (["--speed", "1", "--gravity", "0,0,inf"], "--gravity"),
    (["--speed", "1", "--payload-com", "0,0"], "--payload-com"),
])
def test_indices_cli_bad_motion_is_one_line_exit_2(bad, says, capsys):
    assert main(["indices", "--grid", "2", *bad]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err
