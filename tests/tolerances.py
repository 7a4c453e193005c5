"""Tolerances shared by several test modules (imported as a plain module, like optim_stub)."""

from __future__ import annotations

#: Design 60's θ_B is checked against 85.4484°, the value to four decimals (computed
#: 85.448411°): 1e-4° absorbs that rounding; a wrong eq. 2 moves θ_B by whole degrees.
FOUR_DECIMALS_TOL = 1e-4
#: The fast path against the Pinocchio route (1/k and margins): both exact to rounding; J
#: from Pinocchio passes through an inverse of the twist map (condition < 1e3 here), so 1/k
#: agrees to ~1e-13. 1e-10 is the bar the kernel is held to.
PIN_TOL = 1e-10
#: The compiled kernel and the numpy reference evaluate the same formulas in a different
#: order (and the SVD by different algorithms): they agree to ~1e-12 on 1/k and margins of
#: order 1; 1e-10 is the issue's bar and still 100× above what was seen.
FAST_TOL = 1e-10
#: The Delta package's MJCF, loaded by MuJoCo, against the closed-form static torques: seen
#: ~1e-10 (the massless universal-joint crosses get 1e-10 kg, `MASSLESS_MASS`, and the
#: assembly closes to 1e-12 m). 1e-8 is the battery's MuJoCo bar; the MJCF at MuJoCo's own
#: six printed digits is off by 4e-7, gravity turned the wrong way by 2.
MJCF_TORQUE_TOL = 1e-8
