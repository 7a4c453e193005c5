"""Design data as arrays, so that many designs and many poses run in one numpy call.

A `Geometry` holds the per-leg vectors of one design or of a batch of designs (leading
batch axes). Built from `Design` objects, or straight from an array of design vectors for
the optimiser's inner loop, where building thousands of `Design` objects would cost more
than evaluating them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa.design import _PAIR_OFFSETS_DEG, _PAIR_SIGNS, Design

Array = NDArray[np.float64]
_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Geometry:
    """Per-leg vectors [m] and mass data of a batch of designs (batch shape `shape`).

    Vectors have shape (*shape, 6, 3); scalars have shape `shape`. `branch` is -1 or +1.
    """

    base: Array  # B_i, base frame
    platform: Array  # p_i, platform frame
    arm_dir: Array  # e_i
    hinge: Array  # h_i = e_i x z
    l1: Array
    l2: Array
    r_P: Array
    branch: Array
    platform_mass: Array
    platform_inertia: Array  # (*shape, 3, 3), platform axes
    arm_mass: Array  # centre of mass at mid-arm (eq. 30): gravity's lever on the motor
    arm_hinge_inertia: Array
    rod_mass: Array
    rod_inertia_transverse: Array
    rod_inertia_axial: Array
    link_radius: Array

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(self.l1.shape)

    @classmethod
    def of(cls, design: Design) -> Geometry:
        """The geometry of one design (batch shape ())."""
        rod_t, rod_a = design.cylinder_inertia(design.l2)
        return cls(
            base=design.base_points,
            platform=design.platform_points,
            arm_dir=design.arm_directions,
            hinge=design.hinge_axes,
            l1=np.asarray(design.l1),
            l2=np.asarray(design.l2),
            r_P=np.asarray(design.r_P),
            branch=np.asarray(design.branch),
            platform_mass=np.asarray(design.platform_mass),
            platform_inertia=design.platform_inertia,
            arm_mass=np.asarray(design.arm_mass),
            arm_hinge_inertia=np.asarray(design.arm_hinge_inertia),
            rod_mass=np.asarray(design.rod_mass),
            rod_inertia_transverse=np.asarray(rod_t),
            rod_inertia_axial=np.asarray(rod_a),
            link_radius=np.asarray(design.link_radius),
        )

    @classmethod
    def stack(cls, designs: Sequence[Design]) -> Geometry:
        """Designs stacked along a new leading axis (batch shape (len(designs),))."""
        parts = [cls.of(d) for d in designs]
        names = cls.__dataclass_fields__.keys()
        return cls(**{n: np.stack([getattr(p, n) for p in parts]) for n in names})

    @classmethod
    def from_gammas(
        cls,
        gammas: Array,
        layout: str = "radial",
        mode: str = "minus",
        link_radius: float = 0.01,
        plate_thickness: float = 0.01,
        density: float = 2700.0,
    ) -> Geometry:
        """Vectorised construction from design vectors (..., 5) in user units (θ_P in deg).

        The caller guarantees validity (the optimiser's bounds do); `Design` is the checked
        route. Rows with no θ_B get a NaN geometry, which the evaluation marks infeasible.
        """
        g = np.asarray(gammas, dtype=float)
        r_B, r_P, tP, l1, l2 = (g[..., k] for k in range(5))
        tP = np.deg2rad(tP)
        s = r_P * np.sin(tP / 2.0) / r_B
        with np.errstate(invalid="ignore"):
            tB = 2.0 * np.arcsin(np.where(s <= 1.0, s, np.nan))
        off = np.deg2rad(_PAIR_OFFSETS_DEG)
        aB = off + _PAIR_SIGNS * tB[..., None] / 2.0
        aP = off + _PAIR_SIGNS * tP[..., None] / 2.0
        zeros = np.zeros_like(aB)
        base = r_B[..., None, None] * np.stack([np.cos(aB), np.sin(aB), zeros], -1)
        plat = r_P[..., None, None] * np.stack([np.cos(aP), np.sin(aP), zeros], -1)
        if layout == "radial":
            e = np.stack([np.cos(aB), np.sin(aB), zeros], -1)
        else:
            e = _PAIR_SIGNS[:, None] * np.stack([-np.sin(aB), np.cos(aB), zeros], -1)
        h = np.cross(e, _Z)
        area = np.pi * link_radius**2
        m_a, m_r = density * area * l1, density * area * l2
        m_p = density * np.pi * r_P**2 * plate_thickness
        i_pt = m_p * (3.0 * r_P**2 + plate_thickness**2) / 12.0
        i_p = np.zeros((*g.shape[:-1], 3, 3))
        i_p[..., 0, 0] = i_pt
        i_p[..., 1, 1] = i_pt
        i_p[..., 2, 2] = m_p * r_P**2 / 2.0
        return cls(
            base=base,
            platform=plat,
            arm_dir=e,
            hinge=h,
            l1=l1,
            l2=l2,
            r_P=r_P,
            branch=np.full_like(l1, -1.0 if mode == "minus" else 1.0),
            platform_mass=m_p,
            platform_inertia=i_p,
            arm_mass=m_a,
            arm_hinge_inertia=m_a * (3.0 * link_radius**2 + l1**2) / 12.0 + m_a * l1**2 / 4.0,
            rod_mass=m_r,
            rod_inertia_transverse=m_r * (3.0 * link_radius**2 + l2**2) / 12.0,
            rod_inertia_axial=m_r * link_radius**2 / 2.0,
            link_radius=np.full_like(l1, link_radius),
        )

    def expand(self, extra: int) -> Geometry:
        """Append `extra` unit axes after the batch axes, to broadcast against poses."""
        out = {}
        for name in self.__dataclass_fields__:
            a = getattr(self, name)
            nb = len(self.shape)
            out[name] = a.reshape(a.shape[:nb] + (1,) * extra + a.shape[nb:])
        return Geometry(**out)
