"""The battery's named tolerances and its finite-difference step (no Pinocchio here: the
commands read them before anything heavy is imported)."""

from __future__ import annotations

#: The named tolerances, and why. Every reference is exact to rounding.
TOLERANCES: dict[str, float] = {
    # an exact IK against Pinocchio's assembly polished to rounding (~1e-16; 2e-15 seen on
    # the Hexa and the Delta at 200 poses); FK's pose error is the gap times the dependent
    # block's condition, up to 1e5 in the last conditioning bin
    "closure": 1e-9,
    # two exact routes; J from Pinocchio passes through one inverse (condition < 1e4)
    "jacobian": 1e-9,
    # central differences, step FD_STEP: truncation h² |θ'''| / 6 and rounding eps/h ~ 1e-9
    "jacobian_fd": 1e-6,
    "mass": 1e-9,
    "energy": 1e-9,
    "inverse_dynamics": 1e-9,
    # constraintDynamics solves a KKT system as accurate as the dependent block's condition
    "forward_dynamics": 1e-8,
    # five-point differences of T + V at step POWER_STEP: ~1e-11, and a margin of 1e4 for
    # stiffer motions (truncation grows as the fifth derivative of T + V)
    "power_balance": 1e-7,
    # MuJoCo's own Jacobians and mass matrix; the Hexa's hand-written MJCF meets 1e-8
    "mujoco_mass": 1e-8,
    "mujoco_inverse_dynamics": 1e-8,
}
#: Central-difference step of the IK [m, rad].
FD_STEP = 1e-7
