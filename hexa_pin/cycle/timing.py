"""The minimum cycle time of a design on a task: time-optimal along the path, motor-limited.

Along the task's C² path X(s) (`hexa_pin.cycle.path`), the platform moves with v = X' ṡ,
a = X' s̈ + X'' ṡ² (and ω = w' ṡ, ω̇ = w' s̈ + w'' ṡ²). The motor torques of the full
dynamics (`inverse_dynamics`: inertia, velocity terms, gravity, payload) are linear in the
platform's acceleration and quadratic in its velocity, hence

    τ(s) = A(s) s̈ + B(s) ṡ² + C(s),

with, from three calls of the inverse dynamics per grid point (batched into one):
C = τ(X, 0, 0) (gravity), A = τ(X, 0, X') - C, B = τ(X, X', X'') - C. The rotor inertia J_r
adds J_r θ̈ = J_r (θ' s̈ + θ'' ṡ²) to A and B. The speed limit |θ'_i| ṡ <= ω_max bounds ṡ².
TOPP-RA (`toppra`, the reference solver for exactly these second-order constraints) gives
the fastest rest-to-rest ṡ(s) on a grid of the path; the motion time is Σ 2Δs/(ṡ_i + ṡ_i+1)
(constant s̈ on each interval).

The way back (`back: true`) is the same path run backwards: the torques are even in the
velocity (no friction is modelled) and the limits symmetric, so its fastest time equals
the way there (tested). An RMS limit, if given, is met by slowing the time-optimal motion
uniformly (time scale λ >= 1, torques C + (τ - C)/λ²): a feasible cycle, so an upper bound of
the RMS-limited optimum.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.cycle.path import MIN_BLEND_INTERVALS, BlendedPath, PathSamples
from hexa_pin.cycle.rms import rms_scale
from hexa_pin.cycle.task import Task
from hexa_pin.errors import HexaPinError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.loads import Payload
from hexa_pin.families.hexa.motion import motor_motion

Array = NDArray[np.float64]

#: Grid intervals along the path by default: the refinement table in tools/README.md
#: (tools/cycle_checks.py) shows the cycle time converged there to the stated tolerance.
DEFAULT_GRID = 100
#: A grid point is where a limit binds when its torque or speed is within this fraction of
#: the limit: the solver's active constraints sit there to rounding, free ones far below.
BIND_TOL = 1e-3
#: ṡ² bound where no motor moves with the path (θ' = 0) [m²/s²]: beyond any real speed,
#: finite so that the solver's arithmetic stays finite.
FREE_SPEED_BOUND = 1e8
#: The most grid intervals: 0.07 % from the converged time at 800 (tools/README.md); beyond
#: this, seconds per design and memory for nothing.
MAX_GRID = 20000
#: Grid density in the corner blends relative to the straight parts: the torque changes
#: fastest there (the curvature rises from 0); 4 brought the overshoot between grid points
#: at 100 intervals from 4 % to 0.3-0.4 % on the shipped tasks (tools/README.md).
BLEND_DENSITY = 4.0


@dataclass(frozen=True)
class Segment:
    """A stretch of the path [s0, s1] [m] and of the way there [t0, t1] [s] where one kind
    of limit binds: `limit` 'torque', 'speed' or 'rms' (the RMS limit, over the whole
    cycle), `motors` those at it (1-based)."""

    limit: str
    motors: tuple[int, ...]
    s0: float
    s1: float
    t0: float
    t1: float


@dataclass(frozen=True)
class CycleResult:
    """A design's minimum cycle time on a task, and its profiles along the way there.

    cycle_time [s]: the way there (and back), plus the rests; picks_per_minute = 60 /
    cycle_time. An infeasible design has feasible False, reason naming why, cycle_time inf
    and picks_per_minute 0 (never NaN). Profiles on the solver's grid (N + 1 points):
    s [m], t [s], sd = ṡ [m/s]; sdd (N,) [m/s²] per interval; torque, speed (N + 1, 6)
    [N m], [rad/s] (a point's torque with the s̈ of the interval it starts, the last with
    the last interval's). Per motor (6,): peak_torque, rms_torque (over the cycle, rests
    included), peak_speed. binding (N + 1,) the limit active at each point ('' none),
    segments the runs of one limit. time_scale >= 1 is the RMS limit's slow-down.
    ik_dynamics_ms, solver_ms: the time spent on IK and dynamics and in TOPP-RA.
    """

    feasible: bool
    reason: str
    cycle_time: float
    picks_per_minute: float
    move_time: float
    time_scale: float
    s: Array
    t: Array
    sd: Array
    sdd: Array
    torque: Array
    speed: Array
    peak_torque: Array
    rms_torque: Array
    peak_speed: Array
    binding: tuple[str, ...]
    segments: tuple[Segment, ...]
    ik_dynamics_ms: float
    solver_ms: float


@dataclass(frozen=True)
class PathDynamics:
    """τ = A s̈ + B ṡ² + C (M, 6) [N m per m/s², per m²/s², N m] and θ' (M, 6) [rad/m],
    θ'' [rad/m²] at path samples."""

    samples: PathSamples
    A: Array
    B: Array
    C: Array
    dtheta: Array
    ddtheta: Array

    def torque(self, sdd: Array, sd2: Array) -> Array:
        """τ (M, 6) at path accelerations s̈ (M,) and squared speeds ṡ² (M,)."""
        return self.A * sdd[:, None] + self.B * sd2[:, None] + self.C


def task_payload(task: Task) -> Payload | None:
    """The task's payload as the inverse dynamics takes it (None without mass)."""
    p = task.payload
    if p.mass_kg == 0.0 and not np.any(p.inertia):
        return None
    return Payload(mass=p.mass_kg, com=p.com_m, inertia=p.inertia_kg_m2)  # type: ignore[arg-type]


def path_dynamics(design: Design, task: Task, samples: PathSamples) -> PathDynamics:
    """A, B, C and θ', θ'' at path samples (see the module doc: three inverse-dynamics
    calls, batched into one of the compiled kernel, `hexa_pin.indices.fast_torque`, the
    same torques as `hexa_pin.inverse_dynamics` to 1e-10). Raises UnreachablePoseError /
    SingularPoseError (from `inverse_dynamics`, which names the pose) off the design's reach."""
    from hexa_pin.families.hexa.geometry import Geometry
    from hexa_pin.indices.fast_torque import fast_torques

    m = len(samples.s)
    zero = np.zeros((m, 3))
    turning = samples.turning or not np.array_equal(samples.rotation[0], np.eye(3))
    # with the identity all along, the rotations and zero rates need no checking
    rot = samples.rotation if turning else None
    dw, ddw = (samples.dw, samples.ddw) if turning else (None, None)
    x3 = np.concatenate([samples.x] * 3)
    rot3 = np.concatenate([samples.rotation] * 3) if turning else None
    # per sample [v, ω, a, α]: at rest (C), accelerating along the path (A + C), moving
    # along it at unit speed with no path acceleration (B + C)
    motions = np.concatenate([
        np.zeros((m, 12)),
        np.concatenate([zero, zero, samples.dx, samples.dw], axis=1),
        np.concatenate([samples.dx, samples.dw, samples.ddx, samples.ddw], axis=1),
    ])
    payload = task_payload(task)
    geom = Geometry.of(design)
    batch = Geometry(**{f.name: np.asarray(getattr(geom, f.name))[None]
                        for f in dataclasses.fields(Geometry)})
    tau, regular = fast_torques(batch, x3, rot3, motions,
                                gravity=task.gravity_m_s2, payload=payload)
    if not np.all(regular):  # let the numpy route name the pose and the reason
        bad = ~regular[0]
        inverse_dynamics(design, x3[bad], motions[bad, :3], motions[bad, 6:9],
                         rotations=None if rot3 is None else rot3[bad],
                         omega=motions[bad, 3:6], alpha=motions[bad, 9:],
                         gravity=task.gravity_m_s2, payload=payload)
    tau = tau[0]
    C, A, B = tau[:m], tau[m:2 * m] - tau[:m], tau[2 * m:] - tau[:m]
    _, dth, ddth = motor_motion(geom, samples.x, samples.dx, samples.ddx, rotations=rot,
                                omega=dw, alpha=ddw)
    jr = task.motor.rotor_inertia_kg_m2
    return PathDynamics(samples, A + jr * dth, B + jr * ddth, C, dth, ddth)


def speed_bound(dyn: PathDynamics, max_speed: float) -> Array:
    """The largest ṡ² (M,) [m²/s²] with every |θ'_i| ṡ <= max_speed."""
    worst = np.max(np.abs(dyn.dtheta), axis=1)
    with np.errstate(divide="ignore"):
        bound = np.where(worst > 0.0, (max_speed / np.where(worst > 0, worst, 1.0))**2, np.inf)
    return np.minimum(bound, FREE_SPEED_BOUND)


def gravity_fault(dyn: PathDynamics, peak: float) -> str:
    """Why no speed at all satisfies the torque limit ('' if the rest holds): gravity
    (with the payload) alone needs more than the peak torque somewhere on the path."""
    need = np.abs(dyn.C)
    k, motor = np.unravel_index(int(np.argmax(need)), need.shape)
    if need[k, motor] < peak:
        return ""
    return (f"gravity alone needs {need[k, motor]:.4g} N m on motor {motor + 1} at "
            f"s={dyn.samples.s[k]:.4g} m of the path, above the peak torque {peak:g} N m")


def _times(grid: Array, sd: Array) -> Array:
    """t (N + 1,) [s] at the grid points of the profile ṡ (constant s̈ per interval)."""
    mean = sd[1:] + sd[:-1]
    if np.any(mean <= 0.0):
        k = int(np.flatnonzero(mean <= 0.0)[0])
        raise HexaPinError(f"the motion stalls on the path at s={grid[k]:.4g} m (ṡ = 0)")
    return np.concatenate([[0.0], np.cumsum(2.0 * np.diff(grid) / mean)])


def _binding(dyn: PathDynamics, torque: Array, end_torque: Array, x: Array,
             task: Task) -> tuple[str, ...]:
    """Per grid point, the limit that binds there ('' none), as 'torque 1,2' or 'speed 3':
    the kind and the motors within BIND_TOL of it (the torque first: it binds the
    acceleration, the speed only the speed). The torque binds at a point when it does at
    either interval's end there: `torque` (N + 1, 6) with the s̈ of the interval a point
    starts, `end_torque` (N, 6) at each interval's end with its own s̈ (the solver holds the
    limit at both ends; where ṡ² changes fast, after a stop, one end alone may bind)."""
    peak = task.motor.peak_torque_Nm * (1.0 - BIND_TOL)
    tau_at = np.abs(torque) >= peak
    tau_at[1:] |= np.abs(end_torque) >= peak
    speed_at = np.abs(dyn.dtheta) * np.sqrt(x)[:, None] >= \
        task.motor.max_speed_rad_s * (1.0 - BIND_TOL)
    names = {}
    labels = []
    for k in range(len(x)):
        kind, at = ("torque", tau_at[k]) if tau_at[k].any() else ("speed", speed_at[k])
        key = (kind, at.tobytes())
        if key not in names:
            motors = np.flatnonzero(at)
            names[key] = f"{kind} {','.join(str(m + 1) for m in motors)}" if motors.size else ""
        labels.append(names[key])
    return tuple(labels)


def _segments(labels: tuple[str, ...], s: Array, t: Array) -> tuple[Segment, ...]:
    """Runs of grid points where the same kind of limit binds, with the union of the
    motors at it over the run."""
    kinds = [label.split(" ")[0] for label in labels]
    out: list[Segment] = []
    start = 0
    for k in range(1, len(labels) + 1):
        if k == len(labels) or kinds[k] != kinds[start]:
            if kinds[start]:
                motors = sorted({int(m) for label in labels[start:k]
                                 for m in label.split(" ")[1].split(",")})
                out.append(Segment(kinds[start], tuple(motors), float(s[start]),
                                   float(s[k - 1]), float(t[start]), float(t[k - 1])))
            start = k
    return tuple(out)


def infeasible(reason: str, ik_ms: float = 0.0, solver_ms: float = 0.0) -> CycleResult:
    """The result of a design that cannot do the cycle: cycle_time inf, 0 picks/min."""
    empty = np.zeros(0)
    none6 = np.full(6, np.inf)
    return CycleResult(False, reason, math.inf, 0.0, math.inf, 1.0, empty, empty, empty,
                       empty, np.zeros((0, 6)), np.zeros((0, 6)), none6, none6, none6, (), (),
                       ik_ms, solver_ms)


def cycle_time(design: Design, task: Task, grid: int = DEFAULT_GRID,
               scheme: str | None = None) -> CycleResult:
    """The minimum cycle time of `design` on `task` with the task's motors.

    Args:
        design: the Design (its mass model, as the rest of hexa-pin).
        task: a validated Task (`load_task`): path, payload, gravity, motor limits.
        grid: intervals of the solver's grid along the path (`BlendedPath.grid`: a point
            at every waypoint and blend end, BLEND_DENSITY times as dense in the blends, at
            least MIN_BLEND_INTERVALS in each; an unblended corner is a stop).
        scheme: TOPP-RA's discretisation, "interpolation" (default) or "collocation".

    Returns:
        a `CycleResult`: `cycle_time` [s], `picks_per_minute`, the profiles and which limit
        binds where. A design that cannot do the cycle (path out of its reach or through a
        singularity, gravity beyond the peak torque or the RMS limit) gets feasible False
        with the reason, cycle_time inf: this function raises for no design.

    Raises:
        InvalidInputError: grid not an integer in [2, MAX_GRID] or too few for the path's
        pieces, or a task path that is no path (coinciding waypoints, overlapping blends, a
        blend below the smallest), for every design alike.
    """
    from hexa_pin.cycle import topp
    from hexa_pin.errors import InvalidInputError

    if isinstance(grid, bool) or not isinstance(grid, int | np.integer):
        raise InvalidInputError(f"grid={grid!r} must be an integer number of intervals")
    if not 2 <= grid <= MAX_GRID:
        raise InvalidInputError(f"grid={grid} intervals is outside [2, {MAX_GRID}]")
    path = task_path(task)
    s = path.grid(grid, BLEND_DENSITY, MIN_BLEND_INTERVALS)
    stops = np.searchsorted(s, path.corner_stops)  # grid points, at rest (path.grid)
    t0 = time.perf_counter()
    try:
        dyn = path_dynamics(design, task, path.sample(s))
        # arriving at a stop, the torque is the incoming segment's (the tangent jumps there)
        arrive = path_dynamics(design, task, path.sample(s[stops], side="left")) \
            if stops.size else None
    except HexaPinError as exc:
        return infeasible(str(exc), 1e3 * (time.perf_counter() - t0))
    ik_ms = 1e3 * (time.perf_counter() - t0)
    fault = gravity_fault(dyn, task.motor.peak_torque_Nm)
    if fault:
        return infeasible(fault, ik_ms)
    xmax = speed_bound(dyn, task.motor.max_speed_rad_s)
    topp.load()  # toppra's first import is not the solver's time
    t1 = time.perf_counter()
    try:
        sd, sdd = topp.solve(s, dyn.A, dyn.B, dyn.C, task.motor.peak_torque_Nm, xmax,
                             scheme or topp.DEFAULT_SCHEME, stops,
                             None if arrive is None else (arrive.A, arrive.B))
        t = _times(s, sd)
    except HexaPinError as exc:
        return infeasible(str(exc), ik_ms, 1e3 * (time.perf_counter() - t1))
    solver_ms = 1e3 * (time.perf_counter() - t1)
    ends = dyn.A[1:].copy(), dyn.B[1:].copy()
    if arrive is not None:
        ends[0][stops - 1], ends[1][stops - 1] = arrive.A, arrive.B
    return _result(dyn, task, sd, sdd, t, ends, ik_ms, solver_ms)


def checked_task(data: object, source: str = "the run's task") -> Task:
    """The Task of task data (`Task.to_dict`, as run.json stores it) with its path built:
    ModelFileError for bad data, InvalidInputError for coinciding waypoints or overlapping
    blends, before any design is scored."""
    from hexa_pin.cycle.task import task_from_dict

    task = task_from_dict(data, source)
    task_path(task)
    return task


@functools.lru_cache(maxsize=8)  # an optimiser asks for the same task's path every time
def task_path(task: Task) -> BlendedPath:
    """The task's C² path (raises InvalidInputError for coinciding waypoints or
    overlapping blends)."""
    p = task.path
    return BlendedPath.build(p.waypoints_m, p.orientations_deg, p.blend_m)


def _result(dyn: PathDynamics, task: Task, sd: Array, sdd: Array, t: Array,
            ends: tuple[Array, Array], ik_ms: float, solver_ms: float) -> CycleResult:
    s = dyn.samples.s
    u = np.concatenate([sdd, sdd[-1:]])
    torque = dyn.torque(u, sd**2)
    end_torque = ends[0] * sdd[:, None] + ends[1] * (sd[1:] ** 2)[:, None] + dyn.C[1:]
    labels = _binding(dyn, torque, end_torque, sd**2, task)
    try:
        lam, rms = rms_scale(dyn, task, sd, sdd, t, ends)
    except HexaPinError as exc:
        return infeasible(str(exc), ik_ms, solver_ms)
    limit_rms = task.motor.rms_torque_Nm or math.inf
    if lam > 1.0:  # slowed uniformly: the RMS limit binds over the whole cycle
        torque = dyn.C + (torque - dyn.C) / lam**2
        sd, sdd, t = sd / lam, sdd / lam**2, t * lam
        labels = tuple("rms " + ",".join(str(m + 1) for m in
                                          np.flatnonzero(rms >= limit_rms * (1.0 - BIND_TOL)))
                       for _ in labels)
    move = float(t[-1])
    total = move * (2.0 if task.path.back else 1.0) + task.path.stops * task.path.dwell_s
    speed = dyn.dtheta * sd[:, None]
    return CycleResult(
        feasible=True, reason="", cycle_time=total, picks_per_minute=60.0 / total,
        move_time=move, time_scale=lam, s=s, t=t, sd=sd, sdd=sdd, torque=torque, speed=speed,
        peak_torque=np.max(np.abs(torque), axis=0), rms_torque=rms,
        peak_speed=np.max(np.abs(speed), axis=0), binding=labels,
        segments=_segments(labels, s, t), ik_dynamics_ms=ik_ms, solver_ms=solver_ms)
