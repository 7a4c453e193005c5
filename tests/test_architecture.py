"""The math does not depend on Pinocchio, viewers or simulators (STYLE.md, habit 1)."""

import subprocess
import sys

MATH_MODULES = (
    "hexa_pin.design",
    "hexa_pin.geometry",
    "hexa_pin.kinematics",
    "hexa_pin.dynamics",
    "hexa_pin.constraints",
    "hexa_pin.workspace",
    "hexa_pin.symmetry",
    "hexa_pin.indices",
    "hexa_pin.fast",
)
BLOCKED = ("pinocchio", "meshcat", "mujoco", "matplotlib", "yourdfpy", "xacro")


def test_math_imports_with_heavy_packages_blocked():
    code = (
        "import sys\n"
        f"for name in {BLOCKED!r}: sys.modules[name] = None\n"
        f"import importlib\nfor m in {MATH_MODULES!r}: importlib.import_module(m)\n"
        "import numpy as np\n"
        "from hexa_pin.indices import evaluate_gammas, IndexSettings\n"
        "g = np.array([[0.19, 0.15, 119.99, 0.25, 0.416]])\n"
        "r = evaluate_gammas(g, IndexSettings(grid=2))\n"
        "assert np.isfinite(r.eta_J).all()\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


def test_blocking_is_effective():
    # the check above would pass vacuously if blocking did not work: show that it does
    code = "import sys; sys.modules['pinocchio'] = None; import pinocchio"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode != 0 and "pinocchio" in run.stderr
