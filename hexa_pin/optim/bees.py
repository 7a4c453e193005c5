"""The multi-objective Bees Algorithm of the paper (section 6.1, Table 1) as a pymoo algorithm.

`minimize(problem, BeesAlgorithm(), ("n_eval", 20000), seed=1)` runs it; swapping in
`NSGA2()` is the one-word change. All randomness comes from `self.random_state`, the
Generator pymoo seeds in `setup`, so a pickled algorithm resumes exactly.

One iteration: rank the `n` bees, take the best `m` as sites, draw `nsp` recruits uniformly
in each site's neighbourhood (the box `site ± ngh` cut to the bounds), draw `n - m` new
scouts uniformly in the bounds, evaluate all of them in one batch (m·nsp + n - m
evaluations: 2180 with Table 1), replace each site by the chosen member of its
neighbourhood, and add every feasible evaluated design to the global non-dominated archive.
The first iteration evaluates the `n` initial scouts only.

Choices where the paper is open (measured in `tools/compare_optimisers.py`):

- Ranking beyond the first front: NSGA-II's rank and crowding (pymoo's `RankAndCrowding`),
  feasibility first: feasible designs by non-dominated rank then crowding distance,
  infeasible ones after them by total violation.
- "Best of the neighbourhood" (`selection`): the candidate set is the site plus its
  recruits, and its feasibility-first best set (non-dominated feasible members, else the
  least violated). `"random_nd"` takes a random member of that set (the site may stay).
  `"dominance"` takes, among recruits that constraint-dominate the site, the one whose
  dominated box beyond the site (the product of its gains over the site in each objective,
  which is independent of the objectives' scales) is largest, falling back to `"random_nd"`
  when none dominates.
- Stopping rule: a number of evaluations (pymoo's `("n_eval", N)` termination) rather than
  "until the archive holds enough solutions": the archive passes the paper's 120 designs
  early and keeps improving, and a budget is what makes a comparison fair.
- From the Bees Algorithm literature, off by default (Table 1 has neither):
  `shrink` < 1 multiplies a site's neighbourhood by that factor after every iteration in
  which no recruit dominated it; `stlim` abandons a site after that many such iterations
  (its best designs are already in the archive; a new scout takes its place).
- `sites_from_archive` (off by default): the sites are ranked among the bees and the
  archive together, so the local search keeps working along the whole front found so far
  instead of only around the current bees. `TUNED_PARAMS` combines these; the comparison
  tool measures each step against Table 1 and NSGA-II.
- Recruits near a bound (`clip`): by default drawn uniformly in the part of the
  neighbourhood inside the bounds, so a bound is approached but never reached; with
  `clip=True` they are drawn in the whole neighbourhood and clipped onto the bounds, which
  puts some exactly on a bound — where this problem's front lies for r_B and r_P.
- What counts as a site's progress (`stagnation`): `"site"` (default, the single-objective
  rule) — a recruit dominated the site; `"archive"` — one of its recruits entered the
  global archive, i.e. the neighbourhood still adds to the front. Measured with the tuned
  parameters, seeds 1-6, 20 000 evaluations: "archive" lowered the median hypervolume
  (0.9860-0.9874 against 0.9892), so "site" stays the default.
- Tried and dropped: giving a site drawn from the archive a fresh neighbourhood (initial
  ngh, no stagnation) lowered the median hypervolume at 50 000 evaluations from 0.9905 to
  0.980 (seeds 1-4): archive designs inherit their parent site's shrunk neighbourhood, and
  that small step is what refines the front.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.algorithm import Algorithm
from pymoo.core.population import Population
from pymoo.operators.survival.rank_and_crowding import RankAndCrowding
from pymoo.util.optimum import filter_optimum

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.paper import TABLE1_NGH, TABLE1_RECRUITS, TABLE1_SCOUTS, TABLE1_SITES
from hexa_pin.optim.archive import best_set, constraint_dominates, nondominated, order_front

#: Table 1 neighbourhood in user units: 0.02 m for lengths, 2° for θ_P.
PAPER_NGH: tuple[float, ...] = TABLE1_NGH

SELECTIONS: tuple[str, ...] = ("random_nd", "dominance")
STAGNATIONS: tuple[str, ...] = ("site", "archive")

#: Parameters tuned on this problem (tools/compare_optimisers.py, variant "bees-tuned", each
#: step measured there): fewer, smaller sites give ~125 iterations instead of ~9 for a
#: 20 000 budget; sites are ranked among the archive as well as the bees; neighbourhoods
#: shrink and stale sites are abandoned; recruits are clipped onto the bounds.
TUNED_PARAMS: dict[str, object] = {
    "n_scouts": 40,
    "n_sites": 30,
    "n_recruits": 5,
    "selection": "random_nd",
    "shrink": 0.8,
    "stlim": 20,
    "sites_from_archive": True,
    "clip": True,
}


class BeesAlgorithm(Algorithm):
    """Multi-objective Bees Algorithm (see the module docstring for every choice).

    n_scouts, n_sites, n_recruits: the paper's n = 150, m = 70, nsp = 30.
    ngh: neighbourhood half-widths per variable, in the problem's units.
    """

    def __init__(
        self,
        n_scouts: int = TABLE1_SCOUTS,
        n_sites: int = TABLE1_SITES,
        n_recruits: int = TABLE1_RECRUITS,
        ngh: Sequence[float] = PAPER_NGH,
        selection: str = "random_nd",
        shrink: float = 1.0,
        stlim: int | None = None,
        sites_from_archive: bool = False,
        clip: bool = False,
        stagnation: str = "site",
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        sizes = (("n_scouts", n_scouts), ("n_sites", n_sites), ("n_recruits", n_recruits))
        for name, value in sizes:
            if int(value) != value or value < 1:
                raise InvalidInputError(f"{name}={value!r} must be an integer >= 1")
        if n_sites > n_scouts:
            raise InvalidInputError(f"n_sites={n_sites} must be <= n_scouts={n_scouts}")
        if selection not in SELECTIONS:
            raise InvalidInputError(f"selection={selection!r} is not one of {SELECTIONS}")
        if not 0.0 < shrink <= 1.0:
            raise InvalidInputError(f"shrink={shrink!r} must lie in (0, 1]")
        if stlim is not None and stlim < 1:
            raise InvalidInputError(f"stlim={stlim!r} must be >= 1 or None")
        self.n_scouts = int(n_scouts)
        self.n_sites = int(n_sites)
        self.n_recruits = int(n_recruits)
        self.ngh = np.asarray(ngh, dtype=float)
        if self.ngh.ndim != 1 or not np.all(np.isfinite(self.ngh) & (self.ngh > 0)):
            raise InvalidInputError(f"ngh={ngh!r} must be positive finite half-widths")
        self.selection = selection
        self.shrink = float(shrink)
        self.stlim = stlim
        self.sites_from_archive = bool(sites_from_archive)
        self.clip = bool(clip)
        if stagnation not in STAGNATIONS:
            raise InvalidInputError(f"stagnation={stagnation!r} is not one of {STAGNATIONS}")
        self.stagnation = stagnation
        self.survival = RankAndCrowding()
        self.front = Population.empty()
        self._sites = Population.empty()

    def params(self) -> dict[str, Any]:
        """The parameters that define a run, for run.json and the configuration hash."""
        return {
            "n_scouts": self.n_scouts,
            "n_sites": self.n_sites,
            "n_recruits": self.n_recruits,
            "ngh": self.ngh.tolist(),
            "selection": self.selection,
            "shrink": self.shrink,
            "stlim": self.stlim,
            "sites_from_archive": self.sites_from_archive,
            "clip": self.clip,
            "stagnation": self.stagnation,
        }

    def _setup(self, problem: Any, **kwargs: Any) -> None:
        if self.ngh.shape != (problem.n_var,):
            raise InvalidInputError(
                f"ngh has {self.ngh.size} values, the problem has {problem.n_var} variables"
            )

    # ---- sampling ---------------------------------------------------------------------------
    def _scouts(self, count: int) -> Population:
        xl, xu = self.problem.xl, self.problem.xu
        X = self.random_state.uniform(xl, xu, size=(count, len(xl)))
        pop = Population.new("X", X)
        pop.set(
            "ngh", np.tile(self.ngh, (count, 1)),
            "stag", np.zeros(count, dtype=int),
            "gone", np.zeros(count, dtype=bool),
        )
        return pop

    def _initialize_infill(self) -> Population:
        return self._scouts(self.n_scouts)

    def _initialize_advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        assert infills is not None
        self.pop = infills
        self._update_front(infills)

    def _infill(self) -> Population:
        assert self.pop is not None and self.problem is not None
        candidates = self.pop
        if self.sites_from_archive and len(self.front):
            # the archive's members may already be bees (the same objects): add the others
            present = {id(ind) for ind in self.pop}
            extra = [ind for ind in self.front if id(ind) not in present and not ind.get("gone")]
            if extra:
                candidates = Population.merge(self.pop, Population.create(*extra))
        k = min(self.n_sites, len(candidates))
        self._sites = self.survival.do(
            self.problem, candidates, n_survive=k, random_state=self.random_state
        )
        x = self._sites.get("X")  # (k, n_var)
        ngh = self._sites.get("ngh")
        shape = (k, self.n_recruits, x.shape[1])
        if self.clip:
            box = self.random_state.uniform(-1.0, 1.0, size=shape) * ngh[:, None, :]
            rec = np.clip(x[:, None, :] + box, self.problem.xl, self.problem.xu)
        else:
            lo = np.maximum(self.problem.xl, x - ngh)[:, None, :]
            hi = np.minimum(self.problem.xu, x + ngh)[:, None, :]
            rec = self.random_state.uniform(lo, hi, size=shape)
        recruits = Population.new("X", rec.reshape(-1, x.shape[1]))
        # recruits inherit their site's neighbourhood and stagnation, should they replace it
        recruits.set(
            "ngh", np.repeat(ngh, self.n_recruits, axis=0),
            "stag", np.repeat(self._sites.get("stag"), self.n_recruits),
        )
        return Population.merge(recruits, self._scouts(self.n_scouts - self.n_sites))

    # ---- advance ----------------------------------------------------------------------------
    def _advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        assert infills is not None
        k, nsp = len(self._sites), self.n_recruits
        recruits, scouts = infills[: k * nsp], infills[k * nsp :]
        F_rec = recruits.get("F").reshape(k, nsp, -1)
        CV_rec = recruits.get("CV").reshape(k, nsp)
        self._update_front(infills)
        in_front = {id(ind) for ind in self.front}
        kept = []
        for i, site in enumerate(self._sites):
            choice, improved = self._choose(site.F, float(site.CV[0]), F_rec[i], CV_rec[i])
            if self.stagnation == "archive":
                improved = any(id(r) in in_front for r in recruits[i * nsp : (i + 1) * nsp])
            ngh = site.get("ngh")
            stag = 0 if improved else int(site.get("stag")) + 1
            if not improved:
                ngh = ngh * self.shrink
            new = site if choice < 0 else recruits[i * nsp + choice]
            if self.stlim is not None and stag >= self.stlim:
                site.set("gone", True)  # abandoned, also as a site drawn from the archive
                new.set("gone", True)
                continue
            new.set("ngh", ngh)
            new.set("stag", stag)
            kept.append(new)
        self.pop = Population.merge(Population.create(*kept), scouts) if kept else scouts

    def _choose(
        self, f_site: NDArray, cv_site: float, F: NDArray, CV: NDArray
    ) -> tuple[int, bool]:
        """(index of the chosen recruit, or -1 for the site; whether a recruit dominated it)."""
        dominating = [
            j for j in range(len(F)) if constraint_dominates(F[j], CV[j], f_site, cv_site)
        ]
        if self.selection == "dominance" and dominating:
            if cv_site > 0.0:
                cand = np.asarray(dominating)
                best = cand[best_set(F[cand], CV[cand])]
                return int(self.random_state.choice(best)), True
            gain = np.prod(f_site[None, :] - F[dominating], axis=1)
            return dominating[int(np.argmax(gain))], True
        group_F = np.vstack([f_site[None, :], F])
        group_CV = np.concatenate([[cv_site], CV])
        best = best_set(group_F, group_CV)
        pick = int(self.random_state.choice(best))
        return pick - 1, bool(dominating)

    def _update_front(self, infills: Population) -> None:
        feas = infills[infills.get("CV")[:, 0] <= 0.0]
        merged = Population.merge(self.front, feas)
        if len(merged) == 0:
            self.front = merged
            return
        merged = merged[nondominated(merged.get("F"))]
        self.front = merged[order_front(merged.get("X"), merged.get("F"))]

    def _set_optimum(self) -> None:
        if len(self.front):
            self.opt = self.front
        else:
            self.opt = filter_optimum(self.pop, least_infeasible=True)
