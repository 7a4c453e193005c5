"""The verification battery: a user's analytic closed-chain model against Pinocchio (and
MuJoCo) built from the model's own URDF and closures, and against finite differences.

`verify_model(model)` samples poses (the model's `sample_poses`, else forward kinematics
from random actuated angles near the reference configuration, a share of them walked toward
a singularity, `hexa_pin.closedchain.sampling`; the reference is the model's
`reference_configuration`, else an assembly on its IK's own branch that the battery finds,
`hexa_pin.closedchain.branch`), assembles each on Pinocchio at its pose (every joint free,
tracked along the platform's straight path from the reference configuration, so on its
branch), and compares (errors as in `hexa_pin.closedchain.report`):

- `closure`: that assembly's actuated angles are the IK's, FK by projection from it at the
  IK's angles gives the pose back, and it closes every loop [m, rad, absolute];
- `jacobian`: the model's J against (twist map of the closures' null space S)⁻¹;
- `jacobian_fd`: central differences of the model's IK against its J (Pinocchio's if the
  model gives none);
- `mass`: M against Sᵀ M_tree S; `energy`: ½ θ̇ᵀ M θ̇ against Pinocchio's bodies;
- `inverse_dynamics`: τ against Sᵀ rnea(q, q̇, q̈) at a random closure-consistent motion;
- `forward_dynamics`: `constraintDynamics` of the model's τ gives θ̈ back;
- `power_balance`: τ·θ̇ against d(T + V)/dt of Pinocchio's bodies along a short motion;
- `mujoco_mass`, `mujoco_inverse_dynamics`: the same from MuJoCo on an MJCF written from
  the URDF and closures (`hexa_pin.closedchain.mujoco_route`), when MuJoCo is installed.

A method the model lacks gives "not given". Each row keeps its worst pose and its errors
per bin of the dependent block's conditioning.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from hexa_pin.closedchain import assembly as asm
from hexa_pin.closedchain import branch
from hexa_pin.closedchain import constrained as cc
from hexa_pin.closedchain import pinocchio_route as pr
from hexa_pin.closedchain.loading import load_closed_chain
from hexa_pin.closedchain.protocol import ClosedChainModel
from hexa_pin.closedchain.report import NOT_GIVEN, NOT_RUN, BatteryReport, Row, make_row
from hexa_pin.closedchain.sampling import SAMPLE_MIN_RCOND, SAMPLE_SPREAD, sampled_poses
from hexa_pin.closedchain.tolerances import FD_STEP, TOLERANCES
from hexa_pin.errors import InvalidInputError, ModelFileError

Array = NDArray[np.float64]

#: Why the battery runs with one BLAS thread: its matrices are at most a few hundred entries
#: a side, where threads cost more than they save; on two busy cores OpenBLAS's threads made
#: the Hexa's `verify` 3.6 times slower (12.1 s against 3.3 s, `tools/README.md`).
ONE_BLAS_THREAD = 1
#: Poses the battery checks at most: each costs a few ms of Pinocchio.
MAX_POSES = 20_000


@dataclass(frozen=True)
class Poses:
    """Platform poses: x (N, 3) [m], R (N, 3, 3) or None (dof 3), base axes."""

    x: Array
    R: Array | None


def _has(model: object, name: str) -> bool:
    return callable(getattr(model, name, None))


def _check_model(model: object) -> None:
    missing = [a for a in ("urdf", "closures", "base_frame", "platform_frame", "dof")
               if not hasattr(model, a)]
    if missing or not _has(model, "inverse_kinematics"):
        raise InvalidInputError(
            f"{type(model).__name__} is not a ClosedChainModel: it lacks "
            f"{missing or ['inverse_kinematics']}")
    dof = getattr(model, "dof")  # noqa: B009 (checked above, not typed)
    if isinstance(dof, bool) or not isinstance(dof, int | np.integer) or dof not in (3, 6):
        raise InvalidInputError(f"{type(model).__name__}.dof={dof!r}: must be the integer 3 "
                                "(translations) or 6")


#: A given `reference_configuration` must close every loop to this [m]; the assemblies
#: tracked from it are then polished to rounding.
REFERENCE_GAP = 1e-6
#: A dof-3 model's poses may come with rotations only if these are the identity to this.
IDENTITY_TOL = 1e-12


def _checked_poses(x: Any, R: Any, dof: int, source: str = "poses") -> Poses:
    xa = np.asarray(x, dtype=float)
    if xa.ndim != 2 or xa.shape[1] != 3 or not np.all(np.isfinite(xa)):
        raise InvalidInputError(f"{source}: x must be finite with shape (N, 3), got {xa.shape}")
    if not 1 <= len(xa) <= MAX_POSES:
        raise InvalidInputError(f"{source}: {len(xa)} poses; need 1 to {MAX_POSES}")
    if dof == 3:
        if R is not None and np.max(np.abs(np.asarray(R, dtype=float) - np.eye(3))) > IDENTITY_TOL:
            raise InvalidInputError(f"{source}: rotations R given for a dof-3 model, whose "
                                    "platform does not turn: pass R None (or identities)")
        return Poses(xa, None)
    Ra = np.asarray(R, dtype=float)
    if Ra.shape != (len(xa), 3, 3) or not np.all(np.isfinite(Ra)):
        raise InvalidInputError(f"{source}: R must be finite with shape (N, 3, 3), got "
                                f"{Ra.shape}")
    return Poses(xa, Ra)


def _given_reference(model: Any, mech: asm.Mechanism) -> Array | None:
    given = getattr(model, "reference_configuration", None)
    if given is None:
        return None
    q = np.array(given() if callable(given) else given, dtype=float)
    if q.shape != (mech.chain.model.nq,):
        raise InvalidInputError(
            f"reference_configuration has shape {q.shape}; the URDF has nq={mech.chain.model.nq}")
    gap = float(np.max(np.abs(cc.closure_residual(mech.chain, q))))
    if not gap <= REFERENCE_GAP:
        raise InvalidInputError(
            f"reference_configuration does not close the loops (largest gap {gap:.3g} m > "
            f"{REFERENCE_GAP:g} m): give an assembled configuration, or none")
    return q


def _poses_and_reference(model: Any, mech: asm.Mechanism, poses: tuple[Any, Any] | None,
                         n: int, seed: int, rng: np.random.Generator) -> tuple[Poses, Array]:
    q_ref = _given_reference(model, mech)
    # the search has a stream of its own: with or without it the motions drawn are the same
    search = np.random.default_rng((seed, 1))
    if poses is not None:
        p = _checked_poses(poses[0], poses[1], mech.dof)
    elif _has(model, "sample_poses"):
        x, R = model.sample_poses(n, seed)
        p = _checked_poses(x, R, mech.dof, f"{type(model).__name__}.sample_poses")
    else:
        if q_ref is None:
            q_ref = branch.own_branch(model, mech, search, SAMPLE_MIN_RCOND, SAMPLE_SPREAD)
        return Poses(*sampled_poses(model, mech, q_ref, n, rng)), q_ref
    if q_ref is None:
        # where no start assembles at the IK's angles (a wrong IK), the zero configuration:
        # FK from it then misses every pose, and the `closure` row says so
        q_ref = branch.first_assembly(model, mech, p.x, p.R, search)
        q_ref = asm.neutral(mech) if q_ref is None else q_ref
    return p, q_ref


def verify_model(model: ClosedChainModel, poses: tuple[Any, Any] | None = None,
                 n_poses: int = 20, seed: int = 0,
                 progress: Callable[[int], object] | None = None) -> BatteryReport:
    """Run the battery (this module's doc) on `model`.

    Args:
        model: a `ClosedChainModel`; an optional attribute `reference_configuration` (a
            configuration q of the URDF's Pinocchio model, or a function giving one) sets
            the assembled configuration FK starts from and whose branch IK must keep.
            Without it: the assembly at the model's IK angles at the first pose checked
            that the IK accepts, or, when the battery samples the poses itself, an assembly
            on the IK's branch away from singularities that it searches for (seeded,
            `hexa_pin.closedchain.branch.own_branch`).
        poses: (x (N, 3), R (N, 3, 3) or None) to check; None: `n_poses` sampled.
        n_poses: poses sampled when `poses` is None (at most `MAX_POSES`).
        seed: seeds the sampling and the random motions.
        progress: called with 1 after each pose (a progress bar's update).

    Returns:
        A frozen `BatteryReport`; `.passed` is False when a row fails.

    Raises:
        InvalidInputError: not a model, bad poses or counts; ModelFileError: its files;
        ConvergenceError: no configuration on the IK's branch found to sample poses about
        (the one line says what was tried).
    """
    _check_model(model)
    for name, value, low, high in (("n_poses", n_poses, 1, MAX_POSES),
                                   ("seed", seed, 0, 2**63 - 1)):
        if (isinstance(value, bool) or not isinstance(value, int | np.integer)
                or not low <= value <= high):
            raise InvalidInputError(f"{name}={value!r}; must be an integer in [{low}, {high}]")
    chain = load_closed_chain(Path(model.urdf), Path(model.closures), model.base_frame)
    mech = asm.mechanism(chain, model.platform_frame, int(model.dof))
    rng = np.random.default_rng(seed)
    with threadpool_limits(limits=ONE_BLAS_THREAD, user_api="blas"):
        p, q_ref = _poses_and_reference(model, mech, poses, n_poses, seed, rng)
        refs = pr.references(model, mech, q_ref, p.x, p.R, rng, progress)
        return BatteryReport(_rows(model, mech, refs, p), len(p.x), seed, mech.dof)


def _rows(model: Any, mech: asm.Mechanism, refs: pr.References, p: Poses) -> tuple[Row, ...]:
    rows = []
    errors = pr.model_errors(model, mech, refs, p.x, p.R, FD_STEP)
    for name, (err, note) in errors.items():
        rows.append(make_row(name, TOLERANCES[name], err, p.x, p.R, refs.rcond, note))
    try:
        from hexa_pin.closedchain import mujoco_route

        mj = mujoco_route.errors(model, mech, refs, p.x, p.R)
    except ImportError as exc:
        mj = {n: (None, f"MuJoCo not installed ({exc})") for n in
              ("mujoco_mass", "mujoco_inverse_dynamics")}
    except ModelFileError as exc:  # the Pinocchio rows stand without MuJoCo's
        mj = {n: (None, f"MuJoCo: {exc}") for n in ("mujoco_mass", "mujoco_inverse_dynamics")}
    for name, (err, note) in mj.items():
        status = NOT_RUN if note.startswith("MuJoCo") else NOT_GIVEN
        rows.append(make_row(name, TOLERANCES[name], err, p.x, p.R, refs.rcond, note, status))
    return tuple(rows)
