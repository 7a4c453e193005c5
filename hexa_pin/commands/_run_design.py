"""`--from RUN --rank K`: take a design from a run's Pareto front instead of `--gamma`."""

from __future__ import annotations

import argparse

from hexa_pin.commands._common import design_from_args, positive_int
from hexa_pin.design import Design
from hexa_pin.errors import InvalidInputError

#: Design fields a run's settings may fix; otherwise the command-line values apply.
PHYSICAL = ("link_radius", "plate_thickness", "density")


def add_run_args(parser: argparse.ArgumentParser) -> None:
    g = parser.add_argument_group("design from a run (instead of --gamma)")
    g.add_argument("--from", dest="run", metavar="RUN", help="run folder holding pareto.csv")
    g.add_argument(
        "--rank", type=positive_int, metavar="K", help="row K (1-based) of the run's front"
    )


def design_from_run_or_args(args: argparse.Namespace) -> Design:
    """The design named by `--from/--rank`, else by the design arguments.

    From a run, layout and mode are the run's, and so are the physical data it recorded.
    """
    if args.run is None:
        if args.rank is not None:
            raise InvalidInputError("--rank needs --from RUN")
        return design_from_args(args)
    if args.gamma is not None:
        raise InvalidInputError("give either --gamma or --from RUN --rank K, not both")
    if args.rank is None:
        raise InvalidInputError(f"--from {args.run}: also give --rank K")
    from hexa_pin.optim.results import load_pareto

    front = load_pareto(args.run)
    if not 1 <= args.rank <= len(front):
        raise InvalidInputError(
            f"--rank {args.rank} is outside the front of {args.run} (ranks 1..{len(front)})"
        )
    # the physical data the run was scored with, where it recorded them
    settings = front.config.get("settings") or {}
    physical = {k: settings.get(k, getattr(args, k)) for k in PHYSICAL}
    return front.designs[args.rank - 1].replace(**physical)
