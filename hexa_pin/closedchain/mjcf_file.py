"""An MJCF file of a closed-chain model for others to load, and the torques it gives back.

`mjcf_text(model)` takes `mujoco_route.mjcf_spec` (the URDF compiled by MuJoCo, each loop
closed by a `<connect>` between two sites) and makes it a file to ship:

- a `<motor>` per actuated joint, in `name_mot` order, named as its joint (ctrl = torque
  [N m]), so that a MuJoCo user drives the robot as the Hexa's MJCF is driven;
- a keyframe `home` at the model's `reference_configuration` (the URDF's zero
  configuration is not assembled: loops opened by whole rod lengths);
- geoms that never collide (`contype` and `conaffinity` 0, as in the Hexa's MJCF): only
  the loops hold the bodies, and no contact force enters (none does in the analytic models);
- every number at full double precision. MuJoCo's XML writer prints `%g` (six digits):
  the loops would then open by ~1e-7 m and the static torques move by ~4e-7 relative.
  Its API has no precision setting, so each number it printed is printed again (`repr`)
  from the spec object the element names (every element is named for that).

`static_torques(mj_model, model, x, R)` holds poses in a compiled MuJoCo model (say, one
loaded by `mujoco.MjModel.from_xml_path`): qpos from Pinocchio's assembly at the model's
IK angles, then Sᵀ `mj_inverse` at rest (`mujoco_route`).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import mujoco  # ImportError when not installed: the caller says what needs it
import numpy as np
from numpy.typing import NDArray

from hexa_pin.closedchain import assembly as asm
from hexa_pin.closedchain import mujoco_route as mr
from hexa_pin.closedchain.loading import load_closed_chain, load_robot_yaml

Array = NDArray[np.float64]

#: Element tag -> the spec's lookup by name; inertial numbers live on their body.
_LOOKUP = {"body": "body", "joint": "joint", "geom": "geom", "site": "site",
           "frame": "frame", "key": "key", "motor": "actuator", "general": "actuator"}
_INERTIAL = {"pos": "ipos", "quat": "iquat", "diaginertia": "inertia"}
#: What `<general>` has and `<motor>` has not: without them a `<general>` is a `<motor>`
#: (gain 1, no bias, no dynamics), which the writer never prints.
_GENERAL_ONLY = frozenset({"dyntype", "gaintype", "biastype", "dynprm", "gainprm", "biasprm",
                           "actlimited", "actrange", "actdim", "actearly"})


def _mechanism(model: Any) -> asm.Mechanism:
    chain = load_closed_chain(Path(model.urdf), Path(model.closures), model.base_frame)
    return asm.mechanism(chain, model.platform_frame, int(model.dof))


def _name_unnamed(spec: Any) -> None:
    """Name each geom after its body and each frame after what it holds: the full-precision
    pass finds every element's spec object by name."""
    for body in spec.bodies:
        geoms = [g for g in body.geoms if not g.name]
        for k, geom in enumerate(geoms):
            geom.name = body.name if len(geoms) == 1 else f"{body.name}_{k + 1}"
    for k, frame in enumerate(spec.frames):
        if not frame.name:
            frame.name = f"frame_{k + 1}"


def _doubles(values: Any) -> str:
    return " ".join(repr(float(v)) for v in np.ravel(values))


def _numbers(value: Any, count: int) -> str | None:
    """`count` numbers of a spec field at full precision; None unless it holds doubles
    (integers and float32 colours are printed exactly already)."""
    flat = np.ravel(np.asarray(value))
    if flat.dtype != np.float64 or flat.size < count:
        return None
    return _doubles(flat[:count])


def _reprint(elem: ET.Element, obj: Any, fields: dict[str, str]) -> None:
    for attr, text in elem.attrib.items():
        field = fields.get(attr, attr)
        if attr == "name" or not hasattr(obj, field):
            continue
        try:
            [float(v) for v in text.split()]
        except ValueError:  # a name, a type, a keyword: not a number the writer rounded
            continue
        full = _numbers(getattr(obj, field), len(text.split()))
        if full is not None:
            elem.set(attr, full)


def _reprint_inertial(elem: ET.Element, body: Any) -> None:
    """An `<inertial>` from its body: a URDF's inertia is kept as `fullinertia` (the writer
    prints its principal axes instead, rounded), a diagonal one as it was given."""
    if np.isnan(body.fullinertia[0]):
        _reprint(elem, body, _INERTIAL)
        return
    for attr in ("quat", "diaginertia"):
        elem.attrib.pop(attr, None)
    elem.set("pos", _doubles(body.ipos))
    elem.set("mass", _doubles(body.mass))
    elem.set("fullinertia", _doubles(body.fullinertia))


def _floats(elem: ET.Element, key: str, default: tuple[float, ...]) -> Array:
    text = elem.get(key)
    return np.array(default if text is None else [float(v) for v in text.split()])


def _unwrap_frames(root: ET.Element) -> None:
    """Replace each `<frame pos quat>` by its children, their poses composed with it
    (`mju_mulQuat`, `mju_rotVecQuat`): Pinocchio's MJCF parser drops what a frame holds."""
    for parent in list(root.iter()):
        for k, frame in reversed(list(enumerate(parent))):
            if frame.tag != "frame":
                continue
            pos, quat = _floats(frame, "pos", (0, 0, 0)), _floats(frame, "quat", (1, 0, 0, 0))
            parent.remove(frame)
            for j, child in enumerate(frame):
                moved, turned = np.zeros(3), np.zeros(4)
                mujoco.mju_rotVecQuat(moved, _floats(child, "pos", (0, 0, 0)), quat)
                mujoco.mju_mulQuat(turned, quat, _floats(child, "quat", (1, 0, 0, 0)))
                child.set("pos", _doubles(pos + moved))
                child.set("quat", _doubles(turned))
                parent.insert(k + j, child)


def full_precision_xml(spec: Any) -> str:
    """`spec.to_xml()` with each number it printed from a double field of the spec object
    the element names printed again at full precision, `<general>` actuators that are
    motors written `<motor>`, and no `<frame>` (`_unwrap_frames`).

    Every body, joint, geom, site, frame, key and actuator must carry a name
    (`_name_unnamed`); an `<inertial>` takes its numbers from its body."""
    root = ET.fromstring(spec.to_xml())
    for elem in root.iter():
        name = elem.get("name")
        if elem.tag in _LOOKUP and name:
            obj = getattr(spec, _LOOKUP[elem.tag])(name)
            _reprint(elem, obj, {})
            for child in elem.findall("inertial") if elem.tag == "body" else ():
                _reprint_inertial(child, obj)
        if elem.tag == "general" and not _GENERAL_ONLY & set(elem.attrib):
            elem.tag = "motor"
    _unwrap_frames(root)
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


def mjcf_text(model: Any, full_precision: bool = True) -> str:
    """The MJCF text of a `ClosedChainModel`'s URDF and closures (the module's doc).

    Args:
        model: `urdf`, `closures`, `base_frame`, `platform_frame`, `dof`, and optionally
            `reference_configuration` (q of the URDF's Pinocchio model, or a function
            giving it): the keyframe `home`.
        full_precision: print every number again at full precision (False: MuJoCo's six
            digits, which `tools/delta_mjcf_torques.py` sizes).

    Returns:
        The file's text (UTF-8), loadable by `mujoco.MjModel.from_xml_string` on MuJoCo's
        defaults (gravity -9.81 along world z).

    Raises:
        ModelFileError: MuJoCo cannot compile the model (`mujoco_route.mjcf_spec`).
    """
    urdf, closures = Path(model.urdf), Path(model.closures)
    spec = mr.mjcf_spec(urdf, closures)
    spec.compiler.discardvisual = False  # else the compiler drops the geoms that never collide
    for geom in spec.geoms:
        geom.contype, geom.conaffinity = 0, 0
    names = load_robot_yaml(closures).name_mot
    for joint in names:
        spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
    given = getattr(model, "reference_configuration", None)
    if given is not None:
        q = np.array(given() if callable(given) else given, dtype=float)
        mj = mr._Mujoco(spec.compile(), _mechanism(model), names, model.base_frame)
        mj.set_q(q)
        spec.add_key(name="home", qpos=mj.data.qpos.copy())
    _name_unnamed(spec)
    spec.compile()
    return full_precision_xml(spec) if full_precision else spec.to_xml()


def static_torques(mj_model: Any, model: Any, x: Array, R: Array | None) -> Array:
    """Actuator torques (N, n) [N m] holding the poses at rest in the compiled `mj_model`,
    with its own gravity, in `name_mot` order. Switches `mj_model`'s constraints off
    (`mujoco_route`: Sᵀ removes the loops' forces, and no limit or contact may add any).

    Args:
        mj_model: a `mujoco.MjModel` of `model`'s MJCF (joint names as in the URDF).
        model: the `ClosedChainModel` whose IK gives the angles and whose URDF and closures
            Pinocchio assembles (from its `reference_configuration`).
        x: platform positions (N, 3) [m]; R: rotations (N, 3, 3), None for dof 3.

    Raises:
        ConvergenceError: a pose does not assemble; ModelFileError: a joint is missing.
    """
    mech = _mechanism(model)
    names = load_robot_yaml(Path(model.closures)).name_mot
    mj = mr._Mujoco(mj_model, mech, names, model.base_frame)
    q_ref = np.array(model.reference_configuration(), dtype=float)
    theta = model.inverse_kinematics(x, R)
    rest = np.zeros(mech.n)
    out = np.empty((len(x), mech.n))
    for k in range(len(x)):
        q = asm.assemble(mech, theta[k], x[k], None if R is None else R[k], q_ref)
        out[k] = mr._at_pose(mj, q, rest, rest)[1]
    return out
