"""Leapfrog (kick-drift-kick) loop drivers and the external/contact power they account.

Total acceleration of a free particle: a = a_int + f_contact/m + g + buoyancy.
Buoyancy (environment.water): rho_w |g| V_sub / m upward, V_sub the part of the particle's
cell below z = 0. Boundary-band particles keep the prescribed drift velocity; the force that
holds them does the work -(f_int + f_contact) . v, counted as external work, and so does the
kinetic energy the drive gives them when it changes their velocity (the start-up ramp).
In water the drive prescribes the horizontal velocity only: the band's vertical velocity is
that of a free particle (its internal and contact forces, weight and buoyancy), so a floating
sheet is free to heave and bend up to its edges. A point flagged CLAMP (2) rather than 1
is held in all three components in water too (a clamped root; the builder's band is 1).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


CLAMP = 2          # a Model.boundary value held in all three components (the band is 1)


@njit(cache=True, inline="always")
def _submerged_fraction(z, dx):
    f = (0.0 - (z - 0.5 * dx)) / dx
    return min(1.0, max(0.0, f))


@njit(cache=True, parallel=True)
def kick(v, x, acc_int, f_contact, mass, boundary, drift, env, half_dt, power_after, power):
    """v += half_dt * a; per-particle external and contact power (power: records.Power) with
    the half-step velocity (after the kick when ``power_after``, before it otherwise).
    ``drift`` (3,) the band's prescribed velocity; env a records.Environment."""
    gravity = env.gravity
    water = env.water
    water_density = env.water_density
    cell_volume = env.cell_volume
    dx = env.dx
    p_ext = power.external
    p_contact = power.contact
    n = v.shape[0]
    for i in prange(n):
        m = mass[i]
        b = 0.0
        if water:
            b = water_density * (-gravity[2]) * cell_volume * _submerged_fraction(x[i, 2], dx) / m
        held = 3
        if boundary[i]:
            # the drive sets the band's velocity (in water its horizontal part only): the
            # kinetic energy that takes (a ramp) is external work too, booked as a power over
            # this half step
            if water and boundary[i] != CLAMP:
                held = 2
                dke = 0.5 * m * (drift[0] ** 2 + drift[1] ** 2 - v[i, 0] ** 2 - v[i, 1] ** 2)
            else:
                dke = 0.5 * m * (drift[0] ** 2 + drift[1] ** 2 + drift[2] ** 2
                                 - v[i, 0] ** 2 - v[i, 1] ** 2 - v[i, 2] ** 2)
            for a in range(held):
                v[i, a] = drift[a]
            pe = dke / half_dt if half_dt > 0.0 else 0.0
            pc = 0.0
            for a in range(held):
                pe -= (m * acc_int[i, a] + f_contact[i, a]) * v[i, a]
                pc += f_contact[i, a] * v[i, a]
            if held == 3:
                p_ext[i] = pe
                p_contact[i] = pc
                continue
        else:
            pe = 0.0
            pc = 0.0
            held = 0
        for a in range(held, 3):
            ga = gravity[a] + (b if a == 2 else 0.0)
            acc = acc_int[i, a] + f_contact[i, a] / m + ga
            if not power_after:
                pe += m * ga * v[i, a]
                pc += f_contact[i, a] * v[i, a]
            v[i, a] += half_dt * acc
            if power_after:
                pe += m * ga * v[i, a]
                pc += f_contact[i, a] * v[i, a]
        p_ext[i] = pe
        p_contact[i] = pc


@njit(cache=True, parallel=True)
def drift(x, v, dt):
    for i in prange(x.shape[0]):
        x[i, 0] += dt * v[i, 0]
        x[i, 1] += dt * v[i, 1]
        x[i, 2] += dt * v[i, 2]


@njit(cache=True)
def kinetic_energy(v, mass):
    e = 0.0
    for i in range(v.shape[0]):
        e += 0.5 * mass[i] * (v[i, 0] ** 2 + v[i, 1] ** 2 + v[i, 2] ** 2)
    return e


@njit(cache=True)
def max_speed(v):
    """Largest particle speed; NaN if any velocity is not finite (the runner's per-step check)."""
    m = 0.0
    for i in range(v.shape[0]):
        s = v[i, 0] ** 2 + v[i, 1] ** 2 + v[i, 2] ** 2
        if not s < math.inf:          # NaN or inf
            return math.nan
        if s > m:
            m = s
    return np.sqrt(m)
