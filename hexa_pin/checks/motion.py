"""Full actuator torques along a platform motion, and what the paper's τ = M θ̈ leaves out.

The dynamic index (eqs. 54-58) keeps only the inertial term. Along a sampled straight move
of the platform (constant orientation, trapezoidal speed profile) this module computes,
with Pinocchio's closed-chain model:

- the consistent joint motion: q̇ = S_x ν and q̈ = S_x ν̇ + drift, with the platform's
  free-flyer rates ν as independent coordinates, so θ̇, θ̈ are exact (no finite differences);
- τ = Sᵀ rnea(q, q̇, q̈) (S the actuated null-space map), split as
  τ = (Sᵀ M S) θ̈ + τ_velocity + τ_gravity;
- a second route: `constraintDynamics` driven by τ must give back θ̈.

Ratios are peak over the motion of max_i |term_i| divided by the peak of max_i |(M θ̈)_i|.
The analytic route to the same torques is `hexa_pin.families.hexa.inverse_dynamics.torque_terms`
(tested equal).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import HexaPinError, InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.kinematics import check_rotations
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY as LOADS_DEFAULT_GRAVITY
from hexa_pin.families.hexa.paper import PAPER_BOX

if TYPE_CHECKING:
    from hexa_pin.families.hexa.model.pinocchio_model import HexaModel

Array = NDArray[np.float64]

#: Default move: opposite corners of the paper's workspace cube (base frame, [m]).
CORNER_START, CORNER_END = PAPER_BOX
#: Default profile: 1 m/s cruise, 10 m/s² ramps, typical of a fast pick-and-place Hexa.
DEFAULT_SPEED = 1.0
DEFAULT_ACCEL = 10.0
DEFAULT_SAMPLES = 41
#: The package's mounting convention (`hexa_pin.families.hexa.loads`): ceiling-mounted, gravity +z.
DEFAULT_GRAVITY = LOADS_DEFAULT_GRAVITY


@dataclass(frozen=True)
class Profile:
    """Path parameter s(t) [m] of a trapezoidal (or triangular) speed profile."""

    t: Array
    s: Array
    ds: Array
    dds: Array


def check_move(**values: float) -> None:
    """Refuse any of a move's sizes (distance, speed, accel) that is not finite and > 0."""
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0.0):
            raise InvalidInputError(f"{name}={value!r} of the move must be a finite number > 0")


def trapezoid(distance: float, speed: float, accel: float, samples: int) -> Profile:
    """Rest-to-rest profile over `distance` with cruise `speed` and ramps of ±`accel`.

    Too short a move for the cruise speed gets a triangular profile (peak sqrt(d a)).
    """
    check_move(distance=distance, speed=speed, accel=accel)
    if samples < 3:
        raise InvalidInputError(f"samples={samples} must be >= 3")
    peak = min(speed, math.sqrt(distance * accel))
    t_ramp = peak / accel
    t_cruise = (distance - peak * t_ramp) / peak
    total = 2.0 * t_ramp + t_cruise
    t = np.linspace(0.0, total, samples)
    up, down = t < t_ramp, t > t_ramp + t_cruise
    ds = np.where(up, accel * t, np.where(down, accel * (total - t), peak))
    dds = np.where(up, accel, np.where(down, -accel, 0.0))
    tail = total - t
    s = np.where(
        up,
        0.5 * accel * t**2,
        np.where(down, distance - 0.5 * accel * tail**2, 0.5 * peak * t_ramp + peak * (t - t_ramp)),
    )
    return Profile(t, s, ds, dds)


@dataclass(frozen=True)
class MotionTorques:
    """Per sample (N, 6): motor motion and torque terms [N m]; scalars summarise."""

    profile: Profile
    theta: Array
    theta_dot: Array
    theta_ddot: Array
    tau: Array  # full actuator torques
    tau_inertial: Array  # (Sᵀ M S) θ̈, what the paper keeps
    tau_velocity: Array  # Coriolis/centrifugal, incl. the closures' velocity drift
    tau_gravity: Array
    neglected_ratio: float  # peak |τ_velocity + τ_gravity| / peak |M θ̈|
    velocity_ratio: float
    gravity_ratio: float
    roundtrip_max_err: float  # |θ̈ from constraintDynamics(τ) - θ̈| / peak |θ̈|
    speed: float
    accel: float
    start: tuple[float, ...]
    end: tuple[float, ...]
    gravity: tuple[float, ...]


def _peak(a: Array) -> float:
    return float(np.max(np.abs(a)))


def straight_move_torques(
    design: Design | HexaModel,
    start: ArrayLike = CORNER_START,
    end: ArrayLike = CORNER_END,
    speed: float = DEFAULT_SPEED,
    accel: float = DEFAULT_ACCEL,
    samples: int = DEFAULT_SAMPLES,
    rotation: ArrayLike | None = None,
    gravity: ArrayLike = DEFAULT_GRAVITY,
) -> MotionTorques:
    """Torques along a straight platform move at constant orientation (see module doc)."""
    import pinocchio as pin  # lazy: the CLI reads this module's defaults at start-up

    from hexa_pin.closedchain import constrained as cc
    from hexa_pin.families.hexa.model.pinocchio_model import assemble, build_hexa

    hexa = build_hexa(design) if isinstance(design, Design) else design
    chain = hexa.chain
    x0, x1 = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    g = np.asarray(gravity, dtype=float)
    if x0.shape != (3,) or x1.shape != (3,) or g.shape != (3,):
        raise InvalidInputError("start, end and gravity must be 3-vectors")
    R = check_rotations(rotation, ())
    distance = float(np.linalg.norm(x1 - x0))
    profile = trapezoid(distance, speed, accel, samples)
    u = (x1 - x0) / distance
    qs = assemble(hexa, x0 + profile.s[:, None] * u, np.broadcast_to(R, (samples, 3, 3)))
    ff = np.arange(hexa.platform_v, hexa.platform_v + 6)
    act = chain.actuated_v
    rows: dict[str, list[Array]] = {k: [] for k in ("th", "dth", "ddth", "tau", "in", "vel", "rt")}
    saved = pin.Motion(chain.model.gravity)
    chain.model.gravity = pin.Motion(g, np.zeros(3))
    try:
        for q, ds, dds in zip(qs, profile.ds, profile.dds, strict=True):
            # free-flyer rates are in platform axes; ω = 0, so d/dt(Rᵀ ẋ) = Rᵀ ẍ
            nu = np.concatenate([R.T @ (ds * u), np.zeros(3)])
            dnu = np.concatenate([R.T @ (dds * u), np.zeros(3)])
            v = cc.null_space_map(chain, q, ff) @ nu
            a = cc.consistent_acceleration(chain, q, v, dnu, ff)
            S = cc.null_space_map(chain, q)
            tau = cc.actuator_forces(chain, q, v, a)
            tau_nog = cc.actuator_forces(chain, q, v, a, with_gravity=False)
            inertial = cc.reduced_mass(chain, q, S) @ a[act]
            ddq = cc.constrained_accelerations(chain, q, v, cc.actuated_torque_vector(chain, tau))
            for key, val in zip(
                rows,
                (q[hexa.motor_q], v[act], a[act], tau, inertial, tau_nog - inertial, ddq[act]),
                strict=True,
            ):
                rows[key].append(val)
    finally:
        chain.model.gravity = saved
    arr = {k: np.array(v) for k, v in rows.items()}
    grav = arr["tau"] - arr["in"] - arr["vel"]
    peak_in = _peak(arr["in"])
    return MotionTorques(
        profile=profile,
        theta=arr["th"],
        theta_dot=arr["dth"],
        theta_ddot=arr["ddth"],
        tau=arr["tau"],
        tau_inertial=arr["in"],
        tau_velocity=arr["vel"],
        tau_gravity=grav,
        neglected_ratio=_peak(arr["vel"] + grav) / peak_in,
        velocity_ratio=_peak(arr["vel"]) / peak_in,
        gravity_ratio=_peak(grav) / peak_in,
        roundtrip_max_err=_peak(arr["rt"] - arr["ddth"]) / _peak(arr["ddth"]),
        speed=float(speed),
        accel=float(accel),
        start=tuple(float(c) for c in x0),
        end=tuple(float(c) for c in x1),
        gravity=tuple(float(c) for c in g),
    )


def worst_move(
    designs: Sequence[Design], motion: dict[str, Any] | None
) -> tuple[MotionTorques | None, int]:
    """The corner-to-corner move (`motion`: speed, accel) of the design whose neglected
    torques weigh most, and how many designs could make the move."""
    ratios = []
    for design in designs:
        try:
            ratios.append(straight_move_torques(design, **dict(motion or {})))
        except HexaPinError:
            continue  # this design cannot make the corner-to-corner move
    worst = max(ratios, key=lambda m: m.neglected_ratio) if ratios else None
    return worst, len(ratios)


def move_summary(m: MotionTorques | None, designs: int) -> dict[str, Any]:
    """`worst_move`'s move as JSON for verify's report."""
    if m is None:
        return {"designs": 0}
    return {
        "path": "straight line, constant orientation",
        "start": list(m.start),
        "end": list(m.end),
        "profile": "trapezoidal speed (rest to rest)",
        "speed": m.speed,
        "accel": m.accel,
        "samples": len(m.profile.t),
        "duration": float(m.profile.t[-1]),
        "gravity": list(m.gravity),
        "designs": designs,
        "ratio_definition": "peak over samples of max_i |tau_i - (M theta_ddot)_i| / peak of "
        "max_i |(M theta_ddot)_i|; worst design",
    }
