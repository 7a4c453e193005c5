"""Kinematic and dynamic dexterity (eqs. 50-60) and the constraints at each pose: the numpy
reference that the compiled kernel (`hexa_pin.kernel`) is tested against.

Local indices at a pose: `1/k_J` of the homogenised Jacobian J_d = [J_T, J_R / L] (L = r_P by
default, eq. 50) and `1/k_M` of M J (eq. 59). Global indices are their means over the
workspace's poses (eqs. 53, 60). A pose that is unreachable or singular has local indices 0
and fails its constraint: the evaluation never raises or returns NaN for a valid design, so
the optimiser's loop can call it on anything.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa.constraints import pose_margins
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import SINGULAR_TOL, LegState, homogenise, leg_state
from hexa_pin.families.hexa.mass_matrix import mass_matrix_from_state
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices.settings import IndexSettings, settings_for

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
