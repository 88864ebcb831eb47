"""Floating ice against closed forms: a sheet at rest at its hydrostatic draft, its heave
period, a floating beam bent by a load against Hetenyi's beam on an elastic foundation, and a
short floating cantilever that breaks at its root when the beam formula says.

The sheets are of a soft test material (E of a few MPa): buoyancy and bending on water do
not depend on E in the closed forms except through the characteristic length, and a soft
sheet has a time step long enough for seconds of heave in a few thousand steps.
"""
from __future__ import annotations

import math

import numpy as np

from .common import (Check, base_case, lattice, make_solver, period_from_crossings,
                     recent_mean, run_recording)

RHO_I, RHO_W, G = 900.0, 1025.0, 9.81
FLOATING = {"environment.gravity": G, "environment.water": True,
            "environment.water_density": RHO_W, "ice.material.density": RHO_I,
            "ice.material.poisson_ratio": 0.3, "ice.material.tangent_modulus": 0.0,
            "ice.drift_velocity": [0.0, 0.0, 0.0], "structure.diameter": 0.01}


def heave_period(h: float) -> float:
    """Rigid heave of a floating slab of thickness h: T = 2 pi sqrt(rho_i h / (rho_w g)) (its
    weight rho_i g h per unit area against the water's stiffness rho_w g)."""
    return 2.0 * math.pi * math.sqrt(RHO_I * h / (RHO_W * G))


def hetenyi_centre(q: float, c: float, k: float, beta: float) -> float:
    """Deflection under the middle of a uniform load q (N/m) over a length 2c of an infinite
    beam on an elastic foundation of modulus k (N/m^2), beta = (k / (4 E I))^(1/4):
    w = q / k (1 - exp(-beta c) cos(beta c)) (Hetenyi, Beams on Elastic Foundation, 1946;
    for c -> 0 it is P beta / (2 k), P = 2 c q)."""
    return q / k * (1.0 - math.exp(-beta * c) * math.cos(beta * c))


def _sheet(n, dx, lift=0.0):
    """A lattice of n = (nx, ny, nz) points, centred on y = 0, its underside at the draft
    rho_i / rho_w h (lifted by ``lift``), x in [-nx dx - 1, -1] clear of the case's column."""
    h = n[2] * dx
    pos = lattice(n, dx, (-n[0] * dx - 1.0, -0.5 * n[1] * dx, -RHO_I / RHO_W * h + lift))
    return pos


def _band(pos, dx, layers=2):
    """The drive band of a sheet: ``layers`` rows along its back edge and both sides."""
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    edge = layers * dx - 0.5 * dx + 1e-9
    return ((pos[:, 0] < lo[0] + edge) | (pos[:, 1] < lo[1] + edge)
            | (pos[:, 1] > hi[1] - edge)).astype(np.uint8)


def floating_sheet(method="symmetric", dx=0.125, h=0.5, side=1.5, E=4.0e6, lift=0.03):
    """A sheet held horizontally on three edges by a drive band at rest, floating: started at
    its draft it stays there (the mean heave over 1 s within 1 mm, the draft within 1 %);
    started ``lift`` above it, it heaves at the rigid slab's period (within 1 %), the band
    heaving with it (the drive holds only the horizontal velocity in water)."""
    n = (int(round(side / dx)), int(round(side / dx)), int(round(h / dx)))
    h = n[2] * dx
    case = base_case(method, {**FLOATING, "ice.spacing": dx, "ice.thickness": h,
                              "ice.material.youngs_modulus": E})
    draft = RHO_I / RHO_W * h
    checks = []
    pos = _sheet(n, dx)
    model, state, control, solver, dt = make_solver(case, pos, _band(pos, dx),
                                                    np.zeros_like(pos))
    bottom = pos[:, 2] < pos[:, 2].min() + 0.5 * dx
    t, z = run_recording(solver, state, control, dt, 1.0 - 0.5 * dt,
                lambda s: (s.position[:, 2].mean(), s.position[bottom, 2].mean()))
    note = (f"dx = {dx} m ({n[2]} points through {h} m), {model.num_particles} points, "
            f"E = {E:g} Pa, drive band on three edges")
    last = t > 0.9
    heave = float(np.mean(z[last, 0]) - pos[:, 2].mean())
    checks.append(Check("floating sheet at rest (3D)", method, "draft (m)",
                        -(float(np.mean(z[last, 1])) - 0.5 * dx), draft, 0.01, note))
    checks.append(Check("floating sheet at rest (3D)", method, "mean heave in 1 s (m)",
                        abs(heave), 0.0, 1.0e-3, note, {"time": t, "mean_z": z[:, 0] - z[0, 0]}))
    T = heave_period(h)
    pos = _sheet(n, dx, lift)
    band = _band(pos, dx)
    model, state, control, solver, dt = make_solver(case, pos, band, np.zeros_like(pos))
    held = band.astype(bool)
    t, z = run_recording(solver, state, control, dt, 2.25 * T - 0.5 * dt,
                lambda s: (s.position[:, 2].mean(), s.position[held, 2].mean()))
    checks.append(Check("floating sheet heave (3D)", method, "heave period (s)",
                        period_from_crossings(t, z[:, 0]), T, 0.01,
                        f"{note}; lifted {lift} m; the band's heave amplitude "
                        f"{0.5 * np.ptp(z[:, 1]) * 1e3:.1f} mm of the sheet's "
                        f"{0.5 * np.ptp(z[:, 0]) * 1e3:.1f} mm",
                        {"time": t, "mean_z": z[:, 0] - z[0, 0], "band_z": z[:, 1] - z[0, 1]}))
    return checks


def floating_beam(method="symmetric", dx=0.125, h=0.5, b=0.5, E=1.0e6, load_density=1200.0,
                  beta_length=8.0, periods=3):
    """A floating beam (free ends, free sides, h x b section) bent by a heavier patch of ice
    at its middle (load_density over 4 dx of its length: a uniform load q over 2c) against
    Hetenyi's infinite beam on the water's foundation k = rho_w g b, E I = E b h^3 / 12, the
    beam beta_length / beta long (its ends' effect on the middle about exp(-beta L / 2)).
    The load acts from t = 0: the deflection oscillates about the static one, and its mean
    over whole periods of the slowest motion (the heave) is the static deflection. It is
    read from the points of the layer at the waterline, whose position sets the buoyancy."""
    ny, nz = int(round(b / dx)), int(round(h / dx))
    b, h = ny * dx, nz * dx
    EI = E * b * h ** 3 / 12.0
    k = RHO_W * G * b
    beta = (k / (4.0 * EI)) ** 0.25
    nx = 2 * int(round(0.5 * beta_length / beta / dx))
    pos = _sheet((nx, ny, nz), dx)
    x_mid = pos[:, 0].min() + 0.5 * (nx - 1) * dx
    c = 2.0 * dx
    region = {"name": "load", "lower": [x_mid - c, -10.0, -10.0],
              "upper": [x_mid + c, 10.0, 10.0], "material": {"density": load_density}}
    case = base_case(method, {**FLOATING, "ice.spacing": dx, "ice.thickness": h,
                              "ice.material.youngs_modulus": E, "ice.regions": [region]})
    model, state, control, solver, dt = make_solver(case, pos, None, np.zeros_like(pos))
    loaded = np.abs(pos[:, 0] - x_mid) < c
    P = float((model.mass[loaded] - RHO_I * dx ** 3).sum()) * G
    expected = hetenyi_centre(P / (2.0 * c), c, k, beta)
    top = pos[:, 2] > pos[:, 2].max() - 0.5 * dx
    under = loaded & top
    z0 = pos[under, 2].mean()
    T = heave_period(h)
    t, w = run_recording(solver, state, control, dt, periods * T - 0.5 * dt,
                lambda s: z0 - s.position[under, 2].mean())
    return Check("floating beam (3D)", method, "static deflection (m)", float(w.mean()),
                 expected, 0.10,
                 f"dx = {dx} m ({nz} x {ny} points in the section), {model.num_particles} "
                 f"points, E = {E:g} Pa, 1/beta = {1 / beta:.2f} m, beam {nx * dx:g} m, "
                 f"load {P:.0f} N over {2 * c:g} m; mean over {periods} heave periods; "
                 f"failed {float(state.failed.mean()):.1%}",
                 {"time": t, "deflection": w})


def floating_cantilever(method="symmetric", dx=0.0625, h=0.5, L=1.0, E=1.0e8,
                        sigma_f=0.5e6, speed=0.02, out_dir=None):
    """A floating cantilever (h deep, 2 particles wide, free length L short against 1/beta),
    clamped at its root (held in all three components), pushed down near its tip by a rigid
    block moving at ``speed``: its root's top fibre fails (principal stress sigma_f) when the
    load P reaches sigma_f b h^2 / (6 a), a the block's centre's distance from the root (the
    beam formula; the water's support k w(x) under the deflected beam, w = P x^2 (3a - x) /
    (6 E I), lowers the root moment by about 0.37 (beta a)^4, 0.1 % here, by hand)."""
    import tempfile
    from pathlib import Path

    import trimesh

    from ..simulation.coupler import Coupler
    from .beams import _clamped_beam

    n_len, n_d = int(round(L / dx)), int(round(h / dx))
    L, h, b = n_len * dx, n_d * dx, 2 * dx
    pos, clamp, _ = _clamped_beam(n_len, max(3, n_len // 4), n_d, 2, dx, 3)
    # _clamped_beam lays the depth along y: turn it into z, floating at its draft
    pos = pos[:, [0, 2, 1]]
    pos[:, 2] += -RHO_I / RHO_W * h - pos[:, 2].min() + 0.5 * dx
    # the clamp's face: half a spacing before the first free row's centres
    root_x = pos[:, 0].min() + (max(3, n_len // 4) - 0.5) * dx
    pad = 4 * dx
    a = L - 0.5 * pad
    case_r = base_case(method, {"ice.spacing": dx})
    r_c = case_r.contact.thickness * dx
    # (a block taller than the ice: the mesh check wants a structure no smaller than h)
    block = trimesh.creation.box(extents=[pad, 4.0 * b, 1.2 * h])
    block.apply_translation([root_x + L - 0.5 * pad, 0.0,
                             pos[:, 2].max() + r_c + 1e-4 + 0.6 * h])
    folder = Path(out_dir or tempfile.mkdtemp(prefix="iceload-cantilever-"))
    path = folder / "block.stl"
    block.export(path)
    case = base_case(method, {**FLOATING, "ice.spacing": dx, "ice.thickness": h,
                              "ice.material.youngs_modulus": E,
                              "ice.failure.max_principal_stress": sigma_f,
                              "method.failed_particles": "zero_stress",
                              "structure.shape": "mesh", "structure.mesh.file": str(path),
                              "structure.motion.velocity": [0.0, 0.0, -speed]})
    model, state, control, solver, dt = make_solver(case, pos, 2 * clamp, np.zeros_like(pos))
    coupler = Coupler(solver, solver.structure, control)
    expected = sigma_f * b * h * h / (6.0 * a)
    k = RHO_W * G * b
    beta = (k / (4.0 * E * b * h ** 3 / 12.0)) ** 0.25
    t, fz = [], []
    first = np.nan
    where = np.nan
    # three times as long as the block takes to the tip deflection of the expected load
    t_end = 3.0 * expected * a ** 3 / (3.0 * E * b * h ** 3 / 12.0) / speed
    while state.t < t_end:
        coupler.step(state, dt)
        t.append(state.t)
        fz.append(abs(solver.structure.reaction(state)[2]))
        if np.isnan(first) and state.failed.any():
            # the first failure anywhere, the clamped points included (where: its distance
            # from the clamp's face, negative inside the clamp)
            first = recent_mean(fz, dt)
            x_failed = pos[state.failed != 0, 0] - root_x
            where = float(x_failed[np.argmin(np.abs(x_failed))])
    if not abs(where) <= 2.0 * dx:
        first = np.nan            # it did not break at its root: the check fails
    return Check("floating cantilever (3D)", method, "load at first failure (N)", first,
                 expected, 0.15,
                 f"dx = {dx} m ({n_d} particles through the depth), L = {L:g} m, "
                 f"beta L = {beta * L:.2f}, E = {E:g} Pa, sigma_f = {sigma_f:g} Pa, pushed "
                 f"{speed} m/s; first failure {where:.3f} m from the root; peak load "
                 f"{max(fz) if fz else np.nan:.4g} N; failed {state.failed.mean():.1%}",
                 {"time": np.array(t), "block_force": np.array(fz)})
