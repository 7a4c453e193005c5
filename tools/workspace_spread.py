"""The workspace volume on a spread of designs against an independent reference.

    python tools/workspace_spread.py build --fronts runs/room-radial,runs/room-tangential
    python tools/workspace_spread.py check [--steps 16,24,32,48,64,96]
    python tools/workspace_spread.py rank --fronts runs/room-radial,runs/room-tangential

`build` gathers the spread and its references into tools/workspace_spread.json: the paper's
Table 2 designs 1, 60 and 120 in every layout and mode with a usable set (the paper's rod
pairs), the radial front design of the issue, random designs meeting the paper's constraints
in each layout and mode (every link pair; seeded), and designs evenly along the fronts of
`hexa-pin optimize --objectives eta_J,volume` runs (their folders given). Each reference is
`hexa_pin.checks.cell_count.reference_volume` (cells of 1/256 of the set's extent at the
boundary, no surface, no locator) on the compiled kernel's margins, whose classification is
checked against the numpy reference on random points of the counting box.

`check` measures every design of the file with `workspace_volume` at each number of steps
(3 falsi steps; the optimiser's 16 steps with one falsi step as its own row) and prints the
error against the reference, the error bound's coverage, the coarse setting's bias and its
Spearman rank correlation with the default over each group; `rank` the same over whole
fronts (no reference needed).
"""

from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import positive_int, seed_int
from hexa_pin.families.hexa.constraints import ConstraintLimits
from hexa_pin.families.hexa.design import LAYOUTS, MODES, Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER, TABLE2
from hexa_pin.indices import IndexSettings, settings_for
from hexa_pin.indices.batch import evaluate_gammas
from hexa_pin.volume import DEFAULT_STEPS, design_bounds, workspace_volume
from hexa_pin.volume.field import ReachField, UsableField
from hexa_pin.volume.volumes import COARSE_REFINE_STEPS, COARSE_STEPS

SPREAD = Path(__file__).with_name("workspace_spread.json")
#: The issue's radial front design (every link pair).
ISSUE_GAMMA = (0.29865660460150867, 0.15, 112.35108023392691, 0.17133556433626307,
               0.392013885071495)
TABLE2_RANKS = (1, 60, 120)
#: The least usable volume [m³] of a random design kept that does not meet the paper's
#: constraints (a 10 cm cube): smaller sets are slivers no user would measure.
MIN_OTHER_VOLUME = 1e-3
#: Points of each counting box classified by both the kernel and the numpy reference.
AGREEMENT_POINTS = 2000


def settings_of(entry: dict[str, Any]) -> tuple[Design, IndexSettings]:
    """The design and settings of one entry of the spread's file."""
    design = Design.from_gamma(entry["gamma"], entry["layout"], entry["mode"])
    return design, settings_for(design, limits=ConstraintLimits(interference=entry["interference"]))


def _entry(name: str, group: str, gamma: Any, layout: str, mode: str,
           interference: str = "all") -> dict[str, Any]:
    return {"name": name, "group": group, "gamma": [float(g) for g in gamma], "layout": layout,
            "mode": mode, "interference": interference}


def _table2() -> list[dict[str, Any]]:
    return [_entry(f"table2-{r.rank}-{lay}-{mode}", "table2", r.gamma, lay, mode, "paper")
            for r in TABLE2 if r.rank in TABLE2_RANKS for lay in LAYOUTS for mode in MODES]


def _random(per_case: int, rng: np.random.Generator, tries: int = 4000) -> list[dict[str, Any]]:
    """Per layout and mode, `per_case` random designs that meet the paper's constraints and
    have a usable set (every link pair); where too few do (no radial/plus design meets
    1/k_J >= 0.2 over the paper's cube), the rest from designs with a usable set of at least
    MIN_OTHER_VOLUME."""
    out = []
    for lay in LAYOUTS:
        for mode in MODES:
            gammas = rng.uniform(PAPER_LOWER, PAPER_UPPER, (tries, 5))
            feasible = evaluate_gammas(gammas, IndexSettings(layout=lay, mode=mode)).feasible
            found = {"random": 0, "random-any": 0}
            for group, pool in (("random", gammas[feasible]), ("random-any", gammas[~feasible])):
                for g in pool:
                    if sum(found.values()) == per_case:
                        break
                    d = Design.from_gamma(g, lay, mode)
                    v = workspace_volume(d, steps=COARSE_STEPS, scan=False, reachable=False,
                                         inscribed=(), error=False).usable_volume
                    if v > (0.0 if group == "random" else MIN_OTHER_VOLUME):
                        out.append(_entry(f"{group}-{lay}-{mode}-{found[group]}", group, g,
                                          lay, mode))
                        found[group] += 1
            print(f"# random {lay}/{mode}: {int(feasible.sum())} of {tries} feasible; kept "
                  f"{found['random']} of them and {found['random-any']} others", flush=True)
    return out


def _front(folder: Path, count: int) -> list[dict[str, Any]]:
    settings = json.loads((folder / "run.json").read_text())["config"]["settings"]
    with (folder / "pareto.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    picks = np.unique(np.linspace(0, len(rows) - 1, count).round().astype(int))
    names = ("r_B", "r_P", "theta_P_deg", "l1", "l2")
    return [_entry(f"front-{settings['layout']}-{rows[i]['rank']}", f"front-{settings['layout']}",
                   [float(rows[i][n]) for n in names], settings["layout"], settings["mode"],
                   settings["limits"]["interference"]) for i in picks]


def _reference(entry: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    from hexa_pin.checks.cell_count import reference_volume

    design, settings = settings_of(entry)
    geom = Geometry.of(design)
    lower, upper = design_bounds(design, settings)
    kernel = UsableField(geom, settings)
    reach = ReachField(geom, settings)
    out: dict[str, Any] = {}
    start = time.process_time()
    for key, field in (("usable", kernel), ("reachable", reach)):
        c = reference_volume(lambda p, field=field: field(p).f >= 0.0, lower, upper)
        out[key] = {"volume": c.volume, "levels": list(c.volumes), "step": c.step,
                    "evaluations": c.evaluations, "touches_box": c.touches_box}
        if key == "usable":
            box = (c.lower, c.upper)
    points = rng.uniform(*box, (AGREEMENT_POINTS, 3))
    numpy = UsableField(geom, settings, backend="numpy")
    agree = int(np.count_nonzero((kernel(points).f >= 0.0) == (numpy(points).f >= 0.0)))
    out["numpy_agreement"] = [agree, AGREEMENT_POINTS]
    out["cpu_s"] = time.process_time() - start
    return out


def build(args: argparse.Namespace) -> int:
    rng = np.random.default_rng(args.seed)
    entries = [*_table2(), _entry("issue-radial-front", "issue", ISSUE_GAMMA, "radial", "minus")]
    entries += _random(args.random, rng)
    for folder in args.fronts.split(",") if args.fronts else []:
        entries += _front(Path(folder), args.front_designs)
    kept = []
    for entry in entries:
        entry["reference"] = _reference(entry, rng)
        ref = entry["reference"]
        print(f"# {entry['name']}: usable {ref['usable']['volume']:.6g} m^3 (levels "
              f"{', '.join(f'{v:.6g}' for v in ref['usable']['levels'])}), reachable "
              f"{ref['reachable']['volume']:.6g}; numpy agrees at {ref['numpy_agreement'][0]}"
              f"/{ref['numpy_agreement'][1]}; {ref['cpu_s']:.1f} s", flush=True)
        if ref["usable"]["volume"] > 0.0:
            kept.append(entry)
    text = json.dumps({"seed": args.seed, "designs": kept}, indent=1)
    Path(args.out).write_text(text + "\n")
    print(f"{len(kept)} designs with a usable set -> {args.out}")
    return 0


def _measure(entry: dict[str, Any], steps: int, refine: int) -> dict[str, float]:
    design, settings = settings_of(entry)
    start = time.process_time()
    r = workspace_volume(design, settings, steps=steps, refine_steps=refine, scan=False,
                         inscribed=())
    return {"usable": r.usable_volume, "usable_error": r.usable_volume_error,
            "reachable": r.reachable_volume, "reachable_error": r.reachable_volume_error,
            "cpu": time.process_time() - start}


def _table(rows: dict[tuple[int, int], list[dict[str, float]]], designs: list[dict[str, Any]],
           which: list[int]) -> None:
    print("| steps, falsi steps | usable: worst (median abs) | worst design | reachable: worst "
          "(median abs) | bound holds: usable, reachable | bound / volume, median "
          "| CPU ms, median (max) |")
    print("|---|---|---|---|---|---|---|")
    for s, measured in rows.items():
        cells = []
        for key in ("usable", "reachable"):
            e = np.array([measured[i][key] / designs[i]["reference"][key]["volume"] - 1.0
                          for i in which])
            worst = int(np.argmax(np.abs(e)))
            cells.append(f"{e[worst]:+.2%} ({np.median(np.abs(e)):.2%})")
            if key == "usable":
                cells.append(designs[which[worst]]["name"])
        held = [sum(abs(measured[i][k] - designs[i]["reference"][k]["volume"])
                    <= measured[i][k + "_error"] for i in which) for k in ("usable", "reachable")]
        ratio = np.median([measured[i]["usable_error"] / measured[i]["usable"] for i in which])
        cpu = [1e3 * measured[i]["cpu"] for i in which]
        print(f"| {s[0]}, {s[1]} | {cells[0]} | {cells[1]} | {cells[2]} | {held[0]}/{len(which)},"
              f" {held[1]}/{len(which)} | {ratio:.2%} | {np.median(cpu):.0f} ({max(cpu):.0f}) |")


def check(args: argparse.Namespace) -> int:
    from scipy.stats import spearmanr

    designs = json.loads(Path(args.file).read_text())["designs"]
    settings = [(COARSE_STEPS, COARSE_REFINE_STEPS)] + [(int(s), 3) for s in args.steps.split(",")]
    rows = {s: [_measure(e, *s) for e in designs] for s in settings}
    necked = [i for i, d in enumerate(designs)
              if (d["layout"], d["mode"]) == ("tangential", "plus")]
    rest = [i for i in range(len(designs)) if i not in necked]
    print(f"{len(designs)} designs; error = value / reference - 1, the reference the adaptive "
          "cell count; the bound holds where |value - reference| <= the reported error\n")
    for label, which in (("every layout and mode but tangential/plus", rest),
                         ("tangential/plus (necks about 1 cm wide)", necked)):
        if which:
            print(f"{label}: {len(which)} designs\n")
            _table(rows, designs, which)
            print()
    coarse, default = (COARSE_STEPS, COARSE_REFINE_STEPS), (DEFAULT_STEPS, 3)
    if default in rows:
        print("the optimiser's setting against the default, per group of designs:\n")
        for group in sorted({d["group"] for d in designs}):
            k = [i for i, d in enumerate(designs) if d["group"] == group]
            a = np.array([rows[coarse][i]["usable"] for i in k])
            b = np.array([rows[default][i]["usable"] for i in k])
            rho = spearmanr(a, b)[0] if len(k) > 2 else np.nan
            print(f"  {group}: {len(k)} designs, coarse / default - 1: median "
                  f"{np.median(a / b - 1):+.2%}, range {np.min(a / b - 1):+.2%}.."
                  f"{np.max(a / b - 1):+.2%}; Spearman rho {rho:.3f}")
    return 0


def rank(args: argparse.Namespace) -> int:
    """The optimiser's setting against the default over a whole front (no reference)."""
    from scipy.stats import spearmanr

    for folder in args.fronts.split(","):
        entries = _front(Path(folder), args.front_designs)
        coarse = np.array([_measure(e, COARSE_STEPS, COARSE_REFINE_STEPS)["usable"]
                           for e in entries])
        default = np.array([_measure(e, DEFAULT_STEPS, 3)["usable"] for e in entries])
        r = coarse / default - 1.0
        print(f"{folder}: {len(entries)} front designs, coarse ({COARSE_STEPS} steps, "
              f"{COARSE_REFINE_STEPS} falsi step) / default ({DEFAULT_STEPS}, 3) - 1: median "
              f"{np.median(r):+.2%}, range {r.min():+.2%}..{r.max():+.2%}; Spearman rho "
              f"{spearmanr(coarse, default)[0]:.4f}")
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="what", required=True)
    b = sub.add_parser("build", help="gather the spread and compute its references")
    b.add_argument("--fronts", default="", help="optimize run folders, comma-separated")
    b.add_argument("--front-designs", type=positive_int, default=6,
                   help="designs taken evenly along each front (default 6)")
    b.add_argument("--random", type=positive_int, default=4,
                   help="random feasible designs per layout and mode (default 4)")
    b.add_argument("--seed", type=seed_int, default=1, help="(default 1)")
    b.add_argument("--out", default=str(SPREAD), help="(default tools/workspace_spread.json)")
    b.add_argument("--force", action="store_true", help="replace --out if it exists")
    b.set_defaults(func=build)
    c = sub.add_parser("check", help="the volume against the references, by steps")
    c.add_argument("--file", default=str(SPREAD), help="(default tools/workspace_spread.json)")
    c.add_argument("--steps", default="16,24,32,48,64,96",
                   help="steps across the set, 3 falsi steps each (default 16,24,32,48,64,96)")
    c.set_defaults(func=check)
    r = sub.add_parser("rank", help="the optimiser's setting against the default on fronts")
    r.add_argument("--fronts", required=True, help="optimize run folders, comma-separated")
    r.add_argument("--front-designs", type=positive_int, default=40,
                   help="designs taken evenly along each front (default 40)")
    r.set_defaults(func=rank)
    args = p.parse_args(argv)
    for folder in getattr(args, "fronts", "").split(",") if getattr(args, "fronts", "") else []:
        if not all((Path(folder) / name).is_file() for name in ("run.json", "pareto.csv")):
            p.error(f"--fronts {folder!r}: not a finished optimize run (run.json, pareto.csv)")
    if args.what == "check" and not Path(args.file).is_file():
        p.error(f"--file {args.file!r}: no such file (make it with `build`)")
    if args.what == "build" and Path(args.out).exists() and not args.force:
        p.error(f"--out {args.out!r} exists: give --force to replace it")
    return int(args.func(args))


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
