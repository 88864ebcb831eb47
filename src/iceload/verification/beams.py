"""Vibrating and breaking beams: the oscillating plate of Gray, Monaghan & Swift (2001), the
cantilever of the study's ice, three-point bending of elastic-brittle ice."""
from __future__ import annotations

import math

import numpy as np

from .common import (Check, base_case, lattice, make_solver, period_from_crossings,
                     recent_mean, run_recording)

KL = 1.875104069


def cantilever_mode(x, length):
    """First cantilever mode shape, 1 at the free end (x from the clamp)."""
    k = KL / length
    M = math.sin(KL) + math.sinh(KL)
    N = math.cos(KL) + math.cosh(KL)
    Q = 2.0 * (math.cos(KL) * math.sinh(KL) - math.sin(KL) * math.cosh(KL))
    return (M * (np.cos(k * x) - np.cosh(k * x)) - N * (np.sin(k * x) - np.sinh(k * x))) / Q


def _clamped_beam(n_len, n_clamp, n_depth, n_width, dx, dim):
    """Beam along x from x = 0 (free length n_len dx) clamped over x < 0 (n_clamp layers)."""
    nz = 1 if dim == 2 else n_width
    pos = lattice((n_len + n_clamp, n_depth, nz), dx, (-n_clamp * dx, -0.5 * n_depth * dx,
                                                        0.0 if dim == 2 else -0.5 * nz * dx))
    # keep it far from the column (the 2D wall is at x = -D/2 = -0.005)
    pos[:, 0] -= (n_len + 5) * dx + 1.0
    x_from_clamp = pos[:, 0] - pos[:, 0].min() - n_clamp * dx
    clamp = (x_from_clamp < 0.0).astype(np.uint8)
    return pos, clamp, x_from_clamp


def oscillating_plate(method="symmetric", dx=0.001, periods=1.6, vf=2e-4):
    """Gray et al. (2001): L = 0.2 m, H = 0.02 m, rho = 1000, E = 2 MPa, nu = 0.3975, plane
    strain, clamped over L/4; T = 2 pi / omega, omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)).

    Started with v_y = vf c0 phi(x) (phi the first mode, 1 at the tip): vf = 2e-4 gives a
    tip amplitude of about 0.46 mm (0.23 % of L), the small-amplitude regime of the formula.
    Returns two checks: the period, and "no spurious fracture": the largest stretch of the
    bonds between initial nearest neighbours at the end (an elastic plate at this amplitude
    strains by < 0.1 %; a crack or a tensile-instability clump stretches a bond by 10 % or
    more; the tolerance is 2 %).
    """
    L, H, rho, E, nu = 0.2, 0.02, 1000.0, 2.0e6, 0.3975
    case = base_case(method, {"case.dimension": 2, "ice.spacing": dx,
                              "ice.material.density": rho, "ice.material.youngs_modulus": E,
                              "ice.material.poisson_ratio": nu, "ice.material.tangent_modulus": 0.0,
                              "ice.drift_velocity": [0.0, 0.0, 0.0], "structure.diameter": 0.01})
    n_len, n_depth = int(round(L / dx)), int(round(H / dx))
    L, H = n_len * dx, n_depth * dx           # the plate the particles make
    pos, clamp, xc = _clamped_beam(n_len, max(3, n_len // 4), n_depth, 1, dx, 2)
    bonds = _nearest_bonds(pos, dx)
    K = E / (3.0 * (1.0 - 2.0 * nu))
    c0 = math.sqrt(K / rho)
    vel = np.zeros_like(pos)
    vel[:, 1] = np.where(clamp == 0, vf * c0 * cantilever_mode(np.maximum(xc, 0.0), L), 0.0)
    model, state, control, solver, dt = make_solver(case, pos, clamp, vel)
    k = KL / L
    omega = math.sqrt(E * H ** 2 * k ** 4 / (12.0 * rho * (1.0 - nu ** 2)))
    T = 2.0 * math.pi / omega
    tip = np.argsort(-xc)[:n_depth]
    t, y = _record(solver, state, control, dt, periods * T, tip, 1)
    stretch = _max_stretch(state.position, bonds, dx)
    note = (f"dx = {dx} m ({n_depth} particles through H), {model.num_particles} particles, "
            f"tip amplitude {(y.max() - y.min()) / 2 * 1e3:.2f} mm")
    return [Check("oscillating plate (2D)", method, "period (s)", period_from_crossings(t, y),
                  T, 0.03, note, {"time": t, "tip_y": y}),
            Check("oscillating plate (2D)", method, "max bond stretch at end", stretch, 0.0,
                  0.02, f"{note}; failed {float(state.failed.mean()):.0%}")]


def _nearest_bonds(pos, dx):
    """Pairs of initial nearest neighbours (closer than 1.1 dx)."""
    from scipy.spatial import cKDTree
    return cKDTree(pos).query_pairs(1.1 * dx, output_type="ndarray")


def _max_stretch(pos, bonds, dx):
    r = np.linalg.norm(pos[bonds[:, 1]] - pos[bonds[:, 0]], axis=1)
    return float(np.abs(r / dx - 1.0).max())


def ice_cantilever(method="symmetric", dx=0.025, periods=1.5, vf=2e-4, n_width=None):
    """The study's ice, L = 1 m, 0.1 m deep, 3D: f1 = 1.875^2 / (2 pi)
    sqrt(E I / (rho A L^4)) = 38.07 Hz, which does not depend on the width (n_width
    particles, default square)."""
    L, d = 1.0, 0.1
    case = base_case(method, {"ice.spacing": dx, "ice.drift_velocity": [0.0, 0.0, 0.0],
                              "structure.diameter": 0.01})
    n_len, n_d = int(round(L / dx)), int(round(d / dx))
    n_w = n_width or n_d
    pos, clamp, xc = _clamped_beam(n_len, max(3, n_len // 8), n_d, n_w, dx, 3)
    E, rho = 5.0e9, 900.0
    c = math.sqrt(E / rho)
    vel = np.zeros_like(pos)
    vel[:, 1] = np.where(clamp == 0, vf * c * cantilever_mode(np.maximum(xc, 0.0), L), 0.0)
    model, state, control, solver, dt = make_solver(case, pos, clamp, vel)
    I = d ** 4 / 12.0
    f1 = KL ** 2 / (2.0 * math.pi) * math.sqrt(E * I / (rho * d * d * L ** 4))
    tip = np.argsort(-xc)[:n_d * n_w]
    t, y = _record(solver, state, control, dt, periods / f1, tip, 1)
    T = period_from_crossings(t, y)
    return Check("ice cantilever (3D)", method, "first frequency (Hz)", 1.0 / T, f1, 0.05,
                 f"dx = {dx} m ({n_d} particles through the depth), {model.num_particles} "
                 "particles", {"time": t, "tip_y": y})


def _record(solver, state, control, dt, t_end, idx, comp):
    t, y = run_recording(solver, state, control, dt, t_end,
                         lambda s: s.position[idx, comp].mean())
    return t, y - y[0]


def three_point_bending(method="symmetric", dx=0.0125, speed=0.02, t_end=0.045, out_dir=None,
                        n_width=None):
    """Elastic-brittle ice beam (no plasticity, failure at 4 MPa principal stress) on two
    rigid rollers 0.6 m apart, pushed down at mid-span by a prescribed-velocity patch: the
    support reaction when the first particle fails against F = 2 sigma_f b d^2 / (3 S)
    (d = 0.1 m; b = n_width dx, default 0.1 m)."""
    import tempfile
    from pathlib import Path

    import trimesh

    S, d, over, sigma_f = 0.6, 0.1, 0.05, 4.0e6
    b = n_width * dx if n_width else 0.1
    r_roll = 0.02
    rollers = []
    for xs in (-0.5 * S, 0.5 * S):
        c = trimesh.creation.cylinder(radius=r_roll, height=0.4, sections=64)
        c.apply_transform(trimesh.transformations.rotation_matrix(0.5 * math.pi, [1, 0, 0]))
        c.apply_translation([xs, 0.0, -r_roll])
        rollers.append(c)
    mesh = trimesh.util.concatenate(rollers)
    folder = Path(out_dir or tempfile.mkdtemp(prefix="iceload-3pb-"))
    path = folder / "rollers.stl"
    mesh.export(path)
    case = base_case(method, {"ice.spacing": dx, "structure.shape": "mesh",
                              "structure.mesh.file": str(path),
                              "ice.failure.max_principal_stress": sigma_f,
                              "ice.drift_velocity": [0.0, 0.0, -speed],
                              "method.failed_particles": "zero_stress"})
    L = S + 2 * over
    n = (int(round(L / dx)), int(round(b / dx)), int(round(d / dx)))
    pos = lattice(n, dx, (-0.5 * L, -0.5 * b, 0.0))
    # bottom contact spheres 0.1 mm clear of the rollers: the particles nearest a roller's top
    # line sit off it by `off`; their distance to the roller axis (0, -r) must be r + r_c
    off = np.abs(np.abs(pos[:, 0]) - 0.5 * S).min()
    r_c = case.contact.thickness * dx
    z_bottom = math.sqrt((r_roll + r_c + 1e-4) ** 2 - off ** 2) - r_roll
    pos[:, 2] += z_bottom - pos[:, 2].min()
    top = pos[:, 2] > pos[:, 2].max() - 0.5 * dx
    mid = np.abs(pos[:, 0]) < 1.5 * dx
    load = (top & mid).astype(np.uint8)
    model, state, control, solver, dt = make_solver(case, pos, load, np.zeros_like(pos))
    t, fz = [], []
    structure = solver.structure
    first_failure = np.nan
    loaded = load.astype(bool)
    while state.t < t_end:
        solver.step(state, control, dt)
        t.append(state.t)
        fz.append(-structure.reaction(state)[2])
        if np.isnan(first_failure) and state.failed[~loaded].any():
            # the outer fibre reached sigma_f: the beam breaks. The reaction carries the
            # rattle of the penalty supports (~1 kHz, +-8 %), so the load at failure is its
            # mean over the last millisecond, as the runner filters loads.
            first_failure = recent_mean(fz, dt)
    t, fz = np.array(t), np.array(fz)
    expected = 2.0 * sigma_f * b * d * d / (3.0 * S)
    return Check("three-point bending (3D)", method, "load at first failure (N)",
                 float(first_failure), expected, 0.15,
                 f"dx = {dx} m ({n[2]} particles through the depth), elastic-brittle, push "
                 f"{speed} m/s; peak load {fz.max():.4g} N; failed {state.failed.mean():.1%}",
                 {"time": t, "support_force": fz})
