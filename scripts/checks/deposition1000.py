"""Stress check (issue 4): 1000 poly-ellipsoid pebbles deposited under gravity in a closed box of six
YADE Box walls (utils.aabbWalls) settle (YADE's unbalanced force < 0.01), lose no particle through a
wall, and the vertical reactions on the walls equal the total weight to 0.1 %.

The sample: pebbles (pack.ShapeLibrary.pebbles) of equivalent diameters 4 to 6 mm, placed without
overlap by pack.randomPacking in the box at a solid fraction of 0.3, so they fall about half the box
height. Young's modulus 2e6 Pa keeps the contacts' depths below 1 % of the thinner particle's least
semi-axis at rest and a few % during the fall (both printed), for a time step 0.5 criticalTimeStep()
~ 1e-5 s; damping 0.5.

The reaction: the sum of the z components of O.forces.f over the six walls (the friction forces on
the side walls carry weight too), read after a step, when it holds that step's contact forces. It is
read at rest, once the unbalanced force is below 0.001, not when it first falls below 0.01: a heap
still creeping is partly held by YADE's non-viscous damping (a body force the walls do not see), and
at an unbalanced force of 0.005 to 0.01 the walls carry 0.2 to 0.6 % less than the weight, as much
for YADE's own spheres in the same box as for the pebbles (both measured).

Run: make stress  (or /usr/bin/python3 scripts/checks/deposition1000.py, or yade -n -x ...);
prints a table, exits 1 when a target is missed.
"""
import math
import os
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
N = 1000
D_MIN, D_MAX = 4e-3, 6e-3      # equivalent diameters [m]
DENSITY = 2650.                 # [kg/m^3]
YOUNG = 2e6                     # [Pa]
FRICTION = 0.5                  # [rad]
DAMPING = 0.5                   # NewtonIntegrator's non-viscous damping [-]
GRAVITY = 9.81                  # [m/s^2]
SOLID_FRACTION0 = 0.3           # of the loose packing the particles fall from [-]
FOOTPRINT = 0.06                # box side [m]: about 12 particles across
UNBALANCED_TARGET = 0.01        # the deposit counts as settled below this [-]
REST_UNBALANCED = 0.001         # the reactions are read once it is at rest, below this [-]
REACTION_TARGET = 1e-3          # relative
CHECK_EVERY = 500               # steps between read-outs
MAX_STEPS = 300000


def outside(ids, lo, hi):
    """Ids of the particles whose centroid left the inner box [lo, hi] (or is not finite)."""
    out = []
    for i in ids:
        p = O.bodies[i].state.pos
        if not all(math.isfinite(p[k]) and lo[k] <= p[k] <= hi[k] for k in range(3)):
            out.append(i)
    return out


def main():
    t0, cpu0 = time.time(), time.process_time()
    mat = O.materials.append(W.FrictMat(young=YOUNG, poisson=0.3, frictionAngle=FRICTION, density=DENSITY))
    library = pack.ShapeLibrary.pebbles(300, spread=0.2, seed=4)
    sizes = pack.sizesFromGradation([D_MIN, D_MAX], [0, 100], n=N, density=DENSITY, seed=4)
    solid = sum(math.pi / 6 * d ** 3 for d in sizes)
    height = solid / SOLID_FRACTION0 / FOOTPRINT ** 2
    lo, hi = Vector3(0, 0, 0), Vector3(FOOTPRINT, FOOTPRINT, height)
    # walls one large particle thick, so that a wall crossing would need a particle to pass a body
    wallIds = O.bodies.append(utils.aabbWalls([lo, hi], thickness=D_MAX, material=mat))
    ids = O.bodies.append(pack.randomPacking(library, sizes, (lo, hi), seed=4, material=mat))
    weight = GRAVITY * sum(O.bodies[i].state.mass for i in ids)
    shapes = pe.engine.sceneShapes()
    least = {i: shapes[i].minSemiAxis for i in ids}
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=DAMPING, gravity=(0, 0, -GRAVITY))]
    O.dt = 0.5 * pe.criticalTimeStep()
    tPrep = time.time() - t0

    def deepest():
        c = pe.contacts()
        return max([d / min(least[k] for k in (int(a), int(b)) if k in least)
                    for a, b, d in zip(c['id1'], c['id2'], c['penetrationDepth'])] or [0.])

    def reaction():
        """sum of the walls' Fz over the weight, minus one: 0 when the walls carry exactly the weight"""
        return -sum(O.forces.f(w)[2] for w in wallIds) / weight - 1

    print('%8s %10s %9s %12s %14s %9s' % ('step', 'time [s]', 'contacts', 'unbalanced', 'reaction/W - 1', 'outside'))
    lost = set()
    ub, depth = math.inf, 0.
    settled = None  # (step, unbalanced, reaction) when the unbalanced force first fell below the target
    tRun = time.time()
    while O.iter < MAX_STEPS:
        for _ in range(CHECK_EVERY):
            O.step()
        lost.update(outside(ids, lo, hi))
        ub = pe.unbalancedForce()
        depth = max(depth, deepest())
        if settled is None and ub < UNBALANCED_TARGET:
            settled = (O.iter, ub, reaction())
        if O.iter % (10 * CHECK_EVERY) == 0 or ub < UNBALANCED_TARGET:
            print('%8d %10.4f %9d %12.4g %14.3e %9d' % (O.iter, O.time, pe.counters()['contacts'], ub, reaction(), len(lost)))
            sys.stdout.flush()
        if ub < REST_UNBALANCED:
            break
    tRun = time.time() - tRun
    reactionError = abs(reaction())
    c = pe.counters()
    top = max(O.bodies[i].state.pos[2] for i in ids)
    rest = ub < REST_UNBALANCED
    rows = [('unbalanced force < target', '%d' % settled[0] if settled else '-', '< %d' % MAX_STEPS, settled is not None),
            ('unbalanced force at rest', '%.4g' % ub, '< %g' % REST_UNBALANCED, rest),
            ('particles outside the box', '%d' % len(lost), '0', not lost),
            ('|sum wall Fz / weight - 1|', '%.3e' % reactionError, '< %g' % REACTION_TARGET, reactionError < REACTION_TARGET),
            ('non-converged contacts', '%d' % c['nonConverged'], '0', c['nonConverged'] == 0)]
    print()
    print('%-28s %12s %10s %6s' % ('quantity', 'measured', 'target', 'ok'))
    for name, v, target, ok in rows:
        print('%-28s %12s %10s %6s' % (name, v, target, 'yes' if ok else 'NO'))
    if settled:
        print('unbalanced force %.4g < %g at step %d, where the walls carried weight * (1 %+.3e)'
              % (settled[1], UNBALANCED_TARGET, settled[0], settled[2]))
    print('%d particles, weight %.5g N, %d contacts, highest centroid %.4g m of %.4g m, deepest contact at the read-outs'
          ' %.3g of the least semi-axis, final %.3g' % (len(ids), weight, c['contacts'], top, height, depth, deepest()))
    print('%d steps of %.3g s (%.4g s simulated), set-up %.0f s, run %.0f s (%.1f us per particle-step), CPU time %.0f s'
          % (O.iter, O.dt, O.time, tPrep, tRun, 1e6 * tRun / max(1, O.iter) / len(ids), time.process_time() - cpu0))
    ok = all(r[3] for r in rows)
    print('deposition1000: %s' % ('passed' if ok else 'FAILED'))
    sys.exit(0 if ok else 1)


if __name__ == '__main__':
    main()
