"""A scene two friction tests share: two pebbles held in place, the upper one sliding over the
lower at 5 m/s, frictionless until a test changes their material's friction."""
import polyellipsoid as pe
from yade import wrapper as W
from yade.minieigenHP import Vector3


def slidingPair(law='CundallStrack'):
    """Resets O and builds the pair with an engine of ``law``; returns their FrictMat.

    >>> m = slidingPair('Mindlin')
    """
    O = W.Omega()
    O.reset()
    m = W.FrictMat(young=1e8, poisson=.3, frictionAngle=0., density=2650)
    O.materials.append(m)
    s = pe.PolyEllipsoid((1e-3, .8e-3, .9e-3, 1e-3, .7e-3, .9e-3))
    a = O.bodies.append(pe.body(s, m, pos=Vector3(0, 0, 0)))
    b = O.bodies.append(pe.body(s, m, pos=Vector3(0, 0, 1.55e-3)))
    for i in (a, b):
        O.bodies[i].state.blockedDOFs = 'xyzXYZ'
    O.bodies[b].state.vel = Vector3(5, 0, 0)   # sliding
    O.engines = [W.ForceResetter(), pe.Engine(law=law), W.NewtonIntegrator()]
    O.dt = 1e-7
    return m
