"""Scores of a design: dexterity indices (eqs. 50-60) and constraint margins over a workspace.

`settings` fixes how a design is scored, `reference` is the numpy specification, `scores` one
design's global indices (on the kernel, or the reference), `batch` the optimiser's loop on the
compiled kernel (`fast` adapts the settings to `hexa_pin.kernel`), `symmetry` halves the poses
it scores, `maps` draws the indices over planes.
"""

from hexa_pin.indices.batch import BACKENDS, CHUNK_POSES, BatchEvaluation, evaluate_gammas
from hexa_pin.indices.reference import (
    LocalIndices,
    index_matrices,
    inverse_condition,
    local_indices,
    position_indices,
    regular_mask,
)
from hexa_pin.indices.scores import GlobalIndices, global_indices
from hexa_pin.indices.settings import IndexSettings, settings_for

__all__ = [
    "BACKENDS",
    "CHUNK_POSES",
    "BatchEvaluation",
    "GlobalIndices",
    "IndexSettings",
    "LocalIndices",
    "evaluate_gammas",
    "global_indices",
    "index_matrices",
    "inverse_condition",
    "local_indices",
    "position_indices",
    "regular_mask",
    "settings_for",
]
