"""Every figure of one run: the front, the parameters along it, the maps, the hypervolume."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.design import GAMMA_NAMES
from hexa_pin.indices.maps import PlaneMaps
from hexa_pin.optim.objectives import DEFAULT_OBJECTIVES, objective
from hexa_pin.viz import figures

if TYPE_CHECKING:
    from matplotlib.figure import Figure

FRONT = "fig06_front"
#: The front's figure of a run of other objectives than the paper's.
OBJECTIVES_FRONT = "front"
HYPERVOLUME = "hypervolume"
MAPS = {"inv_kJ": "fig12_inv_kJ", "inv_kM": "fig13_inv_kM"}


def parameter_stem(name: str) -> str:
    k = GAMMA_NAMES.index(name)
    return f"fig{figures.PARAMETER_FIGURES[k]:02d}_{name}"


def write_run_figures(
    run_dir: Path,
    out: Path,
    ours_table2: Sequence[tuple[float, float]] | None = None,
    maps: PlaneMaps | None = None,
    label: str = "",
    force: bool = False,
) -> list[Path]:
    """Write the figures of the run in `run_dir` into folder `out` (made if missing); the
    paths written. They are written as one set (`hexa_pin.io.files.write_together`): all or
    none, refused where a file of that name exists unless `force`, with `out` owned
    throughout (`hexa_pin.io.locks`).

    A run without a front (nothing feasible found) still gets its front figure (the paper's
    points only, and ours for them) and its hypervolume figure; the parameter figures need
    a front and are skipped.
    """
    from hexa_pin.io.files import Output, check_together, output_folder, write_together
    from hexa_pin.io.locks import FOLDER_LOCK, hold_lock

    made = run_figures(run_dir, ours_table2, maps, label)
    if out.exists():  # refused before the rendering (seconds), not after
        output_folder(out, "--out")
        check_together([(out / f"{stem}.{fmt}", "--out") for stem, _ in made
                        for fmt in figures.FORMATS], force)
    rendered = []
    for stem, fig in made:
        rendered += figures.render(fig, out / stem)
    output_folder(out, "--out")
    with hold_lock(out / FOLDER_LOCK, f"figure folder {str(out)!r}"):
        return write_together([Output(p, data, "--out") for p, data in rendered], force,
                              lock=False)


def _objectives(run_dir: Path) -> tuple[str, ...]:
    from hexa_pin.optim.folder import load_config

    return load_config(run_dir).objectives


def run_figures(
    run_dir: Path,
    ours_table2: Sequence[tuple[float, float]] | None = None,
    maps: PlaneMaps | None = None,
    label: str = "",
) -> list[tuple[str, Figure]]:
    """The figures of the run in `run_dir` (`write_run_figures`), each with its file stem."""
    from hexa_pin.optim.folder import read_history
    from hexa_pin.optim.results import load_pareto

    suffix = f" ({label})" if label else ""
    made: list[tuple[str, Figure]] = []
    objectives = _objectives(run_dir)
    labels = [figures.ETA_LABELS.get(n) or objective(n).label for n in objectives]
    try:
        front = load_pareto(run_dir)
        values, gammas = front.values, front.gammas
    except ModelFileError as exc:
        if "holds no designs" not in str(exc):
            raise
        values = np.empty((0, len(objectives)))
        gammas = np.empty((0, len(GAMMA_NAMES)))
    if objectives == DEFAULT_OBJECTIVES:  # the paper's Fig. 6, with its Table 2
        paper_pts = [(r.eta_J, r.eta_M) for r in paper.TABLE2]
        made.append((FRONT, figures.front_figure(values[:, 0], values[:, 1], paper_pts,
                                                 ours_table2,
                                                 title=f"Pareto front, paper Fig. 6{suffix}")))
    else:
        made.append((OBJECTIVES_FRONT, figures.objectives_figure(
            values, labels, title=f"Pareto front: {', '.join(objectives)}{suffix}")))
    paper_run = objectives == DEFAULT_OBJECTIVES
    if len(values):
        for k, name in enumerate(GAMMA_NAMES):
            where = f", paper Fig. {figures.PARAMETER_FIGURES[k]}" if paper_run else ""
            fig = figures.parameter_figure(
                name, gammas[:, k], *zip(labels, values.T, strict=True),
                title=f"{name} along the front{where}{suffix}")
            made.append((parameter_stem(name), fig))
    evals, hv = read_history(run_dir)
    extra = {} if paper_run else {"ylabel": f"hypervolume in ({', '.join(objectives)})"}
    made.append((HYPERVOLUME, figures.hypervolume_figure(
        evals, hv, title=f"Optimiser progress{suffix}", **extra)))
    if maps is not None:
        g = ", ".join(f"{v:g}" for v in maps.design.gamma)
        for index, stem in MAPS.items():
            name = "1/k_J" if index == "inv_kJ" else "1/k_M"
            made.append((stem, figures.map_figure(maps, index,
                                                  title=f"{name}, design [{g}]{suffix}")))
    return made
