"""`hexa-pin view`: the robot in meshcat at one pose or sweeping the workspace.

Starts meshcat's server, prints its URL and keeps it until Ctrl-C (exit 130; SIGTERM 143) or
`--duration S` (exit 0); `--html FILE` writes a self-contained static scene instead. Either
way the server this command started is stopped before it returns.
"""

from __future__ import annotations

import argparse
import itertools
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hexa_pin.commands._common import (
    HTML_SUFFIXES,
    add_design_args,
    check_suffix,
    parse_position,
    parse_rpy,
    path_arg,
    positive_int,
)
from hexa_pin.commands._delta import add_family_arg
from hexa_pin.commands._delta import view as delta_view
from hexa_pin.commands._run_design import (
    add_run_args,
    design_from_run_or_args,
    settings_of_run_or_design,
)
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state, require_regular, rotation_from_rpy_deg
from hexa_pin.families.hexa.workspace import Workspace, worst_over_note
from hexa_pin.indices import IndexSettings, local_indices, position_indices
from hexa_pin.io.files import check_output_path, hold_output_locks, write_output

if TYPE_CHECKING:  # meshcat is imported only when viewing
    from hexa_pin.viz.meshcat_scene import HexaScene

Array = NDArray[np.float64]

COLOUR_CHOICES = ("none", "inv_kJ", "inv_kM")
DEFAULT_POSE = "0,0,0.30"  # the Hexa's platform centre [m] when --pose is not given
#: Key frames per edge of the sweep's path; at 30 fps one edge takes half a second.
SWEEP_STEPS = 15
#: Grid points per axis of the dexterity point cloud drawn with `--color` (343 points: a
#: cloud the eye can still read through).
COLOUR_GRID = 7


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("view", help="show a design in meshcat (or write a static HTML scene)")
    add_design_args(p)
    add_run_args(p)
    p.add_argument("--pose", metavar="x,y,z",
                   help="platform centre [m] (default 0,0,0.30; the Delta's home)")
    p.add_argument("--rpy", default="0,0,0", metavar="r,p,y", help="platform roll,pitch,yaw [deg]")
    p.add_argument("--sweep", choices=("workspace",),
                   help="animate a path through the workspace: the run's box, or the paper's cube")
    p.add_argument("--color", choices=COLOUR_CHOICES, default="none",
                   help="colour the workspace points and the platform by a local index, "
                   "scored as the run scored it (or with the defaults)")
    p.add_argument("--color-grid", type=positive_int, default=COLOUR_GRID, metavar="N",
                   help=f"points per axis of that cloud (default {COLOUR_GRID})")
    p.add_argument("--workspace", action="store_true",
                   help="also draw the usable workspace's boundary surface, coloured by the "
                   "constraint that bounds it there (as `hexa-pin workspace` measures it, with "
                   "the run's scoring or the defaults)")
    p.add_argument("--html", type=path_arg, metavar="FILE",
                   help="write a self-contained static scene")
    p.add_argument("--force", action="store_true", help="overwrite an existing --html FILE")
    p.add_argument("--duration", type=float, metavar="S",
                   help="keep the server S seconds instead of until Ctrl-C (not with --html)")
    add_family_arg(p)
    p.set_defaults(func=run)


def sweep_path(lower: Array, upper: Array, steps: int = SWEEP_STEPS) -> Array:
    """Positions (N, 3): centre -> the box's eight corners in a Gray-code tour -> centre."""
    gray = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 0, 1), (0, 0, 1)]
    corners = [lower + (upper - lower) * np.array(c, float) for c in gray]
    centre = (lower + upper) / 2.0
    stops = [centre, *corners, centre]
    t = np.linspace(0.0, 1.0, steps, endpoint=False)[:, None]
    legs = [a + t * (b - a) for a, b in itertools.pairwise(stops)]
    return np.vstack([*legs, centre[None, :]])


def local_index(design: Design, settings: IndexSettings, positions: Array,
                rotation: Array | None, name: str) -> Array:
    geom = Geometry.of(design)
    state = leg_state(geom, positions, rotation)
    return np.asarray(getattr(local_indices(geom, state, settings), name))


def run(args: argparse.Namespace) -> int:
    if args.html is None:
        return _view(args)
    with hold_output_locks([(Path(args.html), "--html")]):  # one owner, check to write
        return _view(args)


def _view(args: argparse.Namespace) -> int:
    if args.family == "delta":
        return delta_view(args, sweep_path, _block)
    design = design_from_run_or_args(args)
    position = parse_position(args.pose or DEFAULT_POSE, "--pose")
    rotation = rotation_from_rpy_deg(parse_rpy(args.rpy, "--rpy"))
    html = Path(args.html) if args.html is not None else None
    if html is not None:
        check_output_path(html, args.force, "--html")
    check_suffix(html, "--html", HTML_SUFFIXES)
    if args.duration is not None and not args.duration >= 0.0:
        raise InvalidInputError(f"--duration={args.duration} must be >= 0 s")
    if args.duration is not None and html is not None:
        raise InvalidInputError(
            f"--duration {args.duration:g} keeps a server up; --html writes a file and starts "
            "none: drop one of them")
    settings = settings_of_run_or_design(args, design)
    lower, upper = settings.workspace().bounds
    centre = (lower + upper) / 2.0
    positions = sweep_path(lower, upper) if args.sweep else position[None, :]
    geom = Geometry.of(design)
    state = leg_state(geom, positions, rotation)
    require_regular(state, geom, positions)  # one-line error (exit 2) if unreachable/singular

    from hexa_pin.viz import meshcat_scene as ms  # lazy: meshcat only when viewing

    poses = ms.poses_from_state(state, positions)
    with ms.running_visualizer() as server:
        scene = ms.HexaScene(server.vis, design)
        scene.draw_box(lower, upper)
        reach = design.r_B + design.l1
        scene.frame_camera(np.array([0.0, 0.0, 0.45 * centre[2]]), 2.8 * reach)
        if args.color != "none":
            grid = Workspace.box(lower, upper, args.color_grid).positions
            inv_kJ, inv_kM = position_indices(design, grid, settings)
            values = inv_kJ if args.color == "inv_kJ" else inv_kM
            scene.draw_points(args.color, grid, values)
            over = worst_over_note(settings.orientations, settings.max_tilt_deg)
            print(f"{args.color} over the workspace box{over}: "
                  f"{np.min(values):.4f} .. {np.max(values):.4f}")
            if not args.sweep:  # a sweep's platform moves through many values
                here = local_index(design, settings, position[None, :], rotation, args.color)[0]
                scene.colour_platform(ms.colour_of(here, 0.0, float(np.max(values)) or 1.0))
                print(f"{args.color} at the pose: {here:.4f}")
        if args.workspace:
            _draw_workspace(scene, design, settings)
        if args.sweep:
            scene.animate(poses)
        else:
            scene.show(poses[0])
        if html is not None:
            text = server.vis.static_html()
            print(f"wrote {write_output(html, text, args.force, '--html', lock=False)}")
            return 0
        until = "Ctrl-C to stop" if args.duration is None else f"for {args.duration:g} s"
        print(f"meshcat: {server.url}  ({until})", flush=True)
        try:
            _block(args.duration)
        except KeyboardInterrupt:  # exit 130 (Ctrl-C) or 143 (SIGTERM), the server stopped
            print("stopping meshcat", flush=True)
            raise
    return 0


def _draw_workspace(scene: HexaScene, design: Design, settings: IndexSettings) -> None:
    from hexa_pin.viz.workspace_scene import draw_usable_surface
    from hexa_pin.volume import workspace_volume

    result = workspace_volume(design, settings, reachable=False, scan=False)
    draw_usable_surface(scene, result)
    print(f"usable workspace: {result.usable_volume:.4g} m^3"
          + (f" ({result.reason})" if result.reason else ", its surface drawn"))


def _block(duration: float | None) -> None:
    """Keep the server up for `duration` seconds, or until Ctrl-C when None."""
    if duration is not None:
        time.sleep(duration)
        return
    while True:
        time.sleep(3600)
