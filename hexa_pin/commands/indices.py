"""`hexa-pin indices`: global dexterity and constraint margins of one design."""

from __future__ import annotations

import argparse
import math
from collections.abc import Iterable

from hexa_pin.commands._common import (
    add_design_args,
    add_index_args,
    apply_index_options,
    index_options,
    print_json,
)
from hexa_pin.commands._motion import add_motion_args, motion_spec, peak_lines
from hexa_pin.commands._run_design import (
    add_run_args,
    design_from_run_or_args,
    settings_of_run_or_design,
)
from hexa_pin.indices import global_indices
from hexa_pin.indices.torque import peak_torque

_UNITS = {
    "reach": "",
    "universal_joint": "deg",
    "spherical_joint": "deg",
    "rod_clearance": "m",
    "arm_clearance": "m",
    "inv_kJ": "",
    "inv_kM": "",
}


def _point(xyz: Iterable[float]) -> str:
    return "(" + ", ".join(f"{v:g}" for v in xyz) + ")"


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg,unused-ignore]
    p = sub.add_parser(
        "indices",
        help="global dexterity indices and constraint margins of a design",
        description="Evaluate eta_J, eta_M, their extremes over the workspace and every "
        "constraint's worst margin (>= 0 holds) for one design, with the number of poses "
        "at which each failing constraint fails; with --speed/--accel, the peak motor "
        "torque over the workspace for the worst directions of motion.",
    )
    add_design_args(p)
    add_run_args(p)
    add_index_args(p)
    add_motion_args(p)
    p.add_argument("--json", action="store_true",
                   help="print one JSON object (margins in SI units, angles in rad: see its "
                   "margin_units)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    design = design_from_run_or_args(args)
    settings = apply_index_options(settings_of_run_or_design(args, design), index_options(args))
    spec = motion_spec(args)
    result = global_indices(design, settings=settings)
    summary = result.summary()
    peak = None if spec is None else peak_torque(design, result.workspace, spec)
    if args.json:  # margins in SI units, named: radians where the table shows degrees
        units = {name: {"deg": "rad", "": "-"}.get(_UNITS.get(name, ""), _UNITS.get(name, ""))
                 for name in result.margins}
        doc = {**summary, "margin_units": units}
        print_json(doc if peak is None else {**doc, **peak.summary()})
        return 0
    print(f"design  gamma={summary['gamma']}  layout={design.layout}  mode={design.mode}  "
          f"theta_B={math.degrees(design.theta_B):.4f} deg")
    ws = result.workspace
    lower, upper = ws.bounds
    print(f"grid    {ws.grid} ({ws.size} poses), {ws.description}, positions "
          f"{_point(lower)} .. {_point(upper)} m")
    print(f"eta_J   {result.eta_J:.4f}   (1/k_J in [{result.min_inv_kJ:.4f}, "
          f"{result.max_inv_kJ:.4f}])")
    print(f"eta_M   {result.eta_M:.4f}   (1/k_M in [{result.min_inv_kM:.4f}, "
          f"{result.max_inv_kM:.4f}])")
    print("constraint margins (worst over the workspace, >= 0 holds):")
    failing = result.failing_poses
    for name, value in result.margins.items():
        unit = _UNITS.get(name, "")
        shown = math.degrees(value) if unit == "deg" else value
        status = f"FAILS at {failing[name]} of {ws.size} poses" if name in failing else "ok"
        print(f"  {name:<16} {shown:>+12.6g} {unit:<3}  {status}")
    print("feasible" if result.feasible else f"infeasible: {', '.join(result.failing)}")
    for line in [] if peak is None else peak_lines(peak):
        print(line)
    outside = design.outside()
    if outside:
        # allowed (any valid design can be scored), but the optimiser never goes there
        print(f"note: outside the paper's ranges (eq. 65), where the optimiser searches: "
              f"{'; '.join(outside)}")
    return 0
