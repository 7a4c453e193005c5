"""The loop closures that a tree URDF cannot hold, as a small YAML file beside it.

Format (`FORMAT`):

    format: hexa-pin closures 1
    urdf: hexa.urdf
    closures:
      - {name: leg_1, type: 3D, frame_a: rod_tip_1, frame_b: platform_anchor_1}
      ...
    actuated_joints: [motor_1, ..., motor_6]
    design: {gamma: [...], layout: radial, mode: minus, link_radius: ..., ...}

`type: 3D` is a point closure: the origins of the two frames coincide (a spherical joint).
The `design` block records what the URDF was rendered from; it is informative only. The
format and its parser are generic (`hexa_pin.closedchain.closures`); here are the Hexa's.
"""

from __future__ import annotations

from typing import Any

# the generic format lives in closedchain.closures; these names stay importable from here
from hexa_pin.closedchain.closures import CLOSURE_TYPES as CLOSURE_TYPES
from hexa_pin.closedchain.closures import FORMAT as FORMAT
from hexa_pin.closedchain.closures import ClosureSpec as ClosureSpec
from hexa_pin.closedchain.closures import PointClosure as PointClosure
from hexa_pin.closedchain.closures import dump_closures as dump_closures
from hexa_pin.closedchain.closures import parse_closures as parse_closures
from hexa_pin.families.hexa.design import LEGS, Design

#: Leg numbers in the model files' names (`motor_1` .. `motor_6`).
LEG_NUMBERS = tuple(i + 1 for i in LEGS)


def hexa_closures(design: Design | None = None, urdf: str | None = None) -> ClosureSpec:
    """The six spherical joints and six motors of the Hexa URDF (`models/hexa.urdf.xacro`)."""
    closures = tuple(
        PointClosure(f"leg_{i}", f"rod_tip_{i}", f"platform_anchor_{i}") for i in LEG_NUMBERS
    )
    meta: dict[str, Any] = {}
    if design is not None:
        meta = {
            "gamma": [float(v) for v in design.gamma],
            "layout": design.layout,
            "mode": design.mode,
            "link_radius": design.link_radius,
            "plate_thickness": design.plate_thickness,
            "density": design.density,
        }
    return ClosureSpec(closures, tuple(f"motor_{i}" for i in LEG_NUMBERS), urdf, meta)


