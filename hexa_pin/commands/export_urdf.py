"""`hexa-pin export-urdf`: the design's tree URDF plus its loop closures beside it."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hexa_pin.commands._common import add_design_args, design_from_args
from hexa_pin.design import Design


def register(sub: Any) -> None:
    p = sub.add_parser(
        "export-urdf",
        help="write the URDF of a design and its closures YAML",
        description="Render models/hexa.urdf.xacro for a design and write OUT (URDF) and "
        "OUT's stem + .closures.yaml (the six 3D loop closures and the actuated joints), "
        "atomically.",
    )
    add_design_args(p)
    p.add_argument("-o", "--output", type=Path, required=True, metavar="OUT",
                   help="URDF file to write, e.g. hexa.urdf")
    p.add_argument("--force", action="store_true", help="overwrite existing files")
    p.set_defaults(func=run)


def design_for(args: argparse.Namespace) -> Design:
    """The design to export (the single point later options such as --from RUN extend)."""
    return design_from_args(args)


def run(args: argparse.Namespace) -> int:
    from hexa_pin.model.urdf import write_model

    design = design_for(args)
    urdf_path, yaml_path = write_model(design, args.output, force=args.force)
    print(f"wrote {urdf_path} and {yaml_path}")
    return 0
