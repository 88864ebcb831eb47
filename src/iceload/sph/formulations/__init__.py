"""SPH formulations: each module lists its passes, the fields it needs and its stable dt."""
from .symmetric import SymmetricRenormalized

FORMULATIONS = {"symmetric": SymmetricRenormalized}


def make_formulation(name, model):
    key = getattr(name, "value", name)
    return FORMULATIONS[key](model)
