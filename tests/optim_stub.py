"""A cheap analytic stand-in for `hexa_pin.indices.evaluate_gammas` (same interface).

u = (γ - paper lower) / (paper upper - paper lower). Indices: η_J = u0·h, η_M = (1 - u0²)·h
with h = exp(-sharpness · mean((u1..u4 - 0.7)²)), so the true front is u1..u4 = 0.7,
0 ≤ u0 ≤ cap; the sharp peak makes random sampling poor, so a local search shows.
Constraints (margins >= 0 hold): u3 >= 0.2 (l1 >= 0.17 m) and u0 <= 0.9.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER
from hexa_pin.optim.config import register_evaluator

NAMES = ("inv_kJ", "universal_joint")
U0_CAP = 0.9
U3_MIN = 0.2


@dataclass(frozen=True)
class StubSettings:
    centre: float = 0.7
    sharpness: float = 40.0


@dataclass(frozen=True)
class StubResult:
    eta_J: np.ndarray
    eta_M: np.ndarray
    margins: np.ndarray
    constraint_names: tuple[str, ...] = NAMES

    @property
    def feasible(self) -> np.ndarray:
        return np.all(self.margins >= 0.0, axis=-1)


def evaluate(gammas: np.ndarray, settings: StubSettings | None = None) -> StubResult:
    s = settings or StubSettings()
    u = (np.atleast_2d(gammas) - PAPER_LOWER) / (PAPER_UPPER - PAPER_LOWER)
    h = np.exp(-s.sharpness * np.mean((u[:, 1:] - s.centre) ** 2, axis=1))
    margins = np.column_stack([U0_CAP - u[:, 0], u[:, 3] - U3_MIN])
    return StubResult(u[:, 0] * h, (1.0 - u[:, 0] ** 2) * h, margins)


#: Runs name it "stub" (a run folder names its evaluator; code registers it).
register_evaluator("stub", evaluate, StubSettings)


def true_front(n: int = 2001) -> np.ndarray:
    """(n, 2) points of the feasible front in F = -η."""
    u0 = np.linspace(0.0, U0_CAP, n)
    return -np.column_stack([u0, 1.0 - u0**2])
