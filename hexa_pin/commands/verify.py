"""`hexa-pin verify`: the analytic model against Pinocchio's closed chain."""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.checks.motion import DEFAULT_ACCEL, DEFAULT_SPEED
from hexa_pin.checks.verify import FD_STEP, VerifyReport, verify
from hexa_pin.checks.verify_mujoco import MUJOCO_HINT
from hexa_pin.commands._common import (
    add_design_args,
    given_design_options,
    pose_bar,
    positive_int,
    print_json,
    seed_int,
)
from hexa_pin.commands._delta import add_family_arg
from hexa_pin.commands._run_design import add_run_args, design_from_run_or_args, front_designs
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import LAYOUTS, Design, parse_gamma, random_designs
from hexa_pin.families.hexa.kinematics import inverse_kinematics
from hexa_pin.families.hexa.paper import PAPER_CENTER

BOTH = "both"
DEFAULT_DESIGNS = 4
#: Random designs are drawn until this many per wanted design reach the workspace centre.
MAX_DRAWS = 50


def _float_list(text: str) -> list[float]:
    try:
        values = [float(p) for p in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: need comma-separated numbers") from None
    if not all(np.isfinite(v) and v > 0 for v in values):
        raise argparse.ArgumentTypeError(f"{text!r}: every value must be finite and > 0")
    return values


def register(sub: Any) -> None:
    p = sub.add_parser(
        "verify",
        help="the closed-chain battery: an analytic model against Pinocchio, MuJoCo and "
        "finite differences",
        description="Sample reachable poses of one design (--gamma, or --from RUN --rank K), "
        "of every design of a run's front (--from RUN) or of random designs in the paper's "
        "ranges; run the closed-chain battery on the Hexa's analytic model there, with the "
        "Hexa's own rows, and report the worst relative differences (max|A-B|/max|B| per "
        "pose, worst pose) against Pinocchio's closed chain, finite differences and MuJoCo "
        "on the exported MJCF. Exit 1 when a tolerance is exceeded.",
    )
    add_design_args(p, layouts=(*LAYOUTS, BOTH),
                    layout_default=f"{BOTH} for random designs, radial with --gamma")
    p.add_argument("--designs", type=positive_int, default=DEFAULT_DESIGNS,
                   help="random designs per layout when neither --gamma nor --from is given "
                   f"(default {DEFAULT_DESIGNS})")
    p.add_argument("--poses", type=positive_int, default=200,
                   help="poses in all, split over the designs (default 200; with --from RUN "
                   "at least one per design of its front)")
    p.add_argument("--seed", type=seed_int, default=0, help="random seed (default 0)")
    p.add_argument("--orientations", type=float, default=0.0, metavar="DEG",
                   help="random platform tilts up to DEG degrees (default 0: identity)")
    p.add_argument("--speed", type=float, default=DEFAULT_SPEED,
                   help=f"cruise speed of the corner-to-corner move [m/s] ({DEFAULT_SPEED:g})")
    p.add_argument("--accel", type=float, default=DEFAULT_ACCEL,
                   help=f"ramp acceleration of that move [m/s^2] ({DEFAULT_ACCEL:g})")
    p.add_argument("--radius-sweep", type=_float_list, default=[], metavar="R1,R2,...",
                   help="also report mass_paper_max_rel_err at these link radii [m]")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--model", metavar="FILE.py:NAME",
                   help="instead, run the closed-chain battery on the ClosedChainModel NAME "
                   "(or a function returning one) in the Python file FILE.py")
    add_run_args(p)
    add_family_arg(p)
    p.add_argument("--lumped", action="store_true",
                   help="--family delta: check Codourey's lumped model (each rod's mass split "
                   "between its ends) instead of the exact one; it fails the mass and "
                   "dynamics rows by design, which sizes its departure")
    p.set_defaults(func=run)


def _delta(args: argparse.Namespace) -> int:
    """The battery on the Delta's analytic model (its files in a temporary folder)."""
    from hexa_pin.commands._delta import delta_design
    from hexa_pin.commands.verify_model import refuse_hexa_checks, run_battery
    from hexa_pin.families.delta.model import DeltaModel

    refuse_hexa_checks(args, "--family delta")
    design = delta_design(args)
    with tempfile.TemporaryDirectory(prefix="hexa-pin-delta-") as folder:
        model = DeltaModel.build(design, folder=Path(folder), lumped=args.lumped)
        return run_battery(model, args, "--family delta")


def _run_designs(args: argparse.Namespace) -> list[Design]:
    """`--from RUN`: its design `--rank K`, or every design of its front."""
    from hexa_pin.checks.verify import MAX_VERIFY_DESIGNS

    if args.designs != DEFAULT_DESIGNS:
        raise InvalidInputError("--designs draws random designs; --from RUN checks the "
                                "run's front (one design with --rank K): drop --designs")
    if args.rank is not None or args.gamma is not None:
        return [design_from_run_or_args(args)]
    designs = front_designs(args)
    if len(designs) > MAX_VERIFY_DESIGNS:
        raise InvalidInputError(
            f"--from {args.run}: its front has {len(designs)} designs, over verify's "
            f"{MAX_VERIFY_DESIGNS}; check one with --rank K (1..{len(designs)})")
    return designs


def _designs(args: argparse.Namespace, rng: np.random.Generator) -> list[Design]:
    if args.run is not None:
        return _run_designs(args)
    if args.rank is not None:
        raise InvalidInputError("--rank needs --from RUN")
    given = given_design_options(args)
    layout = given.pop("layout", None)
    if layout not in (None, BOTH, *LAYOUTS):
        raise InvalidInputError(f"--layout={layout!r} is not one of {(*LAYOUTS, BOTH)}")
    if args.gamma is not None:
        one = "radial" if layout in (None, BOTH) else layout
        return [Design.from_gamma(parse_gamma(args.gamma), layout=one, **given)]
    layouts = LAYOUTS if layout in (None, BOTH) else (layout,)
    out: list[Design] = []
    for lay in layouts:
        found = 0
        for _ in range(MAX_DRAWS * args.designs):
            d = random_designs(rng, 1, layout=lay)[0].replace(**given)
            if inverse_kinematics(d, PAPER_CENTER)[1]:
                out.append(d)
                found += 1
                if found == args.designs:
                    break
    return out


def _table(report: VerifyReport) -> str:
    tol = report.tolerances
    rows = [
        ("J analytic vs Pinocchio", report.jacobian_max_rel_err, tol.jacobian),
        (f"J vs central FD (step {FD_STEP:g})", report.jacobian_fd_max_rel_err, tol.jacobian_fd),
        ("M exact vs S^T M S", report.mass_exact_max_rel_err, tol.mass_exact),
        ("M paper vs S^T M S", report.mass_paper_max_rel_err, None),
        ("forward dynamics", report.forward_dynamics_max_rel_err, tol.forward_dynamics),
        ("kinetic energy", report.energy_max_rel_err, tol.energy),
        ("inverse dynamics (rnea, fwd)", report.inverse_dynamics_max_rel_err,
         tol.inverse_dynamics),
        ("power balance tau.theta_dot", report.power_balance_max_rel_err, tol.power_balance),
        ("closure residual [m]", report.closure_residual_max, tol.closure),
        ("reach margins", report.reach_max_err, tol.reach),
        ("joint-angle margins [rad]", report.joint_angles_max_abs_err, tol.joint_angles),
        ("link clearances (coal) [m]", report.clearances_max_abs_err, tol.clearances),
    ]
    if report.mujoco_mass_max_rel_err is not None:
        rows.append(("M exact vs MuJoCo (MJCF)", report.mujoco_mass_max_rel_err, tol.mujoco_mass))
    if report.mujoco_inverse_dynamics_max_rel_err is not None:
        rows.append(("inverse dynamics (MuJoCo)",
                     report.mujoco_inverse_dynamics_max_rel_err, tol.mujoco_inverse_dynamics))
    lines = [
        f"{report.poses} poses, {report.designs} design(s), layouts {','.join(report.layouts)}, "
        f"tilts up to {report.orientation_deg:g} deg",
        f"{'check':34} {'worst':>10} {'tolerance':>10}  ok",
    ]
    for name, value, limit in rows:
        ok = "-" if limit is None else ("yes" if value <= limit else "NO")
        lim = "reported" if limit is None else f"{limit:.0e}"
        lines.append(f"{name:34} {value:10.3e} {lim:>10}  {ok}")
    if report.mujoco_mass_max_rel_err is None:
        lines.append(MUJOCO_HINT)
    lines.append("paper's departures by body group (max|dM| / max|M|):")
    for group, value in report.departures_paper.items():
        lines.append(f"  {group:32} {value:10.3e}   exact: {report.departures_exact[group]:.3e}")
    if report.neglected_term_ratio is not None:
        m = report.motion
        lines.append(
            f"neglected velocity+gravity torques / peak M theta_ddot: "
            f"{report.neglected_term_ratio:.3g} (velocity {report.neglected_velocity_ratio:.3g},"
            f" gravity {report.neglected_gravity_ratio:.3g}; {m['speed']:g} m/s, "
            f"{m['accel']:g} m/s^2, corner to corner)"
        )
    for row in report.radius_sweep:
        lines.append(f"  link radius {row['link_radius']:g} m: mass_paper_max_rel_err "
                     f"{row['mass_paper_max_rel_err']:.3e}")
    lines.append("PASSED" if report.passed else "FAILED: " + "; ".join(report.failures))
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    if args.model is not None:
        from hexa_pin.commands.verify_model import run_model

        return run_model(args)
    if args.family == "delta":
        return _delta(args)
    if args.lumped:
        raise InvalidInputError("--lumped is the Delta's (--family delta)")
    rng = np.random.default_rng(args.seed)
    designs = _designs(args, rng)
    # a front's designs are all checked: the poses are split over them, one each at least
    poses = max(args.poses, len(designs)) if args.run is not None else args.poses
    with pose_bar(poses) as progress:
        report = verify(designs, poses, rng, orientation_deg=args.orientations,
                        motion={"speed": args.speed, "accel": args.accel},
                        radius_sweep=args.radius_sweep, progress=progress)
    if args.json:
        print_json(report.to_dict())
    else:
        print(_table(report))
    return 0 if report.passed else 1
