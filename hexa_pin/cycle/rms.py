"""The RMS torque of a cycle and the uniform slow-down that holds it to a limit.

The way there's torque τ = C + d splits into gravity C and the motion's part d = A s̈ + B ṡ²;
run λ times as long, d scales by 1/λ², so the energy ∫ τ² dt over the cycle is a
polynomial in 1/λ² from three integrals of the profile, and the least λ >= 1 that brings
every motor's RMS to the limit follows by bisection.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from hexa_pin.cycle.task import Task
from hexa_pin.errors import HexaPinError

Array = NDArray[np.float64]


class PathDynamics(Protocol):
    """What this module reads of `hexa_pin.cycle.timing.PathDynamics` (τ = A s̈ + B ṡ² + C, each
    (M, 6)); a protocol so that the two modules do not import each other."""

    @property
    def A(self) -> Array: ...
    @property
    def B(self) -> Array: ...
    @property
    def C(self) -> Array: ...

#: Bisection steps on the RMS time scale: 2⁻⁶⁰ of its bracket, rounding.
RMS_BISECTIONS = 60


def interval_square_integrals(dyn: PathDynamics, sd: Array, sdd: Array, t: Array,
                               ends: tuple[Array, Array] | None = None
                               ) -> tuple[Array, Array, Array]:
    """∫ d², ∫ d C, ∫ C² dt (6,) over the motion, d = τ - C, by the trapezoid on each
    interval with that interval's s̈ at both ends (so s̈'s jumps are not smeared).
    `ends`: A, B (N, 6) at each interval's end, where they differ from the next interval's
    start (arriving at a stop); default dyn.A[1:], dyn.B[1:]."""
    x = sd**2
    a_end, b_end = (dyn.A[1:], dyn.B[1:]) if ends is None else ends
    start = dyn.A[:-1] * sdd[:, None] + dyn.B[:-1] * x[:-1, None]
    end = a_end * sdd[:, None] + b_end * x[1:, None]
    dt = np.diff(t)[:, None]
    c0, c1 = dyn.C[:-1], dyn.C[1:]
    d2 = np.sum(0.5 * dt * (start**2 + end**2), axis=0)
    dc = np.sum(0.5 * dt * (start * c0 + end * c1), axis=0)
    c2 = np.sum(0.5 * dt * (c0**2 + c1**2), axis=0)
    return d2, dc, c2


def rms_scale(dyn: PathDynamics, task: Task, sd: Array, sdd: Array, t: Array,
              ends: tuple[Array, Array] | None = None) -> tuple[float, Array]:
    """The least time scale λ >= 1 that brings every motor's RMS torque over the cycle to
    the task's limit, and the RMS torques (6,) [N m] at that λ. Raises HexaPinError if
    holding against gravity alone exceeds it. `ends` as in `interval_square_integrals`."""
    d2, dc, c2 = interval_square_integrals(dyn, sd, sdd, t, ends)
    legs = 2.0 if task.path.back else 1.0
    dwell = task.path.dwell_s
    hold = dwell * (dyn.C[0] ** 2 + dyn.C[-1] ** 2) if task.path.back else dwell * dyn.C[0] ** 2
    move = float(t[-1])

    def rms(lam: float) -> Array:
        mu = 1.0 / lam**2
        energy = legs * lam * (mu**2 * d2 + 2.0 * mu * dc + c2) + hold
        return np.sqrt(energy / (legs * lam * move + task.path.stops * dwell))

    limit = task.motor.rms_torque_Nm
    if limit is None or np.max(rms(1.0)) <= limit:
        return 1.0, rms(1.0)
    floor = np.sqrt((legs * c2 + hold) / (legs * move + task.path.stops * dwell))
    if np.max(floor) >= limit:
        motor = int(np.argmax(floor))
        raise HexaPinError(f"holding against gravity alone needs an RMS torque of "
                           f"{floor[motor]:.4g} N m on motor {motor + 1}, above the RMS limit "
                           f"{limit:g} N m")
    lo, hi = 1.0, 2.0
    while np.max(rms(hi)) > limit:
        lo, hi = hi, 2.0 * hi
    for _ in range(RMS_BISECTIONS):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if np.max(rms(mid)) > limit else (lo, mid)
    return hi, rms(hi)
