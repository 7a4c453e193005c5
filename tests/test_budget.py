"""One memory budget (hexa_pin.io.budget), checked before anything is allocated: each request of
issue 31 that grew to gigabytes is run in a real process under a memory ulimit and must be
refused in one line (exit 2) naming the budget and what to change."""

from __future__ import annotations

import resource
import subprocess
import sys

import numpy as np
import pytest
from safety_util import memory_capped

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.io.budget import MEMORY_BUDGET_BYTES, check_memory

#: Address space a refused command may use [bytes]: the interpreter with numpy, scipy, numba
#: and the compiled kernel maps ~1.5 GiB (virtual, most never touched); a refusal allocates
#: nothing more, while the requests below asked for 24 to 466 GiB.
ULIMIT_BYTES = 3 * 2**30
#: Seconds a refusal may take in a fresh process (imports, the kernel from its cache).
REFUSAL_TIMEOUT_S = 120


def limited(args: list[str]) -> subprocess.CompletedProcess[str]:
    """`python -m hexa_pin.cli ARGS` under RLIMIT_AS = ULIMIT_BYTES."""

    def cap() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (ULIMIT_BYTES, ULIMIT_BYTES))

    return subprocess.run([sys.executable, "-m", "hexa_pin.cli", *args], preexec_fn=cap,
                          capture_output=True, text=True, timeout=REFUSAL_TIMEOUT_S)


def assert_budget_refusal(proc: subprocess.CompletedProcess[str], command: str,
                          fix: str) -> str:
    err = proc.stderr.strip()
    assert proc.returncode == 2, err[-2000:]
    assert err.count("\n") == 0 and err.startswith(f"hexa-pin {command}: error:"), err[-2000:]
    assert "memory budget of 4 GiB" in err and fix in err, err
    return err


def test_the_budget_is_one_named_number():
    assert MEMORY_BUDGET_BYTES == 4 * 2**30
    check_memory(MEMORY_BUDGET_BYTES, "x", "y")
    for over in (MEMORY_BUDGET_BYTES + 1, float("inf"), float("nan")):
        with pytest.raises(InvalidInputError, match=r"memory budget of 4 GiB .*; use less"):
            check_memory(over, "a request", "use less")


@pytest.mark.parametrize("steps", ["600", "5000"])
def test_workspace_with_no_usable_set_keeps_the_budget(steps):
    """Issue 31 item 1: design 60 under the default all-pairs check has no usable set, and
    that path's scan of the design's box skipped the cap (24 GB at 600, a 64 GiB traceback
    at 5000)."""
    proc = limited(["workspace", "--steps", steps])
    err = assert_budget_refusal(proc, "workspace", "--steps <=")
    assert f"steps {steps}: the scan" in err


def test_workspace_resolution_is_checked_against_the_budget():
    proc = limited(["workspace", "--interference", "paper", "--layout", "tangential",
                    "--resolution", "1e-4"])
    assert_budget_refusal(proc, "workspace", "--resolution >=")


def test_workspace_volume_api_refuses_before_allocating():
    """`hp.workspace_volume(d, steps=10**6)` was a bare MemoryError."""
    from hexa_pin.families.hexa.design import Design
    from hexa_pin.volume import workspace_volume

    d = Design.from_gamma(PAPER_DESIGN_60)
    with memory_capped(), pytest.raises(InvalidInputError, match="memory budget"):
        workspace_volume(d, steps=10**6)
    with memory_capped(), pytest.raises(InvalidInputError, match="memory budget"):
        workspace_volume(d, resolution=1e-300)


def test_a_path_of_250k_waypoints_is_refused_before_it_is_built(tmp_path):
    """250 000 waypoints asked for a 466 GiB allocation when the path was built."""
    from hexa_pin.cycle.path import BlendedPath

    points = np.column_stack([np.linspace(0, 0.3, 250_000), np.zeros(250_000),
                              np.full(250_000, 0.3)])
    with memory_capped(), pytest.raises(InvalidInputError, match="waypoints"):
        BlendedPath.build(points, np.zeros_like(points), 1e-7)


def test_cycle_grid_is_an_integer_within_its_cap():
    from hexa_pin.cycle.task import load_task
    from hexa_pin.cycle.timing import MAX_GRID, cycle_time
    from hexa_pin.families.hexa.design import Design

    task = load_task("tools/tasks/paper_cube.yaml")
    d = Design.from_gamma(PAPER_DESIGN_60)
    for grid in (2.5, "100", True, MAX_GRID + 1, 10**12):
        with memory_capped(), pytest.raises(InvalidInputError, match="grid"):
            cycle_time(d, task, grid=grid)  # type: ignore[arg-type]


@pytest.mark.parametrize("args", [["--grid", "100000"], ["--grid", "3000000"],
                                  ["--tilt", "5", "--tilt-steps", "100000"]])
def test_indices_grid_and_tilt_steps_are_refused_under_the_ulimit(args):
    """3 000 000 points per axis are 2.7e19 poses: numpy's int64 product wrapped around
    below the cap, and the grid was built."""
    proc = limited(["indices", *args])
    err = proc.stderr.strip()
    assert proc.returncode == 2 and err.count("\n") == 0, err[-2000:]
    assert "over the cap of 268435" in err and "half of hexa_pin.io.budget's" in err, err


def test_a_task_file_of_millions_of_waypoints_is_refused_fast(tmp_path):
    """A 55 MB task of 2.5 M waypoints ran 17 minutes at 5.8 GB and ignored Ctrl-C."""
    task = tmp_path / "big.yaml"
    rows = "\n".join("  - [0.0, 0.0, 0.3]" for _ in range(2_500_000))
    task.write_text(f"path:\n  blend_m: 0.0\n  waypoints_m:\n{rows}\nmotor:\n"
                    "  peak_torque_Nm: 38\n  max_speed_rad_s: 31.4\n")
    proc = limited(["cycle", "--task", str(task)])
    err = proc.stderr.strip()
    assert proc.returncode == 2 and err.count("\n") == 0, err[-2000:]
    assert "over the cap of 1 MiB" in err


@pytest.mark.parametrize("params", [{"n_scouts": 10**12, "n_sites": 1}, {"pop_size": 10**9},
                                    {"pop_size": 2.5}])
def test_a_run_configuration_of_a_huge_population_is_refused(params):
    """A run.json's algorithm parameters size the algorithm's arrays."""
    from hexa_pin.optim.config import RunConfig

    algorithm = "bees" if "n_scouts" in params else "nsga2"
    with memory_capped(), pytest.raises(InvalidInputError, match="must be an integer in"):
        RunConfig(algorithm=algorithm, algorithm_params=params)


def test_nsga3_reference_directions_are_capped():
    from hexa_pin.optim.config import RunConfig

    with memory_capped(), pytest.raises(InvalidInputError, match="reference directions"):
        RunConfig(algorithm="nsga3", algorithm_params={"n_partitions": 5000},
                  objectives=("eta_J", "eta_M", "volume"))


def test_the_steps_hint_is_the_largest_that_fits():
    # the hint must name a value that is accepted, and the next one must be refused
    import re

    from hexa_pin.volume.volumes import _check_budget

    lower, upper = np.array([-0.4, -0.4, 0.0]), np.array([0.4, 0.4, 0.6])
    with pytest.raises(InvalidInputError, match=r"--steps <= (\d+)") as info:
        _check_budget(lower, upper, None, 600, 1, True)
    most = int(re.search(r"--steps <= (\d+)", str(info.value)).group(1))
    _check_budget(lower, upper, None, most, 1, True)
    with pytest.raises(InvalidInputError, match=f"--steps <= {most}"):
        _check_budget(lower, upper, None, most + 1, 1, True)
