"""What the paper's τ = M J Ẍ (eqs. 55-56) leaves out along corner-to-corner moves, analytically.

    python tools/neglected_terms.py [--gamma ...] [--samples 41] [--json]

For a design (default the paper's design 60) and each motion of `MOTIONS` (cruise speed,
ramp acceleration of a rest-to-rest trapezoidal move between opposite corners of the paper's
cube, constant orientation), the analytic torques
(`hexa_pin.families.hexa.inverse_dynamics.torque_terms`) give

- "vs M θ̈": peak over the samples of max_i |τ_i - (M θ̈)_i| / peak of max_i |(M θ̈)_i|, with
  θ̈ the true motor accelerations (the velocity and gravity terms of τ = M θ̈ + τ_v + τ_g);
- "vs M J Ẍ": the same with the paper's M J Ẍ in place of M θ̈ (eq. 55 as printed; the
  difference M J̇ Ẋ is velocity-driven too);

for the ceiling-mounted robot (gravity +z, the package's default) and the floor-mounted one.
The Pinocchio route (`hexa_pin.checks.motion.straight_move_torques`, the reference) computes
the first figure too; the largest difference between the two is printed.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import numpy as np

from hexa_pin.checks.motion import CORNER_END, CORNER_START, straight_move_torques, trapezoid
from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import positive_int
from hexa_pin.errors import HexaPinError
from hexa_pin.families.hexa.design import LAYOUTS, Design, parse_gamma
from hexa_pin.families.hexa.inverse_dynamics import torque_terms
from hexa_pin.families.hexa.kinematics import jacobian
from hexa_pin.families.hexa.loads import CEILING_GRAVITY, FLOOR_GRAVITY
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.model.pinocchio_model import build_hexa
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

#: (cruise speed [m/s], ramp acceleration [m/s²]) of the moves: slow to fast pick-and-place.
MOTIONS = ((0.5, 5.0), (1.0, 10.0), (1.0, 30.0), (2.0, 100.0))
MOUNTINGS = {"ceiling": CEILING_GRAVITY, "floor": FLOOR_GRAVITY}


def _peak(a: np.ndarray) -> float:
    return float(np.max(np.abs(a)))


def move_ratios(design: Design, speed: float, accel: float, gravity: Any,
                samples: int) -> dict[str, float]:
    """The module doc's two figures for one move, analytically."""
    start, end = np.asarray(CORNER_START), np.asarray(CORNER_END)
    u = (end - start) / np.linalg.norm(end - start)
    p = trapezoid(float(np.linalg.norm(end - start)), speed, accel, samples)
    x = start + p.s[:, None] * u
    v, a = p.ds[:, None] * u, p.dds[:, None] * u
    terms = torque_terms(design, x, v, a, gravity=gravity)
    mja = np.einsum("nij,njk,nk->ni", mass_matrix(design, x), jacobian(design, x)[..., :3], a)
    return {
        "vs_M_theta_ddot": _peak(terms.total - terms.inertial) / _peak(terms.inertial),
        "vs_M_J_Xddot": _peak(terms.total - mja) / _peak(mja),
        "velocity_vs_M_theta_ddot": _peak(terms.velocity) / _peak(terms.inertial),
        "gravity_vs_M_theta_ddot": _peak(terms.gravity) / _peak(terms.inertial),
    }


def measure(design: Design, samples: int) -> dict[str, Any]:
    hexa = build_hexa(design)
    rows: dict[str, Any] = {}
    worst = 0.0
    for mount, gravity in MOUNTINGS.items():
        for speed, accel in MOTIONS:
            r = move_ratios(design, speed, accel, gravity, samples)
            ref = straight_move_torques(hexa, speed=speed, accel=accel, samples=samples,
                                        gravity=gravity)
            r["pinocchio_vs_M_theta_ddot"] = ref.neglected_ratio
            worst = max(worst, abs(r["vs_M_theta_ddot"] - ref.neglected_ratio))
            rows[f"{mount} {speed:g} m/s, {accel:g} m/s^2"] = r
    return {"gamma": list(design.gamma), "layout": design.layout, "samples": samples,
            "moves": rows, "analytic_vs_pinocchio_max_abs_diff": worst}


def print_table(out: dict[str, Any]) -> None:
    heads = [f"{s:g} m/s, {a:g} m/s²" for s, a in MOTIONS]
    print(f"design gamma={out['gamma']} ({out['layout']}), corner to corner, "
          f"{out['samples']} samples: peak |τ - X| / peak |X|")
    print("| X, mounting | " + " | ".join(heads) + " |")
    print("|---|" + "---|" * len(heads))
    for key, label in (("vs_M_theta_ddot", "M θ̈"), ("vs_M_J_Xddot", "M J Ẍ (eq. 55)")):
        for mount in MOUNTINGS:
            cells = [out["moves"][f"{mount} {s:g} m/s, {a:g} m/s^2"][key] for s, a in MOTIONS]
            print(f"| {label}, {mount} | " + " | ".join(f"{c:.2f}" for c in cells) + " |")
    print()  # ends the markdown table
    print(f"largest difference from Pinocchio's (checks/motion.py) figure: "
          f"{out['analytic_vs_pinocchio_max_abs_diff']:.1e}")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--gamma", default=",".join(repr(v) for v in PAPER_DESIGN_60),
                   help="design vector rB,rP,thetaP_deg,l1,l2 (default: design 60)")
    p.add_argument("--layout", default="radial", choices=LAYOUTS,
                   help="arm layout (default radial)")
    p.add_argument("--samples", type=positive_int, default=41,
                   help="samples along each move (default 41, as verify's)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)
    try:
        out = measure(Design.from_gamma(parse_gamma(args.gamma), layout=args.layout),
                      args.samples)
    except HexaPinError as exc:  # a bad design, or one that cannot make the move
        p.error(str(exc))  # one line, exit 2
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
    else:
        print_table(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
