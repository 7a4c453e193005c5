"""`hexa-pin plot RUN_DIR`: the paper's figures for any run."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hexa_pin.commands._common import parse_vector, path_arg, positive_int
from hexa_pin.families.hexa import paper


def register(sub: Any) -> None:
    p = sub.add_parser(
        "plot",
        help="figures of a run: front, parameters along it, workspace maps, hypervolume",
        description="Write PNG and SVG figures for the run in RUN_DIR: its Pareto front with "
        "the paper's Table 2 points (Fig. 6), each design parameter along the front "
        "(Figs. 7-11), 1/k_J and 1/k_M of one design on three planes z = const of the run's "
        "workspace (the paper's 0.25, 0.30, 0.35 m for its cube; at each point the worst of "
        "a tilted run's orientations; Figs. 12-13) and the hypervolume against evaluations.",
    )
    p.add_argument("run_dir", type=path_arg, metavar="RUN_DIR",
                   help="a run folder (optimize --out)")
    p.add_argument("--out", type=path_arg, default=None, metavar="DIR",
                   help="figure folder (default: RUN_DIR/figures)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--rank", type=positive_int, default=None, metavar="K",
                       help="map design: row K (1-based) of the run's front")
    which.add_argument("--gamma", default=None, metavar="rB,rP,thetaP,l1,l2",
                       help="map design vector (default: the paper's design 60)")
    p.add_argument("--map-grid", type=positive_int, default=21,
                   help="points per axis on each map plane (default 21)")
    p.add_argument("--force", action="store_true",
                   help="replace figures of the same names already in the folder")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from hexa_pin.errors import InvalidInputError
    from hexa_pin.indices.maps import plane_maps
    from hexa_pin.optim.folder import FIGURES_DIR, load_config
    from hexa_pin.optim.results import load_pareto
    from hexa_pin.report.plots import write_run_figures

    run_dir: Path = args.run_dir
    config = load_config(run_dir)
    settings = config.build_settings()
    if args.rank is not None:
        front = load_pareto(run_dir)
        if not 1 <= args.rank <= len(front):
            raise InvalidInputError(
                f"--rank {args.rank} is outside the front of {run_dir} (ranks 1..{len(front)})")
        gamma = tuple(float(v) for v in front.gammas[args.rank - 1])
    elif args.gamma is not None:
        gamma = tuple(float(v) for v in parse_vector(args.gamma, 5, "--gamma"))
    else:
        gamma = paper.map_design().gamma
    design = settings.design(gamma)
    maps = plane_maps(design, settings, args.map_grid)
    out = args.out if args.out is not None else run_dir / FIGURES_DIR
    paths = write_run_figures(run_dir, out, maps=maps, label=f"{settings.layout}, {settings.mode}",
                              force=args.force)
    print(f"{len(paths)} files -> {out}")
    return 0
