"""Stress check: 10:1 needles, flat discs (c = 0.05 a) and the paper's half-domes deposited together
in a box, then a needle fired at 10 m/s into the heap. Fails (exit 1) on a NaN state, a contact the
solver did not converge on, or a particle inside another by more than half its least semi-axis.

Run: make stress   (or /usr/bin/python3 scripts/checks/extremeShapes.py); prints a table.
"""
import math
import os
import random
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename)), '..', '..', 'py'))
import numpy as np  # noqa: E402
import polyellipsoid as pe  # noqa: E402
from yade import wrapper as W, utils  # noqa: E402
from yade.minieigenHP import Vector3, Quaternion  # noqa: E402

O = W.Omega()
S = 0.004
SHAPES = {
    'needle': pe.PolyEllipsoid((S, S, .1 * S, .1 * S, .1 * S, .1 * S)),
    'disc': pe.PolyEllipsoid((S, S, S, S, .05 * S, .05 * S)),
    'half-dome': pe.PolyEllipsoid((S, S, S, S, S, .02 * S)),
    'pebble': pe.PolyEllipsoid(tuple(S * a for a in (1, .7, .6, .5, .5, .35))),
}


def check(stage, ids, kinds):
    bad = [i for i in ids if not all(math.isfinite(x) for x in list(O.bodies[i].state.pos) + list(O.bodies[i].state.vel))]
    c = pe.contacts()
    worst = 0.
    for a, b, d in zip(c['id1'], c['id2'], c['penetrationDepth']):
        least = min(SHAPES[kinds[k]].minSemiAxis for k in (a, b) if k in kinds)
        worst = max(worst, d / least)
    n = pe.counters()
    print('%-10s %8d %8d %10d %12d %14.3g' % (stage, O.iter, n['contacts'], n['nonConverged'], len(bad), worst))
    return not bad and n['nonConverged'] == 0 and worst < 0.5


def main():
    rng = random.Random(7)
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.5, density=2600))
    names = list(SHAPES)
    ids, kinds = [], {}
    for k in range(64):
        i, j, l = k % 4, (k // 4) % 4, k // 16
        name = names[k % len(names)]
        q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
        b = O.bodies.append(pe.body(SHAPES[name], mat, pos=Vector3(0.009 * i, 0.009 * j, 0.005 + 0.009 * l), ori=q))
        ids.append(b)
        kinds[b] = name
    O.bodies.append(utils.aabbWalls([Vector3(-0.006, -0.006, 0), Vector3(0.033, 0.033, 0.2)], thickness=0.005, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.81))]
    O.dt = 0.5 * pe.criticalTimeStep()
    print('%-10s %8s %8s %10s %12s %14s' % ('stage', 'step', 'contacts', 'nonConv', 'NaN bodies', 'depth/least'))
    ok = True
    for k in range(6):
        O.run(int(0.25 / O.dt / 6), True)
        ok = check('deposit', ids, kinds) and ok
    shot = O.bodies.append(pe.body(SHAPES['needle'], mat, pos=Vector3(0.013, 0.013, 0.08),
                                   ori=Quaternion(Vector3(0, 1, 0), math.pi / 2)))
    O.bodies[shot].state.vel = Vector3(0, 0, -10)
    ids.append(shot)
    kinds[shot] = 'needle'
    for k in range(6):
        O.run(int(0.01 / O.dt / 6), True)
        ok = check('impact', ids, kinds) and ok
    print('extremeShapes: %s' % ('passed' if ok else 'FAILED'))
    sys.exit(0 if ok else 1)


if __name__ == '__main__':
    main()
