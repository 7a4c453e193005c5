"""Arguments and output helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from collections.abc import Callable, Iterator, Mapping
from dataclasses import fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import INTERFERENCE_MODES, ConstraintLimits
from hexa_pin.families.hexa.design import LAYOUTS, MODES, Design, parse_gamma
from hexa_pin.families.hexa.mass_matrix import MASS_MODELS
from hexa_pin.families.hexa.paper import PAPER_BOX, PAPER_DESIGN_60
from hexa_pin.families.hexa.workspace import DEFAULT_GRID, check_box
from hexa_pin.indices import IndexSettings
from hexa_pin.io.files import jsonable

DEFAULT_GAMMA = ",".join(repr(v) for v in PAPER_DESIGN_60)
#: Tilt values per axis when --tilt is given without --tilt-steps.
DEFAULT_TILT_STEPS = 3


#: The design options besides --gamma; None when not given, so that a design from a run
#: (`--from`) keeps its own values unless one is given.
DESIGN_OPTIONS = ("layout", "mode", "link_radius", "plate_thickness", "density")


def add_design_args(
    parser: argparse.ArgumentParser,
    gamma_required: bool = False,
    layouts: tuple[str, ...] = LAYOUTS,
    layout_default: str | None = None,
) -> None:
    """--gamma, --layout, --mode and the physical parameters of a design; `layout_default`
    says what --layout's help names as the default (that of Design unless given)."""
    g = parser.add_argument_group("design")
    g.add_argument(
        "--gamma",
        required=gamma_required,
        metavar="rB,rP,thetaP,l1,l2",
        help="design vector: lengths [m], theta_P [deg] (default: the paper's design 60, "
        f"{DEFAULT_GAMMA})",
    )
    d = {f.name: f.default for f in fields(Design)}  # what an option not given leaves
    g.add_argument("--layout", help=f"arm layout: {' | '.join(layouts)} "
                   f"(default {layout_default or d['layout']})")
    g.add_argument("--mode", help=f"IK working mode: {' | '.join(MODES)} (default {d['mode']})")
    g.add_argument("--link-radius", type=float,
                   help=f"arm/rod radius [m] (default {d['link_radius']:g})")
    g.add_argument("--plate-thickness", type=float,
                   help=f"platform [m] (default {d['plate_thickness']:g})")
    g.add_argument("--density", type=float, help=f"[kg/m^3] (default {d['density']:g})")


def given_design_options(args: argparse.Namespace) -> dict[str, Any]:
    """The design options given on the command line (`DESIGN_OPTIONS`), by field name."""
    return {k: getattr(args, k) for k in DESIGN_OPTIONS if getattr(args, k, None) is not None}


def design_from_args(args: argparse.Namespace) -> Design:
    text = args.gamma if args.gamma is not None else DEFAULT_GAMMA
    return Design.from_gamma(parse_gamma(text), **given_design_options(args))


def path_arg(text: str) -> Path:
    """An argparse `type`: a path, refused in one line when empty (it would silently mean
    the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty path names no file or folder; give one")
    return Path(text)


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


def workers_int(text: str) -> int:
    """An argparse `type`: local worker processes, 1 to this machine's cores
    (`os.cpu_count()`): more only queue for the same cores, each with its own memory."""
    import os

    value = positive_int(text)
    cores = os.cpu_count() or 1
    if value > cores:
        raise argparse.ArgumentTypeError(
            f"{value} is more than this machine's {cores} core(s) (os.cpu_count()); "
            f"give at most {cores}")
    return value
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


#: What a written page may be named.
HTML_SUFFIXES = (".html", ".htm")


def check_suffix(path: Path | str | None, option: str, suffixes: tuple[str, ...]) -> None:
    """Refuse an output whose name does not end in one of `suffixes` (".html", ...), before
    any work: a page named x.png would open as a broken image."""
    if path is not None and Path(path).suffix.lower() not in suffixes:
        raise InvalidInputError(f"{option} {str(path)!r}: name a {' or '.join(suffixes)} file")


#: Angles a --rpy may give per axis [deg]: a turn either way covers every orientation;
#: beyond, a number is a unit mistake (or 1e308, which no rotation means).
MAX_RPY_DEG = 360.0


def _bounded_triple(text: str, option: str, bound: float, what: str) -> np.ndarray:
    """Three finite numbers within ±bound; `what` names one and its unit in the refusal."""
    values = parse_vector(text, 3, option)
    if np.any(np.abs(values) > bound):
        name, unit = what.split()
        raise InvalidInputError(f"{option}={text!r}: each {name} must be within "
                                f"[-{bound:g}, {bound:g}] {unit}")
    return values


def parse_rpy(text: str, option: str = "--rpy") -> np.ndarray:
    """Roll, pitch, yaw [deg] as three finite numbers within ±MAX_RPY_DEG."""
    return _bounded_triple(text, option, MAX_RPY_DEG, "angle deg")


#: Coordinates a --pose may give [m]: far beyond any Hexa (a design's lengths are at most
#: `hexa_pin.families.hexa.design.MAX_LENGTH`); beyond, the kinematics' squares would overflow.
MAX_POSE_M = 100.0


def parse_position(text: str, option: str = "--pose") -> np.ndarray:
    """A platform centre [m] as three finite numbers within ±MAX_POSE_M."""
    return _bounded_triple(text, option, MAX_POSE_M, "coordinate m")


def print_json(obj: Any) -> None:
    json.dump(jsonable(obj), sys.stdout, indent=2, sort_keys=False, allow_nan=False)
    sys.stdout.write("\n")


def add_index_args(parser: argparse.ArgumentParser) -> None:
    """Workspace, index and constraint options of `indices` and `optimize`. Each defaults to
    None, standing for the IndexSettings default, so that `optimize --resume` can check the
    options given against the run's and leave the others alone."""
    g = parser.add_argument_group("workspace and indices")
    g.add_argument("--grid", type=positive_int,
                   help=f"points per axis of the workspace's box (default {DEFAULT_GRID})")
    g.add_argument("--box", metavar="XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX",
                   help="the box of platform positions [m] (default: the paper's cube, "
                   f"{','.join(f'{v:g}' for v in (*PAPER_BOX[0], *PAPER_BOX[1]))})")
    g.add_argument("--tilt", type=float, metavar="DEG",
                   help="also tilt the platform about x and y up to DEG (default 0)")
    g.add_argument("--tilt-steps", type=positive_int,
                   help=f"tilt values per axis when --tilt > 0 (default {DEFAULT_TILT_STEPS})")
    g.add_argument("--mass-model", choices=MASS_MODELS, help="M as derived: exact (default) "
                   "or as the paper printed it")
    g.add_argument("--interference", choices=INTERFERENCE_MODES,
                   help="link pairs checked: all rods and arms (default), or the paper's rod pairs")
    g.add_argument("--length", type=float, metavar="L",
                   help="homogenising length of J [m] (default r_P, eq. 50)")


def index_options(args: argparse.Namespace) -> dict[str, Any]:
    """The IndexSettings fields set by the options of `add_index_args` that were given."""
    kw: dict[str, Any] = {}
    for option, name in (("grid", "grid"), ("tilt", "max_tilt_deg"),
                         ("tilt_steps", "tilt_steps"), ("mass_model", "mass_model"),
                         ("length", "length")):
        if getattr(args, option) is not None:
            kw[name] = getattr(args, option)
    if args.box is not None:
        corners = parse_vector(args.box, 6, "--box")
        lower, upper = check_box(corners[:3], corners[3:])
        kw["box"] = (tuple(lower.tolist()), tuple(upper.tolist()))
    if args.interference is not None:
        kw["limits"] = ConstraintLimits(interference=args.interference)
    return kw


def apply_index_options(base: IndexSettings, options: Mapping[str, Any]) -> IndexSettings:
    """`base` with the options given (`index_options`). A tilt given without its steps gets
    DEFAULT_TILT_STEPS, unless `base` tilts in steps already (a run's, say)."""
    fields = dict(options)
    tilt = fields.get("max_tilt_deg", base.max_tilt_deg)
    if "tilt_steps" in fields and not tilt > 0.0:
        raise InvalidInputError(f"--tilt-steps {fields['tilt_steps']} needs --tilt DEG > 0")
    if fields.get("max_tilt_deg", 0.0) > 0.0 and "tilt_steps" not in fields \
            and base.tilt_steps == 1:
        fields["tilt_steps"] = DEFAULT_TILT_STEPS
    return replace(base, **fields)


@contextlib.contextmanager
def pose_bar(total: int) -> Iterator[Callable[[int], object] | None]:
    """`verify`'s progress bar on stderr when it is a terminal: its `update`, else None;
    closed on the way out, an error included."""
    if not sys.stderr.isatty():
        yield None
        return
    from tqdm import tqdm

    bar = tqdm(total=total, file=sys.stderr, desc="verify", unit="pose", leave=False)
    try:
        yield bar.update
    finally:
        bar.close()
