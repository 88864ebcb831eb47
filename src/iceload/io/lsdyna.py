"""LS-DYNA keyword deck of a resolved case (``iceload export lsdyna``), for a cross-check of
iceload in LS-DYNA: the same ice (SPH particles or the FEM hexahedra), material, failure
criteria, structure surface, contact, drive, gravity, time and outputs. docs/lsdyna.md says
what the deck holds and what has no LS-DYNA equivalent.

This module sits in the io layer, below the builders: it imports none of them. The caller
(the CLI) builds the case's model as a run would (``model.builder.build`` for the SPH methods,
``fem.builder.build_fem`` for FEM) and hands it to :func:`deck_input`, which reads only
attributes (``model.position0``, ``.mass``, ``.boundary``, ``.removed_at_start``; the
structure's surface ``structure.mesh.vertices`` / ``.faces``, the triangles the contact and the
VTP frames use; the FEM ``mesh.conn``); :func:`deck_text` and :func:`write_deck` are pure
functions of that :class:`DeckInput`.

**Formulation codes** (``*CONTROL_SPH`` FORM; LS-DYNA Keyword User's Manual, Volume I,
*CONTROL_SPH, variable FORM, as reproduced in the field documentation of ansys-dyna-core
0.12.1's ``ControlSph.form``, which is generated from the manual):

    method.name        FORM   LS-DYNA's name
    symmetric          3      symmetric renormalized approximation
    total_lagrangian   8      total Lagrangian formulation with renormalization
    mls                12     moving least-squares based formulation (MPP only)

the three formulations of the study (Filatov 2022), which ran LS-DYNA. ``fem`` is written as
8-node solids (``*SECTION_SOLID`` ELFORM = 1, one-point integration, with ``*HOURGLASS``
IHQ = 1, the Flanagan-Belytschko viscous form, QM = ``method.fem.hourglass``).

**Failed particles** (``*CONTROL_SPH`` IEROD, same source): ``keep`` 0 (particles stay
active), ``zero_stress`` 1 (deactivated, stress set to zero), ``remove`` 2 (totally
deactivated), ``pressure_only`` 3 (totally deactivated, the volumetric response kept *if an
EOS is defined*: MAT_PLASTIC_KINEMATIC has none), ``crushed`` has no equivalent and is
written as 1, the study's nominal setting. ``method.failed_contact = false`` is ICONT = 1.

**Failure criteria** (``*MAT_ADD_EROSION``, same manual, fields SIGP1 and SIGVM): SIGP1 is the
maximum principal stress at failure (``ice.failure.max_principal_stress``), SIGVM the
equivalent (von Mises) stress at failure, here sqrt(3) x ``ice.failure.max_shear_stress``, the
von Mises stress at which iceload's shear criterion fails; NCS = 1 (either criterion fails the
point). LS-DYNA has no maximum shear *stress* criterion (EPSSH is a shear strain), so a
Tresca reading of "max shear stress" is not what either code does.

Cards are fixed format: 10-character fields, 8 to a line; ``*NODE`` 8 + 16 + 16 + 16,
``*ELEMENT_SPH`` 8 + 8 + 16, element cards 8-character integers; ``*ELEMENT_SOLID`` in the
one-line form EID PID N1..N8. Units SI (kg, m, s, N, Pa).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._version import __version__
from ..errors import CaseError
from ..failure_modes import FAILURE_MODES, failure_mode
from .keyword_cards import card as _card, comment as _comment, names as _names
from .keyword_cards import real_field as _f

FORM = {"symmetric": 3, "total_lagrangian": 8, "mls": 12}
FORM_NAMES = {3: "symmetric renormalized approximation",
              8: "total Lagrangian formulation with renormalization",
              12: "moving least-squares based formulation (MPP only)"}
IEROD = {m.name: m.ierod for m in FAILURE_MODES}      # the failure-mode registry's

# part, section, material and set numbers of the deck
ICE, STRUCTURE = 1, 2
BAND_SET, ICE_SET = 1, 2
RAMP_CURVE, ZERO_CURVE, GRAVITY_CURVE = 1, 2, 3
HOURGLASS_ID = 1
SHELL_THICKNESS = 1.0e-3    # m, of the rigid shells: half of it offsets the contact surface
RAMP_SAMPLES = 51           # points of the half-cosine drive ramp curve
FRICTION_DECAY = 100.0      # s/m, DC when static and dynamic friction differ


@dataclass(frozen=True)
class DeckInput:
    """What the deck is written from: the resolved case and its built model's arrays."""
    case: object                   # the resolved, validated CaseConfig
    points: np.ndarray             # (N, 3) SPH particle or FEM node positions (m)
    mass: np.ndarray               # (N,) kg: SPH particle masses (FEM: lumped, unused)
    band: np.ndarray               # (N,) bool: the point keeps the prescribed drift velocity
    hexahedra: np.ndarray | None   # (E, 8) node indices (FEM), order of fem.elements.SIGNS
    surface_vertices: np.ndarray   # (V, 3) the structure's surface (m)
    surface_faces: np.ndarray      # (F, 3) its triangles, counter-clockwise seen from outside
    ramp: np.ndarray               # (k, 2) time and factor of the drift velocity (ramp_points)
    removed: int = 0               # lattice cells removed where the structure overlaps the ice
    sound_speed: float = 0.0       # m/s, the ice's P-wave speed (the model's material)

    @property
    def is_sph(self) -> bool:
        return self.hexahedra is None


def check_case(case) -> None:
    """Raise CaseError if the deck cannot be written for ``case`` (before anything is built)."""
    if case.case.dimension != 3:
        raise CaseError(f"case.dimension = {case.case.dimension}: the LS-DYNA export writes "
                        "3D cases only (the plane-strain wall has no surface mesh)")
    symmetry = case.case.symmetry
    if symmetry != "none":
        raise CaseError(f"case.symmetry = {symmetry!r}: the LS-DYNA export writes the whole "
                        "problem (a half model needs a symmetry plane in the deck, which it "
                        "does not write); export with --set case.symmetry='none'")
    if case.ice.regions:
        raise CaseError(f"ice.regions ({len(case.ice.regions)}): the LS-DYNA export writes one "
                        "ice material (one part); export without the regions")
    if case.method.mass_scale != 1.0:
        raise CaseError(f"method.mass_scale = {case.method.mass_scale:g}: the LS-DYNA export "
                        "writes the ice at its own mass (its mass scaling, DT2MS, is written "
                        "for FEM's method.fem.mass_scaling only); export with --set "
                        "method.mass_scale=1")
    name = _value(case.method.name)
    if name not in FORM and name != "fem":
        raise CaseError(f"method.name = {name!r}: no LS-DYNA counterpart is known for it "
                        f"(the export writes {', '.join(FORM)} and fem)")


def deck_input(case, model, control, structure, mesh=None) -> DeckInput:
    """The DeckInput of a built model: ``model`` the Model of ``model.builder.build(case)``
    (SPH) or of ``fem.builder.build_fem(case)`` with its ``mesh`` (FEM), ``control`` and
    ``structure`` the drive Control and the structure model either returns (the drive ramp
    is sampled from ``control.band_velocity``, the run's own)."""
    check_case(case)
    if (mesh is None) != (_value(case.method.name) in FORM):
        raise CaseError(f"method.name = {_value(case.method.name)!r}: "
                        + ("an SPH method takes no mesh" if mesh is not None else
                           "FEM needs its hexahedral mesh"))
    surface = getattr(structure, "mesh", None)
    if surface is None:
        raise CaseError("the structure has no surface mesh to export")
    return DeckInput(case=case,
                     points=np.asarray(model.position0, dtype=np.float64),
                     mass=np.asarray(model.mass, dtype=np.float64),
                     band=np.asarray(model.boundary).astype(bool),
                     hexahedra=None if mesh is None else np.asarray(mesh.conn, dtype=np.int64),
                     surface_vertices=np.asarray(surface.vertices, dtype=np.float64),
                     surface_faces=np.asarray(surface.faces, dtype=np.int64),
                     ramp=ramp_points(case, control),
                     removed=int(getattr(model, "removed_at_start", 0)),
                     sound_speed=float(model.material.sound_speed))


def write_deck(inp: DeckInput, path) -> Path:
    """Write the deck to ``path`` (through a temporary file renamed when whole)."""
    path = Path(path)
    text = deck_text(inp)
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(text, encoding="ascii")
        tmp.replace(path)
    except OSError:
        tmp.unlink(missing_ok=True)
        raise
    return path


# -- the deck ---------------------------------------------------------------------------

def deck_text(inp: DeckInput) -> str:
    """The keyword deck of ``inp`` as text."""
    case = inp.case
    out: list[str] = ["*KEYWORD"]
    out += _header(inp)
    out += ["*TITLE", f"iceload {case.case.name} {_value(case.method.name)}"[:80]]
    out += _controls(inp)
    out += _outputs(inp)
    out += _ice_part(inp)
    out += _structure_part(inp)
    out += _contact(inp)
    out += _drive(inp)
    out += _gravity(inp)
    out += _nodes(inp)
    out += _elements(inp)
    out.append("*END")
    return "\n".join(out) + "\n"


def _header(inp: DeckInput) -> list[str]:
    case = inp.case
    n = inp.points.shape[0]
    kind = (f"{n} SPH particles" if inp.is_sph else
            f"{inp.hexahedra.shape[0]} 8-node solids on {n} nodes")
    lines = [f"iceload {__version__}: LS-DYNA keyword deck of case '{case.case.name}', "
             f"method.name = {_value(case.method.name)!r}",
             "units: SI - kg, m, s, N, Pa (density kg/m^3, stress Pa, force N, time s)",
             "written by `iceload export lsdyna`; what the deck holds and what has no "
             "LS-DYNA equivalent: docs/lsdyna.md",
             f"part {ICE}: the ice, {kind} ({int(inp.band.sum())} in the drive band, "
             f"node set {BAND_SET}); {inp.removed} lattice cells removed inside the structure",
             f"part {STRUCTURE}: the structure, rigid and fixed, "
             f"{inp.surface_faces.shape[0]} triangles (ELEMENT_SHELL with N4 = N3) on "
             f"{inp.surface_vertices.shape[0]} nodes",
             "support reaction: the contact force on the structure (RCFORC, master side); "
             "iceload's moments are about (0, 0, structure.base_z)"]
    notes = unmatched_options(case, inp.is_sph)
    if notes:
        lines.append("options of this case without an LS-DYNA equivalent:")
        lines += [f"  - {s}" for s in notes]
    return _comment(lines)


def unmatched_options(case, sph: bool) -> list[str]:
    """One line for each setting of ``case`` that the deck cannot carry over exactly."""
    m = case.method
    mode = _value(m.failed_particles)
    out = []
    note = failure_mode(mode).lsdyna_note      # the failure-mode registry's, for IEROD
    if sph and note:
        out.append(f"method.failed_particles = {mode!r}: {note}")
    elif mode == "crushed":
        out.append("method.failed_particles = 'crushed': LS-DYNA erodes a failed solid at "
                   "once (MAT_ADD_EROSION); iceload keeps it as crushed ice ([ice.crushed]) "
                   "and erodes it only when distorted (method.fem.erosion_min_length)")
    elif mode == "pressure_only":
        out.append("method.failed_particles = 'pressure_only': a failed solid is eroded")
    elif mode == "keep" and not sph:
        out.append("method.failed_particles = 'keep': no MAT_ADD_EROSION written (failure "
                   "only flagged)")
    name = _value(m.name)
    if sph:
        if _value(m.kernel) == "quartic":
            out.append("method.kernel = 'quartic' (Lucy W4): no equivalent; written as the "
                       "cubic spline (SPHKERN = 0) of the same support")
        if m.artificial_stress > 0.0:
            out.append(f"method.artificial_stress = {m.artificial_stress:g} (Gray et al.): "
                       "not written")
        if name == "symmetric" and mode == "crushed" and m.symmetric.crushed_stabilization > 0:
            out.append("method.symmetric.crushed_stabilization = "
                       f"{m.symmetric.crushed_stabilization:g} (zero-energy control on pairs "
                       "touching crushed ice): not written")
        if name == "total_lagrangian" and m.total_lagrangian.stabilization > 0:
            out.append("method.total_lagrangian.stabilization = "
                       f"{m.total_lagrangian.stabilization:g} (hourglass control): not written")
        if name == "mls":
            out.append(f"method.mls.stabilization = {m.mls.stabilization:g}: LS-DYNA's "
                       "incremental stabilisation (ISTAB = 0) has no coefficient")
    else:
        if _value(m.fem.erosion_mass) == "remove":
            out.append("method.fem.erosion_mass = 'remove': LS-DYNA keeps an eroded solid's "
                       "mass on its nodes")
    env = case.environment
    if env.water:
        out.append("environment.water = true (buoyancy on the submerged ice): not written; "
                   "the ice sits at its draft")
    st = case.structure
    if _value(st.model) == "beam":
        out.append("structure.model = 'beam' (elastic Timoshenko column): written as a "
                   "rigid, fixed structure")
    if _value(st.model) == "oscillator":
        out.append("structure.model = 'oscillator' (a mass on a spring and damper): written "
                   "as a rigid, fixed structure")
    if _value(case.ice.rate.law) != "none":
        out.append(f"ice.rate.law = {_value(case.ice.rate.law)!r} (strengths scaled by the "
                   "loading rate each step): written at the unscaled strengths")
    if any(st.motion.velocity):
        out.append(f"structure.motion.velocity = {list(st.motion.velocity)}: the structure "
                   "is written fixed (its prescribed motion is not written)")
    if case.static_friction != st.friction:
        out.append(f"static friction {case.static_friction:g} / dynamic {st.friction:g}: "
                   f"written as LS-DYNA's decay FD + (FS-FD) exp(-DC v) with DC = "
                   f"{FRICTION_DECAY:g} s/m, for iceload's stick-slip switch")
    return out


def _dt2ms(inp: DeckInput) -> float:
    """DT2MS of *CONTROL_TIMESTEP: method.fem.mass_scaling f as LS-DYNA's selective mass
    scaling (DT2MS < 0: mass only on the solids whose step l / c is below |DT2MS|), the step
    of an element of length f dx: -f dx / c, c the ice's P-wave speed. 0 (off) otherwise."""
    f = inp.case.method.fem.mass_scaling
    if inp.is_sph or f <= 0.0:
        return 0.0
    return -f * inp.case.ice.spacing / inp.sound_speed


def _controls(inp: DeckInput) -> list[str]:
    case = inp.case
    m = case.method
    out = ["*CONTROL_TERMINATION",
           _names("endtim", "endcyc", "dtmin", "endeng", "endmas"),
           _card(case.time.end, case.time.max_steps, 0.0, 0.0, 0.0),
           "*CONTROL_TIMESTEP",
           _names("dtinit", "tssfac", "isdo", "tslimt", "dt2ms", "lctm", "erode", "ms1st"),
           _card(0.0, case.time.cfl, 0, 0.0, _dt2ms(inp), 0, 0, 0),
           "*CONTROL_BULK_VISCOSITY",
           _names("q1", "q2", "type"),
           _card(m.viscosity_beta, m.viscosity_alpha, 1),
           "*CONTROL_ENERGY",
           _names("hgen", "rwen", "slnten", "rylen"),
           _card(2, 2, 2, 2)]
    if inp.is_sph:
        form = FORM[_value(m.name)]
        mode = _value(m.failed_particles)
        out += _comment([f"FORM = {form}: {FORM_NAMES[form]} (method.name = "
                         f"{_value(m.name)!r}); IEROD = {IEROD[mode]} (method.failed_particles"
                         f" = {mode!r}); ICONT = {0 if m.failed_contact else 1} "
                         "(method.failed_contact)"])
        out += ["*CONTROL_SPH",
                _names("ncbs", "boxid", "dt", "idim", "nmneigh", "form", "start", "maxv"),
                _card(1, 0, 1.0e20, 3, 150, form, 0.0, 1.0e15),
                _names("cont", "deriv", "ini", "ishow", "ierod", "icont", "iavis", "isymp"),
                _card(0, 0, 0, 0, IEROD[mode], 0 if m.failed_contact else 1, 0, 100),
                _names("ithk", "istab", "ql"),
                _card(0, 0, m.mls.ql)]
    return out


def _outputs(inp: DeckInput) -> list[str]:
    t = inp.case.time
    frames = t.snapshot_interval if t.snapshot_interval > 0 else t.end
    out = _comment([f"every time.output_interval = {t.output_interval:g} s; d3plot every "
                    f"{frames:g} s"])
    for key in ("RCFORC", "RBDOUT", "GLSTAT", "MATSUM"):
        out += [f"*DATABASE_{key}", _names("dt", "binary"), _card(t.output_interval, 0)]
    out += ["*DATABASE_BINARY_D3PLOT", _names("dt"), _card(frames)]
    return out


def _ice_part(inp: DeckInput) -> list[str]:
    case = inp.case
    mat = case.ice.material
    fail = case.ice.failure
    m = case.method
    out = ["*PART",
           ("ice - SPH particles" if inp.is_sph else "ice - 8-node solids")
           + f" - method {_value(m.name)}",
           _names("pid", "secid", "mid", "eosid", "hgid", "grav", "adpopt", "tmid"),
           _card(ICE, ICE, ICE, 0, 0 if inp.is_sph else HOURGLASS_ID, 0, 0, 0)]
    if inp.is_sph:
        h = sph_smoothing_length(case)
        out += _comment([f"SPHINI = {h:g} m: half the case's kernel support (the cubic "
                         "kernel's h = smoothing_factor x spacing); HMIN = HMAX = 1: "
                         "constant h as in iceload"])
        out += ["*SECTION_SPH",
                _names("secid", "cslh", "hmin", "hmax", "sphini", "death", "start", "sphkern"),
                _card(ICE, m.smoothing_factor, 1.0, 1.0, h, 1.0e20, 0.0, 0)]
    else:
        out += ["*SECTION_SOLID", _names("secid", "elform", "aet"), _card(ICE, 1, 0),
                "*HOURGLASS",
                _names("hgid", "ihq", "qm", "ibq", "q1", "q2"),
                _card(HOURGLASS_ID, 1, m.fem.hourglass, 0, m.viscosity_beta,
                      m.viscosity_alpha)]
    out += _comment(["the ice: bilinear elastic-plastic, isotropic hardening (BETA = 1)"])
    out += ["*MAT_PLASTIC_KINEMATIC",
            _names("mid", "ro", "e", "pr", "sigy", "etan", "beta"),
            _card(ICE, mat.density, mat.youngs_modulus, mat.poisson_ratio, mat.yield_stress,
                  mat.tangent_modulus, 1.0),
            _names("src", "srp", "fs", "vp"),
            _card(0.0, 0.0, 0.0, 0.0)]
    if inp.is_sph or _value(m.failed_particles) != "keep":
        sigvm = math.sqrt(3.0) * fail.max_shear_stress
        out += _comment([f"failure: SIGP1 = ice.failure.max_principal_stress; SIGVM = sqrt(3)"
                         f" x ice.failure.max_shear_stress = {sigvm:g} Pa (von Mises); NCS = 1"])
        out += ["*MAT_ADD_EROSION",
                _names("mid", "excl", "mxpres", "mneps", "effeps", "voleps", "numfip", "ncs"),
                _card(ICE, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0),
                _names("mnpres", "sigp1", "sigvm", "mxeps", "epssh", "sigth", "impulse",
                       "failtm"),
                _card(0.0, fail.max_principal_stress, sigvm, 0.0, 0.0, 0.0, 0.0, 0.0)]
    return out


def _structure_part(inp: DeckInput) -> list[str]:
    st = inp.case.structure
    b = st.beam
    t = SHELL_THICKNESS
    return ["*PART",
            f"structure - {_value(st.shape)} - rigid and fixed",
            _names("pid", "secid", "mid", "eosid", "hgid", "grav", "adpopt", "tmid"),
            _card(STRUCTURE, STRUCTURE, STRUCTURE, 0, 0, 0, 0, 0),
            "*SECTION_SHELL",
            _names("secid", "elform", "shrf", "nip", "propt"),
            _card(STRUCTURE, 2, 1.0, 2, 1.0),
            _names("t1", "t2", "t3", "t4"),
            _card(t, t, t, t),
            *_comment(["steel of [structure.beam] (its stiffness sets LS-DYNA's contact "
                       "penalty); CMO = 1, CON1 = CON2 = 7: every translation and rotation "
                       "fixed"]),
            "*MAT_RIGID",
            _names("mid", "ro", "e", "pr", "n", "couple", "m", "alias"),
            _card(STRUCTURE, b.density, b.youngs_modulus, b.poisson_ratio, 0.0, 0.0, 0.0, None),
            _names("cmo", "con1", "con2"),
            _card(1.0, 7.0, 7.0),
            _names("lco", "a2", "a3", "v1", "v2", "v3"),
            _card(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)]


def _contact(inp: DeckInput) -> list[str]:
    case = inp.case
    st = case.structure
    c = case.contact
    fs, fd = case.static_friction, st.friction
    dc = 0.0 if fs == fd else FRICTION_DECAY
    # the SPH contact sphere's radius is contact.thickness x spacing: its thickness twice that;
    # FEM nodes lie on the ice surface (contact distance 0)
    sast = 2.0 * c.thickness * case.ice.spacing if inp.is_sph else 0.0
    out = _comment([f"ice (part {ICE}, nodes) on the structure (part {STRUCTURE}): friction FS "
                    f"= {fs:g}, FD = {fd:g}; VDC = contact.damping in % of critical; SFSA = "
                    "SFSB = contact.penalty_scale on LS-DYNA's own penalty",
                    f"SAST = {sast:g} m: " + ("twice the contact sphere radius contact."
                                              "thickness x spacing" if inp.is_sph else
                                              "the nodes touch the surface itself")
                    + f"; SBST = {SHELL_THICKNESS:g} m, the shell thickness"])
    out += ["*CONTACT_AUTOMATIC_NODES_TO_SURFACE",
            _names("surfa", "surfb", "surfatyp", "surfbtyp", "saboxid", "sbboxid", "sapr",
                   "sbpr"),
            _card(ICE, STRUCTURE, 3, 3, 0, 0, 0, 0),
            _names("fs", "fd", "dc", "vc", "vdc", "penchk", "bt", "dt"),
            _card(fs, fd, dc, 0.0, 100.0 * c.damping, 0, 0.0, 1.0e20),
            _names("sfsa", "sfsb", "sast", "sbst", "sfsat", "sfsbt", "fsf", "vsf"),
            _card(c.penalty_scale, c.penalty_scale, sast, SHELL_THICKNESS, 1.0, 1.0, 1.0,
                  1.0)]
    return out


def _far(case) -> float:
    """A time well beyond the run's end: where the deck's constant curves end."""
    return 10.0 * max(case.time.end, case.time.ramp)


def ramp_points(case, control) -> np.ndarray:
    """(k, 2) time and factor of the drive ramp over ``time.ramp``, sampled from the run's
    own ``control.band_velocity`` (the half-cosine rise of model.model.ramp_factor), then 1
    to a time well beyond the end; 1 throughout when the ramp is 0."""
    ramp = case.time.ramp
    if ramp <= 0.0:
        return np.array([[0.0, 1.0], [_far(case), 1.0]])
    v = np.asarray(control.drift_velocity, dtype=np.float64)
    vv = float(v @ v) or 1.0
    t = np.linspace(0.0, ramp, RAMP_SAMPLES)
    f = [float(np.asarray(control.band_velocity(ti)) @ v) / vv for ti in t]
    return np.vstack([np.column_stack([t, f]), [[_far(case), 1.0]]])


def _drive(inp: DeckInput) -> list[str]:
    case = inp.case
    v = np.asarray(case.ice.drift_velocity, dtype=np.float64)
    out = _curve(RAMP_CURVE, "drive ramp (factor of the drift velocity)", inp.ramp)
    out += _curve(ZERO_CURVE, "zero", np.array([[0.0, 0.0], [_far(case), 0.0]]))
    band = np.flatnonzero(inp.band) + 1
    if band.size == 0:
        out += _comment(["ice.boundary_layers = 0: no drive band, no prescribed motion"])
    else:
        out += _node_set(BAND_SET, "drive band: the boundary layers along the back and side "
                                   "edges", band)
        out += _comment([f"the band's velocity: the drift {tuple(float(x) for x in v)} m/s "
                         f"x the ramp (curve {RAMP_CURVE}), all three components"])
        for dof in range(3):
            lc, sf = (RAMP_CURVE, v[dof]) if v[dof] != 0.0 else (ZERO_CURVE, 1.0)
            out += ["*BOUNDARY_PRESCRIBED_MOTION_SET",
                    _names("nsid", "dof", "vad", "lcid", "sf", "vid", "death", "birth"),
                    _card(BAND_SET, dof + 1, 0, lc, sf, 0, 1.0e28, 0.0)]
    if case.time.ramp <= 0.0 and np.any(v != 0.0):
        out += _node_set(ICE_SET, "all the ice", np.arange(1, inp.points.shape[0] + 1))
        out += _comment(["time.ramp = 0: the whole sheet starts at the drift velocity"])
        out += ["*INITIAL_VELOCITY",
                _names("nsid", "nsidex", "boxid", "irigid", "icid"),
                _card(ICE_SET, 0, 0, 0, 0),
                _names("vx", "vy", "vz", "vxr", "vyr", "vzr"),
                _card(v[0], v[1], v[2], 0.0, 0.0, 0.0)]
    return out


def _gravity(inp: DeckInput) -> list[str]:
    g = inp.case.environment.gravity
    if g <= 0.0:
        return _comment(["environment.gravity = 0: no body load"])
    out = _curve(GRAVITY_CURVE, "gravity (constant)",
                 np.array([[0.0, 1.0], [_far(inp.case), 1.0]]))
    out += _comment([f"gravity {g:g} m/s^2 in -z (LS-DYNA's body load opposes the given "
                     "acceleration: a positive value pulls down)"])
    out += ["*LOAD_BODY_Z", _names("lcid", "sf"), _card(GRAVITY_CURVE, g)]
    return out


def _nodes(inp: DeckInput) -> list[str]:
    n = inp.points.shape[0]
    out = ["*NODE", "$#   nid               x               y               z      tc      rc"]
    out += _comment([f"nodes 1-{n}: the ice; {n + 1}-{n + inp.surface_vertices.shape[0]}: the "
                     "structure"])
    for k, p in enumerate(inp.points):
        out.append(f"{k + 1:8d}{_f(p[0], 16)}{_f(p[1], 16)}{_f(p[2], 16)}")
    for k, p in enumerate(inp.surface_vertices):
        out.append(f"{n + k + 1:8d}{_f(p[0], 16)}{_f(p[1], 16)}{_f(p[2], 16)}")
    return out


def _elements(inp: DeckInput) -> list[str]:
    n = inp.points.shape[0]
    if inp.is_sph:
        out = ["*ELEMENT_SPH", "$#   nid     pid            mass"]
        out += [f"{k + 1:8d}{ICE:8d}{_f(m, 16)}" for k, m in enumerate(inp.mass)]
        first_shell = n + 1
    else:
        out = ["*ELEMENT_SOLID",
               "$#   eid     pid      n1      n2      n3      n4      n5      n6      n7      n8"]
        for k, conn in enumerate(inp.hexahedra + 1):
            out.append(f"{k + 1:8d}{ICE:8d}" + "".join(f"{c:8d}" for c in conn))
        first_shell = inp.hexahedra.shape[0] + 1
    out += ["*ELEMENT_SHELL", "$#   eid     pid      n1      n2      n3      n4"]
    out += _comment(["triangles: N4 = N3"])
    for k, tri in enumerate(inp.surface_faces + n + 1):
        out.append(f"{first_shell + k:8d}{STRUCTURE:8d}{tri[0]:8d}{tri[1]:8d}{tri[2]:8d}"
                   f"{tri[2]:8d}")
    return out


# -- helpers -----------------------------------------------------------------------------

def sph_smoothing_length(case) -> float:
    """The h written to SECTION_SPH: half the kernel support (the cubic kernel's h; the
    quartic's support is h, so its cubic equivalent is h / 2)."""
    h = case.smoothing_length
    return 0.5 * h if _value(case.method.kernel) == "quartic" else h


def _curve(lcid: int, title: str, points: np.ndarray) -> list[str]:
    out = _comment([f"curve {lcid}: {title}"])
    out += ["*DEFINE_CURVE", _names("lcid", "sidr", "sfa", "sfo", "offa", "offo", "dattyp"),
            _card(lcid, 0, 1.0, 1.0, 0.0, 0.0, 0)]
    out += [f"{_f(a, 20, 12)}{_f(o, 20, 12)}" for a, o in points]
    return out


def _node_set(sid: int, title: str, ids: np.ndarray) -> list[str]:
    out = _comment([f"node set {sid}: {title} ({ids.size} nodes)"])
    out += ["*SET_NODE_LIST", _names("sid", "da1", "da2", "da3", "da4"),
            _card(sid, 0.0, 0.0, 0.0, 0.0)]
    for k in range(0, ids.size, 8):
        out.append("".join(f"{i:10d}" for i in ids[k:k + 8]))
    return out


def _value(v):
    """An Enum's value, or the value itself."""
    return getattr(v, "value", v)
