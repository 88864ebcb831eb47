"""The compiled SPH passes, one module per formulation (symmetric, mls, total_lagrangian,
approximations), written by the pass template (sph/drivers.py) from the declarations in
sph/passes.py: ``python -m iceload.sph.passes`` writes them again; do not edit them."""
