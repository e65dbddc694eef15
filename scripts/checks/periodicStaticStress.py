"""Check (issue 4): the stress tensor of a static periodic packing equals the applied cell stress
that holds it.

A loose periodic packing of pebbles is brought by polyellipsoid.periodic.PeriodicStressController
(with shearControl) to an anisotropic applied stress, diag(-80, -120, -100) kPa and zero shear
stress (YADE's signs: compression negative), and held there until the packing is at rest
(unbalanced force below 1e-3). The cell is then frozen for 2000 more steps (it must stay at rest:
a packing still settling would shed part of the stress). Then

1. the engine's Love-Weber tensor polyellipsoid.getStress() (a volume average over every contact's
   force and branch vector) must equal the applied tensor: each diagonal term within 1 % of its
   target, each off-diagonal term within 1 % of p;
2. the traction the packing carries across a cell face, -(1/V) F H^T with F_k the sum of the
   contact forces whose branch segments cross the planes s_k = c (fractional coordinate c; a
   measure that uses no branch vector), must equal it too, for the cell faces (c = 0) and the
   mid-planes (c = 0.5), to the same tolerances: in static equilibrium every plane carries the
   same force, and the Love-Weber tensor is their average over c.

Prints a table, exits nonzero if a number is out of tolerance.
Run: /usr/bin/python3 scripts/checks/periodicStaticStress.py   (about a minute)
"""
import math
import os
import sys
import time

os.environ.setdefault('OMP_NUM_THREADS', '1')
HERE = os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'py'))
import polyellipsoid as pe  # noqa: E402
from polyellipsoid import pack, periodic  # noqa: E402
from yade import wrapper  # noqa: E402
from yade.minieigenHP import Matrix3, Vector3  # noqa: E402

TARGET = (-80e3, -120e3, -100e3)   # [Pa]
DIAG_TOL = 0.01                    # relative, diagonal
OFF_TOL = 0.01                     # of p, off-diagonal
REST_UNBALANCED = 1e-3
N, D_MIN, D_MAX = 150, 3e-3, 5e-3

t0 = time.time()
O = wrapper.Omega()
mat = wrapper.FrictMat(young=1e8, poisson=0.3, frictionAngle=math.radians(20), density=2650)
O.materials.append(mat)
sizes = pack.sizesFromGradation([D_MIN, D_MAX], [0, 100], n=N, seed=7)
L = (sum(math.pi / 6 * d ** 3 for d in sizes) / 0.3) ** (1 / 3)
O.periodic = True
O.cell.setBox(L, L, L)
O.bodies.append(pack.randomPacking(pack.ShapeLibrary.pebbles(100, seed=7), sizes, ((0, 0, 0), (L, L, L)),
                                   seed=7, material=mat))
O.engines = [wrapper.ForceResetter(), pe.Engine(threads=1), wrapper.NewtonIntegrator(damping=0.3)]
O.dt = 0.5 * pe.criticalTimeStep()

ctrl = periodic.PeriodicStressController(TARGET, stressMask=7, maxStrainRate=(10.,) * 3, shearControl=True)
ok = 0
while O.iter < 200000:
    O.step()
    ctrl.step()
    if O.iter % 100 == 0:
        ok = ok + 1 if ctrl.converged(0.1 * DIAG_TOL, REST_UNBALANCED) else 0
        if ok >= 3:
            break
if ok < 3:
    sys.exit('periodicStaticStress: FAIL: the controller did not bring the packing to rest at the target stress in '
             '%d steps (errors %s, shear %s, unbalanced %.3g)'
             % (O.iter, ctrl.stressErrors(), ctrl.shearErrors(), pe.unbalancedForce()))
atRest = O.iter
ctrl.stop()
O.run(2000, True)
ub = pe.unbalancedForce()
if not ub < REST_UNBALANCED:
    sys.exit('periodicStaticStress: FAIL: the frozen packing did not stay at rest (unbalanced %.3g)' % ub)


def planeStress(c):
    """Stress from the forces across the planes s_k = c (k = 0, 1, 2) of the cell [Pa]."""
    H = O.cell.hSize
    Hi = H.inverse()
    cs = pe.contacts()
    F = Matrix3(Matrix3.Zero)
    for i1, f, l in zip(cs['id1'].tolist(), cs['force'].tolist(), cs['centroidVector'].tolist()):
        s1 = Hi * O.bodies[i1].state.pos
        dl = Hi * Vector3(*l)
        for k in range(3):
            n = math.floor(s1[k] + dl[k] - c) - math.floor(s1[k] - c)
            if n:
                for i in range(3):
                    F[i, k] += n * f[i]
    return -(1. / O.cell.volume) * F * H.transpose()


target = Matrix3(TARGET[0], 0, 0, 0, TARGET[1], 0, 0, 0, TARGET[2])
p = -sum(TARGET) / 3
measures = [('Love-Weber pe.getStress()', pe.getStress()), ('cell faces, c = 0', planeStress(0.)),
            ('mid-planes, c = 0.5', planeStress(0.5))]
print('periodicStaticStress: %d pebbles at rest from step %d, cell frozen since; unbalanced %.2g at step %d, '
      '%.0f s; p = %.0f Pa' % (len(O.bodies), atRest, ub, O.iter, time.time() - t0, p))
print('%-4s %12s' % ('ij', 'target') + ''.join(' %24s %8s' % (name, 'error') for name, _ in measures))
fails = []
for i in range(3):
    for j in range(3):
        row = '%d%d   %12.1f' % (i, j, target[i, j])
        for name, s in measures:
            if i == j:
                err = abs(s[i, j] / target[i, j] - 1)
                tol = DIAG_TOL
            else:
                err = abs(s[i, j]) / p
                tol = OFF_TOL
            row += ' %24.1f %7.3f%%' % (s[i, j], 100 * err)
            if not err <= tol:
                fails.append('%s %d%d: error %.3f %% > %.1f %%' % (name, i, j, 100 * err, 100 * tol))
        print(row)
print('tolerances: diagonal %.1f %% of target, off-diagonal %.1f %% of p' % (100 * DIAG_TOL, 100 * OFF_TOL))
if fails:
    print('periodicStaticStress: FAIL\n  ' + '\n  '.join(fails))
    sys.exit(1)
print('periodicStaticStress: OK')
