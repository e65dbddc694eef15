"""Stress check (issue 4): 1000 poly-ellipsoid pebbles deposited under gravity in a closed box of six
YADE Box walls (utils.aabbWalls) settle (YADE's unbalanced force < 0.01), lose no particle through a
wall, and the vertical reactions on the walls equal the total weight to 0.1 %.

The sample: pebbles (pack.ShapeLibrary.pebbles) of equivalent diameters 4 to 6 mm, placed without
overlap by pack.randomPacking in the box at a solid fraction of 0.3, so they fall about half the box
height. Young's modulus 2e7 Pa keeps the static overlaps below 1e-3 of a particle and the impact
overlaps near 1 %, and lets the time step be 0.5 criticalTimeStep() ~ 2e-5 s.

The reaction: the sum of the z components of O.forces.f over the six walls (their tangential forces
on the side walls included: friction there carries weight too), read after a step, when it holds the
forces of that step's contacts. At rest it is -sum(m) g; the residual is the particles' momentum
change, which the unbalanced force bounds on average.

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
YOUNG = 5e6                     # [Pa]
FRICTION = 0.5                  # [rad]
DAMPING = 0.5                   # NewtonIntegrator's non-viscous damping [-]
GRAVITY = 9.81                  # [m/s^2]
SOLID_FRACTION0 = 0.3           # of the loose packing the particles fall from [-]
FOOTPRINT = 0.06                # box side [m]: about 12 particles across
UNBALANCED_TARGET = 0.01
REACTION_TARGET = 1e-3          # relative
CHECK_EVERY = 500               # steps between read-outs
MAX_STEPS = 200000


def outside(ids, lo, hi):
    """Ids of the particles whose centroid left the inner box [lo, hi] (or is not finite)."""
    out = []
    for i in ids:
        p = O.bodies[i].state.pos
        if not all(math.isfinite(p[k]) and lo[k] <= p[k] <= hi[k] for k in range(3)):
            out.append(i)
    return out


def main():
    t0 = time.time()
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
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=DAMPING, gravity=(0, 0, -GRAVITY))]
    O.dt = 0.5 * pe.criticalTimeStep()
    tPrep = time.time() - t0

    print('%8s %10s %9s %12s %14s %9s' % ('step', 'time [s]', 'contacts', 'unbalanced', 'reaction/W - 1', 'outside'))
    lost = set()
    ub = float('inf')
    tRun = time.time()
    while O.iter < MAX_STEPS:
        for _ in range(CHECK_EVERY):
            O.step()
        lost.update(outside(ids, lo, hi))
        ub = pe.unbalancedForce()
        fz = sum(O.forces.f(w)[2] for w in wallIds)
        if O.iter % (10 * CHECK_EVERY) == 0 or ub < UNBALANCED_TARGET:
            print('%8d %10.4f %9d %12.4g %14.3e %9d' % (O.iter, O.time, pe.counters()['contacts'], ub,
                                                        -fz / weight - 1, len(lost)))
            sys.stdout.flush()
        if ub < UNBALANCED_TARGET:
            break
    tRun = time.time() - tRun
    fz = sum(O.forces.f(w)[2] for w in wallIds)
    reactionError = abs(-fz / weight - 1)
    c = pe.counters()
    top = max(O.bodies[i].state.pos[2] for i in ids)
    rows = [('unbalanced force', '%.4g' % ub, '< %g' % UNBALANCED_TARGET, ub < UNBALANCED_TARGET),
            ('particles outside the box', '%d' % len(lost), '0', not lost),
            ('|sum wall Fz / weight - 1|', '%.3e' % reactionError, '< %g' % REACTION_TARGET, reactionError < REACTION_TARGET),
            ('non-converged contacts', '%d' % c['nonConverged'], '0', c['nonConverged'] == 0)]
    print()
    print('%-28s %12s %10s %6s' % ('quantity', 'measured', 'target', 'ok'))
    for name, v, target, ok in rows:
        print('%-28s %12s %10s %6s' % (name, v, target, 'yes' if ok else 'NO'))
    print('%d particles, weight %.5g N, sum of wall Fz %.5g N, %d contacts, highest centroid %.4g m of %.4g m'
          % (len(ids), weight, fz, c['contacts'], top, height))
    print('%d steps of %.3g s (%.4g s simulated), set-up %.0f s, run %.0f s (%.0f us per particle-step)'
          % (O.iter, O.dt, O.time, tPrep, tRun, 1e6 * tRun / max(1, O.iter) / len(ids)))
    ok = all(r[3] for r in rows)
    print('deposition1000: %s' % ('passed' if ok else 'FAILED'))
    sys.exit(0 if ok else 1)


if __name__ == '__main__':
    main()
