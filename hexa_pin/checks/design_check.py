"""Every per-pose check of one design (what `verify` runs for each design; see its doc).

The rows every closed chain has come from the battery (`hexa_pin.closedchain.battery`) run
on the Hexa's analytic model (`hexa_pin.families.hexa.battery_model`) at the design's
poses, on the URDF and `robot.yaml` the design renders: closure, J and its finite
differences, M, energy, inverse and forward dynamics, power balance. The Hexa's own rows
then use the battery's assemblies: the paper's M, the departures by body group, the
constraint margins, and the payload in the inverse dynamics (`PAYLOAD_POSES` poses).
"""

from __future__ import annotations

import dataclasses
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.closedchain.report import rel_err
from hexa_pin.errors import VerificationError
from hexa_pin.families.hexa.constraints import ConstraintLimits, pose_margins
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.mass_matrix import mass_matrix_from_state

Array = NDArray[np.float64]

#: Poses per design whose inverse dynamics is checked with `VERIFY_PAYLOAD` on the platform
#: (alternately ceiling- and floor-mounted): the protocol's torques take no payload, and a
#: payload's terms are the same formula at every pose.
PAYLOAD_POSES = 4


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
    inverse_dynamics: Array  # the battery's, and with the payload (`PAYLOAD_POSES`)
    power_balance: Array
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


def _battery(hexa: Any, x: Array, R: Array, rng: np.random.Generator,
             progress: Callable[[int], object] | None) -> tuple[dict[str, Array], Any]:
    """The battery's errors per row (N,) at the poses, and its references (`References`)."""
    from hexa_pin.closedchain import assembly as asm
    from hexa_pin.closedchain import pinocchio_route as pr
    from hexa_pin.closedchain.loading import load_closed_chain
    from hexa_pin.closedchain.tolerances import FD_STEP
    from hexa_pin.families.hexa.battery_model import HexaBatteryModel, battery_outputs
    from hexa_pin.families.hexa.model.pinocchio_model import assemble

    with tempfile.TemporaryDirectory(prefix="hexa-pin-verify-") as folder:
        # files only the battery reads, gone after it: no yourdfpy check, no lock or fsync
        outputs = battery_outputs(hexa.design, Path(folder), check=False)
        for file in outputs:
            file.path.write_bytes(file.data)
        model = HexaBatteryModel(hexa.design, outputs[0].path, outputs[-1].path)
        chain = load_closed_chain(model.urdf, model.closures, model.base_frame)
    mech = asm.mechanism(chain, model.platform_frame, model.dof)
    # the design's working mode at each pose (its closed-form assembly): the branch
    # Pinocchio's own assembly keeps there, whatever path joins the poses
    q_ref = assemble(hexa, x, R)
    refs = pr.references(model, mech, q_ref, x, R, rng, progress)
    errors = pr.model_errors(model, mech, refs, x, R, FD_STEP)
    out = {}
    for name, (err, _) in errors.items():
        assert err is not None  # the Hexa's model gives every method
        out[name] = err
    return out, refs


def _body_groups(names: Sequence[str]) -> dict[str, list[int]]:
    return {
        "platform": [j for j, s in enumerate(names) if s == "platform_joint"],
        "arms": [j for j, s in enumerate(names) if s.startswith("motor_")],
        "rods": [j for j, s in enumerate(names) if s.endswith("_b")],
    }


def check_design(
    design: Design, x: Array, R: Array, rng: np.random.Generator,
    progress: Callable[[int], object] | None = None,
) -> PoseErrors:
    """All per-pose checks of one design at regular poses x (N, 3) [m], R (N, 3, 3).

    Raises:
        VerificationError: a pose the battery could not assemble, or a rendered URDF whose
            joints are not the Hexa model's.
    """
    from hexa_pin.checks.margins import pinocchio_margins, pinocchio_reach
    from hexa_pin.closedchain import constrained as cc
    from hexa_pin.families.hexa.model.pinocchio_model import build_hexa, place_platform

    hexa = build_hexa(design)
    battery, refs = _battery(hexa, x, R, rng, progress)
    if not np.all(refs.assembled):
        k = int(np.flatnonzero(~refs.assembled)[0])
        raise VerificationError(f"pose #{k} x={x[k].tolist()} m did not assemble on the "
                                "URDF the design renders")
    chain = hexa.chain
    names = [chain.model.names[j] for j in range(chain.model.njoints)]
    if refs.q.shape[1] != chain.model.nq:
        raise VerificationError("the rendered URDF's joints are not the Hexa model's")
    groups = _body_groups(names)
    geom = Geometry.of(design)
    state = leg_state(geom, x, R)
    parts = _analytic_parts(geom, state)
    M_paper = np.sum(list(parts["paper"].values()), axis=0)
    body = {g: np.empty((len(x), 6, 6)) for g in groups}
    for k, q in enumerate(refs.q):
        per_body = cc.body_reduced_masses(chain, q, cc.null_space_map(chain, q))
        for g, joints in groups.items():
            body[g][k] = per_body[joints].sum(axis=0)
    scale = np.max(np.abs(refs.M), axis=(-1, -2))
    limits = ConstraintLimits()
    margins_p = pinocchio_margins(hexa, refs.q, limits)
    margins_a = pose_margins(geom, state, limits)
    # the same poses lifted beyond every rod's reach: the model's reach needs no closed legs
    lifted = x + np.array([0.0, 0.0, design.l1 + design.l2])
    reach_p = pinocchio_reach(hexa, place_platform(hexa, lifted, R))
    reach_a = pose_margins(geom, leg_state(geom, lifted, R), limits)["reach"]

    def worst_diff(keys: Sequence[str]) -> Array:
        return np.max([np.abs(margins_p[k] - margins_a[k]) for k in keys], axis=0)

    def dep(model: str) -> dict[str, Array]:
        return {g: np.max(np.abs(parts[model][g] - body[g]), axis=(-1, -2)) / scale
                for g in groups}

    return PoseErrors(
        jacobian=battery["jacobian"],
        jacobian_fd=battery["jacobian_fd"],
        mass_exact=battery["mass"],
        mass_paper=rel_err(M_paper, refs.M),
        forward_dynamics=battery["forward_dynamics"],
        energy=battery["energy"],
        closure=battery["closure"],
        reach=np.maximum(worst_diff(["reach"]),
                         np.abs(reach_p - reach_a) / np.maximum(1.0, np.abs(reach_a))),
        joint_angles=worst_diff(["universal_joint", "spherical_joint"]),
        clearances=worst_diff(["rod_clearance", "arm_clearance"]),
        inverse_dynamics=_with_payload(hexa, x, R, rng, battery["inverse_dynamics"]),
        power_balance=battery["power_balance"],
        departures_paper=dep("paper"),
        departures_exact=dep("exact"),
    )


def _with_payload(hexa: Any, x: Array, R: Array, rng: np.random.Generator,
                  errors: Array) -> Array:
    """`errors` with, at the first `PAYLOAD_POSES` poses, the worst of the payload checks
    (`hexa_pin.checks.dynamics.compare_inverse_dynamics`) at random fast motions."""
    from hexa_pin.checks.dynamics import (
        VERIFY_MOTION,
        VERIFY_PAYLOAD,
        compare_inverse_dynamics,
        random_motions,
    )
    from hexa_pin.families.hexa.loads import CEILING_GRAVITY, FLOOR_GRAVITY

    out = np.array(errors, dtype=float)
    k = min(PAYLOAD_POSES, len(x))
    # own generator: the payload's motions must not shift the main run's random stream
    v, w, a, al = random_motions(rng.spawn(1)[0], k, *VERIFY_MOTION.values())
    for idx, gravity in ((np.arange(0, k, 2), CEILING_GRAVITY),
                         (np.arange(1, k, 2), FLOOR_GRAVITY)):
        if idx.size:
            e = compare_inverse_dynamics(hexa, x[idx], v[idx], a[idx], R[idx], w[idx],
                                         al[idx], gravity, VERIFY_PAYLOAD)
            out[idx] = np.maximum(out[idx], np.max([e.torque, e.linear, e.angular], axis=0))
    return out


def paper_mass_errors(design: Design, x: Array, R: Array) -> Array:
    """The paper's M against Sᵀ M S (N,) at poses (x, R): `verify --radius-sweep`'s row."""
    from hexa_pin.closedchain import constrained as cc
    from hexa_pin.families.hexa.model.pinocchio_model import assemble, build_hexa

    hexa = build_hexa(design)
    M_paper = mass_matrix_from_state(Geometry.of(design), leg_state(Geometry.of(design), x, R),
                                     "paper")
    M_p = np.array([cc.reduced_mass(hexa.chain, q, cc.null_space_map(hexa.chain, q))
                    for q in assemble(hexa, x, R)])
    return rel_err(M_paper, M_p)
