"""Bees Algorithm variants against NSGA-II at equal numbers of evaluations.

Every run records every design it evaluates, in order (infeasible ones counted). A run's
front after E evaluations is the feasible non-dominated set of its first E evaluations (for
the Bees Algorithm that is its archive; for NSGA-II it is at least its population's front),
so all algorithms are judged at exactly the same budget.

Normalisation, fixed once for all runs: ideal and nadir are the component-wise min and max
of the union front (the non-dominated designs of all final fronts of all runs together), in
objective space F = (-η_J, -η_M). Hypervolume (pymoo's HV) is computed on normalised
objectives with the reference point 1.1 in each; IGD+ (pymoo's IGDPlus) against the union
front, normalised the same way. A design beyond the reference point adds nothing.

    python tools/compare_optimisers.py --evaluations 20000 --seeds 5 --grid 3 --out compare

`--objectives` compares on other objectives (`hexa-pin optimize --objectives`; the
reference point is 1.1 in every normalised objective), `--interference paper` checks only
the paper's link pairs.

writes `table.md`, `results.json` and `hv_vs_evaluations.png` into --out and prints the table.
"""

from __future__ import annotations

import argparse
import io
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import positive_int, seed_int
from hexa_pin.io.files import atomic_write_bytes
from hexa_pin.optim.archive import nondominated
from hexa_pin.optim.bees import TUNED_PARAMS

#: Hypervolume reference point, in every normalised objective: 10 % beyond the union's
#: nadir, so the extreme designs of the union front still add area.
REFERENCE = 1.1
#: Evaluation counts at which the convergence plot samples each run.
CURVE_POINTS = 40

#: name -> (algorithm, parameters). "bees" is the paper's Table 1 setting; the next four add
#: one change each, ending at `TUNED_PARAMS`; "bees-dominance" measures the other reading of
#: "best of the neighbourhood" on Table 1.
_SHRINK = {"shrink": 0.8, "stlim": 10}
_ARCHIVE = {**_SHRINK, "sites_from_archive": True}
_SMALL = {**_ARCHIVE, "n_scouts": 40, "n_sites": 30, "n_recruits": 5}
VARIANTS: dict[str, tuple[str, dict[str, Any]]] = {
    "bees": ("bees", {}),
    "bees-dominance": ("bees", {"selection": "dominance"}),
    "bees-shrink": ("bees", _SHRINK),
    "bees-archive": ("bees", _ARCHIVE),
    "bees-small-sites": ("bees", _SMALL),
    "bees-tuned": ("bees", dict(TUNED_PARAMS)),
    "nsga2": ("nsga2", {"pop_size": 100}),
    "nsga3": ("nsga3", {}),
}
assert {**_SMALL, "clip": True, "stlim": 20, "selection": "random_nd"} == TUNED_PARAMS


def one_run(variant: str, seed: int, budget: int, grid: int,
            objectives: tuple[str, ...] = ("eta_J", "eta_M"),
            interference: str = "all") -> dict[str, Any]:
    """Run one variant; return every evaluation's F and CV in order (first `budget`)."""
    from hexa_pin.optim.config import RunConfig, make_algorithm, make_problem

    name, params = VARIANTS[variant]
    config = RunConfig(algorithm=name, algorithm_params=params, objectives=objectives,
                       settings={"grid": grid, "limits": {"interference": interference}})
    alg = make_algorithm(config)
    alg.setup(make_problem(config), termination=("n_eval", budget), seed=seed)
    Fs, CVs = [], []
    t0 = time.perf_counter()
    while alg.has_next():
        alg.next()
        Fs.append(alg.off.get("F"))
        CVs.append(alg.off.get("CV")[:, 0])
    wall = time.perf_counter() - t0
    F, CV = np.concatenate(Fs)[:budget], np.concatenate(CVs)[:budget]
    return {"variant": variant, "seed": seed, "F": F, "CV": CV, "wall_s": wall}


def front_at(F: np.ndarray, CV: np.ndarray, n: int) -> np.ndarray:
    ok = CV[:n] <= 0.0
    f = F[:n][ok]
    return f[nondominated(f)] if len(f) else f


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evaluations", type=positive_int, default=20_000, help="budget per run")
    ap.add_argument("--seeds", type=positive_int, default=5, help="runs per variant")
    ap.add_argument("--first-seed", type=seed_int, default=11,
                    help="seeds FIRST..FIRST+N-1 (default 11: not the seeds 1-6 tuned on)")
    ap.add_argument("--grid", type=positive_int, default=3, help="workspace points per axis")
    ap.add_argument(
        "--variants",
        default=",".join(VARIANTS),
        help=f"comma-separated, of {','.join(VARIANTS)}",
    )
    ap.add_argument("--objectives", default="eta_J,eta_M",
                    help="two or more of hexa-pin optimize's objectives (default eta_J,eta_M)")
    ap.add_argument("--interference", choices=("all", "paper"), default="all",
                    help="link pairs checked (default all)")
    ap.add_argument("--jobs", type=positive_int, default=2, help="runs in parallel")
    ap.add_argument("--out", type=Path, default=Path("compare"), help="output folder")
    args = ap.parse_args(argv)
    variants = args.variants.split(",")
    for v in variants:
        if v not in VARIANTS:
            ap.error(f"unknown variant {v!r}; choose from {','.join(VARIANTS)}")
    args.out.mkdir(parents=True, exist_ok=True)

    from pymoo.indicators.hv import HV
    from pymoo.indicators.igd_plus import IGDPlus

    seeds = range(args.first_seed, args.first_seed + args.seeds)
    from hexa_pin.optim.objectives import parse_objectives

    objectives = parse_objectives(args.objectives)
    tasks = [(v, s, args.evaluations, args.grid, objectives, args.interference)
             for v in variants for s in seeds]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        runs = list(pool.map(one_run, *zip(*tasks, strict=True)))
    total_wall = time.perf_counter() - t0

    finals = [front_at(r["F"], r["CV"], args.evaluations) for r in runs]
    union = np.concatenate([f for f in finals if len(f)] or [np.empty((0, len(objectives)))])
    if len(union) == 0:
        print("no run found a feasible design; nothing to compare", file=sys.stderr)
        return 1
    union = union[nondominated(union)]
    ideal, nadir = union.min(axis=0), union.max(axis=0)
    span = np.where(nadir > ideal, nadir - ideal, 1.0)

    def norm(f: np.ndarray) -> np.ndarray:
        return (f - ideal) / span

    hv = HV(ref_point=np.full(len(objectives), REFERENCE))
    igd = IGDPlus(norm(union))
    grid_e = np.unique(np.linspace(0, args.evaluations, CURVE_POINTS + 1)[1:].astype(int))
    for r, final in zip(runs, finals, strict=True):
        r["hv"] = float(hv(norm(final))) if len(final) else 0.0
        r["igd_plus"] = float(igd(norm(final))) if len(final) else float("inf")
        r["front_size"] = len(final)
        r["curve"] = [
            float(hv(norm(f))) if len(f := front_at(r["F"], r["CV"], int(e))) else 0.0
            for e in grid_e
        ]

    table = summary_table(runs, variants, args)
    sys.stdout.write(table)
    atomic_write_bytes(args.out / "table.md", table.encode())
    doc = {
        "command": "python tools/compare_optimisers.py " + " ".join(sys.argv[1:] if argv is None
                                                                    else argv),
        "evaluations": args.evaluations,
        "grid": args.grid,
        "seeds": list(seeds),
        "ideal_F": ideal.tolist(),
        "nadir_F": nadir.tolist(),
        "objectives": list(objectives),
        "reference_point_normalised": [REFERENCE] * len(objectives),
        "total_wall_s": total_wall,
        "runs": [{k: v for k, v in r.items() if k not in ("F", "CV")} for r in runs],
        "curve_evaluations": grid_e.tolist(),
    }
    atomic_write_bytes(args.out / "results.json", (json.dumps(doc, indent=1) + "\n").encode())
    plot(runs, variants, grid_e, args.out / "hv_vs_evaluations.png", args)
    return 0


def summary_table(runs: list[dict[str, Any]], variants: list[str], args: Any) -> str:
    from scipy.stats import mannwhitneyu

    lines = [
        f"Budget {args.evaluations} evaluations per run (infeasible counted), workspace grid "
        f"{args.grid}, seeds {args.first_seed}..{args.first_seed + args.seeds - 1}; HV of "
        f"normalised objectives, reference {REFERENCE} in each (higher is better); IGD+ against "
        "the union front (lower is better).",
        "",
        "| variant | runs | HV median | HV q25-q75 | HV min-max | IGD+ median | IGD+ q25-q75 "
        "| front size (median) | wall s (median) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    by = {v: [r for r in runs if r["variant"] == v] for v in variants}
    for v in variants:
        hv = np.array([r["hv"] for r in by[v]])
        ig = np.array([r["igd_plus"] for r in by[v]])
        size = np.median([r["front_size"] for r in by[v]])
        wall = np.median([r["wall_s"] for r in by[v]])
        q = np.percentile
        lines.append(
            f"| {v} | {len(hv)} | {np.median(hv):.4f} | {q(hv, 25):.4f}-{q(hv, 75):.4f} | "
            f"{hv.min():.4f}-{hv.max():.4f} | {np.median(ig):.4f} | "
            f"{q(ig, 25):.4f}-{q(ig, 75):.4f} | {size:g} | {wall:.1f} |"
        )
    if "nsga2" in by:
        base = [r["hv"] for r in by["nsga2"]]
        for v in variants:
            if v != "nsga2" and len(by[v]) > 1:
                p = mannwhitneyu([r["hv"] for r in by[v]], base, alternative="two-sided").pvalue
                lines.append(f"\n{v} vs nsga2, HV: Mann-Whitney U two-sided p = {p:.3g}")
    return "\n".join(lines) + "\n"


def plot(runs: list[dict[str, Any]], variants: list[str], grid_e: np.ndarray, path: Path,
         args: Any) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12, 4.5))
    half = grid_e >= grid_e[-1] / 2
    finals, lows = {}, {}
    for v in variants:
        curves = np.array([r["curve"] for r in runs if r["variant"] == v])
        med = np.median(curves, axis=0)
        q25, q75 = np.percentile(curves, 25, axis=0), np.percentile(curves, 75, axis=0)
        finals[v], lows[v] = med[-1], q25[half][0]
        for a, sel in ((ax, slice(None)), (zoom, half)):
            (line,) = a.plot(grid_e[sel], med[sel], label=f"{v} (median of {len(curves)})")
            a.fill_between(grid_e[sel], q25[sel], q75[sel], color=line.get_color(), alpha=0.2)
    best = max(finals.values())
    close = [lows[v] for v in variants if finals[v] >= 0.97 * best]
    zoom.set_ylim(min(close), best + 0.25 * (best - min(close)) + 1e-9)
    zoom.set_title("second half of the budget, leading variants")
    for a in (ax, zoom):
        a.set_xlabel("evaluations (infeasible counted)")
        a.grid(alpha=0.3)
    ax.set_ylabel(f"hypervolume (normalised, ref {REFERENCE} in each)")
    ax.set_title(f"Hexa design problem, grid {args.grid}: median and interquartile band")
    ax.legend(fontsize=8)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
