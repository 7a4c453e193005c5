"""An exported description package, loaded as each loader's users load it, against the analytic
static motor torques (`hexa_pin.families.hexa.inverse_dynamics.inverse_dynamics` at rest).

Every loader runs on its own defaults, gravity included (-9.81 along world z): the package's
mount (the URDF's `world_joint`, the MJCF's base body) is what must make its torques hexa-pin's
for that mount (`hexa_pin.families.hexa.loads.MOUNT_GRAVITY`). Only the assembled configuration
comes from
hexa-pin (its IK), mapped onto each loader's joints by name.

- Pinocchio: `buildModelFromUrdf(urdf/hexa.urdf)` as is, the closures of `urdf/robot.yaml` as
  3D `RigidConstraintModel`s, τ = Sᵀ g(q) with S the constraints' null space in the motor rates.
- MuJoCo: `MjModel.from_xml_path(mjcf/hexa.xml)`, `mj_inverse` at rest reduced by the null space
  of its equality rows (the closures' forces, whatever MuJoCo made of them, drop out).
- pybullet: `urdf/hexa_legs.urdf` on a fixed base and `urdf/hexa_platform.urdf` free (pybullet
  turns a floating joint into a fixed one), six `JOINT_POINT2POINT` constraints, the motors held
  by position control, stepped to rest; the motors' applied torques. pybullet's default
  constraint solver iterates (sequential impulses, drift corrected by ERP), so its torques
  carry the solver's error (PYBULLET_STEP's note); its Dantzig solver closes them exactly.

The libraries are imported lazily: each is an optional test dependency.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import ArrayLike, NDArray

from hexa_pin.closedchain.constrained import null_space_from_jacobian
from hexa_pin.errors import InvalidInputError, require
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.model.package import LEGS_URDF, MJCF, PLATFORM_URDF, ROBOT_YAML, URDF

Array = NDArray[np.float64]

#: pybullet's time step [s], solver iterations and steps to rest from the assembled pose. Its
#: default solver (sequential impulses) stops at a residual threshold (1e-7) that leaves the
#: motor torques off by up to 5e-3 relative at some poses whatever the iterations; with the
#: threshold 0 and these settings by up to 2.2e-4 radial, 5e-6 tangential (design 60, 16
#: poses tilted up to 10 deg per layout and mount, tools/loader_torques.py).
PYBULLET_STEP = 1e-3
PYBULLET_ITERATIONS = 100
PYBULLET_STEPS = 300
#: pybullet's solvers by the names `pybullet_static_torques` takes: its default, and the
#: direct MLCP solver (Dantzig), which closes the loops to rounding.
PYBULLET_SOLVERS = ("si", "dantzig")


def _configurations(design: Design, x: Array, R: Array) -> tuple[Any, Array]:
    from hexa_pin.families.hexa.model.pinocchio_model import assemble, build_hexa

    hexa = build_hexa(design)
    return hexa.model, assemble(hexa, x, R)


def pinocchio_static_torques(package: Path, design: Design, x: ArrayLike,
                             R: ArrayLike) -> Array:
    """Motor torques (N, 6) [N m] holding the poses (positions (N, 3) [m], rotations (N, 3, 3),
    base axes) from the package's URDF and robot.yaml read by plain Pinocchio."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(Path(package) / URDF))
    spec = yaml.safe_load((Path(package) / ROBOT_YAML).read_text(encoding="utf-8"))
    ours, qs = _configurations(design, np.asarray(x, float), np.asarray(R, float))
    assert list(model.names) == list(ours.names), "the package's joints are not hexa-pin's"
    loops, datas = pin.StdVec_RigidConstraintModel(), pin.StdVec_RigidConstraintData()
    for a, b in spec["closed_loop"]:
        fa, fb = model.frames[model.getFrameId(a)], model.frames[model.getFrameId(b)]
        loops.append(pin.RigidConstraintModel(
            pin.ContactType.CONTACT_3D, model, fa.parentJoint, fa.placement, fb.parentJoint,
            fb.placement, pin.ReferenceFrame.LOCAL))
        datas.append(loops[-1].createData())
    data = model.createData()
    pin.initConstraintDynamics(model, data, loops, datas)
    motors = [model.joints[model.getJointId(n)].idx_v for n in spec["name_mot"]]
    out = np.empty((len(qs), len(motors)))
    for k, q in enumerate(qs):
        pin.forwardKinematics(model, data, q)
        pin.computeJointJacobians(model, data, q)
        for loop, loop_data in zip(loops, datas, strict=True):
            loop.calc(model, data, loop_data)
        G = pin.getConstraintsJacobian(model, data, loops, datas)
        S = null_space_from_jacobian(np.asarray(G), motors)
        out[k] = S.T @ pin.computeGeneralizedGravity(model, data, q)
    return out


def mujoco_static_torques(package: Path, design: Design, x: ArrayLike, R: ArrayLike) -> Array:
    """Motor torques (N, 6) [N m] holding the poses from the package's MJCF in MuJoCo."""
    from hexa_pin.checks.mjcf_agreement import set_mujoco_pose
    from hexa_pin.families.hexa.model.mjcf import assembled_pose

    mujoco: Any = require("mujoco", "mujoco", "the MuJoCo loader check")
    model = mujoco.MjModel.from_xml_path(str(Path(package) / MJCF))
    model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    data = mujoco.MjData(model)
    xs, Rs = np.asarray(x, float), np.asarray(R, float)
    out = np.empty((len(xs), 6))
    for k in range(len(xs)):
        motors = set_mujoco_pose(model, data, assembled_pose(design, xs[k], Rs[k]))
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        rows = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
        G = np.asarray(data.efc_J).reshape(data.nefc, model.nv)[rows]
        data.qacc[:] = 0.0
        mujoco.mj_inverse(model, data)
        out[k] = null_space_from_jacobian(G, motors).T @ data.qfrc_inverse
    return out


def pybullet_static_torques(package: Path, design: Design, x: ArrayLike, R: ArrayLike,
                            steps: int = PYBULLET_STEPS, solver: str = "si") -> Array:
    """Motor torques (N, 6) [N m] holding the poses in pybullet, the two-body way (module doc):
    the motors held at their IK angles, the U joints free, stepped `steps` times with the
    `solver` of PYBULLET_SOLVERS."""
    pb: Any = require("pybullet", "pybullet", "the pybullet loader check")
    if solver not in PYBULLET_SOLVERS:
        raise InvalidInputError(f"solver={solver!r} is not one of {PYBULLET_SOLVERS}")
    xs, Rs = np.asarray(x, float), np.asarray(R, float)
    model, qs = _configurations(design, xs, Rs)
    out = np.empty((len(qs), 6))
    client = pb.connect(pb.DIRECT)
    try:
        for k, q in enumerate(qs):
            out[k] = _pybullet_hold(pb, client, Path(package), model, q, xs[k], Rs[k], steps,
                                    solver)
    finally:
        pb.disconnect(client)
    return out


def _pybullet_hold(pb: Any, client: int, package: Path, model: Any, q: Array, x: Array,
                   R: Array, steps: int, solver: str) -> Array:
    from scipy.spatial.transform import Rotation

    pb.resetSimulation(physicsClientId=client)
    pb.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
    kind = {"si": pb.CONSTRAINT_SOLVER_LCP_SI, "dantzig": pb.CONSTRAINT_SOLVER_LCP_DANTZIG}
    pb.setPhysicsEngineParameter(fixedTimeStep=PYBULLET_STEP,
                                 numSolverIterations=PYBULLET_ITERATIONS,
                                 solverResidualThreshold=0.0,
                                 constraintSolverType=kind[solver], physicsClientId=client)
    flags = pb.URDF_USE_INERTIA_FROM_FILE
    legs = pb.loadURDF(str(package / LEGS_URDF), useFixedBase=True, flags=flags,
                       physicsClientId=client)
    # the platform in the world: its pose in base axes, placed by pybullet's own `base` link
    # (the URDF's world joint, the mount)
    base = next(j for j in range(pb.getNumJoints(legs, physicsClientId=client))
                if pb.getJointInfo(legs, j, physicsClientId=client)[12] == b"base")
    at, turn = pb.getLinkState(legs, base, computeForwardKinematics=1,
                               physicsClientId=client)[4:6]
    to_world = Rotation.from_quat(turn)
    quat = (to_world * Rotation.from_matrix(R)).as_quat()
    platform = pb.loadURDF(str(package / PLATFORM_URDF),
                           basePosition=np.asarray(at) + to_world.apply(x),
                           baseOrientation=quat, flags=flags, physicsClientId=client)
    joints = {pb.getJointInfo(legs, j, physicsClientId=client)[1].decode(): j
              for j in range(pb.getNumJoints(legs, physicsClientId=client))}
    links = {pb.getJointInfo(b, j, physicsClientId=client)[12].decode(): (b, j)
             for b in (legs, platform) for j in range(pb.getNumJoints(b, physicsClientId=client))}
    for name, j in joints.items():
        if model.existJointName(name):
            pb.resetJointState(legs, j, q[model.joints[model.getJointId(name)].idx_q],
                               physicsClientId=client)
    for body in (legs, platform):  # asleep, a body stops short of its rest
        pb.changeDynamics(body, -1, activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
                          physicsClientId=client)
    # the rods' ends overlap the disc at the joints: the two bodies must not collide
    for a in range(-1, pb.getNumJoints(legs, physicsClientId=client)):
        for b in range(-1, pb.getNumJoints(platform, physicsClientId=client)):
            pb.setCollisionFilterPair(legs, platform, a, b, 0, physicsClientId=client)
    motors = [joints[f"motor_{i}"] for i in range(1, 7)]
    passive = [j for n, j in joints.items() if n.startswith("ujoint_")]
    pb.setJointMotorControlArray(legs, passive, pb.VELOCITY_CONTROL, forces=[0.0] * len(passive),
                                 physicsClientId=client)
    theta = [pb.getJointState(legs, j, physicsClientId=client)[0] for j in motors]
    pb.setJointMotorControlArray(legs, motors, pb.POSITION_CONTROL, targetPositions=theta,
                                 forces=[1e3] * 6, physicsClientId=client)
    for i in range(1, 7):
        tip, anchor = links[f"rod_tip_{i}"], links[f"platform_anchor_{i}"]
        pb.createConstraint(tip[0], tip[1], anchor[0], anchor[1], pb.JOINT_POINT2POINT,
                            [0, 0, 0], [0, 0, 0], [0, 0, 0], physicsClientId=client)
    for _ in range(steps):
        pb.stepSimulation(physicsClientId=client)
    return np.array([pb.getJointState(legs, j, physicsClientId=client)[3] for j in motors])
