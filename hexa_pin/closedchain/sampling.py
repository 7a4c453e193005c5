"""The battery's own poses, where a model gives no `sample_poses`.

Most are forward kinematics from random actuated angles within `SAMPLE_SPREAD` of the
reference configuration's. A share (`NEAR_SINGULAR_SHARE`) walk from the reference along a
random direction of the actuated angles until the closures' dependent block is about to be
singular (its reciprocal condition falls below a target, then bisected): one target in each
of the report's poorly conditioned bins in turn, so that the report shows the model near its
singularities, not only where every route is well conditioned. A walk stops where the
model's IK no longer gives its angles back (it left the IK's branch).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.closedchain import assembly as asm
from hexa_pin.closedchain import pinocchio_route as pr
from hexa_pin.errors import HexaPinError, InvalidInputError

Array = NDArray[np.float64]

#: Spread of the random actuated angles about the reference configuration's [rad].
SAMPLE_SPREAD = 0.1
#: Samples whose dependent block is this badly conditioned are drawn again (FK is
#: ill-posed there); the bins still show the conditioning of those kept.
SAMPLE_MIN_RCOND = 1e-6
#: The share of the sampled poses walked toward a singularity, and the reciprocal condition
#: numbers each stops at, in turn: one in each bin of `report.RCOND_EDGES` below 1e-3.
NEAR_SINGULAR_SHARE = 0.25
NEAR_TARGETS = (3e-4, 3e-5)
#: A walk's step [rad] (forward kinematics continues from the step before), its longest
#: reach [rad], and the bisections that bring its end to a target (2⁻⁸ of a step).
WALK_STEP = asm.CONTINUATION_STEP
WALK_MAX = np.pi
BISECTIONS = 8
#: The model's IK at a walked pose must give the walked angles back to this [rad]: a branch
#: change is a jump of order one, an exact IK's rounding ~1e-12.
BRANCH_JUMP = 1e-3


def sampled_poses(model: Any, mech: asm.Mechanism, q_ref: Array, n: int,
                  rng: np.random.Generator) -> tuple[Array, Array | None]:
    """n platform poses (x (n, 3), R (n, 3, 3) or None for dof 3) about q_ref (module doc);
    where a walk finds no singularity, a regular pose instead.

    Raises:
        InvalidInputError: not one pose could be sampled.
    """
    near = [_walk(model, mech, q_ref, rng, NEAR_TARGETS[k % len(NEAR_TARGETS)])
            for k in range(int(n * NEAR_SINGULAR_SHARE))]
    qs = [q for q in near if q is not None]
    qs = _regular(mech, q_ref, n - len(qs), rng) + qs
    if not qs:
        raise InvalidInputError("no pose could be sampled near the reference configuration")
    poses = [asm.platform_pose(mech, q) for q in qs]
    x = np.array([p[0] for p in poses])
    return x, None if mech.dof == 3 else np.array([p[1] for p in poses])


def _regular(mech: asm.Mechanism, q_ref: Array, n: int,
             rng: np.random.Generator) -> list[Array]:
    out: list[Array] = []
    theta_ref = q_ref[mech.actuated_q]
    for _ in range(20 * n):
        if len(out) == n:
            break
        theta = theta_ref + rng.uniform(-SAMPLE_SPREAD, SAMPLE_SPREAD, mech.n)
        try:
            q = asm.forward_kinematics(mech, q_ref, theta)
            if pr.rcond_at(mech, q) >= SAMPLE_MIN_RCOND:
                out.append(q)
        except HexaPinError:
            continue
    return out


def _fk_rcond(model: Any, mech: asm.Mechanism, q_from: Array,
              theta: Array) -> tuple[Array, float] | None:
    """FK at `theta` from q_from and its rcond; None where FK finds no assembly (the
    singularity is behind the step) or the model's IK there is not `theta` (the walk left
    the IK's branch: a leg's own singularity, which the dependent block does not show)."""
    try:
        q = asm.forward_kinematics(mech, q_from, theta)
        x, R = asm.platform_pose(mech, q)
        back, ok = pr.inverse_kinematics(model, x[None], None if mech.dof == 3 else R[None],
                                         mech.n)
    except HexaPinError:
        return None
    gap = np.angle(np.exp(1j * (back[0] - theta)))
    if not ok[0] or np.max(np.abs(gap)) > BRANCH_JUMP:
        return None
    return q, pr.rcond_at(mech, q)


def _walk(model: Any, mech: asm.Mechanism, q_ref: Array, rng: np.random.Generator,
          target: float) -> Array | None:
    """The configuration where a straight walk of the actuated angles from q_ref's brings the
    dependent block's rcond down to `target` (bisected to within 2⁻⁸ of a step, on the well
    side), or None when the walk meets the end of the reach or of the IK's branch first, or
    nothing within `WALK_MAX`."""
    direction = rng.normal(size=mech.n)
    direction /= np.linalg.norm(direction)
    theta0 = q_ref[mech.actuated_q]
    lo, q_lo = 0.0, q_ref
    hi = None
    for k in range(1, int(WALK_MAX / WALK_STEP) + 1):
        found = _fk_rcond(model, mech, q_lo, theta0 + k * WALK_STEP * direction)
        if found is None:  # out of reach or off the IK's branch first: no singularity here
            return None
        if found[1] < target:
            hi = k * WALK_STEP
            break
        lo, q_lo = k * WALK_STEP, found[0]
    if hi is None:
        return None
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        found = _fk_rcond(model, mech, q_lo, theta0 + mid * direction)
        if found is None:
            return None
        if found[1] < target:
            hi = mid
        else:
            lo, q_lo = mid, found[0]
    rcond = pr.rcond_at(mech, q_lo)
    return q_lo if rcond >= SAMPLE_MIN_RCOND and q_lo is not q_ref else None
