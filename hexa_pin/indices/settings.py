"""How a design is scored: the workspace, the mass model, the homogenising lengths, the limits."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import CONSTRAINT_NAMES, ConstraintLimits
from hexa_pin.families.hexa.design import LAYOUTS, MAX_LENGTH, MODES, Design, check_physical
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.mass_matrix import MASS_MODELS
from hexa_pin.families.hexa.workspace import (
    DEFAULT_GRID,
    Workspace,
    check_box,
    check_tilts,
    orientation_count,
)

Array = NDArray[np.float64]


@dataclass(frozen=True)
class IndexSettings:
    """Everything that fixes how a design is scored. Frozen, hashable, JSON-ready.

    Fields:
        layout, mode: of the designs scored (see Design).
        grid: points per axis of the paper's cube, or of `box` = (lower, upper) corners [m]
            when given (`DEFAULT_GRID` from the convergence study in tools/README.md).
        max_tilt_deg, tilt_steps: add platform orientations tilted up to that angle [deg],
            `tilt_steps` per axis (1 with no tilt).
        mass_model: "exact" or "paper" (see `mass_matrix`).
        length: the homogenising length [m] of the Jacobian's rotational rows, J_d =
            [J_T, J_R / L] (eq. 50); None takes each design's r_P.
        dynamic_length: if set, homogenises M J the same way (the paper does not).
        limits: the constraints' limits (eqs. 62-64).
        link_radius, plate_thickness [m], density [kg/m³]: the designs' physical data.

    Raises:
        InvalidInputError: any field outside its range (named in the message).
    """

    layout: str = "radial"
    mode: str = "minus"
    grid: int = DEFAULT_GRID
    max_tilt_deg: float = 0.0
    tilt_steps: int = 1
    mass_model: str = "exact"
    length: float | None = None
    dynamic_length: float | None = None
    limits: ConstraintLimits = field(default_factory=ConstraintLimits)
    link_radius: float = 0.01
    plate_thickness: float = 0.01
    density: float = 2700.0
    box: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None

    def __post_init__(self) -> None:
        if self.box is not None:  # as tuples, so settings read back from JSON stay hashable
            try:
                lower, upper = self.box
            except (TypeError, ValueError):
                raise InvalidInputError(f"box={self.box!r}: need (lower, upper) corners") from None
            lo, hi = check_box(lower, upper)
            object.__setattr__(self, "box", (tuple(lo.tolist()), tuple(hi.tolist())))
        if self.mass_model not in MASS_MODELS:
            raise InvalidInputError(f"mass_model={self.mass_model!r} is not one of {MASS_MODELS}")
        if self.grid < 1:
            raise InvalidInputError(f"grid={self.grid} must be >= 1")
        if self.layout not in LAYOUTS:
            raise InvalidInputError(f"layout={self.layout!r} is not one of {LAYOUTS}")
        if self.mode not in MODES:
            raise InvalidInputError(f"mode={self.mode!r} is not one of {MODES}")
        check_tilts(self.max_tilt_deg, self.tilt_steps)
        for name in ("link_radius", "plate_thickness", "density"):
            check_physical(name, getattr(self, name))
        for name in ("length", "dynamic_length"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and 0 < v <= MAX_LENGTH):
                raise InvalidInputError(
                    f"{name}={v} must be a length in (0, {MAX_LENGTH:g}] m or None")

    def geometry(self, gammas: Array) -> Geometry:
        """Designs (N, 5) in user units with these settings' layout, mode and bodies."""
        return Geometry.from_gammas(
            gammas, self.layout, self.mode, self.link_radius, self.plate_thickness, self.density
        )

    def design(self, gamma: Sequence[float]) -> Design:
        """The design of γ (user units) with these settings' layout, mode and bodies;
        InvalidDesignError if γ is none."""
        return Design.from_gamma(gamma, layout=self.layout, mode=self.mode,
                                 link_radius=self.link_radius,
                                 plate_thickness=self.plate_thickness, density=self.density)

    def workspace(self) -> Workspace:
        if self.box is None:
            return Workspace.paper_cube(self.grid, self.max_tilt_deg, self.tilt_steps)
        return Workspace.box(*self.box, self.grid, self.max_tilt_deg, self.tilt_steps)

    @property
    def orientations(self) -> int:
        """Platform orientations per position: the tilt grid's, or identity alone."""
        return orientation_count(self.max_tilt_deg, self.tilt_steps)

    @property
    def constraint_names(self) -> tuple[str, ...]:
        if self.limits.check_arms:
            return CONSTRAINT_NAMES
        return tuple(n for n in CONSTRAINT_NAMES if n != "arm_clearance")


def settings_for(design: Design, **overrides: object) -> IndexSettings:
    """IndexSettings matching a design's layout, mode and physical data."""
    base: dict[str, object] = {
        "layout": design.layout,
        "mode": design.mode,
        "link_radius": design.link_radius,
        "plate_thickness": design.plate_thickness,
        "density": design.density,
    }
    base.update(overrides)
    return IndexSettings(**base)  # type: ignore[arg-type]
