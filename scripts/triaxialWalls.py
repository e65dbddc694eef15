"""Drained triaxial compression of poly-ellipsoid pebbles between six rigid walls.

A loose random packing of pebbles (polyellipsoid.pack) in a box of six walls (utils.aabbWalls) is
consolidated isotropically to sigma3 by YADE's TriaxialStressController at low friction
(compactionFriction), then the friction is set to ``friction`` and the sample is compressed along y at
a constant strain rate with sigma3 kept on the lateral walls, until ``axialStrain``. With
``angularity`` = L (1..4) every pebble of the same sample is the AngularPolyEllipsoid of level L
inscribed in its smooth shape, at the same position and orientation.

Run:  yade -n -x scripts/triaxialWalls.py                 (defaults)
      yade-batch scripts/triaxialWalls.table scripts/triaxialWalls.py
      /usr/bin/python3 scripts/triaxialWalls.py           (defaults, no YADE launcher)

Output in outDir: loading.csv (one line per record, flushed), loading.png, particles.vtk, summary.txt.
Signs in the output: compression positive (stresses [Pa], strains [-]).
"""
import math
import os
import sys
import time

# Plain python3 loads OpenMP with one thread per core; on a shared, loaded machine its barriers cost
# milliseconds per engine and step (measured: NewtonIntegrator on 100 bodies, 8 ms per step with 2
# threads, 16 us with 1). The yade launcher already sets it (-j, default 1).
os.environ.setdefault('OMP_NUM_THREADS', '1')
# this file's own path: under `yade -x` __file__ is the launcher's, the code object knows the script
HERE = os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename))
sys.path.insert(0, os.path.join(HERE, '..', 'py'))
import polyellipsoid as pe  # noqa: E402  (imports YADE)
from polyellipsoid import triaxial, triaxrun, vtk  # noqa: E402
from yade import wrapper, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402
import numpy as np  # noqa: E402

# name=value arguments override the defaults (and a table line), e.g.
#   /usr/bin/python3 scripts/triaxialWalls.py nParticles=150 outDir="'run1'"
P = triaxrun.params(
    'triaxialWalls',
    nParticles=300,          # number of pebbles [-]
    sigma3=100e3,            # confining stress [Pa]
    strainRate=5.0,          # axial strain rate in shear [1/s]
    axialStrain=0.15,        # stop at this axial strain [-]
    friction=30.,            # interparticle friction angle in shear [deg]
    compactionFriction=5.,   # interparticle friction angle during consolidation [deg]
    young=1e8,               # particle Young's modulus (contact kn = young * r) [Pa]
    density=2650.,           # solid density [kg/m^3]
    dMin=3e-3, dMax=6e-3,    # gradation: equivalent diameters from dMin to dMax [m], log-uniform by mass
    shapeSpread=0.2,         # log-normal spread of the pebble semi-axes [-]
    spheres=0,               # 1: volume-equivalent spheres (six equal semi-axes) instead of pebbles
    angularity=0,            # 0: smooth pebbles; 1..4: each pebble is the AngularPolyEllipsoid of this level [-]
    solidFraction0=0.3,      # solid fraction of the initial loose packing [-]
    damping=0.3,             # NewtonIntegrator damping [-]
    dtFactor=0.5,            # O.dt = dtFactor * polyellipsoid.criticalTimeStep() [-]
    consolidationTol=0.005,  # isotropic stage ends when every wall stress is within this of sigma3 [-]
    unbalancedTol=0.02,      # ... and the unbalanced force is below this [-]
    seed=1,
    outDir='triaxialWalls-out',
    overwrite=0,
    maxSteps=400000,
    threads=1,               # OpenMP threads of the engines [-]
    recordEvery=200,         # steps between CSV lines [-]
    progressSeconds=10.,     # wall-clock seconds between progress lines [s]
)

O = wrapper.Omega()
t0 = time.time()
triaxrun.checkAngularity(P, 'triaxialWalls')  # before outDir is made (a ValueError)

out = P.outDir
COLUMNS = triaxrun.COLUMNS
try:
    rec = triaxrun.Recorder(out, COLUMNS, P.overwrite, scriptName='triaxialWalls')
except triaxrun.OutDirInUse as err:
    sys.exit(str(err))
csvPath = rec.path
prog = triaxrun.Progress('triaxialWalls', P.progressSeconds, start=t0)
prog.stage('consolidation')

# --- sample -------------------------------------------------------------------------------------
grains = wrapper.FrictMat(young=P.young, poisson=0.3, frictionAngle=math.radians(P.compactionFriction),
                          density=P.density, label='grains')
wallMat = wrapper.FrictMat(young=P.young, poisson=0.3, frictionAngle=0., density=0., label='walls')
O.materials.append(grains)
O.materials.append(wallMat)

library, sizes, solidVolume = triaxrun.sample(P)
L = (solidVolume / P.solidFraction0) ** (1. / 3)
lo, hi = Vector3(0, 0, 0), Vector3(L, L, L)
walls = utils.aabbWalls([lo, hi], thickness=0, material=wallMat)
wallIds = O.bodies.append(walls)
# angularity L: the smooth sample's placement, each shape swapped for its inscribed polyhedron
placed = triaxrun.placeSample(P, library, sizes, (lo, hi), grains)
grainIds = O.bodies.append(placed.bodies)

# --- engines ------------------------------------------------------------------------------------
triax = wrapper.TriaxialStressController(
    thickness=0, stressMask=7, internalCompaction=False,
    goal1=-P.sigma3, goal2=-P.sigma3, goal3=-P.sigma3,
    wall_left_id=wallIds[0], wall_right_id=wallIds[1], wall_bottom_id=wallIds[2],
    wall_top_id=wallIds[3], wall_back_id=wallIds[4], wall_front_id=wallIds[5], label='triax')
peEngine = pe.Engine(threads=int(P.threads))
O.engines = [
    wrapper.ForceResetter(),
    peEngine,
    triax,
    wrapper.NewtonIntegrator(damping=P.damping),
]

O.dt = P.dtFactor * pe.criticalTimeStep()

# TriaxialStressController sizes a wall's step from the stiffness of the YADE interactions touching
# it; the poly-ellipsoid contacts are not YADE interactions, so it moves every stress-controlled wall
# at max_vel towards its goal. Tying max_vel to the stress error makes that a proportional control:
# the walls slow down as the stresses near sigma3 instead of oscillating at full speed.
S0 = {'kWall': P.young * 0.25 * (P.dMin + P.dMax)}  # [N/m] one contact, until measured
S = {'stage': 'consolidation', 'done': False, 'ok': 0}


def wallStresses():
    """Compressive stresses on the x, y, z wall pairs [Pa] (mean of the two walls of each pair)."""
    size = boxSize()
    out = []
    for k in range(3):
        f = O.forces.f(wallIds[2 * k + 1])[k] - O.forces.f(wallIds[2 * k])[k]
        out.append(0.5 * f / (size[(k + 1) % 3] * size[(k + 2) % 3]))
    return out


def boxSize():
    """Inner dimensions of the box along x, y, z [m] (the walls have no thickness)."""
    return [O.bodies[wallIds[2 * k + 1]].state.pos[k] - O.bodies[wallIds[2 * k]].state.pos[k] for k in range(3)]


def strains():
    """(axial, volumetric) engineering strains from the box size, compression positive [-]: since the
    start of shearing in shear, since the initial loose box before."""
    h0 = S['ref']
    h = boxSize()
    return 1 - h[1] / h0[1], 1 - h[0] * h[1] * h[2] / (h0[0] * h0[1] * h0[2])


def measureWallStiffness():
    """Largest wall stiffness [N/m]: the sum of Fn / depth (linear contacts) over each wall's contacts."""
    c = pe.contacts()
    d = c['penetrationDepth']
    kn = pe.norms(c['normalForce']) / np.where(d > 0, d, 1.)
    k = []
    for w in wallIds:
        on = ((c['id1'] == w) | (c['id2'] == w)) & (d > 0)
        k.append(np.cumsum(kn[on])[-1] if on.any() else 0.)   # in contact order, as a loop sums
    S0['kWall'] = max(max(k), P.young * 0.25 * (P.dMin + P.dMax))


def adaptSpeed(errors, floor):
    size = boxSize()
    e = max(abs(x) for x in errors)
    # a wall step dx changes its force by kWall dx: aim at 0.3 of the force error per step, and at
    # most 1 % of the box per 100 steps
    v = 0.3 * e * P.sigma3 * size[0] * size[2] / (S0['kWall'] * O.dt)
    triax.max_vel = max(floor, min(v, 0.01 * L / (100 * O.dt)))


def controller():
    if O.iter % 50 == 0:
        measureWallStiffness()
    s = wallStresses()
    if S['stage'] == 'consolidation':
        err = [x / P.sigma3 - 1 for x in s]
        adaptSpeed(err, 0.)
        if O.iter % 100 == 0:
            if max(abs(x) for x in err) < P.consolidationTol:
                ub = pe.unbalancedForce()
                S['ok'] = S['ok'] + 1 if ub < P.unbalancedTol else 0
                if S['ok'] >= 3:
                    startShear()
            else:
                S['ok'] = 0
    elif S['stage'] == 'shear':
        err = [s[0] / P.sigma3 - 1, 0, s[2] / P.sigma3 - 1]
        adaptSpeed(err, 0.)
        if strains()[0] >= P.axialStrain:
            finish()
    if O.iter >= P.maxSteps and not S['done']:
        print('triaxialWalls: maxSteps = %d reached in stage %s' % (P.maxSteps, S['stage']))
        finish()
    if prog.due():
        progress()


def startShear():
    recorder()
    size = boxSize()
    lw = pe.getStress(size[0] * size[1] * size[2])
    S['consolidated'] = dict(iter=O.iter, stresses=wallStresses(), porosity=triax.porosity,
                             unbalanced=pe.unbalancedForce(),
                             loveWeber=[-lw[k, k] for k in range(3)])
    triaxial.setFriction(math.radians(P.friction), [grains])
    S['ref'] = boxSize()
    triax.stressMask = 5
    triax.goal1 = triax.goal3 = -P.sigma3
    triax.goal2 = -P.strainRate
    S['stage'] = 'shear'
    prog.stage('shear')
    print('triaxialWalls: consolidated at step %d, stresses %s Pa, porosity %.4f; shearing'
          % (O.iter, ' '.join('%.0f' % x for x in S['consolidated']['stresses']), triax.porosity))


def recorder():
    if S.get('lastRecord') == O.iter:
        return
    S['lastRecord'] = O.iter
    s = wallStresses()
    ea, ev = strains()
    s1, s3 = s[1], 0.5 * (s[0] + s[2])
    p, q, eta = triaxial.invariants(s1, s3)
    row = [O.time, O.iter, S['stage'], ea, ev, s1, s3, p, q, eta, triax.porosity,
           pe.avgNumInteractions(), pe.unbalancedForce(), s[0], s[1], s[2]]
    rec.row(row)


def progress():
    s = wallStresses()
    if S['stage'] == 'consolidation':
        frac, estimate = min(s) / P.sigma3, False
    else:
        frac, estimate = strains()[0] / P.axialStrain, True
    prog.report(frac, O.iter, 'wall stresses %s kPa' % ' '.join('%.1f' % (x / 1e3) for x in s), estimate)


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


# pe.run steps with O.step() from this thread, in compiled code: the PyRunners (the engine among
# them) run without taking the GIL from a thread waiting in O.run, which costs tens of microseconds
# per step (milliseconds on a loaded machine). The controller and the recorder run between steps,
# when the engine's state is complete.
S['ref'] = boxSize()
pe.run(afterStep=afterStep)
rec.close()

# --- results ------------------------------------------------------------------------------------
triaxrun.plotLoading(csvPath, os.path.join(out, 'loading.png'),
                     'poly-ellipsoid triaxial, %d pebbles%s, sigma3 = %g kPa'
                     % (len(grainIds), ', angularity %d' % P.angularity if P.angularity else '', P.sigma3 / 1e3))
vtk.writeSurfaces(os.path.join(out, 'particles.vtk'))

runTime = time.time() - t0
head = ['triaxialWalls summary', 'particles %d, sigma3 %g Pa, strain rate %g 1/s, friction %g deg (compaction %g deg)'
        % (len(grainIds), P.sigma3, P.strainRate, P.friction, P.compactionFriction),
        'steps %d, dt %.4g s, run time %.1f s' % (O.iter, O.dt, runTime),
        'inertial number in shear I = strainRate d50 sqrt(density / sigma3) = %.2g'
        % (P.strainRate * sorted(sizes)[len(sizes) // 2] * math.sqrt(P.density / P.sigma3))]
if P.angularity:
    head.append('angularity %d: AngularPolyEllipsoid pebbles inscribed in the smooth sample (solid volume %.4f '
                'of the smooth one)' % (P.angularity, placed.volumeRatio))
if 'consolidated' in S:
    c = S['consolidated']
    head.append('consolidated at step %d: wall stresses %s Pa, porosity %.4f, unbalanced %.4f'
                % (c['iter'], ' '.join('%.1f' % x for x in c['stresses']), c['porosity'], c['unbalanced']))
    head.append('Love-Weber stress of the sample at consolidation: %s Pa (%s %% from the walls)' % (
        ' '.join('%.1f' % x for x in c['loveWeber']),
        ' '.join('%.2f' % (100 * (a / b - 1)) for a, b in zip(c['loveWeber'], c['stresses']))))
bounds = [(O.bodies[wallIds[2 * k]].state.pos[k], O.bodies[wallIds[2 * k + 1]].state.pos[k]) for k in range(3)]
tail = ['box ' + ' '.join('%.10g %.10g' % b for b in bounds) + ' (x, y, z inner faces [m])',
        'counters %s' % pe.counters()]
print(triaxrun.summary(csvPath, head, tail, path=os.path.join(out, 'summary.txt')))
