"""The SPH passes as declarations: which pure functions each pass composes, over which
neighbour list, reading which records. sph/drivers.py turns them into the compiled functions
of sph/generated_passes.py (``python -m iceload.sph.passes`` after a change here or in a
function's parameters; a test checks the generated module is current).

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

_M = ("m00", "m01", "m02", "m10", "m11", "m12", "m20", "m21", "m22",
      "l00", "l01", "l02", "l10", "l11", "l12", "l20", "l21", "l22")
_S = ("s0", "s1", "s2", "t0", "t1", "t2", "b0", "b1", "b2", "pv")
_F = ("f0", "f1", "f2")
_FT = ("f0", "f1", "f2", "t00", "t01", "t02", "t10", "t11", "t12", "t20", "t21", "t22",
       "p_stab")
_XV = {"xi": ("xi0", "xi1", "xi2"), "vi": ("vi0", "vi1", "vi2")}
_KERNEL = {"h": "kern.h", "kind": "kern.kind", "dim": "kern.dim"}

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
    bind={**_KERNEL, "mat": "law.table", "alpha": "visc.alpha", "beta": "visc.beta",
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
    bind={**_KERNEL, "mat": "law.table", "alpha": "visc.alpha", "beta": "visc.beta",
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

PASSES = (DEFORMATION_STRESS, STABILIZATION, CORRECTED_STRESS, MOMENTUM, ARTIFICIAL_STRESS,
          MLS_DEFORMATION, MLS_DENSITY, MLS_STABILIZATION, MLS_FORCE, INTERPOLATION, GRADIENT)


def main() -> int:
    """Write sph/generated_passes.py from PASSES."""
    from .drivers import GENERATED, generate
    GENERATED.write_text(generate(PASSES))
    print(f"wrote {GENERATED.name}: {len(PASSES)} passes")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
