"""The recorded run both sphere-limit test files compare: the same spheres as YADE spheres or as
poly-ellipsoids with six equal semi-axes, under the engines given."""
import numpy as np

import polyellipsoid as pe
from yade import wrapper as W, utils
from yade.minieigenHP import Vector3

O = W.Omega()


def run(spheres, boundaries, engines, dt, steps, every, usePE, young=1e7, friction=0.5):
    """spheres: [(pos, radius, vel, angVel)]; boundaries: callables making YADE bodies.
    Returns (array (samples, bodies, 9) of pos, vel, angVel per sample, the spheres' ids)."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=young, poisson=0.3, frictionAngle=friction, density=2600))
    ids = []
    for pos, r, vel, angVel in spheres:
        if usePE:
            b = pe.body(pe.PolyEllipsoid((r,) * 6), mat, pos=Vector3(*pos))
        else:
            b = utils.sphere(pos, r, material=mat)
        b.state.vel = Vector3(*vel)
        pe.setAngularVelocity(b, Vector3(*angVel))
        ids.append(O.bodies.append(b))
    for make in boundaries:
        O.bodies.append(make(mat))
    O.engines = engines
    O.dt = dt
    out = []
    for k in range(steps // every):
        # O.step, not O.run(n, True): the latter waits ~0.1 s per call for the worker to stop.
        for _ in range(every):
            O.step()
        out.append([list(O.bodies[i].state.pos) + list(O.bodies[i].state.vel) + list(O.bodies[i].state.angVel)
                     for i in ids])
    return np.array(out), ids
