#!/usr/bin/python3
"""Reference trajectories from YADE itself for tests/cpp/law/test_Law2_yade_reference.cpp.

Run with Debian's YADE python (the python3 on PATH cannot import YADE):
    /usr/bin/python3 tests/cpp/law/data/gen_yade_reference.py
It writes yade_reference.inc beside itself. Three short scenes, no gravity, NewtonIntegrator damping 0,
YADE's default functors (Ig2 avoidGranularRatcheting/noRatch true, Law2 sphericalBodies true):
  sphereSphere : two free spheres of different size and material, oblique impact with spins
                 (normal rotation, twist, slip then stick, contact loss)
  wallSphere   : spinning sphere hitting a fixed Wall obliquely
  facetSphere  : spinning sphere hitting a fixed Facet obliquely (kinematics from branch vectors)
  mindlin*     : the sphereSphere impact with Ip2_FrictMat_FrictMat_MindlinPhys and
                 Law2_ScGeom_MindlinPhys_Mindlin, without and with damping (betan 0.3, betas 0.2), and
                 with moments (krot 10, ktwist 5, eta 0.1, includeMoment)
For every step of the contact's life (and three free steps either side) the states the InteractionLoop
sees (positions, velocities) and what it produced (ScGeom, IPhys, O.forces) are recorded.
"""
import os
import sys

sys.path += ['/usr/lib/x86_64-linux-gnu/yade-double/py']
import yade  # noqa: E402
from yade import utils  # noqa: E402
from yade.wrapper import *  # noqa: E402,F401,F403
from yade.wrapper import Omega  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

O = Omega()


def g(x):
    return '%.17g' % x


def v3(v):
    return '{%s, %s, %s}' % (g(v[0]), g(v[1]), g(v[2]))


def run(name, make, nSteps, dt, ip2=None, law2=None):
    O.reset()
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb(), Bo1_Facet_Aabb()]),
        PyRunner(command='pre()', iterPeriod=1, initRun=True),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom()],
                        [ip2 or Ip2_FrictMat_FrictMat_FrictPhys()], [law2 or Law2_ScGeom_FrictPhys_CundallStrack()]),
        PyRunner(command='post()', iterPeriod=1, initRun=True),
        NewtonIntegrator(damping=0),
    ]
    ids, mats, radii = make()
    O.dt = dt
    rows = []
    cur = {}
    wasReal = [False]

    def pre():
        s1, s2 = O.bodies[ids[0]].state, O.bodies[ids[1]].state
        cur.clear()
        # Vector3(...) copies: YADE returns some attributes by live reference.
        cur['pre'] = [Vector3(x) for x in (s1.pos, s1.vel, s1.angVel, s2.pos, s2.vel, s2.angVel)]

    def post():
        i = O.interactions[ids[0], ids[1]] if O.interactions.has(ids[0], ids[1]) else None
        real = i is not None and i.isReal
        if i is not None and i.isReal and (i.id1, i.id2) != (ids[0], ids[1]):
            raise RuntimeError('unexpected body order in interaction')
        lost = wasReal[0] and not real
        if real:
            gm, ph = i.geom, i.phys
            isNew = i.iterMadeReal == O.iter
            geo = [gm.penetrationDepth, Vector3(gm.normal), Vector3(gm.contactPoint), Vector3(gm.shearInc),
                   gm.refR1, gm.refR2]
            phy = [ph.kn, ph.ks, ph.tangensOfFrictionAngle, Vector3(ph.normalForce), Vector3(ph.shearForce)]
        else:
            isNew = False
            geo = [0, Vector3(0, 0, 0), Vector3(0, 0, 0), Vector3(0, 0, 0), 0, 0]
            phy = [0, 0, 0, Vector3(0, 0, 0), Vector3(0, 0, 0)]
        fr = [Vector3(x) for x in (O.forces.f(ids[0]), O.forces.t(ids[0]), O.forces.f(ids[1]), O.forces.t(ids[1]))]
        rows.append((O.iter, int(real), int(isNew), int(lost), cur['pre'], geo, phy, fr))
        wasReal[0] = real

    yade_globals = sys.modules['__main__'].__dict__
    yade_globals['pre'], yade_globals['post'] = pre, post
    O.run(nSteps, True)
    # Keep the contact's life with a few free steps around it (the free flight before is trivial).
    first = min(k for k, r in enumerate(rows) if r[1])
    last = max([k for k, r in enumerate(rows) if r[3]] or [len(rows) - 1])
    rows = rows[max(first - 3, 0):last + 4]
    b1, b2 = O.bodies[ids[0]], O.bodies[ids[1]]
    out = ['namespace %s {' % name,
           'constexpr double dt = %s;' % g(dt),
           'constexpr double radius1 = %s, radius2 = %s; // shape radii (0: not a sphere)' % (g(radii[0]), g(radii[1])),
           'constexpr double young1 = %s, poisson1 = %s, frictionAngle1 = %s;' % tuple(g(x) for x in mats[0]),
           'constexpr double young2 = %s, poisson2 = %s, frictionAngle2 = %s;' % tuple(g(x) for x in mats[1]),
           'constexpr double mass1 = %s, mass2 = %s;' % (g(b1.state.mass), g(b2.state.mass)),
           'constexpr double inertia1[3] = %s, inertia2[3] = %s;' % (v3(b1.state.inertia), v3(b2.state.inertia)),
           'constexpr bool fixed1 = %s;' % ('true' if not b1.dynamic else 'false'),
           'const YadeStep steps[] = {']
    for (it, real, isNew, lost, pre_, geo, phy, fr) in rows:
        out.append('  {%d, %d, %d, %d, {%s}, %s, %s, %s, %s, %s, %s, %s, %s, %s, %s, %s, {%s}},' % (
            it, real, isNew, lost, ', '.join(v3(x) for x in pre_), g(geo[0]), v3(geo[1]), v3(geo[2]), v3(geo[3]),
            g(geo[4]), g(geo[5]), g(phy[0]), g(phy[1]), g(phy[2]), v3(phy[3]), v3(phy[4]),
            ', '.join(v3(x) for x in fr)))
    out += ['};', '} // namespace %s' % name, '']
    return '\n'.join(out)


def sphereSphere(m1=(2e7, 0.3, 0.35), m2=(5e7, 0.2, 0.5)):
    a = O.materials.append(FrictMat(young=m1[0], poisson=m1[1], frictionAngle=m1[2], density=2600))
    b = O.materials.append(FrictMat(young=m2[0], poisson=m2[1], frictionAngle=m2[2], density=7800))
    r1, r2 = 0.05, 0.03
    i1 = O.bodies.append(utils.sphere((0, 0, 0), r1, material=a))
    i2 = O.bodies.append(utils.sphere((0.0799, 0.004, 0.003), r2, material=b))
    O.bodies[i1].state.vel = Vector3(0.2, 0.05, -0.1)
    O.bodies[i1].state.angVel = Vector3(3, -20, 40)
    O.bodies[i2].state.vel = Vector3(-0.8, 0.45, 0.3)
    O.bodies[i2].state.angVel = Vector3(60, 10, -25)
    return (i1, i2), (m1, m2), (r1, r2)


def wallSphere():
    m = (3e7, 0.25, 0.4)
    a = O.materials.append(FrictMat(young=m[0], poisson=m[1], frictionAngle=m[2], density=2600))
    w = O.bodies.append(utils.wall((0, 0, 0), axis=2, sense=0, material=a))
    r = 0.04
    s = O.bodies.append(utils.sphere((0.01, -0.02, 0.0405), r, material=a))
    O.bodies[s].state.vel = Vector3(0.7, -0.3, -0.9)
    O.bodies[s].state.angVel = Vector3(-15, 30, 12)
    return (w, s), (m, m), (0, r)


def facetSphere():
    m1 = (4e7, 0.3, 0.3)
    m2 = (2e7, 0.25, 0.45)
    a = O.materials.append(FrictMat(young=m1[0], poisson=m1[1], frictionAngle=m1[2], density=2600))
    b = O.materials.append(FrictMat(young=m2[0], poisson=m2[1], frictionAngle=m2[2], density=2600))
    f = O.bodies.append(utils.facet([(-1, -1, 0), (1.2, -0.9, 0), (0.1, 1.1, 0)], material=a))
    r = 0.035
    s = O.bodies.append(utils.sphere((0.05, 0.02, 0.0353), r, material=b))
    O.bodies[s].state.vel = Vector3(-0.25, 0.15, -0.8)
    O.bodies[s].state.angVel = Vector3(2, 3, -30)
    return (f, s), (m1, m2), (0, r)


if __name__ == '__main__':
    text = ['// Generated by gen_yade_reference.py with YADE %s; do not edit.' % yade.config.version,
            '// Each YadeStep: iter, real, isNew, lost, {pos1, vel1, angVel1, pos2, vel2, angVel2} before',
            '// InteractionLoop, then after it: penetrationDepth, normal, contactPoint, shearInc, refR1, refR2,',
            '// kn, ks, tanPhi, normalForce, shearForce, {force1, torque1, force2, torque2}.', '']
    text.append(run('sphereSphere', sphereSphere, 300, 1e-5))
    text.append(run('wallSphere', wallSphere, 350, 1e-5))
    text.append(run('facetSphere', facetSphere, 300, 1e-5))
    # Hertz-Mindlin (stiffer materials: the Hertz contact is longer at these speeds), plain and damped.
    stiff = lambda: sphereSphere((2e8, 0.3, 0.35), (5e8, 0.2, 0.5))  # noqa: E731
    text.append(run('mindlinSphereSphere', stiff, 300, 1e-5, Ip2_FrictMat_FrictMat_MindlinPhys(),
                    Law2_ScGeom_MindlinPhys_Mindlin()))
    text.append(run('mindlinDampedSphereSphere', stiff, 400, 1e-5,
                    Ip2_FrictMat_FrictMat_MindlinPhys(betan=0.3, betas=0.2), Law2_ScGeom_MindlinPhys_Mindlin()))
    text.append(run('mindlinMomentSphereSphere', stiff, 300, 1e-5,
                    Ip2_FrictMat_FrictMat_MindlinPhys(krot=10, ktwist=5, eta=0.1),
                    Law2_ScGeom_MindlinPhys_Mindlin(includeMoment=True)))
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'yade_reference.inc')
    with open(path, 'w') as f:
        f.write('\n'.join(text))
    print('wrote', path)
