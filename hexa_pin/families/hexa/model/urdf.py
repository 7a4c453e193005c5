"""Render `models/hexa.urdf.xacro` for a design, and write URDF + closures as one set.

The xacro is processed in-process with the `xacro` package (nothing shells out). Design
values go in as xacro arguments with `repr` precision, so the URDF carries the design's
float64 numbers exactly.
"""

from __future__ import annotations

import functools
import xml.dom.minidom
import xml.parsers.expat
from collections.abc import Sequence
from pathlib import Path

from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.loads import DEFAULT_MOUNT, check_mount
from hexa_pin.families.hexa.model.closures import dump_closures, hexa_closures
from hexa_pin.io.files import Output, write_together
from hexa_pin.io.resources import model_file

XACRO_NAME = "hexa.urdf.xacro"
CLOSURES_SUFFIX = ".closures.yaml"


def xacro_path() -> Path:
    """The Hexa's xacro: `models/` of a source checkout, else the package's data folder."""
    return model_file(XACRO_NAME)


def xacro_args(design: Design, mount: str = DEFAULT_MOUNT, part: str = "all") -> dict[str, str]:
    """The xacro arguments (strings) that render `design`; θ_P in degrees as in γ.

    `mount` ("ceiling" or "floor") places the base in the URDF's `world` link; `part` is
    "all", "legs" (no platform) or "platform" (the platform alone), see the xacro's header.
    """
    r_B, r_P, theta_P_deg, l1, l2 = design.gamma
    values = {
        "r_B": r_B,
        "r_P": r_P,
        "theta_P": theta_P_deg,
        "l1": l1,
        "l2": l2,
        "link_radius": design.link_radius,
        "plate_thickness": design.plate_thickness,
        "density": design.density,
    }
    args = {k: repr(float(v)) for k, v in values.items()}
    args["layout"] = design.layout
    args["mount"] = check_mount(mount)
    args["part"] = part
    return args


def render_xacro(path: Path, mappings: dict[str, str]) -> str:
    """Process a xacro file with the given arguments and return the XML text."""
    import xacro  # lazy: only model export and Pinocchio need it

    try:
        doc = xml.dom.minidom.parse(str(path))
        xacro.init_stacks(str(path))
        xacro.process_doc(doc, mappings=dict(mappings))
    except (OSError, xml.parsers.expat.ExpatError, xacro.XacroException) as exc:
        line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ModelFileError(f"{path.name}: xacro failed: {line}") from None
    return doc.toprettyxml(indent="  ")


def render_urdf(design: Design, mount: str = DEFAULT_MOUNT, part: str = "all") -> str:
    """The tree URDF of `design` mounted as `mount` (cached: designs are frozen and
    hashable); `part` as in `xacro_args`."""
    return _rendered(design, mount, part)


@functools.lru_cache(maxsize=64)
def _rendered(design: Design, mount: str, part: str) -> str:
    # every argument given: lru_cache keys `f(d)` and `f(d, DEFAULT_MOUNT)` apart
    return render_xacro(xacro_path(), xacro_args(design, mount, part))


def check_urdf(text: str, actuated: tuple[str, ...]) -> None:
    """Read a URDF with a second parser (yourdfpy) before it is written: it must validate,
    and its joints must include the closures' actuated ones. Raises ModelFileError."""
    import io

    import yourdfpy

    try:
        robot = yourdfpy.URDF.load(io.StringIO(text), build_scene_graph=False,
                                   load_meshes=False)
    except Exception as exc:  # yourdfpy raises whatever its XML layer raises
        raise ModelFileError(f"the rendered URDF does not parse with yourdfpy: {exc}") from None
    missing = sorted(set(actuated) - {j.name for j in robot.robot.joints})
    if not robot.validate() or missing:
        raise ModelFileError(f"the rendered URDF fails yourdfpy's checks (missing {missing})")


def closures_path_for(urdf_path: Path) -> Path:
    """`hexa.urdf` -> `hexa.closures.yaml` (any other name gets the suffix appended)."""
    p = Path(urdf_path)
    stem = p.name[: -len(".urdf")] if p.name.endswith(".urdf") else p.name
    return p.with_name(stem + CLOSURES_SUFFIX)


def model_outputs(design: Design, urdf_path: Path, mount: str = DEFAULT_MOUNT,
                  check: bool = True) -> list[Output]:
    """The URDF of `design` (mounted as `mount`) and its closures YAML beside it, rendered
    and checked (`check_urdf`, unless `check` is False: files only hexa-pin reads back), as
    outputs of one set (`hexa_pin.io.files.write_together`)."""
    urdf_path = Path(urdf_path)
    text = render_urdf(design, mount)
    spec = hexa_closures(design, urdf=urdf_path.name)
    if check:
        check_urdf(text, spec.actuated_joints)
    return [
        Output(urdf_path, text.encode("utf-8"), "-o"),
        Output(closures_path_for(urdf_path), dump_closures(spec).encode("utf-8"), "closures"),
    ]


def write_model(design: Design, urdf_path: Path, force: bool = False,
                extra: Sequence[Output] = (), mount: str = DEFAULT_MOUNT,
                lock: bool = True) -> tuple[Path, Path]:
    """Write the URDF (mounted as `mount`) and its closures YAML, with any `extra` outputs,
    as one set: all of them or none appear (`write_together`, holding their locks unless
    `lock` is False: the caller holds them); refuse to overwrite any unless `force`."""
    outputs = model_outputs(design, urdf_path, mount)
    write_together([*outputs, *extra], force, lock=lock)
    return outputs[0].path, outputs[1].path
