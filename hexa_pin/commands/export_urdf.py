"""`hexa-pin export-urdf`: the design's tree URDF plus its loop closures beside it."""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np

from hexa_pin.commands._common import add_design_args, path_arg
from hexa_pin.commands._delta import add_family_arg
from hexa_pin.commands._delta import export as delta_export
from hexa_pin.commands._run_design import (
    add_run_args,
    design_from_run_or_args,
    settings_of_run_or_design,
)
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.loads import DEFAULT_MOUNT, MOUNTS
from hexa_pin.io.files import Output, check_output_path, check_together, hold_output_locks


def register(sub: Any) -> None:
    p = sub.add_parser(
        "export-urdf",
        help="write the URDF of a design and its closures YAML",
        description="Render models/hexa.urdf.xacro for a design and write OUT (URDF) and, "
        "beside it, OUT less any .urdf suffix + .closures.yaml (the six 3D loop closures and "
        "the actuated joints), atomically; nothing is written if any output is refused.",
    )
    add_design_args(p)
    add_run_args(p)
    out = p.add_mutually_exclusive_group(required=True)
    out.add_argument("-o", "--output", type=path_arg, metavar="OUT",
                     help="URDF file to write, e.g. hexa.urdf")
    out.add_argument("--package", type=path_arg, metavar="DIR",
                     help="write a description package instead (example-robot-data layout: "
                     "urdf/, mjcf/, package.xml, README.md, robot.yaml); --force replaces "
                     "only the files hexa-pin's manifest of it lists and deletes nothing")
    p.add_argument("--mjcf", type=path_arg, metavar="FILE",
                   help="also write an MJCF (MuJoCo) model with the loops closed by "
                   "<connect> constraints, e.g. hexa.xml")
    p.add_argument("--mount", choices=MOUNTS, default=DEFAULT_MOUNT,
                   help="how the base hangs in the files' world (z up, gravity -9.81 along "
                   "it, REP 103): ceiling (default: base z points down, hexa-pin's gravity "
                   "+9.81 along base z) or floor")
    p.add_argument("--force", action="store_true", help="overwrite existing files")
    add_family_arg(p)  # --family delta: -o writes robot.yaml beside OUT
    p.set_defaults(func=run)


def design_for(args: argparse.Namespace) -> Design:
    """The design to export: --gamma and friends, or --from RUN --rank K."""
    return design_from_run_or_args(args)


def run(args: argparse.Namespace) -> int:
    from hexa_pin.families.hexa.model.mjcf import mjcf_string
    from hexa_pin.families.hexa.model.urdf import closures_path_for, write_model

    if args.family == "delta":
        return delta_export(args)
    design = design_for(args)
    if args.package is not None:
        return _package(args, design)
    # what is refused whatever is there; an existing file is write_model's to judge, as a
    # crashed export's own files may be replaced without --force
    check_output_path(args.output, True, "-o")
    if args.mjcf is not None:
        check_output_path(args.mjcf, True, "--mjcf")
    outputs = [(args.output, "-o"), (closures_path_for(args.output), "closures"),
               *([(args.mjcf, "--mjcf")] if args.mjcf is not None else [])]
    with hold_output_locks(outputs):  # one owner from the first check to the last write
        check_together(outputs, args.force)
        extra = []
        if args.mjcf is not None:
            # an MJCF needs an assembled reference pose: find out it has one before writing
            mjcf_text = mjcf_string(design, model_name=args.mjcf.stem or "hexa",
                                    mount=args.mount)
            extra.append(Output(args.mjcf, mjcf_text.encode("utf-8"), "--mjcf"))
        urdf_path, yaml_path = write_model(design, args.output, force=args.force,
                                           extra=extra, mount=args.mount, lock=False)
    print(f"wrote {urdf_path} and {yaml_path}")
    if args.mjcf is not None:
        print(f"wrote {args.mjcf}")
    _warn_unreachable(args, design)
    return 0


def _warn_unreachable(args: argparse.Namespace, design: Design) -> None:
    """A warning on stderr when the design cannot reach all of its workspace (the model is
    still written: it is valid, only not a design the optimiser would give)."""
    from hexa_pin.families.hexa.kinematics import inverse_kinematics

    ws = settings_of_run_or_design(args, design).workspace()
    reached = int(np.count_nonzero(inverse_kinematics(design, ws.positions, ws.rotations)[1]))
    if reached < ws.size:
        print(f"hexa-pin export-urdf: warning: the design reaches {reached} of the {ws.size} "
              f"poses of its workspace ({ws.description})", file=sys.stderr)


def _package(args: argparse.Namespace, design: Design) -> int:
    from hexa_pin.families.hexa.model.package import check_package_folder, write_package
    from hexa_pin.indices import global_indices
    from hexa_pin.io.package_files import package_lock

    if args.mjcf is not None:
        raise InvalidInputError("--package writes its own mjcf/hexa.xml; drop --mjcf")
    with package_lock(args.package):  # one owner from the first check to the last write
        check_package_folder(args.package, args.force)  # before the scoring
        settings = settings_of_run_or_design(args, design)
        source = f"{args.run}, rank {args.rank}" if args.run is not None else "a design vector"
        folder = write_package(design, args.package, global_indices(design, settings=settings),
                               settings, source=source, force=args.force, mount=args.mount,
                               lock=False)
    print(f"wrote the description package {folder}")
    return 0
