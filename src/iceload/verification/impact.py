"""1D elastic ice bar on a rigid wall (docs/physics.md section 4): contact stress rho c v0, contact
time 2L/c, energy balance."""
from __future__ import annotations

import numpy as np

from ..simulation.runner import EnergyAccount
from .common import Check, base_case, make_solver


def bar_on_wall(method="symmetric", dim=3, length=1.0, width=0.1, spacing=0.025, v0=1.0,
                wall_radius=100.0):
    """Bar along x hitting a flat wall (3D: a column of radius 100 m, flat to 1e-5 m over the
    bar; 2D: the plane-strain wall). Returns the time history and the model."""
    case = base_case(method, {"case.dimension": dim, "ice.spacing": spacing,
                              "structure.diameter": 2.0 * wall_radius, "ice.gap": 0.0})
    nx = int(round(length / spacing))
    nw = int(round(width / spacing))
    xs = -wall_radius - (np.arange(nx)[::-1] + 0.5) * spacing
    ws = (np.arange(nw) - 0.5 * (nw - 1)) * spacing
    if dim == 3:
        X, Y, Z = np.meshgrid(xs, ws, ws, indexing="ij")
    else:
        X, Y = np.meshgrid(xs, ws, indexing="ij")
        Z = np.zeros_like(X)
    pos = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    vel = np.zeros_like(pos)
    vel[:, 0] = v0
    model, state, control, solver, dt = make_solver(case, pos, None, vel)
    E, nu, rho = 5.0e9, 0.33, 900.0
    c = np.sqrt(E / rho) if dim == 3 else np.sqrt(E / (rho * (1 - nu ** 2)))
    account = EnergyAccount(model, state, solver)
    times, fx, bal = [], [], []
    while state.t < 3.2 * length / c:
        solver.step(state, control, dt)
        times.append(state.t)
        fx.append(-state.contact_force[:, 0].sum())
        bal.append(account(state)["balance_error"])
    area = width * width if dim == 3 else width
    return dict(model=model, state=state, time=np.array(times), fx=np.array(fx),
                balance=np.array(bal), c=c, area=area, rho=rho, v0=v0, length=length)


def contact_measures(t, fx, area):
    """Mean stress over the middle half of the contact, and the contact duration."""
    on = fx > 0.02 * fx.max()
    first = int(np.argmax(on))
    last = len(on) - 1 - int(np.argmax(on[::-1]))
    a = first + (last - first) // 4
    b = first + 3 * (last - first) // 4
    return fx[a:b].mean() / area, t[last] - t[first]


def bar_checks(method="symmetric", dim=3, spacing=0.025):
    r = bar_on_wall(method, dim, spacing=spacing)
    stress, duration = contact_measures(r["time"], r["fx"], r["area"])
    name = f"elastic bar on a wall ({dim}D)"
    note = f"dx = {spacing} m, {r['model'].num_particles} particles"
    series = {"time": r["time"], "contact_force": r["fx"]}
    vmean = np.average(r["state"].velocity[:, 0], weights=r["model"].mass)
    return [
        Check(name, method, "contact stress (Pa)", stress, r["rho"] * r["c"] * r["v0"], 0.05,
              note, series),
        Check(name, method, "contact time (s)", duration, 2 * r["length"] / r["c"], 0.05, note),
        Check(name, method, "rebound velocity (m/s)", -vmean, r["v0"], 0.05, note),
        Check(name, method, "max |energy balance error|", float(np.abs(r["balance"]).max()),
              0.0, 0.01, "relative to the largest energy term"),
    ]
