"""The motion-spec options (speed, acceleration, payload, gravity) and their report lines."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from hexa_pin.commands._common import parse_vector
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY, Payload
from hexa_pin.indices.torque import MotionSpec, PeakTorque

_PAYLOAD_OPTIONS = ("payload", "payload_com", "payload_inertia", "gravity")


def add_motion_args(parser: argparse.ArgumentParser) -> None:
    """--speed, --accel (either one asks for the peak motor torque) and the load options."""
    g = parser.add_argument_group(
        "motor torques (given --speed or --accel: the peak over the workspace for the worst "
        "directions of motion)"
    )
    g.add_argument("--speed", type=float, metavar="M/S",
                   help="largest platform speed [m/s] (default 0 once --accel is given)")
    g.add_argument("--accel", type=float, metavar="M/S^2",
                   help="largest platform acceleration [m/s^2] (default 0 once --speed is given)")
    g.add_argument("--payload", type=float, metavar="KG",
                   help="payload mass [kg] carried by the platform (default 0)")
    g.add_argument("--payload-com", metavar="X,Y,Z",
                   help="payload centre of mass in platform axes [m] (default 0,0,0)")
    g.add_argument("--payload-inertia", metavar="IXX,IYY,IZZ[,IXY,IXZ,IYZ]",
                   help="payload inertia about its centre, platform axes [kg m^2] (default 0)")
    g.add_argument("--gravity", metavar="GX,GY,GZ",
                   help="gravity in base axes [m/s^2] (default "
                   f"{','.join(f'{v:g}' for v in DEFAULT_GRAVITY)}: ceiling-mounted, z down; "
                   "0,0,-9.81 for a floor-mounted robot)")


def _inertia(text: str) -> np.ndarray:
    parts = text.split(",")
    values = parse_vector(text, 6 if len(parts) == 6 else 3, "--payload-inertia")
    diag, off = values[:3], (values[3:] if values.size == 6 else np.zeros(3))
    return np.array([[diag[0], off[0], off[1]], [off[0], diag[1], off[2]],
                     [off[1], off[2], diag[2]]])


def motion_spec(args: argparse.Namespace) -> MotionSpec | None:
    """The MotionSpec of the options given, or None without --speed and --accel.

    Raises InvalidInputError for a load option without them, or any value out of range."""
    if args.speed is None and args.accel is None:
        given = [f"--{k.replace('_', '-')}" for k in _PAYLOAD_OPTIONS
                 if getattr(args, k) is not None]
        if given:
            raise InvalidInputError(f"{', '.join(given)} needs --speed and/or --accel "
                                    "(the peak-torque report)")
        return None
    payload = Payload(
        mass=0.0 if args.payload is None else args.payload,
        com=(0.0, 0.0, 0.0) if args.payload_com is None
        else tuple(parse_vector(args.payload_com, 3, "--payload-com")),
        inertia=np.zeros((3, 3)) if args.payload_inertia is None
        else _inertia(args.payload_inertia),  # type: ignore[arg-type]
    )
    gravity = DEFAULT_GRAVITY if args.gravity is None else tuple(
        parse_vector(args.gravity, 3, "--gravity"))
    return MotionSpec(
        speed=0.0 if args.speed is None else args.speed,
        accel=0.0 if args.accel is None else args.accel,
        payload=payload,
        gravity=gravity,
    )


def _vec(values: Any) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in values) + ")"


def peak_lines(peak: PeakTorque) -> list[str]:
    """The peak torque as table lines."""
    spec, shares = peak.spec, peak.shares
    return [
        f"peak motor torque  {peak.torque:.4f} N m  (motor {peak.motor} at "
        f"{_vec(peak.position)} m; |v| <= {spec.speed:g} m/s, |a| <= {spec.accel:g} m/s^2, "
        f"payload {spec.payload.mass:g} kg, gravity {_vec(spec.gravity)} m/s^2; "
        f"{peak.poses} of {peak.workspace_poses} poses regular)",
        f"  shares: inertial {shares['inertial']:.3f}, velocity {shares['velocity']:.3f}, "
        f"gravity {shares['gravity']:.3f}; worst motion v = {_vec(peak.velocity)} m/s, "
        f"a = {_vec(peak.accel)} m/s^2",
    ]
