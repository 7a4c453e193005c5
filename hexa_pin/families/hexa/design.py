"""The Hexa design: the paper's vector γ = [r_B, r_P, θ_P, l1, l2] plus the physical data.

Degrees appear only at the user-facing edge (`Design.from_gamma`, `Design.gamma`); inside,
every angle is in radians. Conventions (README, "Conventions"):

- base frame at the base centre, z from the base toward the platform, x along the bisector of
  the first pair of hinges (angles -θ_B/2, +θ_B/2);
- `radial` arms: e_i = (cos θ_Bi, sin θ_Bi, 0); `tangential` arms: e_i = s_i (-sin θ_Bi,
  cos θ_Bi, 0) with s = (-1, +1, -1, +1, -1, +1), so the two arms of a pair point apart;
- θ_i is measured from e_i toward +z, about the hinge axis h_i = e_i × z;
- working mode `minus` is the minus sign of the paper's eq. 13 (knee out for `radial`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidDesignError, InvalidInputError
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER

Layout = Literal["radial", "tangential"]
Mode = Literal["minus", "plus"]
LAYOUTS: tuple[str, ...] = ("radial", "tangential")
MODES: tuple[str, ...] = ("minus", "plus")

#: The six legs as array indices 0..5 (the model files number them 1..6).
LEGS = range(6)

GAMMA_NAMES: tuple[str, ...] = ("r_B", "r_P", "theta_P", "l1", "l2")
GAMMA_UNITS: tuple[str, ...] = ("m", "m", "deg", "m", "m")

#: Bounds of the physical values: far beyond any Hexa either way (the paper's is about 1 m
#: across, its densest material osmium's 22.6 t/m³, the lightest solids ~1 kg/m³), yet where
#: the products the indices take of lengths and masses (det J_X ∝ L⁹, the SVDs' squared
#: column norms of M J ∝ (ρ L⁴)²) stay far from overflow and underflow: at density 1e-80
#: kg/m³, or a design scaled by 1e-36, 1/k came out wrong or 0. A value outside them is a
#: unit mistake, refused before it turns into inf or 0.
MIN_LENGTH, MAX_LENGTH = 1e-4, 100.0  # [m]
MIN_DENSITY, MAX_DENSITY = 1e-3, 1e5  # [kg/m³]

#: θ_P may not exceed 120°: beyond it the joints of neighbouring pairs cross on the platform.
THETA_P_MAX_DEG = 120.0

_PAIR_OFFSETS_DEG = np.array([0.0, 0.0, 120.0, 120.0, -120.0, -120.0])
_PAIR_SIGNS = np.array([-1.0, 1.0, -1.0, 1.0, -1.0, 1.0])
_Z = np.array([0.0, 0.0, 1.0])


def joint_angles(theta: float) -> NDArray[np.float64]:
    """Angles [rad] of the six joints on a plate (eqs. 7, 9) for a pair spread θ [rad]."""
    return np.deg2rad(_PAIR_OFFSETS_DEG) + _PAIR_SIGNS * theta / 2.0


def _ring(radius: float, angles: NDArray[np.float64]) -> NDArray[np.float64]:
    return radius * np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=-1)


def parse_gamma(text: str) -> tuple[float, ...]:
    """Parse `r_B,r_P,theta_P_deg,l1,l2` as given on a command line."""
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != len(GAMMA_NAMES):
        raise InvalidInputError(
            f"--gamma needs {len(GAMMA_NAMES)} comma-separated numbers "
            f"({','.join(GAMMA_NAMES)}), got {len(parts)}: {text!r}"
        )
    values = []
    for name, part in zip(GAMMA_NAMES, parts, strict=True):
        try:
            value = float(part)
        except ValueError:
            raise InvalidInputError(f"--gamma: {name}={part!r} is not a number") from None
        values.append(value)
    return tuple(values)


def degrees_of(radians: float) -> float:
    """`radians` in degrees, as the shortest decimal that converts back to the same radians
    (math.degrees(math.radians(120)) is 119.99999999999999)."""
    deg = math.degrees(radians)
    for digits in range(1, 18):
        short = float(f"{deg:.{digits}g}")
        if math.radians(short) == radians:
            return short
    return deg


def _numbers(values: object) -> bool:
    """Whether `values` holds no booleans or text (numpy would make them 1.0 or fail)."""
    kind = np.asarray(values, dtype=object).ravel()
    return not any(isinstance(v, bool | np.bool_ | str | bytes) for v in kind)


def check_physical(name: str, value: float) -> None:
    """Refuse a length [m] or, for `density`, a density [kg/m³] outside its bounds."""
    lo, hi, unit = (
        (MIN_DENSITY, MAX_DENSITY, "kg/m^3") if name == "density" else (MIN_LENGTH, MAX_LENGTH, "m")
    )
    if not lo <= value <= hi:
        raise InvalidDesignError(f"{name}={value!r} {unit} is outside [{lo:g}, {hi:g}]")


@dataclass(frozen=True)
class Design:
    """One Hexa design: the paper's γ plus the physical data its mass model needs.

    Fields:
        r_B, r_P: radii [m] of the base's motor circle and the platform's joint circle.
        theta_P: angle [rad] between the two platform joints of a pair, in (0, 120°].
        l1, l2: arm and rod lengths [m].
        layout: "radial" or "tangential" motor axes (the paper's two layouts).
        mode: "minus" or "plus", the working mode (sign of the IK's square root, eq. 13).
        link_radius, plate_thickness [m], density [kg/m³]: the solid links and plates the
            mass model is built from (the paper gives few; docs/conventions.md, "Bodies and mass
            data", says why these).
        theta_B: derived, the base pair's angle [rad] from the equal chords
            2 r_B sin(θ_B/2) = 2 r_P sin(θ_P/2) (eq. 2).

    Raises:
        InvalidDesignError: a non-finite or non-positive value, a length outside
        [MIN_LENGTH, MAX_LENGTH], θ_P outside (0, 120°], or no θ_B for these radii.
        Use `Design.from_gamma` for the paper's units (θ_P in degrees).
    """

    r_B: float
    r_P: float
    theta_P: float
    l1: float
    l2: float
    layout: Layout = "radial"
    mode: Mode = "minus"
    link_radius: float = 0.01
    plate_thickness: float = 0.01
    density: float = 2700.0
    theta_B: float = field(init=False)

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name in ("layout", "mode", "theta_B"):
                continue
            value = getattr(self, f.name)
            if not isinstance(value, int | float | np.floating | np.integer) or not math.isfinite(
                value
            ):
                raise InvalidDesignError(f"{f.name}={value!r} must be a finite number")
            object.__setattr__(self, f.name, float(value))
            if f.name != "theta_P":
                check_physical(f.name, float(value))
        if self.layout not in LAYOUTS:
            raise InvalidDesignError(f"layout={self.layout!r} is not one of {LAYOUTS}")
        if self.mode not in MODES:
            raise InvalidDesignError(f"mode={self.mode!r} is not one of {MODES}")
        deg = math.degrees(self.theta_P)
        if not 0.0 < deg <= THETA_P_MAX_DEG + 1e-9:
            raise InvalidDesignError(
                f"theta_P={deg:.6g} deg is outside (0, {THETA_P_MAX_DEG:g}] deg"
            )
        half_chord = self.r_P * math.sin(self.theta_P / 2.0)
        if half_chord > self.r_B:
            raise InvalidDesignError(
                f"no theta_B for r_B={self.r_B:g} m: the platform pair's half chord "
                f"r_P*sin(theta_P/2)={half_chord:.6g} m exceeds r_B (eq. 2); "
                f"raise r_B or lower r_P or theta_P"
            )
        if 2.0 * self.link_radius >= min(self.l1, self.l2):
            raise InvalidDesignError(
                f"link_radius={self.link_radius:g} m is too thick for links of "
                f"l1={self.l1:g} m, l2={self.l2:g} m (need 2*radius < both)"
            )
        object.__setattr__(self, "theta_B", 2.0 * math.asin(half_chord / self.r_B))

    # ---- construction at the user-facing edge -------------------------------------------
    @classmethod
    def from_gamma(
        cls,
        gamma: Sequence[float] | NDArray[np.float64],
        layout: Layout | str = "radial",
        mode: Mode | str = "minus",
        **physical: float,
    ) -> Design:
        """Build from the paper's γ = `[r_B, r_P, theta_P_deg, l1, l2]` (lengths [m], θ_P
        [deg]); `physical` sets link_radius, plate_thickness [m] or density [kg/m³].
        Raises InvalidDesignError for anything that is not five finite numbers of a design
        (booleans are not numbers here)."""
        if not _numbers(gamma):
            raise InvalidDesignError(
                f"gamma needs {len(GAMMA_NAMES)} numbers {GAMMA_NAMES}, got {gamma!r}")
        try:
            values = np.asarray(gamma, dtype=float).ravel()
        except (TypeError, ValueError):
            raise InvalidDesignError(
                f"gamma needs {len(GAMMA_NAMES)} numbers {GAMMA_NAMES}, got {gamma!r}"
            ) from None
        if values.size != len(GAMMA_NAMES):
            raise InvalidDesignError(
                f"gamma needs {len(GAMMA_NAMES)} values {GAMMA_NAMES}, got {values.size}"
            )
        r_B, r_P, theta_P_deg, l1, l2 = (float(v) for v in values)
        if not math.isfinite(theta_P_deg):
            raise InvalidDesignError(f"theta_P={theta_P_deg!r} deg must be a finite number")
        return cls(
            r_B,
            r_P,
            math.radians(theta_P_deg),
            l1,
            l2,
            layout,  # type: ignore[arg-type]
            mode,  # type: ignore[arg-type]
            **physical,
        )

    @property
    def gamma(self) -> tuple[float, float, float, float, float]:
        """The design vector in user units: `[r_B, r_P, theta_P_deg, l1, l2]`. θ_P [deg] is
        the shortest decimal whose radians are θ_P exactly (120, not 119.99999999999999)."""
        return (self.r_B, self.r_P, degrees_of(self.theta_P), self.l1, self.l2)

    def outside(
        self,
        lower: Sequence[float] | NDArray[np.float64] = PAPER_LOWER,
        upper: Sequence[float] | NDArray[np.float64] = PAPER_UPPER,
    ) -> tuple[str, ...]:
        """The γ values outside a box in user units (default: the paper's ranges, eq. 65),
        each as `name=value not in [lo, hi] unit`; empty when γ is inside it."""
        return tuple(
            f"{name}={value:g} not in [{lo:g}, {hi:g}] {unit}"
            for name, value, lo, hi, unit in zip(
                GAMMA_NAMES, self.gamma, lower, upper, GAMMA_UNITS, strict=True
            )
            if not lo <= value <= hi
        )

    def replace(self, **changes: object) -> Design:
        """A copy with some fields changed (re-validated)."""
        kwargs = {f.name: getattr(self, f.name) for f in fields(self) if f.init}
        kwargs.update(changes)
        return Design(**kwargs)

    # ---- geometry --------------------------------------------------------------------------
    @property
    def base_angles(self) -> NDArray[np.float64]:
        """θ_Bi [rad], shape (6,)."""
        return joint_angles(self.theta_B)

    @property
    def platform_angles(self) -> NDArray[np.float64]:
        """θ_Pi [rad], shape (6,)."""
        return joint_angles(self.theta_P)

    @property
    def base_points(self) -> NDArray[np.float64]:
        """Hinge centres B_i in the base frame [m], shape (6, 3)."""
        return _ring(self.r_B, self.base_angles)

    @property
    def platform_points(self) -> NDArray[np.float64]:
        """Spherical joints p_i in the platform frame [m], shape (6, 3)."""
        return _ring(self.r_P, self.platform_angles)

    @property
    def arm_directions(self) -> NDArray[np.float64]:
        """e_i, the arm direction at θ_i = 0 (unit, horizontal), shape (6, 3)."""
        a = self.base_angles
        if self.layout == "radial":
            return np.stack([np.cos(a), np.sin(a), np.zeros(6)], axis=-1)
        return _PAIR_SIGNS[:, None] * np.stack([-np.sin(a), np.cos(a), np.zeros(6)], axis=-1)

    @property
    def hinge_axes(self) -> NDArray[np.float64]:
        """h_i = e_i × z, the motor axes (positive θ_i lifts the arm toward +z), (6, 3)."""
        return np.cross(self.arm_directions, _Z)

    @property
    def branch(self) -> float:
        """-1.0 for the `minus` working mode, +1.0 for `plus`."""
        return -1.0 if self.mode == "minus" else 1.0

    # ---- mass properties (solid cylinders and a solid disc, uniform density) ------------
    @property
    def arm_mass(self) -> float:
        """[kg]"""
        return self.density * math.pi * self.link_radius**2 * self.l1

    @property
    def rod_mass(self) -> float:
        """[kg]"""
        return self.density * math.pi * self.link_radius**2 * self.l2

    @property
    def platform_mass(self) -> float:
        """[kg]"""
        return self.density * math.pi * self.r_P**2 * self.plate_thickness

    @property
    def platform_inertia(self) -> NDArray[np.float64]:
        """Platform inertia about its centre in platform axes [kg m²], (3, 3)."""
        m, r, t = self.platform_mass, self.r_P, self.plate_thickness
        transverse = m * (3.0 * r**2 + t**2) / 12.0
        return np.diag([transverse, transverse, m * r**2 / 2.0])

    def cylinder_inertia(self, length: float) -> tuple[float, float]:
        """(transverse, axial) inertia [kg m²] of a link cylinder about its centre."""
        m = self.density * math.pi * self.link_radius**2 * length
        return m * (3.0 * self.link_radius**2 + length**2) / 12.0, m * self.link_radius**2 / 2.0

    @property
    def arm_hinge_inertia(self) -> float:
        """Arm inertia about its motor axis [kg m²] (eqs. 30-32: I_a + m_a l1²/4)."""
        return self.cylinder_inertia(self.l1)[0] + self.arm_mass * self.l1**2 / 4.0


def random_designs(
    rng: np.random.Generator,
    count: int,
    layout: Layout | str = "radial",
    lower: NDArray[np.float64] = PAPER_LOWER,
    upper: NDArray[np.float64] = PAPER_UPPER,
) -> list[Design]:
    """`count` designs drawn uniformly in the box [lower, upper] (user units)."""
    gammas = rng.uniform(lower, upper, size=(count, len(GAMMA_NAMES)))
    return [Design.from_gamma(g, layout=layout) for g in gammas]


def check_bounds(lower: Sequence[float], upper: Sequence[float]) -> tuple[NDArray, NDArray]:
    """Validated copies of a variable box in user units; raises InvalidInputError."""
    lo = np.asarray(lower, dtype=float).copy()
    hi = np.asarray(upper, dtype=float).copy()
    n = len(GAMMA_NAMES)
    if lo.shape != (n,) or hi.shape != (n,):
        raise InvalidInputError(f"bounds need {n} values {GAMMA_NAMES}, got {lo.shape}/{hi.shape}")
    for name, a, b in zip(GAMMA_NAMES, lo, hi, strict=True):
        if not (math.isfinite(a) and math.isfinite(b)):
            raise InvalidInputError(f"bounds of {name}={a!r}:{b!r} must be finite")
        if not a < b:
            raise InvalidInputError(f"bounds of {name}={a:g}:{b:g}: need lower < upper")
        if name == "theta_P":
            if not (0.0 < a and b <= THETA_P_MAX_DEG):
                raise InvalidInputError(
                    f"bounds of theta_P={a:g}:{b:g} deg must lie in (0, {THETA_P_MAX_DEG:g}]"
                )
        elif not (0.0 < a and b <= MAX_LENGTH):
            raise InvalidInputError(
                f"bounds of {name}={a:g}:{b:g} m must lie in (0, {MAX_LENGTH:g}] m")
    return lo, hi
