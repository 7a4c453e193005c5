"""The power balance of the inverse dynamics: τ·θ̇ = d(T + V)/dt along a smooth motion.

T and V come from the bodies' own velocities and heights (`hexa_pin.families.hexa.energy`), never
from τ
or M; their rate is taken by the five-point central difference
E'(t) ≈ (E(t-2h) - 8E(t-h) + 8E(t+h) - E(t+2h)) / (12h), whose truncation error is
h⁴ |E⁽⁵⁾| / 30 and rounding error about 1.5 ε |E| / h.

The motion is a sum of sines of a few hertz about a pose (`smooth_motion`): every derivative
is analytic, ω and α included (two rotations about fixed axes in turn, so that ω and α are
not parallel), and the poses stay near the start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.energy import mechanical_energy
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY, Payload

Array = NDArray[np.float64]

#: Time step of the differences [s]. With motions of at most `MAX_FREQUENCY` (angular
#: frequency Ω ≈ 13 rad/s) the truncation h⁴ Ω⁵ |E| / 30 relative to the power's scale
#: Ω |E| is h⁴ Ω⁴ / 30 ≈ 1e-9, and rounding 1.5 ε |E| / (h Ω |E|) ≈ 3e-11.
POWER_STEP = 1e-3
MAX_FREQUENCY = 2.0  # [Hz]
#: τ·θ̇ against d(T + V)/dt, relative to Σ_i |τ_i θ̇_i| (the power's scale, never 0 while
#: moving): the differences' error above (~1e-9) with a margin of 100. A dropped term (the
#: rods' spin, gravity on the arms) moves it by 1e-6 or more.
POWER_BALANCE_TOL = 1e-7


@dataclass(frozen=True)
class SmoothMotion:
    """x(t) = x0 + Σ A sin(2π f t + φ) per axis; R(t) = exp(φ1 k1) exp(φ2 k2) R0 with
    φ_j(t) = Φ_j sin(2π f_j t + ψ_j); all in base axes, t [s]."""

    x0: Array
    amplitude: Array  # (3,) [m]
    frequency: Array  # (3,) [Hz]
    phase: Array  # (3,)
    R0: Array
    axes: Array  # (2, 3) unit k1, k2
    angle: Array  # (2,) Φ [rad]
    angle_frequency: Array  # (2,) [Hz]
    angle_phase: Array  # (2,)

    def at(self, t: ArrayLike) -> tuple[Array, Array, Array, Array, Array, Array]:
        """x, R, v, ω, a, α at times t (N,)."""
        from scipy.spatial.transform import Rotation  # lazy: the CLI's start-up reads verify

        t = np.asarray(t, dtype=float)[:, None]
        w = 2.0 * np.pi * self.frequency
        arg = w * t + self.phase
        x = self.x0 + self.amplitude * np.sin(arg)
        v = self.amplitude * w * np.cos(arg)
        a = -self.amplitude * w**2 * np.sin(arg)
        wf = 2.0 * np.pi * self.angle_frequency
        ang = wf * t + self.angle_phase
        phi, dphi, ddphi = (self.angle * np.sin(ang), self.angle * wf * np.cos(ang),
                            -self.angle * wf**2 * np.sin(ang))
        k1, k2 = self.axes
        R1 = Rotation.from_rotvec(phi[:, :1] * k1).as_matrix()
        R2 = Rotation.from_rotvec(phi[:, 1:] * k2).as_matrix()
        R = R1 @ R2 @ self.R0
        k2w = R1 @ k2
        omega = dphi[:, :1] * k1 + dphi[:, 1:] * k2w
        alpha = (ddphi[:, :1] * k1 + ddphi[:, 1:] * k2w
                 + dphi[:, 1:] * np.cross(dphi[:, :1] * k1, k2w))
        return x, R, v, omega, a, alpha


def smooth_motion(
    rng: np.random.Generator, x0: ArrayLike, R0: ArrayLike | None = None,
    amplitude: float = 0.02, angle_deg: float = 5.0,
) -> SmoothMotion:
    """A random `SmoothMotion` about (x0, R0): per axis up to `amplitude` [m], rotations up to
    `angle_deg` each, frequencies in [0.5, MAX_FREQUENCY] Hz."""
    axes = rng.normal(size=(2, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    return SmoothMotion(
        x0=np.asarray(x0, dtype=float),
        amplitude=rng.uniform(0.3, 1.0, 3) * amplitude,
        frequency=rng.uniform(0.5, MAX_FREQUENCY, 3),
        phase=rng.uniform(0.0, 2.0 * np.pi, 3),
        R0=np.eye(3) if R0 is None else np.asarray(R0, dtype=float),
        axes=axes,
        angle=np.deg2rad(rng.uniform(0.3, 1.0, 2) * angle_deg),
        angle_frequency=rng.uniform(0.5, MAX_FREQUENCY, 2),
        angle_phase=rng.uniform(0.0, 2.0 * np.pi, 2),
    )


def power_balance(
    design: Design,
    motion: SmoothMotion,
    times: ArrayLike,
    gravity: ArrayLike = DEFAULT_GRAVITY,
    payload: Payload | None = None,
    step: float = POWER_STEP,
) -> Array:
    """|τ·θ̇ - d(T + V)/dt| / Σ|τ_i θ̇_i| at each of the times (N,) [s] of the motion."""
    from hexa_pin.families.hexa.motion import motor_motion

    t = np.asarray(times, dtype=float)
    x, R, v, w, a, al = motion.at(t)
    tau = inverse_dynamics(design, x, v, a, R, w, al, gravity, payload)
    theta_dot = motor_motion(design, x, v, a, R, w, al)[1]
    offsets = np.array([-2.0, -1.0, 1.0, 2.0]) * step
    weights = np.array([1.0, -8.0, 8.0, -1.0]) / (12.0 * step)
    rate = np.zeros(len(t))
    for dt, wgt in zip(offsets, weights, strict=True):
        xs, Rs, vs, ws = motion.at(t + dt)[:4]
        kinetic, potential = mechanical_energy(design, xs, vs, Rs, ws, gravity, payload)
        rate += wgt * (kinetic + potential)
    power = np.sum(tau * theta_dot, axis=-1)
    return np.abs(power - rate) / np.sum(np.abs(tau * theta_dot), axis=-1)
