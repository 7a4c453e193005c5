"""`--family delta` of the commands: the Delta's design from the command line and its export.

The Delta's design vector comes in `--gamma` as r_B,r_P,l_a,l_b,w [m]; --link-radius,
--plate-thickness and --density apply as for the Hexa; the Hexa's --layout, --mode and
--from RUN do not.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from hexa_pin.errors import InvalidInputError

FAMILIES: tuple[str, ...] = ("hexa", "delta")
DELTA_GAMMA = "r_B,r_P,l_a,l_b,w"


def add_family_arg(parser: argparse.ArgumentParser) -> None:
    """--family hexa | delta (default hexa)."""
    parser.add_argument("--family", choices=FAMILIES, default="hexa",
                        help="robot family: hexa (default) or delta (the Clavel Delta; "
                        f"--gamma is then {DELTA_GAMMA} [m])")


def delta_design(args: argparse.Namespace) -> Any:
    """The `DeltaDesign` the options give (the default Delta without --gamma).

    Raises:
        InvalidInputError: a Hexa-only option given, or --gamma malformed.
        InvalidDesignError: a value out of range.
    """
    from hexa_pin.families.delta.design import VECTOR_NAMES, DeltaDesign

    for option, dest in (("--layout", "layout"), ("--mode", "mode"), ("--from", "run")):
        if getattr(args, dest, None) is not None:
            raise InvalidInputError(f"{option} is the Hexa's; --family delta takes none")
    bodies = {k: getattr(args, k) for k in ("link_radius", "plate_thickness", "density")
              if getattr(args, k, None) is not None}
    if getattr(args, "gamma", None) is None:
        return DeltaDesign(**bodies)
    parts = [p.strip() for p in str(args.gamma).split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise InvalidInputError(f"--gamma {args.gamma!r}: need {len(VECTOR_NAMES)} numbers "
                                f"{DELTA_GAMMA} [m] for --family delta") from None
    return DeltaDesign.from_vector(values, **bodies)


def assembled_at_home(design: Any) -> None:
    """Refuse a design that does not assemble with every arm at its home angle: its files
    would describe a robot no loader can close. Raises `InvalidDesignError` naming it."""
    from hexa_pin.errors import HexaPinError, InvalidDesignError
    from hexa_pin.families.delta import kinematics

    try:
        kinematics.home_position(design)
    except HexaPinError as exc:
        vector = ", ".join(f"{v:g}" for v in design.vector)
        raise InvalidDesignError(f"the Delta [{vector}] m does not assemble at its home "
                                 f"angles ({exc}); change --gamma") from None


def export(args: argparse.Namespace) -> int:
    """`export-urdf --family delta`: -o OUT (URDF, robot.yaml beside it, and --mjcf FILE if
    given) or --package."""
    from hexa_pin.families.delta.model import ROBOT_YAML_NAME, model_outputs
    from hexa_pin.families.delta.package import mjcf
    from hexa_pin.io.files import Output, check_output_path, write_together

    design = delta_design(args)
    assembled_at_home(design)
    if args.mjcf is not None and args.package is not None:
        raise InvalidInputError("--package writes its own mjcf/delta.xml; drop --mjcf")
    if args.package is not None:
        from hexa_pin.families.delta.package import write_package

        folder = write_package(design, args.package, force=args.force, mount=args.mount)
        print(f"wrote the description package {folder}")
        return 0
    check_output_path(args.output, True, "-o")
    if args.mjcf is not None:
        check_output_path(args.mjcf, True, "--mjcf")
    urdf, robot = model_outputs(design, args.output.parent, args.mount, "-o")
    outputs = [Output(args.output, urdf.data, "-o"),
               Output(args.output.parent / ROBOT_YAML_NAME, robot.data, "robot.yaml")]
    if args.mjcf is not None:  # compiled before anything is written
        outputs.append(Output(args.mjcf, mjcf(design, [urdf, robot]).encode("utf-8"),
                              "--mjcf"))
    paths = write_together(outputs, args.force)
    print(f"wrote {paths[0]} and {paths[1]}")
    if args.mjcf is not None:
        print(f"wrote {paths[2]}")
    return 0


#: Half-extent [m] of the box `view --family delta --sweep workspace` tours, about home:
#: within reach of the default Delta's arms at every corner.
SWEEP_HALF = (0.25, 0.25, 0.1)


def view(args: argparse.Namespace, sweep_path: Callable[[Any, Any], Any],
         block: Callable[[float | None], None]) -> int:
    """`view --family delta`: the Delta at --pose (default: home) or touring a box about home,
    with the Hexa's view's `sweep_path` (box corners -> path) and `block` (keep the server)."""
    import numpy as np

    from hexa_pin.commands._common import parse_vector
    from hexa_pin.families.delta import kinematics
    from hexa_pin.io.files import check_output_path, write_output

    design = delta_design(args)
    if args.color != "none" or args.workspace:
        raise InvalidInputError("--color and --workspace are the Hexa's; --family delta "
                                "draws the robot alone")
    if np.any(parse_vector(args.rpy, 3, "--rpy") != 0.0):
        raise InvalidInputError(f"--rpy {args.rpy}: the Delta's platform only translates")
    if args.duration is not None and (not args.duration >= 0.0 or args.html is not None):
        raise InvalidInputError(f"--duration={args.duration}: need >= 0 s, and no --html")
    if args.html is not None:
        check_output_path(args.html, args.force, "--html")
    home = kinematics.home_position(design)
    position = home if args.pose is None else parse_vector(args.pose, 3, "--pose")
    half = np.array(SWEEP_HALF)
    path = sweep_path(home - half, home + half) if args.sweep else position[None, :]
    kinematics.jacobian(design, path)  # one line (exit 2) if out of reach or singular

    from hexa_pin.families.delta.scene import DeltaScene
    from hexa_pin.viz.meshcat_scene import running_visualizer

    with running_visualizer() as server:
        scene = DeltaScene(server.vis, design)
        scene.frame_camera(0.5 * home, 2.5 * (design.r_B + design.l_a + design.l_b))
        if args.sweep:
            scene.animate(path)
        else:
            scene.show(path[0])
        if args.html is not None:
            out = write_output(args.html, server.vis.static_html(), args.force, "--html",
                               lock=False)
            print(f"wrote {out}")
            return 0
        until = "Ctrl-C to stop" if args.duration is None else f"for {args.duration:g} s"
        print(f"meshcat: {server.url}  ({until})", flush=True)
        try:
            block(args.duration)
        except KeyboardInterrupt:
            print("stopping meshcat", flush=True)
            raise
    return 0
