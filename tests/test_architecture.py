"""The package's shape, read from the source: the math imports no engine or viewer, no import
cycle, no module over 400 lines (but the kernel's, which says why), no function over 100."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "hexa_pin"
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 100
#: numba's on-disk cache keys on the kernel's own file, so its helpers share that file.
LONG_MODULE_EXCEPTION = "hexa_pin.kernel.kernel"

MATH_MODULES = (
    "hexa_pin.families.hexa.paper",
    "hexa_pin.families.hexa.design",
    "hexa_pin.families.hexa.geometry",
    "hexa_pin.families.hexa.kinematics",
    "hexa_pin.families.hexa.mass_matrix",
    "hexa_pin.families.hexa.constraints",
    "hexa_pin.families.hexa.workspace",
    "hexa_pin.indices",
    "hexa_pin.kernel.kernel",
)
BLOCKED = ("pinocchio", "meshcat", "mujoco", "matplotlib", "yourdfpy", "xacro")


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def imported_modules(name: str, path: Path) -> set[str]:
    """Package modules that `name` imports, at any depth of its code (lazy imports count)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*up, base] if base else up)
            found |= {f"{base}.{a.name}" for a in node.names} | {base}
    return {m for m in found if m in MODULES and m != name}


def find_cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """A cycle of imports between modules, if any (package __init__ files re-export their
    own modules and are left out: importing a package's module imports its __init__ first)."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(edges[node]):
            if state.get(nxt) == 1:
                return [*stack[stack.index(nxt):], nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        stack.pop()
        state[node] = 2
        return None

    for start in sorted(edges):
        if start not in state and (found := visit(start)):
            return found
    return None


def test_no_import_cycle():
    inits = {m for m, p in MODULES.items() if p.name == "__init__.py"}
    edges = {m: imported_modules(m, p) - inits for m, p in MODULES.items() if m not in inits}
    assert find_cycle(edges) is None, " -> ".join(find_cycle(edges) or [])


def test_cycle_finder_finds_a_cycle():
    # the test above is only as good as the finder: show it sees a cycle and a clean graph
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_modules_are_short():
    long = {m: len(p.read_text(encoding="utf-8").splitlines()) for m, p in MODULES.items()}
    over = {m: n for m, n in long.items() if n > MAX_MODULE_LINES and m != LONG_MODULE_EXCEPTION}
    assert not over, over
    doc = ast.get_docstring(ast.parse(MODULES[LONG_MODULE_EXCEPTION].read_text())) or ""
    assert "numba" in doc and "cache" in doc, "the kernel's docstring must say why it is long"


def test_functions_fit_on_a_screen():
    sources = [*PACKAGE.rglob("*.py"), *(ROOT / "tools").rglob("*.py")]
    over = []
    for path in sources:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                lines = (node.end_lineno or node.lineno) - node.lineno + 1
                if lines > MAX_FUNCTION_LINES:
                    over.append(f"{path.relative_to(ROOT)}:{node.name} {lines} lines")
    assert not over, over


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
