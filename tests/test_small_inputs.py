"""Issue 31 item 9: the smaller holes in input checking, each refused in one line (exit 2)
or as an InvalidInputError, before any work; numbers outside their meaningful range never
reach numpy (whose RuntimeWarnings would break the one-line promise)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from safety_util import memory_capped, one_line_error

from hexa_pin.cli import main
from hexa_pin.errors import InvalidInputError, ModelFileError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

TASK = Path("tools/tasks/paper_cube.yaml")
#: Seconds a refused command may take in a fresh process.
TIMEOUT_S = 120


def _warning_free_refusal(args: list[str]) -> str:
    """Run hexa-pin in a process with every warning shown; its stderr, one error line."""
    env = dict(os.environ, PYTHONWARNINGS="always")
    proc = subprocess.run([sys.executable, "-m", "hexa_pin.cli", *args], env=env,
                          capture_output=True, text=True, timeout=TIMEOUT_S)
    err = proc.stderr.strip()
    assert proc.returncode == 2 and err.count("\n") == 0, err[-2000:]
    assert "Warning" not in err, err
    return err


@pytest.mark.slow
@pytest.mark.parametrize("value, words", [
    ("1e308", "resolution 1e+308 m is outside"),
    ("10", "resolution 10 m is outside"),
    ("1e-300", "memory budget"),
    ("nan", "resolution nan m is outside"),
])
def test_workspace_resolution_has_a_meaningful_range(value, words):
    assert words in _warning_free_refusal(["workspace", "--resolution", value])


def test_bounds_that_overflow_are_refused_in_one_line(tmp_path):
    err = _warning_free_refusal(["optimize", "--bounds", "l2=0.1:1e308", "--out",
                                 str(tmp_path / "r"), "--evaluations", "10"])
    assert "bounds of l2=0.1:1e+308 m must lie in (0, 100] m" in err


@pytest.mark.parametrize("option, value", [("--aspect", "1e308,1,1"), ("--aspect", "1e-308,1,1")])
def test_workspace_aspect_is_bounded(capsys, option, value):
    assert main(["workspace", option, value]) == 2
    assert option in one_line_error(capsys, "workspace")


def test_view_rpy_is_bounded(tmp_path, capsys):
    assert main(["view", "--rpy", "1e308,0,0", "--html", str(tmp_path / "v.html")]) == 2
    assert "--rpy" in one_line_error(capsys, "view")


def _no_work(monkeypatch: pytest.MonkeyPatch, module: str, name: str) -> None:
    def refuse(*args: object, **kw: object) -> None:
        raise AssertionError("the work started before the outputs were checked")

    monkeypatch.setattr(f"{module}.{name}", refuse)


def test_cycle_plot_suffix_is_refused_before_the_work(tmp_path, capsys, monkeypatch):
    _no_work(monkeypatch, "hexa_pin.cycle.timing", "cycle_time")
    assert main(["cycle", "--task", str(TASK), "--plot", str(tmp_path / "c.txt")]) == 2
    assert ".png" in one_line_error(capsys, "cycle")


def test_workspace_same_file_twice_is_refused_before_the_work(tmp_path, capsys, monkeypatch):
    _no_work(monkeypatch, "hexa_pin.volume", "workspace_volume")
    for name in ("x.html", "x.png"):  # one name cannot suit both outputs
        x = str(tmp_path / name)
        assert main(["workspace", "--html", x, "--plot", x]) == 2
        assert "name a ." in one_line_error(capsys, "workspace")


@pytest.mark.parametrize("command", [["workspace"], ["view"], ["explore", "."]])
def test_html_outputs_must_be_named_html(tmp_path, capsys, command):
    assert main([*command, "--html", str(tmp_path / "x.png")]) == 2
    assert ".html" in one_line_error(capsys, command[0])


def test_workers_above_the_cores_are_refused(tmp_path, capsys, monkeypatch):
    _no_work(monkeypatch, "hexa_pin.commands.optimize", "start_run")
    cores = os.cpu_count() or 1
    assert main(["optimize", "--workers", str(cores + 1), "--out", str(tmp_path / "r")]) == 2
    err = one_line_error(capsys, "optimize")
    assert f"{cores} core" in err


@pytest.mark.parametrize("kw", [{"mass": "0.5"}, {"mass": True}, {"mass": np.bool_(True)},
                                {"inertia": 1e308 * np.eye(3)}, {"com": (True, 0, 0)}])
def test_payload_refuses_text_booleans_and_unphysical_inertia(kw):
    from hexa_pin.families.hexa.loads import Payload

    with pytest.raises(InvalidInputError):
        Payload(**kw)


def test_inverse_dynamics_refuses_an_overflowing_velocity():
    from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics

    d = Design.from_gamma(PAPER_DESIGN_60)
    x = np.array([[0.0, 0.0, 0.3]])
    with pytest.raises(InvalidInputError, match="velocity"):
        inverse_dynamics(d, x, np.array([[1e308, 0.0, 0.0]]), np.zeros((1, 3)))
    with pytest.raises(InvalidInputError, match="acceleration"):
        inverse_dynamics(d, x, np.zeros((1, 3)), np.array([[0.0, 1e300, 0.0]]))
    tau = inverse_dynamics(d, x, np.array([[1.0, 0.0, 0.0]]), np.zeros((1, 3)))
    assert np.all(np.isfinite(tau))


@pytest.mark.parametrize("steps", [2.5, "48", True])
def test_workspace_volume_steps_must_be_an_integer(steps):
    from hexa_pin.volume import workspace_volume

    with memory_capped(), pytest.raises(InvalidInputError, match="steps"):
        workspace_volume(Design.from_gamma(PAPER_DESIGN_60), steps=steps)  # type: ignore


def test_load_task_refuses_what_is_not_a_path():
    from hexa_pin.cycle.task import load_task

    for bad in (None, 3, ""):
        with pytest.raises(InvalidInputError, match="task path"):
            load_task(bad)  # type: ignore[arg-type]


def test_yaml_floats_in_exponent_form_are_floats():
    from hexa_pin.cycle.task import parse_task

    text = TASK.read_text().replace("blend_m: 0.00375", "blend_m: 3e-3")
    assert "3e-3" in text
    assert parse_task(text).path.blend_m == 0.003


def test_duplicate_yaml_keys_are_refused_naming_the_key():
    from hexa_pin.cycle.task import parse_task

    text = TASK.read_text() + "gravity_m_s2: [0, 0, 9.81]\ngravity_m_s2: [0, 0, -9.81]\n"
    with pytest.raises(ModelFileError, match="duplicate key 'gravity_m_s2'"):
        parse_task(text)


@pytest.mark.parametrize("args, words", [
    (["indices", "--length", "1e308"], "length=1e+308 must be a length in (0, 100] m"),
    (["indices", "--box=-1e308,-1,0.2,1e308,1,0.3"], "corners must lie within [-100, 100] m"),
    (["reproduce", "--workers", "1000", "--out", "never-made"], "core(s) (os.cpu_count())"),
])
def test_other_numbers_beyond_their_range_are_one_line(args, words):
    assert words in _warning_free_refusal(args)
