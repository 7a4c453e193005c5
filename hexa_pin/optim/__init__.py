"""Optimisation of the Hexa design: the pymoo problem, the Bees Algorithm, runs on disk.

`HexaProblem` and `BeesAlgorithm` follow pymoo's contract, so
`minimize(HexaProblem(), BeesAlgorithm(), ("n_eval", 20000), seed=1)` works and NSGA-II is
a one-word swap. `start_run`/`resume_run` add an output folder, checkpoints and history;
`load_pareto` reads a finished run back.
"""

from hexa_pin.optim.bees import PAPER_NGH, BeesAlgorithm
from hexa_pin.optim.problem import HexaProblem
from hexa_pin.optim.results import ParetoFront, load_pareto
from hexa_pin.optim.run import RunConfig, resume_run, start_run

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
