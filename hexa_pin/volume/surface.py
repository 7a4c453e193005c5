"""The boundary of a set on the grid, located between grid points, and the volume it encloses.

Marching cubes (scikit-image's, Lewiner's variant, which gives a closed manifold surface)
runs on the component's indicator (+1 at its grid points, -1 elsewhere), so every vertex it
makes sits at the midpoint of a grid edge that joins a point of the component to a point
outside it. Each such edge is then searched for the boundary itself (`locate`) and the vertex
moved there. The search works on the margin of the constraint that fails at the outside end
of the bracket, not on f, the least of the margins: f is continuous but, where another
constraint's margin is tiny everywhere inside (rods passing 0.6 mm apart across the whole
set, say), f's secant between +0.0005 inside and -0.03 outside lands 2 % of the edge from the
inside end wherever the boundary is, and the set shrinks by up to a cell all round. The
failing constraint's own margin is smooth across its zero. Each step takes, over the
constraints failing at the outside end, the nearest zero of the line through their margins at
the bracket's ends (regula falsi, with the Illinois rule so that one end cannot stay put),
evaluates the field there and keeps the half that still brackets the boundary; the estimate
is that nearest zero within the last bracket, `REFINE_STEPS` evaluations per edge. A field
without per-constraint margins (a test's solid) is searched on f.

The volume is that of the closed triangle mesh (the divergence theorem: the sum of the signed
tetrahedra that its triangles make with the origin), exact for the mesh, plus the volume
between the triangles and the curved surface through their vertices, to second order in the
step, from the vertex normals' turn along each edge (`Surface.chord_correction`): without it
the chords left the volume 2 % low at the optimiser's 16 steps and 0.24 % at 48 (median over
the designs of tools/README.md), with it 0.8 % and 0.07 %. What remains, and each vertex's
place within its last bracket (`Surface.locator_slack`), make the error bound of
`hexa_pin.volume.error`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.volume.lattice import OUTSIDE, Evaluated, Field, evaluate_once

Array = NDArray[np.float64]

#: Field evaluations per boundary edge. On the deciding constraint's smooth margin the first
#: falsi step alone is second order; the Illinois steps settle an edge where the deciding
#: constraint changes along it (tools/README.md: the error against steps).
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
    #: How much the volume [m³] could change with each vertex anywhere within the bracket
    #: its locator left (to first order in the vertices' moves).
    locator_slack: float = 0.0

    @property
    def volume(self) -> float:
        """The enclosed volume [m³]: the mesh's, with the chord correction."""
        return self.mesh_volume + self.chord_correction

    @property
    def mesh_volume(self) -> float:
        """The volume [m³] the triangles enclose."""
        return _signed_volume(self.vertices, self.faces)

    @property
    def chord_correction(self) -> float:
        """What lies between the triangles and the curved surface through their vertices
        [m³], to second order in the step: on a triangle T the surface's height above it
        averages -(1/24) Σ_e eᵀ H e over its edges e (H the height's Hessian; exact for a
        quadratic), and along an edge e from p to q, eᵀ H e ≈ -e·(n_q - n_p) with n the
        outward vertex normals (area-weighted). Positive where the set is convex."""
        if self.faces.size == 0:
            return 0.0
        v, f = self.vertices, self.faces
        a, b, c = (v[f[:, k]] for k in range(3))
        n = np.cross(b - a, c - a)  # 2 area times the unit normal
        normals = np.zeros_like(v)
        for k in range(3):
            np.add.at(normals, f[:, k], n)
        normals /= np.maximum(np.linalg.norm(normals, axis=1), np.finfo(float).tiny)[:, None]
        bend = sum(np.einsum("ij,ij->i", v[f[:, j]] - v[f[:, i]],
                             normals[f[:, j]] - normals[f[:, i]])
                   for i, j in ((0, 1), (1, 2), (2, 0)))
        return float(np.linalg.norm(n, axis=1) / 2.0 @ bend) / 24.0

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
    located = _refine(evaluated, field, inner[first], outer[first], refine_steps)
    t, code = located.t[inverse], located.code[inverse]
    p_in, p_out = lat.positions(inner), lat.positions(outer)
    vertices = p_in + t[:, None] * (p_out - p_in)
    faces = faces.astype(np.int64)
    if _signed_volume(vertices, faces) < 0.0:  # marching cubes' winding, turned outward
        faces = faces[:, ::-1].copy()
    # how far the volume could move with each vertex anywhere in its bracket
    gradient = _volume_gradient(vertices, faces)
    along = np.abs(np.einsum("ij,ij->i", gradient, p_out - p_in))
    slack = np.maximum(t - located.t_a[inverse], located.t_b[inverse] - t)
    return Surface(vertices, faces, code, names, float(along @ slack))


def _signed_volume(vertices: Array, faces: NDArray[np.int64]) -> float:
    if faces.size == 0:
        return 0.0
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->", a, np.cross(b, c)) / 6.0)


def _volume_gradient(vertices: Array, faces: NDArray[np.int64]) -> Array:
    """d(volume)/d(vertex) (V, 3) [m²]: a face (a, b, c) adds a·(b×c)/6 to the volume."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    g = np.zeros_like(vertices)
    for k, part in enumerate((np.cross(b, c), np.cross(c, a), np.cross(a, b))):
        np.add.at(g, faces[:, k], part / 6.0)
    return g


def _is_member(member: NDArray[np.int64], flat: NDArray[np.int64]) -> NDArray[np.bool_]:
    at = np.minimum(np.searchsorted(member, flat), len(member) - 1)
    return member[at] == flat


def _refine(
    evaluated: Evaluated,
    field: Field,
    inner: NDArray[np.int64],
    outer: NDArray[np.int64],
    steps: int,
) -> Located:
    """The boundary along each edge inner -> outer (module docstring)."""
    lat = evaluated.lattice
    p_in, p_out = lat.positions(inner), lat.positions(outer)
    # the inside ends' margins again (the pass keeps only the outside points'): one more
    # evaluation per boundary point, where keeping them all would cost memory per volume
    points, back = np.unique(inner, return_inverse=True)
    m_a = evaluate_once(field, lat, points).all_margins()[back]
    m_b = np.empty_like(m_a)
    code = evaluated.code[outer].copy()
    known = evaluated.state[outer] == OUTSIDE
    m_b[known] = evaluated.margins_at(outer[known])
    if not known.all():  # the lattice's border, or beyond a coarser grid's shell
        values = field(p_out[~known])
        m_b[~known], code[~known] = values.all_margins(), values.code
    return locate(field, p_in, p_out, m_a, m_b, code, steps)


def locate(field: Field, p_in: Array, p_out: Array, m_in: Array, m_out: Array,
           code_out: NDArray[np.int8], steps: int = REFINE_STEPS) -> Located:
    """The boundary of {f >= 0} on each segment p_in -> p_out (E, 3) [m], p_in inside and
    p_out outside, given the field's scaled margins (E, K) at both ends and the code of the
    constraint failing at p_out: `steps` Illinois regula-falsi steps on the margin of the
    constraint that fails at the bracket's outside end, nearest crossing first (module
    docstring); each step one evaluation of `field` per segment."""
    n = len(p_in)
    m_a, m_b, code = m_in, m_out, code_out.copy()
    t_a, t_b = np.zeros(n), np.ones(n)
    w_a, w_b = np.ones(n), np.ones(n)  # Illinois weights on m_a, m_b
    last = np.zeros(n, np.int8)  # the end the last step moved: -1 a, +1 b
    for _ in range(steps):
        t = _crossing(t_a, t_b, w_a[:, None] * m_a, w_b[:, None] * m_b)
        values = field(p_in + t[:, None] * (p_out - p_in))
        to_a = values.f >= 0.0
        # Illinois: an end kept twice in a row weighs half, so that the next step moves it
        w_b = np.where(to_a, np.where(last == -1, w_b / 2.0, w_b), 1.0)
        w_a = np.where(to_a, 1.0, np.where(last == 1, w_a / 2.0, w_a))
        t_a, t_b = np.where(to_a, t, t_a), np.where(to_a, t_b, t)
        m = values.all_margins()
        m_a, m_b = np.where(to_a[:, None], m, m_a), np.where(to_a[:, None], m_b, m)
        code = np.where(to_a, code, values.code).astype(np.int8)
        last = np.where(to_a, -1, 1).astype(np.int8)
    return Located(_crossing(t_a, t_b, m_a, m_b, guard=0.0), t_a, t_b, code)


@dataclass(frozen=True)
class Located:
    """Where the boundary crosses each edge: the estimate t, and the bracket t_a <= t <= t_b
    that holds it (fractions of the edge from its inside end, (E,) each), and the code of the
    constraint failing at the bracket's outside end."""

    t: Array
    t_a: Array
    t_b: Array
    code: NDArray[np.int8]


def _crossing(t_a: Array, t_b: Array, m_a: Array, m_b: Array,
              guard: float = FALSI_GUARD) -> Array:
    """The nearest zero, from t_a, of the lines through (t_a, m_a[k] >= 0) and
    (t_b, m_b[k]) over the constraints k that fail at t_b (m_b[k] < 0), kept `guard` of the
    bracket inside it (a point to evaluate next; 0 for the estimate). One constraint's
    margin is smooth across its own zero where the least of them (f) is not: f's secant
    from a tiny inside margin of another constraint lands next to the inside end whatever
    the boundary's position."""
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(m_b < 0.0, m_a / (m_a - m_b), np.inf)
    w = np.nan_to_num(w, nan=np.inf).min(axis=1)
    w = np.clip(np.where(np.isfinite(w), w, 0.5), guard, 1.0 - guard)
    return t_a + w * (t_b - t_a)
