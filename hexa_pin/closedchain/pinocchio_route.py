"""The battery's Pinocchio route: per pose, the assembly, J, M, the energy, τ and θ̈ of a
random motion, and d(T + V)/dt; then the model's errors against them (`battery`'s doc).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from hexa_pin.closedchain import assembly as asm
from hexa_pin.closedchain import constrained as cc
from hexa_pin.closedchain.report import rel_err
from hexa_pin.closedchain.tolerances import TOLERANCES
from hexa_pin.errors import HexaPinError, InvalidInputError

Array = NDArray[np.float64]

#: The random motion at each pose: speed [m/s], angular speed [rad/s], acceleration
#: [m/s²] and angular acceleration [rad/s²] (about the angular velocity's axis, so that
#: the short motion of the power balance is a rotation about a fixed axis).
SPEED, SPIN, ACCEL, SPIN_ACCEL = 0.3, 1.0, 3.0, 5.0
#: Time step of the power balance's five-point difference of T + V [s]: truncation
#: h⁴ |E⁽⁵⁾| / 30 falls as h⁴ and rounding 1.5 eps |E| / h rises as 1/h; at 2e-4 the worst
#: of 200 poses of verify's 8 random Hexa designs is 1.7e-11 of the power (1e-3: 1.1e-8,
#: truncation; 1e-4: 1.3e-11, rounding taking over).
POWER_STEP = 2e-4
#: ... and at most the time the fastest actuated joint takes to turn this much [rad]: near
#: a parallel singularity the random motion turns the joints at tens of rad/s and T + V
#: changes as fast (a Hexa at rcond 8e-4, 17 rad/s: 1.2e-6 of its 1.1 kW at a 3e-5 s step,
#: 1.8e-9 at this turn's 6e-6 s).
POWER_TURN = 1e-4
#: A second gravity [m/s²] in base axes, tilted and of another size, at which the model's
#: torques are asked again: a model that ignored its `gravity` argument would otherwise pass
#: at the one gravity the URDF's mount gives.
GRAVITY_PROBE = np.array([3.0, -4.0, 6.0])
_STENCIL = ((-2.0, 1.0), (-1.0, -8.0), (1.0, 8.0), (2.0, -1.0))  # (t / h, weight · 12)


@dataclass(frozen=True)
class References:
    """Pinocchio's side at N poses (rows of a pose whose assembly failed are NaN).

    Attributes:
        theta: (N, n) the model's IK angles; q: (N, nq) the assemblies.
        assembled: (N,) True where Pinocchio's assembly at the pose succeeded.
        closure: (N,) the worst of the IK's angles against Pinocchio's assembly at the
            pose, FK's pose error from it, and its loop gap (`_closure`).
        rcond: (N,) the dependent block's reciprocal condition number (0 unassembled).
        J: (N, n, dof); M: (N, n, n); v, omega, a, alpha: (N, 3) the random motion
            (omega, alpha None for dof 3); dtheta, ddtheta: (N, n); energy: (N,) [J];
            tau: (N, n) Sᵀ rnea; power: (N,) d(T + V)/dt [W]; gravity: (3,) base axes.
    """

    theta: Array
    q: Array
    assembled: NDArray[np.bool_]
    closure: Array
    rcond: Array
    J: Array
    M: Array
    v: Array
    omega: Array | None
    a: Array
    alpha: Array | None
    dtheta: Array
    ddtheta: Array
    energy: Array
    tau: Array
    power: Array
    gravity: Array


def rcond_at(mech: asm.Mechanism, q: Array) -> float:
    """The dependent block's reciprocal condition number at q."""
    return asm.dependent_rcond(cc.constraint_jacobian(mech.chain, q), mech.chain.actuated_v)


def _angles(model: Any, x: Array, R: Array | None, n: int) -> Array:
    """`model.inverse_kinematics(x, R)` (an array or nested lists) as a float64 array
    (len(x), n); raises `InvalidInputError` naming the method for anything else: a
    non-number, a wrong shape, or floats of fewer than 64 bits (float32 is good to ~1e-7
    rad, a hundred times the `closure` row's tolerance)."""
    if len(x) == 0:  # nothing to ask (no pose assembled); `[]` would have no columns
        return np.zeros((0, n))
    out = model.inverse_kinematics(x, R)
    try:
        raw = np.asarray(out)
        theta = np.asarray(raw, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{type(model).__name__}.inverse_kinematics returned "
                                f"{type(out).__name__}, not an array of angles") from None
    if raw.dtype.kind == "f" and raw.dtype.itemsize < 8:
        raise InvalidInputError(
            f"{type(model).__name__}.inverse_kinematics returned {raw.dtype} angles, good to "
            f"~{np.finfo(raw.dtype).eps:.0e} rad; the battery holds the IK's angles to "
            f"{TOLERANCES['closure']:g} rad: return float64")
    if theta.shape != (len(x), n):
        raise InvalidInputError(f"{type(model).__name__}.inverse_kinematics returned shape "
                                f"{theta.shape}; expected {(len(x), n)}")
    return theta


def inverse_kinematics(model: Any, x: Array, R: Array | None,
                       n: int) -> tuple[Array, NDArray[np.bool_]]:
    """The model's angles (N, n) and where it gave them (finite); a pose its IK refuses (a
    `HexaPinError`) gets NaN angles, found by asking pose by pose."""
    try:
        theta = _angles(model, x, R, n)
    except InvalidInputError:
        raise
    except HexaPinError:
        theta = np.full((len(x), n), np.nan)
        for k in range(len(x)):
            try:
                theta[k] = _angles(model, x[k:k + 1], None if R is None else R[k:k + 1], n)[0]
            except InvalidInputError:
                raise
            except HexaPinError:
                pass
    return theta, np.all(np.isfinite(theta), axis=1)


def _unit(rng: np.random.Generator, n: int) -> Array:
    u = rng.normal(size=(n, 3))
    return np.asarray(u / np.linalg.norm(u, axis=1, keepdims=True))


def _energy(mech: asm.Mechanism, q: Array, dq: Array) -> float:
    kinetic = cc.kinetic_energy(mech.chain, q, dq)
    return kinetic + float(pin.computePotentialEnergy(mech.chain.model, mech.chain.data, q))


def _pose_at(x: Array, R: Array | None, v: Array, a: Array, w: Array | None, s: float,
             t: float) -> tuple[Array, Array | None, Array]:
    """The short motion at time t: pose and twist."""
    xt = x + v * t + 0.5 * a * t * t
    if R is None or w is None:
        return xt, None, v + a * t
    spin = float(np.linalg.norm(w))
    axis = w / spin
    Rt = Rotation.from_rotvec(axis * (spin * t + 0.5 * s * t * t)).as_matrix() @ R
    return xt, Rt, np.concatenate([v + a * t, axis * (spin + s * t)])


def _power(mech: asm.Mechanism, jm: asm.JointMotion, q: Array, x: Array, R: Array | None,
           v: Array, a: Array, w: Array | None, s: float) -> float:
    """d(T + V)/dt at t = 0 by the five-point difference along the short motion; each
    assembly starts from q's second-order prediction (q ⊕ (q̇ t + ½ q̈ t²))."""
    total = 0.0
    h = min(POWER_STEP, POWER_TURN / max(float(np.max(np.abs(jm.dtheta))), 1e-300))
    for step, weight in _STENCIL:
        t = step * h
        xt, Rt, twist = _pose_at(x, R, v, a, w, s, t)
        guess = pin.integrate(mech.chain.model, q, jm.dq * t + 0.5 * jm.ddq * t * t)
        # a 1e-13 gap moves T + V by ~1e-13 of itself: 1e-10 of the power at POWER_STEP,
        # so polished only at the shorter steps of fast motions
        qt = asm.assemble(mech, guess[mech.actuated_q], xt, Rt, guess, free_actuated=True,
                          polished=h < POWER_STEP)
        total += weight * _energy(mech, qt, asm.joint_velocity(mech, qt, twist))
    return total / (12.0 * h)


def references(model: Any, mech: asm.Mechanism, q_ref: Array, x: Array, R: Array | None,
               rng: np.random.Generator,
               progress: Callable[[int], object] | None = None) -> References:
    """Pinocchio's side of every row at the poses (x, R) (`References`); q_ref (nq,) the
    configuration whose branch every pose keeps, or (N, nq) one per pose (a family that
    knows its working mode's configuration at each pose)."""
    N, n, dof, nq = len(x), mech.n, mech.dof, mech.chain.model.nq
    refs = np.broadcast_to(q_ref, (N, nq))
    theta, ok = inverse_kinematics(model, x, R, n)
    v, a = SPEED * _unit(rng, N), ACCEL * _unit(rng, N)
    omega = None if dof == 3 else SPIN * _unit(rng, N)
    s = SPIN_ACCEL * rng.uniform(-1.0, 1.0, N)
    alpha = None if omega is None else (s / SPIN)[:, None] * omega
    nan = np.full
    out = {"q": nan((N, nq), np.nan), "closure": nan(N, np.inf), "rcond": np.zeros(N),
           "J": nan((N, n, dof), np.nan), "M": nan((N, n, n), np.nan),
           "dtheta": nan((N, n), np.nan), "ddtheta": nan((N, n), np.nan),
           "energy": nan(N, np.nan), "tau": nan((N, n), np.nan), "power": nan(N, np.nan)}
    assembled = np.zeros(N, bool)
    for k in range(N):
        if ok[k]:
            Rk = None if R is None else R[k]
            wk = None if omega is None else omega[k]
            assembled[k] = _pose(mech, refs[k], theta[k], x[k], Rk, v[k], a[k], wk,
                                 None if alpha is None else alpha[k], float(s[k]), out, k)
        if progress is not None:
            progress(1)
    return References(theta=theta, assembled=assembled, v=v, omega=omega, a=a, alpha=alpha,
                      gravity=np.array(mech.chain.model.gravity.linear), **out)


def _closure(mech: asm.Mechanism, q_ref: Array, theta: Array, x: Array,
             R: Array | None) -> tuple[Array | None, float]:
    """Pinocchio's configuration at the pose on q_ref's branch (`assembly.track_pose`; where
    the platform's straight path leaves the reach, the assembly at the pose from FK along
    the IK's angles), and the closure error: its actuated angles against the IK's (wrapped),
    FK by projection from it at the IK's angles against the pose, and its loop gap [m, rad].
    (None, inf) where Pinocchio finds no assembly at the pose."""
    try:
        q = asm.track_pose(mech, q_ref, x, R)
    except HexaPinError:
        try:
            q = asm.assemble_at_pose(mech, theta, x, R,
                                     asm.forward_kinematics(mech, q_ref, theta))[0]
        except HexaPinError:
            return None, np.inf
    gap = np.angle(np.exp(1j * (theta - q[mech.actuated_q])))
    err = float(np.max(np.abs(gap)))
    try:  # the IK's angles taken to the nearest turn of q's (a revolute joint's same pose)
        q_fk = asm.forward_kinematics(mech, q, q[mech.actuated_q] + gap)
        x_fk, R_fk = asm.platform_pose(mech, q_fk)
        err = max(err, float(np.max(np.abs(x_fk - x))))
        if R is not None:
            err = max(err, float(np.max(np.abs(R_fk - R))))
    except HexaPinError:
        err = np.inf
    return q, max(err, float(np.max(np.abs(cc.closure_residual(mech.chain, q)))))


def _pose(mech: asm.Mechanism, q_ref: Array, theta: Array, x: Array, R: Array | None,
          v: Array, a: Array, w: Array | None, alpha: Array | None, s: float,
          out: dict[str, Array], k: int) -> bool:
    chain = mech.chain
    q, out["closure"][k] = _closure(mech, q_ref, theta, x, R)
    if q is None:
        return False
    twist = v if w is None else np.concatenate([v, w])
    accel = a if alpha is None else np.concatenate([a, alpha])
    try:
        jm = asm.joint_motion(mech, q, twist, accel)
    except HexaPinError:
        return False
    out["q"][k], out["rcond"][k] = q, jm.rcond
    out["J"][k] = np.linalg.inv(jm.twist_map)
    out["M"][k] = cc.reduced_mass(chain, q, jm.S)
    out["dtheta"][k], out["ddtheta"][k] = jm.dtheta, jm.ddtheta
    out["energy"][k] = cc.kinetic_energy(chain, q, jm.dq)
    out["tau"][k] = jm.S.T @ np.asarray(pin.rnea(chain.model, chain.data, q, jm.dq, jm.ddq))
    try:
        out["power"][k] = _power(mech, jm, q, x, R, v, a, w, s)
    except HexaPinError:
        pass
    return True


def call(model: Any, method: str, shape: tuple[int, ...], *args: Any) -> Array:
    """`model.method(*args)` as a float array of `shape`; raises `InvalidInputError` naming
    the method when it returns another shape or a non-finite value."""
    if shape[0] == 0:  # no pose to ask about
        return np.zeros(shape)
    out = np.asarray(getattr(model, method)(*args), dtype=float)
    if out.shape != shape:
        raise InvalidInputError(f"{type(model).__name__}.{method} returned shape {out.shape}; "
                                f"expected {shape}")
    if not np.all(np.isfinite(out)):
        raise InvalidInputError(f"{type(model).__name__}.{method} returned a non-finite value")
    return out


def _fd_jacobian(model: Any, x: Array, R: Array | None, dof: int, n: int, h: float) -> Array:
    cols, shape = [], (len(x), n)
    for j in range(dof):
        if j < 3:
            dx = np.zeros(3)
            dx[j] = h
            plus, minus = (call(model, "inverse_kinematics", shape, x + sg * dx, R)
                           for sg in (1.0, -1.0))
        else:
            assert R is not None
            turn = [Rotation.from_rotvec(sg * h * np.eye(3)[j - 3]).as_matrix()
                    for sg in (1.0, -1.0)]
            plus, minus = (call(model, "inverse_kinematics", shape, x, t @ R) for t in turn)
        # wrapped: a revolute angle the IK reports in (-π, π] may jump by 2π across a step
        diff = np.angle(np.exp(1j * (np.asarray(plus) - np.asarray(minus))))
        cols.append(diff / (2.0 * h))
    return np.stack(cols, axis=-1)


def model_errors(model: Any, mech: asm.Mechanism, refs: References, x: Array,
                 R: Array | None, fd_step: float) -> dict[str, tuple[Array | None, str]]:
    """Per row: the model's error per pose (N,) (NaN where the pose did not assemble) or
    None when the model lacks the method, and what was compared."""
    ok = refs.assembled
    xs, Rs = x[ok], None if R is None else R[ok]

    def spread(err: Array) -> Array:
        full = np.full(len(x), np.nan)
        full[ok] = err
        return full

    out: dict[str, tuple[Array | None, str]] = {
        "closure": (refs.closure, "IK vs Pinocchio's assembly at the pose on the "
                    "reference's branch; FK from it [m, rad]")}
    N, n = len(xs), mech.n
    J = (call(model, "jacobian", (N, n, mech.dof), xs, Rs)
         if callable(getattr(model, "jacobian", None)) else None)
    out["jacobian"] = (None if J is None else spread(rel_err(J, refs.J[ok])),
                       "J vs (platform twist map of S)^-1")
    fd = _fd_jacobian(model, xs, Rs, mech.dof, mech.n, fd_step)
    out["jacobian_fd"] = (spread(rel_err(fd, refs.J[ok] if J is None else J)),
                          f"central differences of the IK (step {fd_step:g}) vs "
                          + ("Pinocchio's J" if J is None else "the model's J"))
    has_m = callable(getattr(model, "mass_matrix", None))
    M = call(model, "mass_matrix", (N, n, n), xs, Rs) if has_m else None
    out["mass"] = (None if M is None else spread(rel_err(M, refs.M[ok])), "M vs S^T M S")
    dth = refs.dtheta[ok]
    energy = None if M is None else 0.5 * np.einsum("ni,nij,nj->n", dth, M, dth)
    out["energy"] = (None if energy is None else spread(rel_err(energy, refs.energy[ok])),
                     "1/2 theta_dot^T M theta_dot vs Pinocchio's bodies")
    out.update(_dynamics_errors(model, mech, refs, xs, Rs, spread))
    return out


def _dynamics_errors(model: Any, mech: asm.Mechanism, refs: References, xs: Array,
                     Rs: Array | None, spread: Callable[[Array], Array],
                     ) -> dict[str, tuple[Array | None, str]]:
    ok = refs.assembled
    if not callable(getattr(model, "inverse_dynamics", None)):
        return {"inverse_dynamics": (None, "tau vs S^T rnea"),
                "forward_dynamics": (None, "constraintDynamics(tau) vs theta_ddot"),
                "power_balance": (None, "tau.theta_dot vs d(T+V)/dt")}

    def pick(a: Array | None) -> Array | None:
        return None if a is None else a[ok]

    tau = call(model, "inverse_dynamics", (len(xs), mech.n), xs, Rs, refs.v[ok],
               pick(refs.omega), refs.a[ok], pick(refs.alpha), refs.gravity)
    chain = mech.chain
    ddtheta = np.empty_like(tau)
    for i, q in enumerate(refs.q[ok]):
        dq = cc.null_space_map(chain, q) @ refs.dtheta[ok][i]
        ddq = cc.constrained_accelerations(chain, q, dq, cc.actuated_torque_vector(chain, tau[i]))
        ddtheta[i] = ddq[chain.actuated_v]
    gravity_err = _gravity_errors(model, mech, refs, xs, Rs, tau)
    p_model = np.einsum("ni,ni->n", tau, refs.dtheta[ok])
    scale = np.einsum("ni,ni->n", np.abs(tau), np.abs(refs.dtheta[ok]))
    power = np.abs(p_model - refs.power[ok]) / np.where(scale > 0, scale, 1.0)
    return {"inverse_dynamics": (spread(np.maximum(rel_err(tau, refs.tau[ok]), gravity_err)),
                                 "tau vs S^T rnea, and its change with gravity"),
            "forward_dynamics": (spread(rel_err(ddtheta, refs.ddtheta[ok])),
                                 "constraintDynamics(tau) vs theta_ddot"),
            "power_balance": (spread(power), "tau.theta_dot vs d(T+V)/dt, / sum|tau_i "
                              "theta_dot_i|")}


def _gravity_errors(model: Any, mech: asm.Mechanism, refs: References, xs: Array,
                    Rs: Array | None, tau: Array) -> Array:
    """Per pose: the change of the model's torques when gravity goes from the URDF's to
    `GRAVITY_PROBE`, against Sᵀ times the change of Pinocchio's generalised gravity."""
    ok = refs.assembled
    chain = mech.chain
    pick = (lambda a: None if a is None else a[ok])  # noqa: E731
    tau2 = call(model, "inverse_dynamics", tau.shape, xs, Rs, refs.v[ok], pick(refs.omega),
                refs.a[ok], pick(refs.alpha), GRAVITY_PROBE)
    ref = np.empty_like(tau)
    saved = pin.Motion(chain.model.gravity)
    for i, q in enumerate(refs.q[ok]):
        S = cc.null_space_map(chain, q)
        g1 = np.asarray(pin.computeGeneralizedGravity(chain.model, chain.data, q)).copy()
        chain.model.gravity = pin.Motion(GRAVITY_PROBE, np.zeros(3))
        try:
            g2 = np.asarray(pin.computeGeneralizedGravity(chain.model, chain.data, q))
        finally:
            chain.model.gravity = saved
        ref[i] = S.T @ (g2 - g1)
    return np.asarray(rel_err(tau2 - tau, ref))
