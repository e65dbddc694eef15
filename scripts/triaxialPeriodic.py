"""Drained triaxial compression of poly-ellipsoid pebbles in a periodic cell (no walls).

A loose random packing of pebbles (polyellipsoid.pack) fills a periodic cell (O.periodic); the cell
is consolidated isotropically to sigma3 (with shearControl, at zero shear stress too) at low
friction (compactionFriction) by polyellipsoid.periodic.PeriodicStressController
(PeriTriaxController's control law on the engine's Love-Weber stress), then the friction is set
to ``friction`` and the cell is compressed along y at a constant (log) strain rate with sigma3 kept
on x and z, until the axial strain ``axialStrain``. With ``angularity`` = L (1..4) every pebble of
the same sample is the AngularPolyEllipsoid of level L inscribed in its smooth shape, at the same
position and orientation (polyellipsoid.triaxrun.placeSample).

Run:  yade -n -x scripts/triaxialPeriodic.py                 (defaults)
      yade-batch scripts/triaxialPeriodic.table scripts/triaxialPeriodic.py
      /usr/bin/python3 scripts/triaxialPeriodic.py nParticles=150 outDir="'run1'"

Output in outDir: loading.csv (the columns of scripts/triaxialWalls.py, one line per record,
flushed), loading.png, particles.vtk, contacts.vtk (ParaView), summary.txt.
Signs in the output: compression positive (stresses [Pa], strains [-]); sigmaX, sigmaY, sigmaZ are
the diagonal of polyellipsoid.getStress(), the axial strain is 1 - h_yy / h_yy(start of shear) and the
volumetric strain 1 - V / V(start of shear) (before shear: against the initial loose cell).
"""
import math
import os
import sys
import time

# see scripts/triaxialWalls.py: one OpenMP thread unless told otherwise
os.environ.setdefault('OMP_NUM_THREADS', '1')
HERE = os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename))
sys.path.insert(0, os.path.join(HERE, '..', 'py'))
import polyellipsoid as pe  # noqa: E402  (imports YADE)
from polyellipsoid import periodic, triaxial, triaxrun, vtk  # noqa: E402
from yade import wrapper  # noqa: E402
from yade.minieigenHP import Matrix3  # noqa: E402

NAME = 'triaxialPeriodic'
P = triaxrun.params(
    NAME,
    nParticles=300,          # number of pebbles [-]
    sigma3=100e3,            # confining stress [Pa]
    strainRate=5.0,          # axial (log) strain rate in shear [1/s]
    axialStrain=0.15,        # stop at this axial strain [-]
    friction=30.,            # interparticle friction angle in shear [deg]
    compactionFriction=5.,   # interparticle friction angle during consolidation [deg]
    young=1e8,               # particle Young's modulus (contact kn = young * r) [Pa]
    poisson=0.3,             # YADE's ks / kn [-]
    density=2650.,           # solid density [kg/m^3]
    dMin=3e-3, dMax=6e-3,    # gradation: equivalent diameters from dMin to dMax [m], log-uniform by mass
    shapeSpread=0.2,         # log-normal spread of the pebble semi-axes [-]
    spheres=0,               # 1: volume-equivalent spheres (six equal semi-axes) instead of pebbles
    angularity=0,            # 0: smooth pebbles; 1..4: each pebble is the AngularPolyEllipsoid of this level [-]
    solidFraction0=0.3,      # solid fraction of the initial loose packing [-]
    damping=0.3,             # NewtonIntegrator damping [-]
    dtFactor=0.5,            # O.dt = dtFactor * polyellipsoid.criticalTimeStep() [-]
    maxStrainRate=10.,       # largest strain rate of a stress-controlled cell axis [1/s]
    growDamping=0.25,        # PeriTriaxController.growDamping of the stress control [-]
    stiffnessEvery=20,       # steps between updates of the controller's stiffness (it reads every contact) [-]
    shearControl=1,          # 1: the cell shears to keep zero shear stress (as frictionless walls); 0: stays orthogonal
    consolidationTol=0.005,  # isotropic stage ends when every cell stress is within this of sigma3 [-]
    unbalancedTol=0.02,      # ... and the unbalanced force is below this [-]
    seed=1,
    outDir='triaxialPeriodic-out',
    overwrite=0,
    maxSteps=400000,
    threads=1,               # OpenMP threads of the engines [-]
    recordEvery=200,         # steps between CSV lines [-]
    progressSeconds=10.,     # wall-clock seconds between progress lines [s]
)

O = wrapper.Omega()
t0 = time.time()
triaxrun.checkAngularity(P, NAME)  # before outDir is made (a ValueError)
out = P.outDir
COLUMNS = triaxrun.COLUMNS
try:
    rec = triaxrun.Recorder(out, COLUMNS, P.overwrite, scriptName=NAME)
except triaxrun.OutDirInUse as err:
    sys.exit(str(err))
prog = triaxrun.Progress(NAME, P.progressSeconds, start=t0)
prog.stage('consolidation')

# --- sample -------------------------------------------------------------------------------------
grains = wrapper.FrictMat(young=P.young, poisson=P.poisson, frictionAngle=math.radians(P.compactionFriction),
                          density=P.density, label='grains')
O.materials.append(grains)
library, sizes, solidVolume = triaxrun.sample(P)
L = (solidVolume / P.solidFraction0) ** (1. / 3)
O.periodic = True
O.cell.setBox(L, L, L)
# randomPacking keeps every particle's box inside the cell, so no particle overlaps another's
# periodic image either; the engine finds the contacts through the cell faces from then on.
# angularity L: the smooth sample's placement, each shape swapped for its inscribed polyhedron
placed = triaxrun.placeSample(P, library, sizes, ((0, 0, 0), (L, L, L)), grains)
grainIds = O.bodies.append(placed.bodies)
# the porosity's solid: the particles' own volume (the polyhedra hold less than the smooth shapes)
grainVolume = placed.solidVolume if P.angularity else solidVolume

peEngine = pe.Engine(threads=int(P.threads))
O.engines = [wrapper.ForceResetter(), peEngine, wrapper.NewtonIntegrator(damping=P.damping)]
O.dt = P.dtFactor * pe.criticalTimeStep()

ctrl = periodic.PeriodicStressController((-P.sigma3,) * 3, stressMask=7, maxStrainRate=(P.maxStrainRate,) * 3,
                                         growDamping=P.growDamping, stiffnessEvery=int(P.stiffnessEvery),
                                         shearControl=bool(P.shearControl))
S = {'stage': 'consolidation', 'done': False, 'ok': 0, 'ref': Matrix3(O.cell.hSize)}


def cellStresses():
    """Compressive diagonal stresses of the cell [Pa] (the engine's Love-Weber tensor, sign flipped)."""
    s = pe.getStress()
    return [-s[k, k] for k in range(3)]


def strains():
    """(axial, volumetric) engineering strains of the cell, compression positive [-]."""
    h0, h = S['ref'], O.cell.hSize
    return 1 - h[1, 1] / h0[1, 1], 1 - O.cell.volume / h0.determinant()


def controller():
    ctrl.step()
    if S['stage'] == 'consolidation':
        if O.iter % 100 == 0:
            if ctrl.converged(P.consolidationTol):
                ub = pe.unbalancedForce()
                S['ok'] = S['ok'] + 1 if ub < P.unbalancedTol else 0
                if S['ok'] >= 3:
                    startShear()
            else:
                S['ok'] = 0
    elif S['stage'] == 'shear':
        if strains()[0] >= P.axialStrain:
            finish()
    if O.iter >= P.maxSteps and not S['done']:
        print('%s: maxSteps = %d reached in stage %s' % (NAME, P.maxSteps, S['stage']))
        finish()
    if prog.due():
        progress()


def startShear():
    global ctrl
    recorder()
    s = pe.getStress()
    S['consolidated'] = dict(iter=O.iter, stress=Matrix3(s), porosity=1 - grainVolume / O.cell.volume,
                             unbalanced=pe.unbalancedForce())
    triaxial.setFriction(math.radians(P.friction), [grains])
    S['ref'] = Matrix3(O.cell.hSize)
    # y: log strain goal beyond the end, so the cell moves at exactly -strainRate until the stop
    ctrl = periodic.PeriodicStressController((-P.sigma3, math.log(1 - P.axialStrain) - 1, -P.sigma3), stressMask=5,
                                             maxStrainRate=(P.maxStrainRate, P.strainRate, P.maxStrainRate),
                                             growDamping=P.growDamping, stiffnessEvery=int(P.stiffnessEvery),
                                             shearControl=bool(P.shearControl))
    ctrl.step()   # the first shear step already moves at the strain rate
    S['stage'] = 'shear'
    prog.stage('shear')
    print('%s: consolidated at step %d, stresses %s Pa, porosity %.4f; shearing'
          % (NAME, O.iter, ' '.join('%.0f' % -s[k, k] for k in range(3)), S['consolidated']['porosity']))


def recorder():
    if S.get('lastRecord') == O.iter:
        return
    S['lastRecord'] = O.iter
    s = cellStresses()
    ea, ev = strains()
    s1, s3 = s[1], 0.5 * (s[0] + s[2])
    p, q, eta = triaxial.invariants(s1, s3)
    rec.row([O.time, O.iter, S['stage'], ea, ev, s1, s3, p, q, eta, 1 - grainVolume / O.cell.volume,
             pe.avgNumInteractions(), pe.unbalancedForce(), s[0], s[1], s[2]])


def progress():
    s = cellStresses()
    if S['stage'] == 'consolidation':
        frac, estimate = min(s) / P.sigma3, False
    else:
        frac, estimate = strains()[0] / P.axialStrain, True
    prog.report(frac, O.iter, 'cell stresses %s kPa' % ' '.join('%.1f' % (x / 1e3) for x in s), estimate)


def finish():
    if S['done']:
        return
    S['done'] = True
    recorder()


def afterStep():
    """The controller and the recorder after every step: True when the run is done."""
    controller()
    if O.iter % int(P.recordEvery) == 0:
        recorder()
    return S['done']


# As in scripts/triaxialWalls.py: pe.run steps with O.step() from this thread, the controller and
# recorder between steps, when the engine's contacts and stress are those of the step just done.
pe.run(afterStep=afterStep)
ctrl.stop()
rec.close()

# --- results ------------------------------------------------------------------------------------
csvPath = rec.path
triaxrun.plotLoading(csvPath, os.path.join(out, 'loading.png'),
                     'periodic triaxial, %d poly-ellipsoids%s, sigma3 = %g kPa'
                     % (len(grainIds), ', angularity %d' % P.angularity if P.angularity else '', P.sigma3 / 1e3))
vtk.writeSurfaces(os.path.join(out, 'particles.vtk'))
vtk.writeContacts(os.path.join(out, 'contacts.vtk'))

runTime = time.time() - t0
head = ['%s summary' % NAME,
        'particles %d, sigma3 %g Pa, strain rate %g 1/s, friction %g deg (compaction %g deg)'
        % (len(grainIds), P.sigma3, P.strainRate, P.friction, P.compactionFriction),
        'steps %d, dt %.4g s, run time %.1f s' % (O.iter, O.dt, runTime),
        'inertial number in shear I = strainRate d50 sqrt(density / sigma3) = %.2g'
        % (P.strainRate * sorted(sizes)[len(sizes) // 2] * math.sqrt(P.density / P.sigma3))]
if P.angularity:
    head.append('angularity %d: AngularPolyEllipsoid pebbles inscribed in the smooth sample (solid volume %.4f '
                'of the smooth one)' % (P.angularity, placed.volumeRatio))
if 'consolidated' in S:
    c = S['consolidated']
    s = c['stress']
    head.append('consolidated at step %d: cell stresses %s Pa (off-diagonal %s Pa), porosity %.4f, unbalanced %.4f'
                % (c['iter'], ' '.join('%.1f' % -s[k, k] for k in range(3)),
                   ' '.join('%.1f' % -s[i, j] for i, j in ((0, 1), (0, 2), (1, 2))), c['porosity'], c['unbalanced']))
h = O.cell.hSize
tail = ['cell ' + ' '.join('%.10g' % h[i, j] for i in range(3) for j in range(3)) + ' (hSize, rows [m])',
        'counters %s' % pe.counters()]
print(triaxrun.summary(csvPath, head, tail, path=os.path.join(out, 'summary.txt')))
