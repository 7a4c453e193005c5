"""A pick-and-place task: the path a cycle follows, the payload, the mounting and the motors.

Read from YAML (`load_task`, `parse_task`) with `hexa_pin.io.inputs`' bounded safe loader only:
a task file is data, never code, and its size, nesting and aliases are capped. Every field
carries its unit in its name; every fault is one `ModelFileError` line naming the key, the
value and what is allowed. Two tasks ship with the package, loaded by name anywhere
(`load_task("standard")`, `--task paper_cube`): `standard`, the standard cycle, and
`paper_cube`, the same scaled into the paper's cube. The format:

    name: standard cycle                 # optional text
    path:
      waypoints_m: [[x, y, z], ...]      # platform centre in base axes [m], >= 2 points
      orientations_deg: [[r, p, y], ...] # optional, roll-pitch-yaw per waypoint [deg]
      blend_m: 0.0125                    # corners rounded from this far before to this far
                                         # after each corner [m] (hexa_pin.cycle.path)
                                         # (>= 1e-6, or 0: a stop at each corner)
      back: true                         # the cycle returns along the same path
      dwell_s: 0.0                       # optional rest at each end of the path [s]
    payload:                             # optional (default none)
      mass_kg: 0.5
      com_m: [0, 0, 0.02]                # centre of mass in platform axes [m]
      inertia_kg_m2: [ixx, iyy, izz]     # about the centre of mass, platform axes [kg m^2]
                                         # (a 3x3 matrix also)
    gravity_m_s2: [0, 0, 9.81]           # base axes; +z for a ceiling-mounted robot
    motor:                               # the same motor on all six axes, at the arm
      peak_torque_Nm: 38.0
      max_speed_rad_s: 31.4
      rms_torque_Nm: 12.7                # optional: RMS over the cycle
      rotor_inertia_kg_m2: 0.003         # optional: rotor (and gear) inertia at the arm
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.cycle.path import MAX_WAYPOINTS
from hexa_pin.errors import InvalidInputError, ModelFileError
from hexa_pin.families.hexa.loads import Payload
from hexa_pin.io.inputs import MAX_YAML_BYTES, load_yaml, read_text, short
from hexa_pin.io.resources import DATA_DIR

Array = NDArray[np.float64]

#: Bounds of the values a task may hold: far beyond any Hexa's cell yet tight enough that a
#: unit mistake (millimetres for metres, rpm for rad/s, grams for kilograms) is refused.
MAX_COORDINATE_M = 10.0
MAX_ANGLE_DEG = 180.0
MAX_DWELL_S = 3600.0
MAX_MASS_KG = 1000.0
MAX_INERTIA_KG_M2 = 1e3
MAX_GRAVITY_M_S2 = 100.0
MAX_TORQUE_NM = 1e5
MAX_SPEED_RAD_S = 1e4

_TOP = ("name", "path", "payload", "gravity_m_s2", "motor")
_PATH = ("waypoints_m", "orientations_deg", "blend_m", "back", "dwell_s")
_PAYLOAD = ("mass_kg", "com_m", "inertia_kg_m2")
_MOTOR = ("peak_torque_Nm", "max_speed_rad_s", "rms_torque_Nm", "rotor_inertia_kg_m2")


@dataclass(frozen=True)
class TaskPath:
    """The cycle's geometry. waypoints_m (K, 3) [m] in base axes; orientations_deg (K, 3)
    roll-pitch-yaw [deg] (zeros: identity); blend_m [m]; back: the cycle returns along the
    path; dwell_s [s] the rest at each end."""

    waypoints_m: tuple[tuple[float, float, float], ...]
    orientations_deg: tuple[tuple[float, float, float], ...]
    blend_m: float
    back: bool = True
    dwell_s: float = 0.0

    @property
    def stops(self) -> int:
        """Rests per cycle: at both ends for a there-and-back cycle, else one."""
        return 2 if self.back else 1


@dataclass(frozen=True)
class TaskPayload:
    """A rigid body fixed to the platform: mass_kg [kg], com_m (3,) in platform axes [m],
    inertia_kg_m2 (3, 3) about the centre of mass in platform axes [kg m²]."""

    mass_kg: float = 0.0
    com_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia_kg_m2: tuple[tuple[float, ...], ...] = ((0.0,) * 3,) * 3

    @property
    def inertia(self) -> Array:
        return np.array(self.inertia_kg_m2, dtype=float)


@dataclass(frozen=True)
class MotorLimits:
    """The same motor on all six axes, as seen at the arm (after any gearbox): peak torque
    [N m], maximum speed [rad/s], optional RMS torque over the cycle [N m] (None: none),
    rotor inertia at the arm [kg m²] added to each motor's θ̈ term."""

    peak_torque_Nm: float
    max_speed_rad_s: float
    rms_torque_Nm: float | None = None
    rotor_inertia_kg_m2: float = 0.0


@dataclass(frozen=True)
class Task:
    """A pick-and-place task, as `load_task`, `parse_task` and `task_from_dict` validate it
    (the module doc gives the file format and units).

    Fields:
        path: the cycle's geometry (`TaskPath`: waypoints [m], orientations [deg], blend [m],
            there and back or not, rests [s]).
        motor: the motor limits on all six axes, at the arm (`MotorLimits`).
        payload: the body fixed to the platform (`TaskPayload`; default none).
        gravity_m_s2: gravity in base axes [m/s²]; the default (0, 0, 9.81) is the ceiling
            mount (`hexa_pin.families.hexa.loads`).
        name: free text, printed with the results.

    Raises:
        nothing itself: the constructor trusts its fields; build a task from data with
        `task_from_dict`, which raises ModelFileError naming the first fault.
    """

    path: TaskPath
    motor: MotorLimits
    payload: TaskPayload = field(default_factory=TaskPayload)
    gravity_m_s2: tuple[float, float, float] = (0.0, 0.0, 9.81)
    name: str = ""

    def to_dict(self) -> dict[str, Any]:
        """The task as plain data (what `parse_task` reads back to an equal task)."""
        motor: dict[str, Any] = {
            "peak_torque_Nm": self.motor.peak_torque_Nm,
            "max_speed_rad_s": self.motor.max_speed_rad_s,
            "rotor_inertia_kg_m2": self.motor.rotor_inertia_kg_m2,
        }
        if self.motor.rms_torque_Nm is not None:
            motor["rms_torque_Nm"] = self.motor.rms_torque_Nm
        return {
            "name": self.name,
            "path": {
                "waypoints_m": [list(p) for p in self.path.waypoints_m],
                "orientations_deg": [list(o) for o in self.path.orientations_deg],
                "blend_m": self.path.blend_m,
                "back": self.path.back,
                "dwell_s": self.path.dwell_s,
            },
            "payload": {
                "mass_kg": self.payload.mass_kg,
                "com_m": list(self.payload.com_m),
                "inertia_kg_m2": [list(r) for r in self.payload.inertia_kg_m2],
            },
            "gravity_m_s2": list(self.gravity_m_s2),
            "motor": motor,
        }


class _Reader:
    """Checks one mapping of the file, naming faults as `source: where.key=value ...`."""

    def __init__(self, doc: object, where: str, source: str, allowed: tuple[str, ...]):
        self.source, self.where = source, where
        if not isinstance(doc, Mapping):
            raise self.error(f"{where or 'top level'} must be a mapping, got "
                             f"{type(doc).__name__}")
        unknown = [k for k in doc if k not in allowed]
        if unknown:
            raise self.error(f"unknown key {short(self.key(str(unknown[0])))}; allowed: "
                             f"{', '.join(allowed)}")
        self.doc = doc

    def key(self, name: str) -> str:
        return f"{self.where}.{name}" if self.where else name

    def error(self, message: str) -> ModelFileError:
        return ModelFileError(f"{self.source}: {message}")

    def has(self, name: str) -> bool:
        return self.doc.get(name) is not None

    def need(self, name: str) -> object:
        if not self.has(name):
            raise self.error(f"missing key {self.key(name)!r}")
        return self.doc[name]

    def number(self, name: str, low: float, high: float, unit: str, default: float | None = None,
               open_low: bool = False) -> float:
        value = self.need(name) if default is None or self.has(name) else default
        if isinstance(value, bool) or not isinstance(value, int | float) \
                or not math.isfinite(value):
            raise self.error(f"{self.key(name)}={short(value)} must be a finite number [{unit}]")
        if not (low < value if open_low else low <= value) or value > high:
            bracket = "(" if open_low else "["
            raise self.error(f"{self.key(name)}={short(value)} {unit} is outside "
                             f"{bracket}{low:g}, {high:g}]")
        return float(value)

    def vectors(self, name: str, value: object, width: int, bound: float, unit: str) -> Array:
        """A list of `width`-vectors (or one, for width 3 and a flat list) within ±bound, at
        most MAX_WAYPOINTS of them (counted before any array is built)."""
        if isinstance(value, list | tuple) and len(value) > MAX_WAYPOINTS:
            raise self.error(f"{self.key(name)} has {len(value)} rows, over the cap of "
                             f"{MAX_WAYPOINTS} (hexa_pin.cycle.path.MAX_WAYPOINTS); a path needs a "
                             "few waypoints, its corners blended")
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError):
            arr = np.array([])
        if arr.ndim != 2 or arr.shape[1] != width or not np.all(np.isfinite(arr)):
            raise self.error(f"{self.key(name)}={short(value)} must be a list of {width}-vectors "
                             f"of finite numbers [{unit}]")
        worst = float(np.max(np.abs(arr))) if arr.size else 0.0
        if worst > bound:
            raise self.error(f"{self.key(name)} holds {worst:g} {unit}, outside "
                             f"[-{bound:g}, {bound:g}]")
        return arr

    def vector3(self, name: str, bound: float, unit: str) -> tuple[float, float, float]:
        x, y, z = self.vectors(name, [self.need(name)], 3, bound, unit)[0]
        return (float(x), float(y), float(z))


def _path(doc: object, source: str) -> TaskPath:
    r = _Reader(doc, "path", source, _PATH)
    points = r.vectors("waypoints_m", r.need("waypoints_m"), 3, MAX_COORDINATE_M, "m")
    if len(points) < 2:
        raise r.error(f"path.waypoints_m has {len(points)} point(s); need at least 2")
    if r.has("orientations_deg"):
        rpy = r.vectors("orientations_deg", r.doc["orientations_deg"], 3, MAX_ANGLE_DEG, "deg")
        if len(rpy) != len(points):
            raise r.error(f"path.orientations_deg has {len(rpy)} rows for {len(points)} "
                          "waypoints; give one per waypoint")
    else:
        rpy = np.zeros_like(points)
    back = r.doc.get("back", True)
    if not isinstance(back, bool):
        raise r.error(f"path.back={short(back)} must be true or false")
    return TaskPath(
        waypoints_m=tuple(tuple(float(c) for c in p) for p in points),  # type: ignore[misc]
        orientations_deg=tuple(tuple(float(c) for c in o) for o in rpy),  # type: ignore[misc]
        blend_m=r.number("blend_m", 0.0, MAX_COORDINATE_M, "m"),
        back=back,
        dwell_s=r.number("dwell_s", 0.0, MAX_DWELL_S, "s", default=0.0),
    )


def _payload(doc: object, source: str) -> TaskPayload:
    r = _Reader(doc, "payload", source, _PAYLOAD)
    mass = r.number("mass_kg", 0.0, MAX_MASS_KG, "kg")
    com = r.vector3("com_m", MAX_COORDINATE_M, "m") if r.has("com_m") else (0.0, 0.0, 0.0)
    inertia = np.zeros((3, 3))
    if r.has("inertia_kg_m2"):
        raw = r.doc["inertia_kg_m2"]
        flat = np.ndim(raw) == 1
        rows = r.vectors("inertia_kg_m2", [raw] if flat else raw, 3, MAX_INERTIA_KG_M2, "kg m^2")
        if not flat and rows.shape != (3, 3):
            raise r.error("payload.inertia_kg_m2 must be [ixx, iyy, izz] or a 3x3 matrix")
        inertia = np.diag(rows[0]) if flat else rows
    try:  # the checks every payload meets (symmetric, PSD, triangle inequality)
        Payload(mass=mass, com=com, inertia=inertia)  # type: ignore[arg-type]
    except InvalidInputError as exc:
        raise r.error(f"payload.inertia_kg_m2: {exc}") from None
    return TaskPayload(mass, com, tuple(tuple(float(c) for c in row) for row in inertia))


def _motor(doc: object, source: str) -> MotorLimits:
    r = _Reader(doc, "motor", source, _MOTOR)
    peak = r.number("peak_torque_Nm", 0.0, MAX_TORQUE_NM, "N m", open_low=True)
    rms = r.number("rms_torque_Nm", 0.0, peak, "N m (at most the peak torque)", open_low=True) \
        if r.has("rms_torque_Nm") else None
    return MotorLimits(
        peak_torque_Nm=peak,
        max_speed_rad_s=r.number("max_speed_rad_s", 0.0, MAX_SPEED_RAD_S, "rad/s", open_low=True),
        rms_torque_Nm=rms,
        rotor_inertia_kg_m2=r.number("rotor_inertia_kg_m2", 0.0, MAX_INERTIA_KG_M2, "kg m^2",
                                     default=0.0),
    )


def task_from_dict(doc: object, source: str = "task") -> Task:
    """A `Task` from plain data (a parsed file or `Task.to_dict()`); raises ModelFileError
    naming the first fault: a missing or unknown key, a value outside its range."""
    r = _Reader(doc, "", source, _TOP)
    name = r.doc.get("name", "")
    if not isinstance(name, str):
        raise r.error(f"name={short(name)} must be text")
    payload = _payload(r.doc["payload"], source) if r.has("payload") else TaskPayload()
    return Task(
        path=_path(r.need("path"), source),
        motor=_motor(r.need("motor"), source),
        payload=payload,
        gravity_m_s2=r.vector3("gravity_m_s2", MAX_GRAVITY_M_S2, "m/s^2")
        if r.has("gravity_m_s2") else (0.0, 0.0, 9.81),
        name=name,
    )


def parse_task(text: str, source: str = "task") -> Task:
    """A `Task` from YAML text (`hexa_pin.io.inputs.load_yaml`: data, never code, its nesting,
    aliases and integers bounded, a duplicate key refused); raises ModelFileError in one line
    for malformed YAML or any fault `task_from_dict` names."""
    if not isinstance(text, str):
        raise InvalidInputError(f"task text={short(text)} must be a str of YAML")
    return task_from_dict(load_yaml(text, source), source)


#: The task files that ship with the package (`NAME.yaml`), loaded by name.
SHIPPED_TASKS_DIR = DATA_DIR / "tasks"


def shipped_tasks() -> tuple[str, ...]:
    """The names of the shipped tasks (`standard`, `paper_cube`), sorted."""
    return tuple(sorted(p.stem for p in SHIPPED_TASKS_DIR.glob("*.yaml")))


def task_file(task: str | Path) -> Path:
    """The file of a task given by a shipped task's name or by a path.

    Args:
        task: a bare name of `shipped_tasks()` (no folder, no suffix; it means the shipped
            task in any folder), or a path.

    Returns:
        the shipped file for a shipped name; otherwise `task` as a path.

    Raises:
        ModelFileError: nothing is at the path (the message lists the shipped names).
    """
    p = Path(task)
    if p.parent == Path() and not p.suffix and p.name in shipped_tasks():
        return SHIPPED_TASKS_DIR / f"{p.name}.yaml"
    if not os.path.lexists(p):  # os.path: False, not an error, for an unreachable path
        raise ModelFileError(f"cannot read task file {str(p)!r} (no such file); the shipped "
                             f"tasks, by name: {', '.join(shipped_tasks())}")
    return p


def load_task(path: str | Path) -> Task:
    """Read and validate a task file (YAML; the format is in `hexa_pin.cycle.task`'s doc).

    Args:
        path: a shipped task's name (`standard`, `paper_cube`: `shipped_tasks()`) or a
            file, e.g. `my_task.yaml`.

    Returns:
        the `Task`, every value in the units its field names.

    Raises:
        InvalidInputError: `path` is not a path (None, a number).
        ModelFileError: the file is missing or unreadable, not a regular file (a FIFO, a
        device), over `hexa_pin.io.inputs.MAX_YAML_BYTES`, not YAML, has a missing, unknown or
        duplicate key or a value outside its range (one line naming it).
    """
    if not isinstance(path, str | Path) or not str(path).strip():
        raise InvalidInputError(f"task path={short(path)} must be a file name (str or Path)")
    p = task_file(path)
    try:
        text = read_text(p, "task file", MAX_YAML_BYTES, "YAML")
    except OSError as exc:
        raise ModelFileError(f"cannot read task file {str(p)!r} ({exc.strerror})") from None
    return parse_task(text, source=p.name)
