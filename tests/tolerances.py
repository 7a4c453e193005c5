"""Tolerances shared by several test modules (imported as a plain module, like optim_stub)."""

from __future__ import annotations

#: Design 60's θ_B is checked against 85.4484°, the value to four decimals (computed
#: 85.448411°): 1e-4° absorbs that rounding; a wrong eq. 2 moves θ_B by whole degrees.
FOUR_DECIMALS_TOL = 1e-4
