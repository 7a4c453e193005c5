"""MJCF (MuJoCo XML) of a Hexa design, written straight from the design's numbers.

The robot is written in an assembled pose (default: the workspace centre, identity rotation)
as one tree under a single top-level body `base`, because Pinocchio's MJCF parser reads only
the first top-level body and both MuJoCo and Pinocchio take the `connect` anchors of the
second body from that reference pose. Per leg: a body `arm_i` on the motor hinge `motor_i`
(its `ref` is the assembled motor angle, so MuJoCo's qpos is the paper's θ_i), then a body
`rod_i` carrying both universal-joint hinges, `ujoint_i_a` about h_i and `ujoint_i_b` normal
to h_i and the rod, applied in that order. Two joints in one body avoid the massless cross
link, which MuJoCo would refuse (moving bodies need mass). The platform hangs from `base`
on three slides and a ball joint (MuJoCo allows a free joint only at top level), and six
`<equality><connect>` elements tie each rod tip to its spherical joint on the platform.

Every inertial is written explicitly (`inertiafromgeom="false"`): geoms are only visual,
never collide, and carry no mass. Gravity is MuJoCo's default, -9.81 along world z (z up, as
REP 103 has it for the URDF); the mount places the base body in the world: `ceiling` turns it
by pi about x (quat 0 1 0 0, exact), so base z points down and gravity is +9.81 along base z,
the package's default (`hexa_pin.families.hexa.loads.MOUNT_GRAVITY`); `floor` leaves it as the
world.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from hexa_pin.families.hexa.design import LEGS, Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import (
    check_positions,
    check_rotations,
    leg_state,
    require_regular,
)
from hexa_pin.families.hexa.loads import DEFAULT_MOUNT, check_mount

Array = NDArray[np.float64]

#: The default reference pose: the centre of the paper's workspace [m].
DEFAULT_REFERENCE = (0.0, 0.0, 0.30)
#: The base body's orientation in the world (w, x, y, z) per mount: world z up.
MOUNT_QUAT = {"ceiling": (0.0, 1.0, 0.0, 0.0), "floor": (1.0, 0.0, 0.0, 0.0)}



def _f(values: ArrayLike) -> str:
    """Numbers at full double precision, so the file carries the design exactly."""
    return " ".join(repr(float(v)) for v in np.ravel(values))


def _unit(v: Array) -> Array:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def cylinder_inertia_tensor(transverse: float, axial: float, axis: Array) -> Array:
    """Inertia (3, 3) of a body symmetric about the unit `axis`, about its centre."""
    a = np.outer(axis, axis)
    return transverse * (np.eye(3) - a) + axial * a


def _fullinertia(tensor: Array) -> str:
    i = tensor
    return _f([i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]])


def _quat_wxyz(rotation: Array) -> Array:
    x, y, z, w = Rotation.from_matrix(rotation).as_quat()
    return np.array([w, x, y, z])


@dataclass(frozen=True)
class AssembledPose:
    """The joint values of one assembled configuration, in the MJCF's joint conventions.

    `motor` (6,) θ_i [rad] (MuJoCo's qpos and Pinocchio's q alike: both honour `ref`),
    `ujoint` (6, 2) the universal joint's two angles [rad] from the reference, `slide` (3,)
    the platform's displacement [m] in its reference axes, `ball_wxyz` (4,) its rotation
    from the reference orientation.
    """

    motor: Array
    ujoint: Array
    slide: Array
    ball_wxyz: Array


@dataclass(frozen=True)
class _Reference:
    position: Array
    rotation: Array
    theta: Array
    U: Array
    P: Array
    rod_dir: Array  # n_i, unit, U_i -> P_i
    u_axis: Array  # second U-joint axis, h_i × n_i normalised


def _reference(design: Design, position: ArrayLike, rotation: ArrayLike | None) -> _Reference:
    x = check_positions(position).reshape(3)
    R = np.array(check_rotations(rotation, ()), dtype=float)
    geom = Geometry.of(design)
    state = leg_state(geom, x, R)
    require_regular(state, geom, x)
    n = _unit(state.lam)
    u = _unit(np.cross(design.hinge_axes, n))
    return _Reference(x, R, state.theta, state.U, state.P, n, u)


def mjcf_string(
    design: Design,
    position: ArrayLike = DEFAULT_REFERENCE,
    rotation: ArrayLike | None = None,
    model_name: str = "hexa",
    mount: str = DEFAULT_MOUNT,
) -> str:
    """The MJCF text of `design` assembled at the platform pose (position [m], rotation in
    base axes), its base placed in the world as `mount` ("ceiling" or "floor").

    Raises `UnreachablePoseError` / `SingularPoseError` if the pose cannot be assembled,
    `InvalidInputError` for an unknown mount.
    """
    quat = MOUNT_QUAT[check_mount(mount)]
    ref = _reference(design, position, rotation)
    B, h, e = design.base_points, design.hinge_axes, design.arm_directions
    r = design.link_radius
    arm_t, arm_a = design.cylinder_inertia(design.l1)
    rod_t, rod_a = design.cylinder_inertia(design.l2)
    base_mass = design.density * np.pi * design.r_B**2 * design.plate_thickness
    base_t = base_mass * (3.0 * design.r_B**2 + design.plate_thickness**2) / 12.0
    lines = [
        f'<mujoco model="{model_name}">',
        "  <!-- hexa-pin export; gamma = "
        + ", ".join(f"{v:.10g}" for v in design.gamma)
        + f"; layout {design.layout}, mode {design.mode} -->",
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        '  <option jacobian="dense"/>  <!-- gravity: the default, -9.81 along world z -->',
        "  <default>",
        '    <geom contype="0" conaffinity="0" group="1"/>',
        "  </default>",
        "  <worldbody>",
        f'    <body name="base" quat="{_f(quat)}">  <!-- mount: {mount} -->',
        "      <!-- the base is fixed: its mass never enters the dynamics -->",
        f'      <inertial pos="0 0 0" mass="{_f(base_mass)}" '
        f'diaginertia="{_f([base_t, base_t, base_mass * design.r_B**2 / 2.0])}"/>',
        f'      <geom name="base_plate" type="cylinder" size="{_f([design.r_B, r])}" '
        f'pos="0 0 {_f(-r)}" rgba="0.5 0.5 0.55 1"/>',
    ]
    for i in LEGS:
        arm_dir = np.cos(ref.theta[i]) * e[i] + np.sin(ref.theta[i]) * np.array([0.0, 0, 1])
        arm_vec = ref.U[i] - B[i]
        rod_vec = ref.P[i] - ref.U[i]
        rod_inertia = cylinder_inertia_tensor(rod_t, rod_a, ref.rod_dir[i])
        k = i + 1
        lines += [
            f'      <body name="arm_{k}" pos="{_f(B[i])}">',
            f'        <joint name="motor_{k}" type="hinge" axis="{_f(h[i])}" '
            f'ref="{_f(ref.theta[i])}"/>',
            f'        <inertial pos="{_f(arm_vec / 2)}" mass="{_f(design.arm_mass)}" '
            f'fullinertia="{_fullinertia(cylinder_inertia_tensor(arm_t, arm_a, arm_dir))}"/>',
            f'        <geom name="arm_{k}" type="capsule" size="{_f(r)}" '
            f'fromto="0 0 0 {_f(arm_vec)}" rgba="0.2 0.4 0.8 1"/>',
            f'        <body name="rod_{k}" pos="{_f(arm_vec)}">',
            f'          <joint name="ujoint_{k}_a" type="hinge" axis="{_f(h[i])}"/>',
            f'          <joint name="ujoint_{k}_b" type="hinge" axis="{_f(ref.u_axis[i])}"/>',
            f'          <inertial pos="{_f(rod_vec / 2)}" mass="{_f(design.rod_mass)}" '
            f'fullinertia="{_fullinertia(rod_inertia)}"/>',
            f'          <geom name="rod_{k}" type="capsule" size="{_f(0.6 * r)}" '
            f'fromto="0 0 0 {_f(rod_vec)}" rgba="0.85 0.45 0.1 1"/>',
            "        </body>",
            "      </body>",
        ]
    lines += [
        f'      <body name="platform" pos="{_f(ref.position)}" '
        f'quat="{_f(_quat_wxyz(ref.rotation))}">',
        '        <joint name="platform_x" type="slide" axis="1 0 0"/>',
        '        <joint name="platform_y" type="slide" axis="0 1 0"/>',
        '        <joint name="platform_z" type="slide" axis="0 0 1"/>',
        '        <joint name="platform_ball" type="ball"/>',
        f'        <inertial pos="0 0 0" mass="{_f(design.platform_mass)}" '
        f'fullinertia="{_fullinertia(design.platform_inertia)}"/>',
        f'        <geom name="platform" type="cylinder" '
        f'size="{_f([design.r_P, design.plate_thickness / 2])}" rgba="0.3 0.7 0.3 1"/>',
        '        <site name="platform_centre" pos="0 0 0"/>',
        "      </body>",
        "    </body>",
        "  </worldbody>",
        "  <equality>",
    ]
    for i in LEGS:
        lines.append(
            f'    <connect name="closure_{i + 1}" body1="rod_{i + 1}" body2="platform" '
            f'anchor="{_f(ref.P[i] - ref.U[i])}"/>'
        )
    lines += ["  </equality>", "  <actuator>"]
    lines += [f'    <motor name="motor_{k}" joint="motor_{k}"/>' for k in range(1, 7)]
    lines += ["  </actuator>", "</mujoco>", ""]
    return "\n".join(lines)


def assembled_pose(
    design: Design,
    position: ArrayLike,
    rotation: ArrayLike | None = None,
    reference_position: ArrayLike = DEFAULT_REFERENCE,
    reference_rotation: ArrayLike | None = None,
) -> AssembledPose:
    """Joint values that assemble the MJCF written at the reference pose at a new pose.

    The universal joint turns the rod by Rot(h, a) Rot(u₀, b) relative to the arm; with the
    rod direction n₀ = cos φ₀ h + sin φ₀ w (w ⊥ h) at the reference and n_a, the new rod
    direction seen from the arm, b = acos(h·n_a) - φ₀ and a = atan2(u₀·n_a, w·n_a).
    """
    ref = _reference(design, reference_position, reference_rotation)
    new = _reference(design, position, rotation)
    h = design.hinge_axes
    slide = ref.rotation.T @ (new.position - ref.position)
    ball = _quat_wxyz(ref.rotation.T @ new.rotation)
    ujoint = np.zeros((6, 2))
    for i in LEGS:
        # undo the arm's turn about h_i to see the rod from the arm
        arm_turn = Rotation.from_rotvec(h[i] * (new.theta[i] - ref.theta[i]))
        n_a = arm_turn.inv().apply(new.rod_dir[i])
        w = _unit(ref.rod_dir[i] - (ref.rod_dir[i] @ h[i]) * h[i])
        phi0 = np.arccos(np.clip(ref.rod_dir[i] @ h[i], -1.0, 1.0))
        phi = np.arccos(np.clip(n_a @ h[i], -1.0, 1.0))
        ujoint[i] = (np.arctan2(ref.u_axis[i] @ n_a, w @ n_a), phi - phi0)
    return AssembledPose(new.theta, ujoint, slide, ball)
