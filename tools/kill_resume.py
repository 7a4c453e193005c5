"""kill -9 at random moments, then `--resume`: the front and history must be byte-identical.

For each algorithm and number of workers: one uninterrupted `hexa-pin optimize` run in this
process (the reference), then `--trials` times a run in its own process killed with SIGKILL
at a random moment (uniform over the reference's iterations' wall time, counted from its
first checkpoint; seeded), resumed with `hexa-pin optimize --resume`, and its pareto.csv
and history.csv compared with the reference's byte for byte. A trial whose run had finished
before the kill is drawn again at half the delay. Prints one row per trial; exit 1 if any
resumed run differs.

    python tools/kill_resume.py --trials 5 --algorithms bees,nsga2 --workers 1,2
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from hexa_pin.cli import main as hexa_pin
from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import positive_int, seed_int

#: Seconds a run's process may take to write its first checkpoint (imports, the kernel's
#: cache, spawning workers) on a loaded machine.
START_TIMEOUT_S = 300.0
#: Times a trial is drawn again when the run finished before it was killed.
LATE_RETRIES = 4
RESULTS = ("pareto.csv", "history.csv")


@dataclass(frozen=True)
class Trial:
    algorithm: str
    workers: int
    delay_s: float  # after the first checkpoint
    iterations_at_kill: int
    identical: bool


def run_args(algorithm: str, evaluations: int, grid: int) -> list[str]:
    preset = ["--preset", "tuned"] if algorithm == "bees" else []  # many short iterations
    return ["optimize", "--algorithm", algorithm, *preset, "--evaluations", str(evaluations),
            "--grid", str(grid), "--quiet"]


def quietly(argv: list[str]) -> int:
    """`hexa-pin ARGV` in this process, its summary line kept off this tool's table."""
    with contextlib.redirect_stdout(io.StringIO()):
        return hexa_pin(argv)


def reference(folder: Path, args: list[str], workers: int) -> tuple[list[bytes], float]:
    """The uninterrupted run's files, and the wall time of its iterations [s]."""
    assert quietly([*args, "--workers", str(workers), "--out", str(folder)]) == 0
    wall = float(json.loads((folder / "run.json").read_text())["wall_time_s"])
    return [(folder / name).read_bytes() for name in RESULTS], wall


def killed_run(folder: Path, args: list[str], workers: int, delay: float) -> int | None:
    """Start the run in its own process, kill it `delay` s after its first checkpoint; the
    iterations it had checkpointed, or None if it had finished first."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    cmd = [sys.executable, "-m", "hexa_pin.cli", *args, "--workers", str(workers),
           "--out", str(folder)]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + START_TIMEOUT_S
        while not (folder / "checkpoint.npz").exists():
            if proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"{' '.join(cmd)} wrote no checkpoint")
            time.sleep(0.002)
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # any worker it left
        except ProcessLookupError:
            pass
    if json.loads((folder / "run.json").read_text())["status"] == "finished":
        return None
    rows = (folder / "history.csv").read_text().splitlines() if (
        folder / "history.csv").exists() else ["header"]
    return len(rows) - 1


def run_trials(algorithms: list[str], workers: list[int], trials: int, seed: int,
               evaluations: int, grid: int, root: Path) -> list[Trial]:
    rng = random.Random(seed)
    out: list[Trial] = []
    for algorithm in algorithms:
        args = run_args(algorithm, evaluations, grid)
        for n in workers:
            ref, wall = reference(root / f"{algorithm}-{n}-whole", args, n)
            for k in range(trials):
                delay = rng.uniform(0.0, wall)
                for attempt in range(LATE_RETRIES + 1):
                    folder = root / f"{algorithm}-{n}-cut{k}-{attempt}"
                    done = killed_run(folder, args, n, delay)
                    if done is not None:
                        break
                    delay /= 2.0
                else:
                    raise RuntimeError(f"{algorithm}: every run finished before its kill")
                assert quietly(["optimize", "--resume", str(folder), "--quiet",
                                "--workers", str(n)]) == 0
                same = [(folder / name).read_bytes() for name in RESULTS] == ref
                out.append(Trial(algorithm, n, delay, done, same))
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--trials", type=positive_int, default=5,
                   help="killed runs per algorithm and number of workers (default 5)")
    p.add_argument("--algorithms", default="bees,nsga2",
                   help="comma-separated: bees (its tuned preset), nsga2 (default both)")
    p.add_argument("--workers", default="1,2",
                   help="comma-separated numbers of evaluation processes (default 1,2)")
    p.add_argument("--evaluations", type=positive_int, default=12000,
                   help="budget of each run (default 12000)")
    p.add_argument("--grid", type=positive_int, default=3,
                   help="workspace grid points per axis (default 3)")
    p.add_argument("--seed", type=seed_int, default=0, help="seed of the kill moments (default 0)")
    args = p.parse_args(argv)
    algorithms = args.algorithms.split(",")
    if not set(algorithms) <= {"bees", "nsga2"}:
        p.error(f"--algorithms {args.algorithms!r}: give bees and/or nsga2")
    try:
        workers = [int(w) for w in args.workers.split(",")]
    except ValueError:
        p.error(f"--workers {args.workers!r}: give comma-separated integers")
    with tempfile.TemporaryDirectory(prefix="kill-resume-") as tmp:
        found = run_trials(algorithms, workers, args.trials, args.seed, args.evaluations,
                           args.grid, Path(tmp))
    print(f"{'algorithm':10} {'workers':>7} {'kill after [s]':>15} {'iterations':>10}  identical")
    for t in found:
        print(f"{t.algorithm:10} {t.workers:7d} {t.delay_s:15.3f} {t.iterations_at_kill:10d}  "
              f"{'yes' if t.identical else 'NO'}")
    same = sum(t.identical for t in found)
    print(f"{same} of {len(found)} resumed runs byte-identical to the uninterrupted one")
    return 0 if same == len(found) else 1


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
