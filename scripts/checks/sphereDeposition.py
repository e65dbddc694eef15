"""Settled 200-sphere deposition: our engine (poly-ellipsoids with six equal semi-axes) against
YADE's native sphere run, and YADE against itself with the first sphere moved by 1e-12 of its
radius, which measures how far two runs of this chaotic process drift apart anyway.

Run: make stress   (or /usr/bin/python3 scripts/checks/sphereDeposition.py); prints a table, exits 1
when our run differs from YADE's by more than the native spread plus 1 %.
"""
import math
import os
import random
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename)), '..', '..', 'py'))
import numpy as np  # noqa: E402
import polyellipsoid as pe  # noqa: E402
from yade import wrapper as W, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

O = W.Omega()
R0 = 0.005
LO, HI = Vector3(-0.04, -0.04, 0), Vector3(0.04, 0.04, 1.0)


def spheres():
    rng = random.Random(42)
    return [((rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), 0.01 + 0.002 * i), R0 * rng.uniform(0.8, 1.2))
            for i in range(200)]


def run(usePE, nudge=0.):
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.4, density=2600))
    ids = []
    for k, (pos, r) in enumerate(spheres()):
        if k == 0:
            pos = (pos[0] + nudge * r, pos[1], pos[2])
        b = pe.body(pe.PolyEllipsoid((r,) * 6), mat, pos=Vector3(*pos)) if usePE else utils.sphere(pos, r, material=mat)
        ids.append(O.bodies.append(b))
    O.bodies.append(utils.aabbWalls([LO, HI], thickness=0.01, material=mat))
    g = (0, 0, -9.81)
    if usePE:
        O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0.3, gravity=g)]
    else:
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()]),
                     W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()],
                                       [W.Ip2_FrictMat_FrictMat_FrictPhys()], [W.Law2_ScGeom_FrictPhys_CundallStrack()]),
                     W.NewtonIntegrator(damping=0.3, gravity=g)]
    O.dt = 0.3 * utils.PWaveTimeStep()
    O.run(60000, True)
    pos = np.array([list(O.bodies[i].state.pos) for i in ids])
    radii = np.array([r for _, r in spheres()])
    if usePE:
        c = pe.contacts()
        pairs = list(zip(c['id1'], c['id2']))
    else:
        pairs = [(i.id1, i.id2) for i in O.interactions if i.isReal]
    idset = set(ids)
    z = 2. * sum(1 for a, b in pairs if a in idset and b in idset) / len(ids)
    top = np.sort(pos[:, 2] + radii)[-10:].mean()
    H = 0.8 * top
    solid = 0.
    for zc, r in zip(pos[:, 2], radii):
        h = min(max(H - (zc - r), 0.), 2 * r)
        solid += math.pi * h * h * (3 * r - h) / 3
    porosity = 1 - solid / ((HI[0] - LO[0]) * (HI[1] - LO[1]) * H)
    return porosity, z


def main():
    native = run(False)
    nudged = run(False, 1e-12)
    ours = run(True)
    print('%-28s %10s %12s' % ('run', 'porosity', 'coordination'))
    for name, (p, z) in (('YADE spheres', native), ('YADE spheres, nudged 1e-12 r', nudged), ('poly-ellipsoid engine', ours)):
        print('%-28s %10.4f %12.3f' % (name, p, z))
    spreadP = abs(nudged[0] - native[0]) / native[0]
    spreadZ = abs(nudged[1] - native[1]) / native[1]
    dP = abs(ours[0] - native[0]) / native[0]
    dZ = abs(ours[1] - native[1]) / native[1]
    print('relative difference to YADE: porosity %.2f %% (native spread %.2f %%), coordination %.2f %% (native spread %.2f %%)'
          % (100 * dP, 100 * spreadP, 100 * dZ, 100 * spreadZ))
    sys.exit(0 if dP <= spreadP + 0.01 and dZ <= spreadZ + 0.01 else 1)


if __name__ == '__main__':
    main()
