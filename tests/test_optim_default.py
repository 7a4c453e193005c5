"""`optimize` with no algorithm option takes the best front measured for the budget; the
paper's Table 1 stays one flag away (`--preset paper`), and `reproduce` keeps it."""

from __future__ import annotations

import pytest

from hexa_pin.cli import build_parser
from hexa_pin.commands.optimize import _config
from hexa_pin.optim.bees import TUNED_PARAMS
from hexa_pin.optim.config import TUNED_BEES_UP_TO, RunConfig


def _run_config(*argv: str) -> RunConfig:
    return _config(build_parser().parse_args(["optimize", "--out", "x", *argv]))


@pytest.mark.parametrize(
    ("argv", "algorithm", "params"),
    [
        (["--evaluations", "4000"], "bees", dict(TUNED_PARAMS)),
        (["--evaluations", str(TUNED_BEES_UP_TO)], "bees", dict(TUNED_PARAMS)),
        (["--evaluations", str(TUNED_BEES_UP_TO + 1)], "nsga2", {"pop_size": 100}),
        ([], "nsga2", {"pop_size": 100}),  # the default budget, 50 000
        (["--evaluations", "4000", "--preset", "paper"], "bees", {}),
        (["--preset", "tuned"], "bees", dict(TUNED_PARAMS)),
        (["--algorithm", "bees"], "bees", {}),
        (["--algorithm", "nsga2", "--evaluations", "4000"], "nsga2", {}),
        (["--evaluations", "4000", "--shrink", "0.9"], "bees", {"shrink": 0.9}),
    ],
)
def test_the_algorithm_each_choice_gives(argv, algorithm, params):
    config = _run_config(*argv)
    assert config.algorithm == algorithm
    assert dict(config.algorithm_params) == params


def test_reproduce_keeps_the_papers_table_1():
    from hexa_pin.report.reproduce import DEFAULT, FULL

    for preset in (DEFAULT, FULL):  # (QUICK, for tests, is a tiny swarm)
        config = RunConfig(algorithm_params=dict(preset.algorithm_params))
        assert config.algorithm == "bees" and dict(config.algorithm_params) == {}
