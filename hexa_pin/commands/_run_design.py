"""`--from RUN --rank K`: take a design from a run's Pareto front instead of `--gamma`."""

from __future__ import annotations

import argparse
from dataclasses import replace

from hexa_pin.commands._common import (
    design_from_args,
    given_design_options,
    path_arg,
    positive_int,
)
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.indices import IndexSettings, settings_for

#: Design fields a run's settings may fix; otherwise the command-line values apply.
PHYSICAL = ("link_radius", "plate_thickness", "density")


def add_run_args(parser: argparse.ArgumentParser) -> None:
    g = parser.add_argument_group("design from a run (instead of --gamma)")
    g.add_argument("--from", dest="run", type=path_arg, metavar="RUN",
                   help="run folder holding pareto.csv")
    g.add_argument(
        "--rank", type=positive_int, metavar="K", help="row K (1-based) of the run's front"
    )


def design_from_run_or_args(args: argparse.Namespace) -> Design:
    """The design named by `--from/--rank`, else by the design arguments.

    From a run, layout and mode are the run's, and so are the physical data it recorded,
    unless one of the design options is given: it takes precedence.
    """
    if args.run is None:
        if args.rank is not None:
            raise InvalidInputError("--rank needs --from RUN")
        return design_from_args(args)
    if args.gamma is not None:
        raise InvalidInputError("give either --gamma or --from RUN --rank K, not both")
    if args.rank is None:
        raise InvalidInputError(f"--from {args.run}: also give --rank K")
    designs = front_designs(args)
    if not 1 <= args.rank <= len(designs):
        raise InvalidInputError(
            f"--rank {args.rank} is outside the front of {args.run} (ranks 1..{len(designs)})"
        )
    return designs[args.rank - 1]


def front_designs(args: argparse.Namespace) -> list[Design]:
    """Every design of `--from RUN`'s front, in rank order, with the physical data the run
    was scored with where it recorded them, unless a design option is given."""
    from hexa_pin.optim.results import load_pareto

    front = load_pareto(args.run)
    settings = front.config.get("settings") or {}
    changes = {k: settings[k] for k in PHYSICAL if k in settings}
    changes.update(given_design_options(args))
    return [d.replace(**changes) for d in front.designs]


def settings_of_run_or_design(args: argparse.Namespace, design: Design) -> IndexSettings:
    """How a design is scored: as its run scored it (workspace, mass model, limits...) when
    it comes from `--from RUN`, else with the defaults for the design."""
    if args.run is not None:
        from hexa_pin.optim.folder import load_config

        run = load_config(args.run).build_settings()
        if isinstance(run, IndexSettings):  # not a run scored by another evaluator
            return replace(run, layout=design.layout, mode=design.mode,
                           link_radius=design.link_radius,
                           plate_thickness=design.plate_thickness, density=design.density)
    return settings_for(design)
