"""PySPH's oscillating plate (examples/solid_mech/oscillating_plate.py, Gray et al. 2001) on
crushband's particles: positions, kinds (plate = domain, wall = clamp) and initial velocities from
the first snapshot of a crushband run of the same scene, Wendland C2 (PySPH's WendlandQuintic is the
2D Wendland C2), h, dt and the end time given on the command line. Prints one JSON line: the wall
and CPU time of the solve (compilation excluded), the steps, the particles and the tip deflection series.

usage: pysph_plate.py PARTICLES_H5 OUTDIR h dt end_time E nu rho0 artificial_stress alpha beta
"""
import json
import sys
import time

import h5py
import numpy as np
from pysph.base.kernels import WendlandQuintic
from pysph.examples.solid_mech.oscillating_plate import OscillatingPlate
from pysph.sph.solid_mech.basic import ElasticSolidsScheme, get_particle_array_elastic_dynamics

DOMAIN, CLAMP = 0, 3  # crushband's ParticleKind


class Plate(OscillatingPlate):
    def initialize(self):
        super().initialize()
        (self.h5, self.out, h, dt, tf, E, nu, rho0, eps, alpha, beta) = sys.argv[1:12]
        self.h, self.dt, self.tf = float(h), float(dt), float(tf)
        self.plate_E, self.plate_nu, self.plate_rho0 = float(E), float(nu), float(rho0)
        self.artificial_stress_eps, self.alpha, self.beta = float(eps), float(alpha), float(beta)
        self.series = []

    def create_particles(self):
        with h5py.File(self.h5, "r") as f:
            first = f["snapshots"][sorted(f["snapshots"].keys())[0]]
            x, kind, v = first["position"][()], first["kind"][()], first["velocity"][()]
        plate, wall = kind == DOMAIN, kind == CLAMP
        self.dx_plate = float(np.min(np.diff(np.unique(np.round(x[plate, 0], 12)))))
        m = self.plate_rho0 * self.dx_plate ** 2
        wdeltap = WendlandQuintic(dim=2).kernel(rij=self.dx_plate, h=self.h)
        common = dict(m=m, h=self.h, rho=self.plate_rho0)
        pa = get_particle_array_elastic_dynamics(
            x=x[plate, 0], y=x[plate, 1], v=v[plate, 1], name="plate",
            constants=dict(wdeltap=wdeltap, n=4, rho_ref=self.plate_rho0, E=self.plate_E, nu=self.plate_nu),
            **common)
        wa = get_particle_array_elastic_dynamics(
            x=x[wall, 0], y=x[wall, 1], name="wall", constants=dict(E=self.plate_E, nu=self.plate_nu), **common)
        self.tip = np.flatnonzero(np.isclose(pa.x, pa.x.max()))
        self.particles_total = int(plate.sum() + wall.sum())
        return [pa, wa]

    def create_scheme(self):
        s = ElasticSolidsScheme(elastic_solids=["plate"], solids=["wall"], dim=2,
                                artificial_stress_eps=self.artificial_stress_eps, alpha=self.alpha, beta=self.beta)
        s.configure_solver(kernel=WendlandQuintic(dim=2), dt=self.dt, tf=self.tf)
        return s

    def post_step(self, solver):
        if solver.count % 25 == 24:  # called before the step is counted
            self.series.append((solver.t + solver.dt, float(np.mean(self.particles[0].y[self.tip]))))


if __name__ == "__main__":
    app = Plate()
    app.setup(["-q", "--disable-output", "-d", sys.argv[2], "--tf", sys.argv[5],
               "--timestep", sys.argv[4]])
    start, cpu = time.time(), time.process_time()
    app.solver.solve(False)
    wall, cpu = time.time() - start, time.process_time() - cpu
    print(json.dumps({"wall_seconds": wall, "cpu_seconds": cpu, "steps": int(app.solver.count), "particles": app.particles_total,
                      "time": [t for t, _ in app.series], "tip_deflection": [y for _, y in app.series]}))
