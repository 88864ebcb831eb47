"""Elastic column: 3D Timoshenko beam elements, clamped base, explicit time integration.

The column is the vertical tube on the z axis (x = y = 0) from ``base_z`` (clamped) to
``top_z`` (free), cut into ``elements`` equal 2-node elements of length ``h``. SI units.

Degrees of freedom
------------------
Six per node, node-major: global index ``6 * node + c`` with
``c = 0..5 = (ux, uy, uz, rx, ry, rz)`` (m, m, m, rad, rad, rad); node 0 is the base
(z = base_z), node ``n_nodes - 1`` the top. Rotations are right-handed about the global
axes, so for small rotations the slope of the axis is ``dux/dz = +ry`` and ``duy/dz = -rx``
(Euler-Bernoulli limit; in a Timoshenko beam the nodal rotation is that of the cross
section, the axis slope adds the shear strain). Every nodal array used by this module,
displacements, velocities, forces, has shape ``(n_nodes, 6)`` in that order; nodal "forces"
are (Fx, Fy, Fz, Mx, My, Mz) in N and N m.

Element (exact Timoshenko element, "interdependent interpolation")
-------------------------------------------------------------------
Bending in each plane uses the 2-node Timoshenko element whose stiffness is exact for
end loads (Przemieniecki 1968, Theory of Matrix Structural Analysis, section 5.6;
Friedman & Kosmatka 1993, Comput. Struct. 47:473). With
``Phi = 12 E I / (kappa G A h^2)`` and DOFs (w1, theta1, w2, theta2), theta = dw/dz::

    K_b = E I / ((1 + Phi) h^3) * [[ 12,   6h,          -12,  6h         ],
                                   [ 6h,  (4 + Phi)h^2, -6h, (2 - Phi)h^2],
                                   [-12,  -6h,           12, -6h         ],
                                   [ 6h,  (2 - Phi)h^2, -6h, (4 + Phi)h^2]]

x-z plane: (w, theta) = (ux, ry); y-z plane: (w, theta) = (uy, -rx). Axial
``E A / h [[1, -1], [-1, 1]]`` on uz, torsion ``G J / h [[1, -1], [-1, 1]]`` on rz. No shear
locking, and a cantilever under tip loads is reproduced exactly by any number of elements:
tip deflection ``P L^3 / (3 E I) + P L / (kappa G A)``, tip rotation ``P L^2 / (2 E I)``.
The element is straight along z, so local and global axes coincide (no transformation).

Section (circular tube, outer diameter Do, wall t, Di = Do - 2t)::

    A = pi/4 (Do^2 - Di^2),  I = pi/64 (Do^4 - Di^4),  J = 2 I,  G = E / (2 (1 + nu))

Shear coefficient: ``kappa = 0.5`` by default, the value for a thin-walled circular tube
(the shear form factor of a thin ring is 2, e.g. Timoshenko & Gere, Mechanics of
Materials; Roark's Formulas for Stress and Strain, table of form factors for shear
deflection). ``kappa="cowper"`` uses Cowper's formula for a hollow circle (Cowper 1966,
J. Appl. Mech. 33:335) with m = Di/Do::

    kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu)(1 + m^2)^2 + (20 + 12 nu) m^2)

(0.53 for a thin tube with nu = 0.3).

Mass
----
Lumped (diagonal): each element gives each of its two nodes ``(rho A + added_mass) h/2`` on
ux, uy, uz, ``rho I h/2`` on rx, ry and ``rho J h/2`` on rz (rotary inertia included).
``added_mass`` (kg/m, e.g. internal water) is added on all three translations.

Damping
-------
Stiffness-proportional (Rayleigh beta) damping ``C = beta K`` with
``beta = 2 zeta / omega_1``, omega_1 the first (bending) natural circular frequency, so that
mode 1 has damping ratio ``zeta = damping_ratio``; mode i has ``zeta omega_i / omega_1``.

Time integration
----------------
Central difference in leapfrog form, damping centred (Crank-Nicolson) in the velocity::

    (M + dt/2 C) v[n+1/2] = (M - dt/2 C) v[n-1/2] + dt (f[n] - K u[n])
    u[n+1] = u[n] + dt v[n+1/2]

on the free DOFs (the 6 base DOFs are held at zero). Without damping M is diagonal and the
step is fully explicit; with damping the banded SPD matrix ``M + dt/2 C`` is Cholesky
factorised once per dt and each step does one banded forward/back substitution. Per mode
this is stable for ``omega dt < 2`` whatever the damping (the centred damping does not
lower the limit, unlike a lagged damping force which would, by a factor ~2 zeta
omega_max / omega_1, i.e. a hundredfold here). :meth:`BeamColumn.stable_dt` returns
``0.9 * 2 / omega_max`` (safety factor 0.9), omega_max the highest natural circular
frequency of the clamped model.

Sign convention of the base reaction
------------------------------------
:meth:`BeamColumn.base_reaction` returns the load that the column transmits to its
support, i.e. the force and the moment about the base point (0, 0, base_z) that the column
exerts ON the foundation (the foundation's reaction on the column is minus this). This is
the convention of ``iceload.contact.loops.support_reaction`` for the rigid column: statically
it equals the applied forces and their moments about the base point; for a lateral load
P (+x) at height L above the base it is (P, 0, 0, 0, +P L, 0), for P in +y it is
(0, P, 0, -P L, 0, 0).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from .beam_loops import _distribute_kernel, _interp_kernel, _leapfrog, _sym_band_matvec

__all__ = ["BeamProperties", "BeamColumn", "BeamState", "tube_section", "cowper_kappa",
           "THIN_TUBE_KAPPA", "DT_SAFETY"]

#: Shear coefficient of a thin-walled circular tube (shear form factor 2).
THIN_TUBE_KAPPA = 0.5
#: Safety factor applied to the central-difference limit 2 / omega_max in stable_dt().
DT_SAFETY = 0.9

_BW = 11            # half bandwidth of K in the node-major 6-DOF ordering (12 DOF element)


# ----------------------------------------------------------------------------- section
def tube_section(outer_diameter: float, wall_thickness: float):
    """(A, I, J) of a circular tube: m^2, m^4, m^4 (J = 2 I, polar moment)."""
    do = float(outer_diameter)
    di = do - 2.0 * float(wall_thickness)
    if not (do > 0.0 and 0.0 <= di < do):
        raise ValueError(f"tube: outer diameter {do:g} m, wall {wall_thickness:g} m: need "
                         "0 < wall <= Do/2")
    area = 0.25 * math.pi * (do * do - di * di)
    inertia = math.pi / 64.0 * (do ** 4 - di ** 4)
    return area, inertia, 2.0 * inertia


def cowper_kappa(outer_diameter: float, wall_thickness: float, poisson_ratio: float) -> float:
    """Cowper (1966) shear coefficient of a hollow circle, m = Di / Do."""
    nu = float(poisson_ratio)
    m = (outer_diameter - 2.0 * wall_thickness) / outer_diameter
    q = (1.0 + m * m) ** 2
    return 6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * m * m)


@dataclass(frozen=True)
class BeamProperties:
    """Section and material of the column (SI).

    E, G: Young's and shear moduli (Pa); rho: density (kg/m^3); A: area (m^2); I: second
    moment of area about a diameter (m^4); J: polar moment (torsion constant, m^4);
    kappa: shear coefficient (-); added_mass: extra translational mass (kg/m);
    outer_diameter, wall_thickness (m): kept for reference (0 if not a tube).
    """
    E: float
    G: float
    rho: float
    A: float
    I: float
    J: float
    kappa: float
    added_mass: float = 0.0
    outer_diameter: float = 0.0
    wall_thickness: float = 0.0

    @classmethod
    def tube(cls, outer_diameter: float, wall_thickness: float, youngs_modulus: float = 2.06e11,
             poisson_ratio: float = 0.3, density: float = 7850.0, added_mass: float = 0.0,
             kappa: float | str = THIN_TUBE_KAPPA) -> "BeamProperties":
        """Circular steel tube; ``kappa`` a number or ``"cowper"`` (see module docstring)."""
        area, inertia, polar = tube_section(outer_diameter, wall_thickness)
        if isinstance(kappa, str):
            if kappa.lower() != "cowper":
                raise ValueError(f"kappa = {kappa!r}: a number or 'cowper'")
            kappa = cowper_kappa(outer_diameter, wall_thickness, poisson_ratio)
        e = float(youngs_modulus)
        return cls(E=e, G=e / (2.0 * (1.0 + float(poisson_ratio))), rho=float(density),
                   A=area, I=inertia, J=polar, kappa=float(kappa),
                   added_mass=float(added_mass), outer_diameter=float(outer_diameter),
                   wall_thickness=float(wall_thickness))

    @classmethod
    def from_config(cls, beam_section, structure_diameter: float,
                    kappa: float | str = THIN_TUBE_KAPPA) -> "BeamProperties":
        """From ``iceload.config.schema.BeamSection``; ``outer_diameter = 0`` means
        ``structure_diameter``."""
        do = beam_section.outer_diameter or structure_diameter
        return cls.tube(do, beam_section.wall_thickness, beam_section.youngs_modulus,
                        beam_section.poisson_ratio, beam_section.density,
                        beam_section.added_mass, kappa)

    @property
    def mass_per_length(self) -> float:
        """Translational mass per metre, rho A + added_mass (kg/m)."""
        return self.rho * self.A + self.added_mass


# ----------------------------------------------------------------------------- state
@dataclass
class BeamState:
    """Mutable time-integration state (arrays of shape (n_nodes, 6), DOF order above).

    After ``BeamColumn.step`` from t_n: ``u`` is the displacement at t_{n+1} = ``t``, ``v``
    the velocity at the half step t_{n+1/2} (the mean velocity over the step just taken),
    ``a`` the acceleration at t_n; ``v + 0.5 dt a`` estimates the velocity at t_{n+1}.
    ``base_load`` holds the load applied directly at the base node in the last step (it
    goes straight into the foundation and is part of base_reaction). Row 0 of u, v, a is
    the clamped base and stays zero.
    """
    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    t: float = 0.0
    steps: int = 0
    base_load: np.ndarray = field(default_factory=lambda: np.zeros(6))
    _w: np.ndarray = field(default=None, repr=False)
    _r: np.ndarray = field(default=None, repr=False)

    def copy(self) -> "BeamState":
        return BeamState(self.u.copy(), self.v.copy(), self.a.copy(), self.t, self.steps,
                         self.base_load.copy())


# ----------------------------------------------------------------------------- column
class BeamColumn:
    """Vertical clamped-free tube from ``base_z`` to ``top_z`` of ``elements`` Timoshenko
    elements (see the module docstring for DOF order, formulas and sign conventions)."""

    def __init__(self, props: BeamProperties, base_z: float, top_z: float, elements: int,
                 damping_ratio: float = 0.0):
        if not top_z > base_z:
            raise ValueError(f"beam: top_z = {top_z:g} must exceed base_z = {base_z:g}")
        if int(elements) < 1:
            raise ValueError("beam: elements must be >= 1")
        if not 0.0 <= damping_ratio < 1.0:
            raise ValueError(f"beam: damping_ratio = {damping_ratio:g} must be in [0, 1)")
        self.props = props
        self.base_z = float(base_z)
        self.top_z = float(top_z)
        self.elements = int(elements)
        self.damping_ratio = float(damping_ratio)
        self.n_nodes = self.elements + 1
        self.n_dof = 6 * self.n_nodes
        self.length = self.top_z - self.base_z
        self.h = self.length / self.elements
        self.z = self.base_z + self.h * np.arange(self.n_nodes)
        p = props
        self.phi = 12.0 * p.E * p.I / (p.kappa * p.G * p.A * self.h ** 2)
        self._ke = self._element_stiffness()
        self._kb = self._assemble_band()                  # full K, upper band (12, n_dof)
        self._m = self._lumped_mass()                     # (n_dof,)
        kf = self._kb[:, 6:].copy()                       # free-free block, same band form
        for r in range(_BW):                              # drop couplings to the base DOFs
            kf[r, :_BW - r] = 0.0
        self._kf = np.ascontiguousarray(kf)
        self._mf = np.ascontiguousarray(self._m[6:])
        self._mfinv = 1.0 / self._mf
        self._omega_max = None
        self._omega1 = None
        self._beta = None
        self._chol = (None, None)                         # (dt, factor of M + dt/2 beta K)

    @classmethod
    def from_config(cls, structure, kappa: float | str = THIN_TUBE_KAPPA) -> "BeamColumn":
        """From ``iceload.config.schema.StructureSection`` (uses its ``beam`` section)."""
        b = structure.beam
        props = BeamProperties.from_config(b, structure.diameter, kappa)
        return cls(props, structure.base_z, structure.top_z, b.elements, b.damping_ratio)

    # ------------------------------------------------------------------ matrices
    def _element_stiffness(self) -> np.ndarray:
        p, h, phi = self.props, self.h, self.phi
        c = p.E * p.I / ((1.0 + phi) * h ** 3)
        kb = c * np.array([[12.0, 6 * h, -12.0, 6 * h],
                           [6 * h, (4 + phi) * h * h, -6 * h, (2 - phi) * h * h],
                           [-12.0, -6 * h, 12.0, -6 * h],
                           [6 * h, (2 - phi) * h * h, -6 * h, (4 + phi) * h * h]])
        ke = np.zeros((12, 12))
        ixz = [0, 4, 6, 10]                               # (ux, ry): theta = +ry
        iyz = [1, 3, 7, 9]                                # (uy, rx): theta = -rx
        syz = np.array([1.0, -1.0, 1.0, -1.0])
        ke[np.ix_(ixz, ixz)] = kb
        ke[np.ix_(iyz, iyz)] = kb * np.outer(syz, syz)
        ka = p.E * p.A / h
        kt = p.G * p.J / h
        ke[np.ix_([2, 8], [2, 8])] = ka * np.array([[1.0, -1.0], [-1.0, 1.0]])
        ke[np.ix_([5, 11], [5, 11])] = kt * np.array([[1.0, -1.0], [-1.0, 1.0]])
        return ke

    def _assemble_band(self) -> np.ndarray:
        kb = np.zeros((_BW + 1, self.n_dof))
        ii, jj = np.nonzero(np.triu(np.ones((12, 12))))
        for e in range(self.elements):
            gi = 6 * e + ii
            gj = 6 * e + jj
            kb[_BW + gi - gj, gj] += self._ke[ii, jj]
        return kb

    def _lumped_mass(self) -> np.ndarray:
        p, h = self.props, self.h
        node = np.array([p.mass_per_length] * 3 + [p.rho * p.I] * 2 + [p.rho * p.J]) * h / 2
        m = np.zeros((self.n_nodes, 6))
        m[:-1] += node
        m[1:] += node
        return m.reshape(-1)

    def stiffness(self) -> np.ndarray:
        """Full assembled stiffness (6 n_nodes, 6 n_nodes), base DOFs included (dense; for
        checks, the solver works on the band form)."""
        n = self.n_dof
        k = np.zeros((n, n))
        for r in range(_BW + 1):
            d = r - _BW                                   # A[j + d, j], d <= 0
            j = np.arange(-d, n)
            k[j + d, j] = self._kb[r, -d:]
        return k + np.triu(k, 1).T

    def mass(self) -> np.ndarray:
        """Lumped diagonal mass (6 n_nodes,): kg on translations, kg m^2 on rotations."""
        return self._m.copy()

    # ------------------------------------------------------------------ modal
    def _scaled_band(self) -> np.ndarray:
        """M^-1/2 K M^-1/2 of the free DOFs in upper band form."""
        s = 1.0 / np.sqrt(self._mf)
        n = s.size
        ab = self._kf.copy()
        for r in range(_BW + 1):
            j = np.arange(n)
            i = j + r - _BW
            ok = i >= 0
            ab[r, ok] *= s[j[ok]] * s[i[ok]]
            ab[r, ~ok] = 0.0
        return ab

    def natural_frequencies(self, k: int = 6, modes: bool = False):
        """Lowest ``k`` natural frequencies (Hz) of the clamped column, undamped, from the
        generalised symmetric eigenproblem K phi = omega^2 M phi on the free DOFs (solved as
        the banded standard problem of M^-1/2 K M^-1/2, scipy.linalg.eig_banded). With
        ``modes=True`` also returns mass-normalised mode shapes, shape (k, n_nodes, 6)."""
        nf = self._mf.size
        k = int(min(k, nf))
        lam, y = sla.eig_banded(self._scaled_band(), lower=False, select="i",
                                select_range=(0, k - 1), eigvals_only=False)
        lam = np.maximum(lam, 0.0)
        f = np.sqrt(lam) / (2.0 * math.pi)
        if not modes:
            return f
        phi = np.zeros((k, self.n_nodes, 6))
        phi[:, 1:, :] = (y / np.sqrt(self._mf)[:, None]).T.reshape(k, self.n_nodes - 1, 6)
        return f, phi

    def omega_max(self) -> float:
        """Highest natural circular frequency (rad/s) of the clamped model."""
        if self._omega_max is None:
            nf = self._mf.size
            lam = sla.eig_banded(self._scaled_band(), lower=False, select="i",
                                 select_range=(nf - 1, nf - 1), eigvals_only=True)
            self._omega_max = math.sqrt(float(lam[0]))
        return self._omega_max

    def stable_dt(self) -> float:
        """Explicit central-difference limit ``DT_SAFETY * 2 / omega_max`` (s), with
        DT_SAFETY = 0.9. The centred damping treatment keeps the undamped limit."""
        return DT_SAFETY * 2.0 / self.omega_max()

    @property
    def beta(self) -> float:
        """Stiffness-proportional damping coefficient 2 zeta / omega_1 (s)."""
        if self._beta is None:
            if self.damping_ratio > 0.0:
                self._omega1 = 2.0 * math.pi * float(self.natural_frequencies(1)[0])
                self._beta = 2.0 * self.damping_ratio / self._omega1
            else:
                self._beta = 0.0
        return self._beta

    # ------------------------------------------------------------------ statics
    def static_displacement(self, nodal_forces) -> np.ndarray:
        """Solve K u = f with the base clamped; ``nodal_forces`` (n_nodes, 6), the base row
        is ignored (reacted by the foundation). Returns u (n_nodes, 6)."""
        f = np.asarray(nodal_forces, dtype=float).reshape(self.n_nodes, 6)
        u = np.zeros((self.n_nodes, 6))
        u[1:] = sla.solveh_banded(self._kf, f[1:].reshape(-1), lower=False).reshape(-1, 6)
        return u

    def static_state(self, nodal_forces) -> BeamState:
        """A state at rest in static equilibrium under ``nodal_forces``."""
        s = self.initial_state()
        s.u[:] = self.static_displacement(nodal_forces)
        s.base_load[:] = np.asarray(nodal_forces, dtype=float).reshape(self.n_nodes, 6)[0]
        return s

    # ------------------------------------------------------------------ dynamics
    def initial_state(self) -> BeamState:
        """State at rest, undeformed (u, v, a zeros of shape (n_nodes, 6))."""
        z = lambda: np.zeros((self.n_nodes, 6))        # noqa: E731
        nf = self._mf.size
        return BeamState(z(), z(), z(), _w=np.zeros(nf), _r=np.zeros(nf))

    def _factor(self, dt: float) -> np.ndarray:
        cdt, cb = self._chol
        if cdt != dt:
            ab = (0.5 * dt * self.beta) * self._kf
            ab[_BW] += self._mf
            cb = np.ascontiguousarray(sla.cholesky_banded(ab, lower=False))
            self._chol = (dt, cb)
        return cb

    def step(self, state: BeamState, nodal_forces, dt: float) -> None:
        """Advance ``state`` by ``dt`` under ``nodal_forces`` (n_nodes, 6) applied at t_n
        (N, N m; e.g. from :meth:`distribute`). Central difference / leapfrog, base node
        clamped, damping centred; see the module docstring. Stable for
        ``dt <= 2 / omega_max`` (:meth:`stable_dt` includes a 0.9 margin); not checked
        here. Cost: one banded K matvec (+ one banded Cholesky solve when damped)."""
        f = np.ascontiguousarray(nodal_forces, dtype=np.float64).reshape(-1)
        if f.size != self.n_dof:
            raise ValueError(f"beam.step: nodal_forces must be ({self.n_nodes}, 6)")
        if state._w is None:
            state._w = np.zeros(self.n_dof - 6)
            state._r = np.zeros(self.n_dof - 6)
        beta = self.beta
        cb = self._factor(dt) if beta > 0.0 else self._kf
        _leapfrog(self._kf, self._mf, self._mfinv, cb, beta, float(dt),
                  state.u.reshape(-1)[6:], state.v.reshape(-1)[6:], state.a.reshape(-1)[6:],
                  f[6:], state._w, state._r)
        state.base_load[:] = f[:6]
        state.t += dt
        state.steps += 1

    def energy(self, state: BeamState) -> tuple[float, float]:
        """(kinetic, strain) energy in J from state.v and state.u; the damping part is not
        included. With the half-step velocity of the leapfrog this is the physical energy
        to O(dt)."""
        v = state.v.reshape(-1)[6:]
        u = state.u.reshape(-1)[6:]
        ku = np.empty_like(u)
        _sym_band_matvec(self._kf, np.ascontiguousarray(u), ku)
        return 0.5 * float(np.dot(self._mf * v, v)), 0.5 * float(np.dot(u, ku))

    def base_reaction(self, state: BeamState, include_damping: bool = True) -> np.ndarray:
        """Load the column transmits to its foundation (6,): (Fx, Fy, Fz, Mx, My, Mz), N and
        N m, moments about the base point (0, 0, base_z); the foundation's reaction on the
        column is minus this. Computed as ``base_load - (K_e (u_e + beta v_e))[base node]``:
        the internal force of the first element (elastic plus, by default, damping force) at
        the base node plus any load applied directly at the base node in the last step.
        This is the section force at the support, so in dynamics it contains the column's
        inertia (it differs from the sum of the applied loads by the inertia forces of
        nodes 1..n). Statically: lateral P (+x) at height L gives (P, 0, 0, 0, +P L, 0).
        Uses state.u (t_{n+1}) and state.v (t_{n+1/2})."""
        ue = state.u[:2].reshape(-1)
        if include_damping and self.beta > 0.0:
            ue = ue + self.beta * state.v[:2].reshape(-1)
        return state.base_load - self._ke[:6] @ ue

    # ------------------------------------------------------------------ geometry
    def _interp(self, field_, z):
        zz = np.asarray(z, dtype=float)
        flat = np.ascontiguousarray(zz.reshape(-1))
        ux = np.empty(flat.size)
        uy = np.empty(flat.size)
        rz = np.empty(flat.size)
        _interp_kernel(np.ascontiguousarray(field_, dtype=np.float64), flat, self.base_z,
                       self.h, self.phi, ux, uy, rz)
        if zz.ndim == 0:
            return float(ux[0]), float(uy[0]), float(rz[0])
        return ux.reshape(zz.shape), uy.reshape(zz.shape), rz.reshape(zz.shape)

    def lateral_offset(self, state: BeamState, z):
        """(ux, uy, rz) of the column axis at heights ``z`` (scalar -> floats, array ->
        arrays of its shape; z clipped to [base_z, top_z]): ux, uy (m) by the exact
        Timoshenko element shape functions (cubic Hermite in the Euler-Bernoulli limit
        Phi -> 0) of the nodal (ux, ry) and (uy, -rx) (Friedman & Kosmatka 1993), so a
        static cantilever deflection line is reproduced exactly between nodes; rz (rad,
        twist) linear between nodes. A surface point at angle a on radius R moves by
        (ux - R rz sin a, uy + R rz cos a). Numba loop, O(len(z))."""
        return self._interp(state.u, z)

    def lateral_velocity(self, state: BeamState, z):
        """(vx, vy, wz) of the axis at heights ``z``, same interpolation, from state.v (the
        half-step velocity)."""
        return self._interp(state.v, z)

    def distribute(self, points, forces) -> np.ndarray:
        """Nodal loads (n_nodes, 6) statically equivalent to point forces ``forces`` (N, 3)
        in N acting ON the column at ``points`` (N, 3) in m (on its surface).

        A point at height z in element (a, b), xi = (z - z_a)/h, gives node a the weight
        1 - xi and node b the weight xi of its force and of its moment about the axis point
        (0, 0, z), (x, y, 0) x F (torsion from tangential forces, bending from vertical
        forces at the radius). Total force and total moment about the base point are
        preserved exactly. Points outside [base_z, top_z] are attached to the end node,
        the moment then taken about that node (so equivalence still holds). The share that
        lands on the base node goes straight into the foundation (see base_reaction).
        One compiled (Numba) pass over the points, O(N), no Python loop."""
        p = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        f = np.ascontiguousarray(forces, dtype=np.float64).reshape(-1, 3)
        if p.shape != f.shape:
            raise ValueError("beam.distribute: points and forces must both be (N, 3)")
        out = np.zeros((self.n_nodes, 6))
        _distribute_kernel(p, f, self.base_z, self.h, self.elements, out)
        return out
