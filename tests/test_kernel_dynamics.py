"""The compiled inverse dynamics (`hexa_pin.kernel.torque_kernel`) against the numpy reference."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.inverse_dynamics import UJOINT_SINGULAR_TOL, inverse_dynamics
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.loads import CEILING_GRAVITY, FLOOR_GRAVITY, Payload
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.indices.fast_torque import fast_torques
from hexa_pin.indices.reference import regular_mask
from hexa_pin.kernel.lanes import LANES

#: Seed of every random draw here.
SEED = 2022
#: The kernel against the numpy reference, relative to each design's largest |τ|: the same
#: formulas in another order, with FMA contraction; 1.1e-12 seen over the parametrisations.
KERNEL_TOL = 1e-10
PAYLOAD = Payload(0.7, (0.01, 0.02, -0.03), ((1e-3, 1e-5, 0.0), (1e-5, 2e-3, 0.0),
                                             (0.0, 0.0, 2.5e-3)))


def _samples(rng: np.random.Generator, n: int):
    x = rng.uniform([-0.06, -0.06, 0.22], [0.06, 0.06, 0.38], (n, 3))
    R = Rotation.from_rotvec(rng.normal(size=(n, 3)) * np.deg2rad(10.0) / 2).as_matrix()
    motions = np.concatenate(
        [rng.normal(size=(n, 3)), rng.normal(size=(n, 3)) * 2, rng.normal(size=(n, 3)) * 10,
         rng.normal(size=(n, 3)) * 20], axis=1)
    return x, R, motions


def _reference(geom: Geometry, x, R, motions, gravity, payload):
    """τ (D, N, 6) and the regular mask (D, N) by the public numpy route, design by design,
    at the samples where the torques exist (zeros elsewhere)."""
    tau = np.zeros((geom.shape[0], len(x), 6))
    ok = np.zeros((geom.shape[0], len(x)), dtype=bool)
    for d in range(geom.shape[0]):
        one = Geometry(**{f: getattr(geom, f)[d] for f in geom.__dataclass_fields__})
        state = leg_state(one, x, R)
        n = state.lam / one.l2
        c = np.einsum("nlk,lk->nl", n, one.hinge)
        ok[d] = regular_mask(one, state) & np.all(1.0 - c**2 >= UJOINT_SINGULAR_TOL, axis=-1)
        k = ok[d]
        m = motions[k]
        tau[d, k] = inverse_dynamics(one, x[k], m[:, :3], m[:, 6:9], R[k], m[:, 3:6], m[:, 9:],
                                     gravity, payload)
    return tau, ok


@pytest.mark.parametrize("layout", ["radial", "tangential"])
@pytest.mark.parametrize("mode", ["minus", "plus"])
@pytest.mark.parametrize("gravity", [CEILING_GRAVITY, FLOOR_GRAVITY], ids=["ceiling", "floor"])
@pytest.mark.parametrize("payload", [None, PAYLOAD], ids=["bare", "payload"])
def test_kernel_matches_the_numpy_reference(layout, mode, gravity, payload):
    rng = np.random.default_rng(SEED)
    geom = Geometry.from_gammas(rng.uniform(PAPER_LOWER, PAPER_UPPER, (6, 5)), layout, mode)
    x, R, motions = _samples(rng, 5 * LANES + 3)  # a partial last block
    tau, ok = fast_torques(geom, x, R, motions, gravity, payload)
    ref, ok_ref = _reference(geom, x, R, motions, gravity, payload)
    assert np.array_equal(ok, ok_ref)
    assert ok.sum() > ok.size // 3, "too few regular samples to mean anything"
    scale = np.max(np.abs(ref), axis=(1, 2), keepdims=True)
    err = float(np.max(np.abs(tau - ref) / scale))
    assert err <= KERNEL_TOL, err
    assert np.all(np.isfinite(tau)) and np.all(tau[~ok] == 0.0)


def test_a_sample_scores_the_same_in_any_block():
    """Lanes never read each other's data: a permutation of the samples permutes the torques
    to the last bit."""
    rng = np.random.default_rng(SEED + 1)
    geom = Geometry.from_gammas(rng.uniform(PAPER_LOWER, PAPER_UPPER, (2, 5)), "radial")
    x, R, motions = _samples(rng, 4 * LANES)
    perm = rng.permutation(len(x))
    tau, ok = fast_torques(geom, x, R, motions, CEILING_GRAVITY, PAYLOAD)
    tau_p, ok_p = fast_torques(geom, x[perm], R[perm], motions[perm], CEILING_GRAVITY, PAYLOAD)
    assert np.array_equal(tau[:, perm], tau_p) and np.array_equal(ok[:, perm], ok_p)


def test_shapes_are_checked():
    geom = Geometry.from_gammas(np.array([[0.2, 0.12, 100.0, 0.2, 0.35]]))
    with pytest.raises(InvalidInputError, match="motions"):
        fast_torques(geom, np.zeros((3, 3)), None, np.zeros((3, 6)))
    with pytest.raises(InvalidInputError, match="one batch axis"):
        fast_torques(geom.expand(1), np.zeros((3, 3)), None, np.zeros((3, 12)))
