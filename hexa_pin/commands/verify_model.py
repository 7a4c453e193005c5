"""`hexa-pin verify --model FILE.py:NAME`: the battery on a user's closed-chain model.

NAME in the Python file FILE.py is a `ClosedChainModel`, or a callable of no arguments that
returns one. The file is the one the user names on the command line, run as Python by
`importlib.util.spec_from_file_location`; nothing named in a data file is ever imported.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import traceback
from pathlib import Path
from typing import Any

from hexa_pin.commands._common import given_design_options, pose_bar, print_json
from hexa_pin.errors import HexaPinError, InvalidInputError

#: The user's module is loaded under this name (and its file's stem), never as a package.
MODULE_PREFIX = "hexa_pin_user_model_"


def parse_model_option(text: str) -> tuple[Path, str]:
    """FILE.py:NAME -> (path, NAME). Raises `InvalidInputError` naming the fault."""
    path_text, sep, name = text.rpartition(":")
    if not sep or not name.isidentifier():
        raise InvalidInputError(f"--model={text!r}: expected FILE.py:NAME, NAME a Python name")
    path = Path(path_text)
    if path.suffix != ".py":
        raise InvalidInputError(f"--model={text!r}: {path_text!r} is not a Python file (.py)")
    if not path.is_file():
        raise InvalidInputError(f"--model={text!r}: no file {path_text!r}")
    return path, name


def load_model(text: str) -> Any:
    """The object NAME of FILE.py (called if it is a class or a model factory)."""
    path, name = parse_model_option(text)
    spec = importlib.util.spec_from_file_location(MODULE_PREFIX + path.stem, path)
    if spec is None or spec.loader is None:
        raise InvalidInputError(f"--model={text!r}: cannot load {str(path)!r} as Python")
    module = importlib.util.module_from_spec(spec)
    # as `python FILE.py` runs it: registered (dataclasses look their module up) and with its
    # folder on the import path for the rest of the run (a model beside its helpers)
    sys.modules[spec.name] = module
    sys.path.insert(0, str(path.resolve().parent))
    try:
        spec.loader.exec_module(module)
    except HexaPinError:
        del sys.modules[spec.name]
        raise
    except (Exception, SystemExit) as exc:  # the user's code: one line, exit 2
        del sys.modules[spec.name]
        raise InvalidInputError(
            f"--model={text!r}: running {path.name} raised {type(exc).__name__}: {exc}"
        ) from None
    if not hasattr(module, name):
        raise InvalidInputError(f"--model={text!r}: {path.name} defines no {name!r}")
    obj = getattr(module, name)
    if isinstance(obj, type) or (callable(obj) and not hasattr(obj, "inverse_kinematics")):
        try:
            obj = obj()
        except HexaPinError:
            raise
        except (Exception, SystemExit) as exc:
            raise InvalidInputError(
                f"--model={text!r}: {name}() raised {type(exc).__name__}: {exc}") from None
    return obj


def run_model(args: argparse.Namespace) -> int:
    """Run the battery on `--model` with `--poses` and `--seed`; exit 1 when a row fails.

    Raises `InvalidInputError` when a Hexa design option is given too (it would be ignored).
    """
    given = sorted(given_design_options(args))
    if args.gamma is not None or given:
        names = ["gamma"] * (args.gamma is not None) + [g.replace("_", "-") for g in given]
        raise InvalidInputError(
            f"--model takes no Hexa design option; drop {', '.join('--' + n for n in names)}")
    refuse_hexa_checks(args, "--model")
    if args.family != "hexa" or args.lumped:
        raise InvalidInputError("--model runs the battery on the model given; drop --family "
                                "and --lumped")
    return run_battery(load_model(args.model), args, f"--model={args.model!r}")


def refuse_hexa_checks(args: argparse.Namespace, where: str) -> None:
    """Refuse the options of the Hexa's own checks (random designs, tilts, the motion, the
    radius sweep), which the battery would ignore. Raises `InvalidInputError`."""
    from hexa_pin.checks.motion import DEFAULT_ACCEL, DEFAULT_SPEED

    given = [name for name, value, default in (
        ("--designs", args.designs, 4), ("--from", args.run, None), ("--rank", args.rank, None),
        ("--orientations", args.orientations, 0.0),
        ("--speed", args.speed, DEFAULT_SPEED), ("--accel", args.accel, DEFAULT_ACCEL),
        ("--radius-sweep", args.radius_sweep, [])) if value != default]
    if given:
        raise InvalidInputError(f"{where} runs the closed-chain battery, which has "
                                f"no {', '.join(given)} (the Hexa's own checks do); drop them")


def run_battery(model: Any, args: argparse.Namespace, where: str = "the model") -> int:
    """The battery on `model` (a family's, or the user's) with `--poses`, `--seed` and
    `--json`: the table or JSON on stdout, exit 1 when a row fails. An exception the model's
    own code raises (not a `HexaPinError`) is one line naming it, exit 2."""
    from hexa_pin.closedchain.battery import verify_model

    try:
        with pose_bar(args.poses) as progress:
            report = verify_model(model, n_poses=args.poses, seed=args.seed, progress=progress)
    except HexaPinError:
        raise
    except (Exception, SystemExit) as exc:  # the model's code: one line, not a traceback
        frames = traceback.extract_tb(exc.__traceback__)
        hint = ("; a pose out of reach: raise hexa_pin.errors.UnreachablePoseError or return "
                "NaN angles there" if any(f.name == "inverse_kinematics" for f in frames) else "")
        raise InvalidInputError(
            f"{where}: {type(exc).__name__}: {exc} (at {Path(frames[-1].filename).name}:"
            f"{frames[-1].lineno}){hint}") from None
    if args.json:
        print_json(report.to_dict())
    else:
        print(report.table())
    return 0 if report.passed else 1
