"""Peak motor torque over a workspace for the worst motion at a given speed and acceleration.

A motion spec bounds the platform's speed |v| <= V and acceleration |a| <= A (translation at
the workspace's orientations: ω = α = 0, as a pick-and-place Hexa moves), with a payload and
gravity. At a pose, motor i's torque is (`hexa_pin.families.hexa.inverse_dynamics`, in platform
coordinates)

    τ_i(v, a) = g_iᵀ a + vᵀ Q_i v + G_i

with g_i the inertial row (M J's translation columns, payload included), Q_i the symmetric
quadratic form of the velocity terms (M J̇ Ẋ + τ_v: everything quadratic in the platform's
velocity) and G_i the gravity term. Since v and a can point anywhere at an instant (a curved
path through the pose), the worst case is found exactly, without sampling directions:

    max_{|v|<=V, |a|<=A} |τ_i| = A |g_i| + max(|G_i + V² max(λ_max, 0)|, |G_i + V² min(λ_min, 0)|)

with λ_max, λ_min the extreme eigenvalues of Q_i: the linear term is largest along ±g_i, the
quadratic one along an extreme eigenvector (or at v = 0 when that eigenvalue has the wrong
sign), and the acceleration takes the sign of the rest. g_i, Q_i and G_i come from ten
torque evaluations per pose (Q_i by polarisation: τ at v = e_j and e_j + e_k), each exact,
so the peak is exact to rounding; a test checks it against a dense sampling of directions.
The peak is the largest over the regular poses and the six motors; its shares split it into
the inertial, velocity and gravity terms (they sum to 1; gravity's is negative where it helps).
The bodies are the exact model's (rods' spin included) whatever an IndexSettings' mass_model:
these are the motors' torques, not an index.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError, UnreachablePoseError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.inverse_dynamics import UJOINT_SINGULAR_TOL, torques_at
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY, NO_PAYLOAD, Payload, check_gravity
from hexa_pin.families.hexa.motion import PlatformMotion
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices.reference import regular_mask

Array = NDArray[np.float64]

#: Far beyond a Hexa's (the fastest reach ~10 m/s and ~150 m/s²); larger is a unit mistake.
MAX_SPEED = 1e3  # [m/s]
MAX_ACCEL = 1e5  # [m/s²]
BACKENDS = ("numpy", "numba")

_E = np.eye(3)
_PAIRS = ((0, 1), (0, 2), (1, 2))
#: The nine motion samples of a pose with gravity off: a = e_j, v = e_j, v = e_j + e_k.
_BASIS = np.concatenate(
    [
        np.concatenate([np.zeros((3, 3)), _E], axis=1),
        np.concatenate([_E, np.zeros((3, 3))], axis=1),
        np.array([np.r_[_E[j] + _E[k], np.zeros(3)] for j, k in _PAIRS]),
    ]
)  # (9, 6): v, a


@dataclass(frozen=True)
class MotionSpec:
    """The motion a peak torque is taken over: speed up to `speed` [m/s], acceleration up to
    `accel` [m/s²], any directions, with a payload and gravity (base axes [m/s²])."""

    speed: float = 0.0
    accel: float = 0.0
    payload: Payload = field(default_factory=Payload)
    gravity: tuple[float, float, float] = DEFAULT_GRAVITY

    def __post_init__(self) -> None:
        for name, value, top in (("speed", self.speed, MAX_SPEED),
                                 ("accel", self.accel, MAX_ACCEL)):
            if not (isinstance(value, int | float) and math.isfinite(value) and 0 <= value <= top):
                raise InvalidInputError(f"{name}={value!r} must be a finite number in [0, {top:g}]")
        if not isinstance(self.payload, Payload):
            raise InvalidInputError(f"payload={self.payload!r} must be a hexa_pin.Payload")
        g = check_gravity(self.gravity)
        object.__setattr__(self, "gravity", tuple(float(v) for v in g))

    def to_dict(self) -> dict[str, Any]:
        return {"speed": self.speed, "accel": self.accel, "payload": self.payload.to_dict(),
                "gravity": list(self.gravity)}


@dataclass(frozen=True)
class TorqueBasis:
    """τ_i(v, a) = g_iᵀ a + vᵀ Q_i v + G_i at each pose (...): `inertial` g (..., 6, 3) [kg m],
    `velocity` Q (..., 6, 3, 3) [kg], `gravity` G (..., 6) [N m]; `regular` (...) marks the
    poses where they hold (0 elsewhere)."""

    inertial: Array
    velocity: Array
    gravity: Array
    regular: NDArray[np.bool_]


def _regular(geom: Geometry, x: Array, R: Array) -> NDArray[np.bool_]:
    """Poses where the torques exist: regular (reach, serial, parallel) and no rod along its
    motor axis (`hexa_pin.families.hexa.inverse_dynamics.UJOINT_SINGULAR_TOL`)."""
    state = leg_state(geom, x, R)
    n = state.lam / geom.l2[..., None, None]
    c = np.einsum("...k,...k->...", np.broadcast_to(geom.hinge, n.shape), n)
    return regular_mask(geom, state) & np.all(1.0 - c**2 >= UJOINT_SINGULAR_TOL, axis=-1)


def _numpy_samples(
    design: Design, x: Array, R: Array, payload: Payload, g: Array
) -> tuple[Array, Array, NDArray[np.bool_]]:
    """τ (P, 9, 6) of the basis motions without gravity, τ (P, 6) at rest with it, and the
    poses where they hold (P,), by the numpy reference."""
    geom = Geometry.of(design)
    ok = _regular(geom, x, R)
    tau9 = np.zeros((len(x), len(_BASIS), 6))
    tau_g = np.zeros((len(x), 6))
    xs, Rs = x[ok], R[ok]
    shape = (len(xs), len(_BASIS), 3)
    zero = np.zeros(shape)
    motion = PlatformMotion(
        np.broadcast_to(xs[:, None], shape), np.broadcast_to(Rs[:, None], (*shape, 3)),
        np.broadcast_to(_BASIS[:, :3], shape), zero, np.broadcast_to(_BASIS[:, 3:], shape), zero,
    )
    state = leg_state(geom, motion.position, motion.rotation)
    tau9[ok] = torques_at(geom, state, motion, np.zeros(3), payload)
    rest = PlatformMotion(xs, Rs, zero[:, 0], zero[:, 0], zero[:, 0], zero[:, 0])
    tau_g[ok] = torques_at(geom, leg_state(geom, xs, Rs), rest, g, payload)
    return tau9, tau_g, ok


def _numba_samples(
    design: Design, x: Array, R: Array, payload: Payload, g: Array
) -> tuple[Array, Array, NDArray[np.bool_]]:
    """As `_numpy_samples`, on the compiled kernel."""
    from hexa_pin.indices.fast_torque import fast_torques

    geom = Geometry.stack([design])
    s = len(_BASIS)
    motions = np.zeros((len(x) * s, 12))
    motions[:, :3] = np.tile(_BASIS[:, :3], (len(x), 1))
    motions[:, 6:9] = np.tile(_BASIS[:, 3:], (len(x), 1))
    tau9, _ = fast_torques(geom, np.repeat(x, s, axis=0), np.repeat(R, s, axis=0), motions,
                           np.zeros(3), payload)
    tau_g, ok = fast_torques(geom, x, R, np.zeros((len(x), 12)), g, payload)
    return tau9[0].reshape(len(x), s, 6), tau_g[0], ok[0]


def torque_basis(
    design: Design,
    positions: Array,
    rotations: Array | None = None,
    payload: Payload = NO_PAYLOAD,
    gravity: Any = DEFAULT_GRAVITY,
    backend: str = "numpy",
) -> TorqueBasis:
    """g_i, Q_i and G_i (module doc) at poses (P, 3) [m] with rotations (P, 3, 3) or None.

    backend: "numpy" (the reference) or "numba" (the compiled kernel, for many poses).
    Irregular poses get zeros and False in `regular`; nothing raises for a valid design.
    """
    if backend not in BACKENDS:
        raise InvalidInputError(f"backend={backend!r} is not one of {BACKENDS}")
    x = np.asarray(positions, dtype=float).reshape(-1, 3)
    R = np.broadcast_to(np.eye(3) if rotations is None else rotations, (len(x), 3, 3))
    g = check_gravity(gravity)
    run = _numpy_samples if backend == "numpy" else _numba_samples
    tau9, tau_g, ok = run(design, x, np.ascontiguousarray(R, dtype=float), payload, g)
    inertial = np.swapaxes(tau9[:, 0:3], 1, 2)  # (P, 6, 3): column j is a = e_j
    diag = np.swapaxes(tau9[:, 3:6], 1, 2)  # (P, 6, 3): Q_jj
    Q = np.zeros((len(x), 6, 3, 3))
    for j in range(3):
        Q[..., j, j] = diag[..., j]
    for p, (j, k) in enumerate(_PAIRS):
        Q[..., j, k] = Q[..., k, j] = 0.5 * (tau9[:, 6 + p] - diag[..., j] - diag[..., k])
    return TorqueBasis(inertial, Q, tau_g, ok)


@dataclass(frozen=True)
class PeakTorque:
    """The largest motor torque over a workspace's regular poses for a motion spec.

    torque [N m] (> 0, the magnitude); motor (1-6); position [m] and rotation of the pose;
    velocity [m/s] and accel [m/s²] the worst motion there (base axes); inertial, velocity_term,
    gravity_term [N m] its three parts in the sense of the peak (they sum to `torque`); poses:
    how many regular poses were scored, of `workspace_poses`.
    """

    torque: float
    motor: int
    position: tuple[float, float, float]
    rotation: tuple[tuple[float, float, float], ...]
    velocity: tuple[float, float, float]
    accel: tuple[float, float, float]
    inertial: float
    velocity_term: float
    gravity_term: float
    poses: int
    workspace_poses: int
    spec: MotionSpec

    @property
    def shares(self) -> dict[str, float]:
        """Each term's share of the peak: inertial + velocity + gravity = 1."""
        return {
            "inertial": self.inertial / self.torque,
            "velocity": self.velocity_term / self.torque,
            "gravity": self.gravity_term / self.torque,
        }

    def summary(self) -> dict[str, Any]:
        return {
            "peak_torque": self.torque,
            "peak_torque_pose": {
                "motor": self.motor,
                "position": list(self.position),
                "rotation": [list(r) for r in self.rotation],
                "velocity": list(self.velocity),
                "accel": list(self.accel),
            },
            "peak_torque_shares": self.shares,
            "peak_torque_terms": {"inertial": self.inertial, "velocity": self.velocity_term,
                                  "gravity": self.gravity_term},
            "peak_torque_poses": self.poses,
            "torque_motion": self.spec.to_dict(),
        }


@dataclass(frozen=True)
class WorstCase:
    """Per pose and motor (P, 6): the peak |τ| and its signed inertial, velocity and gravity
    parts (they sum to it), the sign of τ there, and whether the velocity runs along Q's
    largest eigenvector (else its smallest); zeros at irregular poses."""

    peak: Array
    inertial: Array
    velocity: Array
    gravity: Array
    sign: Array
    up: NDArray[np.bool_]


def worst_case(basis: TorqueBasis, spec: MotionSpec) -> WorstCase:
    """The module doc's closed-form maximum of |τ_i| over |v| <= V, |a| <= A at each pose."""
    V2, A = spec.speed**2, spec.accel
    lam = np.linalg.eigvalsh(basis.velocity)  # (P, 6, 3), ascending
    hi = V2 * np.maximum(lam[..., -1], 0.0)
    lo = V2 * np.minimum(lam[..., 0], 0.0)
    G = basis.gravity
    up = np.abs(G + hi) >= np.abs(G + lo)
    rest = np.where(up, G + hi, G + lo)
    sign = np.where(rest < 0.0, -1.0, 1.0)
    keep = basis.regular[:, None]
    inertial = np.where(keep, A * np.linalg.norm(basis.inertial, axis=-1), 0.0)
    velocity = np.where(keep, sign * np.where(up, hi, lo), 0.0)
    gravity = np.where(keep, sign * G, 0.0)
    return WorstCase(inertial + velocity + gravity, inertial, velocity, gravity, sign, up)


def peak_torque(
    design: Design, workspace: Workspace, spec: MotionSpec, backend: str = "numpy"
) -> PeakTorque:
    """The peak motor torque over `workspace` for the worst motion of `spec` (module doc).

    Raises UnreachablePoseError when no pose of the workspace is regular.
    """
    R = workspace.rotations
    basis = torque_basis(design, workspace.positions, R, spec.payload, spec.gravity, backend)
    if not np.any(basis.regular):
        raise UnreachablePoseError(
            f"none of the workspace's {workspace.size} poses is reachable and regular: "
            "no torque to report"
        )
    worst = worst_case(basis, spec)
    p, i = (int(k) for k in np.unravel_index(int(np.argmax(worst.peak)), worst.peak.shape))
    vec = np.linalg.eigh(basis.velocity[p, i])[1]
    v_dir = vec[:, -1] if worst.up[p, i] else vec[:, 0]
    moving = worst.velocity[p, i] != 0.0
    g_row = basis.inertial[p, i]
    norm = float(np.linalg.norm(g_row))
    a_dir = g_row / norm if norm > 0.0 else np.zeros(3)

    def vec3(a: Array) -> tuple[float, float, float]:
        return (float(a[0]), float(a[1]), float(a[2]))

    rot = np.eye(3) if R is None else R[p]
    return PeakTorque(
        torque=float(worst.peak[p, i]),
        motor=i + 1,
        position=vec3(workspace.positions[p]),
        rotation=tuple(vec3(row) for row in rot),
        velocity=vec3(spec.speed * v_dir if moving else np.zeros(3)),
        accel=vec3(worst.sign[p, i] * spec.accel * a_dir),
        inertial=float(worst.inertial[p, i]),
        velocity_term=float(worst.velocity[p, i]),
        gravity_term=float(worst.gravity[p, i]),
        poses=int(np.count_nonzero(basis.regular)),
        workspace_poses=workspace.size,
        spec=spec,
    )
