"""The study's discrete SPH approximations, eqs. (11)-(14), over a CSR neighbor list.

(11) function value     <f>_i   = sum_j V_j f_j W_ij
(12) derivative         <grad f>_i = sum_j V_j f_j grad_i W_ij
(13) symmetric gradient <grad f>_i = sum_j V_j (f_j - f_i) grad_i W_ij
     (the difference form, zero for a constant field; with the renormalization
     matrix it is exact for linear fields)
(14) density summation  rho_i   = sum_j m_j W_ij (+ the self term m_i W(0))
The self term j = i is included in (11) and (14); it carries no gradient.
Fields f are (N,) scalars; the list is a Verlet CSR (the neighbours of i are
indices[offsets[i] : offsets[i + 1]]). The pair functions are sph/physics/approximation.py,
their passes sph/passes.py.
"""
from __future__ import annotations

import numpy as np

from ..records import Kernel, Pairs
from .generated.approximations import gradient_pass, interpolation_pass


def _pairs(offsets, indices) -> Pairs:
    return Pairs(offsets[:-1], indices, np.diff(offsets))


def interpolate(x, vol, f, h, offsets, indices, kind, dim):
    """Eq. (11)."""
    out = np.empty(x.shape[0])
    interpolation_pass(x, vol, f, _pairs(offsets, indices), Kernel(h, kind, dim), out)
    return out


def _gradient(x, vol, f, h, offsets, indices, kind, dim, difference):
    out = np.zeros((x.shape[0], 3))
    gradient_pass(x, vol, f, _pairs(offsets, indices), Kernel(h, kind, dim), difference, out)
    return out


def derivative(x, vol, f, h, offsets, indices, kind, dim):
    """Eq. (12)."""
    return _gradient(x, vol, f, h, offsets, indices, kind, dim, False)


def symmetric_gradient(x, vol, f, h, offsets, indices, kind, dim):
    """Eq. (13)."""
    return _gradient(x, vol, f, h, offsets, indices, kind, dim, True)


def summation_density(x, mass, h, offsets, indices, kind, dim):
    """Eq. (14): rho_i = sum_j m_j W_ij including j = i."""
    return interpolate(x, np.ones_like(mass), mass, h, offsets, indices, kind, dim)
