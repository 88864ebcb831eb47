"""The SPH passes as declarations: which pure functions each pass composes, over which
neighbour list, reading which records. sph/drivers.py turns them into the compiled functions
of the modules in sph/generated/, one per formulation (``python -m iceload.sph.passes`` after
a change here or in a function's parameters; a test checks the generated modules are
current).

A pass is one loop over particles i (one thread each, each writing only particle i's
entries); its sweeps run over the support list (sph/support.py: the neighbours within the
support plus a thin skin, kept between steps, so the pair functions have no distance test).
Skipped particles (``skip``: out of every sum) have no pairs and no sweep.
"""
from __future__ import annotations

from .drivers import Pass, Sweep
from .physics import approximation as ap
from .physics import mls_pairs as ml
from .physics import renormalized as rn
from .physics import stabilization as st
from .physics import tl_pairs as tl

_M = ("m00", "m01", "m02", "m10", "m11", "m12", "m20", "m21", "m22",
      "l00", "l01", "l02", "l10", "l11", "l12", "l20", "l21", "l22")
_S = ("s0", "s1", "s2", "t0", "t1", "t2", "b0", "b1", "b2", "pv")
_F = ("f0", "f1", "f2")
_FT = ("f0", "f1", "f2", "t00", "t01", "t02", "t10", "t11", "t12", "t20", "t21", "t22",
       "p_stab")
_XV = {"xi": ("xi0", "xi1", "xi2"), "vi": ("vi0", "vi1", "vi2")}
_KERNEL = {"h": "kern.h", "kind": "kern.kind", "dim": "kern.dim"}
# the material table and Monaghan's coefficients, for the passes with artificial viscosity
_VISCOSITY = {"mat": "law.table", "alpha": "visc.alpha", "beta": "visc.beta"}

DEFORMATION_STRESS = Pass(
    name="deformation_stress_pass",
    doc="""Per particle: correction matrix, velocity gradient, stress update, failure.

    Records (records.py): pts Particles, pairs Pairs, kern Kernel, ice IceFields (updated),
    law Law, out Gradients (C_i, L_i), work Work (accumulated).

    M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij, C_i = M_i^{-T} (physics/gradient.py),
    L_i = sum_j V_j (v_j - v_i) (x) C_i grad_i W_ij, sigma_i from
    constitutive/ice.advance_particle_stress (the stress, plastic and crushed-layer work into
    work). The density is advanced afterwards, in corrected_stress_pass, so that every
    particle here reads start-of-step volumes pts.vol = m / rho (no dependence on the order
    of the threads).""",
    args=("pts", "pairs", "kern", "ice", "law", "dt", "out", "work"),
    bind={"x": "pts.x", "v": "pts.v", "vol": "pts.vol", "skip": "pts.skip", **_KERNEL,
          "C_out": "out.correction", "L_out": "out.velocity_gradient"},
    setup=rn.gradient_constants,
    start=(rn.position_velocity,),
    sweeps=(Sweep(rn.deformation_pair, _M, when="not skip[i]"),),
    groups={"kc": ("inv_h", "cg", "kind", "tiny"), **_XV, "M": _M},
    finish=(rn.correction_and_gradient, rn.stress_update),
)

STABILIZATION = Pass(
    name="stabilization_pass",
    doc="""Zero-energy-mode control of the crushed ice (sph/physics/stabilization.py), per
    particle: T_i, f_i / m_i and the dissipated power into out. weight (N,): 1 for crushed
    particles, 0 for intact ones; coef = c_stab E tau. Records: pts Particles, pairs Pairs,
    kern Kernel, out Stabilization (T_i, a_i, power_i).""",
    args=("pts", "L", "pairs", "kern", "weight", "coef", "out"),
    bind={"x": "pts.x", "v": "pts.v", "mass": "pts.mass", "vol": "pts.vol",
          "skip": "pts.skip", **_KERNEL, "T_out": "out.tensor", "a_out": "out.force",
          "power": "out.power", "L9": "L.reshape((L.shape[0], 9))"},
    setup=st.stabilization_constants,
    start=(rn.position_velocity, st.stabilization_state),
    sweeps=(Sweep(st.neighbour_weight, ("wmax",), op="max", init=None, when="not skip[i]"),
            Sweep(st.stabilization_pair, _FT, when="wmax > 0.0 and not skip[i]")),
    groups={"kc": ("inv_h", "cw", "kind", "h", "coef"), **_XV, "FT": _FT},
    finish=(st.stabilization_out,),
)

CORRECTED_STRESS = Pass(
    name="corrected_stress_pass",
    doc="""Density rho_i <- rho_i exp(-tr(L_i) dt), volume V_i = m_i / rho_i,
    Q_i = (sigma_i - T_i / (2 V_i)) C_i (the stress carried into the variationally consistent
    pair term; T the stabilisation tensor of stabilization_pass, (0, 3, 3) = none) and the
    neighbour record nb[i] (x_i, v_i, m_i, rho_i, V_i and P_i = V_i Q_i: physics/renormalized.SB_*,
    what the momentum pass gathers from the neighbours).""",
    args=("sigma", "C", "L", "x", "v", "mass", "rho", "dt", "Q", "vol", "T", "nb"),
    count="sigma.shape[0]",
    finish=(rn.updated_volume, rn.carried_stress, rn.neighbour_record),
    fastmath=False,
)

MOMENTUM = Pass(
    name="momentum_pass",
    doc="""Per particle, with e_ij = grad_i W_ij and Q = sigma C, P = V Q (corrected_stress_pass):

    a_i = sum_j [ V_j (Q_i + Q_j) e_ij / rho_i - m_j Pi_ij e_ij + m_j (R_i + R_j) f_ij^n e_ij ]

    (V_j / rho_i = m_j / (rho_i rho_j)). The stress term is the adjoint of the renormalized
    velocity gradient of deformation_stress_pass (Bonet & Lok 1999): antisymmetric in (i, j),
    so linear momentum is conserved, and its power is minus the stress power sum V sigma:D, so
    the semi-discrete energy balance is exact. It is summed as
    (Q_i sum_j V_j e_ij + sum_j P_j e_ij) / rho_i: 12 multiply-adds a pair instead of 21.
    The viscosity uses the plain kernel gradient:
    visc_power_i = 0.5 m_i sum_j m_j Pi_ij v_ij . e_ij >= 0 (W) is always a dissipation.
    The last term is Gray's artificial stress (art_eps > 0; f_ij = W_ij / W(dp); R from
    artificial_stress_pass); its exponent n is an integer (Gray's 4 by default), applied by
    multiplications. The test on art_eps is outside the pair loops (two sweeps).
    nb (N, SB_WIDTH): the neighbour records of corrected_stress_pass (x, v, m, rho, V, P).
    Records: pairs Pairs, kern Kernel, law Law (its table), visc Viscosity,
    art ArtificialStress, out Rates (acc_i, visc_power_i).""",
    args=("nb", "Q", "pairs", "kern", "law", "visc", "art", "out"),
    bind={**_KERNEL, **_VISCOSITY,
          "art_eps": "art.eps", "art_n": "art.n", "w_dp": "art.w_dp", "R": "art.R",
          "acc": "out.acc", "visc_power": "out.power"},
    count="nb.shape[0]",
    setup=rn.momentum_constants,
    start=(rn.record_state,),
    sweeps=(Sweep(rn.momentum_pair_with_art, _S + _F, when="art_eps > 0.0"),
            Sweep(rn.momentum_pair, _S, when="not art_eps > 0.0")),
    groups={"c": ("h", "inv_h", "cg", "kind", "c0", "alpha", "beta", "tiny"),
            "bits": ("n0", "n1", "n2", "n3", "n4"),
            "pi": ("xi0", "xi1", "xi2", "vi0", "vi1", "vi2", "rhoi"), "S": _S, "F": _F},
    finish=(rn.acceleration,),
)

ARTIFICIAL_STRESS = Pass(
    name="artificial_stress_pass",
    doc="Gray's artificial stress tensors R_i (N, 3, 3) from sigma and rho (eps > 0).",
    args=("sigma", "rho", "eps", "R"),
    count="sigma.shape[0]",
    finish=(rn.artificial_stress,),
    fastmath=False,
)

_T9 = ("t00", "t01", "t02", "t10", "t11", "t12", "t20", "t21", "t22")
_MOMENTS = ("m1x", "m1y", "m1z", "q00", "q01", "q02", "q11", "q12", "q22", "su0", "su1", "su2",
            *_T9)

MLS_DEFORMATION = Pass(
    name="mls_deformation_pass",
    doc="""Per particle i: moment matrix, its (regularised) inverse, velocity gradient, stress.

    Records: pts Particles (pts.vol the start-of-step volumes vol0), pairs Pairs, kern Kernel,
    ice IceFields (updated), law Law, out Moments (M_i^{-1}, status, L_i), work Work.

    With y_j = x_j - x_i, w_ij = V_j W(|y_j|, h) (V_j = vol0_j, start of step) and the self
    term w_ii = V_i W(0):
        m0 = sum w, m1 = sum w y, M2 = sum w y y^T  ->  M_i^{-1} (physics/mls.mls_inverse),
        L_i = sum_j (v_j - v_i) (x) grad psi_j(x_i),  grad psi_j(x_i) = S^{-1}(y_j - ybar) w_ij,
    accumulated in one neighbour sweep as L_i = [sum w u y^T - (sum w u) ybar^T] S^{-1},
    u_j = v_j - v_i (the self term has u = 0). Then sigma_i from the shared stress update
    (constitutive/ice.py) with the stress, plastic and crushed-layer work, as in the
    symmetric formulation. The density is advanced afterwards (mls_density_pass).""",
    args=("pts", "pairs", "kern", "ql", "ice", "law", "dt", "out", "work"),
    bind={"x": "pts.x", "v": "pts.v", "vol0": "pts.vol", "skip": "pts.skip", **_KERNEL,
          "Minv_out": "out.minv", "status_out": "out.status", "L_out": "out.L"},
    setup=ml.value_constants,
    start=(rn.position_velocity, ml.self_moment),
    sweeps=(Sweep(ml.moment_pair, ("m0",) + _MOMENTS, when="not skip[i]"),),
    groups={"kc": ("inv_h", "cw", "kind"), **_XV, "S": _MOMENTS},
    finish=(ml.moment_inverse_and_gradient, ml.mls_stress_update),
)

MLS_DENSITY = Pass(
    name="mls_density_pass",
    doc="""rho_i <- rho_i exp(-tr(L_i) dt) (continuity), V_i = m_i / rho_i, after the gather pass
    so that every particle of mls_deformation_pass read start-of-step volumes; and the
    neighbour record nb[i] (physics/mls_pairs.MB_*: x_i, v_i, L_i, V_i, rho_i, m_i) that
    mls_stabilization_pass reads.""",
    args=("L", "x", "v", "mass", "rho", "dt", "vol", "nb"),
    count="rho.shape[0]",
    finish=(ml.density_and_record,),
    fastmath=False,
)

MLS_STABILIZATION = Pass(
    name="mls_stabilization_pass",
    doc="""Per particle i: pair forces of the stabilisation and of the viscosity, the tensor
    Q_i = V_i sigma_i - T_i / 2 that the adjoint force contracts with grad psi, dissipation.

    Stabilisation (incremental / rate form, ISTAB = 0), x_ij = x_j - x_i:
        delta_ij = (v_j - v_i) - 0.5 (L_i + L_j) x_ij       (antisymmetric: delta_ji = -delta_ij)
        eta_ij = stab_coef V_i V_j W_ij / (|x_ij|^2 + 0.01 h^2)   (physics/mls.stabilization_eta)
    is the velocity that the linear field of the pair does not explain (zero for every linear
    velocity field, rigid rotations included). The force is the gradient of the dissipation
    function Phi = 1/4 sum_i sum_j eta_ij |delta_ij|^2, f_m = -dPhi/dv_m (L depends on v):
        f_m = sum_j eta_mj delta_mj + 1/2 sum_k T_k grad psi_m(x_k),
        T_k = sum_j eta_kj delta_kj (x) x_kj,
    the second sum being carried by the adjoint force pass through Q_k = V_k sigma_k - T_k/2.
    Its power is exactly -2 Phi = -sum_i visc_i with visc_i = 1/2 sum_j eta_ij |delta_ij|^2 >= 0;
    it conserves linear momentum (antisymmetry and sum_m grad psi_m = 0) and angular momentum
    (Phi is invariant under v -> v + a + Omega x for exactly linear-consistent L).

    Monaghan viscosity as in the symmetric formulation, with e_ij = grad_i W_ij:
        f_i -= m_i sum_j m_j Pi_ij e_ij,   visc_i += 1/2 m_i sum_j m_j Pi_ij v_ij . e_ij >= 0.
    nb (N, MB_WIDTH): the neighbour records of mls_density_pass (x, v, L, current V and
    rho, m); skip (N,) uint8: the rows not formed; sigma (N, 3, 3) the stress.
    Records: pairs Pairs, kern Kernel, law Law (its table), visc Viscosity, out
    Stabilization: tensor Q_i, force f_i (N: mls_force_pass adds the stress force and
    divides by m_i), power visc_i.""",
    args=("nb", "sigma", "skip", "pairs", "kern", "law", "visc", "stab_coef", "out"),
    bind={**_KERNEL, **_VISCOSITY,
          "Q_out": "out.tensor", "f_out": "out.force", "visc_power": "out.power"},
    count="nb.shape[0]",
    setup=ml.pair_constants,
    start=(ml.record_start,),
    sweeps=(Sweep(ml.stabilization_viscosity_pair,
                  ("f0", "f1", "f2", *_T9, "p_stab", "f0", "f1", "f2", "p_visc"),
                  when="not skip[i]"),),
    groups={"c": ("h", "inv_h", "cg", "cw", "kind", "c0", "tiny", "alpha", "beta"),
            "pi": ("xi0", "xi1", "xi2", "vi0", "vi1", "vi2", "rhoi", "voli", "mi"),
            "FT": ("f0", "f1", "f2", *_T9, "p_stab", "p_visc")},
    finish=(ml.stabilization_viscosity_out,),
)

MLS_FORCE = Pass(
    name="mls_force_pass",
    doc="""Adjoint (Galerkin) internal force, gather form, plus the pair forces already in acc:

        f_i = -sum_{k in N(i) + {i}} Q_k grad psi_i(x_k),   Q_k = V_k sigma_k - T_k / 2,
        grad psi_i(x_k) = rows 1..3 of M_k^{-1} p(x_i - x_k) w_ki,  w_ki = V_i W(|x_i - x_k|)

    (V_i = vol0_i, the weight particle i had in M_k; k = i is the self term, y = 0; k runs
    over the support list of i, as the neighbour relation is symmetric, W_ki = W_ik). Because
    sum_i grad psi_i(x_k) = 0 (every k) the forces sum to zero; because sum_i x_i (x) grad
    psi_i(x_k) = I, sum_i f_i (x) x_i = -sum_k Q_k, whose antisymmetric part vanishes (sigma
    symmetric, and the stabilisation part cancels its pair part): no torque. Power:
    sum_i f_i . v_i = -sum_k V_k sigma_k : L_k - sum visc. a_i = f_i / m_i.
    Records: pts Particles (pts.vol = vol0, this step's weights), pairs Pairs, kern Kernel.""",
    args=("pts", "Minv", "Q", "pairs", "kern", "acc"),
    bind={"x": "pts.x", "mass": "pts.mass", "vol0": "pts.vol", "skip": "pts.skip", **_KERNEL},
    setup=ml.value_constants,
    start=(ml.force_start,),
    sweeps=(Sweep(ml.force_pair, ("f0", "f1", "f2"), init=None, when="not skip[i]"),),
    groups={"xi": ("xi0", "xi1", "xi2")},
    finish=(ml.force_out,),
)

INTERPOLATION = Pass(
    name="interpolation_pass",
    doc="""The study's eq. (11): out_i = sum_j V_j f_j W_ij + V_i f_i W(0) (pairs: every
    neighbour within the support; kern Kernel).""",
    args=("x", "vol", "f", "pairs", "kern", "out"),
    bind=_KERNEL,
    start=(ap.self_value,),
    sweeps=(Sweep(ap.value_pair, ("value",), init=None),),
    finish=(ap.store_value,),
    fastmath=False,
)

GRADIENT = Pass(
    name="gradient_pass",
    doc="""The study's eq. (12) (difference = False) or (13) (True) into out (N, 3).""",
    args=("x", "vol", "f", "pairs", "kern", "difference", "out"),
    bind=_KERNEL,
    sweeps=(Sweep(ap.gradient_pair, ("g0", "g1", "g2")),),
    finish=(ap.store_vector,),
    fastmath=False,
)

_MUW = tuple(f"{k}{a}{b}" for k in "muw" for a in range(3) for b in range(3))
_FINV = tuple(f"i{a}{b}" for a in range(3) for b in range(3))

TL_DEFORMATION = Pass(
    name="tl_deformation_pass",
    doc="""Per particle i (not skipped), over its active reference bonds j (records: ref
    Reference, pts Particles (rho and vol written), pairs Pairs, kern Kernel, ice IceFields
    (updated), law Law, out TLFieldsOut (C, F, dF, L, Q, cut written), work Work):

    M_i  = sum_j V0_j (X_j - X_i) (x) g_ij,       C_i = M_i^{-T}  (physics/gradient.py;
           the corrected gradient C_i g_ij is exact for linear fields, 2D: x-y block only),
    F_i  = I + [sum_j V0_j (u_j - u_i) (x) g_ij] C_i^T   (= sum_j V0_j (x_j - x_i) (x) C_i g_ij
           in exact arithmetic; the displacement form gives F = I to round-off at t = 0),
    dF_i = [sum_j V0_j (v_j - v_i) (x) g_ij] C_i^T,
    J_i  = det F_i, L_i = dF_i F_i^{-1}, rho_i = rho0_i / J_i, V_i = m_i / rho_i = V0_i J_i,
    sigma_i from the shared stress update (Jaumann rate, J2 return, failure, with the stress,
    plastic and crushed-layer work, as the symmetric formulation does),
    P_i  = J_i sigma_i F_i^{-T} (first Piola-Kirchhoff), Q_i = P_i C_i (Q_out, the stress
           carried into tl_force_pass; Q_i g_ij = P_i (C_i g_ij)).

    Invalid particle: no active bond left, or J_i outside (j_min, j_max): its reference map is
    meaningless; it gets zero stress, zero Q and L, cut[i] = 1 and failed = newly_failed = 1
    (its density/volume keep their last valid values). The caller removes cut particles from
    the sums from the next step on. Skipped particles get C = I and zero L and Q; F keeps its
    last value. Fd_out holds dF (zero for skipped and invalid particles): since F is linear in
    the positions and the leapfrog drift is x^{n+1} = x^n + dt v^{n+1/2}, F^n = F^{n+1} - dt dF
    exactly (used by the hourglass energy bookkeeping of tl_force_pass).
    The bonds are the active ones (j not skipped, 0 < r0 < support) of the support list
    (sph/support.py, rebuilt when the skip mask changes), which tl_force_pass reads too.""",
    args=("ref", "pts", "pairs", "kern", "ice", "law", "dt", "out", "work"),
    bind={"X": "ref.X", "rho0": "ref.rho0", "j_min": "ref.j_min", "j_max": "ref.j_max",
          "x": "pts.x", "v": "pts.v", "mass": "pts.mass", "rho": "pts.rho", "vol": "pts.vol",
          "skip": "pts.skip", "pair_n": "pairs.n", **_KERNEL, "sigma": "ice.sigma",
          "failed": "ice.failed", "newly_failed": "ice.newly_failed", "C_out": "out.C",
          "F_out": "out.F", "Fd_out": "out.Fd", "L_out": "out.L", "Q_out": "out.Q",
          "cut": "out.cut"},
    count="X.shape[0]",
    setup=tl.gradient_constant,
    start=(tl.reference_start,),
    sweeps=(Sweep(tl.reference_pair, _MUW, when="not skip[i]"),),
    groups={"kc": ("inv_h", "cg", "kind"), "jr": ("j_min", "j_max"),
            "Xi": ("Xi0", "Xi1", "Xi2"), "ui": ("ui0", "ui1", "ui2"),
            "vi": ("vi0", "vi1", "vi2"), "MUW": _MUW, "Finv": _FINV},
    finish=(tl.skipped_fields, tl.deformation_gradient, tl.validity, tl.deformation_rate,
            tl.reference_stress_update, tl.carried_piola),
)

TL_PACK = Pass(
    name="tl_pack_pass",
    doc="""nb[i] = the neighbour record of particle i (physics/tl_pairs.NB_*: Q_i, F_i, dF_i,
    x_i, v_i, X_i, m_i, rho_i, V0_i = m_i / rho0_i and the hourglass weight hg_i: 0 where
    stab = 0 or i is cut, else physics/total_lagrangian.hourglass_weight of its state, 1 for
    elastic ice, the tangent share for ice that flows); records: ref Reference, pts
    Particles, fields TLFieldsOut (read), ice IceFields (read), law Law, hg Hourglass, nb
    (N, NB_WIDTH) out. Why: tl_force_pass reads 40 numbers of each bond's far end j; from
    nine arrays they lie on about a dozen cache lines, from one row on five.""",
    args=("ref", "pts", "fields", "ice", "law", "hg", "nb"),
    bind={"X": "ref.X", "rho0": "ref.rho0", "x": "pts.x", "v": "pts.v", "mass": "pts.mass",
          "rho": "pts.rho", "Q": "fields.Q", "F": "fields.F", "Fd": "fields.Fd",
          "cut": "fields.cut", "sigma": "ice.sigma", "eps_p": "ice.eps_p",
          "crush": "ice.crush", "failed": "ice.failed", "mat": "law.table", "ids": "law.ids",
          "mode": "law.mode", "stab": "hg.stab"},
    count="X.shape[0]",
    finish=(tl.pack_kinematics, tl.pack_hourglass),
    fastmath=False,
)

TL_FORCE = Pass(
    name="tl_force_pass",
    doc="""Per particle i (not skipped), over its active reference bonds j (nb (N, NB_WIDTH) the
    neighbour records of tl_pack_pass, skip (N,) uint8 the rows not formed; records: pairs
    Pairs, kern Kernel, law Law, visc Viscosity, hg Hourglass (its power and work written),
    out Rates (acc_i, visc_power_i)):

    stress (adjoint of dF in tl_deformation_pass, from the internal power
    sum_i V0_i P_i : dF_i = sum_i sum_j V0_i V0_j (v_j - v_i) . P_i C_i g_ij):

        m_i a_i = sum_j V0_i V0_j (Q_i + Q_j) g_ij      (Q = P C, g_ji = -g_ij)

    antisymmetric in (i, j); its power is -sum_i V0_i P_i : dF_i = -sum_i V_i sigma_i : L_i,
    exactly minus the stress power booked in e_int (semi-discrete energy balance);

    hourglass (Ganzenmueller 2015, LAMMPS TLSPH), weighted by the state of both ends
    (w = hourglass_weight, in the records: 1 elastic, the tangent share while the ice flows,
    0 for a cut particle or a failed one without a stress):

        eps_ij = 1/2 (F_i + F_j)(X_j - X_i) - (x_j - x_i),
        kappa_ij = w_i w_j stab E V0_i V0_j W0_ij / max(r0, HG_R_FLOOR h)^2,
        m_i a_i += -kappa_ij eps_ij

    (eps_ji = -eps_ij: antisymmetric; zero for any linear map x = A X + b, so no force under
    uniform deformation or rigid motion); its power, the rate at which it takes kinetic energy,
    hg_i = 1/2 sum_j kappa_ij eps_ij . (v_i - v_j), is not sign-definite (a penalty force stores
    and returns energy) and is added to visc_power_i (the protocol's "viscosity and
    stabilisation" power) so that the energy account closes; hg_work_i += dt hg_i (J);

    Monaghan viscosity in the current configuration with the reference kernel derivative,
    directed along the current pair vector (LAMMPS TLSPH): e_ij = W'(r0) dx / |dx|,
    Pi_ij = monaghan_pi(v_ij . dx, |dx|^2, h, c, (rho_i + rho_j)/2, alpha, beta) (rho current),

        a_i += -sum_j m_j Pi_ij e_ij,   visc_power_i = 1/2 m_i sum_j m_j Pi_ij v_ij . e_ij >= 0

    (central, antisymmetric; v_ij = v_i - v_j). The bond function has no branch (the
    hourglass condition is the factor hg_i hg_j of the records' weights). A current pair
    distance below 1e-12 h (coincident particles) is floored: its viscous term is zero anyway
    (v_ij . dx = 0).""",
    args=("nb", "skip", "pairs", "kern", "law", "visc", "hg", "dt", "out"),
    bind={**_KERNEL, **_VISCOSITY,
          "stab": "hg.stab", "E": "hg.E", "hg_power": "hg.power", "hg_work": "hg.work",
          "acc": "out.acc", "visc_power": "out.power"},
    count="nb.shape[0]",
    setup=tl.bond_force_constants,
    start=(tl.bond_force_start,),
    sweeps=(Sweep(tl.bond_force_pair, ("a0", "a1", "a2", "a0", "a1", "a2", "pv", "a0", "a1", "a2",
                                  "ph"), when="not skip[i]"),),
    groups={"c": ("h", "inv_h", "cg", "cw", "kind", "c0", "alpha", "beta", "tiny", "r_floor",
                  "stab", "E"),
            "pi": ("mi", "v0i", "inv_mi", "Xi0", "Xi1", "Xi2", "xi0", "xi1", "xi2", "vi0",
                   "vi1", "vi2", "rhoi", "hg_i"),
            "qi": tuple(f"qi{a}{b}" for a in range(3) for b in range(3)),
            "A": ("a0", "a1", "a2", "pv", "ph")},
    finish=(tl.bond_force_out,),
)

TL_STRAIN = Pass(
    name="tl_strain_pass",
    doc="""The Green strain norm |E|_F (physics/total_lagrangian.green_strain_norm) of each
    particle not in skip (N,) uint8 into scratch (N,); F (N, 3, 3).""",
    args=("F", "skip", "scratch"),
    count="F.shape[0]",
    finish=(tl.strain_norm,),
    fastmath=False,
)

# the generated modules (sph/generated/<name>.py), one per formulation, and their passes
MODULES = {
    "symmetric": (DEFORMATION_STRESS, STABILIZATION, CORRECTED_STRESS, MOMENTUM,
                  ARTIFICIAL_STRESS),
    "mls": (MLS_DEFORMATION, MLS_DENSITY, MLS_STABILIZATION, MLS_FORCE),
    "total_lagrangian": (TL_DEFORMATION, TL_PACK, TL_FORCE, TL_STRAIN),
    "approximations": (INTERPOLATION, GRADIENT),
}
PASSES = tuple(spec for specs in MODULES.values() for spec in specs)


def main() -> int:
    """Write the modules of sph/generated/ from MODULES."""
    from .drivers import generate, generated_path
    for name, specs in MODULES.items():
        generated_path(name).write_text(generate(specs))
        print(f"wrote generated/{name}.py: {len(specs)} passes")
    return 0

if __name__ == "__main__":
    raise SystemExit(main())
