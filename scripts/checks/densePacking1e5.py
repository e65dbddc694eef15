"""Stress check (issue 4): 1e5 steps of a dense, agitated packing of poly-ellipsoids with no NaN, no
non-converged contact, and no particle inside another by more than 0.5 of its least semi-axis.

The sample: pebbles (pack.pebbleShapes) with flat discs (c = 0.2 a) and 5:1 needles mixed in,
equivalent diameters 4 to 6 mm, placed by pack.randomPacking in a box of six YADE Box walls and
deposited under gravity until the unbalanced force is below 0.05. Then the top wall becomes a free
lid weighing four times the particles, and for 1e5 steps the x-min side wall moves in and out
(x = A sin(2 pi f t), A = 1 mm, a fifth of a particle): the packing is squeezed and released under the
lid, whose height follows, so contacts open, close, slide and roll throughout; the table shows the
contacts made anew and the mean rotation of the particles.

Every CHECK_EVERY steps (deposit included): every particle's pos, vel, angVel and ori finite; the
engine's cumulative nonConverged counter still 0; the deepest contact's depth over the least
semi-axis of the thinner of its two particles (for a wall contact, of the particle) below 0.5. The
engine itself refuses a non-finite state (a RuntimeError out of O.step), counted as a failure.

Run: make stress  (or /usr/bin/python3 scripts/checks/densePacking1e5.py, or yade -n -x ...);
prints a table, exits 1 when a target is missed.
"""
import math
import os
import random
import sys
import time

# as in scripts/triaxialWalls.py: one OpenMP thread, or its barriers cost ms per step on a shared machine
os.environ.setdefault('OMP_NUM_THREADS', '1')
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename)), '..', '..', 'py'))
import polyellipsoid as pe  # noqa: E402
from polyellipsoid import pack  # noqa: E402
from yade import wrapper as W, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

O = W.Omega()
N = 400
D_MIN, D_MAX = 4e-3, 6e-3      # equivalent diameters [m]
DENSITY = 2650.                 # [kg/m^3]
YOUNG = 5e6                     # [Pa]
FRICTION = 0.5                  # [rad]
DAMPING = 0.3                   # NewtonIntegrator's non-viscous damping [-]
GRAVITY = 9.81                  # [m/s^2]
FOOTPRINT = 0.04                # box side [m]
SOLID_FRACTION0 = 0.2           # of the loose packing deposited first [-]
DEPOSIT_UNBALANCED = 0.05       # the deposit ends when the unbalanced force is below this [-]
DEPOSIT_MAX_STEPS = 150000      # ... or fails after this many steps
STEPS = 100000                  # agitated steps
CHECK_EVERY = 1000
LID_LOAD = 4.                   # weight of the free lid over the particles' weight [-]
SHEAR_AMPLITUDE = 1e-3          # side wall (x min), horizontal: x = A sin(2 pi f t) [m]
SHEAR_FREQUENCY = 5.            # [Hz]
DEPTH_TARGET = 0.5              # depth / least semi-axis


def kinds():
    """The shape mix (unit equivalent radius): 60 % pebbles, 20 % discs, 20 % needles."""
    pebbles = pack.pebbleShapes(40, spread=0.2, seed=5)
    disc = pack.scaledShape(pe.PolyEllipsoid((1, 1, 1, 1, .2, .2)), 2.)
    needle = pack.scaledShape(pe.PolyEllipsoid((1, 1, .2, .2, .2, .2)), 2.)
    rng = random.Random(5)
    out = []
    for k in range(N):
        u = rng.random()
        out.append(('disc', disc) if u < 0.2 else ('needle', needle) if u < 0.4 else ('pebble', rng.choice(pebbles)))
    return out


def finite(b):
    s = b.state
    return all(math.isfinite(x) for x in list(s.pos) + list(s.vel) + list(s.angVel) + list(s.ori))


def main():
    t0, cpu0 = time.time(), time.process_time()
    mat = O.materials.append(W.FrictMat(young=YOUNG, poisson=0.3, frictionAngle=FRICTION, density=DENSITY))
    mix = kinds()
    sizes = pack.sizesFromGradation([D_MIN, D_MAX], [0, 100], n=N, density=DENSITY, seed=5)
    solid = sum(math.pi / 6 * d ** 3 for d in sizes)
    height = solid / SOLID_FRACTION0 / FOOTPRINT ** 2
    lo, hi = Vector3(0, 0, 0), Vector3(FOOTPRINT, FOOTPRINT, height)
    wallIds = O.bodies.append(utils.aabbWalls([lo, hi], thickness=D_MAX, material=mat))
    side, lid = wallIds[0], wallIds[5]
    ids = O.bodies.append(pack.randomPacking([s for _, s in mix], sizes, (lo, hi), seed=5, material=mat))
    shapes = pe.engine.sceneShapes()
    least = {i: shapes[i].minSemiAxis for i in ids}
    kindOf = {i: mix[k][0] for k, i in enumerate(ids)}
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=DAMPING, gravity=(0, 0, -GRAVITY))]
    O.dt = 0.5 * pe.criticalTimeStep()

    def putLid():
        # the top wall, fixed far above the deposit, becomes a lid free along z only, released at
        # rest touching the highest particle's bounding box: it keeps the packing dense while the
        # side wall works it
        top = -math.inf
        for i in ids:
            p, q = pe.shapePose(O.bodies[i])
            top = max(top, shapes[i].aabb(q, p)[1][2])
        b = O.bodies[lid]
        b.state.pos = Vector3(b.state.pos[0], b.state.pos[1], top + 0.5 * D_MAX)
        b.state.vel = Vector3(0, 0, 0)
        b.dynamic = True
        b.state.blockedDOFs = 'xyXYZ'
        b.state.mass = LID_LOAD * sum(O.bodies[i].state.mass for i in ids)

    def lidFace():
        return O.bodies[lid].state.pos[2] - 0.5 * D_MAX

    worst = {'value': 0., 'iter': 0, 'pair': None}
    failures = []

    def check(stage):
        bad = [i for i in ids if not finite(O.bodies[i])]
        c = pe.contacts()
        w = 0.
        for a, b, d in zip(c['id1'], c['id2'], c['penetrationDepth']):
            r = d / min(least[k] for k in (int(a), int(b)) if k in least)
            if r > w:
                w = r
                if r > worst['value']:
                    worst.update(value=r, iter=O.iter, pair=(int(a), int(b)))
        n = pe.counters()
        if bad or n['nonConverged'] or w >= DEPTH_TARGET:
            failures.append((stage, O.iter, len(bad), n['nonConverged'], w))
        return n, len(bad), w

    print('%-9s %7s %8s %9s %8s %11s %12s %12s' % ('stage', 'step', 'contacts', 'new', 'nonConv', 'NaN bodies', 'depth/least',
                                                   'lid z [mm]'))
    engineError = None
    # read-outs of the agitation's start, set again when it starts (here, in case the deposit fails)
    n0 = pe.counters()
    ori0 = {i: O.bodies[i].state.ori for i in ids}
    seconds = {'deposit': 0., 'agitated': 0.}
    ub, depositSteps = math.inf, 0
    tRun = time.time()
    try:
        while ub >= DEPOSIT_UNBALANCED and O.iter < DEPOSIT_MAX_STEPS:
            for _ in range(CHECK_EVERY):
                O.step()
            ub = pe.unbalancedForce()
            n, nBad, w = check('deposit')
            if O.iter % (10 * CHECK_EVERY) == 0 or ub < DEPOSIT_UNBALANCED:
                print('%-9s %7d %8d %9d %8d %11d %12.3g %12s' % ('deposit', O.iter, n['contacts'], n['newContacts'],
                                                                 n['nonConverged'], nBad, w, '-'))
        seconds['deposit'] = time.time() - tRun
        depositSteps = O.iter
        putLid()
        n0 = pe.counters()
        ori0 = {i: O.bodies[i].state.ori for i in ids}
        it0 = O.iter
        wx = 2 * math.pi * SHEAR_FREQUENCY
        tRun = time.time()
        for k in range(STEPS):
            # the wall's velocity at mid-step, so that its position follows the sine to O(dt^2)
            t = (O.iter - it0 + 0.5) * O.dt
            O.bodies[side].state.vel = Vector3(SHEAR_AMPLITUDE * wx * math.cos(wx * t), 0, 0)
            O.step()
            if (k + 1) % CHECK_EVERY == 0:
                n, nBad, w = check('agitated')
                if (k + 1) % (10 * CHECK_EVERY) == 0:
                    print('%-9s %7d %8d %9d %8d %11d %12.3g %12.3f' % ('agitated', O.iter, n['contacts'],
                                                                       n['newContacts'] - n0['newContacts'],
                                                                       n['nonConverged'], nBad, w, 1e3 * lidFace()))
                    sys.stdout.flush()
        seconds['agitated'] = time.time() - tRun
    except RuntimeError as err:
        engineError = str(err).strip().splitlines()[-1]
        print('engine error at step %d: %s' % (O.iter, engineError))
    n = pe.counters()
    # angle of each particle's rotation since the agitation started, in [0, pi]
    rotations = [2 * math.acos(min(1., abs(list(O.bodies[i].state.ori.conjugate() * ori0[i])[3]))) for i in ids]
    meanRotation = sum(rotations) / len(rotations)
    renewed = (n['newContacts'] - n0['newContacts']) / max(1, n0['contacts'])
    # the box's inner faces at their outermost positions (the x-min wall moves out by its amplitude)
    inLo = Vector3(lo[0] - SHEAR_AMPLITUDE, lo[1], lo[2])
    inHi = Vector3(hi[0], hi[1], lidFace())
    lost = [i for i in ids if not all(inLo[k] <= O.bodies[i].state.pos[k] <= inHi[k] for k in range(3))]
    rows = [('deposit settled (unbalanced)', '%.3g' % ub, '< %g' % DEPOSIT_UNBALANCED, ub < DEPOSIT_UNBALANCED),
            ('engine errors', '0' if engineError is None else '1', '0', engineError is None),
            ('NaN states (any check)', '%d' % sum(f[2] for f in failures), '0', all(f[2] == 0 for f in failures)),
            ('non-converged contacts', '%d' % n['nonConverged'], '0', n['nonConverged'] == 0),
            ('max depth / least semi-axis', '%.3g' % worst['value'], '< %g' % DEPTH_TARGET, worst['value'] < DEPTH_TARGET),
            ('contacts made / contacts', '%.1f' % renewed, '> 1', renewed > 1),
            ('mean particle rotation [rad]', '%.2f' % meanRotation, '> 0.1', meanRotation > 0.1),
            ('particles out of the box', '%d' % len(lost), '0', not lost)]
    print()
    print('%-30s %10s %8s %4s' % ('quantity', 'measured', 'target', 'ok'))
    for name, v, target, ok in rows:
        print('%-30s %10s %8s %4s' % (name, v, target, 'yes' if ok else 'NO'))
    mixCount = {k: sum(1 for v in kindOf.values() if v == k) for k in ('pebble', 'disc', 'needle')}
    print('%d particles (%s), %d contacts at the start of agitation, deepest contact at step %d between %s'
          % (len(ids), ', '.join('%d %ss' % (v, k) for k, v in mixCount.items()), n0['contacts'], worst['iter'],
             ' and '.join('%d (%s)' % (i, kindOf.get(i, 'wall')) for i in (worst['pair'] or ()))))
    print('dt %.3g s: %d deposit steps in %.0f s, %d agitated steps (%.3g s, %.1f wall cycles) in %.0f s (%.1f us per particle-step), total %.0f s, CPU time %.0f s'
          % (O.dt, depositSteps, seconds['deposit'], STEPS, STEPS * O.dt, STEPS * O.dt * SHEAR_FREQUENCY, seconds['agitated'],
             1e6 * seconds['agitated'] / STEPS / len(ids), time.time() - t0, time.process_time() - cpu0))
    ok = all(r[3] for r in rows)
    print('densePacking1e5: %s' % ('passed' if ok else 'FAILED'))
    sys.exit(0 if ok else 1)


if __name__ == '__main__':
    main()
