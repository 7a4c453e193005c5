"""The workspace volume checked by independent means.

- **Monte Carlo on the numpy reference**: uniform positions in a box, each scored by
  `hexa_pin.indices.reference` (not the kernel, not the grid): the usable share times the
  box's volume, with a Wilson score interval for the share.
- **A known answer**: one leg's reachable set. Leg i reaches P when the sphere of radius l2
  about P meets the circle of radius l1 about B_i in the plane of e_i and z (eq. 13), that
  is, with u the distance of P from the motor's axis and w its coordinate along it,
  (u - l1)² + w² <= l2² <= (u + l1)² + w²: a solid of revolution about the motor's axis.
  The plane z = 0 holds that axis and halves it, so its volume on the platform's side is
  π ∫∫_S u du dw over that region S of the (u >= 0, w) half-plane (Pappus), in closed
  form below (`one_leg_volume`).
- **The inscribed box**: sampled points of it all usable, and of the box grown by one grid
  step some not (`box_samples`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.indices.settings import IndexSettings
from hexa_pin.volume.field import ReachField, UsableField
from hexa_pin.volume.measure import Measured, Plan, measure

Array = NDArray[np.float64]

#: The normal quantile of a two-sided 95 % interval.
Z95 = 1.959963984540054


@dataclass(frozen=True)
class MonteCarlo:
    """A Monte-Carlo volume [m³]: estimate and 95 % interval, from `samples` points of which
    `hits` were usable, in a box of volume `box_volume`."""

    estimate: float
    low: float
    high: float
    samples: int
    hits: int
    box_volume: float

    def contains(self, value: float) -> bool:
        return self.low <= value <= self.high


def wilson_interval(hits: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (valid near 0 and 1 too)."""
    p = hits / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def monte_carlo_volume(design: Design, settings: IndexSettings, lower: Array, upper: Array,
                       samples: int, rng: np.random.Generator, chunk: int = 20_000
                       ) -> MonteCarlo:
    """The usable volume [m³] within [lower, upper] [m] by uniform sampling, every point
    scored by the numpy reference (all components, not only the central ones)."""
    field = UsableField(Geometry.of(design), settings, backend="numpy")
    hits = 0
    for start in range(0, samples, chunk):
        n = min(chunk, samples - start)
        hits += int(np.count_nonzero(field(rng.uniform(lower, upper, (n, 3))).f >= 0.0))
    box = float(np.prod(np.asarray(upper) - np.asarray(lower)))
    lo, hi = wilson_interval(hits, samples)
    return MonteCarlo(box * hits / samples, box * lo, box * hi, samples, hits, box)


def _half_disc_moment(c: float, r: float) -> float:
    """∫∫ u du dw over the disc (u - c)² + w² <= r², u >= 0."""
    def antiderivative(s: float) -> float:  # of 2 (s + c) sqrt(r² - s²) ds, s = u - c
        root = math.sqrt(max(r * r - s * s, 0.0))
        return -2.0 / 3.0 * root**3 + c * (s * root + r * r * math.asin(s / r))

    start = max(-r, -c)
    return 0.0 if start >= r else antiderivative(r) - antiderivative(start)


def one_leg_volume(l1: float, l2: float) -> float:
    """The volume [m³] of one leg's reachable set with z >= 0 (module docstring): inside the
    circle about (l1, 0) of radius l2 and outside the one about (-l1, 0), u >= 0; the second
    disc's part at u >= 0 lies inside the first, so it is a difference of two moments."""
    return math.pi * (_half_disc_moment(l1, l2) - _half_disc_moment(-l1, l2))


def one_leg(geom: Geometry, leg: int = 0) -> Geometry:
    """The geometry of a robot with leg `leg` alone (per-leg arrays cut to that leg)."""
    def cut(a: Array) -> Array:
        a = np.asarray(a)
        return a[leg : leg + 1] if a.ndim == 2 and a.shape[0] == 6 else a

    return Geometry(**{f.name: cut(getattr(geom, f.name)) for f in fields(Geometry)})


def measure_one_leg(design: Design, settings: IndexSettings, steps: int) -> Measured:
    """Leg 0's reachable set with z >= 0 measured by the grid method of `workspace_volume`."""
    geom = one_leg(Geometry.of(design))
    field = ReachField(geom, settings)
    centre = geom.base[0] - geom.platform[0]
    reach = design.l1 + design.l2
    lower = centre - reach
    lower[2] = -reach / steps
    return measure(field, field.names, lower, centre + reach, Plan(steps, scan=False))


def box_samples(design: Design, settings: IndexSettings, center: Array, size: Array,
                n: int = 9) -> tuple[int, int]:
    """(usable, total) of an n × n × n lattice of points of the box (faces included), each
    scored by the numpy reference."""
    axes = [np.linspace(c - s / 2.0, c + s / 2.0, n) for c, s in zip(center, size, strict=True)]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    field = UsableField(Geometry.of(design), settings, backend="numpy")
    return int(np.count_nonzero(field(points).f >= 0.0)), len(points)


def cylinder_samples(design: Design, settings: IndexSettings, center: Array, radius: float,
                     height: float, n: int = 9) -> tuple[int, int]:
    """(usable, total) of points of a vertical cylinder, its surface included: n heights,
    n radii from the axis to the side, 4n angles; scored by the numpy reference."""
    rho, phi, z = np.meshgrid(np.linspace(0.0, radius, n),
                              np.linspace(0.0, 2.0 * math.pi, 4 * n, endpoint=False),
                              np.linspace(-height / 2.0, height / 2.0, n), indexing="ij")
    points = np.asarray(center) + np.stack(
        [rho * np.cos(phi), rho * np.sin(phi), z], axis=-1).reshape(-1, 3)
    field = UsableField(Geometry.of(design), settings, backend="numpy")
    return int(np.count_nonzero(field(points).f >= 0.0)), len(points)
