"""The structure as a body: the oscillator against the closed form of a damped
single-degree-of-freedom system, the coupler's order, and a rigid column pushed through a
still sheet against the sheet drifting onto the fixed column (Galilean invariance)."""
import math

import numpy as np
import pytest

import iceload
from iceload.config.schema import StructureModel
from iceload.geometry.pose import identity_pose, set_axis_pose, surface_velocity, to_body, to_world
from iceload.model.builder import build
from iceload.structure.structure import STRUCTURE_MODELS


def test_every_structure_model_is_registered():
    assert set(STRUCTURE_MODELS) == {m.value for m in StructureModel}


def test_pose_round_trip_and_rigid_velocity():
    pose = identity_pose()
    set_axis_pose(pose, (0.3, -0.2, 0.1), 0.4, (1.0, 2.0, 0.5), 0.7)
    x = np.array([[1.0, 2.0, 3.0], [-0.5, 0.1, 0.0]])
    assert to_world(pose, to_body(pose, x)) == pytest.approx(x)
    # a rotation by 0.4 rad about z takes the body's x axis to (cos, sin, 0)
    e = to_world(pose, np.array([[1.0, 0.0, 0.0]])) - pose[0:3]
    assert e[0] == pytest.approx([math.cos(0.4), math.sin(0.4), 0.0])
    # at the frame's origin the surface moves at v; one metre out along y, v + w x (0, 1, 0)
    r = pose[0:3] + np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    assert surface_velocity(pose, r) == pytest.approx(np.array([[1.0, 2.0, 0.5],
                                                              [1.0 - 0.7, 2.0, 0.5]]))


def _oscillator(mass=2.0e5, frequency=4.0, zeta=0.05):
    case = iceload.load_case("demo", {"structure.model": "oscillator",
                                      "structure.oscillator.mass": mass,
                                      "structure.oscillator.frequency": frequency,
                                      "structure.oscillator.damping_ratio": zeta,
                                      "ice.spacing": 0.25, "ice.gap": 1.0})
    model, state, control, structure = build(case)
    return structure, state


def _peaks(x):
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]) & (x[1:-1] > 0.0)) + 1
    return i


def test_oscillator_free_decay_matches_the_closed_form():
    """Released from an offset with no ice on it, x(t) = x0 e^(-zeta wn t) cos(wd t + phi):
    damped frequency wd = wn sqrt(1 - zeta^2), logarithmic decrement
    delta = 2 pi zeta / sqrt(1 - zeta^2)."""
    f, zeta = 4.0, 0.05
    structure, state = _oscillator(frequency=f, zeta=zeta)
    state.contact_force[:] = 0.0
    dt = 1.0e-4
    structure.start(0.01)
    xs = []
    for _ in range(int(2.5 / dt)):          # ten periods
        structure.advance(state, dt)
        xs.append(structure.displacement)
    x = np.array(xs)
    peaks = _peaks(x)
    assert len(peaks) >= 8
    period = np.diff(peaks).mean() * dt
    wd = 2.0 * math.pi * f * math.sqrt(1.0 - zeta ** 2)
    assert 2.0 * math.pi / period == pytest.approx(wd, rel=0.01)
    delta = np.log(x[peaks[:-1]] / x[peaks[1:]]).mean()
    assert delta == pytest.approx(2.0 * math.pi * zeta / math.sqrt(1.0 - zeta ** 2), rel=0.01)
    # the pose follows the swing along the drift (+x here)
    assert structure.pose[0] == pytest.approx(structure.displacement)
    assert structure.pose[1] == 0.0 and structure.pose[12] == pytest.approx(structure.velocity)


def test_oscillator_under_a_steady_load_carries_it_to_the_foundation():
    """A constant 1 MN in +x: at rest x = F / k, and the support reaction (k x + c v at the
    waterline) equals the load, its moment F (0 - base_z) about the base."""
    structure, state = _oscillator(zeta=0.5)
    state.contact_force[:] = 0.0
    state.contact_force[0] = (-1.0e6, 0.0, 0.0)        # on the ice: the structure gets +x
    state.contact_point[0] = (0.0, 0.0, 0.0)
    dt = 1.0e-4
    for _ in range(int(3.0 / dt)):
        structure.advance(state, dt)
    k = structure.stiffness
    assert structure.displacement == pytest.approx(1.0e6 / k, rel=1e-4)
    r = structure.reaction(state)
    base_z = structure.base_point[2]
    assert r[0] == pytest.approx(1.0e6, rel=1e-4)
    assert r[4] == pytest.approx(1.0e6 * (0.0 - base_z), rel=1e-4)
    assert abs(r[1]) + abs(r[2]) + abs(r[3]) + abs(r[5]) == 0.0


def test_structure_motion_is_refused_for_an_elastic_structure():
    with pytest.raises(iceload.CaseError, match="structure.motion.velocity"):
        iceload.load_case("demo", {"structure.model": "beam",
                                   "structure.motion.velocity": [-1.5, 0.0, 0.0]})


def _sheet(moving: bool, end: float):
    over = {"ice.spacing": 0.25, "ice.length": 3.0, "ice.width": 4.0, "ice.gap": 0.0,
            "time.ramp": 0.02, "time.startup": 0.0, "time.end": end,
            "time.snapshot_interval": 0.0, "time.output_interval": 1.0e-3,
            "environment.gravity": 0.0, "case.symmetry": "xz", "structure.diameter": 1.0}
    if moving:
        over.update({"ice.drift_velocity": [0.0, 0.0, 0.0],
                     "structure.motion.velocity": [-1.5, 0.0, 0.0]})
    return iceload.load_case("demo", over)


@pytest.fixture(scope="module")
def moving_and_drifting(tmp_path_factory):
    out = tmp_path_factory.mktemp("galileo")
    end = 0.12
    drifting = iceload.run(_sheet(False, end), out / "drifting")
    moving = iceload.run(_sheet(True, end), out / "moving")
    return drifting, moving


def test_a_column_pushed_through_still_ice_meets_the_load_of_ice_drifting_onto_it(
        moving_and_drifting):
    """Galilean invariance: the column moving at -1.5 m/s through a still sheet held by its
    band, and the sheet drifting at +1.5 m/s onto the fixed column, are one problem; the load
    histories agree within 2 % until the ice first fails (after which the two runs' round-off
    grows apart) and the mean load over the run within 5 %."""
    drifting, moving = moving_and_drifting
    # the rows fall at slightly different times: the time step's CFL rule reads the
    # particles' own speed (c + |v|), which is not the same in the two frames
    t = drifting.loads["time"]
    fd = drifting.loads["Fx"]
    fm = np.interp(t, moving.loads["time"], moving.loads["Fx"])
    assert fd.max() > 0.0
    t_fail = drifting.summary["first_failure_time"]
    assert t_fail is not None and moving.summary["first_failure_time"] == pytest.approx(
        t_fail, abs=2e-3)
    elastic = (t > 0.0) & (t < t_fail)
    assert elastic.sum() >= 5
    peak = fd[elastic].max()
    assert np.abs(fm[elastic] - fd[elastic]).max() <= 0.02 * peak
    assert fm.mean() == pytest.approx(fd.mean(), rel=0.05)
    travel = moving.summary["motion"]["displacement_m"]
    assert travel[0] == pytest.approx(-1.5 * (0.12 - 0.5 * 0.02), rel=1e-6)
    assert travel[1] == 0.0 and travel[2] == 0.0


def test_structure_csv_follows_the_prescribed_motion(moving_and_drifting):
    """structure.csv of the moving column: after the ramp it moves at -1.5 m/s with no
    acceleration, its displacement -1.5 (t - ramp / 2); the ice's load on a rigid structure
    is its support reaction (loads.csv). A fixed rigid structure writes no structure.csv."""
    from iceload.io.csv import read_csv
    drifting, moving = moving_and_drifting
    assert not (drifting.out_dir / "structure.csv").exists()
    s = read_csv(moving.out_dir / "structure.csv")
    t = s["time"]
    after = t > 0.03
    assert s["vx"][after] == pytest.approx(-1.5, rel=1e-7)      # the CSV keeps 9 digits
    assert np.abs(s["ax"][after]).max() < 1e-6
    assert s["ux"][after] == pytest.approx(-1.5 * (t[after] - 0.01), rel=1e-7)
    assert np.abs(s["uy"]).max() == 0.0 and np.abs(s["vz"]).max() == 0.0
    assert s["ice_Fx"] == pytest.approx(moving.loads["Fx"], rel=1e-7, abs=1e-3)


def _beam(subcycle):
    case = iceload.load_case("paper-smooth", {"ice.spacing": 0.25, "ice.length": 4.0,
                                              "ice.width": 4.0, "ice.gap": 1.0,
                                              "structure.beam.subcycle": subcycle})
    model, state, control, structure = build(case)
    state.contact_force[:] = 0.0
    state.contact_face[:] = -1
    state.contact_face[0] = 0
    state.contact_force[0] = (-1.0e6, 0.0, 0.0)        # on the ice: the column gets +x
    state.contact_point[0] = (-1.0, 0.0, 0.0)          # on its face, at the waterline
    return structure, state


def test_a_subcycled_column_steps_past_its_limit_and_keeps_its_dynamics():
    """A sudden 1 MN at the waterline, the ice's step 6.5 times the column's explicit limit:
    the subcycled column (7 steps of its own in each) swings about its static deflection at
    its first natural frequency (the displacement's mean over whole periods within 2 % of the
    static one, the period within 2 % of 1 / f1), and reports its substeps; without
    subcycling it limits the step, and the same step would be past its limit."""
    structure, state = _beam(True)
    col = structure.column
    limit = col.stable_dt()
    assert structure.stable_dt() == math.inf
    assert _beam(False)[0].stable_dt() == pytest.approx(limit)
    dt = 6.5 * limit
    loads = col.distribute(state.contact_point[:1], -state.contact_force[:1])
    static = col.lateral_offset(col.static_state(loads), 0.0)[0]
    f1 = col.natural_frequencies(1)[0]
    n = int(round(4.0 / (f1 * dt)))              # four periods
    xs = np.empty(n)
    for k in range(n):
        structure.advance(state, dt)
        xs[k] = structure.pose[0]
    assert structure.max_substeps == 7
    assert np.all(np.isfinite(xs))
    t = (np.arange(n) + 1) * dt
    period = 1.0 / f1
    whole = t <= 4.0 * period
    assert xs[whole].mean() == pytest.approx(static, rel=0.02)
    up = np.flatnonzero((xs[:-1] < static) & (xs[1:] >= static))    # upward crossings
    assert np.diff(t[up]).mean() == pytest.approx(period, rel=0.02)
