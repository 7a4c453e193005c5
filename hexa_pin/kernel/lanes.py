"""Numba building blocks for lane-parallel kernels.

`hexa_pin.kernel.kernel` evaluates a block of `LANES` poses at once: every quantity is an
array whose last axis runs over the poses of the block, and every arithmetic loop runs over
that axis innermost. Such loops vectorise (SIMD) only when LLVM can prove three things,
which numba does not give it by default; the helpers here supply them:

- the lane arrays do not alias each other or the kernel's arguments: `stack_buffer` places
  them on the stack (an alloca), where LLVM knows they are distinct, instead of the heap;
- the loop bodies are straight-line code: numba guards every float division and `math.sqrt`
  with a branch (error model) or a libm call, so `fdiv` and `fsqrt` emit the bare IEEE
  instructions — the same correctly rounded results, without the branch;
- LLVM's SLP vectoriser runs: numba turns it off by default (`NUMBA_SLP_VECTORIZE`); the
  lane loops are short (fully unrolled), so the loop vectoriser never sees them and SLP is
  what packs them. `slp_vectorizer()` turns it on while a kernel compiles.

Measured: the lane Jacobi SVD alone runs 2.4× faster than the same algorithm one matrix at a
time, and the whole kernel went from 2.87 to 1.19 µs per pose (each pair timed in one process).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from numba import types
from numba.core import cgutils, config
from numba.extending import intrinsic

#: Poses per block: two 256-bit registers of float64. Measured against 4 lanes (40 % slower,
#: likely the per-block loop and gather overhead) and 16 (5 % slower; its lane arrays, about
#: 70 KiB, exceed a 48 KiB L1 data cache); 512-bit registers (`-slp-max-reg-size=512`) were
#: no faster either.
LANES = 8  # numba's cache keys on the kernel's own file: edit hexa_pin/kernel/kernel.py with it


@intrinsic
def _stack_buffer(typingctx, n):
    """Pointer to `n` float64 on the calling function's stack; `n` a compile-time integer
    (a literal or a module constant), wrapped with `numba.carray(ptr, shape)`."""
    if not isinstance(n, types.IntegerLiteral):
        return None
    size = n.literal_value

    def codegen(context, builder, signature, args):
        # alloca_once puts the alloca in the entry block: one buffer, however often the
        # call sits in a loop
        return cgutils.alloca_once(builder, context.get_value_type(types.float64), size=size)

    return types.CPointer(types.float64)(n), codegen


@intrinsic
def _fsqrt(typingctx, x):
    """IEEE square root (llvm.sqrt): NaN below zero, no libm call."""
    if x != types.float64:
        return None

    def codegen(context, builder, signature, args):
        fn = builder.module.declare_intrinsic("llvm.sqrt", [args[0].type])
        return builder.call(fn, args)

    return types.float64(types.float64), codegen


@intrinsic
def _fdiv(typingctx, x, y):
    """IEEE division x / y: ±inf or NaN for y = 0, no branch."""
    if x != types.float64 or y != types.float64:
        return None

    def codegen(context, builder, signature, args):
        return builder.fdiv(args[0], args[1])

    return types.float64(types.float64, types.float64), codegen


# numba resolves these by the objects they name; the annotations give callers the types
# of the calls (compiled code only), which numba's own stubs cannot express
stack_buffer: Callable[[int], Any] = _stack_buffer  # type: ignore[assignment]
fsqrt: Callable[[float], float] = _fsqrt  # type: ignore[assignment]
fdiv: Callable[[float, float], float] = _fdiv  # type: ignore[assignment]


@contextmanager
def slp_vectorizer() -> Iterator[None]:
    """Compile with LLVM's SLP vectoriser on. numba reads the setting each time it builds a
    pass pipeline, so only what compiles inside the block is affected; code loaded from
    numba's cache was compiled with it already."""
    before = getattr(config, "SLP_VECTORIZE")  # noqa: B009 - set at runtime, not in stubs
    setattr(config, "SLP_VECTORIZE", 1)  # noqa: B010
    try:
        yield
    finally:
        setattr(config, "SLP_VECTORIZE", before)  # noqa: B010
