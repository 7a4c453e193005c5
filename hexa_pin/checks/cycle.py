"""Independent checks of a cycle time: replay in Pinocchio, limits between grid points,
optimality against uniform time scaling and a fine-grid reference, grid refinement.

- `replay`: the torques of the time-parametrised motion (the analytic inverse dynamics at
  the profile's s(t), ṡ(t), s̈(t)) drive Pinocchio's closed-chain `constraintDynamics`
  (RK4, steps aligned with the solver's grid, where s̈ jumps); the platform must follow the
  path. The drift is the largest distance between the simulated and the planned platform
  centre over the way there.
- `overshoot`: torque and speed relative to their limits at the grid points and at points
  between them (the profile is exact between them: s̈ constant, ṡ² linear in s).
- `scaling_bisection`: the fastest uniform time scaling T of one fixed rest-to-rest law
  s = L σ(t / T) (σ the quintic 10τ³ - 15τ⁴ + 6τ⁵) that respects the limits, by bisection;
  TOPP's time must not exceed it. The same bisection on TOPP's own profile (speeding it up
  by 1/λ) finds no λ < 1.
- `reference_time`: forward-backward integration of the phase plane on a fine grid (max
  acceleration forward from rest, max deceleration backward from rest, each clipped at the
  maximum-velocity curve, the profile their minimum): a method apart from TOPP-RA's LPs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.cycle.path import MIN_BLEND_M, STRAIGHT_TOL
from hexa_pin.cycle.task import Task
from hexa_pin.cycle.timing import CycleResult, PathDynamics, path_dynamics, speed_bound, task_path
from hexa_pin.families.hexa.design import Design

Array = NDArray[np.float64]

#: Bisection steps of the checks: 2⁻⁶⁰ of the bracket, rounding.
BISECTIONS = 60
#: Extra points of the reference across each corner: 0.1 % of its blend's length apart,
#: finer than any TOPP grid there.
REFERENCE_BLEND_POINTS = 2001
#: RK4 steps per solver interval in the replay.
REPLAY_SUBSTEPS = 4


def _limit_ratio(dyn: PathDynamics, sdd: Array, sd2: Array, task: Task) -> Array:
    """max over motors of |τ|/τ_peak and |θ̇|/ω_max at each sample (M,)."""
    tau = np.abs(dyn.torque(sdd, sd2)) / task.motor.peak_torque_Nm
    speed = np.abs(dyn.dtheta) * np.sqrt(np.maximum(sd2, 0.0))[:, None] / \
        task.motor.max_speed_rad_s
    return np.maximum(tau.max(axis=1), speed.max(axis=1))


def _between(result: CycleResult, sub: int) -> tuple[Array, Array, Array]:
    """s, ṡ², s̈ at `sub` - 1 points inside each interval of the result's profile."""
    s, sd, sdd = result.s, result.sd, result.sdd
    frac = np.arange(1, sub) / sub
    ds = np.diff(s)[:, None] * frac
    x = sd[:-1, None] ** 2 + 2.0 * sdd[:, None] * ds
    return (s[:-1, None] + ds).ravel(), np.maximum(x, 0.0).ravel(), \
        np.repeat(sdd, sub - 1)


@dataclass(frozen=True)
class Overshoot:
    """The largest excess over the limits, as a fraction (0.01 = 1 % over; negative: the
    margin), at the grid points (both ends of each interval, with that interval's s̈) and
    between them."""

    at_grid: float
    between: float


def overshoot(design: Design, task: Task, result: CycleResult, sub: int = 10) -> Overshoot:
    """Torques and speeds of `result`'s profile against the task's limits (see module)."""
    path = task_path(task)
    s, sd, sdd = result.s, result.sd, result.sdd
    # each interval's end from its own side: arriving at a stop, the incoming segment's
    starts = path_dynamics(design, task, path.sample(s[:-1]))
    ends = path_dynamics(design, task, path.sample(s[1:], side="left"))
    grid = float(max(np.max(_limit_ratio(starts, sdd, sd[:-1] ** 2, task)),
                     np.max(_limit_ratio(ends, sdd, sd[1:] ** 2, task)))) - 1.0
    si, xi, ui = _between(result, sub)
    inner = path_dynamics(design, task, path.sample(si))
    return Overshoot(grid, float(np.max(_limit_ratio(inner, ui, xi, task))) - 1.0)


def _quintic(tau: Array) -> tuple[Array, Array, Array]:
    return (10 * tau**3 - 15 * tau**4 + 6 * tau**5, 30 * tau**2 - 60 * tau**3 + 30 * tau**4,
            60 * tau - 180 * tau**2 + 120 * tau**3)


def _bisect(ok: Callable[[float], bool], lo: float, hi: float) -> float:
    """The least value in [lo, hi] where the monotone predicate `ok` holds (ok(hi))."""
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi


def scaling_bisection(design: Design, task: Task, samples: int = 2001) -> float:
    """The least duration T [s] of the quintic rest-to-rest law s = L σ(t/T) on the task's
    path that keeps every torque and speed within the limits at `samples` points."""
    path = task_path(task)
    tau = np.linspace(0.0, 1.0, samples)
    sig, dsig, ddsig = _quintic(tau)
    length = path.length
    dyn = path_dynamics(design, task, path.sample(length * sig))

    def ok(duration: float) -> bool:
        sd = length * dsig / duration
        sdd = length * ddsig / duration**2
        return bool(np.max(_limit_ratio(dyn, sdd, sd**2, task)) <= 1.0)

    hi = 1.0
    while not ok(hi):
        hi *= 2.0
    return _bisect(ok, 0.0, hi)


def profile_speedup(design: Design, task: Task, result: CycleResult, sub: int = 10) -> float:
    """The least λ with which `result`'s profile run λ times as long (λ < 1: faster) keeps
    the limits at the grid points and between them: TOPP's own profile admits no λ < 1
    beyond the limits' tolerance."""
    path = task_path(task)
    si, xi, ui = _between(result, sub)
    s = np.concatenate([result.s[:-1], si])
    x = np.concatenate([result.sd[:-1] ** 2, xi])
    u = np.concatenate([result.sdd, ui])
    dyn = path_dynamics(design, task, path.sample(s))
    return _bisect(lambda lam: bool(np.max(_limit_ratio(dyn, u / lam**2, x / lam**2,
                                                        task)) <= 1.0), 0.5, 2.0)


def _accel_range(A: Array, B: Array, C: Array, x: Array | float,
                 peak: float) -> tuple[Array, Array]:
    """[s̈_min, s̈_max] (M,) with |A s̈ + B x + C| <= peak on every motor, at samples (M, 6)
    with ṡ² = x (M,) (empty where lo > hi)."""
    a = A
    rest = B * np.asarray(x)[..., None] + C
    with np.errstate(divide="ignore", invalid="ignore"):
        lo = np.where(a > 0, (-peak - rest) / a, (peak - rest) / a)
        hi = np.where(a > 0, (peak - rest) / a, (-peak - rest) / a)
    still = a == 0.0  # no inertia along the path on this motor: τ = rest must hold itself
    fits = np.abs(rest) <= peak
    lo = np.where(still, np.where(fits, -np.inf, np.inf), lo)
    hi = np.where(still, np.where(fits, np.inf, -np.inf), hi)
    return np.max(lo, axis=-1), np.min(hi, axis=-1)


def max_velocity_curve(dyn: PathDynamics, peak: float, top: Array) -> Array:
    """The largest ṡ² (M,) at each sample at which some s̈ keeps every torque within the
    peak, capped at `top` (the speed limit's), by bisection (the feasible ṡ² at a point
    form an interval from 0)."""
    lo, hi = np.zeros_like(top), top.copy()
    r = _accel_range(dyn.A, dyn.B, dyn.C, hi, peak)
    done = r[0] <= r[1]
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        r = _accel_range(dyn.A, dyn.B, dyn.C, mid, peak)
        ok = r[0] <= r[1]
        lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
    return np.where(done, top, lo)


def reference_grid(task: Task, grid: int) -> Array:
    """s (M,) [m]: `grid` uniform intervals over the path, with REFERENCE_BLEND_POINTS
    more across every corner (its blend, or MIN_BLEND_M either side of a stop), so that
    no blend's curvature falls between two points however small it is."""
    path = task_path(task)
    corners = np.cumsum(path.lengths)[:-1]
    d = path.blend_m or MIN_BLEND_M
    near = (corners[:, None] + np.linspace(-d, d, REFERENCE_BLEND_POINTS)[None, :]).ravel()
    return np.unique(np.clip(np.concatenate([np.linspace(0.0, path.length, grid + 1), near]),
                             0.0, path.length))


def reference_time(design: Design, task: Task, grid: int = 20000) -> float:
    """The way there's minimum time [s] by forward-backward phase-plane integration on a
    grid of `grid` intervals and more in the corners (`reference_grid`; module doc),
    without RMS limit or rests. Where the path's tangent jumps (an unblended corner),
    the maximum-velocity curve is 0: no speed turns it."""
    path = task_path(task)
    s = reference_grid(task, grid)
    grid = len(s) - 1
    after = path.sample(s)
    dyn = path_dynamics(design, task, after)
    before = path.sample(s, side="left")
    arrive = path_dynamics(design, task, before)  # the backward pass arrives from behind
    peak = task.motor.peak_torque_Nm
    top = speed_bound(dyn, task.motor.max_speed_rad_s)
    jump = np.linalg.norm(after.dx - before.dx, axis=1) + np.linalg.norm(
        after.dw - before.dw, axis=1) > STRAIGHT_TOL
    mvc = np.where(jump, 0.0, max_velocity_curve(dyn, peak, top))
    delta = np.diff(s)
    fwd = np.zeros_like(s)
    for k in range(grid):
        up = _accel_range(dyn.A[k], dyn.B[k], dyn.C[k], fwd[k], peak)[1]
        fwd[k + 1] = min(mvc[k + 1], fwd[k] + 2.0 * delta[k] * float(up))
    bwd = np.zeros_like(s)
    for k in range(grid, 0, -1):
        down = _accel_range(arrive.A[k], arrive.B[k], arrive.C[k], bwd[k], peak)[0]
        bwd[k - 1] = min(mvc[k - 1], bwd[k] - 2.0 * delta[k - 1] * float(down))
    sd = np.sqrt(np.maximum(np.minimum(fwd, bwd), 0.0))
    return float(np.sum(2.0 * delta / (sd[1:] + sd[:-1])))
