"""`hexa_pin.kernel.lanes`: the kernel's IEEE arithmetic and its SIMD lane loops."""

import math
import platform

import numba as nb
import numpy as np
import pytest

from hexa_pin.kernel.lanes import LANES, fdiv, fsqrt, slp_vectorizer, stack_buffer


@nb.njit
def _div(x, y):
    return fdiv(x, y)


@nb.njit
def _sqrt(x):
    return fsqrt(x)


def test_bare_division_and_square_root_are_ieee():
    assert _div(1.0, 0.0) == math.inf and _div(-1.0, 0.0) == -math.inf
    assert math.isnan(_div(0.0, 0.0)) and math.isnan(_sqrt(-1.0))
    x = np.random.default_rng(0).uniform(1e-3, 1e3, 50)
    assert all(
        _div(a, b) == a / b and _sqrt(a) == math.sqrt(a) for a, b in zip(x, x[::-1], strict=True)
    )

_N = 3 * LANES


@nb.njit(fastmath=True)
def _lane_kernel(a, out):
    buf = nb.carray(stack_buffer(_N), (3, LANES))
    for r in range(3):
        for w in range(LANES):
            buf[r, w] = a[r, w]
    for w in range(LANES):
        out[w] = fdiv(fsqrt(buf[0, w] * buf[1, w]), buf[2, w])


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86 SIMD check")
def test_slp_vectorizer_packs_lane_loops():
    # what the kernel's speed rests on: a lane loop over stack buffers, compiled with the
    # SLP vectoriser, uses packed square roots. The setting is restored afterwards.
    from numba.core import config

    before = config.SLP_VECTORIZE
    a = np.random.default_rng(1).uniform(1.0, 2.0, (3, LANES))
    out = np.empty(LANES)
    with slp_vectorizer():
        _lane_kernel(a, out)
    assert config.SLP_VECTORIZE == before
    assert np.array_equal(out, np.sqrt(a[0] * a[1]) / a[2])
    asm = _lane_kernel.inspect_asm(_lane_kernel.signatures[0])
    assert "vsqrtpd" in asm
