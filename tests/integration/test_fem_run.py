"""FEM runs (method.name = "fem"): elastic bar impact on a rigid wall, energy balance and
hourglass energy, erosion bookkeeping, and the demo case through the command line."""
import json

import numpy as np
import pytest

import iceload
from iceload.cli import main
from iceload.fem.loops import min_live
from iceload.fem.solver import make_fem_solver
from iceload.motion.integrator import max_speed
from iceload.simulation.runner import EnergyAccount
from iceload.verification.common import ELASTIC, base_case
from iceload.verification.impact import contact_measures

E, RHO = 5.0e9, 900.0
C_BAR = np.sqrt(E / RHO)


def fem_bar(length=1.0, width=0.1, spacing=0.025, v0=1.0, wall_radius=100.0, overrides=None):
    """The SPH verification bar (verification.impact.bar_on_wall) meshed with hexahedra: the
    elements sit where the SPH particles are, its front nodes touch the flat wall (a column of
    radius 100 m) at t = 0, the bar moves at v0 (m/s) and is followed for 3.2 L / c."""
    case = base_case("fem", {"case.dimension": 3, "ice.spacing": spacing,
                             "structure.diameter": 2.0 * wall_radius, "ice.gap": 0.0,
                             **(overrides or {})})
    nx = int(round(length / spacing))
    nw = int(round(width / spacing))
    xs = -wall_radius - (np.arange(nx)[::-1] + 0.5) * spacing
    ws = (np.arange(nw) - 0.5 * (nw - 1)) * spacing
    X, Y, Z = np.meshgrid(xs, ws, ws, indexing="ij")
    pos = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    vel = np.zeros_like(pos)
    vel[:, 0] = v0
    model, state, control, structure, solver, dt = make_fem_solver(case, pos, None, vel)
    account = EnergyAccount(model, state, solver)
    rows = []
    while state.t < 3.2 * length / C_BAR:
        solver.step(state, control, dt)
        e = account(state)
        rows.append((state.t, -state.contact_force[:, 0].sum(), e["balance_error"],
                     e["internal"], e["hourglass_energy"]))
    t, fx, bal, internal, hg = np.array(rows).T
    return dict(model=model, state=state, solver=solver, time=t, fx=fx, balance=bal,
                internal=internal, hourglass=hg, area=width * width, v0=v0, length=length)


@pytest.fixture(scope="module")
def bar():
    return fem_bar()


def test_bar_contact_stress_is_rho_c_v0(bar):
    stress, _ = contact_measures(bar["time"], bar["fx"], bar["area"])
    assert stress == pytest.approx(RHO * C_BAR * bar["v0"], rel=0.05)


def test_bar_contact_time_is_2L_over_c(bar):
    _, duration = contact_measures(bar["time"], bar["fx"], bar["area"])
    assert duration == pytest.approx(2.0 * bar["length"] / C_BAR, rel=0.05)


def test_bar_rebounds_at_v0(bar):
    v = np.average(bar["state"].velocity[:, 0], weights=bar["model"].mass)
    assert -v == pytest.approx(bar["v0"], rel=0.05)


def test_bar_energy_balance_and_hourglass_energy(bar):
    assert np.abs(bar["balance"]).max() < 0.01
    k = int(np.argmax(bar["internal"]))
    # internal includes the hourglass dissipation: compare with the rest of it
    assert bar["hourglass"][k] < 0.1 * (bar["internal"][k] - bar["hourglass"][k])


def test_elastic_plate_pushed_on_a_column_keeps_energy_and_hourglass_small(tmp_path):
    """3D contact with bending and corners (hourglass-prone): an elastic 1.5 x 1 x 0.25 m plate
    driven by its boundary band against a 0.5 m column for 10 ms, through the runner."""
    case = iceload.load_case("demo", {
        **ELASTIC, "method.name": "fem", "ice.length": 1.5, "ice.width": 1.0,
        "ice.thickness": 0.25, "structure.diameter": 0.5, "ice.gap": 0.0,
        "ice.boundary_layers": 2, "environment.gravity": 9.81, "time.end": 0.01,
        "time.startup": 0.0,
        "time.output_interval": 1.0e-4, "time.snapshot_interval": 0.0})
    r = iceload.run(case, out_dir=tmp_path / "plate")
    e = r.energy
    assert r.summary["peak_horizontal_force"] > 1.0e6            # it did push on the column
    assert np.abs(e["balance_error"]).max() < 0.01
    k = int(np.argmax(e["internal"]))
    hg, internal = e["hourglass_energy"], e["internal"]
    assert hg[k] < 0.1 * (internal[k] - hg[k])
    assert hg[-1] < 0.1 * (internal[-1] - hg[-1])


def test_crushed_elements_stay_in_the_assembly():
    """The same bar in the crushed mode (the default): the failed layer at the wall goes on as
    crushed ice, no element is eroded, its nodes keep touching the wall, and the energy
    balance closes with the crushed layer's work booked."""
    r = fem_bar(overrides={"ice.failure.max_shear_stress": 1.0e6 / np.sqrt(3.0)})
    s, st = r["solver"], r["state"]
    failed = st.own.failed.astype(bool)
    assert failed.sum() >= 16
    assert s.eroded_elements == 0 and not st.own.eroded.any()
    assert not st.failed.any()                   # no node lost all its elements
    assert st.own.crushed_work[failed].sum() > 0.0
    assert np.abs(r["balance"]).max() < 0.01


def test_too_distorted_is_the_erosion_criterion():
    from iceload.fem.loops import _too_distorted
    assert not _too_distorted(1.0, 1.0, 0.1, 0.025)
    assert _too_distorted(0.05, 1.0, 0.1, 0.025)          # volume ratio below 0.1
    assert _too_distorted(11.0, 1.0, 0.1, 0.025)          # above 10
    assert _too_distorted(1.0, 1.0, 0.02, 0.025)          # shorter than the limit


@pytest.mark.parametrize("mode", ["keep", "remove"])
def test_erosion_books_mass_and_energy(mode):
    """The bar with a von Mises limit of 1 MPa (below its 2.1 MPa impact stress): the layer at
    the wall erodes; its nodes leave the contact; mass kept or removed as asked; the energy
    balance still closes with the eroded elements' work and the removed kinetic energy."""
    r = fem_bar(overrides={"ice.failure.max_shear_stress": 1.0e6 / np.sqrt(3.0),
                           "method.erosion_mass": mode, "method.failed_particles": "zero_stress"})
    s, st, model = r["solver"], r["state"], r["model"]
    failed = st.own.failed.astype(bool)
    m_e = RHO * 0.025 ** 3
    assert s.eroded_elements == failed.sum() >= 16
    assert s.eroded_mass_element == pytest.approx(failed.sum() * m_e, rel=1e-12)
    assert s.eroded_energy == pytest.approx(st.own.stress_work[failed].sum())
    assert s.eroded_energy > 0.0
    dead = st.failed.astype(bool)
    assert dead.sum() >= 25                     # the free front face's 5 x 5 nodes
    assert np.all(st.contact_force[dead] == 0.0)
    total = 40 * 16 * m_e
    if mode == "keep":
        assert model.mass.sum() == pytest.approx(total, rel=1e-12)
        assert s.removed_mass == 0.0
    else:
        assert model.mass.sum() + s.removed_mass == pytest.approx(total, rel=1e-12)
        assert s.removed_mass == pytest.approx(s.eroded_mass_element, rel=1e-6)
        assert s.eroded_kinetic > 0.0
    assert np.abs(r["balance"]).max() < 0.01


def test_mass_scaling_holds_the_step_at_its_floor_and_closes_the_energy_balance():
    """A 0.75 x 0.5 x 0.125 m sheet (dx = 0.0625 m) driven at 3 m/s for 60 ms into a 0.25 m
    column crushes elements to about 0.56 dx. With method.fem.mass_scaling = 0.8,
    stepped as the runner steps (dt = cfl l / (c + |v|max) each step), no step is shorter
    than that of an element of 0.8 dx, the nodal masses are the ice's plus the added mass,
    and the energy balance (the kinetic energy the added mass took booked) still closes."""
    dx, end, floor = 0.0625, 0.06, 0.8
    case = iceload.load_case("demo", {
        "method.name": "fem", "method.fem.mass_scaling": floor, "ice.length": 0.75,
        "ice.width": 0.5, "ice.spacing": dx, "ice.thickness": 0.125,
        "structure.diameter": 0.25, "ice.gap": 0.0, "ice.boundary_layers": 2,
        "time.end": end, "ice.drift_velocity": [3.0, 0.0, 0.0], "time.startup": 0.0})
    model, state, control, structure, solver, dt = make_fem_solver(case)
    account = EnergyAccount(model, state, solver)
    ice_mass = float(model.mass.sum())
    c, cfl = model.material.sound_speed, case.time.cfl
    shortest, step_lengths, balance = np.inf, [], []
    while state.t < end:
        vmax = max_speed(state.velocity)
        dt = solver.stable_dt(state, cfl, vmax)
        step_lengths.append(dt * (c + vmax) / cfl)     # the length this step is set by
        solver.step(state, control, dt)
        shortest = min(shortest, min_live(solver.length))
        balance.append(account(state)["balance_error"])
    assert shortest < 0.7 * dx                     # the crushed elements are below the floor
    assert min(step_lengths) >= floor * dx * (1.0 - 1e-9)
    assert solver.added_mass.sum() > 0.0
    assert model.mass.sum() == pytest.approx(ice_mass + solver.added_mass.sum(), rel=1e-12)
    assert solver.scaling_kinetic > 0.0
    # (the first steps' relative error is of energies near zero)
    assert np.abs(balance[len(balance) // 4:]).max() < 1.0e-3


def test_cli_demo_fem_run_writes_the_usual_outputs(tmp_path):
    out = tmp_path / "demo-fem"
    rc = main(["run", "demo", "--quiet", "--out", str(out), "--set", 'method.name="fem"',
               "--set", "time.end=0.002", "--set", "time.snapshot_interval=0.001"])
    assert rc == 0
    for name in ["loads.csv", "energy.csv", "summary.json", "loads.png", "displacement.png",
                 "particles.pvd", "case.toml"]:
        assert (out / name).is_file(), name
    frames = sorted((out / "vtk").glob("particles_*.vtu"))
    assert frames
    summary = json.loads((out / "summary.json").read_text())
    assert summary["method"] == "fem"
    import meshio
    vtu = meshio.read(frames[-1])
    assert vtu.points.shape[0] == summary["nodes"]
    assert vtu.cells[0].type == "hexahedron"
    assert len(vtu.cells[0].data) == summary["elements"] - summary["eroded_elements"]
    assert "von_mises" in vtu.cell_data and "displacement" in vtu.point_data
    assert summary["particles"] == summary["elements"] == 32 * 32 * 4
    assert summary["nodes"] == 33 * 33 * 5
    for key in ["eroded_mass", "eroded_energy", "hourglass_energy", "failed_fraction",
                "energy_balance_error", "steps", "dt", "peak_horizontal_force"]:
        assert key in summary, key
    assert summary["end_time"] == pytest.approx(0.002)
    header = (out / "energy.csv").read_text().splitlines()[0].split(",")
    assert header[:7] == ["time", "kinetic", "internal", "plastic_work", "contact_work",
                          "external_work", "balance_error"]
    assert {"hourglass_energy", "eroded_mass", "eroded_energy"} <= set(header)
    assert 'name = "fem"' in (out / "case.toml").read_text()


def test_bar_peak_force_agrees_with_symmetric_sph(bar):
    """SPH (symmetric) and FEM within 5 % on the peak contact force of the elastic bar.
    Compared as the peak of the force averaged over 0.05 ms windows (a box filter like the one
    of loads.csv; the contact lasts 0.85 ms): the raw per-step peaks are the Gibbs overshoot of
    each discretisation at the wave front (1.16 and 1.10 x rho c v0 A for SPH and FEM)."""
    from iceload.verification.impact import bar_on_wall
    sph = bar_on_wall("symmetric", 3, spacing=0.025)

    def peak(t, f, window=5.0e-5):
        n = max(1, int(round(window / np.median(np.diff(t)))))
        return np.convolve(f, np.ones(n) / n, mode="valid").max()

    f_sph = peak(sph["time"], sph["fx"])
    f_fem = peak(bar["time"], bar["fx"])
    assert f_fem == pytest.approx(f_sph, rel=0.05)


def test_cantilever_first_bending_frequency():
    """Ice cantilever 1 m x 0.05 m wide x 0.1 m deep, 4 elements through the depth (dx =
    0.025 m, 320 elements), clamped at x = 0 (its end nodes fixed), started with the velocity
    of its first mode: period 2 pi / omega_1, omega_1 = 1.875^2 sqrt(E I / (rho A L^4)).
    One-point elements carry bending as layers of constant strain, I_eff = I (1 - 1/n^2) for n
    layers: about 3 % longer period with n = 4, plus 0.6 % of shear (L/d = 10)."""
    from iceload.verification.common import lattice, period_from_crossings
    L, w, d, n_depth = 1.0, 0.05, 0.1, 4
    dx = d / n_depth
    pos = lattice((int(round(L / dx)), int(round(w / dx)), n_depth), dx,
                  origin=(10.0, -0.5 * w, -0.5 * d))          # 10 m clear of the column
    case = base_case("fem", {"case.dimension": 3, "ice.spacing": dx,
                             "structure.diameter": 0.2, "ice.gap": 0.0})
    beta, sig = 1.875104, 0.734096
    xi = beta * (pos[:, 0] - 10.0) / L
    vel = np.zeros_like(pos)
    vel[:, 2] = 0.005 * (np.cosh(xi) - np.cos(xi) - sig * (np.sinh(xi) - np.sin(xi)))
    model, state, control, structure, solver, dt = make_fem_solver(case, pos, None, vel)
    clamp = np.isclose(model.position0[:, 0], model.position0[:, 0].min())
    model.boundary[:] = clamp
    state.velocity[clamp] = 0.0
    control.drift_velocity[:] = 0.0
    omega = beta ** 2 * np.sqrt(E * (w * d ** 3 / 12) / (RHO * w * d * L ** 4))
    period = 2.0 * np.pi / omega
    tip = np.isclose(model.position0[:, 0], model.position0[:, 0].max())
    z0 = model.position0[tip, 2].mean()
    account = EnergyAccount(model, state, solver)
    t, z = [], []
    while state.t < 2.2 * period:
        solver.step(state, control, dt)
        t.append(state.t)
        z.append(state.position[tip, 2].mean() - z0)
    assert period_from_crossings(np.array(t), np.array(z)) == pytest.approx(period, rel=0.05)
    e = account(state)
    assert abs(e["balance_error"]) < 0.01
    assert e["hourglass_energy"] < 0.1 * (e["internal"] - e["hourglass_energy"])
