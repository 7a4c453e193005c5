"""`hexa-pin verify --from RUN [--rank K]`: the checks on the designs an optimisation gives."""

from __future__ import annotations

import json

import pytest
from safety_util import one_line_error

from hexa_pin.cli import main
from hexa_pin.optim.results import load_pareto


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A small real run whose front has a few designs (3 with this seed)."""
    out = tmp_path_factory.mktemp("front") / "run"
    assert main(["optimize", "--out", str(out), "--evaluations", "600", "--algorithm", "nsga2",
                 "--grid", "2", "--seed", "0", "--quiet"]) == 0
    return out


def test_every_design_of_the_front_is_checked(run, capsys):
    front = load_pareto(run)
    assert len(front) >= 2, "the tiny run's front must have designs to split the poses over"
    poses = 3 * len(front)
    assert main(["verify", "--from", str(run), "--poses", str(poses), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["passed"] and out["designs"] == len(front) and out["poses"] == poses
    assert out["layouts"] == sorted({d.layout for d in front.designs})


def test_fewer_poses_than_designs_still_check_every_design(run, capsys):
    front = load_pareto(run)
    assert main(["verify", "--from", str(run), "--poses", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["designs"] == len(front) and out["poses"] == len(front)


def test_one_rank_is_one_design(run, capsys):
    assert main(["verify", "--from", str(run), "--rank", "1", "--poses", "4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["designs"] == 1


@pytest.mark.parametrize(("extra", "says"), [
    (["--designs", "3"], "drop --designs"),
    (["--rank", "999"], "outside the front"),
    (["--model", "examples/hexa_model.py:Design60"], "--from"),
    (["--family", "delta"], "--from"),
])
def test_what_a_front_cannot_take_is_one_line(run, capsys, extra, says):
    assert main(["verify", "--from", str(run), *extra]) == 2
    assert says in one_line_error(capsys, "verify")


def test_rank_without_a_run_is_one_line(capsys):
    assert main(["verify", "--rank", "1"]) == 2
    assert "--rank needs --from RUN" in one_line_error(capsys, "verify")
