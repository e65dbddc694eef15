"""The poly-ellipsoid engine in YADE's loop.

``Engine()`` returns a YADE PyRunner that, every step, hands the scene to the compiled engine: the
states of the bodies it handles in one bulk read (Subdomain.getStateValuesFromIds), contact
detection and the contact law in C++, forces and torques back through O.forces. Put it where YADE's
InteractionLoop would be: after ForceResetter (and YADE's own collider and InteractionLoop for
native bodies, if any), before NewtonIntegrator.

The engine finds by itself the poly-ellipsoids made by ``polyellipsoid.body()`` and the YADE bodies
they can touch: Sphere (and a GridNode of no PFacet), Box (e.g. aabbWalls), Facet, Wall and PFacet
(a membrane: the forces on a PFacet go to its three GridNodes; ``setMembranePressure`` adds a
confining pressure). GridConnections on their own are not touched. It binds to the scene
at its first step, and again whenever the body set changes: bodies appended (by a script or by a
YADE engine such as a SpheresFactory) or erased, inserted, cleared, clumped through O.bodies' Python
methods. A rebind keeps every contact between bodies that stay, matched by their YADE ids, with all
of its state (shear force, normal, stiffnesses, law state), in memory: a pluviation, the deletion of
escaped particles or a change of friction (triaxial.setFriction) costs no contact its history, and a
rebind that changes nothing changes no bit of the run. Steps with an unchanged body set pay an O(1)
check. What the engine cannot see: changes to a body in place (its shape, material, mask, the
clump it belongs to, by assignment), and erasures by YADE's own C++ engines (e.g. DomainLimiter)
after the scene's first erasure (YADE's O.bodies.useRedirection turning true shows the first); after
those call ``refresh()``, or the next step may read an erased body's state, which aborts YADE.

Shapes: a poly-ellipsoid is found at bind by identity (the Body that ``polyellipsoid.body()`` made)
or by id from the map the scene carries in O.tags (registry.SHAPES_TAG, written at each bind that
found new bodies), so a scene loaded from a file needs no special path.

Under yade.mpy (``polyellipsoid.distributed``): each rank's engine binds the bodies the rank holds,
its own and mpy's mirrors (the master only its own), rebinds after each of mpy's collisions
(distributed.epoch), follows the pairs with a body of its own, and writes forces to its own bodies
and, on a worker, to rank 0's (mpy sends those to the master); read-outs are then collective and
count every contact once.

Checkpoints: ``polyellipsoid.save(path)`` stores the engine's contact state in the scene (O.tags) and
calls O.save; after ``O.load(path)`` the engine resumes from it as if never stopped. A scene saved
with plain O.save after the engine ran has a stale or no engine state, and the engine refuses it
with a clear error rather than silently starting over.
"""
import builtins
import json
import math
import random
import sys
import time

from ._yade import Matrix3, Vector3, wrapper
from ._polyellipsoid import EngineCore
from . import distributed, registry

_TAG = 'polyellipsoid.engine'
# One pyOmega for the module's per-step paths: it reaches the current scene at every use (after
# O.reset and O.load too), and making one costs more than all of a step's other checks together.
_O = wrapper.Omega()
# The PyRunner's command. A new engine, and a checkpoint's (pe.save writes this one), imports the
# package itself, so that a scene loaded in a process that has not imported it yet runs as well.
# Once running, the engine's PyRunner switches to the short form (a name the package puts in
# builtins): YADE compiles the command string at every step, and the import statement and its
# attribute look-ups were most of what the PyRunner costs beyond the engine's own work.
_COMMAND = "__import__('polyellipsoid').engine._step(%r)"
_FAST_COMMAND = "__polyellipsoid_step__(%r)"
_engines = {}  # label -> _Handle, in this process
_sheets = {}  # label -> membrane.SheetMembrane, the engine's own membrane (membrane.elasticMembrane)

# Changes of O.bodies that len(O.bodies) does not show, counted by the watched methods below
# (_watchBodyContainer): a step compares this number with the one its bind saw, which costs O(1).
_generation = 0
# The ids those methods erased or put a new body at, in order over the process (None: all of a scene's
# ids, after clear or replace); a handle reads what came after its last bind.
_erased = []


def _noteBodyChange(ids):
    global _generation
    _generation += 1
    if ids is None:
        _erased.append(None)
        registry.untag(wrapper.Omega())
    elif ids:
        _erased.extend(ids)


def _erasedIds(args, kw):
    """O.bodies.erase's ids: the body and, with eraseClumpMembers, a clump's members."""
    i = int(args[0])
    ids = [i]
    O = wrapper.Omega()
    if (args[1:2] or [kw.get('eraseClumpMembers', False)])[0] and 0 <= i < len(O.bodies) and O.bodies[i] is not None \
            and O.bodies[i].isClump:
        ids += [int(m) for m in O.bodies[i].shape.members.keys()]
    return ids


def _watchBodyContainer():
    """Wraps the methods of YADE's BodyContainer that change O.bodies without always changing
    len(O.bodies), so that the engine sees the change at its next step (process-wide: the package
    docstring says so). Each wrapper calls YADE's method unchanged, then counts the change."""
    C = wrapper.BodyContainer
    if getattr(C, '_polyellipsoidWatched', False):
        return
    first = lambda a, kw: [int(a[0])]  # noqa: E731
    none = lambda a, kw: []  # noqa: E731
    watched = dict(
        erase=_erasedIds,
        insertAtId=lambda a, kw: [int(a[1] if len(a) > 1 else kw['insertatid'])],
        clear=lambda a, kw: None, replace=lambda a, kw: None,
        deleteClumpMember=lambda a, kw: [int(a[1].id)], deleteClumpBody=lambda a, kw: [int(a[0].id)],
        clump=none, appendClumped=none, addToClump=none, releaseFromClump=none, replaceByClumps=none)

    def wrap(name, ids):
        original = getattr(C, name)

        def method(self, *args, **kw):
            gone = ids(args, kw)
            result = original(self, *args, **kw)
            _noteBodyChange(gone)
            if gone and name == 'insertAtId':
                registry.untag(wrapper.Omega(), gone)
            return result
        method.__name__ = name
        method.__wrapped__ = original
        method.__doc__ = (original.__doc__ or '') + '\n(polyellipsoid: the engine rebinds at its next step.)'
        setattr(C, name, method)
    for name, ids in watched.items():
        if hasattr(C, name):
            wrap(name, ids)
    C._polyellipsoidWatched = True


_watchBodyContainer()


def Engine(label='polyEllipsoidEngine', verletFraction=0.1, tolerance=1e-12, normalDamping=0.,
           shearDamping=0., neverErase=False, threads=0, law='CundallStrack', betan=0., betas=None,
           krot=0., ktwist=0., rollingFriction=0., sleepingPairs=True, angularContactPoint='patch'):
    """A YADE engine (a PyRunner) that computes every contact of the poly-ellipsoids in the scene.

    Contact laws, with YADE's numbers (materials: FrictMat young [Pa], poisson, frictionAngle [rad]):

    - ``law='CundallStrack'`` (default): Ip2_FrictMat_FrictMat_FrictPhys +
      Law2_ScGeom_FrictPhys_CundallStrack, linear kn, ks from the reference radii (a particle's
      volume-equivalent radius);
    - ``law='Mindlin'``: Ip2_FrictMat_FrictMat_MindlinPhys + Law2_ScGeom_MindlinPhys_Mindlin, Hertz
      normal force kno depth^1.5 and Mindlin shear stiffness kso depth^0.5, with R from the local
      curvature radii where the surfaces touch (geometric mean of each surface's two principal
      radii, taken when the contact is made; walls, boxes and facets are flat). poisson enters E* and
      G* and must be < 1. For equal semi-axes this is YADE's run of spheres.

    Angular poly-ellipsoids (``body(AngularPolyEllipsoid(...))``) take the same contacts with
    everything (angular-angular, sphere, wall, box, facet, PFacet, the engine's sheet), computed as
    polytopes (GJK/EPA minimum translation distance, the contact point at the centre of the overlap
    patch), and with smooth poly-ellipsoids (the exact minimum translation distance of the polytope and
    the smooth particle, the contact point midway between the touching points), under the
    CundallStrack law only. The engine refuses at its bind, with a ValueError naming the body, an
    angular particle under ``law='Mindlin'`` (Hertz needs the curvature a flat face has not).

    Rolling and twisting resistance (either law; YADE's Mindlin includeMoment): moments built up
    incrementally with stiffnesses ``krot``, ``ktwist``; ``rollingFriction`` caps the bending moment at
    rollingFriction * (r1 + r2) / 2 * |normal force| (r_i the reference radii; YADE's Ip2 ``eta``).
    All three 0 (the default): no moments at all, and nothing computed for them.

    :param label: YADE label of the engine; also names its state in O.tags (one per scene).
    :param verletFraction: Verlet margin of the broad phase as a fraction of the smallest particle's
        least semi-axis [-]: larger, fewer rebuilds, more candidate pairs.
    :param tolerance: narrow-phase tolerance on the penetration depth, relative to the smaller
        particle's least semi-axis [-].
    :param normalDamping: viscous normal damping as a fraction of critical [-], 0 = off.
    :param shearDamping: viscous tangential damping as a fraction of critical [-], 0 = off.
    :param neverErase: keep contacts that opened (zero force), as YADE's Law2.neverErase.
    :param threads: threads for the compiled loops (poses, pairs, sums per body), 0 = OpenMP's
        default (YADE's -j, OMP_NUM_THREADS); see setThreads.
    :param law: 'CundallStrack' or 'Mindlin'.
    :param betan: Mindlin only: normal viscous damping ratio [-] of the tangent stiffness, 0 = off
        (YADE's Ip2_FrictMat_FrictMat_MindlinPhys.betan; restitution en/es is not offered).
    :param betas: Mindlin only: shear viscous damping ratio [-]; None = betan, as YADE.
    :param krot: rolling (bending) stiffness [N m/rad], 0 = none.
    :param ktwist: twisting stiffness [N m/rad], 0 = none.
    :param rollingFriction: plastic limit of the rolling moment [-] (needs krot > 0), 0 = no limit.
    :param sleepingPairs: a pair of a poly-ellipsoid and another one or a facet, proved apart by a
        gap, is not solved again until the two bodies have moved that far (the sum of each one's
        path, rotation included; open space only, not in a periodic cell). Exact: the same contacts
        to the bit as solving every pair every step (False), at a fraction of the cost for the many
        pairs near a membrane or in a loose packing.
    :param angularContactPoint: where an angular particle's contact force acts: 'patch' (default),
        the centroid of the overlap patch (a resting face's centre; not energy-conserving: an elastic
        collision of level-2 particles keeps its kinetic energy to ~3 % whatever dt), or 'witness',
        the midpoint of the solver's witness points, where the gradient of the depth acts (the
        energy error then shrinks with dt; a face resting on a face gets one of its corners).

    Process-wide: it lowers Python's thread switch interval (sys.setswitchinterval) to 1e-5 s if it
    is longer, for the rest of the process. YADE runs its engines in a worker thread while the
    script's thread waits in O.run, and this PyRunner must take the GIL from the waiting thread,
    which by default lets go only every 5 ms: 5 ms per step for a two-particle scene, 0.05 ms at
    1e-5 s (measured). Other Python threads of the process then switch more often too.

    >>> O.engines = [ForceResetter(), Engine(), NewtonIntegrator(damping=.3, gravity=(0, 0, -9.81))]
    >>> Engine(law='Mindlin', betan=0.2, krot=1e-3, rollingFriction=0.1)
    """
    if law not in ('CundallStrack', 'Mindlin'):
        raise ValueError("law = %r must be 'CundallStrack' or 'Mindlin'" % (law,))
    params = dict(verletFraction=float(verletFraction), tolerance=float(tolerance),
                  normalDamping=float(normalDamping), shearDamping=float(shearDamping),
                  neverErase=bool(neverErase), threads=int(threads))
    # Only what differs from the default law is recorded, so a default engine's O.tags are as before.
    extra = dict(law=law, betan=float(betan), betas=float(betan if betas is None else betas), krot=float(krot),
                 ktwist=float(ktwist), rollingFriction=float(rollingFriction), sleepingPairs=bool(sleepingPairs),
                 angularContactPoint=angularContactPoint)
    defaults = dict(law='CundallStrack', betan=0., betas=0., krot=0., ktwist=0., rollingFriction=0.,
                    sleepingPairs=True, angularContactPoint='patch')
    params.update({k: v for k, v in extra.items() if v != defaults[k]})
    EngineCore(**params)  # checks every value now, with an error that names it
    sys.setswitchinterval(min(sys.getswitchinterval(), 1e-5))
    if not isinstance(label, str) or not label.isidentifier():
        raise ValueError('label = %r must be a Python identifier' % (label,))
    _engines.pop(label, None)
    _pendingParams[label] = params
    # updateGlobals off: with it (YADE's default) every call copies the locals of the innermost
    # Python frame into __main__'s globals, which the engine's command needs none of.
    return wrapper.PyRunner(command=_COMMAND % label, iterPeriod=1, initRun=True, label=label,
                            updateGlobals=False)


_pendingParams = {}


def _material(core, mats, m, bodyId, what='body'):
    if not isinstance(m, wrapper.FrictMat):
        who = what if bodyId is None else '%s %d' % (what, bodyId)
        raise ValueError('%s: material %s is not a FrictMat' % (who, type(m).__name__))
    # By value, not by id(m): a body loaded from a file hands out a new Python object for its
    # material on every access, freed at once, so an id() is reused by the next body's material,
    # whatever that is (a checkpoint of pebbles and a frictionless membrane resumed with the
    # pebbles' friction on the membrane). Equal numbers make equal contacts, so one slot serves them.
    key = (m.young, m.poisson, m.frictionAngle)
    if key not in mats:
        mats[key] = core.addMaterial(m.young, m.poisson, m.frictionAngle)
    return mats[key]


class _Handle:
    """The compiled engine bound to the current scene."""

    def __init__(self, label, params):
        self.label = label
        self.params = params
        self.core = None
        self.nBodies = -1
        self.nextIter = None
        self.token = None
        self.tokenKey = _TAG + '.' + label + '.token'
        self.shapes = None  # id -> PolyEllipsoid of the bodies bound last (None: not bound yet)
        self.seconds = 0.  # wall time of the engine's steps, exchange with YADE included [s]
        self.sub = wrapper.Subdomain()
        self.generation = self.erasedMark = self.redirected = None
        self.epoch = None  # distributed.epoch at the last bind (yade.mpy's collisions change it)
        self.mpyShapes = None  # under yade.mpy: {id: shape} of every poly-ellipsoid of the whole scene

    def _knownShapes(self, O, mp=None):
        """{id: PolyEllipsoid} for this bind: the ones bound last (less those erased since), or at a
        first bind the map the scene carries, then the bodies pe.body() made, found by identity. Under
        yade.mpy (mp): the scene's map, which names every poly-ellipsoid of all ranks (mirrors come
        and go), read once."""
        if mp is not None:
            if self.mpyShapes is None:
                made = {}
                self.mpyShapes = {}
                for i, a in registry.taggedAxes(O).items():
                    if a not in made:
                        made[a] = registry.shapeFromKey(a)
                    self.mpyShapes[i] = made[a]
            return self.mpyShapes
        gone = _erased[self.erasedMark:] if self.shapes is not None else []
        if None in gone:
            known = {}
        elif self.shapes is not None:
            known = dict(self.shapes)
            for i in gone:
                known.pop(i, None)
        else:
            axes = registry.taggedAxes(O)
            if not axes:  # a checkpoint of before the scene-wide map: its engine's own
                axes = registry.taggedAxes(O, _TAG + '.' + self.label + '.shapes')
            made = {}
            known = {}
            for i, a in axes.items():
                if a not in made:
                    made[a] = registry.shapeFromKey(a)
                known[i] = made[a]
        known.update(registry.inScene(O.bodies))
        return known

    def bind(self, only=None):
        """A new core for the bodies of O.bodies (only: those of these ids, as a checkpoint's state
        names them; the others then enter at the next step, by a refresh)."""
        O = wrapper.Omega()
        core = EngineCore(**self.params)
        mats = {}
        mp = distributed.splitMpy()
        if mp is not None:
            self._checkMpy(O)
        # mpy's master may keep clones of the workers' bodies whose states nobody updates: only its own.
        master = mp is not None and mp.rank == 0
        known = self._knownShapes(O, mp)
        shapes = {}
        # GridNodes that span PFacets are membrane nodes: they touch nothing themselves (their
        # PFacets do, as in YADE, where such nodes have mask 0 and no bound) and take the PFacets' forces.
        pfacets = [b for b in O.bodies if b is not None and isinstance(b.shape, wrapper.PFacet)
                   and (only is None or b.id in only)]
        if mp is not None and pfacets:
            raise ValueError('engine %r: body %d is a PFacet; PFacet membranes are not supported under yade.mpy'
                             % (self.label, pfacets[0].id))
        membraneNodes = {n.id for b in pfacets for n in (b.shape.node1, b.shape.node2, b.shape.node3)}
        slotOf = {}
        bodies = O.bodies
        core.reserve(len(bodies))
        # Poly-ellipsoids enter in runs, one compiled call per run (addPolyEllipsoids), so that a large
        # scene pays no Python call per body; a run ends where another kind of body comes, which keeps
        # the slots in O.bodies' order.
        run = ([], [], [], [])  # ids, shape index, material index, mass
        lib, libIndex = [], {}  # the run's distinct PolyEllipsoid objects, by identity

        def flush():
            if run[0]:
                core.addPolyEllipsoids(run[0], lib, run[1], run[2], run[3])
                for col in run:
                    del col[:]
        for b in bodies:
            if b is None:
                continue
            i = b.id
            if only is not None and i not in only or master and b.subdomain != 0:
                continue
            s = known.get(i)
            sh = b.shape
            if i in membraneNodes:
                flush()
                slotOf[i] = core.addNode(i, b.state.mass)
            elif isinstance(sh, wrapper.GridConnection):
                # A Sphere subclass in YADE, but a cylinder: not supported on its own; as an edge
                # of PFacets it is part of their swept surface already.
                continue
            elif s is not None and registry.isAngular(s):
                flush()
                core.addAngularPolyEllipsoid(i, s, _material(core, mats, b.material, i), b.state.mass)
                shapes[i] = s
            elif s is not None:
                k = libIndex.get(id(s))
                if k is None:
                    k = libIndex[id(s)] = len(lib)
                    lib.append(s)
                run[0].append(i)
                run[1].append(k)
                run[2].append(_material(core, mats, b.material, i))
                run[3].append(b.state.mass)
                shapes[i] = s
            else:
                flush()
                if isinstance(sh, wrapper.Sphere):
                    if b.isClump or b.isClumpMember or not isinstance(b.material, wrapper.FrictMat):
                        continue
                    core.addSphere(i, sh.radius, _material(core, mats, b.material, i), b.state.mass)
                elif isinstance(sh, wrapper.Box):
                    core.addBox(i, sh.extents, _material(core, mats, b.material, i))
                elif isinstance(sh, wrapper.Facet):
                    v = sh.vertices
                    core.addFacet(i, v[0], v[1], v[2], 0., _material(core, mats, b.material, i))
                elif isinstance(sh, wrapper.Wall):
                    core.addWall(i, sh.axis, sh.sense, _material(core, mats, b.material, i))
        flush()
        for b in pfacets:
            sh = b.shape
            slotOf[b.id] = core.addPFacet(b.id, slotOf[sh.node1.id], slotOf[sh.node2.id], slotOf[sh.node3.id],
                                          sh.radius, _material(core, mats, b.material, b.id, 'pfacet'))
        sheet = _sheets.get(self.label)
        if sheet is not None and sheet._inScene(O):  # after every body: its slots are the last
            sheet._attach(core, lambda m, what: _material(core, mats, m, None, what))
        self.slotOf = slotOf
        self.core = core
        self._applyMembrane()
        self.ids = core.ids()
        self.stateIds = core.stateIds()
        if mp is not None:
            core.setOwnership(mp.rank, [bodies[i].subdomain for i in self.ids])
        self.nBodies = len(bodies) if only is None else -1
        self.generation, self.erasedMark, self.redirected = _generation, len(_erased), bodies.useRedirection
        self.epoch = distributed.epoch
        # The scene's map, where a loaded scene finds its shapes: written only when it changed (under
        # yade.mpy never: it names the bodies of every rank, and a rank holds only some).
        if mp is None and (shapes != self.shapes or not O.tags.has_key(registry.SHAPES_TAG)):
            registry.tagShapes(O, shapes)
        self.shapes = shapes
        self.storeParams()
        # Marks the scene this handle serves: a reset scene lacks it, and a loaded one comes back at
        # another step than the handle expects next.
        self.token = '%016x' % random.getrandbits(64)
        O.tags[_TAG + '.' + self.label + '.token'] = self.token

    def _checkMpy(self, O):
        """What the engine cannot do under yade.mpy, refused with a ValueError that names it."""
        if O.periodic:
            raise ValueError('engine %r: a periodic scene is not supported under yade.mpy' % self.label)
        if self.label in _sheets and _sheets[self.label]._inScene(O):
            raise ValueError("engine %r: the engine's own membrane is not supported under yade.mpy" % self.label)
        if O.tags.has_key(_TAG + '.' + self.label + '.membrane'):
            raise ValueError('engine %r: a membrane pressure (PFacets) is not supported under yade.mpy' % self.label)

    def storeParams(self):
        """Writes the engine's parameters into O.tags, where a loaded checkpoint finds them."""
        wrapper.Omega().tags[_TAG + '.' + self.label + '.params'] = json.dumps(self.params)

    def _applyMembrane(self):
        """Hands the membrane pressure of O.tags (set by setMembranePressure) to the bound core."""
        O = wrapper.Omega()
        key = _TAG + '.' + self.label + '.membrane'
        if not O.tags.has_key(key):
            return
        try:
            m = json.loads(O.tags[key])
            ids, p, point, direction = m['ids'], float(m['pressure']), m['axisPoint'], m['axisDirection']
        except (ValueError, KeyError, TypeError):
            raise ValueError('engine %r: the membrane pressure in O.tags is corrupt' % self.label)
        missing = [i for i in ids if i not in self.slotOf]
        if missing:
            raise ValueError('membrane pressure: bodies %s are not PFacets of the scene' % missing[:5])
        self.core.setMembranePressure([self.slotOf[i] for i in ids], p, Vector3(*point), Vector3(*direction))

    def refresh(self, refreshFriction=False):
        """Binds a new core to O.bodies as they are now and hands it every contact of the old core
        whose two bodies are still there (by YADE id; those erased since the last bind are not),
        with all its state, the counters too; refreshFriction: the contacts' tan(phi) from the
        materials as they are now (FrictPhys and MindlinPhys)."""
        old = self.core
        if old is None:
            self.bind()
            return
        gone = _erased[self.erasedMark:]
        gone = list(old.ids()) if None in gone else gone
        saved = dict(self.__dict__)
        self.bind()
        try:
            self.core.adoptContacts(old, bool(refreshFriction), gone)
        except Exception:
            self.__dict__.update(saved)  # the old core goes on, untouched
            wrapper.Omega().tags[_TAG + '.' + self.label + '.token'] = self.token
            raise

    def step(self):
        O = _O
        bodies = O.bodies
        # O(1): len grows with every append; the watched methods count erasures and the rest; YADE's
        # useRedirection turns true at a scene's first erasure, whoever made it.
        # yade.mpy's collisions send and take mirrors in C++, unseen by the watched methods: its
        # wrapped collide, split and merge change distributed.epoch.
        if self.core is None or len(bodies) != self.nBodies or _generation != self.generation \
                or bodies.useRedirection != self.redirected or distributed.epoch != self.epoch:
            self.refresh()
        t0 = time.perf_counter()
        states = self.sub.getStateValuesFromIds(self.stateIds)
        self.nextIter = O.iter + 1
        if O.periodic:
            c = O.cell
            self.core.step(states, O.dt, O.forces, c.hSize, c.velGrad, c.prevHSize)
        else:
            self.core.step(states, O.dt, O.forces, None, None, None)
        del states  # freeing its 13 floats a body is part of the exchange: timed with it
        self.seconds += time.perf_counter() - t0


def _positionsOf(ids):
    """Positions [m] of the O.bodies ids (an n x 3 numpy array) in one bulk read, not n body look-ups."""
    import numpy as np
    states = wrapper.Subdomain().getStateValuesFromIds(list(ids))
    return np.array(states, dtype=float).reshape(-1, 13)[:, :3]


def _stale(h):
    if h.core is None:
        return False
    O = _O
    # One look-up, never `in O.tags.keys()`: keys() copies every tag, a checkpoint's engine state of
    # megabytes included, and this runs every step.
    try:
        if O.tags[h.tokenKey] != h.token:
            return True
    except KeyError:
        return True
    # The engine ran at step nextIter - 1: later engines of that same step (O.iter still
    # nextIter - 1) and the next step are this scene; any other step means a loaded checkpoint.
    return h.nextIter is not None and O.iter not in (h.nextIter - 1, h.nextIter)


def _step(label):
    h = _engines.get(label)
    if h is None or _stale(h):
        h = _restore(label)
        _engines[label] = h
        _setCommands(_FAST_COMMAND, label)
    h.step()


builtins.__polyellipsoid_step__ = _step


def _setCommands(form, label=None):
    """Gives the engines' PyRunners in O.engines (all, or the one of that label) the command of
    that form (_COMMAND or _FAST_COMMAND)."""
    for e in _O.engines:
        if isinstance(e, wrapper.PyRunner) and e.label in _engines and (label is None or e.label == label):
            for f in (_COMMAND, _FAST_COMMAND):
                if e.command == f % e.label:
                    e.command = form % e.label


def _restore(label):
    """The handle for a PyRunner met for the first time in this process: freshly made, or found in a
    scene loaded from a checkpoint."""
    O = wrapper.Omega()
    tagParams, tagState = _TAG + '.' + label + '.params', _TAG + '.' + label + '.state'
    fresh = label in _pendingParams
    if fresh:
        params = _pendingParams.pop(label)
    elif O.tags.has_key(tagParams):
        try:
            params = json.loads(O.tags[tagParams])
        except ValueError:
            raise ValueError('engine %r: its parameters in O.tags are corrupt' % label)
    else:
        raise ValueError('engine %r: no parameters found; make it with polyellipsoid.Engine()' % label)
    h = _Handle(label, params)
    sheetKey = _TAG + '.' + label + '.sheet'
    if not fresh and O.tags.has_key(sheetKey):
        # before the bind: the sheet takes the last slots, as it did when the state was saved
        from . import membrane
        membrane._restoreSheet(label, O.tags[sheetKey])
    if not fresh and O.iter > 0:
        if distributed.splitMpy() is not None:
            raise ValueError('engine %r: this process joined a scene split by yade.mpy at step %d without the '
                             "engine's contacts (a worker spawned after the engine ran): start every rank with "
                             'mpiexec, or make the first step inside mp.mpirun' % (label, O.iter))
        if not O.tags.has_key(tagState):
            raise ValueError('engine %r: the scene is at step %d but holds no engine state; save '
                             'checkpoints with polyellipsoid.save(path), not O.save' % (label, O.iter))
        text = O.tags[tagState]
        head, _, body = text.partition('\n')
        if not head.startswith('iter '):
            raise ValueError('engine %r: engine state in O.tags is corrupt (no iteration header)' % label)
        try:
            it = int(head[5:])
        except ValueError:
            raise ValueError('engine %r: engine state in O.tags is corrupt (iteration %r)' % (label, head[5:]))
        if it != O.iter:
            raise ValueError('engine %r: engine state is from step %d but the scene is at step %d; save '
                             'checkpoints with polyellipsoid.save(path), not O.save' % (label, it, O.iter))
        if not (O.tags.has_key(registry.SHAPES_TAG) or O.tags.has_key(_TAG + '.' + label + '.shapes')):
            raise ValueError('engine %r: the checkpoint holds no poly-ellipsoid shapes' % label)
        # Bound to the bodies the state names: bodies appended after the load join at the first step.
        h.bind(only=_stateIds(body))
        h.core.stateFromText(body)
    return h


def _stateIds(text):
    """The YADE ids of the bodies an engine state (stateToText) was saved with; None if it names
    none (stateFromText then says what is wrong)."""
    rows = text.split('\n')
    try:
        at = next(k for k in range(min(5, len(rows))) if rows[k].startswith('bodies '))
        n = int(rows[at].split()[1])
        return {int(r.split()[0]) for r in rows[at + 1:at + 1 + n]}
    except (StopIteration, ValueError, IndexError):
        return None


def save(path):
    """Save the scene with the state of every poly-ellipsoid engine in it (O.tags), then O.save(path).

    A run loaded from it with O.load continues as if it had never stopped; an engine's sheet
    membrane (membrane.elasticMembrane) is saved with it and comes back at the engine's first step
    after the load, or at once with membrane.sheetOf().

    >>> save('/tmp/checkpoint.yade.gz')
    """
    O = wrapper.Omega()
    for label, h in _engines.items():
        if h.core is None or _stale(h):
            continue
        sheetKey = _TAG + '.' + label + '.sheet'
        if label in _sheets and _sheets[label]._inScene(O):
            O.tags[sheetKey] = _sheets[label]._stateText()
        elif O.tags.has_key(sheetKey):
            del O.tags[sheetKey]
        O.tags[_TAG + '.' + label + '.state'] = 'iter %d\n' % O.iter + h.core.stateToText()
        # The shapes of the bodies the engine holds (the scene's map may name bodies erased since).
        registry.tagShapes(O, h.shapes)
    _setCommands(_COMMAND)  # the file's engines import the package themselves
    try:
        O.save(path)
    finally:
        _setCommands(_FAST_COMMAND)


def setMembranePressure(pfacetIds, pressure, axisPoint=(0, 0, 0), axisDirection=(0, 0, 1),
                        label='polyEllipsoidEngine'):
    """A confining pressure on a PFacet membrane, applied every step by the engine in compiled code:
    on each PFacet, pressure times its current area along its inward normal, a third on each of its
    GridNodes. Inward is fixed at the next step as the side facing the axis through ``axisPoint``
    along ``axisDirection``; from then on each facet's own normal is followed as the membrane
    deforms. Calling it again replaces the pressure (and the facets); it is stored in the scene
    (O.tags), so checkpoints saved with polyellipsoid.save keep it.

    :param pfacetIds: O.bodies ids of PFacets.
    :param pressure: [Pa], positive pushes inward.
    :param axisPoint: a point on the membrane's axis [m].
    :param axisDirection: the axis direction (any length) [-].

    >>> setMembranePressure(membrane.pfacets, 100e3, axisPoint=(0, 0, 0), axisDirection=(0, 0, 1))
    """
    O = wrapper.Omega()
    ids = [int(i) for i in pfacetIds]
    p = float(pressure)
    if not math.isfinite(p):
        raise ValueError('setMembranePressure: pressure = %r must be finite' % (pressure,))
    point = [float(x) for x in axisPoint]
    direction = [float(x) for x in axisDirection]
    if len(point) != 3 or len(direction) != 3 or not all(map(math.isfinite, point + direction)) \
            or math.sqrt(sum(x * x for x in direction)) == 0:
        raise ValueError('setMembranePressure: axisPoint = %r and axisDirection = %r must be finite 3-vectors, '
                         'the direction non-zero' % (axisPoint, axisDirection))
    for i in ids:
        if not 0 <= i < len(O.bodies) or O.bodies[i] is None or not isinstance(O.bodies[i].shape, wrapper.PFacet):
            raise ValueError('setMembranePressure: body %d is not a PFacet of O.bodies' % i)
    O.tags[_TAG + '.' + label + '.membrane'] = json.dumps(
        dict(ids=ids, pressure=p, axisPoint=point, axisDirection=direction))
    h = _engines.get(label)
    if h is not None and h.core is not None and not _stale(h):
        h._applyMembrane()


def sceneShapes():
    """{id: PolyEllipsoid or AngularPolyEllipsoid} of every poly-ellipsoid in O.bodies, including those
    loaded from a checkpoint (which the engine knows, the body registry not)."""
    O = wrapper.Omega()
    n = len(O.bodies)
    out = {i: registry.shapeFromKey(a) for i, a in registry.taggedAxes(O).items() if i < n and O.bodies[i] is not None}
    for h in _engines.values():
        if h.core is not None and not _stale(h):
            out.update({i: s for i, s in h.shapes.items() if i < n and O.bodies[i] is not None})
    out.update(registry.inScene(O.bodies))
    return out


def handle(label='polyEllipsoidEngine'):
    """The bound engine of that label (binding it now if it has not run yet)."""
    h = _engines.get(label)
    if h is None or _stale(h):
        h = _restore(label)
        _engines[label] = h
    if h.core is None:
        h.bind()
    return h


def refresh(label='polyEllipsoidEngine', refreshFriction=False):
    """Rebind the engine to O.bodies now, keeping its contacts: every contact between two bodies that
    are still in the scene (matched by YADE id) carries on with all of its state. The engine does this
    by itself at its next step after bodies are appended, or erased/inserted/cleared/clumped through
    O.bodies' methods; call it after changes it cannot see: a body's shape, material or mask changed
    in place, or bodies erased by a YADE C++ engine (DomainLimiter) once the scene had an erasure.
    With ``refreshFriction`` the contacts' friction is made again from their bodies' materials,
    tan(phi) = tan(min(phi1, phi2)) [-] (under both laws; nothing else of a contact changes, as YADE
    keeps live interactions' stiffnesses when a material changes): what triaxial.setFriction does.

    :param label: the engine's label (ValueError naming it if there is no such engine).
    :param refreshFriction: take the materials' frictionAngle [rad] into the live contacts.

    >>> O.bodies[5].material = O.materials['rough']   # unseen by the engine
    >>> refresh(refreshFriction=True)
    """
    handle(label).refresh(bool(refreshFriction))


def counters(label='polyEllipsoidEngine', reduce=True):
    """The engine's counters: steps, pairsTested, pairsAsleep (of those, pairs not solved: asleep, see
    Engine's sleepingPairs), contacts, newContacts, nonConverged,
    broadPhaseRebuilds, candidatePairs, stepSeconds (the engine's wall time), computeSeconds (its
    compiled work), bridgeSeconds (the rest: the exchange of states and forces with YADE), and the
    compiled work's phases: posesSeconds (states checked, poses, bounding boxes), broadPhaseSeconds
    (broad phase and pair list), pairsSeconds (contact geometry and laws, the parallel loop),
    sumsSeconds (forces summed per body). Times are wall-clock seconds. All of them count from the
    engine's first step in this process (a run resumed from a checkpoint: from the load), and run on
    through rebinds (bodies added or erased, refresh, triaxial.setFriction): the compiled core
    hands them on.

    Under yade.mpy (collective: every rank calls it) the counts are summed over the ranks and the
    times are the slowest rank's; ``contacts`` counts each contact once, and ``crossRankPairs``,
    ``crossRankContacts`` are the pairs and contacts between two workers' bodies (each computed on
    both ranks: the decomposition's redundant work), ``ranks`` the number of processes. With
    ``reduce=False``: this rank's own counters (not collective; cross-rank pairs not halved).

    >>> counters()['nonConverged']
    0
    """
    h = handle(label)
    c = h.core.counters()
    # Everything but the compiled work is exchange with YADE: the bulk read of states in Python,
    # parsing them, and the addF/addT calls.
    c['stepSeconds'] = h.seconds
    c['bridgeSeconds'] = max(0., h.seconds - c['computeSeconds'])
    if distributed.splitMpy() is None or not reduce:
        return c
    own = h.core.ownershipCounts()
    c['contacts'] = own['contacts']
    c['crossRankPairs'] = own['crossRankPairs']
    c['crossRankContacts'] = own['crossRankContacts']
    times = [k for k in c if k.endswith('Seconds')]
    out = {k: distributed.allreduce(v, 'max' if k in times else 'sum') for k, v in sorted(c.items())}
    # Each counted once, on one rank, except these: computed on both of their ranks.
    out['crossRankPairs'] //= 2
    out['crossRankContacts'] //= 2
    out['ranks'] = distributed.allreduce(1)
    return out


def setThreads(threads, label='polyEllipsoidEngine'):
    """Threads of the engine's compiled work from the next step on (0 = OpenMP's default, i.e.
    YADE's -j or OMP_NUM_THREADS). Each pair is computed on its own and the forces are summed in pair
    order, so every thread count gives the same bits. The engine's worker threads wait for the next
    step spinning (yielding to any other runnable thread) for 50 ms, then sleep. Kept in the engine's
    parameters (and in checkpoints).

    :param threads: number of threads [-], >= 0.
    :param label: the engine's label.

    >>> setThreads(2)
    >>> counters()['pairsSeconds']   # the parallel loop's wall time [s]
    """
    if int(threads) != threads:
        raise ValueError('setThreads: threads = %r must be an integer >= 0' % (threads,))
    h = handle(label)
    h.core.setThreads(int(threads))  # refuses a negative count, naming it
    h.params['threads'] = int(threads)
    h.storeParams()


def criticalTimeStep():
    """A stable time step for the poly-ellipsoids in the scene [s].

    For each particle, 1/omega of its stiffest single-contact oscillation: translation sqrt(m / kn)
    and rotation sqrt(I_min / (kn L^2)), with kn = young * r (r the volume-equivalent radius, as
    Ip2_FrictMat_FrictMat_FrictPhys gives two equal particles) and L the particle's largest reach
    from its centroid. That is half the single-contact stability limit 2/omega, the margin a few
    simultaneous contacts need; scripts usually take a further factor, as the YADE habit
    ``O.dt = .5 * PWaveTimeStep()``.

    Under yade.mpy after the split: collective, the smallest over every rank's own particles.

    >>> O.dt = 0.5 * criticalTimeStep()
    """
    O = wrapper.Omega()
    dt = math.inf
    mp = distributed.splitMpy()
    found = registry.inScene(O.bodies) if mp is None else \
        {i: s for i, s in sceneShapes().items() if O.bodies[i].subdomain == mp.rank}
    for bid, s in found.items():
        b = O.bodies[bid]
        kn = b.material.young * s.equivalentRadius
        L = s.maxSemiAxis + s.centroid.norm()
        m = b.state.mass
        Imin = min(b.state.inertia)
        dt = min(dt, math.sqrt(m / kn), math.sqrt(Imin / (kn * L * L)))
    if mp is not None:
        dt = distributed.allreduce(dt, 'min')
    if math.isinf(dt):
        raise ValueError('criticalTimeStep: no poly-ellipsoid in O.bodies')
    return dt


def getStress(volume=0, label='polyEllipsoidEngine'):
    """Love-Weber stress tensor of the poly-ellipsoids' contacts [Pa], as YADE's utils.getStress:
    sigma = (1/V) sum over the contacts of f (x) l, compression negative, a Matrix3. Each contact
    counts on each poly-ellipsoid side, l from that particle's centroid to the contact point, f the
    force on it; a contact with a wall, box, facet or sphere counts its particle's side only. For a
    packing of spheres this is YADE's number (sum f (x) l over centroid-to-centroid branches).

    :param volume: the volume it is averaged over [m^3]; 0 = O.cell.volume, which only a periodic
        scene has (YADE would take utils.aabbDim() of the spheres otherwise: give the sample's
        volume instead, the proxy spheres' box is not the sample's).

    >>> s = getStress()                    # periodic: over the cell
    >>> s = getStress(0.1 * 0.1 * 0.2)     # a sample in a box
    >>> p = -s.trace() / 3                 # mean stress, compression positive [Pa]

    Under yade.mpy: collective (every rank calls it), the sum of the ranks' parts, each particle's
    side of a contact on the particle's own rank.
    """
    O = wrapper.Omega()
    volume = float(volume)
    if volume == 0:
        if not O.periodic:
            raise ValueError('getStress: give the volume [m^3] of a non-periodic sample')
        volume = O.cell.volume
    s = handle(label).core.stress(volume)
    if distributed.splitMpy() is None:
        return s
    return Matrix3(*[distributed.allreduce(s[i, j]) for i in range(3) for j in range(3)])


def fabricTensor(label='polyEllipsoidEngine'):
    """(F, n): the fabric tensor F_ij = (1/n) sum over the n real contacts between two
    poly-ellipsoids of n_i n_j (Satake 1982; YADE's utils.fabricTensor, which counts every
    interaction, walls included: here contacts with walls, boxes, facets and spheres are left out),
    n the unit contact normal. F is a symmetric Matrix3 of trace 1 [-]; zero, and n = 0, without
    contacts.

    Under yade.mpy: collective, over every rank's contacts, each counted once.

    >>> F, n = fabricTensor()
    >>> anisotropy = F[1, 1] - 0.5 * (F[0, 0] + F[2, 2])   # y against the lateral axes [-]
    """
    F, n = handle(label).core.fabric()
    if distributed.splitMpy() is None:
        return F, n
    # Each rank's mean over its counted contacts, weighted back to a sum (rounding of a few ulp).
    total = distributed.allreduce(n)
    sums = [distributed.allreduce(F[i, j] * n) for i in range(3) for j in range(3)]
    return (Matrix3(*[x / total for x in sums]) if total else Matrix3.Zero), total


def avgNumInteractions(skipFree=False, withBoundaries=False, label='polyEllipsoidEngine'):
    """Coordination number of the poly-ellipsoids [-], YADE's utils.avgNumInteractions over them:
    Z = 2 C / N, C the real contacts between two poly-ellipsoids, N the poly-ellipsoids in the
    engine. With ``skipFree``, Thornton's (2000) mechanical coordination number
    (2 C - N1) / (N - N0 - N1), N0 and N1 the particles with no and with exactly one contact (as
    YADE's skipFree). With ``withBoundaries`` a particle's contacts with walls, boxes, facets and
    spheres count too (each once, for the particle: (2 C + C_b) / N). nan without particles (or,
    skipFree, without particles of two or more contacts).

    YADE's own avgNumInteractions() without skipFree divides 2 O.interactions.countReal() by
    len(O.bodies), boundaries included; its skipFree counts interactions per body from
    O.interactions. Neither sees these contacts, which live in the engine.

    Under yade.mpy: collective, over every rank's own particles.

    >>> Z = avgNumInteractions()
    >>> Zm = avgNumInteractions(skipFree=True)
    """
    core = handle(label).core
    if distributed.splitMpy() is None:
        return core.coordinationNumber(bool(withBoundaries), bool(skipFree))
    total, N, N0, N1 = (distributed.allreduce(x) for x in core.coordinationCounts(bool(withBoundaries)))
    if not skipFree:
        return total / N if N > 0 else math.nan
    free = N - N0 - N1
    return (total - N1) / free if free > 0 else math.nan


def unbalancedForce(useMaxForce=False, label='polyEllipsoidEngine'):
    """YADE's utils.unbalancedForce for the poly-ellipsoids [-]: the mean (``useMaxForce``: the
    largest) magnitude of the resultant force on the dynamic poly-ellipsoids, over the mean
    magnitude of the contact forces (normal + shear) of the engine's real contacts, those with walls,
    boxes, facets and spheres included. As in YADE, a body's resultant is O.forces.f(id) plus its
    mass times the gravity of the first NewtonIntegrator in O.engines (O.forces holds no gravity:
    a sphere resting on a wall gives 1e-13 in YADE, not 1), and bodies that are not dynamic are
    left out. A scene of spheres (six equal semi-axes) gives YADE's own number for the same run of
    YADE spheres (tests/python/test_readouts.py); nan without dynamic poly-ellipsoids or contacts.

    Call it between steps (after O.step() or O.run(n, True)), when O.forces holds the last step's
    forces.

    :param useMaxForce: the largest resultant instead of the mean.

    Under yade.mpy: collective, over every rank's own particles and contacts, each once.

    >>> unbalancedForce() < 0.01        # settled
    >>> unbalancedForce(useMaxForce=True)
    """
    O = wrapper.Omega()
    h = handle(label)
    gravity = next((e.gravity for e in O.engines if isinstance(e, wrapper.NewtonIntegrator)), Vector3(0, 0, 0))
    mp = distributed.splitMpy()
    if mp is None:
        ids = [i for i in sorted(h.shapes) if O.bodies[i].dynamic]
        return h.core.unbalancedForce(O.forces, ids, Vector3(gravity), bool(useMaxForce))
    # A rank's own bodies only: a mirror's O.forces here are not its forces.
    ids = [i for i in sorted(h.shapes) if O.bodies[i].dynamic and O.bodies[i].subdomain == mp.rank]
    sumF, maxF, nF, sumC, nC = h.core.unbalancedSums(O.forces, ids, Vector3(gravity))
    sumF, nF, sumC, nC = (distributed.allreduce(x) for x in (sumF, nF, sumC, nC))
    maxF = distributed.allreduce(maxF, 'max')
    if nF == 0 or nC == 0 or sumC == 0:
        return math.nan
    return (maxF if useMaxForce else sumF / nF) / (sumC / nC)


CONTACT_COLUMNS = ('id1', 'id2', 'contactPoint', 'normal', 'penetrationDepth', 'normalForce', 'shearForce',
                   'force', 'centroidVector')


def contacts(label='polyEllipsoidEngine'):
    """The engine's real contacts (YADE's real interactions: touching, or kept by neverErase) as a
    dict of numpy arrays, one row per contact, in the engine's pair order, made in compiled code:

    - ``id1``, ``id2``: O.bodies ids (int64, n); a boundary (wall, box, facet, sphere, PFacet) is
      id1, as in YADE's Ig2 functors;
    - ``contactPoint`` [m], ``normal`` (unit, from 1 to 2) [-] (n x 3 float64);
    - ``penetrationDepth`` [m] (n), positive in contact;
    - ``normalForce``, ``shearForce``: the law's forces on body 2 [N] (n x 3), as YADE's
      FrictPhys.normalForce and shearForce;
    - ``force``: the force on body 2 [N] (n x 3), normal + shear (plus viscous damping if any);
      body 1 gets its opposite;
    - ``centroidVector``: body 2's centroid minus body 1's [m] (n x 3); in a periodic cell, of the
      image of body 2 that touches body 1.

    The keys are CONTACT_COLUMNS. The arrays are the caller's (a copy of this step's state).
    Under yade.mpy: collective, every rank's contacts (each once), in the serial run's order.

    >>> c = contacts()
    >>> fn = norms(c['normalForce'])   # [N]
    >>> c['id1'][fn > 0]
    """
    c = handle(label).core.contacts()
    if distributed.splitMpy() is None:
        return c
    import numpy as np
    parts = distributed.allgather(c)
    out = {k: np.concatenate([p[k] for p in parts]) for k in CONTACT_COLUMNS}
    # The serial run's pair order: by the lower id, then the higher (a rank's ids are in scene order).
    lo, hi = np.minimum(out['id1'], out['id2']), np.maximum(out['id1'], out['id2'])
    order = np.lexsort((hi, lo))
    return {k: v[order] for k, v in out.items()}


def norms(vectors):
    """Row magnitudes of an n x 3 array (e.g. a column of ``contacts()``) as a numpy array [the rows'
    unit], summed as YADE's Vector3.norm() sums, sqrt(x^2 + (y^2 + z^2)), so that they are the bits a
    loop over Vector3s gives (numpy.linalg.norm sums in another order: 3 % of them differ in the
    last bit, enough to move a controller that sums them).

    >>> fn = norms(contacts()['normalForce'])   # [N]
    """
    import numpy as np
    v = np.asarray(vectors, dtype=float).reshape(-1, 3)
    return np.sqrt(v[:, 0] * v[:, 0] + (v[:, 1] * v[:, 1] + v[:, 2] * v[:, 2]))
