"""A closed chain from a tree URDF and Gepetto's `robot.yaml`, in its base frame's axes.

`robot.yaml` (the format of Gepetto's example-parallel-robots and toolbox-parallel-robots):

    closed_loop: [[frame_a, frame_b], ...]   # frame pairs whose origins coincide
    type: [3d, ...]                          # one per closure; only point closures ("3D")
    name_mot: [joint, ...]                   # the actuated joints, in the order of θ

Other keys are ignored. Both files are read with a size cap and parsed as data only
(`hexa_pin.io.inputs`: regular files only, YAML of bounded nesting and aliases; Pinocchio's
URDF parser): nothing in them is executed or imported.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from hexa_pin.closedchain import constrained as cc
from hexa_pin.errors import ModelFileError
from hexa_pin.io.inputs import load_yaml_mapping, read_text

#: A URDF larger than this is refused before it is read [bytes]: the Hexa's is ~40 kB, a
#: humanoid's with inline meshes a few MB.
MAX_URDF_BYTES = 32 * 2**20
#: A robot.yaml larger than this is refused [bytes]: a few hundred bytes per closure.
MAX_ROBOT_YAML_BYTES = 2**20
#: The closure types the battery closes: point contacts (the two frames' origins coincide).
POINT_TYPES = ("3d",)


@dataclass(frozen=True)
class RobotYaml:
    """The closures and actuated joints of a tree URDF (Gepetto's `robot.yaml`).

    Attributes:
        closed_loop: (frame_a, frame_b) per closure: their origins coincide.
        types: the closure type per closure, lower case ("3d").
        name_mot: the actuated joints, in the order of the model's θ.
    """

    closed_loop: tuple[tuple[str, str], ...]
    types: tuple[str, ...]
    name_mot: tuple[str, ...]


def read_bounded(path: Path, limit: int, what: str) -> str:
    """The UTF-8 text of `path`, refused above `limit` bytes.

    Raises:
        ModelFileError: missing, unreadable, too large or not UTF-8.
    """
    path = Path(path)
    try:  # a regular file only: a FIFO or /dev/zero is refused from its stat, unopened
        return read_text(path, what, limit)
    except OSError as exc:
        raise ModelFileError(f"cannot read {what} {str(path)!r}: {exc.strerror}") from None


def _names(value: object, key: str, source: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not value:
        raise ModelFileError(f"{source}: {key!r} must be a non-empty list")
    for k, item in enumerate(value):
        if not isinstance(item, str) or not item:
            raise ModelFileError(f"{source}: {key}[{k}]={item!r} must be a non-empty string")
    return tuple(value)


def parse_robot_yaml(text: str, source: str = "robot.yaml") -> RobotYaml:
    """Read Gepetto's keys from `robot.yaml` text (the module's doc); every fault raises
    `ModelFileError` naming it."""
    if len(text.encode("utf-8")) > MAX_ROBOT_YAML_BYTES:
        raise ModelFileError(f"{source}: larger than {MAX_ROBOT_YAML_BYTES} bytes")
    doc = load_yaml_mapping(text, source)  # bounded: nesting, aliases, integers, duplicate keys
    loops = doc.get("closed_loop")
    if not isinstance(loops, list) or not loops:
        raise ModelFileError(f"{source}: 'closed_loop' must be a non-empty list of frame pairs")
    pairs = []
    for k, pair in enumerate(loops):
        names = _names(pair, f"closed_loop[{k}]", source)
        if len(names) != 2 or names[0] == names[1]:
            raise ModelFileError(f"{source}: closed_loop[{k}]={pair!r} must be two frames")
        pairs.append((names[0], names[1]))
    raw_types = doc.get("type", ["3d"] * len(pairs))
    types = tuple(t.lower() for t in _names(raw_types, "type", source))
    if len(types) != len(pairs):
        raise ModelFileError(f"{source}: {len(types)} types for {len(pairs)} closures")
    for k, t in enumerate(types):
        if t not in POINT_TYPES:
            raise ModelFileError(f"{source}: type[{k}]={t!r}; only point closures ('3D')")
    motors = _names(doc.get("name_mot"), "name_mot", source)
    if len(set(motors)) != len(motors):
        raise ModelFileError(f"{source}: name_mot has a joint twice: {list(motors)}")
    return RobotYaml(tuple(pairs), types, motors)


def load_robot_yaml(path: Path) -> RobotYaml:
    """`parse_robot_yaml` of a file, read with `MAX_ROBOT_YAML_BYTES` as its cap."""
    return parse_robot_yaml(read_bounded(path, MAX_ROBOT_YAML_BYTES, "robot.yaml"),
                            source=Path(path).name)


@contextlib.contextmanager
def _stderr_to(sink: Any) -> Iterator[None]:
    """The process's file descriptor 2 (where urdfdom's C++ writes) into the file `sink`."""
    sys.stderr.flush()
    saved = os.dup(2)
    os.dup2(sink.fileno(), 2)
    try:
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def model_from_urdf_text(urdf: str) -> pin.Model:
    """Pinocchio's tree model of URDF text (no file is written or read beside it); urdfdom's
    own messages are kept from the terminal and named in the error instead.

    Raises:
        ModelFileError: Pinocchio cannot parse it, with urdfdom's reasons on one line.
    """
    with tempfile.TemporaryFile("w+") as sink:
        try:
            with _stderr_to(sink):
                return pin.buildModelFromXML(urdf)
        except (RuntimeError, ValueError) as exc:
            sink.seek(0)
            why = [line.removeprefix("Error:").strip() for line in sink.read(4096).splitlines()
                   if line.startswith("Error:")]
            raise ModelFileError(f"Pinocchio cannot read the URDF: "
                                 f"{'; '.join(why) or exc}") from None


def in_base_axes(model: pin.Model, base: str = "base") -> pin.Model:
    """Re-express `model` (in place) in the axes of its frame `base`, when that frame is
    fixed to the universe: the joints and frames on the universe move by base⁻¹, and the
    world's gravity (Pinocchio's default, -9.81 along world z) turns into base axes.

    A URDF may mount the robot in a `world` link (ceiling or floor), while poses are in base
    axes: so positions and twists read from the model stay in base axes whatever the mount,
    and the mount survives as the gravity it gives. Returns `model`.
    """
    if not model.existFrame(base) or model.frames[model.getFrameId(base)].parentJoint != 0:
        return model
    to_base = model.frames[model.getFrameId(base)].placement.inverse()
    for j in range(1, model.njoints):
        if model.parents[j] == 0:
            model.jointPlacements[j] = to_base * model.jointPlacements[j]
    for k in range(len(model.frames)):
        frame = model.frames[k]
        if frame.parentJoint == 0:
            frame.placement = to_base * frame.placement
            model.frames[k] = frame
    model.inertias[0] = to_base.act(model.inertias[0])
    model.gravity = pin.Motion(to_base.rotation @ model.gravity.linear, np.zeros(3))
    return model


def chain_from_urdf_text(urdf: str, pairs: Sequence[tuple[str, str]],
                         actuated: Sequence[str], base: str = "base") -> cc.ClosedChain:
    """A `ClosedChain` (`hexa_pin.closedchain.constrained`) from URDF text, closure frame pairs and
    actuated joints, in the axes of its frame `base` where it has one (`in_base_axes`)."""
    model = in_base_axes(model_from_urdf_text(urdf), base)
    return cc.closed_chain(model, list(pairs), list(actuated))


def load_closed_chain(urdf: Path, closures: Path, base: str = "base") -> cc.ClosedChain:
    """The `ClosedChain` of a URDF file and its `robot.yaml`, in `base` axes.

    Raises:
        ModelFileError: a file is missing, too large or malformed, or names a frame or joint
            the URDF lacks.
    """
    spec = load_robot_yaml(closures)
    text = read_bounded(urdf, MAX_URDF_BYTES, "URDF")
    model = model_from_urdf_text(text)
    if not model.existFrame(base):
        raise ModelFileError(f"base frame {base!r} is not in {Path(urdf).name}")
    if model.frames[model.getFrameId(base)].parentJoint != 0:
        raise ModelFileError(f"base frame {base!r} of {Path(urdf).name} is not fixed to the "
                             "world: poses need a fixed base")
    return cc.closed_chain(in_base_axes(model, base), list(spec.closed_loop),
                           list(spec.name_mot))
