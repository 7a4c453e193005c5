"""`hexa-pin explore RUN`: the front, the robot, its scores, margins and maps on one page.

Live (default): a local server (`hexa_pin.viz.explorer_server`) on 127.0.0.1 and a free port;
it prints the URL and runs until Ctrl-C (exit 130; SIGTERM 143); the sliders re-score on the
compiled kernel and the page can write a description package, under the folder explore was
started in or `--export-dir`, and nowhere else. `--html FILE`: one self-contained page holding every
design of the front (scores, maps, scene, sweep) that opens offline; it leaves out what needs
Python: the sliders and the export button (it shows the export command instead).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hexa_pin.commands._common import HTML_SUFFIXES, check_suffix, path_arg, positive_int
from hexa_pin.errors import InvalidInputError
from hexa_pin.io.files import check_output_path, hold_output_locks, write_output

if TYPE_CHECKING:
    from hexa_pin.viz.explorer import ExplorerRun

#: Key frames per edge of the sweep: 55 poses in all (at 30 fps, under two seconds); fewer
#: than `view`'s 15: 26 kB a design, so a 120-design static page comes to about 12 MB.
SWEEP_STEPS = 6
#: Poses along a task's path one way (then back): its pick-and-place cycle, played.
CYCLE_FRAMES = 30


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg,unused-ignore]
    p = sub.add_parser(
        "explore",
        help="explore a run's front in the browser: click a design, move sliders, export it",
        description="Serve a local page (or write a static one with --html) showing the "
        "run's Pareto front; clicking a design shows the robot in meshcat, its scores, "
        "constraint margins and plane maps; sliders on gamma and on the pose re-score live; "
        "a button writes its description package (as export-urdf --package).",
    )
    p.add_argument("run_dir", type=Path, metavar="RUN", help="a run folder (optimize --out)")
    p.add_argument("--html", type=Path, metavar="FILE",
                   help="write a self-contained static page instead of serving (no sliders)")
    p.add_argument("--force", action="store_true", help="overwrite an existing --html FILE")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default 127.0.0.1: this machine only); the "
                   "server answers requests for it, 127.0.0.1 or localhost only")
    p.add_argument("--port", type=int, default=0, metavar="N",
                   help="port to listen on (default: a free one)")
    p.add_argument("--export-dir", type=path_arg, metavar="DIR",
                   help="the folder the page's export writes packages under (default: the "
                   "one explore is started in); it writes nowhere else")
    p.add_argument("--task", type=Path, metavar="NAME|FILE",
                   help="a shipped task by name or a task file (as `hexa-pin cycle` reads): "
                   "show each design's cycle time")
    p.add_argument("--limit", type=positive_int, metavar="K",
                   help="with --html, the first K designs of the front only (default: all)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.html is None:
        return _explore(args)
    with hold_output_locks([(args.html, "--html")]):  # one owner from the check to the write
        return _explore(args)


def _explore(args: argparse.Namespace) -> int:
    from hexa_pin.commands.view import sweep_path
    from hexa_pin.viz.explorer import open_run

    if not 0 <= args.port <= 65535:
        raise InvalidInputError(f"--port {args.port} must be in 0..65535 (0: a free port)")
    if args.html is not None:
        check_output_path(args.html, args.force, "--html")
        check_suffix(args.html, "--html", HTML_SUFFIXES)
        if args.export_dir is not None:
            raise InvalidInputError("--export-dir is where the live page exports; --html "
                                    "writes a page with no export: drop one of them")
    if args.export_dir is not None and not args.export_dir.is_dir():
        raise InvalidInputError(f"--export-dir {str(args.export_dir)!r} is not a folder")
    if not args.run_dir.is_dir():
        raise InvalidInputError(f"RUN {str(args.run_dir)!r} is not a folder")
    task, motion = None, lambda lo, hi: sweep_path(lo, hi, SWEEP_STEPS)
    if args.task is not None:
        from hexa_pin.cycle.task import load_task
        from hexa_pin.cycle.timing import task_path

        task = load_task(args.task)
        path = task_path(task)
        there = path.sample(np.linspace(0.0, path.length, CYCLE_FRAMES)).x
        motion = lambda lo, hi: np.vstack([there, there[::-1]])  # noqa: E731  there and back
    explored = open_run(args.run_dir, motion, task)
    if explored.front is None:
        print(f"note: the front of {args.run_dir} holds no designs (the run found no feasible "
              "design); the page says so", file=sys.stderr)
    if args.html is not None:
        return _static(explored, args)
    from hexa_pin.viz.explorer_server import serve

    def ready(url: str) -> None:
        print(f"explore: {url}  (Ctrl-C to stop)", flush=True)

    try:  # until Ctrl-C: exit 130 (SIGTERM 143), as every command
        serve(explored, args.host, args.port, ready, export_root=args.export_dir)
    except KeyboardInterrupt:
        print("explore: stopped", flush=True)
        raise
    return 0


def _static(run_: ExplorerRun, args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from hexa_pin.viz.explorer import design_panel, front_data
    from hexa_pin.viz.explorer_page import page_html, run_scene

    n = 0 if run_.front is None else len(run_.front)
    ranks = range(1, min(n, args.limit or n) + 1)
    panels = {
        str(k): design_panel(run_, k)
        for k in tqdm(ranks, desc="designs", unit="design", disable=not sys.stderr.isatty())
    }
    front = front_data(run_)
    if args.limit:
        front["points"] = front["points"][: len(panels)]
    data = {"mode": "static", "front": front, "panels": panels, "first": 1 if panels else None,
            "scene": run_scene(run_)}
    html = page_html(data, inline_assets=True)
    print(f"wrote {write_output(args.html, html, args.force, '--html', lock=False)} "
          f"({len(panels)} designs, {len(html) / 1e6:.1f} MB)")
    return 0
