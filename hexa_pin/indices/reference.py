"""Kinematic and dynamic dexterity (eqs. 50-60) and the constraints at each pose: the numpy
reference that the compiled kernel (`hexa_pin.kernel`) is tested against.

Local indices at a pose: `1/k_J` of the homogenised Jacobian J_d = [J_T, J_R / L] (L = r_P by
default, eq. 50) and `1/k_M` of M J (eq. 59). Global indices are their means over the
workspace's poses (eqs. 53, 60). A pose that is unreachable or singular has local indices 0
and fails its constraint: the evaluation never raises or returns NaN for a valid design, so
the optimiser's loop can call it on anything.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.constraints import pose_margins
from hexa_pin.design import Design
from hexa_pin.dynamics import mass_matrix_from_state
from hexa_pin.geometry import Geometry
from hexa_pin.indices.settings import IndexSettings, settings_for
from hexa_pin.kinematics import SINGULAR_TOL, LegState, homogenise, leg_state
from hexa_pin.workspace import Workspace

Array = NDArray[np.float64]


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
    """The global indices of one design over a workspace, and everything behind them.

    eta_J, eta_M: means of the local 1/k_J, 1/k_M over the poses (eqs. 53, 60), in [0, 1];
    min_/max_: their extremes; inv_kJ, inv_kM: (N,) per pose; margins: each constraint's
    worst margin (>= 0 holds; angles [rad], clearances [m], reach and indices unitless);
    pose_margins: the same per pose (N,); feasible: every margin holds.
    """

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


def global_indices(
    design: Design,
    workspace: Workspace | None = None,
    settings: IndexSettings | None = None,
) -> GlobalIndices:
    """The global dexterity indices and constraint margins of one design (eqs. 50-64).

    Args:
        design: the Design scored.
        workspace: the poses (default: the settings' workspace, the paper's cube at grid 9).
        settings: how to score (default: `settings_for(design)`, matching its layout, mode
            and physical data).

    Returns:
        GlobalIndices: η_J and η_M, the means over the poses of 1/k_J (of the homogenised
        J, eq. 50) and 1/k_M (of M J, eq. 59), both in [0, 1]; their extremes and per-pose
        values; each constraint's worst margin (>= 0 holds) and per-pose margins.
        Unreachable or singular poses score 0 and fail their constraint; nothing raises
        or returns NaN for a valid design.
    """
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
