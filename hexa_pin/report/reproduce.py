"""`hexa-pin reproduce`: verify, optimise, compare with the paper, write the report.

Stages: (1) the analytic model against Pinocchio for the paper's design 60 in each layout
and working mode;
(2) the paper's Table 2 designs and design 60's workspace maps scored under every layout,
working mode and variant (`compare.VARIANTS`); (3) the paper's optimisation (Bees Algorithm,
Table 1) once per layout, working mode and set of interference pairs, each beside `optimize`'s
default algorithm at the same budget and seed (how much of the gap to the paper's front is the
algorithm's convergence); (4) figures; (5) `report.json` and `REPORT.md`.
Every number in the report comes from this run, except the paper's (`hexa_pin.families.hexa.paper`).
"""

from __future__ import annotations

import itertools
import json
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, replace
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin import __version__
from hexa_pin.errors import InvalidInputError, ModelFileError
from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.constraints import INTERFERENCE_MODES, ConstraintLimits
from hexa_pin.families.hexa.design import LAYOUTS, MODES, Design
from hexa_pin.indices import IndexSettings
from hexa_pin.io.files import atomic_write_bytes, foreign_entries, jsonable, output_folder
from hexa_pin.io.locks import FOLDER_LOCK, hold_lock
from hexa_pin.optim.config import RunConfig, settings_dict
from hexa_pin.optim.config import default_algorithm as default_algorithm_for
from hexa_pin.optim.folder import RUN_FILE, load_config
from hexa_pin.optim.run import resume_run, start_run
from hexa_pin.report import claims, compare

REPORT_FILE = "REPORT.md"
JSON_FILE = "report.json"
RUNS_DIR = "runs"
FIGURES_DIR = "figures"
#: What a report folder holds (besides hexa-pin's locks and temporary files).
REPORT_ENTRIES = (REPORT_FILE, JSON_FILE, RUNS_DIR, FIGURES_DIR)

#: Bees Algorithm evaluations of one Table 1 iteration (70 sites x 30 recruits + 80 scouts).
BEES_ITERATION = 2180
#: The suffix of a Table 1 run's twin folder: `optimize`'s default algorithm, same budget.
DEFAULT_ALGORITHM_RUN = "default-algorithm"


@dataclass(frozen=True)
class Preset:
    """How much work a reproduction does. `evaluations` is per layout and working mode."""

    name: str
    evaluations: int
    grid: int
    map_grid: int
    verify_poses: int
    algorithm_params: Mapping[str, Any] = field(default_factory=dict)


#: The default: six Table 1 iterations after the first scouts per run. The eight runs
#: (2 layouts x 2 modes x 2 sets of interference pairs) and their default-algorithm twins:
#: 324 s for the whole report on two cores shared with other work, 284 s of it optimising
#: (measured; 65 s in all on a quiet machine before the twins).
DEFAULT = Preset("default", 150 + 6 * BEES_ITERATION, 9, compare.MAP_GRID, 40)
#: Paper scale: the paper does not state its iteration count; 50 Table 1 iterations per run,
#: 8x the default's evaluations (measured: 6 min for the whole report on two cores).
FULL = Preset("full", 150 + 50 * BEES_ITERATION, 9, 41, 200)
#: For tests: a tiny swarm on a 3-point grid (seconds).
QUICK = Preset("quick", 120, 3, 5, 3,
               {"n_scouts": 20, "n_sites": 4, "n_recruits": 5})
PRESETS = {p.name: p for p in (DEFAULT, FULL, QUICK)}


@dataclass(frozen=True)
class ReproduceOptions:
    preset: Preset = DEFAULT
    seed: int = 1
    layout_modes: tuple[tuple[str, str], ...] = compare.LAYOUT_MODES
    interferences: tuple[str, ...] = INTERFERENCE_MODES
    workers: int = 2
    force: bool = False


Progress = Callable[[str, int, int], None]  # stage, done, total


def check_out_dir(out: Path, opts: ReproduceOptions) -> None:
    """Refuse an --out that holds a finished report, or an unfinished one made with other
    options; an unfinished one made with these is continued (its runs resume)."""
    if out.exists() and not out.is_dir():
        raise InvalidInputError(f"--out {out} exists and is not a folder")
    foreign = foreign_entries(out, REPORT_ENTRIES) if out.is_dir() else []
    if foreign:  # --force or not: a report goes into a folder of its own
        more = f" and {len(foreign) - 3} more" if len(foreign) > 3 else ""
        raise InvalidInputError(
            f"--out {str(out)!r} holds files that are not a report's "
            f"({', '.join(map(repr, foreign[:3]))}{more}); give a new or empty folder")
    if opts.force:
        return
    present = [m for m in (REPORT_FILE, JSON_FILE) if (out / m).exists()]
    if present:
        raise ModelFileError(
            f"--out {out} holds another report ({', '.join(present)}); use --force to replace it"
        )
    for layout, mode, interference, twin in all_runs(opts):
        run_dir = out / RUNS_DIR / run_name(layout, mode, interference, twin)
        if not (run_dir / RUN_FILE).exists():  # not started: started afresh
            continue
        try:
            same = load_config(run_dir).digest() == run_config(opts, layout, mode,
                                                                 interference, twin).digest()
        except ModelFileError:
            same = False
        if not same:
            raise ModelFileError(
                f"--out {out} holds an unfinished report whose run {run_dir.name} was made "
                "with other options or is unreadable; give the options it was started with to "
                "continue it, or --force to replace it"
            )


def run_config(opts: ReproduceOptions, layout: str, mode: str, interference: str,
               default_algorithm: bool = False) -> RunConfig:
    """The optimisation run of one layout, working mode and set of interference pairs: the
    paper's Table 1 Bees (the preset's), or `optimize`'s default algorithm for the budget."""
    settings = IndexSettings(layout=layout, mode=mode, grid=opts.preset.grid,
                             limits=ConstraintLimits(interference=interference))
    algorithm, params = "bees", dict(opts.preset.algorithm_params)
    if default_algorithm:
        algorithm, params = default_algorithm_for(opts.preset.evaluations)
    return RunConfig(algorithm=algorithm, seed=opts.seed, evaluations=opts.preset.evaluations,
                     settings=settings_dict(settings), algorithm_params=params)


def combo_name(layout: str, mode: str) -> str:
    return f"{layout}-{mode}"


def run_name(layout: str, mode: str, interference: str, default_algorithm: bool = False) -> str:
    name = f"{layout}-{mode}-{interference}-pairs"
    return f"{name}-{DEFAULT_ALGORITHM_RUN}" if default_algorithm else name


def run_list(opts: ReproduceOptions) -> list[tuple[str, str, str]]:
    return [(lay, mode, i) for lay, mode in opts.layout_modes for i in opts.interferences]


def all_runs(opts: ReproduceOptions) -> list[tuple[str, str, str, bool]]:
    """Every run: each Table 1 run, then its default-algorithm twin."""
    return [(*run, twin) for run in run_list(opts) for twin in (False, True)]


def clear_previous(out: Path) -> None:
    """Remove the run and figure folders a previous report wrote (only names this module
    gives them), so a replaced report holds nothing stale."""
    import shutil

    for lay, mode, interference, twin, sub in itertools.product(
            LAYOUTS, MODES, INTERFERENCE_MODES, (False, True), (RUNS_DIR, FIGURES_DIR)):
        path = out / sub / run_name(lay, mode, interference, twin)
        if path.is_symlink():  # not a folder of ours: leave it, and say so
            raise InvalidInputError(
                f"--out {out}: {path} is a symbolic link, not a folder hexa-pin "
                "wrote; move it away to replace the report")
        if path.is_dir():
            shutil.rmtree(path)


def _write_text(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, text.encode())


# ---- stages -----------------------------------------------------------------------------------
def run_verify(opts: ReproduceOptions, progress: Progress | None) -> dict[str, Any]:
    from hexa_pin.checks.verify import verify

    gamma = paper.map_design().gamma
    # Every layout-mode, whatever the run compares: the check is of the model, and some
    # layout-modes of design 60 reach no regular pose (verify skips those).
    designs = [Design.from_gamma(gamma, layout=lay, mode=mode)
               for lay, mode in compare.LAYOUT_MODES]
    rng = np.random.default_rng(opts.seed)
    done = [0]

    def tick(n: int) -> None:
        done[0] += n
        if progress:
            progress("verify", done[0], opts.preset.verify_poses)

    report = verify(designs, opts.preset.verify_poses, rng, progress=tick)
    return report.to_dict()


def run_comparisons(opts: ReproduceOptions, progress: Progress | None) -> dict[str, Any]:
    base = IndexSettings(grid=opts.preset.grid)
    out: dict[str, Any] = {}
    total = len(opts.layout_modes) * len(compare.VARIANTS)
    done = 0
    for layout, mode in opts.layout_modes:
        entry: dict[str, Any] = {"table2": {}, "design60": {}}
        for var in compare.VARIANTS:
            rows = compare.table2(layout, mode, var, base)
            maps = compare.design_maps(layout, mode, var, base, n=opts.preset.map_grid)
            entry["table2"][var.name] = [r.to_dict() for r in rows]
            entry["design60"][var.name] = maps.summary()
            done += 1
            if progress:
                progress("compare", done, total)
        d60 = Design.from_gamma(paper.map_design().gamma, layout=layout, mode=mode)
        entry["touching_links_design60"] = compare.touching_pairs(d60, base.workspace())
        out[combo_name(layout, mode)] = entry
    return out


def run_optimisations(out: Path, opts: ReproduceOptions,
                      progress: Progress | None) -> dict[str, Any]:
    """Each Table 1 run's entry, with its default-algorithm twin's under `default_algorithm`."""
    import contextlib

    from hexa_pin.optim.results import load_pareto

    results: dict[str, Any] = {}
    todo = all_runs(opts)
    total = opts.preset.evaluations * len(todo)
    offset = 0  # evaluations the runs before spent (a run may pass its budget)
    runner_ctx: Any = contextlib.nullcontext(None)
    if opts.workers > 1:
        from hexa_pin.optim.parallel import process_runner

        runner_ctx = process_runner(opts.workers)
    with runner_ctx as runner:
        for layout, mode, interference, twin in todo:
            config = run_config(opts, layout, mode, interference, twin)
            name = run_name(layout, mode, interference, twin)
            run_dir = out / RUNS_DIR / name
            base = offset

            def tick(state: Any, base: int = base) -> None:
                if progress:
                    progress("optimise", base + int(state.algorithm.evaluator.n_eval), total)

            if (run_dir / RUN_FILE).exists():  # an interrupted report's: checked to be ours
                summary = resume_run(run_dir, runner=runner, progress=tick)
            else:
                summary = start_run(config, run_dir, force=True, runner=runner, progress=tick)
            assert summary is not None
            offset += summary.evaluations
            entry: dict[str, Any] = {
                "layout": layout, "mode": mode, "interference": interference,
                "run_dir": str(Path(RUNS_DIR) / name),
                "evaluations": summary.evaluations, "archive_size": summary.archive_size,
                "hypervolume": summary.hypervolume, "wall_time_s": summary.wall_time,
                "config": config.to_json(), "front": None,
            }
            if summary.archive_size:
                front = load_pareto(run_dir)
                entry["front"] = compare.front_trends(front.gammas, front.eta_J, front.eta_M)
                if not twin:
                    entry["selected"] = compare.selected_rows(front.gammas, front.eta_J,
                                                              front.eta_M)
            if twin:
                results[run_name(layout, mode, interference)]["default_algorithm"] = entry
            else:
                results[name] = entry
    return results


def run_figures(out: Path, opts: ReproduceOptions, comparisons: Mapping[str, Any],
                progress: Progress | None) -> dict[str, list[str]]:
    from hexa_pin.report.plots import write_run_figures

    written: dict[str, list[str]] = {}
    todo = run_list(opts)
    for k, (layout, mode, interference) in enumerate(todo, start=1):
        name = run_name(layout, mode, interference)
        rows = comparisons[combo_name(layout, mode)]["table2"]["baseline"]
        ours = [(r["eta_J"], r["eta_M"]) for r in rows]
        maps = compare.design_maps(layout, mode, compare.variant("baseline"),
                                   IndexSettings(grid=opts.preset.grid),
                                   n=opts.preset.map_grid)
        paths = write_run_figures(out / RUNS_DIR / name, out / FIGURES_DIR / name,
                                  ours_table2=ours, maps=maps,
                                  label=f"{layout}, {mode}, {interference} pairs",
                                  force=True)  # its own folder, in the report it owns
        written[name] = [str(p.relative_to(out)) for p in paths]
        if progress:
            progress("figures", k, len(todo))
    return written


# ---- the whole job ----------------------------------------------------------------------------
def reproduce(out: Path | str, opts: ReproduceOptions,
              progress: Progress | None = None) -> dict[str, Any]:
    """Run every stage into `out`; the report document (also written as report.json).

    The folder is owned for the whole job (`hexa_pin.io.locks`): another process writing
    there is refused."""
    out = Path(out)
    check_out_dir(out, opts)
    output_folder(out, "--out")
    with hold_lock(out / FOLDER_LOCK, f"report folder {str(out)!r}"):
        check_out_dir(out, opts)  # again: until now another process could have written there
        if opts.force:
            clear_previous(out)
        return _reproduce(out, opts, progress)


def _reproduce(out: Path, opts: ReproduceOptions, progress: Progress | None) -> dict[str, Any]:
    """`reproduce` into a folder this process owns."""
    from hexa_pin.report.markdown import render

    t0 = time.perf_counter()
    timings: dict[str, float] = {}

    def timed(name: str, fn: Callable[[], Any]) -> Any:
        t = time.perf_counter()
        value = fn()
        timings[name] = time.perf_counter() - t
        return value

    verify_doc = timed("verify", lambda: run_verify(opts, progress))
    comparisons = timed("compare", lambda: run_comparisons(opts, progress))
    runs = timed("optimise", lambda: run_optimisations(out, opts, progress))
    figures = timed("figures", lambda: run_figures(out, opts, comparisons, progress))
    doc = build_document(opts, verify_doc, comparisons, runs, figures)
    timings["total"] = time.perf_counter() - t0
    doc["wall_time_s"] = timings
    text = json.dumps(jsonable(doc), indent=2, allow_nan=False) + "\n"
    _write_text(out / JSON_FILE, text)
    _write_text(out / REPORT_FILE, render(doc))
    return doc


def build_document(opts: ReproduceOptions, verify_doc: Mapping[str, Any],
                   comparisons: Mapping[str, Any], runs: Mapping[str, Any],
                   figures: Mapping[str, list[str]]) -> dict[str, Any]:
    checks: dict[str, Any] = {}
    for name, entry in comparisons.items():
        per_variant = {}
        for var in compare.VARIANTS:
            values = claims.value_checks(entry["table2"][var.name], entry["design60"][var.name])
            per_variant[var.name] = [c.to_dict() for c in values]
        fronts = {}
        for run in runs.values():
            if combo_name(run["layout"], run["mode"]) != name:
                continue
            front = run["front"]
            trend = compare.trend_checks(front) if front else {
                k: None for k in compare.trend_checks(compare.paper_front_trends())}
            fronts[run["interference"]] = [c.to_dict()
                                           for c in claims.front_checks(front, trend)]
        checks[name] = {"values": per_variant, "front": fronts}
    preset = replace(opts.preset, algorithm_params=dict(opts.preset.algorithm_params))
    return {
        "hexa_pin_version": __version__,
        "created_utc": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "preset": asdict(preset),
        "seed": opts.seed,
        "interference_in_runs": list(opts.interferences),
        "agreement_rel_tol": compare.AGREEMENT_REL_TOL,
        "variants": [{"name": v.name, "label": v.label, "candidate": v.candidate}
                     for v in compare.VARIANTS],
        "paper": {
            "table2": [asdict(r) for r in paper.TABLE2],
            "front_size": paper.FRONT_SIZE,
            "centre_inv_kJ": paper.CENTRE_INV_KJ,
            "centre_inv_kM": paper.CENTRE_INV_KM,
            "min_inv_kJ": paper.MIN_INV_KJ,
            "trends": paper.TRENDS_TEXT,
            "table2_trends": compare.paper_front_trends(),
        },
        "verify": verify_doc,
        "comparisons": comparisons,
        "runs": runs,
        "checks": checks,
        "figures": figures,
    }


__all__ = ["DEFAULT", "FULL", "PRESETS", "QUICK", "ReproduceOptions", "reproduce"]
