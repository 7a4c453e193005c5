"""The paper's statements, each checked against hexa-pin's numbers: reproduced or not.

A claim is checked per layout and working mode and per variant (`compare.VARIANTS`); the
report's verdict uses the baseline (the project's defaults) and lists the variants under
which a claim that fails there would hold.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from hexa_pin.families.hexa import paper
from hexa_pin.report.compare import agrees, rel_diff


@dataclass(frozen=True)
class Check:
    """One claim of the paper against our value(s). `worst_rel_diff` is signed, the largest
    in size over the values compared (None for yes/no statements)."""

    claim: str
    holds: bool | None  # None: cannot be checked (e.g. an empty front)
    paper: str
    ours: str
    worst_rel_diff: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"claim": self.claim, "holds": self.holds, "paper": self.paper,
                "ours": self.ours, "worst_rel_diff": self.worst_rel_diff}


def _values(ours: Sequence[float], theirs: Sequence[float]) -> tuple[bool, float]:
    diffs = [rel_diff(a, b) for a, b in zip(ours, theirs, strict=True)]
    worst = max(diffs, key=abs)
    return all(agrees(a, b) for a, b in zip(ours, theirs, strict=True)), worst


def _fmt(values: Sequence[float]) -> str:
    return ", ".join(f"{v:.4f}" for v in values)


def value_checks(rows: Sequence[Mapping[str, Any]], maps: Mapping[str, Any]) -> list[Check]:
    """Checks of Table 2 (rows as `Table2Result.to_dict`) and design 60's maps (`summary`)."""
    out = []
    for key in ("eta_J", "eta_M"):
        ok, worst = _values([r[key] for r in rows], [r[f"paper_{key}"] for r in rows])
        out.append(Check(f"Table 2 {key} (9 designs)", ok,
                         _fmt([r[f"paper_{key}"] for r in rows]),
                         _fmt([r[key] for r in rows]), worst))
    n_ok = sum(bool(r["feasible"]) for r in rows)
    out.append(Check("Table 2 designs satisfy every constraint", n_ok == len(rows),
                     f"all {len(rows)}", f"{n_ok} of {len(rows)}"))
    for key, ref in (("centre_inv_kJ", paper.CENTRE_INV_KJ),
                     ("centre_inv_kM", paper.CENTRE_INV_KM)):
        ok, worst = _values(maps[key], ref)
        name = "1/k_J" if key.endswith("kJ") else "1/k_M"
        out.append(Check(f"design 60: {name} at the plane centres", ok, _fmt(ref),
                         _fmt(maps[key]), worst))
    out.append(Check("design 60: smallest 1/k_J", agrees(maps["min_inv_kJ"], paper.MIN_INV_KJ),
                     f"{paper.MIN_INV_KJ:.4f}", f"{maps['min_inv_kJ']:.4f}",
                     rel_diff(maps["min_inv_kJ"], paper.MIN_INV_KJ)))
    for extreme, spot, plane_z in (("min", "corner", paper.MIN_INV_KJ_PLANE_Z),
                                   ("max", "centre", paper.MAX_INV_KJ_PLANE_Z)):
        z, there = maps[f"{extreme}_inv_kJ_z"], bool(maps[f"{extreme}_inv_kJ_at_{spot}"])
        word = "smallest" if extreme == "min" else "largest"
        out.append(Check(
            f"design 60: {word} 1/k_J at {'a' if spot == 'corner' else 'the'} {spot} of "
            f"z = {plane_z:.2f} m",
            there and abs(z - plane_z) < 1e-9,
            f"{spot} of z = {plane_z:.2f}",
            f"z = {z:.2f}, {spot if there else 'not ' + spot}"))
    out.append(Check(
        "design 60: z = 0.35 m has the highest mean 1/k_J",
        abs(maps["highest_mean_inv_kJ_z"] - paper.HIGHEST_MEAN_INV_KJ_PLANE_Z) < 1e-9,
        "z = 0.35", f"z = {maps['highest_mean_inv_kJ_z']:.2f}"))
    out.append(Check("design 60: 1/k_M at the plane centres falls with height",
                     bool(maps["centre_inv_kM_falls_with_height"]), "falls",
                     "falls" if maps["centre_inv_kM_falls_with_height"] else "does not fall"))
    return out


def front_checks(
    trends: Mapping[str, Any] | None, checks: Mapping[str, bool | None]
) -> list[Check]:
    """The front's ranges against Table 2's ends, and the trend statements of Figs. 7-11."""
    ranges = paper.table2_ranges()
    out = []
    for key in ("eta_J", "eta_M"):
        ref = ranges[key]
        have = trends.get(key) if trends else None
        if not have:
            out.append(Check(f"front {key} range", None, _fmt(ref), "no front"))
            continue
        ok, worst = _values(have, ref)
        out.append(Check(f"front {key} range", ok, _fmt(ref), _fmt(have), worst))
    for claim, holds in checks.items():
        out.append(Check(f"front: {claim}", holds, "yes",
                         "no front" if holds is None else ("yes" if holds else "no")))
    return out
