"""`hexa_pin.optim.bees`: the Bees Algorithm on the analytic stub, against NSGA-II as well."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import stub_problem
from optim_stub import evaluate, true_front
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.optim import BeesAlgorithm, HexaProblem
from hexa_pin.optim.archive import nondominated

SMALL = {"n_scouts": 30, "n_sites": 10, "n_recruits": 8}  # 110 evaluations per iteration
BUDGET = 2000

#: The Bees Algorithm must reach this share of the stub's true-front hypervolume within
#: BUDGET evaluations. Measured over seeds 0-4 and both selections: 0.77-0.89; uniform random
#: sampling of the same budget: 0.54-0.70. So a broken neighbourhood search fails this.
HV_SHARE = 0.72
#: rec - x re-subtracts x from a draw within x ± ngh: rounding of ulp(x), up to 1.4e-14 for
#: θ_P near 120°.
NEIGHBOURHOOD_ROUNDING = 1e-12


def run(alg: object, seed: int, problem: HexaProblem | None = None) -> object:
    return minimize(problem or stub_problem(), alg, ("n_eval", BUDGET), seed=seed)


@pytest.mark.parametrize(
    "kw",
    [{"n_sites": 200}, {"selection": "best"}, {"shrink": 0.0}, {"stlim": 0}, {"ngh": (0.1,)}],
)
def test_bad_parameters(kw: dict) -> None:
    with pytest.raises(InvalidInputError):
        alg = BeesAlgorithm(**kw)
        alg.setup(stub_problem(), seed=1)


@pytest.mark.parametrize(
    "make",
    [lambda: BeesAlgorithm(**SMALL), lambda: NSGA2(pop_size=40)],
    ids=["bees", "nsga2"],
)
def test_same_seed_same_front(make: object) -> None:
    a, b, c = run(make(), 3), run(make(), 3), run(make(), 4)  # type: ignore[operator]
    np.testing.assert_array_equal(a.F, b.F)
    np.testing.assert_array_equal(a.X, b.X)
    assert a.F.shape != c.F.shape or not np.array_equal(a.F, c.F)


@pytest.mark.parametrize(
    "extra",
    [
        {"selection": "random_nd"},
        {"selection": "dominance", "shrink": 0.8, "stlim": 5},
        {"sites_from_archive": True, "clip": True, "shrink": 0.8, "stlim": 5},
    ],
    ids=["table1-like", "dominance-shrink", "tuned-like"],
)
def test_bees_archive_feasible_nondominated_and_close(extra: dict) -> None:
    res = run(BeesAlgorithm(**extra, **SMALL), 1)
    alg = res.algorithm
    assert alg.evaluator.n_eval >= BUDGET
    assert np.all(res.CV <= 0.0)
    assert len(nondominated(res.F)) == len(res.F)
    ref = evaluate(res.X)
    np.testing.assert_array_equal(-res.F[:, 0], ref.eta_J)
    pf = true_front()
    hv = HV(ref_point=np.zeros(2))
    assert hv(res.F) >= HV_SHARE * hv(pf)


def test_recruits_stay_in_their_neighbourhoods() -> None:
    alg = BeesAlgorithm(**SMALL)
    alg.setup(stub_problem(), termination=("n_eval", 10**6), seed=2)
    alg.next()  # initial scouts
    recruits = alg.infill()
    sites = alg._sites
    x = sites.get("X")
    rec = recruits.get("X")[: SMALL["n_sites"] * SMALL["n_recruits"]].reshape(
        SMALL["n_sites"], SMALL["n_recruits"], 5
    )
    assert np.all(np.abs(rec - x[:, None, :]) <= np.asarray(alg.ngh) + NEIGHBOURHOOD_ROUNDING)
    assert np.all((rec >= PAPER_LOWER) & (rec <= PAPER_UPPER))
    assert len(recruits) == SMALL["n_sites"] * SMALL["n_recruits"] + 20


def test_clip_reaches_the_bounds_and_cut_does_not() -> None:
    for clip in (False, True):
        alg = BeesAlgorithm(clip=clip, ngh=(0.2, 0.2, 200.0, 0.2, 0.2), **SMALL)
        alg.setup(stub_problem(), termination=("n_eval", 10**6), seed=2)
        alg.next()
        rec = alg.infill().get("X")
        on_bound = np.isin(rec, PAPER_LOWER) | np.isin(rec, PAPER_UPPER)
        assert on_bound.any() == clip


def test_tuned_same_seed_same_front() -> None:
    make = lambda: BeesAlgorithm(sites_from_archive=True, clip=True, shrink=0.8, stlim=3, **SMALL)  # noqa: E731
    a, b = run(make(), 7), run(make(), 7)
    np.testing.assert_array_equal(a.X, b.X)
