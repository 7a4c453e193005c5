"""The Hexa's `verify`: the closed-chain battery run on its analytic model, and its own rows.

For each design, at regular poses of the paper's box, the battery
(`hexa_pin.closedchain.battery`, on the URDF and `robot.yaml` the design renders) checks
the closure (IK, then FK by projection, gives the pose back), J against Pinocchio and
against central differences of the IK, the exact M against Sᵀ M S, the kinetic energy, the
inverse dynamics against Sᵀ rnea (at the URDF's gravity and a second one), the forward
dynamics (`constraintDynamics` of the model's τ gives θ̈ back) and the power balance. The
Hexa's own rows (`hexa_pin.checks.design_check`) add the paper's M, its departures by body
group, the payload in the torques, and the constraint margins (reach from the model's
elbow circles, also out of reach, joint angles from its frames, link clearances from coal on
the links' capsules; `hexa_pin.checks.margins`), compared in absolute terms (reach relative
to max(1, |margin|)). With MuJoCo, the exported MJCF's M and inverse dynamics in MuJoCo too
(`hexa_pin.checks.verify_mujoco`).

Relative error of a pose = max|A - B| / max|B| over the matrix (or vector) entries, B the
reference (Pinocchio, or the analytic J for finite differences); each key reports the worst
pose. `departures_*` split the mass-matrix error by body group, each normalised by max|M|.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.checks.design_check import PoseErrors, check_design, paper_mass_errors
from hexa_pin.checks.dynamics import INVERSE_DYNAMICS_TOL
from hexa_pin.checks.motion import check_move, move_summary, worst_move
from hexa_pin.checks.mujoco_tolerances import MJCF_REL_TOL, MUJOCO_DYNAMICS_TOL
from hexa_pin.checks.poses import FD_STEP, sample_poses
from hexa_pin.checks.verify_mujoco import mujoco_available, mujoco_rows
from hexa_pin.closedchain.tolerances import TOLERANCES
from hexa_pin.errors import InvalidInputError, UnreachablePoseError
from hexa_pin.families.hexa.design import Design

Array = NDArray[np.float64]
#: Each checked design with its poses: positions (N, 3) [m], rotations (N, 3, 3).
Posed = list[tuple[Design, Array, Array]]

#: The rows the battery computes are held to its named tolerances (`TOLERANCES`' reasons).
JACOBIAN_TOL = TOLERANCES["jacobian"]
FD_TOL = TOLERANCES["jacobian_fd"]
MASS_EXACT_TOL = TOLERANCES["mass"]
FORWARD_DYNAMICS_TOL = TOLERANCES["forward_dynamics"]
ENERGY_TOL = TOLERANCES["energy"]
CLOSURE_TOL = TOLERANCES["closure"]
#: Reach margins, analytic (eq. 13's 1 - |c|/sqrt(a²+b²)) vs the elbow circle of the model's
#: points, at the poses and at the same poses lifted out of reach, relative to max(1, |margin|)
#: (it is large and negative far out of reach): both exact (observed ~1e-15 and ~1e-14).
REACH_TOL = 1e-12
#: Joint-angle margins [rad], analytic vs the model's frames: both exact (observed ~1e-15).
JOINT_ANGLES_TOL = 1e-12
#: Link-clearance margins [m], analytic vs coal's capsule distances. Coal's capsule-capsule
#: distance takes two links as parallel when (L1 L2 sin θ)² <= 100 ε m⁴ (within ~1e-6 to
#: 1e-4 rad, by length) and is then off by up to 1.8e-6 m; elsewhere it is exact to 3e-16 m,
#: and the analytic segment distance is exact to 7e-16 m throughout (both against rational
#: arithmetic on 60 000 pairs: `python tools/capsule_distances.py --pairs 60000`). A wrong
#: link end or radius moves a clearance by millimetres.
CLEARANCES_TOL = 1e-5

#: Poses verify checks at most: each costs about a millisecond of Pinocchio and a few kB of
#: per-pose records, so the cap is minutes and well under a GiB.
MAX_VERIFY_POSES = 100_000
#: Designs verify checks at most: each renders and builds its own model (~25 ms) and checks
#: at least one pose, so the cap is about a minute.
MAX_VERIFY_DESIGNS = 1_000

@dataclass(frozen=True)
class Tolerances:
    jacobian: float = JACOBIAN_TOL
    jacobian_fd: float = FD_TOL
    mass_exact: float = MASS_EXACT_TOL
    forward_dynamics: float = FORWARD_DYNAMICS_TOL
    energy: float = ENERGY_TOL
    closure: float = CLOSURE_TOL
    reach: float = REACH_TOL
    joint_angles: float = JOINT_ANGLES_TOL
    clearances: float = CLEARANCES_TOL
    inverse_dynamics: float = INVERSE_DYNAMICS_TOL
    power_balance: float = TOLERANCES["power_balance"]
    mujoco_mass: float = MJCF_REL_TOL
    mujoco_inverse_dynamics: float = MUJOCO_DYNAMICS_TOL


@dataclass(frozen=True)
class VerifyReport:
    poses: int
    designs: int
    layouts: tuple[str, ...]
    orientation_deg: float
    jacobian_max_rel_err: float
    jacobian_fd_max_rel_err: float
    mass_exact_max_rel_err: float
    mass_paper_max_rel_err: float
    forward_dynamics_max_rel_err: float
    energy_max_rel_err: float
    closure_residual_max: float
    reach_max_err: float
    joint_angles_max_abs_err: float
    clearances_max_abs_err: float
    inverse_dynamics_max_rel_err: float
    power_balance_max_rel_err: float
    departures_paper: dict[str, float]
    departures_exact: dict[str, float]
    neglected_term_ratio: float | None
    neglected_velocity_ratio: float | None
    neglected_gravity_ratio: float | None
    motion_roundtrip_max_rel_err: float | None
    motion: dict[str, Any]
    fd_step: float
    tolerances: Tolerances
    failures: tuple[str, ...]
    radius_sweep: tuple[dict[str, float], ...] = field(default=())
    #: None without MuJoCo (`hexa_pin.checks.verify_mujoco`)
    mujoco_mass_max_rel_err: float | None = None
    mujoco_inverse_dynamics_max_rel_err: float | None = None

    @property
    def passed(self) -> bool:
        return not self.failures

    def to_dict(self) -> dict[str, Any]:
        out = dataclasses.asdict(self)
        out["passed"] = self.passed
        return out


def _worst(values: Sequence[Array]) -> float:
    return float(max(np.max(v) for v in values if np.size(v))) if values else math.nan


def verify(
    designs: Sequence[Design],
    poses: int,
    rng: np.random.Generator,
    orientation_deg: float = 0.0,
    motion: dict[str, Any] | None = None,
    tolerances: Tolerances | None = None,
    radius_sweep: Sequence[float] = (),
    progress: Callable[[int], object] | None = None,
) -> VerifyReport:
    """Check `designs` at `poses` sampled poses in all (split evenly, at least 1 each).

    designs: at most MAX_VERIFY_DESIGNS; poses in [1, MAX_VERIFY_POSES]; orientation_deg:
    the largest platform tilt sampled, in [0, 90] deg; motion: `speed` [m/s] and `accel`
    [m/s²] of the corner-to-corner move whose neglected torques are reported; radius_sweep:
    link radii [m] at which the paper's mass model is re-checked. Raises InvalidInputError
    for bad arguments and UnreachablePoseError when no design reaches a regular pose.
    """
    from threadpoolctl import threadpool_limits

    from hexa_pin.closedchain.battery import ONE_BLAS_THREAD

    _check_arguments(designs, poses, orientation_deg, motion)
    with threadpool_limits(limits=ONE_BLAS_THREAD, user_api="blas"):
        return _verify(designs, poses, rng, orientation_deg, motion, tolerances, radius_sweep,
                       progress)


def _verify(designs: Sequence[Design], poses: int, rng: np.random.Generator,
            orientation_deg: float, motion: dict[str, Any] | None, tolerances: Tolerances | None,
            radius_sweep: Sequence[float], progress: Callable[[int], object] | None,
            ) -> VerifyReport:
    results, used, sweep_rows, posed = _check_designs(designs, poses, rng, orientation_deg,
                                                      radius_sweep, progress)
    checked = designs[: len(results)]
    worst_motion, movers = worst_move(checked, motion)
    tol = tolerances or Tolerances()
    report_fields: dict[str, Any] = _worst_fields(results)
    if mujoco_available():
        rows = mujoco_rows(posed)
        report_fields["mujoco_mass_max_rel_err"] = rows.mass_max_rel_err
        report_fields["mujoco_inverse_dynamics_max_rel_err"] = rows.inverse_dynamics_max_rel_err
    failures = tuple(
        f"{key}={report_fields[key]:.3g} > {limit:g}"
        for key, limit in _limits(tol).items()
        if key in report_fields and not report_fields[key] <= limit
    )
    groups = results[0].departures_paper.keys()
    return VerifyReport(
        poses=used,
        designs=len(results),
        layouts=tuple(sorted({d.layout for d in checked})),
        orientation_deg=float(orientation_deg),
        **report_fields,
        departures_paper={g: _worst([r.departures_paper[g] for r in results]) for g in groups},
        departures_exact={g: _worst([r.departures_exact[g] for r in results]) for g in groups},
        neglected_term_ratio=worst_motion.neglected_ratio if worst_motion else None,
        neglected_velocity_ratio=worst_motion.velocity_ratio if worst_motion else None,
        neglected_gravity_ratio=worst_motion.gravity_ratio if worst_motion else None,
        motion_roundtrip_max_rel_err=worst_motion.roundtrip_max_err if worst_motion else None,
        motion=move_summary(worst_motion, movers),
        fd_step=FD_STEP,
        tolerances=tol,
        failures=failures,
        radius_sweep=tuple(
            {"link_radius": float(r), "mass_paper_max_rel_err": _worst(rows)}
            for r, rows in sweep_rows.items()
        ),
    )


def _check_arguments(designs: Sequence[Design], poses: int, orientation_deg: float,
                     motion: dict[str, Any] | None) -> None:
    if not designs:
        raise InvalidInputError("verify needs at least one design")
    if not 1 <= poses <= MAX_VERIFY_POSES:
        raise InvalidInputError(f"poses={poses} is outside [1, {MAX_VERIFY_POSES}]")
    if len(designs) > MAX_VERIFY_DESIGNS:
        raise InvalidInputError(
            f"{len(designs)} designs is over the cap of {MAX_VERIFY_DESIGNS} (each builds its "
            "own Pinocchio model); pass fewer"
        )
    # up front: a design that cannot make the move is skipped below, a bad move must not be
    check_move(**{k: v for k, v in (motion or {}).items() if k in ("speed", "accel")})
    if not (math.isfinite(orientation_deg) and 0.0 <= orientation_deg <= 90.0):
        raise InvalidInputError(f"orientation={orientation_deg!r} deg must be in [0, 90]")


def _check_designs(
    designs: Sequence[Design], poses: int, rng: np.random.Generator, orientation_deg: float,
    radius_sweep: Sequence[float], progress: Callable[[int], object] | None,
) -> tuple[list[PoseErrors], int, dict[float, list[Array]], Posed]:
    """Each design's errors at its share of the poses, the poses used, the radius sweep,
    and each checked design with its poses."""
    results: list[PoseErrors] = []
    posed: Posed = []
    sweep_rows: dict[float, list[Array]] = {r: [] for r in radius_sweep}
    used = 0
    for k, design in enumerate(designs):
        # a design that reaches fewer poses leaves its share to the designs after it; each
        # design gets one at least
        share = max(1, math.ceil((poses - used) / (len(designs) - k)))
        x, R = sample_poses(design, share, rng, orientation_deg)
        if len(x) == 0:
            continue
        results.append(check_design(design, x, R, rng, progress))
        posed.append((design, x, R))
        for radius in radius_sweep:
            sweep_rows[radius].append(paper_mass_errors(design.replace(link_radius=radius), x, R))
        used += len(x)
    if not results:
        gamma = ",".join(f"{v:.6g}" for v in designs[0].gamma)
        which = (f"the design gamma={gamma} reaches no" if len(designs) == 1
                 else f"none of the {len(designs)} designs reaches a")
        raise UnreachablePoseError(
            f"{which} regular pose of the workspace cube (z = 0.25-0.35 m, away from "
            "singularities): no pose to verify"
        )
    return results, used, sweep_rows, posed


def _worst_fields(results: Sequence[PoseErrors]) -> dict[str, float]:
    return {
        "jacobian_max_rel_err": _worst([r.jacobian for r in results]),
        "jacobian_fd_max_rel_err": _worst([r.jacobian_fd for r in results]),
        "mass_exact_max_rel_err": _worst([r.mass_exact for r in results]),
        "mass_paper_max_rel_err": _worst([r.mass_paper for r in results]),
        "forward_dynamics_max_rel_err": _worst([r.forward_dynamics for r in results]),
        "energy_max_rel_err": _worst([r.energy for r in results]),
        "closure_residual_max": _worst([r.closure for r in results]),
        "reach_max_err": _worst([r.reach for r in results]),
        "joint_angles_max_abs_err": _worst([r.joint_angles for r in results]),
        "clearances_max_abs_err": _worst([r.clearances for r in results]),
        "inverse_dynamics_max_rel_err": _worst([r.inverse_dynamics for r in results]),
        "power_balance_max_rel_err": _worst([r.power_balance for r in results]),
    }


def _limits(tol: Tolerances) -> dict[str, float]:
    return {
        "jacobian_max_rel_err": tol.jacobian,
        "jacobian_fd_max_rel_err": tol.jacobian_fd,
        "mass_exact_max_rel_err": tol.mass_exact,
        "forward_dynamics_max_rel_err": tol.forward_dynamics,
        "energy_max_rel_err": tol.energy,
        "closure_residual_max": tol.closure,
        "reach_max_err": tol.reach,
        "joint_angles_max_abs_err": tol.joint_angles,
        "clearances_max_abs_err": tol.clearances,
        "inverse_dynamics_max_rel_err": tol.inverse_dynamics,
        "power_balance_max_rel_err": tol.power_balance,
        "mujoco_mass_max_rel_err": tol.mujoco_mass,
        "mujoco_inverse_dynamics_max_rel_err": tol.mujoco_inverse_dynamics,
    }
