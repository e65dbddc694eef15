"""Stress check: an angular poly-ellipsoid (level 2) dropped on a wall settles onto a face (local
damping 0.8), then stays at rest for 1e5 steps of YADE's NewtonIntegrator under its usual damping 0.4
(issue 22): no drift of its centroid beyond 1e-9 m, no turn beyond 1e-7 rad, one contact, every
solve converged. Fails (exit 1) otherwise; prints the numbers. (Without any damping a face resting on
a wall rocks up: the patch-centroid contact point is not energy-conserving; docs/design.md.)

Run: make stress   (or /usr/bin/python3 scripts/checks/angularResting.py)
"""
import math
import os
import random
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename)), '..', '..', 'py'))
import polyellipsoid as pe  # noqa: E402
from yade import wrapper as W, utils  # noqa: E402
from yade.minieigenHP import Vector3, Quaternion  # noqa: E402

O = W.Omega()
SHAPE = (0.01, 0.007, 0.006, 0.005, 0.005, 0.0035)
STEPS = 100000


def main():
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    rng = random.Random(3)
    q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
    i = O.bodies.append(pe.body(pe.AngularPolyEllipsoid(SHAPE, 2), mat, pos=(0, 0, 0.012), ori=q))
    wall = O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    newton = W.NewtonIntegrator(damping=0.8, gravity=(0, 0, -9.81))
    O.engines = [W.ForceResetter(), pe.Engine(), newton]
    O.dt = 0.5 * pe.criticalTimeStep()
    pe.run(100000)
    # the spin about the vertical that the fall left, which no torque damps
    pe.setAngularVelocity(O.bodies[i], Vector3(0, 0, 0))
    newton.damping = 0.4
    st = O.bodies[i].state
    p0, q0 = Vector3(st.pos), Quaternion(st.ori)
    pe.run(STEPS)
    st = O.bodies[i].state
    moved = (st.pos - p0).norm()
    angle = (q0.conjugate() * st.ori).normalized().toAxisAngle()[1]
    turn = min(angle, 2 * math.pi - angle)
    c = pe.counters()
    reaction = -O.forces.f(wall)[2] / (st.mass * 9.81)
    print('%d steps at rest: moved %.3g m, turned %.3g rad, speed %.3g m/s, wall reaction / weight %.9f, '
          'contacts %d, nonConverged %d' % (STEPS, moved, turn, st.vel.norm(), reaction, c['contacts'],
                                            c['nonConverged']))
    ok = moved < 1e-9 and turn < 1e-7 and c['contacts'] == 1 and c['nonConverged'] == 0
    print('angularResting:', 'ok' if ok else 'FAILED')
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
