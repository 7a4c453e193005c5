"""The Hexa as a Pinocchio closed chain: build from the URDF, assemble poses, J and M.

`build_hexa` renders the URDF of a design (from the string, no temp file) and adds the six
closures of its closures spec. `assemble` turns a platform pose into the full configuration
q through the analytic IK: motor angles, universal-joint angles from each rod's direction
(see the header of `models/hexa.urdf.xacro`), and the platform free-flyer. Everything
downstream (J, Sᵀ M S, dynamics) is the generic `constrained` module.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from hexa_pin.closedchain import constrained as cc

# the generic part lives in closedchain.loading; in_base_axes stays importable from here
from hexa_pin.closedchain.loading import chain_from_urdf_text
from hexa_pin.closedchain.loading import in_base_axes as in_base_axes
from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.kinematics import (
    LegState,
    as_geometry,
    check_positions,
    check_rotations,
    leg_state,
    require_regular,
)
from hexa_pin.families.hexa.loads import DEFAULT_MOUNT
from hexa_pin.families.hexa.model.closures import (
    LEG_NUMBERS,
    ClosureSpec,
    hexa_closures,
    parse_closures,
)
from hexa_pin.families.hexa.model.urdf import closures_path_for, render_urdf
from hexa_pin.io.inputs import MAX_TEXT_BYTES, MAX_YAML_BYTES, read_text

Array = NDArray[np.float64]
PLATFORM_FRAME = "platform"
PLATFORM_JOINT = "platform_joint"
BASE_FRAME = "base"


def chain_from_urdf(urdf: str, spec: ClosureSpec) -> cc.ClosedChain:
    """A closed chain from URDF text and a closures spec (any mechanism, not only Hexa),
    in the axes of its `base` frame where it has one (`in_base_axes`)."""
    pairs = [(c.frame_a, c.frame_b) for c in spec.closures]
    return chain_from_urdf_text(urdf, pairs, spec.actuated_joints, BASE_FRAME)


def chain_from_files(urdf_path: Path) -> cc.ClosedChain:
    """Load `X.urdf` and the `X.closures.yaml` beside it."""
    urdf_path = Path(urdf_path)
    yaml_path = closures_path_for(urdf_path)
    try:
        urdf = read_text(urdf_path, "URDF", MAX_TEXT_BYTES)
        text = read_text(yaml_path, "closures file", MAX_YAML_BYTES)
    except OSError as exc:
        raise ModelFileError(f"cannot read {exc.filename}: {exc.strerror}") from None
    return chain_from_urdf(urdf, parse_closures(text, source=yaml_path.name))


@dataclass
class HexaModel:
    """A design's Pinocchio model with the indices assembly needs."""

    design: Design
    chain: cc.ClosedChain
    motor_q: NDArray[np.intp]  # (6,)
    ujoint_a_q: NDArray[np.intp]
    ujoint_b_q: NDArray[np.intp]
    platform_q: int  # first of 7: x, y, z, quaternion (x, y, z, w)
    platform_v: int  # first of 6: v, ω in the platform's LOCAL axes
    platform_frame: int
    leg_rotations: Array  # (6, 3, 3) motor frame axes (e_i, z, h_i) in base axes

    @property
    def model(self) -> pin.Model:
        return self.chain.model

    def neutral(self) -> Array:
        return np.array(pin.neutral(self.model))


def build_hexa(design: Design, mount: str = DEFAULT_MOUNT) -> HexaModel:
    """Render the URDF of `design` mounted as `mount` and build the closed-chain Pinocchio
    model in base axes (`in_base_axes`); its gravity is the one the file's mount gives under
    Pinocchio's default (`hexa_pin.families.hexa.loads.MOUNT_GRAVITY`; ceiling: +9.81 along base
    z)."""
    chain = chain_from_urdf(render_urdf(design, mount), hexa_closures(design))
    m = chain.model

    def q_index(name: str) -> int:
        return int(m.joints[m.getJointId(name)].idx_q)

    motor_ids = [m.getJointId(f"motor_{i}") for i in LEG_NUMBERS]
    ff = m.joints[m.getJointId(PLATFORM_JOINT)]
    return HexaModel(
        design=design,
        chain=chain,
        motor_q=np.array([q_index(f"motor_{i}") for i in LEG_NUMBERS]),
        ujoint_a_q=np.array([q_index(f"ujoint_{i}_a") for i in LEG_NUMBERS]),
        ujoint_b_q=np.array([q_index(f"ujoint_{i}_b") for i in LEG_NUMBERS]),
        platform_q=int(ff.idx_q),
        platform_v=int(ff.idx_v),
        platform_frame=int(m.getFrameId(PLATFORM_FRAME)),
        leg_rotations=np.stack([m.jointPlacements[j].rotation for j in motor_ids]),
    )


def _rot_z(angle: Array) -> Array:
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros((*np.shape(angle), 3, 3))
    out[..., 0, 0], out[..., 0, 1], out[..., 1, 0], out[..., 1, 1] = c, -s, s, c
    out[..., 2, 2] = 1.0
    return out


def ujoint_angles(hexa: HexaModel, state: LegState) -> tuple[Array, Array]:
    """Universal-joint angles (a, b) (..., 6) that point each rod along λ_i.

    In arm axes the rod direction is Rz(a) Ry(b) x = (cos a cos b, sin a cos b, -sin b).
    """
    n = state.lam / np.linalg.norm(state.lam, axis=-1, keepdims=True)
    arm = hexa.leg_rotations @ _rot_z(state.theta)  # (..., 6, 3, 3)
    n_arm = np.einsum("...ji,...j->...i", arm, n)
    a = np.arctan2(n_arm[..., 1], n_arm[..., 0])
    b = -np.arcsin(np.clip(n_arm[..., 2], -1.0, 1.0))
    return a, b


def assemble(hexa: HexaModel, positions: ArrayLike, rotations: ArrayLike | None = None) -> Array:
    """Configurations (..., nq) of platform poses through the analytic IK.

    Raises `UnreachablePoseError` / `SingularPoseError` like the analytic kinematics.
    """
    g = as_geometry(hexa.design)
    x = check_positions(positions)
    state = leg_state(g, x, rotations)
    require_regular(state, g, x)
    a, b = ujoint_angles(hexa, state)
    q = _with_platform(hexa, x, state.rotation)
    q[..., hexa.motor_q] = state.theta
    q[..., hexa.ujoint_a_q] = a
    q[..., hexa.ujoint_b_q] = b
    return q


def place_platform(
    hexa: HexaModel, positions: ArrayLike, rotations: ArrayLike | None = None
) -> Array:
    """Configurations (..., nq) with the platform at the poses and the legs at rest, open:
    for what needs only the platform's placement (the reach margin), reachable or not."""
    x = check_positions(positions)
    return _with_platform(hexa, x, check_rotations(rotations, x.shape[:-1]))


def _with_platform(hexa: HexaModel, x: Array, rotation: Array) -> Array:
    from scipy.spatial.transform import Rotation

    q = np.broadcast_to(hexa.neutral(), (*x.shape[:-1], hexa.model.nq)).copy()
    k = hexa.platform_q
    q[..., k : k + 3] = x
    rot = np.broadcast_to(rotation, (*x.shape[:-1], 3, 3)).reshape(-1, 3, 3)
    q[..., k + 3 : k + 7] = Rotation.from_matrix(rot).as_quat().reshape(*x.shape[:-1], 4)
    return q


def platform_pose(hexa: HexaModel, q: Array) -> tuple[Array, Array]:
    """(position (3,), rotation (3, 3)) of the platform in q."""
    k = hexa.platform_q
    quat = pin.Quaternion(np.asarray(q[k + 3 : k + 7]))  # coeffs order x, y, z, w
    return np.array(q[k : k + 3]), np.array(quat.toRotationMatrix())


def forward_kinematics(
    hexa: HexaModel, theta: ArrayLike, q0: Array | None = None
) -> tuple[Array, Array]:
    """Platform pose for motor angles (6,) by projection with the motors locked.

    Starts from q0 (default: the assembled workspace centre, z = 0.3 m); raises
    `ConvergenceError` when the projection fails.
    """
    th = np.asarray(theta, dtype=float)
    start = assemble(hexa, [0.0, 0.0, 0.3]) if q0 is None else np.array(q0, dtype=float)
    start[hexa.motor_q] = th
    q = cc.project(hexa.chain, start, locked_v=hexa.chain.actuated_v)
    return platform_pose(hexa, q)


def platform_twist_map(hexa: HexaModel, q: Array, S: Array) -> Array:
    """[v of platform centre; ω] in base axes per unit actuated rate (6, 6) = J⁻¹."""
    return cc.frame_twist_map(hexa.chain, q, S, hexa.platform_frame)


def null_space_and_twist_map(hexa: HexaModel, q: Array) -> tuple[Array, Array]:
    """S (nv, 6) of the actuated rates and the platform's twist map S's rates give (6, 6)
    = J⁻¹ at q, from one pass of the joint Jacobians."""
    S, Jf = cc.null_space_and_frame_jacobian(hexa.chain, q, hexa.platform_frame)
    return S, Jf @ S


def pinocchio_jacobian_and_mass(
    design: Design | HexaModel, positions: ArrayLike, rotations: ArrayLike | None = None
) -> tuple[Array, Array]:
    """The Pinocchio route to J (N, 6, 6) and M (N, 6, 6) at N poses.

    J = (platform twist map)⁻¹ from the closures' null space, M = Sᵀ M_tree S. A Design is
    built into a model first (`build_hexa`); pass the model to score more poses without that.
    """
    hexa = design if isinstance(design, HexaModel) else build_hexa(design)
    return jacobian_and_mass_at(hexa, assemble(hexa, positions, rotations))


def jacobian_and_mass_at(hexa: HexaModel, configurations: ArrayLike) -> tuple[Array, Array]:
    """J (N, 6, 6) and M (N, 6, 6) at assembled configurations (N, nq)."""
    qs = np.asarray(configurations, dtype=float).reshape(-1, hexa.model.nq)
    twist = np.empty((len(qs), 6, 6))
    M = np.empty((len(qs), 6, 6))
    for k, q in enumerate(qs):
        S, twist[k] = null_space_and_twist_map(hexa, q)
        M[k] = cc.reduced_mass(hexa.chain, q, S)
    return np.linalg.inv(twist).astype(float, copy=False), M
