"""The design constraints measured on the Pinocchio model: a check of
`hexa_pin.families.hexa.constraints`.

The analytic margins come from the IK's points (base joint, elbow, platform joint). Here
the same margins come from the model a user gets: joint angles from the frames of the
assembled configuration (arm and rod links run along their local x, the platform's normal
is its -z), and link clearances from coal's distances between the links' collision shapes,
placed by Pinocchio. The URDF gives a link a solid cylinder; the constraint is on the
distance between two link axes against the link diameter, which is the distance between
capsules of the link's radius on those axes, so each cylinder is swapped for that capsule,
same radius, axis and placement. Reach comes from the model's points as well: the elbow
turns on a circle about the motor axis, and a rod of length l2 reaches the platform joint P
from it iff |P - U|² = l2² has a solution on that circle, which needs only the platform's
placement, not closed legs, so it is measured at unreachable poses too (`place_platform`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa.constraints import ALL_PAIRS, ConstraintLimits, joint_angle_margins
from hexa_pin.families.hexa.model.closures import LEG_NUMBERS
from hexa_pin.families.hexa.model.pinocchio_model import PLATFORM_JOINT, HexaModel
from hexa_pin.families.hexa.model.urdf import render_urdf

Array = NDArray[np.float64]


@dataclass(frozen=True)
class LinkCollisions:
    """The arms' and rods' capsules of one model, and the link pairs checked (Pinocchio's
    mutable geometry objects)."""

    geometry: pin.GeometryModel
    data: pin.GeometryData
    rod_pairs: slice  # of the collision pairs, in `limits.rod_pairs` order
    arm_pairs: slice  # empty unless `limits.check_arms`


def link_collisions(hexa: HexaModel, limits: ConstraintLimits) -> LinkCollisions:
    """Capsules for the URDF's arm and rod cylinders, with the pairs `limits` checks."""
    geometry = pin.buildGeomFromUrdfString(hexa.model, render_urdf(hexa.design), pin.COLLISION)
    ids = {}
    for k, obj in enumerate(geometry.geometryObjects):
        link = obj.name.rsplit("_", 1)[0]  # Pinocchio names a link's k-th shape `link_k`
        if not link.startswith(("arm_", "rod_")):
            continue
        shape = obj.geometry
        if not isinstance(shape, coal.Cylinder):
            raise ModelFileError(f"collision shape of {link} is {type(shape).__name__}, "
                                 "expected the cylinder the xacro writes")
        obj.geometry = coal.Capsule(shape.radius, 2.0 * shape.halfLength)
        ids[link] = k
    arm_pairs = ALL_PAIRS if limits.check_arms else ()
    for kind, pairs in (("rod", limits.rod_pairs), ("arm", arm_pairs)):
        for i, j in pairs:
            geometry.addCollisionPair(
                pin.CollisionPair(ids[f"{kind}_{LEG_NUMBERS[i]}"], ids[f"{kind}_{LEG_NUMBERS[j]}"])
            )
    n_rod = len(limits.rod_pairs)
    return LinkCollisions(
        geometry=geometry,
        data=geometry.createData(),
        rod_pairs=slice(0, n_rod),
        arm_pairs=slice(n_rod, n_rod + len(arm_pairs)),
    )


def pinocchio_margins(
    hexa: HexaModel,
    qs: ArrayLike,
    limits: ConstraintLimits | None = None,
    collisions: LinkCollisions | None = None,
) -> dict[str, Array]:
    """Every constraint margin but the singularity limits, (N,) at configurations qs (N, nq).

    Same keys, units and worst-over-legs/pairs reduction as `constraints.pose_margins`.
    `reach` holds for any configuration that places the platform (`place_platform`; for
    reach alone, `pinocchio_reach`), the others only for assembled ones. Pass `collisions`
    (built for the same limits) to score more poses without building the capsules again.
    """
    limits = limits or ConstraintLimits()
    col = collisions or link_collisions(hexa, limits)
    results = col.data.distanceResults
    n = len(np.asarray(qs).reshape(-1, hexa.model.nq))
    dist = np.empty((n, len(results)))

    def distances(k: int, q: Array, data: pin.Data) -> None:
        pin.computeDistances(hexa.model, data, col.geometry, col.data, q)  # runs FK
        dist[k] = np.fromiter((r.min_distance for r in results), float, len(results))

    rotations, origins = _placements(hexa, qs, distances)
    n_arm, n_rod = rotations[:, :6, :, 0], rotations[:, 6:12, :, 0]
    n_plate = -rotations[:, 12, :, 2]
    out = {"reach": reach_margins(hexa, rotations, origins).min(axis=-1)}
    out.update(joint_angle_margins(n_arm, n_rod, n_plate, limits))
    out["rod_clearance"] = dist[:, col.rod_pairs].min(axis=-1)
    if limits.check_arms:
        out["arm_clearance"] = dist[:, col.arm_pairs].min(axis=-1)
    return out


def pinocchio_reach(hexa: HexaModel, qs: ArrayLike) -> Array:
    """The reach margin (N,) alone, worst over the legs, at configurations that place the
    platform (`place_platform`): forward kinematics only, no collision shapes."""

    def kinematics(k: int, q: Array, data: pin.Data) -> None:
        pin.forwardKinematics(hexa.model, data, q)

    return reach_margins(hexa, *_placements(hexa, qs, kinematics)).min(axis=-1)


def _placements(
    hexa: HexaModel, qs: ArrayLike, at_pose: Callable[[int, Array, pin.Data], None]
) -> tuple[Array, Array]:
    """Rotations (N, 13, 3, 3) and origins (N, 13, 3) of the joints whose frames carry the
    margins (motors, rods, platform: `reach_margins`' order) after `at_pose(k, q, data)`,
    which must run forward kinematics, at each configuration."""
    m = hexa.model
    data = m.createData()
    joints = [m.getJointId(f"motor_{i}") for i in LEG_NUMBERS]
    joints += [m.getJointId(f"ujoint_{i}_b") for i in LEG_NUMBERS]
    joints.append(m.getJointId(PLATFORM_JOINT))
    q_all = np.asarray(qs, dtype=float).reshape(-1, m.nq)
    homogeneous = np.empty((len(q_all), len(joints), 4, 4))
    placements = data.oMi
    # element by element, one 4 x 4 matrix per joint: half the time of reading its rotation
    # and translation apart, and a quarter less than going through lists
    for k, q in enumerate(q_all):
        at_pose(k, q, data)
        for f, j in enumerate(joints):
            homogeneous[k, f] = placements[j].homogeneous
    return homogeneous[..., :3, :3], homogeneous[..., :3, 3]


def reach_margins(hexa: HexaModel, rotations: Array, origins: Array) -> Array:
    """1 - |cos| (..., 6) of the elbow angle that closes each leg, from the placements
    (..., 13, 3, 3) and (..., 13, 3) of the motor joints, the rods' joints (at the elbows)
    and the platform joint, in that order; < 0 where no angle closes it.

    The elbow U turns on a circle of centre C and radius r about the motor axis h; the rod
    reaches P where |P - U|² = l2², i.e. where the cosine of the angle between U - C and the
    in-plane part (length ρ) of w = P - C is (|w|² + r² - l2²) / (2 r ρ).
    """
    m = hexa.model
    tips = np.stack(
        [m.frames[m.getFrameId(f"rod_tip_{i}")].placement.translation for i in LEG_NUMBERS]
    )
    anchors = np.stack(
        [m.frames[m.getFrameId(f"platform_anchor_{i}")].placement.translation for i in LEG_NUMBERS]
    )
    base, axis = origins[..., :6, :], rotations[..., :6, :, 2]  # motors turn about local z
    elbow = origins[..., 6:12, :]
    anchor = origins[..., 12, None, :] + np.einsum("...ij,lj->...li", rotations[..., 12, :, :],
                                                   anchors)
    rod_length = np.linalg.norm(tips, axis=-1)  # the tip's offset from the rod's own joint

    def along(v: Array) -> Array:
        return np.einsum("...k,...k->...", v, axis)[..., None] * axis

    centre = base + along(elbow - base)
    w = anchor - centre
    r = np.linalg.norm(elbow - centre, axis=-1)
    rho = np.linalg.norm(w - along(w), axis=-1)
    cosine = (np.einsum("...k,...k->...", w, w) + r**2 - rod_length**2) / (2.0 * r * rho)
    return 1.0 - np.abs(cosine)
