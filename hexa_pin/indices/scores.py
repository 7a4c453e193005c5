"""One design's global indices and constraint margins over a workspace (eqs. 50-64): the
public `global_indices`, on the compiled kernel (`hexa_pin.indices.fast`) by default and on
the numpy reference (`hexa_pin.indices.reference`) with `backend="numpy"`; the two agree to
1e-10 (tests/test_indices_backends.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import CONSTRAINT_NAMES
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices.batch import BACKENDS
from hexa_pin.indices.reference import local_indices
from hexa_pin.indices.settings import IndexSettings, settings_for

Array = NDArray[np.float64]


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
    backend: str = "numba",
) -> GlobalIndices:
    """The global dexterity indices and constraint margins of one design (eqs. 50-64).

    Args:
        design: the Design scored.
        workspace: the poses (default: the settings' workspace, the paper's cube at grid 9).
        settings: how to score (default: `settings_for(design)`, matching its layout, mode
            and physical data).
        backend: "numba", the compiled kernel (about 1.2 µs per pose), or "numpy", the
            reference it is tested against (about 40 µs per pose).

    Returns:
        GlobalIndices: η_J and η_M, the means over the poses of 1/k_J (of the homogenised
        J, eq. 50) and 1/k_M (of M J, eq. 59), both in [0, 1]; their extremes and per-pose
        values; each constraint's worst margin (>= 0 holds) and per-pose margins.
        Unreachable or singular poses score 0 and fail their constraint; nothing raises
        or returns NaN for a valid design.

    Raises:
        InvalidInputError: an unknown backend.
    """
    if backend not in BACKENDS:
        raise InvalidInputError(f"backend={backend!r} is not one of {BACKENDS}")
    settings = settings or settings_for(design)
    ws = workspace or settings.workspace()
    geom = Geometry.of(design)
    if backend == "numba":
        inv_kJ, inv_kM, margins = _kernel_scores(design, ws, settings)
    else:
        local = local_indices(geom, leg_state(geom, ws.positions, ws.rotations), settings)
        inv_kJ, inv_kM, margins = local.inv_kJ, local.inv_kM, local.margins
    worst = {k: float(np.min(v)) for k, v in margins.items()}
    return GlobalIndices(
        design=design,
        workspace=ws,
        eta_J=float(np.mean(inv_kJ)),
        eta_M=float(np.mean(inv_kM)),
        min_inv_kJ=float(np.min(inv_kJ)),
        max_inv_kJ=float(np.max(inv_kJ)),
        min_inv_kM=float(np.min(inv_kM)),
        max_inv_kM=float(np.max(inv_kM)),
        inv_kJ=inv_kJ,
        inv_kM=inv_kM,
        margins=worst,
        pose_margins=margins,
        feasible=all(v >= 0.0 for v in worst.values()),
    )


def _kernel_scores(design: Design, ws: Workspace, settings: IndexSettings
                   ) -> tuple[Array, Array, dict[str, Array]]:
    """Per-pose 1/k_J, 1/k_M (N,) and margins by name (N,) on the compiled kernel, for a
    design with the settings' bodies replaced by its own (as the reference takes them)."""
    from hexa_pin.indices.fast import design_geometry, fast_local  # numba: compiled on use

    kJ, kM, m = fast_local(design_geometry(design), ws.positions, ws.rotations, settings)
    margins = {n: m[0, :, CONSTRAINT_NAMES.index(n)] for n in settings.constraint_names}
    return kJ[0], kM[0], margins
