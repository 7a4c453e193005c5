"""Optimisation of the Hexa design: the pymoo problem, the Bees Algorithm, runs on disk.

`HexaProblem` and `BeesAlgorithm` follow pymoo's contract, so
`minimize(HexaProblem(), BeesAlgorithm(), ("n_eval", 20000), seed=1)` works and NSGA-II is
a one-word swap. `start_run`/`resume_run` add an output folder, checkpoints and history;
`load_pareto` reads a finished run back.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from hexa_pin.optim.bees import PAPER_NGH, BeesAlgorithm
    from hexa_pin.optim.config import RunConfig
    from hexa_pin.optim.problem import HexaProblem
    from hexa_pin.optim.results import ParetoFront, load_pareto
    from hexa_pin.optim.run import resume_run, start_run

# Loaded on first use: pymoo takes 0.3 s to import, and the CLI reads the run files' names
# and defaults from `hexa_pin.optim.config` and `.folder` for every command, `--help` included.
_HOME = {
    "PAPER_NGH": "bees",
    "BeesAlgorithm": "bees",
    "HexaProblem": "problem",
    "ParetoFront": "results",
    "load_pareto": "results",
    "RunConfig": "config",
    "resume_run": "run",
    "start_run": "run",
}
__all__ = [
    "PAPER_NGH",
    "BeesAlgorithm",
    "HexaProblem",
    "ParetoFront",
    "RunConfig",
    "load_pareto",
    "resume_run",
    "start_run",
]


def __getattr__(name: str) -> Any:
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f"{__name__}.{_HOME[name]}"), name)
