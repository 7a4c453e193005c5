"""`hexa-pin workspace`: how much room a design has — its usable and reachable volumes, the
largest task box and cylinder, and which constraint bounds it where."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hexa_pin.commands._common import (
    HTML_SUFFIXES,
    add_design_args,
    apply_index_options,
    check_suffix,
    index_options,
    int_at_least,
    parse_vector,
    print_json,
)
from hexa_pin.commands._run_design import (
    add_run_args,
    design_from_run_or_args,
    settings_of_run_or_design,
)
from hexa_pin.families.hexa.constraints import INTERFERENCE_MODES
from hexa_pin.families.hexa.mass_matrix import MASS_MODELS
from hexa_pin.io.files import Output, check_output_path, write_together
from hexa_pin.volume import DEFAULT_STEPS, WorkspaceVolume

#: Planes drawn by --plot.
PLOT_PLANES = 6


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg,unused-ignore]
    p = sub.add_parser(
        "workspace",
        help="usable and reachable workspace volume, the largest task box and cylinder",
        description="The usable workspace of a design (positions where every constraint "
        "holds, the singularity limits included, at every orientation of the tilt set) and "
        "its reachable workspace (every leg reaches), as volumes [m^3] of what is connected "
        "to the central column x = y = 0; the largest box of the given side ratios and the "
        "largest vertical cylinder inside the usable set; and which constraint bounds it, "
        "where. The boundary is located between grid points; each volume comes with an error "
        "bound from the measurement itself (+- in the table, *_volume_error in --json); see "
        "tools/README.md for the accuracy.",
    )
    add_design_args(p)
    add_run_args(p)
    g = p.add_argument_group("what is usable")
    g.add_argument("--tilt", type=float, metavar="DEG",
                   help="usable at every platform tilt about x and y up to DEG (default 0)")
    g.add_argument("--tilt-steps", type=int_at_least(1),
                   help="tilt values per axis when --tilt > 0 (default 3)")
    g.add_argument("--interference", choices=INTERFERENCE_MODES,
                   help="link pairs checked: all rods and arms (default), or the paper's rod pairs")
    g.add_argument("--mass-model", choices=MASS_MODELS,
                   help="M for the 1/k_M limit: exact (default) or as the paper printed it")
    g.add_argument("--length", type=float, metavar="L",
                   help="homogenising length of J [m] for the 1/k_J limit (default r_P)")
    m = p.add_argument_group("measurement")
    m.add_argument("--resolution", type=float, metavar="M",
                   help="grid step [m] (default: the set's widest extent over --steps)")
    m.add_argument("--steps", type=int_at_least(2), default=DEFAULT_STEPS,
                   help=f"grid steps across the set when --resolution is not given "
                   f"(default {DEFAULT_STEPS}: <= 0.5 %% error on the designs measured in "
                   "tools/README.md)")
    m.add_argument("--aspect", default="1,1,1", metavar="X,Y,Z",
                   help="the box's side ratios (default 1,1,1: a cube)")
    m.add_argument("--cylinder-aspect", type=float, default=1.0, metavar="H/D",
                   help="the cylinder's height over its diameter (default 1)")
    o = p.add_argument_group("output")
    o.add_argument("--json", action="store_true", help="print one JSON object")
    o.add_argument("--plot", metavar="FILE",
                   help=f"write {PLOT_PLANES} slices z = const of the usable set, coloured by "
                   "the failing constraint (PNG, or SVG by its suffix)")
    o.add_argument("--html", metavar="FILE",
                   help="write a static meshcat scene: the robot and the usable set's surface")
    o.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=run, grid=None, box=None)


def run(args: argparse.Namespace) -> int:
    from hexa_pin.volume import workspace_volume

    design = design_from_run_or_args(args)
    settings = apply_index_options(settings_of_run_or_design(args, design), index_options(args))
    aspect = parse_vector(args.aspect, 3, "--aspect")
    outputs = [(args.plot, "--plot"), (args.html, "--html")]
    for path, option in outputs:
        if path is not None:
            check_output_path(Path(path), args.force, option)
    check_suffix(args.plot, "--plot", (".png", ".svg"))
    check_suffix(args.html, "--html", HTML_SUFFIXES)
    result = workspace_volume(design, settings, args.resolution, steps=args.steps,
                              aspect=aspect, cylinder_aspect=args.cylinder_aspect)
    files = []
    if args.plot is not None:
        files.append(Output(Path(args.plot), _plot_bytes(result, Path(args.plot)), "--plot"))
    if args.html is not None:
        from hexa_pin.viz.workspace_scene import workspace_scene_html

        html = workspace_scene_html(result)
        files.append(Output(Path(args.html), html.encode("utf-8"), "--html"))
    written = write_together(files, args.force) if files else []
    if args.json:
        print_json(result.summary())
    else:
        _print_table(result)
        for path in written:
            print(f"wrote {path}")
    return 0


def _plot_bytes(result: WorkspaceVolume, path: Path) -> bytes:
    import io

    from hexa_pin.viz.figures import DPI
    from hexa_pin.viz.workspace_figure import slices_figure
    from hexa_pin.volume.slices import default_planes, usable_slices

    z_range = None
    if result.surface.vertices.size:
        z = result.surface.vertices[:, 2]
        z_range = (float(z.min()), float(z.max()))
    planes = default_planes(*result.bounds, z_range, PLOT_PLANES)
    d = result.design
    title = (f"usable set of {list(d.gamma)} ({d.layout}, {d.mode}): "
             f"{result.usable_volume:.4g} m^3; elsewhere the constraint that fails")
    fig = slices_figure(usable_slices(d, result.settings, planes), title)
    buf = io.BytesIO()
    fmt = path.suffix.lower().lstrip(".")
    fig.savefig(buf, format=fmt, dpi=DPI, metadata={"Date": None} if fmt == "svg" else
                {"Software": None})
    return buf.getvalue()


def _point(v: Any) -> str:
    return "(" + ", ".join(f"{float(x):.4f}" for x in v) + ")"


def _print_table(r: WorkspaceVolume) -> None:
    d, s = r.design, r.settings
    tilt = "identity orientation" if s.orientations == 1 else (
        f"every one of {s.orientations} orientations, tilts up to {s.max_tilt_deg:g} deg")
    print(f"design     gamma={list(d.gamma)}  layout={d.layout}  mode={d.mode}  "
          f"interference={s.limits.interference}  {tilt}")
    if r.usable_volume > 0.0:
        others = (f"; {len(r.other_volumes)} more off the column, "
                  f"{sum(r.other_volumes):.4g} m^3 in all" if r.other_volumes else
                  "; none off the column")
        print(f"usable     {r.usable_volume:.5g} +- {r.usable_volume_error:.2g} m^3  "
              f"({r.components} component(s) on the "
              f"central column{others}; grid step {r.resolution:.4g} m)")
    else:
        print(f"usable     0 m^3: {r.reason}")
    step = "" if r.reachable_resolution is None else f"  (grid step {r.reachable_resolution:.4g} m)"
    print(f"reachable  {r.reachable_volume:.5g} +- {r.reachable_volume_error:.2g} m^3{step}")
    if r.usable_volume > 0.0:
        shape = "cube" if len(set(r.aspect)) == 1 else "box " + ":".join(f"{a:g}" for a in r.aspect)
        print(f"largest {shape}  side {r.box_side:.4f} m, size {_point(r.box_size)} m, "
              f"centre {_point(r.box_center)} m")
        print(f"largest cylinder  radius {r.cylinder_radius:.4f} m, height "
              f"{r.cylinder_height:.4f} m, centre {_point(r.cylinder_center)} m")
        print("bounded by (share of the usable set's surface; z range; facing):")
        for name, b in r.bounded_by.items():
            print(f"  {name:<16} {b.share:>6.1%}   z {b.z_low:.3f}..{b.z_high:.3f} m   toward "
                  f"the base {b.toward_base:.0%}, sideways {b.sideways:.0%}, away from it "
                  f"{b.away_from_base:.0%}")
