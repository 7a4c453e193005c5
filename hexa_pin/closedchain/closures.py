"""hexa-pin's closures file: the loop closures a tree URDF cannot hold, as YAML beside it.

Format (`FORMAT`):

    format: hexa-pin closures 1
    urdf: robot.urdf
    closures:
      - {name: leg_1, type: 3D, frame_a: rod_tip_1, frame_b: platform_anchor_1}
      ...
    actuated_joints: [motor_1, ...]
    design: {...}

`type: 3D` is a point closure: the origins of the two frames coincide (a spherical joint).
The `design` block records what the URDF was rendered from; it is informative only. Any
robot's; the Hexa's own closures are `hexa_pin.families.hexa.model.closures.hexa_closures`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import yaml

from hexa_pin.errors import ModelFileError
from hexa_pin.io.inputs import load_yaml_mapping, short

FORMAT = "hexa-pin closures 1"
CLOSURE_TYPES: tuple[str, ...] = ("3D",)


@dataclass(frozen=True)
class PointClosure:
    """The origins of frames `frame_a` and `frame_b` coincide."""

    name: str
    frame_a: str
    frame_b: str
    type: str = "3D"


@dataclass(frozen=True)
class ClosureSpec:
    closures: tuple[PointClosure, ...]
    actuated_joints: tuple[str, ...]
    urdf: str | None = None
    design: dict[str, Any] = field(default_factory=dict)


def dump_closures(spec: ClosureSpec) -> str:
    doc: dict[str, Any] = {"format": FORMAT}
    if spec.urdf is not None:
        doc["urdf"] = spec.urdf
    doc["closures"] = [
        {"name": c.name, "type": c.type, "frame_a": c.frame_a, "frame_b": c.frame_b}
        for c in spec.closures
    ]
    doc["actuated_joints"] = list(spec.actuated_joints)
    if spec.design:
        doc["design"] = spec.design
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None)


def _string(value: object, where: str, source: str) -> str:
    if not isinstance(value, str) or not value:
        raise ModelFileError(f"{source}: {where}={short(value)} must be a non-empty string")
    return value


def parse_closures(text: str, source: str = "closures file") -> ClosureSpec:
    """Read and validate a closures YAML; every fault raises `ModelFileError` naming it."""
    doc = load_yaml_mapping(text, source)  # bounded: nesting, aliases, integers, duplicate keys
    if doc.get("format") != FORMAT:
        raise ModelFileError(f"{source}: format={short(doc.get('format'))}, expected {FORMAT!r}")
    raw = doc.get("closures")
    if not isinstance(raw, list) or not raw:
        raise ModelFileError(f"{source}: 'closures' must be a non-empty list")
    closures = []
    for k, item in enumerate(raw):
        if not isinstance(item, dict):
            raise ModelFileError(f"{source}: closures[{k}] must be a mapping")
        kind = item.get("type")
        if kind not in CLOSURE_TYPES:
            raise ModelFileError(
                f"{source}: closures[{k}].type={short(kind)} is not one of {CLOSURE_TYPES}"
            )
        names = [
            _string(item.get(key), f"closures[{k}].{key}", source)
            for key in ("name", "frame_a", "frame_b")
        ]
        if names[1] == names[2]:
            raise ModelFileError(f"{source}: closures[{k}] closes frame {names[1]!r} on itself")
        closures.append(PointClosure(names[0], names[1], names[2], kind))
    if len({c.name for c in closures}) != len(closures):
        raise ModelFileError(f"{source}: closure names are not unique")
    joints = doc.get("actuated_joints")
    if not isinstance(joints, list) or not joints:
        raise ModelFileError(f"{source}: 'actuated_joints' must be a non-empty list")
    actuated = tuple(_string(j, f"actuated_joints[{k}]", source) for k, j in enumerate(joints))
    if len(set(actuated)) != len(actuated):
        raise ModelFileError(f"{source}: actuated_joints are not unique: {list(actuated)}")
    urdf = doc.get("urdf")
    if urdf is not None:
        urdf = _string(urdf, "urdf", source)
    design = doc.get("design", {})
    if not isinstance(design, dict):
        raise ModelFileError(f"{source}: 'design' must be a mapping")
    return ClosureSpec(tuple(closures), actuated, urdf, design)
