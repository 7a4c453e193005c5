"""Every number the paper gives, as data: its design problem and what it reports.

The search ranges (eq. 65), the workspace cube (section 5), the Bees Algorithm's Table 1,
Table 2 and the statements around Figs. 6-13. Nothing here is computed by hexa-pin; the
rest of the package imports these instead of restating them, and the report puts hexa-pin's
own evaluation next to each reported value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

#: The paper's search ranges (eq. 65), user units (θ_P in degrees).
PAPER_LOWER = np.array([0.15, 0.10, 20.0, 0.15, 0.20])
PAPER_UPPER = np.array([0.30, 0.15, 120.0, 0.25, 0.45])

#: The paper's design 60 (Table 2), used throughout the docs and tests.
PAPER_DESIGN_60 = (0.1912, 0.1498, 119.9891, 0.2500, 0.4162)

#: The paper's workspace: a cube of side 0.1 m centred 0.3 m below the base [m].
PAPER_CENTER = (0.0, 0.0, 0.30)
PAPER_SIDE = 0.10
#: The paper's cube as a box: its lower and upper corners [m].
PAPER_BOX: tuple[tuple[float, float, float], tuple[float, float, float]] = (
    (PAPER_CENTER[0] - PAPER_SIDE / 2, PAPER_CENTER[1] - PAPER_SIDE / 2,
     PAPER_CENTER[2] - PAPER_SIDE / 2),
    (PAPER_CENTER[0] + PAPER_SIDE / 2, PAPER_CENTER[1] + PAPER_SIDE / 2,
     PAPER_CENTER[2] + PAPER_SIDE / 2),
)

#: Table 1: the Bees Algorithm's scouts n, selected sites m and recruits per site nsp, and the
#: neighbourhood half-widths in user units (0.02 m for lengths, 2° for θ_P).
TABLE1_SCOUTS = 150
TABLE1_SITES = 70
TABLE1_RECRUITS = 30
TABLE1_NGH: tuple[float, ...] = (0.02, 0.02, 2.0, 0.02, 0.02)


@dataclass(frozen=True)
class Table2Row:
    """One row of the paper's Table 2: rank on its front, its indices and design vector."""

    rank: int
    eta_J: float
    eta_M: float
    gamma: tuple[float, float, float, float, float]  # r_B, r_P [m], theta_P [deg], l1, l2 [m]


#: The paper's Table 2: selected points of its Pareto front (120 non-dominated designs).
TABLE2: tuple[Table2Row, ...] = (
    Table2Row(1, 0.4303, 0.0802, (0.2152, 0.1500, 119.4262, 0.2486, 0.4492)),
    Table2Row(2, 0.4319, 0.0800, (0.2122, 0.1494, 119.6254, 0.2497, 0.4488)),
    Table2Row(3, 0.4330, 0.0799, (0.2120, 0.1499, 119.6315, 0.2498, 0.4464)),
    Table2Row(59, 0.4490, 0.0760, (0.1912, 0.1500, 119.9856, 0.2497, 0.4164)),
    Table2Row(60, 0.4493, 0.0759, (0.1912, 0.1498, 119.9891, 0.2500, 0.4162)),
    Table2Row(61, 0.4495, 0.0758, (0.1919, 0.1497, 119.9809, 0.2497, 0.4147)),
    Table2Row(118, 0.4571, 0.0699, (0.1701, 0.1481, 119.9918, 0.2499, 0.3773)),
    Table2Row(119, 0.4572, 0.0699, (0.1703, 0.1482, 119.9858, 0.2498, 0.3761)),
    Table2Row(120, 0.4573, 0.0695, (0.1698, 0.1496, 119.9961, 0.2496, 0.3727)),
)

#: Size of the paper's front (Table 2's caption).
FRONT_SIZE = 120

#: The design whose workspace maps the paper shows (Figs. 12-13).
MAP_DESIGN_RANK = 60

#: Planes of Figs. 12-13 [m], the platform's height above the base.
MAP_PLANES_Z: tuple[float, float, float] = (0.25, 0.30, 0.35)

#: Design 60, 1/k_J at the centre (x = y = 0) of each plane (Fig. 12).
CENTRE_INV_KJ: tuple[float, float, float] = (0.5317, 0.5311, 0.5192)
#: Design 60, 1/k_M at the centre of each plane (Fig. 13).
CENTRE_INV_KM: tuple[float, float, float] = (0.0882, 0.0805, 0.0713)
#: Design 60: the smallest 1/k_J over the three planes, at a corner of z = 0.25 m.
MIN_INV_KJ = 0.3848
MIN_INV_KJ_PLANE_Z = 0.25
#: Design 60: the largest 1/k_J is at the centre of the z = 0.25 m plane.
MAX_INV_KJ_PLANE_Z = 0.25
#: Design 60: the plane with the highest mean 1/k_J.
HIGHEST_MEAN_INV_KJ_PLANE_Z = 0.35

#: Trends of the front (Figs. 7-11), in words and as checkable statements.
#: Parameters that sit near their upper bound all along the front.
NEAR_UPPER_BOUND: tuple[str, ...] = ("r_P", "theta_P", "l1")
#: Along the front, raising these raises η_M and lowers η_J.
TRADE_OFF_PARAMETERS: tuple[str, ...] = ("r_B", "l2")
TRENDS_TEXT: tuple[str, ...] = (
    "r_P, theta_P and l1 sit near their upper bounds on the whole front",
    "raising r_B or l2 raises eta_M and lowers eta_J",
    "1/k_M at the plane centres falls with height (Fig. 13)",
)


def table2_gammas() -> NDArray[np.float64]:
    """Table 2's design vectors (9, 5), user units."""
    return np.array([row.gamma for row in TABLE2], dtype=float)


def table2_ranges() -> dict[str, tuple[float, float]]:
    """The ranges of η_J and η_M over Table 2, whose rows include both ends of the front."""
    eta_j = [row.eta_J for row in TABLE2]
    eta_m = [row.eta_M for row in TABLE2]
    return {"eta_J": (min(eta_j), max(eta_j)), "eta_M": (min(eta_m), max(eta_m))}


def map_design() -> Table2Row:
    return next(row for row in TABLE2 if row.rank == MAP_DESIGN_RANK)
