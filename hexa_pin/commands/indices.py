"""`hexa-pin indices`: global dexterity and constraint margins of one design."""

from __future__ import annotations

import argparse
import math

from hexa_pin.commands._common import add_design_args, design_from_args, positive_int, print_json
from hexa_pin.constraints import INTERFERENCE_MODES, ConstraintLimits
from hexa_pin.dynamics import MASS_MODELS
from hexa_pin.indices import global_indices, settings_for
from hexa_pin.workspace import DEFAULT_GRID

_UNITS = {
    "reach": "",
    "universal_joint": "deg",
    "spherical_joint": "deg",
    "rod_clearance": "m",
    "arm_clearance": "m",
    "inv_kJ": "",
    "inv_kM": "",
}


def add_index_args(parser: argparse.ArgumentParser) -> None:
    """Workspace, index and constraint options shared with `optimize`."""
    g = parser.add_argument_group("workspace and indices")
    g.add_argument("--grid", type=positive_int, default=DEFAULT_GRID,
                   help=f"points per axis of the paper's cube (default {DEFAULT_GRID})")
    g.add_argument("--tilt", type=float, default=0.0, metavar="DEG",
                   help="also tilt the platform about x and y up to DEG (default 0)")
    g.add_argument("--tilt-steps", type=positive_int, default=3,
                   help="tilt values per axis when --tilt > 0 (default 3)")
    g.add_argument("--mass-model", choices=MASS_MODELS, default="exact")
    g.add_argument("--interference", choices=INTERFERENCE_MODES, default="all",
                   help="link pairs checked: all rods and arms, or the paper's rod pairs")
    g.add_argument("--length", type=float, default=None, metavar="L",
                   help="homogenising length of J [m] (default r_P, eq. 50)")


def limits_from_args(args: argparse.Namespace) -> ConstraintLimits:
    return ConstraintLimits(interference=args.interference)


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg,unused-ignore]
    p = sub.add_parser(
        "indices",
        help="global dexterity indices and constraint margins of a design",
        description="Evaluate eta_J, eta_M, their extremes over the workspace and every "
        "constraint's worst margin (>= 0 holds) for one design.",
    )
    add_design_args(p)
    add_index_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    design = design_from_args(args)
    settings = settings_for(
        design,
        grid=args.grid,
        max_tilt_deg=args.tilt,
        tilt_steps=args.tilt_steps if args.tilt > 0 else 1,
        mass_model=args.mass_model,
        length=args.length,
        limits=limits_from_args(args),
    )
    result = global_indices(design, settings=settings)
    summary = result.summary()
    if args.json:
        print_json(summary)
        return 0
    print(f"design  gamma={summary['gamma']}  layout={design.layout}  mode={design.mode}  "
          f"theta_B={math.degrees(design.theta_B):.4f} deg")
    print(f"grid    {result.workspace.grid} ({result.workspace.size} poses)")
    print(f"eta_J   {result.eta_J:.4f}   (1/k_J in [{result.min_inv_kJ:.4f}, "
          f"{result.max_inv_kJ:.4f}])")
    print(f"eta_M   {result.eta_M:.4f}   (1/k_M in [{result.min_inv_kM:.4f}, "
          f"{result.max_inv_kM:.4f}])")
    print("constraint margins (worst over the workspace, >= 0 holds):")
    for name, value in result.margins.items():
        unit = _UNITS.get(name, "")
        shown = math.degrees(value) if unit == "deg" else value
        status = "ok" if value >= 0 else "FAILS"
        print(f"  {name:<16} {shown:+.6g} {unit:<3} {status}")
    print("feasible" if result.feasible else f"infeasible: {', '.join(result.failing)}")
    return 0
