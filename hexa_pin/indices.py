"""Kinematic and dynamic dexterity (eqs. 50-60) and the constraints, over a workspace.

Local indices at a pose: `1/k_J` of the homogenised Jacobian J_d = [J_T, J_R / L] (L = r_P by
default, eq. 50) and `1/k_M` of M J (eq. 59). Global indices are their means over the
workspace's poses (eqs. 53, 60). A pose that is unreachable or singular has local indices 0
and fails its constraint: the evaluation never raises or returns NaN for a valid design, so
the optimiser's loop can call it on anything.

`evaluate_gammas` is the optimiser's inner loop: many designs × many poses in batched calls,
each mirror pair of poses scored once (`hexa_pin.symmetry`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass, field

import numpy as np
from numpy.typing import NDArray

from hexa_pin.constraints import CONSTRAINT_NAMES, ConstraintLimits, pose_margins
from hexa_pin.design import LAYOUTS, MODES, Design, check_physical
from hexa_pin.dynamics import MASS_MODELS, mass_matrix_from_state
from hexa_pin.errors import InvalidInputError
from hexa_pin.geometry import Geometry
from hexa_pin.kinematics import SINGULAR_TOL, LegState, homogenise, leg_state
from hexa_pin.symmetry import MirrorClasses, is_mirror_symmetric, mirror_classes
from hexa_pin.workspace import DEFAULT_GRID, Workspace, check_box, check_tilts, orientation_count

Array = NDArray[np.float64]

#: Poses evaluated per numpy call in `evaluate_gammas` (designs × workspace), to keep the
#: intermediates near `CHUNK_POSES * BYTES_PER_POSE` ≈ 0.5 GiB.
CHUNK_POSES = 65_536

@dataclass(frozen=True)
class IndexSettings:
    """Everything that fixes how a design is scored. Frozen and picklable.

    `grid` points per axis of the paper's cube, or of `box` = (lower, upper) corners [m] when
    given; `max_tilt_deg`/`tilt_steps` add orientations;
    `length` is the homogenising length of the Jacobian (None: the design's r_P);
    `dynamic_length`, if set, homogenises M J the same way (the paper does not).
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
            if v is not None and not (math.isfinite(v) and v > 0):
                raise InvalidInputError(f"{name}={v} must be a positive length [m] or None")

    def geometry(self, gammas: Array) -> Geometry:
        """Designs (N, 5) in user units with these settings' layout, mode and bodies."""
        return Geometry.from_gammas(
            gammas, self.layout, self.mode, self.link_radius, self.plate_thickness, self.density
        )

    def workspace(self) -> Workspace:
        if self.box is None:
            return Workspace.paper_cube(self.grid, self.max_tilt_deg, self.tilt_steps)
        return Workspace.box(*self.box, self.grid, self.max_tilt_deg, self.tilt_steps)

    def to_dict(self) -> dict[str, object]:
        return asdict(self)

    @property
    def orientations(self) -> int:
        """Platform orientations per position: the tilt grid's, or identity alone."""
        return orientation_count(self.max_tilt_deg, self.tilt_steps)

    @property
    def constraint_names(self) -> tuple[str, ...]:
        if self.limits.check_arms:
            return CONSTRAINT_NAMES
        return tuple(n for n in CONSTRAINT_NAMES if n != "arm_clearance")


def inverse_condition(a: Array) -> Array:
    """σ_min/σ_max of each matrix (..., m, n), in [0, 1]."""
    s = np.linalg.svd(a, compute_uv=False)
    return s[..., -1] / s[..., 0]


def regular_mask(geom: Geometry, state: LegState) -> NDArray[np.bool_]:
    """Poses that are reachable and away from serial and parallel singularities."""
    return (
        state.reachable
        & (state.serial_measure(geom) >= SINGULAR_TOL)
        & (state.parallel_measure(geom) >= SINGULAR_TOL)
    )


def _sanitised(state: LegState, regular: NDArray[np.bool_]) -> LegState:
    """The state with J_X = I and λ_q = 1 at irregular poses, so batched solves never fail."""
    eye = np.broadcast_to(np.eye(6), state.JX.shape)
    JX = np.where(regular[..., None, None], state.JX, eye)
    jq = np.where(regular[..., None], state.jq, 1.0)
    return LegState(
        state.theta,
        state.reach_margin,
        state.P,
        state.Rp,
        state.U,
        state.dU,
        state.lam,
        JX,
        jq,
        state.rotation,
    )


@dataclass(frozen=True)
class LocalIndices:
    """Per-pose results (...,): local indices (0 where irregular), margins, regularity."""

    inv_kJ: Array
    inv_kM: Array
    regular: NDArray[np.bool_]
    margins: dict[str, Array]


def index_matrices(
    geom: Geometry, state: LegState, settings: IndexSettings
) -> tuple[NDArray[np.bool_], Array, Array]:
    """The regular poses of `state`, and at each pose the two matrices whose inverse
    condition numbers are the local indices: the homogenised J and M J (those of J = I at
    irregular poses, where the indices are 0 anyway)."""
    regular = regular_mask(geom, state)
    clean = _sanitised(state, regular)
    J = clean.J
    length = geom.r_P if settings.length is None else np.full_like(geom.r_P, settings.length)
    length = np.broadcast_to(length, state.theta.shape[:-1])
    MJ = mass_matrix_from_state(geom, clean, settings.mass_model) @ J
    if settings.dynamic_length is not None:
        MJ = homogenise(MJ, settings.dynamic_length)
    return regular, homogenise(J, length), MJ


def local_indices(geom: Geometry, state: LegState, settings: IndexSettings) -> LocalIndices:
    """Local indices and every constraint margin at each pose of `state`."""
    regular, Jd, MJ = index_matrices(geom, state, settings)
    inv_kJ = np.where(regular, inverse_condition(Jd), 0.0)
    inv_kM = np.where(regular, inverse_condition(MJ), 0.0)
    margins = pose_margins(geom, state, settings.limits)
    margins["inv_kJ"] = inv_kJ - settings.limits.min_inv_kJ
    margins["inv_kM"] = inv_kM - settings.limits.min_inv_kM
    return LocalIndices(inv_kJ, inv_kM, regular, margins)


@dataclass(frozen=True)
class GlobalIndices:
    """The global indices of one design over a workspace, and everything behind them."""

    design: Design
    workspace: Workspace
    eta_J: float
    eta_M: float
    min_inv_kJ: float
    max_inv_kJ: float
    min_inv_kM: float
    max_inv_kM: float
    inv_kJ: Array  # (N,) per pose, for plotting
    inv_kM: Array
    margins: dict[str, float]  # worst over the workspace; >= 0 holds
    pose_margins: dict[str, Array]  # (N,) per pose
    feasible: bool

    @property
    def failing(self) -> tuple[str, ...]:
        """Names of the constraints that fail somewhere in the workspace."""
        return tuple(k for k, v in self.margins.items() if v < 0.0)

    @property
    def failing_poses(self) -> dict[str, int]:
        """How many of the workspace's poses each failing constraint fails at."""
        return {k: int(np.count_nonzero(self.pose_margins[k] < 0.0)) for k in self.failing}

    def summary(self) -> dict[str, object]:
        return {
            "gamma": list(self.design.gamma),
            "layout": self.design.layout,
            "mode": self.design.mode,
            "theta_B_deg": math.degrees(self.design.theta_B),
            "grid": list(self.workspace.grid),
            "poses": self.workspace.size,
            "workspace": self.workspace.description,
            "box": [corner.tolist() for corner in self.workspace.bounds],
            "eta_J": self.eta_J,
            "eta_M": self.eta_M,
            "min_inv_kJ": self.min_inv_kJ,
            "max_inv_kJ": self.max_inv_kJ,
            "min_inv_kM": self.min_inv_kM,
            "max_inv_kM": self.max_inv_kM,
            "feasible": self.feasible,
            "failing": list(self.failing),
            "failing_poses": self.failing_poses,
            "margins": dict(self.margins),
            "outside_paper_ranges": list(self.design.outside()),
        }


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


def global_indices(
    design: Design,
    workspace: Workspace | None = None,
    settings: IndexSettings | None = None,
) -> GlobalIndices:
    """η_J, η_M, extremes, per-pose maps and constraint margins of one design."""
    settings = settings or settings_for(design)
    ws = workspace or settings.workspace()
    geom = Geometry.of(design)
    state = leg_state(geom, ws.positions, ws.rotations)
    local = local_indices(geom, state, settings)
    worst = {k: float(np.min(v)) for k, v in local.margins.items()}
    return GlobalIndices(
        design=design,
        workspace=ws,
        eta_J=float(np.mean(local.inv_kJ)),
        eta_M=float(np.mean(local.inv_kM)),
        min_inv_kJ=float(np.min(local.inv_kJ)),
        max_inv_kJ=float(np.max(local.inv_kJ)),
        min_inv_kM=float(np.min(local.inv_kM)),
        max_inv_kM=float(np.max(local.inv_kM)),
        inv_kJ=local.inv_kJ,
        inv_kM=local.inv_kM,
        margins=worst,
        pose_margins=local.margins,
        feasible=all(v >= 0.0 for v in worst.values()),
    )


def position_indices(
    design: Design, positions: Array, settings: IndexSettings | None = None
) -> tuple[Array, Array]:
    """1/k_J and 1/k_M at each position (N, 3) -> (N,), the worst over the settings'
    orientations (identity alone when they have no tilts): what a map of the workspace shows,
    since the singularity limits hold pose by pose."""
    settings = settings or settings_for(design)
    ws = Workspace.tilted(positions, settings.max_tilt_deg, settings.tilt_steps)
    geom = Geometry.of(design)
    local = local_indices(geom, leg_state(geom, ws.positions, ws.rotations), settings)
    shape = (-1, settings.orientations)  # position-major
    return local.inv_kJ.reshape(shape).min(axis=1), local.inv_kM.reshape(shape).min(axis=1)


@dataclass(frozen=True)
class BatchEvaluation:
    """Scores of N designs: global indices (N,), worst margins (N, C) (>= 0 holds)."""

    eta_J: Array
    eta_M: Array
    margins: Array
    constraint_names: tuple[str, ...]

    @property
    def feasible(self) -> NDArray[np.bool_]:
        return np.all(self.margins >= 0.0, axis=-1)


BACKENDS: tuple[str, ...] = ("numba", "numpy")


def evaluate_gammas(
    gammas: Array,
    settings: IndexSettings | None = None,
    backend: str = "numba",
    mirror: bool = True,
) -> BatchEvaluation:
    """Score design vectors (N, 5) in user units (θ_P in deg) over the settings' workspace.

    Rows that are not a design at all (no θ_B, non-positive length) score 0 with every
    margin at -1, so an optimiser sees them as infeasible rather than failing. `backend`
    `numba` is the compiled kernel (`hexa_pin.fast`); `numpy` the reference it is tested
    against. With `mirror`, a pose whose mirror image y → -y is also in the workspace is
    scored once for both (`hexa_pin.symmetry`): the same scores to rounding, from 405 of
    the default grid's 729 poses.
    """
    if backend not in BACKENDS:
        raise InvalidInputError(f"backend={backend!r} is not one of {BACKENDS}")
    settings = settings or IndexSettings()
    g = np.atleast_2d(np.asarray(gammas, dtype=float))
    if g.ndim != 2 or g.shape[1] != 5:
        raise InvalidInputError(f"gammas must have shape (N, 5), got {g.shape}")
    ws, pairs = _workspace_classes(settings)
    every = MirrorClasses.each_pose(ws.size)
    names = settings.constraint_names
    n = g.shape[0]
    eta_J, eta_M = np.zeros(n), np.zeros(n)
    margins = np.full((n, len(names)), -1.0)
    valid = _valid_rows(g)
    rows = np.flatnonzero(valid)
    per_chunk = max(1, CHUNK_POSES // ws.size)
    for start in range(0, rows.size, per_chunk):
        idx = rows[start : start + per_chunk]
        geom = settings.geometry(g[idx])
        symmetric = mirror and is_mirror_symmetric(geom, settings.limits.rod_pairs)
        poses = pairs if symmetric else every
        positions, rotations = poses.positions(ws), poses.rotations(ws)
        if backend == "numba":
            from hexa_pin.fast import fast_local

            kJ, kM, m = fast_local(geom, positions, rotations, settings)
            cols = [CONSTRAINT_NAMES.index(k) for k in names]
            pose_m = m[..., cols]
        else:
            state = leg_state(geom.expand(1), positions, rotations)
            local = local_indices(geom.expand(1), state, settings)
            kJ, kM = local.inv_kJ, local.inv_kM
            pose_m = np.stack([local.margins[k] for k in names], axis=-1)
        eta_J[idx] = poses.mean(kJ)
        eta_M[idx] = poses.mean(kM)
        margins[idx] = pose_m.min(axis=-2)
    return BatchEvaluation(eta_J, eta_M, margins, names)


@functools.lru_cache(maxsize=8)
def _workspace_classes(settings: IndexSettings) -> tuple[Workspace, MirrorClasses]:
    """The settings' workspace and its mirror pairs: the same for every batch of a run, and
    the search for pairs costs ~2 % of a batch's scoring."""
    ws = settings.workspace()
    return ws, mirror_classes(ws)


def _valid_rows(g: Array) -> NDArray[np.bool_]:
    finite = np.all(np.isfinite(g), axis=1)
    with np.errstate(invalid="ignore"):
        positive = np.all(g[:, [0, 1, 3, 4]] > 0, axis=1)
        angle = (g[:, 2] > 0) & (g[:, 2] <= 120.0)
        chord = g[:, 1] * np.sin(np.deg2rad(g[:, 2]) / 2.0) <= g[:, 0]
    return finite & positive & angle & chord
