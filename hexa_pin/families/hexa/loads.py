"""What the robot carries and the field it works in: the payload and the gravity convention.

Mounting and gravity, once for the whole package: `gravity` is always the acceleration of
gravity as a vector in base axes [m/s²]. In the project's frame z points from the base toward
the platform, so a ceiling-mounted Hexa (base above, platform hanging below it, as
pick-and-place robots are installed) has `CEILING_GRAVITY = (0, 0, +9.81)`, the default of
every API that takes gravity; a floor-mounted one has `FLOOR_GRAVITY = (0, 0, -9.81)`.

A payload is a rigid body fixed to the platform: its mass, its centre of mass in platform axes
and its inertia about that centre in platform axes. The paper has none; it enters the motor
torques (`hexa_pin.families.hexa.inverse_dynamics`) and the peak-torque outputs of `indices`, not
the dexterity
indices η_J, η_M, which stay properties of the unloaded mechanism as the paper defines them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import InvalidInputError

Array = NDArray[np.float64]

#: Standard gravity [m/s²].
STANDARD_GRAVITY = 9.81
#: Ceiling-mounted robot (base above, z down toward the platform): the package's default.
CEILING_GRAVITY: tuple[float, float, float] = (0.0, 0.0, STANDARD_GRAVITY)
#: Floor-mounted robot (base below, z up toward the platform).
FLOOR_GRAVITY: tuple[float, float, float] = (0.0, 0.0, -STANDARD_GRAVITY)
DEFAULT_GRAVITY = CEILING_GRAVITY
#: The exports' `mount` (the URDF's world joint, the MJCF's base body) and the gravity in base
#: axes each gives under a loader's default world gravity (0, 0, -9.81), world z up (REP 103).
MOUNT_GRAVITY: dict[str, tuple[float, float, float]] = {
    "ceiling": CEILING_GRAVITY, "floor": FLOOR_GRAVITY}
MOUNTS: tuple[str, ...] = tuple(MOUNT_GRAVITY)
DEFAULT_MOUNT = "ceiling"


def check_mount(mount: str) -> str:
    """`mount` if it is one of MOUNTS; raises InvalidInputError naming them otherwise."""
    if mount not in MOUNTS:
        raise InvalidInputError(f"mount={mount!r} is not one of {', '.join(MOUNTS)}")
    return mount

#: A payload's inertia is symmetric when |I - Iᵀ| <= this × max(|I|, 1e-300): an inertia typed
#: with 12 digits or computed in doubles passes, a transposed off-diagonal sign does not.
INERTIA_SYMMETRY_TOL = 1e-9
#: Principal moments may fall this far below 0 (or below the triangle inequality A + B >= C)
#: relative to the largest, for rounding: a point mass or a thin rod sits exactly on the edge.
INERTIA_EIGEN_TOL = 1e-12
#: Far beyond any Hexa's load (the largest lift ~10 kg) yet far from overflow: a larger value
#: is a unit mistake.
MAX_PAYLOAD_MASS = 1e5  # [kg]
MAX_PAYLOAD_OFFSET = 100.0  # [m]
#: The largest moment of inertia: the heaviest payload with its mass at the largest offset
#: [kg m²]; far from where the eigenvalue solver's squares overflow (~1e154).
MAX_PAYLOAD_INERTIA = MAX_PAYLOAD_MASS * MAX_PAYLOAD_OFFSET**2


def _real(value: object) -> bool:
    """Whether `value` is a real number: not text, not a boolean (True is no mass)."""
    return isinstance(value, int | float | np.integer | np.floating) \
        and not isinstance(value, bool | np.bool_)


def check_gravity(gravity: ArrayLike) -> Array:
    """Gravity as a finite 3-vector [m/s²] in base axes; raises InvalidInputError otherwise."""
    try:
        g = np.asarray(gravity, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"gravity={gravity!r} must be 3 numbers [m/s^2]") from None
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise InvalidInputError(
            f"gravity={np.ravel(g).tolist()} must be 3 finite numbers [m/s^2] in base axes"
        )
    return g


def _numbers(value: ArrayLike, what: str) -> Array:
    """`value` as a float array, refusing text and booleans (which numpy would convert)."""
    raw = np.asarray(value, dtype=object)  # element by element: (True, 0, 0) would be ints
    if raw.size > 9 or not all(_real(v) for v in raw.ravel()):
        raise InvalidInputError(f"payload {what}={np.ravel(raw).tolist()[:9]} must hold "
                                "numbers (not text or booleans)")
    return raw.astype(float)


def _inertia(value: ArrayLike) -> tuple[tuple[float, float, float], ...]:
    try:
        a = _numbers(value, "inertia")
    except (TypeError, ValueError):
        raise InvalidInputError(f"payload inertia={value!r} must be a 3x3 matrix") from None
    if a.shape != (3, 3) or not np.all(np.isfinite(a)):
        raise InvalidInputError(
            f"payload inertia must be a finite 3x3 matrix [kg m^2], got shape {a.shape}"
        )
    if np.any(np.abs(a) > MAX_PAYLOAD_INERTIA):
        raise InvalidInputError(
            f"payload inertia holds {float(np.max(np.abs(a))):.3g} kg m^2, outside "
            f"[-{MAX_PAYLOAD_INERTIA:g}, {MAX_PAYLOAD_INERTIA:g}]: no payload a Hexa carries"
        )
    scale = max(float(np.max(np.abs(a))), 1e-300)
    asym = float(np.max(np.abs(a - a.T)))
    if asym > INERTIA_SYMMETRY_TOL * scale:
        raise InvalidInputError(
            f"payload inertia {a.tolist()} is not symmetric (|I - I^T| = {asym:.3g})"
        )
    moments = np.linalg.eigvalsh(0.5 * (a + a.T))
    if moments[0] < -INERTIA_EIGEN_TOL * scale:
        raise InvalidInputError(
            f"payload inertia has a negative principal moment {moments[0]:.6g} kg m^2: "
            "not positive semi-definite"
        )
    if moments[0] + moments[1] < moments[2] - INERTIA_EIGEN_TOL * scale:
        raise InvalidInputError(
            f"payload inertia's principal moments {moments.round(12).tolist()} kg m^2 break "
            "the triangle inequality A + B >= C of every rigid body"
        )
    rows = [(float(r[0]), float(r[1]), float(r[2])) for r in a]
    return rows[0], rows[1], rows[2]


@dataclass(frozen=True)
class Payload:
    """A rigid body carried by the platform.

    Fields:
        mass: [kg], finite, in [0, MAX_PAYLOAD_MASS].
        com: its centre of mass in platform axes, from the platform centre [m] (3,).
        inertia: its inertia about that centre of mass, platform axes [kg m²] (3, 3):
            symmetric, positive semi-definite, principal moments obeying A + B >= C.
    `Payload(mass=0.5)` is a point mass of 0.5 kg at the platform centre.

    Raises:
        InvalidInputError: a negative or non-finite mass, a com that is not 3 finite numbers
        within MAX_PAYLOAD_OFFSET, an inertia that is not a symmetric PSD 3×3 matrix.
    """

    mass: float = 0.0
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[tuple[float, float, float], ...] = ((0.0,) * 3,) * 3

    def __post_init__(self) -> None:
        if not _real(self.mass):
            raise InvalidInputError(f"payload mass={self.mass!r} must be a number [kg]")
        mass = float(self.mass)
        if not (math.isfinite(mass) and 0.0 <= mass <= MAX_PAYLOAD_MASS):
            raise InvalidInputError(
                f"payload mass={self.mass!r} kg must be finite and in [0, {MAX_PAYLOAD_MASS:g}]"
            )
        try:
            com = _numbers(self.com, "com")
        except (TypeError, ValueError):
            raise InvalidInputError(f"payload com={self.com!r} must be 3 numbers [m]") from None
        if com.shape != (3,) or not np.all(np.abs(com) <= MAX_PAYLOAD_OFFSET):
            raise InvalidInputError(
                f"payload com={np.ravel(com).tolist()} must be 3 finite numbers [m] within "
                f"{MAX_PAYLOAD_OFFSET:g} m of the platform centre"
            )
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "com", tuple(float(v) for v in com))
        object.__setattr__(self, "inertia", _inertia(self.inertia))

    @property
    def com_array(self) -> Array:
        """The centre of mass (3,) [m], platform axes."""
        return np.array(self.com)

    @property
    def inertia_array(self) -> Array:
        """The inertia about the centre of mass (3, 3) [kg m²], platform axes."""
        return np.array(self.inertia)

    def to_dict(self) -> dict[str, object]:
        """As JSON: mass [kg], com [m], inertia [kg m²] (platform axes)."""
        return {"mass": self.mass, "com": list(self.com),
                "inertia": [list(r) for r in self.inertia]}


#: No payload: the unloaded robot.
NO_PAYLOAD = Payload()
