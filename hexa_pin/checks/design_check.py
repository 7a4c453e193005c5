"""Every per-pose check of one design: the analytic model against Pinocchio's closed chain and
finite differences at given poses (what `verify` runs for each design; see its docstring)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.checks.poses import fd_jacobian, rel_err
from hexa_pin.families.hexa.constraints import ConstraintLimits, pose_margins
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.mass_matrix import mass_matrix_from_state

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PoseErrors:
    """Per-pose relative errors (N,) of one design; `departures_*` per body group."""

    jacobian: Array
    jacobian_fd: Array
    mass_exact: Array
    mass_paper: Array
    forward_dynamics: Array
    energy: Array
    closure: Array
    reach: Array
    joint_angles: Array
    clearances: Array
    inverse_dynamics: Array  # checks.dynamics: Sᵀ rnea and constraintDynamics
    power_balance: Array  # checks.power, along one motion
    departures_paper: dict[str, Array]
    departures_exact: dict[str, Array]


def _analytic_parts(geom: Geometry, state: Any) -> dict[str, dict[str, Array]]:
    """Analytic M split by body group, by zeroing the other groups' mass data."""
    zero = {
        "platform": dict(platform_mass=0.0 * geom.platform_mass,
                         platform_inertia=0.0 * geom.platform_inertia),
        "arms": dict(arm_hinge_inertia=0.0 * geom.arm_hinge_inertia),
        "rods": dict(rod_mass=0.0 * geom.rod_mass,
                     rod_inertia_transverse=0.0 * geom.rod_inertia_transverse,
                     rod_inertia_axial=0.0 * geom.rod_inertia_axial),
    }
    out: dict[str, dict[str, Array]] = {"paper": {}, "exact": {}}
    for group in zero:
        changes: dict[str, Array] = {}
        for other, fields_ in zero.items():
            if other != group:
                changes.update(fields_)
        g = dataclasses.replace(geom, **changes)
        for model in out:
            out[model][group] = mass_matrix_from_state(g, state, model)
    return out


def check_design(
    design: Design, x: Array, R: Array, rng: np.random.Generator,
    progress: Callable[[int], None] | None = None,
) -> PoseErrors:
    """All per-pose checks of one design at poses (x, R)."""
    from hexa_pin.checks.dynamics import verify_dynamics
    from hexa_pin.checks.margins import pinocchio_margins, pinocchio_reach
    from hexa_pin.closedchain import constrained as cc
    from hexa_pin.families.hexa.model.pinocchio_model import (
        assemble,
        build_hexa,
        null_space_and_twist_map,
        place_platform,
    )

    geom = Geometry.of(design)
    state = leg_state(geom, x, R)
    J_a = state.J
    parts = _analytic_parts(geom, state)
    M_exact = np.sum(list(parts["exact"].values()), axis=0)
    M_paper = np.sum(list(parts["paper"].values()), axis=0)
    J_fd = fd_jacobian(design, x, R)

    hexa = build_hexa(design)
    chain = hexa.chain
    names = [chain.model.names[j] for j in range(chain.model.njoints)]
    groups = {
        "platform": [j for j, s in enumerate(names) if s == "platform_joint"],
        "arms": [j for j, s in enumerate(names) if s.startswith("motor_")],
        "rods": [j for j, s in enumerate(names) if s.endswith("_b")],
    }
    qs = assemble(hexa, x, R)
    n = len(x)
    J_p, M_p, closure = np.empty((n, 6, 6)), np.empty((n, 6, 6)), np.empty(n)
    fwd, energy = np.empty(n), np.empty(n)
    body = {g: np.empty((n, 6, 6)) for g in groups}
    zero_v = np.zeros(chain.model.nv)
    for k, q in enumerate(qs):
        closure[k] = np.max(np.abs(cc.closure_residual(chain, q)))
        S, twist = null_space_and_twist_map(hexa, q)
        J_p[k] = np.linalg.inv(twist)
        M_p[k] = cc.reduced_mass(chain, q, S)
        per_body = cc.body_reduced_masses(chain, q, S)
        for g, joints in groups.items():
            body[g][k] = per_body[joints].sum(axis=0)
        responses = np.stack(
            [
                cc.constrained_accelerations(
                    chain, q, zero_v, cc.actuated_torque_vector(chain, e), with_gravity=False
                )[chain.actuated_v]
                for e in np.eye(6)
            ],
            axis=-1,
        )
        fwd[k] = rel_err(responses, np.linalg.inv(M_exact[k]))
        rate = rng.normal(size=6)
        ke_pin = cc.kinetic_energy(chain, q, S @ rate)
        energy[k] = abs(0.5 * rate @ M_exact[k] @ rate - ke_pin) / ke_pin
        if progress is not None:
            progress(1)
    scale = np.max(np.abs(M_p), axis=(-1, -2))
    limits = ConstraintLimits()
    margins_p = pinocchio_margins(hexa, qs, limits)
    margins_a = pose_margins(geom, state, limits)
    # the same poses lifted beyond every rod's reach: the model's reach needs no closed legs
    lifted = x + np.array([0.0, 0.0, design.l1 + design.l2])
    reach_p = pinocchio_reach(hexa, place_platform(hexa, lifted, R))
    reach_a = pose_margins(geom, leg_state(geom, lifted, R), limits)["reach"]
    # own generator: the random motions must not shift the main run's random stream
    inv_dyn, power = verify_dynamics(hexa, x, R, rng.spawn(1)[0])

    def worst_diff(keys: Sequence[str]) -> Array:
        return np.max([np.abs(margins_p[k] - margins_a[k]) for k in keys], axis=0)

    def dep(model: str) -> dict[str, Array]:
        return {
            g: np.max(np.abs(parts[model][g] - body[g]), axis=(-1, -2)) / scale for g in groups
        }

    return PoseErrors(
        jacobian=rel_err(J_a, J_p),
        jacobian_fd=rel_err(J_fd, J_a),
        mass_exact=rel_err(M_exact, M_p),
        mass_paper=rel_err(M_paper, M_p),
        forward_dynamics=fwd,
        energy=energy,
        closure=closure,
        reach=np.maximum(worst_diff(["reach"]),
                         np.abs(reach_p - reach_a) / np.maximum(1.0, np.abs(reach_a))),
        joint_angles=worst_diff(["universal_joint", "spherical_joint"]),
        clearances=worst_diff(["rod_clearance", "arm_clearance"]),
        inverse_dynamics=inv_dyn,
        power_balance=power,
        departures_paper=dep("paper"),
        departures_exact=dep("exact"),
    )
