"""TOPP-RA (`toppra`) on coefficients computed elsewhere: τ = A s̈ + B ṡ² + C, ṡ² <= x_max.

toppra asks its constraints for these coefficients on the grid through a geometric path
object; here they come from the analytic inverse dynamics (`hexa_pin.cycle.timing`), so the
constraint hands over the arrays and the path object only carries the parameter's range.
Discretisation: toppra's first-order interpolation scheme by default, which also holds
each interval's torques at its end point (collocation holds them at its start only); the
refinement table in tools/README.md compares the two.
"""

from __future__ import annotations

import functools
import itertools
import logging
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import HexaPinError, InvalidInputError

Array = NDArray[np.float64]
Scheme = Literal["interpolation", "collocation"]
SCHEMES: tuple[str, ...] = ("interpolation", "collocation")
DEFAULT_SCHEME: Scheme = "interpolation"


def _toppra() -> Any:
    import toppra
    import toppra.algorithm
    import toppra.constraint

    # toppra logs a warning for each numerical retry of its forward pass; the result (or
    # its failure) is what hexa-pin reports
    logging.getLogger("toppra").setLevel(logging.ERROR)
    return toppra


def load() -> None:
    """Import toppra and build the classes now (seconds, once per process)."""
    _classes()


@functools.cache  # one pair of classes per process, not per design
def _classes() -> tuple[type, type]:
    tp = _toppra()

    class Precomputed(tp.constraint.LinearConstraint):  # type: ignore[name-defined]
        """|A s̈ + B ṡ² + C| <= peak on every motor, 0 <= ṡ² <= x_max, at the grid."""

        def __init__(self, A: Array, B: Array, C: Array, peak: float, xmax: Array,
                     scheme: str) -> None:
            super().__init__()
            self.identical = True
            self.coefficients = (A, B, C)
            self.peak, self.xmax = peak, xmax
            self.set_discretization_type(
                tp.constraint.DiscretizationType.Interpolation if scheme == "interpolation"
                else tp.constraint.DiscretizationType.Collocation)

        def compute_constraint_params(self, path: object, gridpoints: Array) -> tuple:
            A, B, C = self.coefficients
            n, dof = A.shape
            # the same F and g at every point ("identical"): |v_i| <= peak as F v <= g
            F = np.vstack([np.eye(dof), -np.eye(dof)])
            g = np.full(2 * dof, self.peak)
            xbound = np.column_stack([np.zeros(n), self.xmax])
            # toppra's order: a, b, c, F, g, u bounds, x bounds
            if self.discretization_type == tp.constraint.DiscretizationType.Collocation:
                return A, B, C, F, g, None, xbound
            a, b, c, F2, g2 = tp.constraint.canlinear_colloc_to_interpolate(
                A, B, C, F, g, None, None, gridpoints, identical=True)[:5]
            return a, b, c, F2, g2, None, xbound

    class Interval(tp.interpolator.AbstractGeometricPath):  # type: ignore[name-defined]
        """The path parameter's range [0, length]; toppra needs no more of it here."""

        def __init__(self, length: float, dof: int) -> None:
            self._interval = np.array([0.0, length])
            self._dof = dof

        @property
        def dof(self) -> int:
            return self._dof

        @property
        def path_interval(self) -> Array:
            return self._interval

        def __call__(self, s: Array, order: int = 0) -> Array:
            return np.zeros((np.size(s), self._dof))

    return Precomputed, Interval


def solve(grid: Array, A: Array, B: Array, C: Array, peak: float, xmax: Array,
          scheme: Scheme | str = DEFAULT_SCHEME, stops: NDArray[np.intp] | None = None,
          arrive: tuple[Array, Array] | None = None) -> tuple[Array, Array]:
    """The fastest rest-to-rest profile on `grid` (N + 1,) [m] under |τ_i| <= peak [N m] and
    ṡ² <= xmax (N + 1,) [m²/s²], τ = A s̈ + B ṡ² + C with A, B, C (N + 1, dof).

    `stops` (S,): interior grid points where the path stops (an unblended corner, where the
    tangent jumps): the profile is rest-to-rest on each piece between them, and `arrive`,
    A and B (S, dof) from the incoming side, hold the torque on arrival there.

    Returns:
        ṡ (N + 1,) [m/s] and s̈ (N,) [m/s²], constant over each interval.

    Raises:
        HexaPinError: TOPP-RA finds no such profile (the limits hold at no speed somewhere).
        InvalidInputError: an unknown scheme.
    """
    if scheme not in SCHEMES:
        raise InvalidInputError(f"scheme {scheme!r} is not one of {SCHEMES}")
    cuts = [0, *([] if stops is None else [int(k) for k in stops]), len(grid) - 1]
    sd, sdd = [np.zeros(1)], []
    for j, (a, b) in enumerate(itertools.pairwise(cuts)):
        Ap, Bp = A[a:b + 1].copy(), B[a:b + 1].copy()
        if arrive is not None and j < len(cuts) - 2:
            Ap[-1], Bp[-1] = arrive[0][j], arrive[1][j]
        piece = _solve_piece(grid[a:b + 1] - grid[a], Ap, Bp, C[a:b + 1], peak,
                             xmax[a:b + 1], scheme)
        sd.append(piece[0][1:])
        sdd.append(piece[1])
    return np.concatenate(sd), np.concatenate(sdd)


def _solve_piece(grid: Array, A: Array, B: Array, C: Array, peak: float, xmax: Array,
                 scheme: str) -> tuple[Array, Array]:
    """`solve` on one piece from rest to rest, its grid from 0."""
    Precomputed, Interval = _classes()
    tp = _toppra()
    constraint = Precomputed(A, B, C, peak, xmax, scheme)
    instance = tp.algorithm.TOPPRA([constraint], Interval(float(grid[-1]), A.shape[1]),
                                   gridpoints=grid, solver_wrapper="seidel")
    sdd, sd, _ = instance.compute_parameterization(0.0, 0.0)
    if sd is None or not np.all(np.isfinite(sd)) or not np.all(np.isfinite(sdd)):
        raise HexaPinError("TOPP-RA finds no motion along the path within the motor limits")
    return np.sqrt(np.maximum(np.asarray(sd, float) ** 2, 0.0)), np.asarray(sdd, dtype=float)
