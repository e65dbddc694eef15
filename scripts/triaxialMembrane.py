"""Triaxial test of poly-ellipsoid pebbles in a flexible membrane between two platens: the paper's
set-up (Peters et al. 2009, 1,700 pebbles there), monotonic or cyclic.

Stages:
  compaction     a loose random packing inside the membrane, held rigid, is shrunk homothetically
                 (membrane nodes and both platens moved towards the centre) at low friction
                 (compactionFriction) until the mean boundary stress reaches sigma3;
  consolidation  the membrane is released: the pressure sigma3 acts on every PFacet along its
                 inward normal (the engine applies it in compiled code), the top platen is servoed
                 to sigma3, until both platens and the membrane average are within consolidationTol;
  cyclic         (loading='cyclic') friction set to ``friction``, the deviator q cycled by the top
                 platen (at cycleStrainRate) between cycleLow * sigma3 and cycleHigh * sigma3,
                 ``cycles`` times;
  shear          friction set, the top platen pressed down at strainRate to axialStrain.
The membrane (membrane='sheet', the default) is the engine's own thin elastic sheet
(membrane.elasticMembrane: constant-strain triangles, Poisson ratio 1/3, integrated in compiled code,
no YADE bodies); membrane='gridpfacet' is the same mesh as YADE's gridpfacet (GridNodes,
GridConnections, PFacets, polyellipsoid.membrane.cylindricalMembrane), which keeps its elasticity
through YADE's cohesive node links in YADE's InteractionLoop (about 2.5 times the wall time at the
default size: every node and PFacet is a YADE body, read, written and integrated every step). The
two give the same test within the spread of the sample (docs/benchmarks.md, six seeds each).
Either way its end rings are clamped to the platens. Platens are YADE Walls. With ``angularity`` =
L (1..4) every pebble of the same sample is the AngularPolyEllipsoid of level L inscribed in its
smooth shape, at the same position and orientation (polyellipsoid.triaxrun.placeSample).

Run:  yade -n -x scripts/triaxialMembrane.py                          (defaults: 300 pebbles)
      /usr/bin/python3 scripts/triaxialMembrane.py loading="'cyclic'"
      /usr/bin/python3 scripts/triaxialMembrane.py nParticles=1700      (the paper's size)
      yade-batch scripts/triaxialMembrane.table scripts/triaxialMembrane.py

Output in outDir: loading.csv (flushed line by line; also in yade.plot), loading.png, particles.vtk,
contacts.vtk, membrane.vtk (and numbered snapshots every vtkEvery records), summary.txt.
Signs in the output: compression positive (stresses [Pa], strains [-]).
"""
import math
import os
import sys
import time

# One OpenMP thread unless asked (see scripts/triaxialWalls.py).
os.environ.setdefault('OMP_NUM_THREADS', '1')
HERE = os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename))
sys.path.insert(0, os.path.join(HERE, '..', 'py'))
import polyellipsoid as pe  # noqa: E402  (imports YADE)
from polyellipsoid import membrane, triaxial, triaxrun, vtk  # noqa: E402
from yade import wrapper, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402
import numpy as np  # noqa: E402

SCRIPT = 'triaxialMembrane'
P = triaxrun.params(
    SCRIPT,
    nParticles=300,          # number of pebbles [-]
    sigma3=100e3,            # confining pressure [Pa]
    loading='monotonic',     # 'monotonic' or 'cyclic' (cycles, then monotonic to axialStrain)
    strainRate=8.0,          # axial strain rate of the top platen [1/s] (inertial number ~0.006)
    axialStrain=0.2,         # stop at this axial strain [-]
    cycles=3,                # deviator cycles (loading='cyclic') [-]
    cycleStrainRate=1.0,     # axial strain rate of the platen in the cycles [1/s] (slower: cleaner loops)
    cycleLow=0.2,            # q bounds of the cycles, as multiples of sigma3 [-]
    cycleHigh=1.2,
    friction=30.,            # interparticle friction angle in shear [deg]
    compactionFriction=5.,   # interparticle friction angle in compaction and consolidation [deg]
    young=1e8,               # particle Young's modulus (contact kn = young * r) [Pa]
    density=2650.,           # solid density [kg/m^3]
    dMin=3e-3, dMax=6e-3,    # gradation: equivalent diameters from dMin to dMax [m], log-uniform by mass
    shapeSpread=0.2,         # log-normal spread of the pebble semi-axes [-]
    spheres=0,               # 1: volume-equivalent spheres instead of pebbles
    angularity=0,            # 0: smooth pebbles; 1..4: each pebble is the AngularPolyEllipsoid of this level [-]
    solidFraction0=0.22,     # solid fraction of the initial loose packing in the membrane [-]
    aspect=2.0,              # sample height over diameter [-]
    compactionRate=40.,      # largest linear strain rate of the homothetic compaction [1/s]
    # Membrane Young's modulus times thickness [N/m]. Latex 0.3 mm thick is ~400 N/m on a lab sample
    # of ~35 mm radius; its effect on the confinement goes as stiffness / radius, so on these
    # ~10 mm samples the same effect needs ~100 (lower: the mesh folds between pebbles and the run
    # goes unstable, seen at 50).
    membraneStiffness=100.,
    membraneThickness=0.1,   # membrane thickness as a fraction of dMin [-]
    membraneSegment=1.2,     # membrane mesh size (triangle side) as a fraction of the median size [-]
    membraneFriction=0.,     # friction angle between pebbles and membrane [deg]
    damping=0.3,             # NewtonIntegrator damping [-]
    dtFactor=0.5,            # O.dt = dtFactor * the smaller of the pebbles' and membrane nodes' [-]
    consolidationTol=0.01,   # consolidation ends when platens and membrane are within this of sigma3 [-]
    unbalancedTol=0.02,      # ... and the unbalanced force is below this [-]
    seed=1,
    membrane='sheet',        # 'sheet' (the engine's own elastic sheet) or 'gridpfacet' (YADE's GridNodes, PFacets)
    outDir='triaxialMembrane-out',
    overwrite=0,
    maxSteps=600000,
    threads=1,               # OpenMP threads of the engine [-]
    # The engine's Verlet margin over the smallest least semi-axis [-]: no result depends on it (pairs
    # apart sleep until their gap is used up); 0.3 rather than the engine's 0.1 rebuilds the broad
    # phase a third as often: 12 % less compiled work for the spheres (callgrind), the same for pebbles.
    verletFraction=0.3,
    recordEvery=200,         # steps between CSV lines [-]
    vtkEvery=0,              # records between VTK snapshots, 0 = at the end of each stage only [-]
    progressSeconds=10.,     # wall-clock seconds between progress lines [s]
)
if P.loading not in ('monotonic', 'cyclic'):
    sys.exit("%s: loading = %r must be 'monotonic' or 'cyclic'" % (SCRIPT, P.loading))
if P.membrane not in ('gridpfacet', 'sheet'):
    sys.exit("%s: membrane = %r must be 'gridpfacet' or 'sheet'" % (SCRIPT, P.membrane))
SHEET = P.membrane == 'sheet'
if not 0 <= P.cycleLow < P.cycleHigh:
    sys.exit('%s: need 0 <= cycleLow < cycleHigh (got %r, %r)' % (SCRIPT, P.cycleLow, P.cycleHigh))
triaxrun.checkAngularity(P, SCRIPT)  # before outDir is made (a ValueError)

O = wrapper.Omega()
t0 = time.time()
COLUMNS = ['time', 'iter', 'stage', 'axialStrain', 'volumetricStrain', 'sigma1', 'sigma3', 'p', 'q', 'qOverP',
           'porosity', 'coordination', 'unbalanced', 'sigmaTop', 'sigmaBottom', 'sigmaMembrane',
           'loveWeberAxial', 'loveWeberRadial', 'cellPressure', 'radius', 'height', 'escaped']
try:
    rec = triaxrun.Recorder(P.outDir, COLUMNS, P.overwrite, scriptName=SCRIPT)
except triaxrun.OutDirInUse as e:
    sys.exit(str(e))
prog = triaxrun.Progress(SCRIPT, P.progressSeconds, start=t0)

# --- sample and membrane ------------------------------------------------------------------------
grains = wrapper.FrictMat(young=P.young, poisson=0.3, frictionAngle=math.radians(P.compactionFriction),
                          density=P.density, label='grains')
platenMat = wrapper.FrictMat(young=P.young, poisson=0.3, frictionAngle=0., density=0., label='platens')
sheetMat = wrapper.FrictMat(young=P.young, poisson=0.3, frictionAngle=math.radians(P.membraneFriction),
                            density=0., label='membrane')
for m in (grains, platenMat, sheetMat):
    O.materials.append(m)

library, sizes, solidVolume = triaxrun.sample(P)
R0 = (solidVolume / P.solidFraction0 / (2 * math.pi * P.aspect)) ** (1. / 3)
H0 = 2 * P.aspect * R0
d50 = sorted(sizes)[len(sizes) // 2]

# The membrane's node links are YADE interactions: the InteractionLoop must be there when they are made.
ig2, ip2, law2 = membrane.MEMBRANE_FUNCTORS()
peEngine = pe.Engine(threads=int(P.threads), verletFraction=float(P.verletFraction))
newton = wrapper.NewtonIntegrator(damping=P.damping)
if SHEET:  # no YADE interaction at all
    O.engines = [wrapper.ForceResetter(), peEngine, newton]
else:
    O.engines = [wrapper.ForceResetter(), wrapper.InteractionLoop(ig2, ip2, law2), peEngine, newton]

thickness = P.membraneThickness * P.dMin
nCirc = max(12, int(round(2 * math.pi * R0 / (P.membraneSegment * d50))))
nodeMass = P.density * math.pi / 6 * P.dMin ** 3  # a smallest pebble's: the nodes do not limit dt
if SHEET:
    bottom = O.bodies.append(utils.wall(0., axis=2, sense=1, material=platenMat))
    top = O.bodies.append(utils.wall(H0, axis=2, sense=-1, material=platenMat))
    mem = membrane.elasticMembrane((0, 0, 0), R0, H0, nCirc, thickness, P.membraneStiffness, nodeMass, sheetMat,
                                   bottom, top, damping=P.damping)
else:
    mem = membrane.cylindricalMembrane((0, 0, 0), R0, H0, nCirc, thickness, P.membraneStiffness, nodeMass,
                                       sheetMat)
    bottom = O.bodies.append(utils.wall(0., axis=2, sense=1, material=platenMat))
    top = O.bodies.append(utils.wall(H0, axis=2, sense=-1, material=platenMat))
shapeOfGrain = []
# angularity L: the smooth sample's placement, each shape swapped for its inscribed polyhedron
placed = triaxrun.placeSample(P, library, sizes, ((-R0, -R0, 0), (R0, R0, H0)), grains, cylinder=(0., 0., R0),
                              shapeIds=shapeOfGrain)
grainIds = O.bodies.append(placed.bodies)
# the porosity's solid: the particles' own volume (the polyhedra hold less than the smooth shapes)
grainVolume = placed.solidVolume if P.angularity else solidVolume
shapeIds = dict(zip(grainIds, shapeOfGrain))
ringNodes = set(mem.rings[0]) | set(mem.rings[-1])

kContact = P.young * 0.5 * d50  # a pebble-membrane contact, about (Ip2_FrictMat: kn = young * r)
O.dt = P.dtFactor * min(pe.criticalTimeStep(), math.sqrt(nodeMass / kContact))
if SHEET:
    O.dt = min(O.dt, P.dtFactor * mem.criticalTimeStep())


# --- measurements -------------------------------------------------------------------------------
def platenStresses():
    """(top, bottom) axial stresses [Pa], compression positive: what each platen carries, over the
    area its membrane ring encloses. As a lab's load cell, that is the pebbles' push on the platen
    plus the axial pull or push of the membrane, whose end rings are held at the platens' heights
    (the reactions of their blocked z: the membrane's end rows carry a share of the axial load
    between the platens, more in small samples)."""
    if SHEET:  # the sheet's clamped rings: their reactions, from the engine (one read of each array)
        x, f = mem.positions(), mem.sheet.forces()
        R = float(np.hypot(x[mem.rings[0], 0], x[mem.rings[0], 1]).mean()) - 0.5 * thickness
        A = math.pi * R * R
        fTop = O.forces.f(top)[2] + float(f[mem.rings[-1]].sum(axis=0)[2])
        fBottom = O.forces.f(bottom)[2] + float(f[mem.rings[0]].sum(axis=0)[2])
        return fTop / A, -fBottom / A
    R = ringRadius()
    A = math.pi * R * R
    # O.forces holds the force on each platen and ring node: the sample pushes the top one up, the
    # bottom one down
    fTop = O.forces.f(top)[2] + sum(O.forces.f(i)[2] for i in mem.rings[-1])
    fBottom = O.forces.f(bottom)[2] + sum(O.forces.f(i)[2] for i in mem.rings[0])
    return fTop / A, -fBottom / A


def ringRadius():
    if SHEET:
        x = mem.positions()[mem.rings[0]]
        return float(np.hypot(x[:, 0], x[:, 1]).mean()) - 0.5 * thickness
    r = [math.hypot(O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]) for i in mem.rings[0]]
    return sum(r) / len(r) - 0.5 * thickness


def sampleHeight():
    return O.bodies[top].state.pos[2] - O.bodies[bottom].state.pos[2]


def measure():
    """Everything a record holds, from one contact list."""
    c = pe.contacts()
    sTop, sBottom = platenStresses()
    V = mem.volume()
    H = sampleHeight()
    sMem = mem.contactStress(c)
    lw = pe.getStress(V)
    ref = S['ref']
    ea = 1 - H / ref[0]
    ev = 1 - V / ref[1]
    # sigma1: the platens' mean force over the sample's area, from the platen area at the start of
    # loading with the usual correction A = A0 (1 - ev) / (1 - ea); before loading the platen stress
    s1 = 0.5 * (sTop + sBottom)
    if 'A0' in S:
        s1 *= math.pi * ringRadius() ** 2 / (S['A0'] * (1 - ev) / (1 - ea))
    pp, q, eta = triaxial.invariants(s1, P.sigma3)
    esc = mem.outside(grainIds, O.bodies[bottom].state.pos[2], O.bodies[top].state.pos[2])
    return dict(time=O.time, iter=O.iter, stage=S['stage'], axialStrain=ea, volumetricStrain=ev, sigma1=s1,
                sigma3=P.sigma3, p=pp, q=q, qOverP=eta, porosity=1 - grainVolume / V,
                coordination=pe.avgNumInteractions(), unbalanced=pe.unbalancedForce(),
                sigmaTop=sTop, sigmaBottom=sBottom, sigmaMembrane=sMem, loveWeberAxial=-lw[2, 2],
                loveWeberRadial=-0.5 * (lw[0, 0] + lw[1, 1]), cellPressure=S['pressure'], radius=mem.innerRadius(), height=H,
                escaped=esc[0] + esc[1])


def record():
    if S.get('lastRecord') == O.iter:
        return S['last']
    S['lastRecord'] = O.iter
    m = measure()
    S['last'] = m
    S['maxEscaped'] = max(S['maxEscaped'], m['escaped'])
    rec.row(m)
    S['records'] += 1
    if P.vtkEvery and S['records'] % int(P.vtkEvery) == 0:
        snapshot('%04d' % (S['records'] // int(P.vtkEvery)))
    return m


def snapshot(tag=''):
    suffix = '-' + tag if tag else ''
    vtk.writeSurfaces(os.path.join(P.outDir, 'particles%s.vtk' % suffix), shapeIds=shapeIds)
    vtk.writeContacts(os.path.join(P.outDir, 'contacts%s.vtk' % suffix))
    mem.writeVtk(os.path.join(P.outDir, 'membrane%s.vtk' % suffix))


# --- kinematics ---------------------------------------------------------------------------------
def setPlatenVelocity(v):
    """Top platen (and the membrane's top ring, clamped to it) moves at v along z [m/s]."""
    O.bodies[top].state.vel = Vector3(0, 0, v)
    if SHEET:  # the engine moves the clamped ring with the platen
        return
    if S.get('topVel') != v:
        for i in mem.rings[-1]:
            st = O.bodies[i].state
            st.vel = Vector3(st.vel[0], st.vel[1], v)
        S['topVel'] = v


def shrink(rate):
    """Homothetic compaction: every membrane node and both platens move towards the centre of the
    sample at the linear strain rate ``rate`` [1/s] (velocities kept for the next updates)."""
    zc = 0.5 * (O.bodies[top].state.pos[2] + O.bodies[bottom].state.pos[2])
    if SHEET:
        x = mem.positions()
        mem.setVelocities(-rate * (x - np.array([0., 0., zc])))
    for i in ([] if SHEET else mem.nodes):
        p = O.bodies[i].state.pos
        O.bodies[i].state.vel = Vector3(-rate * p[0], -rate * p[1], -rate * (p[2] - zc))
    for w in (top, bottom):
        O.bodies[w].state.vel = Vector3(0, 0, -rate * (O.bodies[w].state.pos[2] - zc))


def releaseMembrane():
    """End of compaction: the shrunk links become the membrane's unstressed state, the nodes are
    free but for the clamped end rings, and the pressure acts."""
    if SHEET:
        mem.release()
        O.bodies[bottom].state.vel = Vector3(0, 0, 0)
        setPlatenVelocity(0.)
        updatePressure()
        return
    nodes = set(mem.nodes)
    for i in O.interactions:
        if i.id1 in nodes and i.id2 in nodes and i.isReal:
            i.phys.unp = i.geom.penetrationDepth
            i.phys.shearForce = Vector3(0, 0, 0)
    for i in mem.nodes:
        b = O.bodies[i]
        b.state.vel = Vector3(0, 0, 0)
        # End rings: clamped to the platens' rims, both at the same radius, as a lab membrane sealed
        # on its caps; then the cell pressure has no net axial push on the open tube and the two
        # platens carry the same load. (Rings left free radially end at different radii: the
        # pressure then pushes the tube along its axis, 2-5 % of sigma3 on one platen, seen.) The
        # rings take part of the pressure into the platens: the membrane correction makes it up.
        b.state.blockedDOFs = 'xyzXYZ' if i in ringNodes else 'XYZ'
    O.bodies[bottom].state.vel = Vector3(0, 0, 0)
    S['topVel'] = None
    setPlatenVelocity(0.)
    updatePressure()


def updatePressure(sMem=None):
    # The pressure acts on the triangles through the node centres, half a thickness outside the
    # surface the pebbles touch: scaled so that the force per unit inner area is sigma3. The
    # membrane's own stiffness takes or adds a little (its hoop stress, its end rows): the lab's
    # membrane correction, done here by a slow integral control of the cell pressure on the
    # membrane's measured stress on the sample, so that the sample feels sigma3.
    if sMem is not None:
        S['pressureCorrection'] += 0.3 * (P.sigma3 - sMem)
        S['pressureCorrection'] = max(-0.2 * P.sigma3, min(0.2 * P.sigma3, S['pressureCorrection']))
    R = mem.innerRadius()
    S['pressure'] = P.sigma3 + S['pressureCorrection']
    if SHEET:
        mem.setPressure(S['pressure'] * R / (R + 0.5 * thickness))
    else:
        pe.setMembranePressure(mem.pfacets, S['pressure'] * R / (R + 0.5 * thickness))


def measureAxialStiffness():
    """Stiffness of the top platen against the sample [N/m]: sum of Fn / depth of its contacts."""
    c = pe.contacts()
    on = (c['id1'] == top) & (c['penetrationDepth'] > 0)
    # summed in contact order, as a loop over the contacts sums
    k = np.cumsum(pe.norms(c['normalForce'][on]) / c['penetrationDepth'][on])[-1] if on.any() else 0.
    return max(k, kContact)


def servoTop(goal):
    """Top platen velocity [m/s] that removes 0.3 of the axial stress error per step."""
    if O.iter % 50 == 0 or 'kTop' not in S:
        S['kTop'] = measureAxialStiffness()
    sTop = platenStresses()[0]
    R = ringRadius()
    dF = (sTop - goal) * math.pi * R * R
    v = 0.3 * dF / (S['kTop'] * O.dt)
    vMax = 0.01 * H0 / (100 * O.dt)
    setPlatenVelocity(max(-vMax, min(vMax, v)))


# --- stages -------------------------------------------------------------------------------------
if SHEET:
    mem.hold()
for i in ([] if SHEET else mem.nodes):
    O.bodies[i].state.blockedDOFs = 'xyzXYZ'
S = {'stage': 'compaction', 'done': False, 'ok': 0, 'records': 0, 'maxEscaped': 0, 'cycle': 0,
     'ref': (H0, mem.volume()), 'stages': {}, 'pressureCorrection': 0., 'pressure': 0.}
prog.stage('compaction')


def beginStage(name):
    S['stages'][S['stage']] = dict(endIter=O.iter, endTime=time.time() - t0)
    snapshot(S['stage'])
    S['stage'] = name
    prog.stage(name)


def controller():
    st = S['stage']
    if st == 'compaction':
        if O.iter % 10 == 0:
            sTop, sBottom = platenStresses()
            sMem = mem.contactStress(pe.contacts())
            s = min(sMem, 0.5 * (sTop + sBottom))
            S['compactionStress'] = s
            # full speed while loose, slowing down as the stress nears sigma3
            rate = P.compactionRate * max(0.02, min(1., 1 - s / P.sigma3))
            if s >= P.sigma3:
                releaseMembrane()
                beginStage('consolidation')
                print('%s: compacted at step %d (radius %.5g m, height %.5g m); consolidating'
                      % (SCRIPT, O.iter, mem.innerRadius(), sampleHeight()))
            else:
                shrink(rate)
    elif st == 'consolidation':
        servoTop(P.sigma3)
        if O.iter % 100 == 0:
            m = measure()
            updatePressure(m['sigmaMembrane'])
            errs = [m['sigmaTop'] / P.sigma3 - 1, m['sigmaBottom'] / P.sigma3 - 1, m['sigmaMembrane'] / P.sigma3 - 1]
            S['consolidationErrors'] = errs
            if max(abs(e) for e in errs) < P.consolidationTol and m['unbalanced'] < P.unbalancedTol:
                S['ok'] += 1
            else:
                S['ok'] = 0
            if S['ok'] >= 3:
                startLoading(m)
    elif st in ('cyclic', 'shear'):
        if O.iter % 100 == 0:
            updatePressure(mem.contactStress(pe.contacts()))
        if st == 'cyclic' and O.iter % 10 == 0:
            cyclicControl()
        elif st == 'shear' and 1 - sampleHeight() / S['ref'][0] >= P.axialStrain:
            finish()
    if O.iter >= P.maxSteps and not S['done']:
        print('%s: maxSteps = %d reached in stage %s' % (SCRIPT, P.maxSteps, S['stage']))
        finish()
    if prog.due():
        progress()


def startLoading(m):
    S['consolidated'] = dict(iter=O.iter, sigmaTop=m['sigmaTop'], sigmaBottom=m['sigmaBottom'],
                             sigmaMembrane=m['sigmaMembrane'], porosity=m['porosity'], unbalanced=m['unbalanced'],
                             loveWeberAxial=m['loveWeberAxial'], loveWeberRadial=m['loveWeberRadial'],
                             radius=m['radius'], height=m['height'])
    record()
    triaxial.setFriction(math.radians(P.friction), [grains])
    S['ref'] = (sampleHeight(), mem.volume())
    S['A0'] = math.pi * ringRadius() ** 2
    print('%s: consolidated at step %d: platens %.1f %.1f kPa, membrane %.1f kPa, porosity %.4f; Love-Weber '
          'axial %.1f radial %.1f kPa' % (SCRIPT, O.iter, m['sigmaTop'] / 1e3, m['sigmaBottom'] / 1e3,
                                        m['sigmaMembrane'] / 1e3, m['porosity'], m['loveWeberAxial'] / 1e3,
                                        m['loveWeberRadial'] / 1e3))
    if P.loading == 'cyclic':
        beginStage('cyclic')
        S['direction'] = -1
        setPlatenVelocity(-P.cycleStrainRate * S['ref'][0])
    else:
        beginStage('shear')
        setPlatenVelocity(-P.strainRate * S['ref'][0])


def cyclicControl():
    sTop, sBottom = platenStresses()
    q = 0.5 * (sTop + sBottom) - P.sigma3
    if S['direction'] < 0 and q >= P.cycleHigh * P.sigma3:
        S['direction'] = 1
        setPlatenVelocity(P.cycleStrainRate * S['ref'][0])
    elif S['direction'] > 0 and q <= P.cycleLow * P.sigma3:
        S['cycle'] += 1
        S['direction'] = -1
        if S['cycle'] >= int(P.cycles):
            record()
            beginStage('shear')
            setPlatenVelocity(-P.strainRate * S['ref'][0])
        else:
            setPlatenVelocity(-P.cycleStrainRate * S['ref'][0])


def progress():
    st = S['stage']
    if st == 'compaction':
        frac = max(0., S.get('compactionStress', 0.) / P.sigma3)
        prog.report(frac, O.iter, 'boundary stress %.1f kPa' % (S.get('compactionStress', 0.) / 1e3), estimate=False)
    elif st == 'consolidation':
        e = S.get('consolidationErrors', [1, 1, 1])
        prog.report(0., O.iter, 'errors top %.3f bottom %.3f membrane %.3f' % tuple(e), estimate=False)
    elif st == 'cyclic':
        prog.report(S['cycle'] / float(P.cycles), O.iter, 'cycle %d of %d' % (S['cycle'] + 1, int(P.cycles)))
    else:
        ea = 1 - sampleHeight() / S['ref'][0]
        prog.report(ea / P.axialStrain, O.iter, 'axial strain %.4f' % ea)


def finish():
    if S['done']:
        return
    S['done'] = True
    record()


def afterStep():
    """The controller and the recorder after every step: True when the run is done."""
    controller()
    # ten times as often in the cycles, which last a few hundred steps each, so that their loops show
    every = max(1, int(P.recordEvery) // 10) if S['stage'] == 'cyclic' else int(P.recordEvery)
    if O.iter % every == 0 and not S['done']:
        record()
    return S['done']


# pe.run: O.step() from this thread (see scripts/triaxialWalls.py), afterStep between steps.
pe.run(afterStep=afterStep)
rec.close()
S['stages'][S['stage']] = dict(endIter=O.iter, endTime=time.time() - t0)
snapshot()

# --- results ------------------------------------------------------------------------------------
triaxrun.plotLoading(rec.path, os.path.join(P.outDir, 'loading.png'),
                     'poly-ellipsoids in a membrane, %d pebbles%s, sigma3 = %g kPa'
                     % (len(grainIds), ', angularity %d' % P.angularity if P.angularity else '', P.sigma3 / 1e3))
head = ['%s summary' % SCRIPT,
        'particles %d, sigma3 %g Pa, loading %s, strain rate %g 1/s, friction %g deg (compaction %g deg)'
        % (len(grainIds), P.sigma3, P.loading, P.strainRate, P.friction, P.compactionFriction),
        ('membrane: %d nodes, %d %s, thickness %.3g m, sheet stiffness %g N/m' % (
            len(mem.nodes), len(mem.pfacets), 'triangles' if SHEET else 'PFacets', thickness, P.membraneStiffness))
        + (' (YADE gridpfacet)' if not SHEET else ' (the engine\'s elastic sheet, Poisson ratio 1/3)'),
        'steps %d, dt %.4g s, run time %.1f s' % (O.iter, O.dt, time.time() - t0),
        'stages ' + ', '.join('%s to step %d (%.0f s)' % (k, v['endIter'], v['endTime']) for k, v in S['stages'].items())]
if P.angularity:
    head.append('angularity %d: AngularPolyEllipsoid pebbles inscribed in the smooth sample (solid volume %.4f '
                'of the smooth one)' % (P.angularity, placed.volumeRatio))
if 'consolidated' in S:
    c = S['consolidated']
    head.append('consolidated at step %d: platens %.1f %.1f Pa, membrane %.1f Pa (errors %.4f %.4f %.4f), '
                'porosity %.4f, unbalanced %.4f' % (
                    c['iter'], c['sigmaTop'], c['sigmaBottom'], c['sigmaMembrane'], c['sigmaTop'] / P.sigma3 - 1,
                    c['sigmaBottom'] / P.sigma3 - 1, c['sigmaMembrane'] / P.sigma3 - 1, c['porosity'], c['unbalanced']))
    head.append('Love-Weber stress of the sample at consolidation: axial %.1f Pa (%.2f %% from the platens), '
                'radial %.1f Pa (%.2f %% from the membrane)' % (
                    c['loveWeberAxial'], 100 * (c['loveWeberAxial'] / (0.5 * (c['sigmaTop'] + c['sigmaBottom'])) - 1),
                    c['loveWeberRadial'], 100 * (c['loveWeberRadial'] / c['sigmaMembrane'] - 1)))
head.append('cell pressure at the end %.1f Pa (sigma3 %g Pa plus the membrane correction %.1f Pa that keeps the '
            'membrane\'s stress on the sample at sigma3)' % (S['pressure'], P.sigma3, S['pressureCorrection']))
if SHEET:
    hoop, axial = mem.sheet.cylinderStress(Vector3(mem.centre[0], mem.centre[1], 0), Vector3(0, 0, 1))
    head.append('membrane stress resultants at the end (the sheet\'s own, area-weighted means): hoop %.4g N/m, '
                'axial %.4g N/m' % (hoop, axial))
if P.loading == 'cyclic':
    head.append('cycles completed %d of %d (q between %g and %g kPa)' % (
        S['cycle'], int(P.cycles), P.cycleLow * P.sigma3 / 1e3, P.cycleHigh * P.sigma3 / 1e3))
tail = ['particles outside the membrane or past a platen: at most %d at any record (0 required)' % S['maxEscaped'],
        'particles in the scene %d of %d' % (sum(1 for i in grainIds if O.bodies[i] is not None), len(grainIds)),
        'counters %s' % pe.counters()]
print(triaxrun.summary(rec.path, head, tail, path=os.path.join(P.outDir, 'summary.txt')))
