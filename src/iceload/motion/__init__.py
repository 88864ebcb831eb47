"""Time integration below the solvers: the kick/drift of the leapfrog (integrator.py) and the
kinematics of contact points shared by the SPH and FEM solvers (points.py)."""
