"""SPH formulations: each module lists its passes, the fields it needs and its stable dt;
each is registered in the method registry (config/methods.py), which names its class.

The protocol (see symmetric.py, the reference implementation):

- ``__init__(model)``; ``name``; ``passes`` (names, in order); ``fields``;
- ``allocate(state)``: set ``state.own`` to a dataclass of the formulation's own evolving
  per-particle arrays, or leave it None (called once by the solver before the first step);
- ``skip_mask(state)``: particles out of the SPH sums (the failure mode's rule,
  constitutive/failure.leaving_sums, and any of the formulation's own, such as TL's cut
  particles);
- ``stable_dt(state, cfl, vmax)``;
- ``internal_acceleration(state, nlist, dt, skip=None)``: with ``skip`` the step's skip
  mask, which the solver takes once at the start of the step (None: take it yourself);
  advance stress, density and failure over dt
  and fill ``state.acceleration`` (internal forces / mass), ``state.visc_power`` (W,
  dissipation of viscosity and stabilisation), and accumulate ``state.stress_work`` and
  ``state.plastic_work`` (J).
"""
from ...config.methods import method_spec


def formulation_class(name):
    spec = method_spec(name)
    if not spec.is_sph:
        raise KeyError(f"{spec.name!r} is not an SPH formulation")
    return spec.load()


def make_formulation(name, model, method=None):
    """The formulation ``name`` for ``model``; ``method`` (the case's MethodSection) supplies
    the formulation's own keys (its registry entry's ``options``)."""
    return formulation_class(name)(model, **method_spec(name).options_from(method))
