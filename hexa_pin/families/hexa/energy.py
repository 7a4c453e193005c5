"""Kinetic and potential energy of the Hexa from its bodies' own velocities and heights.

The second route to the dynamics: T = Σ_b ½ m_b |v_b|² + ½ ω_bᵀ I_b ω_b summed body by body
from each body's velocity (never through M), V = -Σ_b m_b g·r_b, and the power balance
τ·θ̇ = d(T + V)/dt along any motion (`hexa_pin.checks.power`). Bodies and their data are the
mass matrix's: platform (+ payload), arms on their hinges (centre at mid-arm), rods with their
spin about their own axis (`hexa_pin.families.hexa.mass_matrix`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.inverse_dynamics import spin_factor
from hexa_pin.families.hexa.kinematics import as_geometry
from hexa_pin.families.hexa.loads import DEFAULT_GRAVITY, NO_PAYLOAD, Payload, check_gravity
from hexa_pin.families.hexa.motion import leg_motion, platform_motion, regular_state

Array = NDArray[np.float64]


def _dot(a: Array, b: Array) -> Array:
    return np.einsum("...k,...k->...", a, b)


def _quad(inertia: Array, w: Array) -> Array:
    return np.einsum("...i,...ij,...j->...", w, inertia, w)


def mechanical_energy(
    design: Design | Geometry,
    x: ArrayLike,
    v: ArrayLike | None,
    rotations: ArrayLike | None = None,
    omega: ArrayLike | None = None,
    gravity: ArrayLike = DEFAULT_GRAVITY,
    payload: Payload | None = None,
) -> tuple[Array, Array]:
    """(kinetic, potential) energy (N,) [J] of the robot and its payload at platform states.

    x, v, omega (N, 3) and rotations (N, 3, 3) as for `hexa_pin.inverse_dynamics`; the
    potential energy is -Σ m g·r with r from the base centre, so only its changes mean
    anything. Raises like `inverse_dynamics`.
    """
    geom = as_geometry(design)
    load = NO_PAYLOAD if payload is None else payload
    g = check_gravity(gravity)
    motion = platform_motion(x, v, None, rotations, omega, None)
    state = regular_state(geom, motion)
    legs = leg_motion(geom, state, motion)
    R, w = motion.rotation, motion.omega
    Rt = np.swapaxes(R, -1, -2)
    # platform and payload: rigid bodies on the platform's twist
    kinetic = 0.5 * geom.platform_mass * _dot(motion.velocity, motion.velocity)
    kinetic = kinetic + 0.5 * _quad(R @ geom.platform_inertia @ Rt, w)
    r = np.einsum("...ij,j->...i", R, load.com_array)
    v_c = motion.velocity + np.cross(w, r)
    kinetic = kinetic + 0.5 * load.mass * _dot(v_c, v_c)
    kinetic = kinetic + 0.5 * _quad(R @ load.inertia_array @ Rt, w)
    potential = -geom.platform_mass * _dot(g, motion.position) - load.mass * _dot(
        g, motion.position + r
    )
    # arms: rotation about a fixed hinge, centre at mid-arm
    kinetic = kinetic + 0.5 * np.sum(geom.arm_hinge_inertia[..., None] * legs.theta_dot**2, -1)
    arm_centre = 0.5 * (geom.base + state.U)
    potential = potential - geom.arm_mass * np.sum(_dot(g, arm_centre), axis=-1)
    # rods: centre velocity (v_U + v_P)/2, angular velocity ω_⊥ + s n with the U-joint spin
    n, k = spin_factor(geom, state)
    v_U = legs.v_P - legs.lam_dot
    v_rod = 0.5 * (v_U + legs.v_P)
    w_perp = np.cross(n, legs.lam_dot / geom.l2[..., None, None])
    spin = k * _dot(np.broadcast_to(geom.hinge, n.shape), w_perp)
    rod_t = geom.rod_inertia_transverse[..., None]
    rod_ax = geom.rod_inertia_axial[..., None]
    kinetic = kinetic + 0.5 * np.sum(
        geom.rod_mass[..., None] * _dot(v_rod, v_rod)
        + rod_t * _dot(w_perp, w_perp)
        + rod_ax * spin**2,
        axis=-1,
    )
    potential = potential - geom.rod_mass * np.sum(_dot(g, 0.5 * (state.U + state.P)), axis=-1)
    return kinetic, potential
