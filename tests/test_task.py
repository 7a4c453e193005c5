"""The task file: the shipped tasks load, every fault is one ModelFileError line naming it,
and a task survives the round trip through plain data."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from hexa_pin.cycle.task import (
    SHIPPED_TASKS_DIR,
    Task,
    load_task,
    parse_task,
    shipped_tasks,
    task_file,
    task_from_dict,
)
from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa.paper import PAPER_BOX

ROOT = Path(__file__).resolve().parents[1]
TASKS = SHIPPED_TASKS_DIR
STANDARD = TASKS / "standard.yaml"
CUBE = TASKS / "paper_cube.yaml"
#: The cube task is the standard one scaled by this (its header says so).
CUBE_SCALE = 0.3


def doc() -> dict:
    return yaml.safe_load(STANDARD.read_text(encoding="utf-8"))


def test_standard_cycle_is_the_benchmark():
    task = load_task(STANDARD)
    p = np.array(task.path.waypoints_m)
    up, across, down = p[1] - p[0], p[2] - p[1], p[3] - p[2]
    # up is toward the base (-z), 25 mm; 305 mm across; 25 mm down; and back
    np.testing.assert_allclose(up, [0, 0, -0.025], atol=1e-12)
    np.testing.assert_allclose(across, [0.305, 0, 0], atol=1e-12)
    np.testing.assert_allclose(down, [0, 0, 0.025], atol=1e-12)
    assert task.path.back and task.gravity_m_s2 == (0.0, 0.0, 9.81)


def test_cube_task_is_the_standard_scaled_inside_the_cube():
    std, cube = load_task(STANDARD), load_task(CUBE)
    a, b = np.array(std.path.waypoints_m), np.array(cube.path.waypoints_m)
    np.testing.assert_allclose(np.diff(b, axis=0), CUBE_SCALE * np.diff(a, axis=0), atol=1e-12)
    assert cube.path.blend_m == pytest.approx(CUBE_SCALE * std.path.blend_m)
    lo, hi = np.array(PAPER_BOX[0]), np.array(PAPER_BOX[1])
    assert np.all(b >= lo) and np.all(b <= hi)
    assert cube.motor == std.motor and cube.payload == std.payload


def test_round_trip_through_plain_data():
    task = load_task(STANDARD)
    assert task_from_dict(task.to_dict()) == task
    assert isinstance(task, Task)


def _with(path: tuple[str, ...], value: object) -> dict:
    d = doc()
    node = d
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d


@pytest.mark.parametrize(
    ("where", "value", "words"),
    [
        (("motor", "peak_torque_Nm"), KeyError, "missing key 'motor.peak_torque_Nm'"),
        (("path",), KeyError, "missing key 'path'"),
        (("motor", "peak_torque"), 3.0, "unknown key 'motor.peak_torque'"),
        (("colour",), "red", "unknown key 'colour'"),
        (("motor", "peak_torque_Nm"), 0.0, "motor.peak_torque_Nm=0.0 N m is outside (0, "),
        (("motor", "max_speed_rad_s"), -1.0, "motor.max_speed_rad_s=-1.0 rad/s is outside"),
        (("motor", "rms_torque_Nm"), 50.0, "at most the peak torque"),
        (("motor", "peak_torque_Nm"), "lots", "must be a finite number [N m]"),
        (("motor", "peak_torque_Nm"), True, "must be a finite number [N m]"),
        (("path", "waypoints_m"), [[0, 0, 305]], "holds 305 m, outside [-10, 10]"),
        (("path", "waypoints_m"), [[0, 0, 0.3]], "need at least 2"),
        (("path", "waypoints_m"), [[0, 0]], "list of 3-vectors"),
        (("path", "orientations_deg"), [[0, 0, 0]], "1 rows for 4 waypoints"),
        (("path", "orientations_deg"), [[0, 0, 270]] * 4, "outside [-180, 180]"),
        (("path", "blend_m"), -0.01, "path.blend_m=-0.01 m is outside [0, 10]"),
        (("path", "back"), "yes", "path.back='yes' must be true or false"),
        (("payload", "mass_kg"), 2000.0, "payload.mass_kg=2000.0 kg is outside [0, 1000]"),
        (("payload", "inertia_kg_m2"), [1.0, 1.0, 3.0], "triangle inequality"),
        (("payload", "inertia_kg_m2"), [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]], "not symmetric"),
        (("gravity_m_s2",), [0, 0, 981], "outside [-100, 100]"),
        (("name",), 3, "name=3 must be text"),
    ],
)
def test_bad_task_is_one_line_naming_the_fault(where, value, words):
    with pytest.raises(ModelFileError) as err:
        task_from_dict(_with(where, value), source="t.yaml")
    message = str(err.value)
    assert words in message and message.startswith("t.yaml: ")
    assert "\n" not in message


@pytest.mark.parametrize("text", ["path: [unclosed", "motor: {a: 1", "\t- x"])
def test_malformed_yaml_is_one_line(text):
    with pytest.raises(ModelFileError, match="not valid YAML") as err:
        parse_task(text, source="t.yaml")
    assert "\n" not in str(err.value)


def test_yaml_is_data_not_code():
    text = "!!python/object/apply:os.system ['echo owned']"
    with pytest.raises(ModelFileError, match="not valid YAML"):
        parse_task(text)


def test_unreadable_file(tmp_path):
    with pytest.raises(ModelFileError, match="cannot read task file"):
        load_task(tmp_path / "missing.yaml")
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(ModelFileError, match="not a UTF-8 YAML file"):
        load_task(bad)
    top = tmp_path / "list.yaml"
    top.write_text("- 1\n- 2\n")
    with pytest.raises(ModelFileError, match="top level must be a mapping"):
        load_task(top)


def test_shipped_tasks_load_by_name_and_by_path():
    assert shipped_tasks() == ("paper_cube", "standard")
    for name in shipped_tasks():
        assert load_task(name) == load_task(TASKS / f"{name}.yaml")
        # the clone's old place, tools/tasks/, is the same files (a link, not a copy)
        assert (ROOT / "tools" / "tasks" / f"{name}.yaml").resolve() == task_file(name)


def test_a_path_is_a_path(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    mine = tmp_path / "mine"  # a bare word that names a file here, not a shipped task
    mine.write_text(STANDARD.read_text(encoding="utf-8").replace("name: standard", "name: mine"))
    assert load_task("mine").name.startswith("mine")
    (tmp_path / "standard").write_text("not a task")  # a shipped name means the same anywhere
    assert load_task("standard") == load_task(STANDARD)


@pytest.mark.parametrize("given", ["standrad", "tools/tasks/standard.yaml", "none.yaml"])
def test_a_missing_task_names_the_shipped_ones(tmp_path, monkeypatch, given):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ModelFileError, match="cannot read task file") as err:
        load_task(given)
    assert f"{given!r}" in str(err.value) and "paper_cube, standard" in str(err.value)
