"""Where the battery starts when a model names no `reference_configuration`: an assembled
configuration on the branch (working mode) of the model's own IK.

The URDF's zero configuration, projected onto the closures, may sit on another branch than
the IK's, or far out of the workspace, or not assemble at all (a Delta's rods along its arms).
So candidates come from platform poses: first poses on the base frame's axes with the
platform in the base's orientation (where a symmetric parallel robot has its workspace),
then the platform poses of configurations projected onto the closures (the zero
configuration, then seeded random ones). At each pose the model's IK gives θ; the assembly
at the pose from θ (every joint free) is on the IK's branch when its angles are θ. A candidate
is kept when it is away from singularities and the IK keeps its branch about it; the best
conditioned one of the first group that has any is the start.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.closedchain import assembly as asm
from hexa_pin.closedchain import constrained as cc
from hexa_pin.closedchain import pinocchio_route as pr
from hexa_pin.errors import ConvergenceError, HexaPinError

Array = NDArray[np.float64]

#: Distances [m] along each of the base frame's six half-axes at which the platform's origin
#: is tried first: 5 cm to 3.2 m, doubling (a robot's reach in metres, as URDFs are).
AXIS_DISTANCES = tuple(0.05 * 2.0**k for k in range(7))
#: Random configurations projected onto the closures, after the zero configuration (with
#: every joint free and with the actuated ones at zero): ~5 ms each.
START_TRIES = 12
#: Poses about a candidate at which FK, then IK, must give the angles back to `PROBE_TOL`
#: [rad], as must the assembly at a candidate pose: a branch change or a wrapped angle is a
#: jump of order one, rounding ~1e-12; between them, an inexact IK is still a start, and
#: the `closure` row measures how inexact.
PROBES = 4
PROBE_TOL = 1e-3


def _axis_poses(mech: asm.Mechanism) -> tuple[Array, Array | None]:
    eye = np.eye(3)
    x = np.array([s * d * eye[i] for i in range(3) for s in (1.0, -1.0)
                  for d in AXIS_DISTANCES])
    return x, None if mech.dof == 3 else np.broadcast_to(eye, (len(x), 3, 3))


def _starts(mech: asm.Mechanism, rng: np.random.Generator) -> Iterator[tuple[Array, bool]]:
    """(configuration, actuated locked) to project: the zero configuration with every joint
    free and with the actuated joints locked at zero, then `START_TRIES` with every one-angle
    revolute joint drawn in [-π, π] (within its limits)."""
    m = mech.chain.model
    yield asm.neutral(mech), False
    yield asm.neutral(mech), True
    lo, hi = np.maximum(m.lowerPositionLimit, -np.pi), np.minimum(m.upperPositionLimit, np.pi)
    spin = np.array([j.idx_q for j in m.joints[1:]
                     if j.nq == 1 and j.shortname().startswith("JointModelR")], dtype=np.intp)
    for _ in range(START_TRIES):
        q = asm.neutral(mech)
        q[spin] = rng.uniform(np.minimum(lo[spin], hi[spin]), hi[spin])
        yield q, False


def assembled_at(model: Any, mech: asm.Mechanism, x: Array, R: Array | None,
                 q0: Array) -> tuple[Array | None, str]:
    """The assembly at the pose (x (3,), R (3, 3) or None) from q0 with the model's IK angles,
    every joint free, when its angles are the IK's to `PROBE_TOL`; or None and why not."""
    theta, ok = pr.inverse_kinematics(model, x[None], None if R is None else R[None], mech.n)
    return _assembled(mech, theta[0] if ok[0] else None, x, R, q0)


def _assembled(mech: asm.Mechanism, theta: Array | None, x: Array, R: Array | None,
               q0: Array) -> tuple[Array | None, str]:
    if theta is None:
        return None, "the IK refused the pose"
    try:
        q, ik_err = asm.assemble_at_pose(mech, theta, x, R, q0)
    except HexaPinError:
        return None, "no assembly at the pose"
    if ik_err > PROBE_TOL:
        return None, "the IK's angles are not the assembly's"
    return q, ""


def _conditioning(mech: asm.Mechanism, q: Array) -> float:
    """The smaller of the dependent block's reciprocal condition and the twist map's (rows
    and columns scaled to unit largest entry, so that [m] and [rad] rows compare)."""
    jm = asm.joint_motion(mech, q, np.zeros(mech.dof), np.zeros(mech.dof))
    A = jm.twist_map / np.abs(jm.twist_map).max(axis=1, keepdims=True)
    A = A / np.abs(A).max(axis=0, keepdims=True)
    return min(jm.rcond, 1.0 / float(np.linalg.cond(A)))


def _unfit(model: Any, mech: asm.Mechanism, q: Array, rng: np.random.Generator,
           min_rcond: float, spread: float) -> str:
    """Why poses about q would not check the model (empty when they would): q is near a
    singularity, or the IK leaves its branch within `spread` [rad] of q's angles."""
    if pr.rcond_at(mech, q) < min_rcond:
        return "near a singularity"
    ends = []
    for theta in q[mech.actuated_q] + rng.uniform(-spread, spread, (PROBES, mech.n)):
        try:
            ends.append((theta, *asm.platform_pose(mech, asm.forward_kinematics(mech, q, theta))))
        except HexaPinError:
            continue  # the sampling skips such angles too
    if not ends:
        return "no forward kinematics about it"
    theta = np.array([e[0] for e in ends])
    R = None if mech.dof == 3 else np.array([e[2] for e in ends])
    back, ok = pr.inverse_kinematics(model, np.array([e[1] for e in ends]), R, mech.n)
    if not np.all(ok) or np.max(np.abs(back - theta)) > PROBE_TOL:
        return "the IK leaves its branch about it"
    return ""


def _candidates(model: Any, mech: asm.Mechanism,
                rng: np.random.Generator) -> Iterator[tuple[int, Array | None, str]]:
    """(group, assembly or None, why not) per candidate: group 0 the axis poses, 1 the
    projected configurations."""
    x, R = _axis_poses(mech)
    theta, ok = pr.inverse_kinematics(model, x, R, mech.n)
    for k in range(len(x)):
        if ok[k]:
            yield (0, *_assembled(mech, theta[k], x[k], None if R is None else R[k],
                                  asm.neutral(mech)))
    for start, locked in _starts(mech, rng):
        try:
            q0 = cc.project(mech.chain, start, locked_v=mech.chain.actuated_v if locked else ())
        except HexaPinError:
            yield 1, None, "no projection onto the closures"
            continue
        x0, R0 = asm.platform_pose(mech, q0)
        yield (1, *assembled_at(model, mech, x0, None if mech.dof == 3 else R0, q0))


def own_branch(model: Any, mech: asm.Mechanism, rng: np.random.Generator,
               min_rcond: float, spread: float) -> Array:
    """An assembled configuration q (nq,) on the branch of `model`'s IK, fit to sample poses
    about (dependent block's rcond ≥ `min_rcond`, the IK's branch kept within `spread`
    [rad]): the best conditioned of the first group of candidates (module doc) that has one.

    Raises:
        ConvergenceError: no candidate; the one line counts what became of each.
    """
    tally: Counter[str] = Counter()
    best: dict[int, tuple[float, Array]] = {}
    for group, q, why in _candidates(model, mech, rng):
        if best and group > min(best):
            break
        if q is not None:
            why = _unfit(model, mech, q, rng, min_rcond, spread)
        if q is None or why:
            tally[why] += 1
            continue
        score = _conditioning(mech, q)
        if group not in best or score > best[group][0]:
            best[group] = (score, q)
    if best:
        return best[min(best)][1]
    raise ConvergenceError(
        f"{type(model).__name__}.inverse_kinematics: no configuration on its branch to sample "
        f"poses about; tried {2 * len(AXIS_DISTANCES) * 3} poses on the base's axes, the "
        f"URDF's zero configuration and {START_TRIES} random ones projected onto the closures ("
        + ", ".join(f"{why}: {k}" for why, k in tally.items())
        + "); check the IK's motor order against name_mot and its branch, or give "
        "sample_poses or reference_configuration")


def first_assembly(model: Any, mech: asm.Mechanism, x: Array, R: Array | None,
                   rng: np.random.Generator) -> Array | None:
    """The assembly at the model's IK angles at the first of the poses x (N, 3), R (N, 3, 3)
    or None that the IK accepts, from the first start (`_starts`, unprojected) that gives
    one; None where none does (a wrong IK)."""
    _, ok = pr.inverse_kinematics(model, x, R, mech.n)
    if not np.any(ok):
        return None
    k = int(np.argmax(ok))
    for start, locked in _starts(mech, rng):
        if locked:  # the same zero configuration again
            continue
        q, _ = assembled_at(model, mech, x[k], None if R is None else R[k], start)
        if q is not None:
            return q
    return None
