"""Settled 200-sphere deposition: our engine (poly-ellipsoids with six equal semi-axes) against
YADE's native sphere run, as ensembles: each side runs the same deposition `--runs` times, with the
first sphere moved by 0, 1e-12, 2e-12 ... of its radius. The process is chaotic: YADE against itself,
moved by 1e-12 r, ends a few per cent apart in porosity, so one run of each side cannot be compared
to 1 %; the ensembles' means can.

Run: make stress   (or /usr/bin/python3 scripts/checks/sphereDeposition.py [--runs 6]); prints each
run and both means, exits 1 when a mean (porosity or mean coordination number) differs from YADE's
by more than 1 % beyond twice the standard error of the difference.
"""
import argparse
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


def stats(xs):
    """Mean and standard error of the mean (two values or more)."""
    xs = np.asarray(xs, dtype=float)
    return xs.mean(), xs.std(ddof=1) / math.sqrt(len(xs))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--runs', type=int, default=6, help='runs per side (nudges 0, 1e-12, ... r)')
    a = ap.parse_args()
    nudges = [k * 1e-12 for k in range(max(2, a.runs))]
    native = [run(False, nu) for nu in nudges]
    ours = [run(True, nu) for nu in nudges]
    print('%-24s %10s %12s %10s %12s' % ('first sphere moved by', 'YADE: por.', 'coordination', 'ours: por.', 'coordination'))
    for nu, (p0, z0), (p1, z1) in zip(nudges, native, ours):
        print('%-24s %10.4f %12.3f %10.4f %12.3f' % ('%g r' % nu, p0, z0, p1, z1))
    ok = True
    for k, name in ((0, 'porosity'), (1, 'coordination')):
        m0, e0 = stats([r[k] for r in native])
        m1, e1 = stats([r[k] for r in ours])
        d, e = (m1 - m0) / m0, math.sqrt(e0 * e0 + e1 * e1) / m0
        good = abs(d) <= 0.01 + 2 * e
        ok = ok and good
        print('%-12s YADE %.4f +- %.4f, ours %.4f +- %.4f (standard errors): difference %+.2f %% +- %.2f %%  %s'
              % (name, m0, e0, m1, e1, 100 * d, 100 * e, 'ok' if good else 'MORE THAN 1 %'))
    sys.exit(0 if ok else 1)


if __name__ == '__main__':
    main()
