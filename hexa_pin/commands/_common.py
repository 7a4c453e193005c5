"""Arguments and output helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from hexa_pin.design import LAYOUTS, MODES, PAPER_DESIGN_60, Design, parse_gamma
from hexa_pin.errors import InvalidInputError
from hexa_pin.files import jsonable

DEFAULT_GAMMA = ",".join(repr(v) for v in PAPER_DESIGN_60)


def add_design_args(parser: argparse.ArgumentParser, gamma_required: bool = False) -> None:
    """--gamma, --layout, --mode and the physical parameters of a design."""
    g = parser.add_argument_group("design")
    g.add_argument(
        "--gamma",
        required=gamma_required,
        metavar="rB,rP,thetaP,l1,l2",
        help="design vector: lengths [m], theta_P [deg] (default: the paper's design 60, "
        f"{DEFAULT_GAMMA})",
    )
    g.add_argument("--layout", default="radial", help=f"arm layout: {' | '.join(LAYOUTS)}")
    g.add_argument("--mode", default="minus", help=f"IK working mode: {' | '.join(MODES)}")
    g.add_argument("--link-radius", type=float, default=0.01, help="arm/rod radius [m]")
    g.add_argument("--plate-thickness", type=float, default=0.01, help="platform [m]")
    g.add_argument("--density", type=float, default=2700.0, help="[kg/m^3]")


def design_from_args(args: argparse.Namespace) -> Design:
    text = args.gamma if args.gamma is not None else DEFAULT_GAMMA
    return Design.from_gamma(
        parse_gamma(text),
        layout=args.layout,
        mode=args.mode,
        link_radius=args.link_radius,
        plate_thickness=args.plate_thickness,
        density=args.density,
    )


def int_at_least(low: int) -> Callable[[str], int]:
    """An argparse `type`: an integer >= `low`, refused in one line naming the value."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"{value} must be >= {low}")
        return value

    return parse


positive_int = int_at_least(1)
#: numpy's generators take seeds >= 0.
seed_int = int_at_least(0)


def parse_vector(text: str, n: int, name: str) -> np.ndarray:
    parts = text.split(",")
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        raise InvalidInputError(f"{name}={text!r}: need {n} comma-separated numbers") from None
    if values.size != n or not np.all(np.isfinite(values)):
        raise InvalidInputError(f"{name}={text!r}: need {n} finite comma-separated numbers")
    return values


def print_json(obj: Any) -> None:
    json.dump(jsonable(obj), sys.stdout, indent=2, sort_keys=False, allow_nan=False)
    sys.stdout.write("\n")
