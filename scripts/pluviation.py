"""Pluviation: poly-ellipsoid pebbles rain into a box in layers while the earlier layers settle.

A template for making deposits. The box is five YADE Walls (utils.wall: a floor at z = 0 and four
side walls of a square footprint boxWidth x boxWidth), open at the top. The pebbles (the triaxial
scripts' sample: a ShapeLibrary of pebbles, equivalent diameters dMin to dMax drawn by mass, shuffled
so that every layer draws from the whole gradation) are split into ``layers`` equal layers. Each
layer is a loose random packing (polyellipsoid.pack.randomPacking at solid fraction
layerSolidFraction, random orientations) in a slab just above the highest particle in the box,
appended with O.bodies.append and given a downward velocity dropVelocity; then the scene runs for
layerInterval seconds under gravity while the earlier layers go on settling. After the last layer
the deposit settles until pe.unbalancedForce() is below unbalancedTol at two read-outs in a row, or
until maxSteps (then the summary and stdout say that it did not settle).

Porosity, as written to summary.txt:
- ``porosity``: of a core sub-volume away from the walls: the box's footprint less coreMargin on
  every side, from coreMargin above the floor to coreMargin below the deposit height (the highest
  top of a particle, its exact AABB). Measured by sampling porosityPoints random points in that
  volume and testing each against the particles' surfaces (F <= 0); its standard error
  sqrt(n (1 - n) / points) is written beside it.
- ``bulk porosity``: 1 - solid volume / (boxWidth^2 x deposit height); it counts the wall zones and
  the rough top as voids, so it is above the core porosity.
Coordination number: pe.avgNumInteractions() (particle-particle contacts, 2 C / N); also with the
wall contacts counted, and the mechanical one (rattlers, particles of 0 or 1 contact, left out).

Run:  yade -n -x scripts/pluviation.py                   (defaults)
      yade-batch scripts/pluviation.table scripts/pluviation.py
      /usr/bin/python3 scripts/pluviation.py             (defaults, no YADE launcher)
      /usr/bin/python3 scripts/pluviation.py nParticles=60 layers=3 outDir="'small'"

Output in outDir: deposit.csv (one line per record, flushed: iter, time [s], particles, contacts,
coordination [-], unbalanced [-], depositHeight [m], kineticEnergy [J]), particles.vtk and
contacts.vtk (ParaView, the final deposit), summary.txt.
"""
import math
import os
import random
import sys
import time

# as in scripts/triaxialWalls.py: one OpenMP thread unless told, or its barriers cost ms per step on a
# shared machine
os.environ.setdefault('OMP_NUM_THREADS', '1')
# this file's own path: under `yade -x` __file__ is the launcher's, the code object knows the script
HERE = os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename))
sys.path.insert(0, os.path.join(HERE, '..', 'py'))
import polyellipsoid as pe  # noqa: E402  (imports YADE)
from polyellipsoid import pack, triaxrun, vtk  # noqa: E402
from yade import wrapper, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402
import numpy as np  # noqa: E402

SCRIPT = 'pluviation'

# name=value arguments override the defaults (and a table line), e.g.
#   /usr/bin/python3 scripts/pluviation.py nParticles=60 layers=3 outDir="'run1'"
P = triaxrun.params(
    SCRIPT,
    nParticles=300,           # number of pebbles, all layers together [-]
    layers=5,                 # number of layers they rain in [-]
    layerInterval=0.1,        # simulated time from one layer to the next [s]
    dropVelocity=0.2,         # downward velocity given to each new layer [m/s]
    boxWidth=0.,              # inner width of the square box [m]; 0: 4 dMax
    layerSolidFraction=0.3,   # solid fraction of a layer's loose packing before it falls [-]
    friction=30.,             # interparticle and wall friction angle [deg]
    young=2e6,                # particle Young's modulus (contact kn = young * r) [Pa]
    density=2650.,            # solid density [kg/m^3]
    dMin=3e-3, dMax=6e-3,     # gradation: equivalent diameters from dMin to dMax [m], log-uniform by mass
    shapeSpread=0.2,          # log-normal spread of the pebble semi-axes [-]
    spheres=0,                # 1: volume-equivalent spheres (six equal semi-axes) instead of pebbles
    gravity=9.81,             # [m/s^2], along -z
    damping=0.3,              # NewtonIntegrator damping [-] (it also slows the free fall: YADE damps gravity too)
    dtFactor=0.5,             # O.dt = dtFactor * polyellipsoid.criticalTimeStep() [-]
    law='CundallStrack',      # contact law of polyellipsoid.Engine: 'CundallStrack' or 'Mindlin'
    unbalancedTol=0.01,       # settled when pe.unbalancedForce() is below this at two read-outs in a row [-]
    maxSteps=400000,          # step cap of the whole run [-]
    coreMargin=0.,            # distance of the porosity sub-volume from walls, floor and top [m]; 0: dMax / 2
    porosityPoints=40000,     # random points sampling the core porosity [-]
    seed=1,
    outDir='pluviation-out',
    overwrite=0,
    threads=1,                # OpenMP threads of the engine [-]
    recordEvery=200,          # steps between CSV lines and settling read-outs [-]
    progressSeconds=10.,      # wall-clock seconds between progress lines [s]
)

COLUMNS = ['iter', 'time', 'particles', 'contacts', 'coordination', 'unbalanced', 'depositHeight', 'kineticEnergy']


def checkParams(P):
    """The parameters' values, checked before anything is written: SystemExit naming the first bad one.

    >>> checkParams(P)
    """
    def bad(name, rule):
        sys.exit('%s: %s = %r must be %s' % (SCRIPT, name, getattr(P, name), rule))

    def isInt(x):
        return isinstance(x, int) and not isinstance(x, bool)

    def number(name, ok, rule):
        v = getattr(P, name)
        if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and ok(v)):
            bad(name, rule)
    if not isInt(P.layers) or P.layers < 1:
        bad('layers', 'an integer >= 1')
    if not isInt(P.nParticles) or P.nParticles < P.layers:
        bad('nParticles', 'an integer >= layers (%r), at least one pebble a layer' % P.layers)
    for name in ('layerInterval', 'young', 'density', 'dMin', 'dMax', 'dtFactor', 'unbalancedTol'):
        number(name, lambda v: v > 0, 'a finite number > 0')
    for name in ('dropVelocity', 'boxWidth', 'shapeSpread', 'gravity', 'coreMargin'):
        number(name, lambda v: v >= 0, 'a finite number >= 0')
    number('dMax', lambda v: v >= P.dMin, '>= dMin (%r)' % P.dMin)
    number('layerSolidFraction', lambda v: 0 < v <= 0.4, 'in (0, 0.4] (denser layers leave randomPacking no room)')
    number('friction', lambda v: 0 <= v < 90, 'an angle in [0, 90) deg')
    number('damping', lambda v: 0 <= v < 1, 'in [0, 1)')
    number('boxWidth', lambda v: v == 0 or v >= 2 * P.dMax, '0 (4 dMax) or at least 2 dMax (%r m)' % (2 * P.dMax))
    if P.law not in ('CundallStrack', 'Mindlin'):
        bad('law', "'CundallStrack' or 'Mindlin'")
    for name in ('maxSteps', 'porosityPoints', 'recordEvery'):
        if not isInt(getattr(P, name)) or getattr(P, name) < 1:
            bad(name, 'an integer >= 1')


checkParams(P)
O = wrapper.Omega()
t0 = time.time()
try:
    rec = triaxrun.Recorder(P.outDir, COLUMNS, P.overwrite, scriptName=SCRIPT, fileName='deposit.csv')
except triaxrun.OutDirInUse as err:
    sys.exit(str(err))
prog = triaxrun.Progress(SCRIPT, P.progressSeconds, start=t0)

# --- box and sample -----------------------------------------------------------------------------
L = P.boxWidth or 4 * P.dMax
margin = P.coreMargin or 0.5 * P.dMax
grains = wrapper.FrictMat(young=P.young, poisson=0.3, frictionAngle=math.radians(P.friction), density=P.density,
                          label='grains')
O.materials.append(grains)
# Walls are infinite planes (no rim to fly over): sense +1 touches particles on the positive side
# (the floor, x = 0, y = 0), -1 on the negative side (x = L, y = L), so a particle pushed into a wall
# is pushed back in, never out.
wallIds = O.bodies.append([utils.wall(0, 2, 1, material=grains),
                           utils.wall(0, 0, 1, material=grains), utils.wall(L, 0, -1, material=grains),
                           utils.wall(0, 1, 1, material=grains), utils.wall(L, 1, -1, material=grains)])

library, sizes, _ = triaxrun.sample(P)
random.Random(P.seed).shuffle(sizes)   # largest first from sizesFromGradation: every layer gets the gradation
counts = [P.nParticles // P.layers + (1 if k < P.nParticles % P.layers else 0) for k in range(P.layers)]
layerSizes = [sizes[sum(counts[:k]):sum(counts[:k + 1])] for k in range(P.layers)]

peEngine = pe.Engine(threads=int(P.threads), law=P.law)
O.engines = [
    wrapper.ForceResetter(),
    peEngine,
    wrapper.NewtonIntegrator(damping=P.damping, gravity=(0, 0, -P.gravity)),
]

grainIds = []   # the pebbles' ids in O.bodies, in the order appended
shapes = {}     # their PolyEllipsoids by id
S = {'dt': math.inf, 'lastRecord': None}
layerLog = []   # one summary line a layer


def particleTop(i):
    """Height of the top of particle ``i`` (its exact AABB) [m].

    >>> particleTop(grainIds[0])
    """
    b = O.bodies[i]
    shape = shapes[i]
    pos, ori = pe.shapePose(b, shape)
    return shape.aabb(ori, pos)[1][2]


def depositHeight():
    """Highest top of a particle that touches something (a wall or another particle) [m]; 0 when
    none does. Particles still falling touch nothing, so this is the deposit's, not the rain's.

    >>> depositHeight()
    """
    c = pe.contacts()
    touching = set(c['id1'].tolist()) | set(c['id2'].tolist())
    tops = [particleTop(i) for i in grainIds if i in touching]
    return max(tops) if tops else 0.


def kineticEnergy():
    """Translational plus rotational kinetic energy of the pebbles [J] (principal moments in the
    body frame, state.ori at the principal axes).

    >>> kineticEnergy()
    """
    e = 0.
    for i in grainIds:
        s = O.bodies[i].state
        w = s.ori.conjugate() * s.angVel
        e += 0.5 * s.mass * s.vel.squaredNorm() + 0.5 * sum(s.inertia[k] * w[k] ** 2 for k in range(3))
    return e


def record():
    """One line of deposit.csv (once per step at most); keeps the unbalanced force in S['unbalanced']."""
    if S['lastRecord'] == O.iter:
        return
    S['lastRecord'] = O.iter
    ub = pe.unbalancedForce()
    S['unbalanced'] = ub
    rec.row([O.iter, O.time, len(grainIds), pe.counters()['contacts'], pe.avgNumInteractions(), ub,
             depositHeight(), kineticEnergy()])


def addLayer(k):
    """Append layer ``k`` (0-based) in a slab above the highest particle, falling at dropVelocity;
    returns the ids. O.dt becomes the smallest dtFactor * criticalTimeStep() met so far.

    >>> ids = addLayer(0)
    """
    top = max([particleTop(i) for i in grainIds] or [0.])
    layerVolume = sum(math.pi / 6 * d ** 3 for d in layerSizes[k])
    # at least two largest diameters thick, so that any pebble fits in it
    h = max(layerVolume / (P.layerSolidFraction * L * L), 2 * P.dMax)
    z0 = top + 0.5 * P.dMax
    lo, hi = Vector3(0, 0, z0), Vector3(L, L, z0 + h)
    bodies = pack.randomPacking(library, layerSizes[k], (lo, hi), seed=P.seed + 1000 * (k + 1), material=grains)
    ids = O.bodies.append(bodies)
    for i in ids:
        O.bodies[i].state.vel = Vector3(0, 0, -P.dropVelocity)
    grainIds.extend(ids)
    shapes.update({i: pe.shapeOf(i) for i in ids})
    S['dt'] = min(S['dt'], P.dtFactor * pe.criticalTimeStep())
    O.dt = S['dt']
    return ids, z0, z0 + h


def escaped():
    """Ids of the pebbles whose centroid is not inside the box (x, y in [0, L], z >= 0) or not finite.

    >>> escaped()
    []
    """
    out = []
    for i in grainIds:
        p = O.bodies[i].state.pos
        if not (all(math.isfinite(p[k]) for k in range(3)) and 0 <= p[0] <= L and 0 <= p[1] <= L and p[2] >= 0):
            out.append(i)
    return out


def corePorosity(lo, hi, nPoints, seed):
    """(porosity, standard error) of the box lo..hi [m] from nPoints random points: the share of
    points inside no particle (F(x) <= 0 in the particle's shape frame, the octant's semi-axes).

    >>> n, err = corePorosity(Vector3(0.003, 0.003, 0.003), Vector3(0.033, 0.033, 0.02), 40000, 1)
    """
    rng = np.random.default_rng(seed)
    lo3, hi3 = np.array([lo[k] for k in range(3)]), np.array([hi[k] for k in range(3)])
    pts = lo3 + rng.random((nPoints, 3)) * (hi3 - lo3)
    solid = np.zeros(nPoints, dtype=bool)
    for i in grainIds:
        shape = shapes[i]
        pos, ori = pe.shapePose(O.bodies[i], shape)
        bmin, bmax = shape.aabb(ori, pos)
        near = np.all((pts >= [bmin[0], bmin[1], bmin[2]]) & (pts <= [bmax[0], bmax[1], bmax[2]]), axis=1)
        if not near.any():
            continue
        Rm = ori.toRotationMatrix()
        R = np.array([[Rm[r, c] for c in range(3)] for r in range(3)])
        x = (pts[near] - [pos[0], pos[1], pos[2]]) @ R   # rows R^T (p - pos): into the shape frame
        a = shape.semiAxes
        axes = np.where(x >= 0, [a[0], a[2], a[4]], [a[1], a[3], a[5]])
        inside = np.sum((x / axes) ** 2, axis=1) <= 1
        idx = np.flatnonzero(near)
        solid[idx[inside]] = True
    n = 1 - solid.mean()
    return n, math.sqrt(n * (1 - n) / nPoints)


def progress(frac, stage):
    """A progress line: ``frac`` [-] of the stage done (no time-left estimate while settling)."""
    prog.report(frac, O.iter, '%d particles, %d contacts, unbalanced %.3g, deposit height %.4g m'
                % (len(grainIds), pe.counters()['contacts'], pe.unbalancedForce(), depositHeight()),
                estimate=stage != 'settle')


# O.step() from this thread runs the PyRunners (the engine among them) without handing the GIL to
# YADE's worker thread, which on a loaded machine costs milliseconds per step under O.run (see
# scripts/triaxialWalls.py). Records are taken between steps, when the engine's state is complete.
for k in range(P.layers):
    prog.stage('layer %d/%d' % (k + 1, P.layers))
    ids, z0, z1 = addLayer(k)
    steps = int(math.ceil(P.layerInterval / O.dt))
    # the step right after an append is where the engine rebinds to the new body count
    tStep = time.perf_counter()
    O.step()
    firstStep = time.perf_counter() - tStep
    layerLog.append('layer %d: %d pebbles (ids %d-%d) at step %d from z %.4g to %.4g m, dt %.4g s, %d steps; '
                    'first step after the append %.1f ms'
                    % (k + 1, len(ids), ids[0], ids[-1], O.iter - 1, z0, z1, O.dt, steps, 1e3 * firstStep))
    print('%s: %s' % (SCRIPT, layerLog[-1]))
    record()
    for s in range(1, steps):
        O.step()
        if O.iter % P.recordEvery == 0:
            record()
        if prog.due():
            progress(s / steps, 'layer')
        if O.iter >= P.maxSteps:
            break
    if O.iter >= P.maxSteps:
        break

prog.stage('settle')
ok = 0
settled = False
layersAdded = len(layerLog)
while layersAdded == P.layers and O.iter < P.maxSteps:
    O.step()
    if O.iter % P.recordEvery == 0:
        record()
        ok = ok + 1 if S['unbalanced'] < P.unbalancedTol else 0
        if ok >= 2:
            settled = True
            break
    if prog.due():
        progress(0, 'settle')
record()
rec.close()
if not settled:
    print('%s: NOT SETTLED: maxSteps = %d reached with %d of %d layers, unbalanced force %.4g (tol %g)'
          % (SCRIPT, P.maxSteps, layersAdded, P.layers, S['unbalanced'], P.unbalancedTol))

# --- results ------------------------------------------------------------------------------------
vtk.writeSurfaces(os.path.join(P.outDir, 'particles.vtk'))
vtk.writeContacts(os.path.join(P.outDir, 'contacts.vtk'))
H = max(particleTop(i) for i in grainIds)
solid = sum(O.bodies[i].state.mass for i in grainIds) / P.density
bulk = 1 - solid / (L * L * H)
coreLo, coreHi = Vector3(margin, margin, margin), Vector3(L - margin, L - margin, H - margin)
if all(coreHi[k] > coreLo[k] for k in range(3)):
    n, nErr = corePorosity(coreLo, coreHi, P.porosityPoints, P.seed)
    coreText = 'porosity %.4f +- %.4f (core: x, y in [%.4g, %.4g] m, z in [%.4g, %.4g] m, %d points)' % (
        n, nErr, coreLo[0], coreHi[0], coreLo[2], coreHi[2], P.porosityPoints)
else:
    coreText = 'porosity nan (no core: the deposit height %.4g m is below 2 coreMargin = %.4g m)' % (H, 2 * margin)
lost = escaped()
Z = pe.avgNumInteractions()
zWalls = pe.avgNumInteractions(withBoundaries=True)
zMech = pe.avgNumInteractions(skipFree=True, withBoundaries=True)
c = pe.counters()
runTime = time.time() - t0
lines = ['%s summary' % SCRIPT,
         'particles %d in %d layers (%d appended), box %.4g x %.4g m, friction %g deg, law %s, seed %d'
         % (len(grainIds), P.layers, layersAdded, L, L, P.friction, P.law, P.seed),
         'steps %d, dt %.4g s, simulated %.4g s, run time %.1f s' % (O.iter, O.dt, O.time, runTime),
         'settled %s: unbalanced %.4g (tol %g)%s' % ('yes' if settled else 'no', S['unbalanced'], P.unbalancedTol,
                                                     '' if settled else ', maxSteps %d reached' % P.maxSteps),
         'deposit height %.6g m (highest particle top), solid volume %.6g m^3' % (H, solid),
         coreText,
         'bulk porosity %.4f (1 - solid volume / (box footprint x deposit height))' % bulk,
         'coordination %.4f (pe.avgNumInteractions(): particle-particle contacts, 2 C / N), contacts %d '
         '(walls included)' % (Z, c['contacts']),
         'coordination with walls %.4f (withBoundaries=True), mechanical %.4f (skipFree=True, withBoundaries=True: '
         'rattlers left out)' % (zWalls, zMech),
         'escaped %d (centroid outside the box)%s' % (len(lost), (': ids %s' % lost[:20]) if lost else ''),
         'box x 0 %.10g y 0 %.10g z 0 (inner faces [m], open top)' % (L, L)]
lines += layerLog
lines.append('counters %s' % c)
text = '\n'.join(lines)
with open(os.path.join(P.outDir, 'summary.txt'), 'w') as f:
    f.write(text + '\n')
print(text)
