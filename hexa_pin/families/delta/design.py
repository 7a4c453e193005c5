"""The Delta design: the vector [r_B, r_P, l_a, l_b, w] plus the bodies' physical data.

Conventions (as `models/delta.urdf.xacro`): base frame at the base centre, z toward the
platform; arm i (0..2) at φ_i = 0°, 120°, 240° about z, motor axis through r_B e_i along
a_i = e_i × z, e_i = (cos φ_i, sin φ_i, 0); θ_i is measured from e_i toward +z about a_i.
Each arm's elbow bar (length w along a_i) carries two rods of length l_b to the platform
anchors r_P e_i ∓ (w/2) a_i. Every body is a solid cylinder of radius `link_radius` (arm,
elbow bar, rods) or a solid disc (platform), of one `density`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidDesignError

Array = NDArray[np.float64]

VECTOR_NAMES: tuple[str, ...] = ("r_B", "r_P", "l_a", "l_b", "w")
#: Bounds of the physical values, the Hexa's (`hexa_pin.families.hexa.design`): beyond them a value
#: is a
#: unit mistake, refused before products of lengths and masses overflow or underflow.
MIN_LENGTH, MAX_LENGTH = 1e-4, 100.0  # [m]
MIN_DENSITY, MAX_DENSITY = 1e-3, 1e5  # [kg/m³]
#: The arms' angles φ_i about the base z axis [rad].
ARM_ANGLES = np.deg2rad([0.0, 120.0, 240.0])
ARMS = range(3)
#: The model files' names: the motors in θ's order, and the six point closures (rod k, 1..6,
#: closes at rod_tip_k == platform_anchor_k; rods 2i-1 and 2i belong to arm i).
MOTORS: tuple[str, ...] = ("motor_1", "motor_2", "motor_3")
CLOSED_LOOP: tuple[tuple[str, str], ...] = tuple(
    (f"rod_tip_{k}", f"platform_anchor_{k}") for k in range(1, 7))


@dataclass(frozen=True)
class DeltaDesign:
    """A Delta robot: the design vector and the bodies (lengths [m], density [kg/m³]).

    Attributes:
        r_B: base radius, base centre to each motor axis [m].
        r_P: platform radius, platform centre to the middle of each rod pair's anchors [m].
        l_a: arm length, motor axis to elbow [m].
        l_b: rod length, between the rods' joint centres [m].
        w: parallelogram width, the distance between the two rods of an arm [m].
        link_radius: radius of the arms, elbow bars and rods (solid cylinders) [m].
        plate_thickness: thickness of the platform (a solid disc of radius r_P) [m].
        density: of every body [kg/m³].

    Raises:
        InvalidDesignError: a value outside its range (named, with the range).
    """

    r_B: float = 0.2
    r_P: float = 0.05
    l_a: float = 0.35
    l_b: float = 0.8
    w: float = 0.1
    link_radius: float = 0.01
    plate_thickness: float = 0.01
    density: float = 2700.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InvalidDesignError(f"{f.name}={value!r} must be a number")
            object.__setattr__(self, f.name, float(value))
        for f in fields(self):
            value = getattr(self, f.name)
            lo, hi, unit = ((MIN_DENSITY, MAX_DENSITY, "kg/m³") if f.name == "density"
                            else (MIN_LENGTH, MAX_LENGTH, "m"))
            if not lo <= value <= hi:  # nan fails too
                raise InvalidDesignError(f"{f.name}={value!r} {unit} is outside [{lo:g}, {hi:g}]")
        if not 2 * self.link_radius < min(self.l_a, self.l_b, self.w):
            raise InvalidDesignError(
                f"link_radius={self.link_radius!r} m is too thick for l_a={self.l_a!r} m, "
                f"l_b={self.l_b!r} m, w={self.w!r} m (need 2*radius below all three)")

    @classmethod
    def from_vector(cls, vector: object, **bodies: float) -> DeltaDesign:
        """A design from [r_B, r_P, l_a, l_b, w] [m] and optional body data (keywords)."""
        values = np.asarray(vector, dtype=float).ravel()
        if values.shape != (5,):
            raise InvalidDesignError(
                f"design vector has {values.size} values; need 5 ({', '.join(VECTOR_NAMES)})")
        return cls(*(float(v) for v in values), **bodies)

    @property
    def vector(self) -> Array:
        """[r_B, r_P, l_a, l_b, w] (5,) [m]."""
        return np.array([self.r_B, self.r_P, self.l_a, self.l_b, self.w])

    # ---- bodies -------------------------------------------------------------------------
    def _cylinder_mass(self, length: float) -> float:
        return self.density * math.pi * self.link_radius**2 * length

    @property
    def arm_mass(self) -> float:
        """Mass of one arm (without its elbow bar) [kg]."""
        return self._cylinder_mass(self.l_a)

    @property
    def elbow_mass(self) -> float:
        """Mass of one elbow bar [kg]."""
        return self._cylinder_mass(self.w)

    @property
    def rod_mass(self) -> float:
        """Mass of one rod [kg]."""
        return self._cylinder_mass(self.l_b)

    @property
    def platform_mass(self) -> float:
        """Mass of the platform disc [kg]."""
        return self.density * math.pi * self.r_P**2 * self.plate_thickness

    @property
    def arm_inertia(self) -> float:
        """Moment of inertia of an arm with its elbow bar about the motor axis [kg m²]:
        the arm, a cylinder normal to the axis with one end on it; the bar, a cylinder
        along the axis at distance l_a."""
        r, la = self.link_radius, self.l_a
        arm = self.arm_mass * ((3 * r**2 + la**2) / 12 + (la / 2) ** 2)
        bar = self.elbow_mass * (r**2 / 2 + la**2)
        return arm + bar

    @property
    def arm_first_moment(self) -> float:
        """Σ m × (distance of the centre of mass from the motor axis, along the arm) of an
        arm and its elbow bar [kg m]: gravity's lever."""
        return self.arm_mass * self.l_a / 2 + self.elbow_mass * self.l_a

    @property
    def rod_inertias(self) -> tuple[float, float]:
        """(transverse, axial) moments of inertia of a rod about its centre [kg m²]."""
        m, r, lb = self.rod_mass, self.link_radius, self.l_b
        return m * (3 * r**2 + lb**2) / 12, m * r**2 / 2

    # ---- geometry -----------------------------------------------------------------------
    def arm_axes(self) -> tuple[Array, Array]:
        """(e, a), each (3, 3): row i is arm i's radial direction e_i and motor axis
        a_i = e_i × z, base axes."""
        c, s = np.cos(ARM_ANGLES), np.sin(ARM_ANGLES)
        zero = np.zeros(3)
        return np.stack([c, s, zero], axis=1), np.stack([s, -c, zero], axis=1)


DEFAULT_DELTA = DeltaDesign()
