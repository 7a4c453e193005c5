"""The optimiser's inner loop: many designs × many poses in batched calls.

`evaluate_gammas` scores design vectors on the compiled kernel (or the numpy reference), each
mirror pair of poses scored once (`hexa_pin.indices.symmetry`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import CONSTRAINT_NAMES
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices.reference import local_indices
from hexa_pin.indices.settings import IndexSettings
from hexa_pin.indices.symmetry import MirrorClasses, is_mirror_symmetric, mirror_classes

Array = NDArray[np.float64]

#: Poses evaluated per numpy call in `evaluate_gammas` (designs × workspace), to keep the
#: intermediates near `CHUNK_POSES * BYTES_PER_POSE` ≈ 0.5 GiB.
CHUNK_POSES = 65_536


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
    """Score design vectors over the settings' workspace: the optimiser's inner loop.

    Args:
        gammas: (N, 5) design vectors γ in user units (lengths [m], θ_P [deg]).
        settings: how to score (default `IndexSettings()`: the paper's cube, grid 9).
        backend: "numba" (the compiled kernel) or "numpy" (the reference).
        mirror: score each mirror pair of poses once (below).

    Returns:
        BatchEvaluation: η_J, η_M (N,), the means of 1/k_J and 1/k_M over the poses
        (eqs. 53, 60), and the worst margin (N, C) of each constraint over the poses
        (>= 0 holds; eqs. 62-64 and the singularity limits).

    Raises:
        InvalidInputError: gammas not numbers of shape (N, 5), settings not IndexSettings,
            or an unknown backend.

    Rows that are not a design at all (no θ_B, non-positive length) score 0 with every
    margin at -1, so an optimiser sees them as infeasible rather than failing. `backend`
    `numba` is the compiled kernel (`hexa_pin.kernel.kernel`); `numpy` the reference it is tested
    against. With `mirror`, a pose whose mirror image y → -y is also in the workspace is
    scored once for both (`hexa_pin.indices.symmetry`): the same scores to rounding, from 405 of
    the default grid's 729 poses.
    """
    if backend not in BACKENDS:
        raise InvalidInputError(f"backend={backend!r} is not one of {BACKENDS}")
    if settings is not None and not isinstance(settings, IndexSettings):
        raise InvalidInputError(
            f"settings must be an IndexSettings, got a {type(settings).__name__}")
    settings = settings or IndexSettings()
    raw = np.asarray(gammas)
    if raw.dtype.kind not in "fiu":  # text, booleans, objects: not design vectors
        raise InvalidInputError(f"gammas must be numbers, got an array of {raw.dtype}")
    g = np.atleast_2d(raw.astype(float))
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
            from hexa_pin.indices.fast import fast_local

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
