"""The boundary of a set on the grid, located between grid points, and the volume it encloses.

Marching cubes (scikit-image's, Lewiner's variant, which gives a closed manifold surface)
runs on the component's indicator (+1 at its grid points, -1 elsewhere), so every vertex it
makes sits at the midpoint of a grid edge that joins a point of the component to a point
outside it. Each such edge is then searched for the boundary itself: regula falsi on the
field's f, with the Illinois rule so that a kink or jump in f (where the deciding constraint
changes) cannot stall it, `REFINE_STEPS` evaluations per edge, the estimate being the linear
interpolation within the last bracket. The vertex is moved there. The volume is that of the
closed triangle mesh (the divergence theorem: the sum of the signed tetrahedra that its
triangles make with the origin), exact for the mesh; what remains is the mesh's chords of a
curved surface, second order in the grid step (the convergence table in tools/README.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.volume.lattice import OUTSIDE, Evaluated, Field

Array = NDArray[np.float64]

#: Field evaluations per boundary edge. With f smooth along the edge the first falsi step
#: alone is second order; the Illinois steps make a kink cost a few more, not a stall.
REFINE_STEPS = 3
#: A falsi step is kept this fraction of the bracket away from its ends, so a bracket
#: always shrinks even where f is flat on one side.
FALSI_GUARD = 0.02
#: A normal whose |z| component exceeds this faces up or down; below it, sideways.
FACING_Z = 0.5


@dataclass(frozen=True)
class Surface:
    """A closed triangle mesh: vertices (V, 3) [m], faces (F, 3) (outward by the right-hand
    rule), and at each vertex the index `code` of the constraint that bounds the set there
    (into `names`)."""

    vertices: Array
    faces: NDArray[np.int64]
    code: NDArray[np.int8]
    names: tuple[str, ...]

    @property
    def volume(self) -> float:
        """The enclosed volume [m³]."""
        if self.faces.size == 0:
            return 0.0
        a, b, c = (self.vertices[self.faces[:, k]] for k in range(3))
        return float(np.einsum("ij,ij->", a, np.cross(b, c)) / 6.0)

    def face_normals(self) -> tuple[Array, Array]:
        """Outward unit normals (F, 3) and areas (F,) [m²] of the faces."""
        a, b, c = (self.vertices[self.faces[:, k]] for k in range(3))
        n = np.cross(b - a, c - a)
        area = np.linalg.norm(n, axis=1)
        return n / np.where(area > 0.0, area, 1.0)[:, None], area / 2.0

    def bounded_by(self) -> dict[str, Bound]:
        """Each constraint that bounds the set, by its share of the surface, largest first."""
        if self.faces.size == 0:
            return {}
        normals, area = self.face_normals()
        face_code = self.code[self.faces[:, 0]]
        total = float(area.sum()) or 1.0
        facing = np.where(normals[:, 2] > FACING_Z, 2, np.where(normals[:, 2] < -FACING_Z, 0, 1))
        out = {}
        for k in np.unique(face_code):
            sel = face_code == k
            z = self.vertices[self.faces[sel]][..., 2]
            share = float(area[sel].sum())
            parts = [float(area[sel & (facing == side)].sum()) / share for side in range(3)]
            out[self.names[int(k)]] = Bound(share / total, float(z.min()), float(z.max()), *parts)
        return dict(sorted(out.items(), key=lambda kv: -kv[1].share))


@dataclass(frozen=True)
class Bound:
    """Where one constraint bounds a set: its share of the surface's area, the z range [m]
    of that part, and the shares of that part facing the base (outward normal toward -z),
    sideways, and away from it (+z)."""

    share: float
    z_low: float
    z_high: float
    toward_base: float
    sideways: float
    away_from_base: float


def boundary_surface(
    evaluated: Evaluated,
    member: NDArray[np.int64],
    field: Field,
    names: tuple[str, ...],
    refine_steps: int = REFINE_STEPS,
) -> Surface:
    """The refined boundary of the grid points `member` (sorted flat indices).

    A neighbour of a member that is not one should have been evaluated (a flood fill's
    shell; one that was not is evaluated here); the field is evaluated `refine_steps`
    times per boundary edge (0: the linear interpolation of the grid's f alone)."""
    from skimage.measure import marching_cubes  # 0.3-0.6 s to import: only when used

    lat = evaluated.lattice
    if member.size == 0:
        return Surface(np.empty((0, 3)), np.empty((0, 3), np.int64), np.empty(0, np.int8), names)
    ijk = evaluated.ijk(member)
    lo = ijk.min(axis=0) - 1  # a layer of non-members all round, so the surface closes
    sub = np.full(tuple(ijk.max(axis=0) - lo + 2), -1.0, np.float32)
    sub[tuple((ijk - lo).T)] = 1.0
    verts, faces, _, _ = marching_cubes(sub, 0.0, method="lewiner")
    verts = verts.astype(np.float64) + lo  # lattice index coordinates
    base = np.floor(verts + 1e-9).astype(np.int64)
    axis = np.argmax(np.abs(verts - base - 0.5) < 0.25, axis=1)  # the edge's direction
    other = base.copy()
    other[np.arange(len(base)), axis] += 1
    a = np.ravel_multi_index(base.T, lat.shape)
    b = np.ravel_multi_index(other.T, lat.shape)
    a_in = _is_member(member, a)
    inner = np.where(a_in, a, b)
    outer = np.where(a_in, b, a)
    # a mirror pair of edges has one boundary fraction: each pair searched once
    keys = lat.canonical(inner) * lat.size + lat.canonical(outer)
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    t, code = _refine(evaluated, field, inner[first], outer[first], refine_steps)
    t, code = t[inverse], code[inverse]
    p_in, p_out = lat.positions(inner), lat.positions(outer)
    vertices = p_in + t[:, None] * (p_out - p_in)
    surface = Surface(vertices, faces.astype(np.int64), code, names)
    if surface.volume < 0.0:  # marching cubes' winding, turned outward
        surface = Surface(vertices, surface.faces[:, ::-1].copy(), code, names)
    return surface


def _is_member(member: NDArray[np.int64], flat: NDArray[np.int64]) -> NDArray[np.bool_]:
    at = np.minimum(np.searchsorted(member, flat), len(member) - 1)
    return member[at] == flat


def _refine(
    evaluated: Evaluated,
    field: Field,
    inner: NDArray[np.int64],
    outer: NDArray[np.int64],
    steps: int,
) -> tuple[Array, NDArray[np.int8]]:
    """The boundary's fraction t in [0, 1] along each edge inner -> outer, and the code of
    the constraint failing just beyond it."""
    lat = evaluated.lattice
    p_in, p_out = lat.positions(inner), lat.positions(outer)
    f_a = evaluated.f[inner].astype(np.float64)
    f_b = evaluated.f[outer].astype(np.float64)
    code = evaluated.code[outer].copy()
    unknown = evaluated.state[outer] != OUTSIDE  # the lattice's border: never evaluated
    if unknown.any():
        values = field(p_out[unknown])
        f_b[unknown], code[unknown] = values.f, values.code
    t_a, t_b = np.zeros(len(inner)), np.ones(len(inner))
    w_a, w_b = np.ones(len(inner)), np.ones(len(inner))  # Illinois weights on f_a, f_b
    last = np.zeros(len(inner), np.int8)  # the end the last step moved: -1 a, +1 b
    for _ in range(steps):
        t = _falsi(t_a, t_b, w_a * f_a, w_b * f_b)
        values = field(p_in + t[:, None] * (p_out - p_in))
        to_a = values.f >= 0.0
        # Illinois: an end kept twice in a row weighs half, so that the next step moves it
        w_b = np.where(to_a, np.where(last == -1, w_b / 2.0, w_b), 1.0)
        w_a = np.where(to_a, 1.0, np.where(last == 1, w_a / 2.0, w_a))
        t_a, f_a = np.where(to_a, t, t_a), np.where(to_a, values.f, f_a)
        t_b, f_b = np.where(to_a, t_b, t), np.where(to_a, f_b, values.f)
        code = np.where(to_a, code, values.code).astype(np.int8)
        last = np.where(to_a, -1, 1).astype(np.int8)
    return _falsi(t_a, t_b, f_a, f_b), code


def _falsi(t_a: Array, t_b: Array, f_a: Array, f_b: Array) -> Array:
    """The zero of the line through (t_a, f_a >= 0) and (t_b, f_b < 0), kept FALSI_GUARD of
    the bracket inside it."""
    w = f_a / (f_a - f_b)
    w = np.clip(np.nan_to_num(w, nan=0.5), FALSI_GUARD, 1.0 - FALSI_GUARD)
    return t_a + w * (t_b - t_a)
