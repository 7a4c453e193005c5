"""How far a measured volume may be from the set's: the estimator's own error bound.

Two parts, both from the measurement itself:
- **the grid**: the same component measured again on the grid of twice the step that the
  fine grid holds (every other point along each axis, the central column among them), with
  the same locator; the boundary's remaining error shrinks at least as fast as the step
  (about as its square where the boundary is smooth, measured in tools/README.md), so the
  fine volume is within |V(h) - V(2h)| of the limit. The coarse grid's points were all
  evaluated by the fine pass but for the outside ends of a few of its edges.
- **the locator**: each vertex may lie anywhere in the bracket its locator left on its edge;
  the volume's derivative with respect to the vertices turns that into m³
  (`Surface.locator_slack`).

The bound is their sum. It is a measured estimate, not a proof: a piece thinner than the
coarse step that both grids miss is in neither (tested to contain an independent reference
on a spread of designs, `python tools/workspace_spread.py check`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hexa_pin.volume.lattice import INSIDE, Evaluated, Field, Lattice, empty_arrays
from hexa_pin.volume.surface import Surface, boundary_surface


def volume_error(evaluated: Evaluated, member: NDArray[np.int64], surface: Surface,
                 field: Field, names: tuple[str, ...], refine_steps: int) -> float:
    """The error bound [m³] of `surface`'s volume, the refined boundary of the grid points
    `member` (sorted flat indices) of the pass `evaluated` (module docstring)."""
    if member.size == 0:
        return 0.0
    coarse, coarse_member = half_resolution(evaluated, member)
    if coarse_member.size == 0:  # the whole part thinner than two steps
        return abs(surface.volume) + surface.locator_slack
    twice = boundary_surface(coarse, coarse_member, field, names, refine_steps)
    return abs(surface.volume - twice.volume) + surface.locator_slack


def half_resolution(evaluated: Evaluated, member: NDArray[np.int64]
                    ) -> tuple[Evaluated, NDArray[np.int64]]:
    """The pass seen on the lattice of twice its step through the central column's points
    (and, with a mirror, closed under it too), and the members on it."""
    lat = evaluated.lattice
    column = lat.index_of(np.zeros((1, 3)))[0]
    parity = np.array([column[0] % 2, column[1] % 2, 0])
    shape = tuple(int(n) for n in (np.array(lat.shape) - parity + 1) // 2)
    coarse = Lattice(lat.origin + parity * lat.step, 2.0 * lat.step, shape,  # type: ignore[arg-type]
                     lat.mirror)

    def on_coarse(flat: NDArray[np.int64]) -> tuple[NDArray[np.bool_], NDArray[np.int64]]:
        """Which of the fine points lie on the coarse lattice, and their flat indices there
        (in the same, sorted, order)."""
        ijk = np.stack(np.unravel_index(flat, lat.shape), axis=-1) - parity
        keep = np.all((ijk >= 0) & (ijk % 2 == 0), axis=1)
        keep &= np.all(ijk // 2 < np.array(shape), axis=1)
        return keep, np.ravel_multi_index((ijk[keep] // 2).T, shape)

    state, f, code = empty_arrays(coarse)
    keep, flat = on_coarse(evaluated.shell)
    source = evaluated.shell[keep]
    state[flat], f[flat], code[flat] = (evaluated.state[source], evaluated.f[source],
                                        evaluated.code[source])
    _, inside = on_coarse(evaluated.inside)
    state[inside] = INSIDE
    _, members = on_coarse(member)
    # a member on the coarse lattice's border layer has no outside neighbour there
    ijk = np.stack(np.unravel_index(members, shape), axis=-1)
    interior = np.all((ijk > 0) & (ijk < np.array(shape) - 1), axis=1)
    ev = Evaluated(coarse, state, f, code, inside, flat, evaluated.margins[keep])
    return ev, members[interior]

