# Copied unchanged (below this header) from the PySPH peer benchmark supplied with the project,
# the PySPH peer case of the iceload-vs-PySPH comparison; run by benchmarks/bench_pysph.py in
# benchmarks/.pysph-venv (see setup_venv.sh). Keep it unchanged: the ball geometry is mirrored
# in bench_pysph.py (ball_positions), which checks the particle count PySPH reports.
"""3D analogue of PySPH's rings.py (Gray, Monaghan & Swift 2001 elastic
dynamics) -- two colliding elastic balls, written for benchmarking only.

PySPH's ElasticSolidsScheme hard-codes VelocityGradient2D, so the same
equation set is spelled out here with VelocityGradient3D. Material, kernel
(CubicSpline), hdx=1.5, dt=1e-8 and EPEC/SolidMechStep follow rings.py.
"""
import numpy

from pysph.sph.equation import Group
from pysph.sph.basic_equations import (ContinuityEquation,
                                       MonaghanArtificialViscosity,
                                       XSPHCorrection, VelocityGradient3D)
from pysph.sph.solid_mech.basic import (get_particle_array_elastic_dynamics,
                                        IsothermalEOS,
                                        MomentumEquationWithStress,
                                        HookesDeviatoricStressRate,
                                        MonaghanArtificialStress)
from pysph.base.kernels import CubicSpline
from pysph.solver.application import Application
from pysph.solver.solver import Solver
from pysph.sph.integrator import EPECIntegrator
from pysph.sph.integrator_step import SolidMechStep


class ElasticBalls3D(Application):
    def initialize(self):
        self.E = 1e7
        self.nu = 0.3975
        self.rho0 = 1.0
        self.r = 0.01
        self.dx = 0.000625          # r/dx = 16 -> ~17k particles per ball
        self.hdx = 1.5
        self.h = self.hdx * self.dx
        self.gap = 2 * self.dx
        self.dt = 1e-8
        self.tf = 5e-5

    def create_particles(self):
        r, dx = self.r, self.dx
        x, y, z = numpy.mgrid[-r:r + 1e-9:dx, -r:r + 1e-9:dx, -r:r + 1e-9:dx]
        x, y, z = x.ravel(), y.ravel(), z.ravel()
        keep = numpy.flatnonzero(x * x + y * y + z * z <= r * r)
        x, y, z = x[keep], y[keep], z[keep]
        off = r + self.gap
        xs = numpy.concatenate([x - off, x + off])
        ys = numpy.concatenate([y, y])
        zs = numpy.concatenate([z, z])
        m = numpy.ones_like(xs) * dx ** 3 * self.rho0
        h = numpy.ones_like(xs) * self.h
        rho = numpy.ones_like(xs) * self.rho0
        kernel = CubicSpline(dim=3)
        wdeltap = kernel.kernel(rij=dx, h=self.h)
        pa = get_particle_array_elastic_dynamics(
            name="solid", x=xs, y=ys, z=zs, m=m, rho=rho, h=h,
            constants=dict(wdeltap=wdeltap, n=4, rho_ref=self.rho0,
                           E=self.E, nu=self.nu))
        u_f = 0.059
        pa.u = pa.cs * u_f * (2 * (xs < 0) - 1)
        print('Elastic 3D balls with %d particles' % xs.size)
        return [pa]

    def create_solver(self):
        kernel = CubicSpline(dim=3)
        integrator = EPECIntegrator(solid=SolidMechStep())
        solver = Solver(kernel=kernel, dim=3, integrator=integrator,
                        dt=self.dt, tf=self.tf, pfreq=500)
        return solver

    def create_equations(self):
        s = ['solid']
        return [
            Group(equations=[
                IsothermalEOS('solid', sources=None),
                VelocityGradient3D(dest='solid', sources=s),
                MonaghanArtificialStress(dest='solid', sources=None, eps=0.3),
            ]),
            Group(equations=[
                ContinuityEquation(dest='solid', sources=s),
                MomentumEquationWithStress(dest='solid', sources=s),
                MonaghanArtificialViscosity(dest='solid', sources=s,
                                            alpha=1.0, beta=1.0),
                HookesDeviatoricStressRate(dest='solid', sources=None),
                XSPHCorrection(dest='solid', sources=s, eps=0.5),
            ]),
        ]


if __name__ == '__main__':
    app = ElasticBalls3D()
    app.run()
