"""The xacro model from xacro's own command line: it refuses what `Design` refuses."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from hexa_pin.errors import InvalidDesignError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.model.urdf import xacro_path
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

_BESIDE = Path(sys.executable).parent / "xacro"  # the console script of this environment
XACRO = str(_BESIDE) if _BESIDE.is_file() else shutil.which("xacro")

#: (xacro argument, value, the same value as Design's keyword) refused by both.
REFUSED = [
    ("l1", "-0.25", {"l1": -0.25}),
    ("l2", "0", {"l2": 0.0}),
    ("r_B", "200", {"r_B": 200.0}),
    ("r_B", "0.05", {"r_B": 0.05}),  # no theta_B: the platform's half chord exceeds r_B
    ("theta_P", "0", {"theta_P": 0.0}),
    ("theta_P", "120.5", {"theta_P": 120.5}),
    ("theta_P", "nan", {"theta_P": float("nan")}),
    ("density", "0", {"density": 0.0}),
    ("link_radius", "0.2", {"link_radius": 0.2}),  # thicker than half the arm
    ("plate_thickness", "-0.01", {"plate_thickness": -0.01}),
    ("layout", "diagonal", {"layout": "diagonal"}),
]


def _xacro(*args: str) -> subprocess.CompletedProcess[str]:
    assert XACRO is not None, "the xacro package's console script is not installed"
    return subprocess.run([XACRO, str(xacro_path()), *args], capture_output=True, text=True,
                          timeout=60, check=False)


def _design(values: dict) -> Design:
    gamma = dict(zip(("r_B", "r_P", "theta_P", "l1", "l2"), PAPER_DESIGN_60, strict=True))
    physical = {k: values.pop(k) for k in ("density", "link_radius", "plate_thickness")
                if k in values}
    layout = values.pop("layout", "radial")
    gamma.update(values)
    return Design.from_gamma(list(gamma.values()), layout=layout, **physical)


@pytest.mark.parametrize(("name", "value", "design"), REFUSED, ids=[f"{n}={v}" for n, v, _ in
                                                                   REFUSED])
def test_xacro_refuses_what_design_refuses(name: str, value: str, design: dict) -> None:
    with pytest.raises(InvalidDesignError):
        _design(dict(design))
    run = _xacro(f"{name}:={value}")
    assert run.returncode != 0 and "<robot" not in run.stdout
    assert f"{name}=" in run.stderr.splitlines()[0], run.stderr


def test_xacro_refuses_an_unknown_argument() -> None:
    run = _xacro("gamma:=0.2,0.15,120,0.25,0.42")
    assert run.returncode != 0 and "<robot" not in run.stdout
    first = run.stderr.splitlines()[0]
    assert "unknown argument(s) gamma" in first and "theta_P" in first, first


@pytest.mark.parametrize("args", [["mount:=wall"], ["part:=arms"]])
def test_xacro_refuses_an_unknown_mount_or_part(args: list[str]) -> None:
    run = _xacro(*args)
    assert run.returncode != 0 and args[0].split(":=")[0] in run.stderr


def test_xacro_accepts_the_edges_design_accepts() -> None:
    _design({"theta_P": 120.0, "l1": 1e-4 * 3, "link_radius": 1e-4})
    run = _xacro("theta_P:=120", "l1:=0.0003", "link_radius:=0.0001", "mount:=floor",
                 "part:=legs")
    assert run.returncode == 0, run.stderr
    assert "<robot" in run.stdout and "platform_joint" not in run.stdout


def test_hexa_pins_own_render_refuses_an_unknown_argument_too() -> None:
    from hexa_pin.errors import ModelFileError
    from hexa_pin.families.hexa.model.urdf import render_xacro

    with pytest.raises(ModelFileError, match="unknown argument"):
        render_xacro(xacro_path(), {"gamma": "0.2"})


def test_the_xacros_bounds_are_designs() -> None:
    """The xacro's ranges are typed out (xacro cannot import them): held equal here."""
    import re

    from hexa_pin.families.hexa import design as d

    text = xacro_path().read_text(encoding="utf-8")
    ranges = {m[0]: (float(m[1]), float(m[2])) for m in re.findall(
        r'<xacro:in_range name="(\w+)" value="[^"]*" lo="([^"]+)" hi="([^"]+)"', text)}
    lengths = ("r_B", "r_P", "l1", "l2", "link_radius", "plate_thickness")
    assert {n: ranges[n] for n in lengths} == dict.fromkeys(lengths, (d.MIN_LENGTH,
                                                                      d.MAX_LENGTH))
    assert ranges["density"] == (d.MIN_DENSITY, d.MAX_DENSITY)
    assert f"&lt;= {d.THETA_P_MAX_DEG:g} + 1e-9" in text  # Design's rounding allowance too
