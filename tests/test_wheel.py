"""A built wheel is the whole product: installed outside the repository, its commands run
from an empty folder with the shipped tasks by name, the xacro model and the explorer's page.

The wheel is installed into a fresh venv (no system site-packages) with `--no-deps`, its
dependencies taken from the test's own environment through a .pth file rather than
installed again: a full install took 2 min 34 s here, from the pip cache, where this whole
test takes about a minute (most of it numba compiling the kernel for the fresh install, in
the first command that scores). What is tested is the wheel's own files; the repository is
on no path the commands see.
"""

from __future__ import annotations

import os
import shutil
import site
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: A design feasible under the defaults (README's workspace and cycle examples).
GAMMA = "--gamma=0.2999,0.1499,112.34,0.1526,0.3832"

pytestmark = pytest.mark.slow
#: Each step's wall time [s], printed at the end (`pytest -s` shows where the time goes).
TIMES: dict[str, float] = {}


def _run(args: list[str], cwd: Path, env: dict[str, str]) -> str:
    t0 = time.perf_counter()
    done = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    key = " ".join([Path(args[0]).name, *(a for a in args[1:2] if not a.startswith("-"))])
    TIMES[key] = TIMES.get(key, 0.0) + time.perf_counter() - t0
    assert done.returncode == 0, f"{args}: {done.stderr[-2000:]}"
    return done.stdout


def _build_wheel(tmp: Path) -> Path:
    """The wheel of a copy of the sources (the build writes build/ beside them)."""
    src = tmp / "src"
    for part in ("hexa_pin", "models"):
        shutil.copytree(ROOT / part, src / part, symlinks=True,
                        ignore=shutil.ignore_patterns("__pycache__"))
    for part in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / part, src / part)
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp / "dist"),
          str(src)], tmp, dict(os.environ))
    (wheel,) = (tmp / "dist").glob("hexa_pin-*.whl")
    return wheel


def _venv_with(wheel: Path, tmp: Path) -> dict[str, str]:
    """A fresh venv holding the wheel; the environment that runs its commands."""
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    _run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "-q",
          str(wheel)], tmp, dict(os.environ))
    purelib = _run([str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                   tmp, dict(os.environ)).strip()
    lines = list(site.getsitepackages())  # the dependencies, and their own .pth hooks
    for here in site.getsitepackages():
        for pth in sorted(Path(here).glob("*.pth")):
            if not pth.name.startswith("__editable__"):  # the repository's hexa_pin: not it
                lines += pth.read_text(encoding="utf-8").splitlines()
    (Path(purelib) / "zz_test_deps.pth").write_text("\n".join(lines) + "\n", encoding="utf-8")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["MPLBACKEND"] = "Agg"
    return env


def test_wheel_installed_elsewhere_runs_every_command(tmp_path):
    wheel = _build_wheel(tmp_path)
    names = zipfile.ZipFile(wheel).namelist()
    for data in ("hexa_pin/data/tasks/standard.yaml", "hexa_pin/data/tasks/paper_cube.yaml",
                 "hexa_pin/data/hexa.urdf.xacro", "hexa_pin/data/explorer.html"):
        assert data in names, data
    # the models are in the wheel as files, not as the links the source tree holds
    for model in sorted((ROOT / "models").glob("*.urdf.xacro")):
        assert zipfile.ZipFile(wheel).read(f"hexa_pin/data/{model.name}") == model.read_bytes()
    env = _venv_with(wheel, tmp_path)
    empty = tmp_path / "empty"
    empty.mkdir()
    where = _run(["python", "-c", "import hexa_pin; print(hexa_pin.__file__)"], empty, env)
    assert Path(where.strip()).is_relative_to(tmp_path / "venv"), where

    assert "picks/min" in _run(["hexa-pin", "cycle", GAMMA, "--task", "standard", "--grid",
                                "20"], empty, env)
    room = _run(["hexa-pin", "workspace", GAMMA, "--steps", "16"], empty, env)
    assert "usable" in room and "usable     0 m^3" not in room, room
    _run(["hexa-pin", "export-urdf", GAMMA, "--package", "pkg"], empty, env)
    assert (empty / "pkg" / "urdf" / "hexa.urdf").is_file()
    _run(["hexa-pin", "optimize", "--objectives", "eta_J,cycle_time", "--task", "paper_cube",
          "--evaluations", "300", "--grid", "2", "--interference", "paper", "--quiet", "--out",
          "run"], empty, env)
    _run(["hexa-pin", "explore", "run", "--html", "front.html"], empty, env)
    assert (empty / "front.html").stat().st_size > 0
    # one layout-mode and set of pairs (the model is still verified in all four)
    _run(["hexa-pin", "reproduce", "--quick", "--quiet", "--layout", "tangential", "--mode",
          "minus", "--interference", "paper", "--out", "report"], empty, env)
    assert (empty / "report" / "REPORT.md").is_file()
    print("wheel test, wall time per step [s]:",
          ", ".join(f"{k}: {v:.1f}" for k, v in TIMES.items()))
