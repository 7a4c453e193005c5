"""hexa-pin's numbers for the paper's designs, next to the paper's, under named variants.

Each variant changes one thing the paper leaves open or states differently from the
project's defaults (docs/derivations.md, "Where the paper leaves room"): the mass model (the
rod's spin term), which link pairs are checked for interference, the workspace grid, the
homogenising length of J and whether M J is homogenised too. Every variant is evaluated for
every layout and working mode, and the report says what each gives; none is chosen by how
well it matches.

Agreement: a value agrees with the paper's when they differ by at most `AGREEMENT_REL_TOL`
of the paper's value.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.constraints import ALL_PAIRS, ConstraintLimits, segment_distance
from hexa_pin.families.hexa.design import GAMMA_NAMES, Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import IndexSettings, evaluate_gammas
from hexa_pin.indices.maps import MAP_GRID, PlaneMaps, plane_maps

Array = NDArray[np.float64]

#: Relative band within which one of our values "agrees" with the paper's. Wider than our
#: own numerical error on these quantities (the grid's effect on η at grid 9 is under 0.7 %
#: by the convergence study; the paper's 4-digit rounding under 0.15 %), so a miss is a
#: model difference; narrower than the spread of the paper's own front (η_J 6 %, η_M 14 %),
#: so agreeing still tells the paper's designs apart.
AGREEMENT_REL_TOL = 0.03

#: A parameter "sits near its upper bound" when its median along the front lies within
#: this fraction of its search range below the upper bound (the paper's r_P, θ_P and l1
#: lie within 1.3 %, 0.6 % and 0.4 % of their ranges in Table 2).
NEAR_BOUND_FRACTION = 0.10

LAYOUT_MODES: tuple[tuple[str, str], ...] = (
    ("radial", "minus"),
    ("radial", "plus"),
    ("tangential", "minus"),
    ("tangential", "plus"),
)

#: Index settings every variant starts from (the project's defaults).
BASE_SETTINGS = IndexSettings()


@dataclass(frozen=True)
class Variant:
    """One change to the project's default scoring; `overrides(gamma)` gives the
    IndexSettings fields it changes for a design vector (user units)."""

    name: str
    label: str
    candidate: str  # which candidate cause it tests (docs/derivations.md)
    overrides: Callable[[tuple[float, ...]], dict[str, Any]] = field(repr=False)


def _fixed(**kw: Any) -> Callable[[tuple[float, ...]], dict[str, Any]]:
    return lambda gamma: dict(kw)


VARIANTS: tuple[Variant, ...] = (
    Variant("baseline", "project defaults", "none", _fixed()),
    Variant("mass_paper", "mass model 'paper' (rod spin omitted, eq. 39)",
            "omitted rod-spin term", _fixed(mass_model="paper")),
    Variant("interference_paper", "interference 'paper' (no meeting rod pairs, no arms)",
            "interference pairs", _fixed(limits=ConstraintLimits(interference="paper"))),
    Variant("grid_5", "workspace grid 5 per axis", "unstated grid", _fixed(grid=5)),
    Variant("grid_17", "workspace grid 17 per axis", "unstated grid", _fixed(grid=17)),
    Variant("length_rB", "J homogenised by L = r_B", "homogenising length",
            lambda g: {"length": float(g[0])}),
    Variant("length_l1", "J homogenised by L = l1", "homogenising length",
            lambda g: {"length": float(g[3])}),
    Variant("length_none", "J not homogenised (L = 1 m)", "homogenising length",
            _fixed(length=1.0)),
    Variant("mj_homogenised", "M J homogenised by L = r_P too", "is M J homogenised",
            lambda g: {"dynamic_length": float(g[1])}),
)
VARIANT_NAMES: tuple[str, ...] = tuple(v.name for v in VARIANTS)


def variant(name: str) -> Variant:
    for v in VARIANTS:
        if v.name == name:
            return v
    raise KeyError(name)


def settings_of(base: IndexSettings, layout: str, mode: str, var: Variant,
                gamma: tuple[float, ...]) -> IndexSettings:
    return replace(base, layout=layout, mode=mode, **var.overrides(gamma))


def rel_diff(ours: float, theirs: float) -> float:
    return (ours - theirs) / abs(theirs)


def agrees(ours: float, theirs: float) -> bool:
    return bool(math.isfinite(ours) and abs(rel_diff(ours, theirs)) <= AGREEMENT_REL_TOL)


# ---- Table 2 ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Table2Result:
    """Our evaluation of one Table 2 row."""

    rank: int
    paper_eta_J: float
    paper_eta_M: float
    eta_J: float
    eta_M: float
    feasible: bool
    failing: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "rank": self.rank, "paper_eta_J": self.paper_eta_J, "paper_eta_M": self.paper_eta_M,
            "eta_J": self.eta_J, "eta_M": self.eta_M,
            "rel_diff_eta_J": rel_diff(self.eta_J, self.paper_eta_J),
            "rel_diff_eta_M": rel_diff(self.eta_M, self.paper_eta_M),
            "feasible": self.feasible, "failing": list(self.failing),
        }


def table2(layout: str, mode: str, var: Variant,
           base: IndexSettings = BASE_SETTINGS) -> tuple[Table2Result, ...]:
    """The paper's Table 2 designs scored by hexa-pin (one call per row: a variant's settings
    may depend on the design, e.g. L = r_B)."""
    out = []
    for row in paper.TABLE2:
        s = settings_of(base, layout, mode, var, row.gamma)
        ev = evaluate_gammas(np.array([row.gamma]), s)
        failing = tuple(n for n, m in zip(ev.constraint_names, ev.margins[0], strict=True)
                        if m < 0.0)
        out.append(Table2Result(row.rank, row.eta_J, row.eta_M, float(ev.eta_J[0]),
                                float(ev.eta_M[0]), not failing, failing))
    return tuple(out)


def design_maps(layout: str, mode: str, var: Variant, base: IndexSettings = BASE_SETTINGS,
                gamma: tuple[float, ...] | None = None, n: int = MAP_GRID) -> PlaneMaps:
    gamma = gamma or paper.map_design().gamma
    s = settings_of(base, layout, mode, var, gamma)
    design = Design.from_gamma(gamma, layout=layout, mode=mode, link_radius=s.link_radius,
                               plate_thickness=s.plate_thickness, density=s.density)
    return plane_maps(design, s, n)


# ---- which links touch ------------------------------------------------------------------------
def touching_pairs(design: Design, workspace: Workspace) -> list[dict[str, Any]]:
    """Link pairs (legs numbered 1-6) closer than a link diameter somewhere in `workspace`."""
    geom = Geometry.of(design)
    state = leg_state(geom, workspace.positions, workspace.rotations)
    ok = np.asarray(state.reachable)  # per pose
    if not ok.any():
        return []
    base = np.broadcast_to(geom.base, state.U.shape)
    links = {"rod": (state.U[ok], state.P[ok]), "arm": (base[ok], state.U[ok])}
    out = []
    for kind, (a, b) in links.items():
        for i, j in ALL_PAIRS:
            d = float(segment_distance(a[:, i], b[:, i], a[:, j], b[:, j]).min())
            if d < 2.0 * design.link_radius:
                out.append({"link": kind, "legs": [i + 1, j + 1], "min_distance": d,
                            "checked_by_paper": kind == "rod"
                            and (i, j) in ConstraintLimits(interference="paper").rod_pairs})
    return out


# ---- the front's ranges and trends ------------------------------------------------------------
def front_trends(gammas: Array, eta_j: Array, eta_m: Array) -> dict[str, Any]:
    """Ranges, 'near the upper bound' and the trade-off correlations of a front."""
    from scipy.stats import spearmanr

    g = np.atleast_2d(np.asarray(gammas, float))
    out: dict[str, Any] = {
        "size": len(g),
        "eta_J": [float(np.min(eta_j)), float(np.max(eta_j))] if len(g) else None,
        "eta_M": [float(np.min(eta_m)), float(np.max(eta_m))] if len(g) else None,
        "parameters": {},
    }
    for k, name in enumerate(GAMMA_NAMES):
        col = g[:, k]
        span = PAPER_UPPER[k] - PAPER_LOWER[k]
        entry: dict[str, Any] = {"range": None, "near_upper_bound": None,
                                 "spearman_eta_J": None, "spearman_eta_M": None}
        if len(col):
            entry["range"] = [float(col.min()), float(col.max())]
            entry["near_upper_bound"] = bool(
                PAPER_UPPER[k] - np.median(col) <= NEAR_BOUND_FRACTION * span)
        if len(col) >= 3 and np.ptp(col) > 0:
            for key, eta in (("spearman_eta_J", eta_j), ("spearman_eta_M", eta_m)):
                rho = float(spearmanr(col, eta).statistic)
                entry[key] = rho if math.isfinite(rho) else None
        out["parameters"][name] = entry
    return out


def paper_front_trends() -> dict[str, Any]:
    """The same statistics over the paper's Table 2 rows (a check of the paper's claims)."""
    rows = paper.TABLE2
    return front_trends(paper.table2_gammas(), np.array([r.eta_J for r in rows]),
                        np.array([r.eta_M for r in rows]))


def trend_checks(trends: Mapping[str, Any]) -> dict[str, bool | None]:
    """The paper's trend statements, true/false for a front (None: too few points)."""
    params = trends["parameters"]
    out: dict[str, bool | None] = {}
    for name in paper.NEAR_UPPER_BOUND:
        out[f"{name} near upper bound"] = params[name]["near_upper_bound"]
    for name in paper.TRADE_OFF_PARAMETERS:
        rj, rm = params[name]["spearman_eta_J"], params[name]["spearman_eta_M"]
        out[f"{name} raises eta_M, lowers eta_J"] = (
            None if rj is None or rm is None else bool(rm > 0.0 and rj < 0.0))
    return out


def selected_rows(gammas: Array, eta_j: Array, eta_m: Array) -> list[dict[str, Any]]:
    """Rows of a front picked as the paper's Table 2 picks them: the first three, the three
    around the middle and the last three (ranks 1-based, front sorted by η_J)."""
    n = len(gammas)
    mid = n // 2
    ranks = sorted({*range(3), *range(mid - 1, mid + 2), *range(n - 3, n)} & set(range(n)))
    return [{"rank": k + 1, "eta_J": float(eta_j[k]), "eta_M": float(eta_m[k]),
             "gamma": [float(v) for v in gammas[k]]} for k in ranks]
