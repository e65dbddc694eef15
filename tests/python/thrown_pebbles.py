"""Six pebbles thrown from inside a cylindrical membrane (radius about 10 mm, axis z) outwards and
along it, so that they slide across its triangles' edges: the scene several membrane tests share."""
import math

import polyellipsoid as pe
from yade import wrapper
from yade.minieigenHP import Vector3

O = wrapper.Omega()


def throwPebbles():
    """Appends the pebbles (and their FrictMat 'grain') to O; returns their ids."""
    mat = wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650, label='grain')
    O.materials.append(mat)
    shape = pe.PolyEllipsoid((2e-3, 1.5e-3, 1.8e-3, 1.4e-3, 1.2e-3, 1.3e-3))
    ids = []
    for k in range(6):
        a = 2 * math.pi * k / 6
        b = O.bodies.append(pe.body(shape, mat, pos=Vector3(0.006 * math.cos(a), 0.006 * math.sin(a),
                                                             0.005 + 0.002 * k)))
        O.bodies[b].state.vel = Vector3(math.cos(a) - 0.8 * math.sin(a), math.sin(a) + 0.8 * math.cos(a), 0.3)
        ids.append(b)
    return ids
