"""Poly-ellipsoid scenes under YADE's MPI module, yade.mpy (domain decomposition over processes).

A user's script needs nothing beyond what mpy itself asks: each body's ``subdomain`` (rank >= 1 for
the particles; rank 0, mpy's master, keeps the walls and facets) and ``mp.mpirun(nSteps)``. What
this module does, for every scene of the process, from the moment yade.mpy is imported (before or
after this package):

- at mpy's first split (``mpy.splitScene``, on every rank, before rank 0 sends its scene to the
  others): the scene's map of poly-ellipsoid shapes is written to O.tags, so that the workers, whose
  bodies are new Python objects, find them by id; each poly-ellipsoid gets a bound (YADE's collider
  must see where it is: mpy sends a rank the bodies whose bounds meet its subdomain's box) and the
  groupMask ``PARTICLE_MASK | SHARED_MASK``; an InsertionSortCollider is put after ForceResetter if
  O.engines has none (mpy needs one), its Bo1_Sphere_Aabb enlarged so that the proxy sphere's box
  covers the particle in any orientation (``aabbEnlargeFactor`` = the largest reach from the
  centroid over the equivalent radius), and ``PARTICLE_MASK`` is added to its
  avoidSelfInteractionMask; a negative collider.verletDist (YADE's default, relative to the
  smallest sphere) is made absolute, relative to the smallest proxy or YADE sphere, as YADE would;
- before each of mpy's collisions (``mpy.parallelCollide``): mpy's Subdomain bodies take
  ``SHARED_MASK`` too. So YADE's collider pairs a particle with the subdomains (what mpy's
  intersections are made of) but never with another particle (same mask, in
  avoidSelfInteractionMask) nor with a wall or sphere (no common bit): YADE makes no contact for a
  poly-ellipsoid;
- after each collision, split and merge, ``epoch`` changes: the engine rebinds at its next step to
  the bodies the rank holds now (its own and the mirrors mpy sent it), keeping every contact between
  bodies that stay (O(1) per step to check).

The engine (engine.py) then follows the pairs with a body of its rank's, writes forces to its own
bodies and, on a worker, to rank 0's (mpy's isendRecvForces sends those to the master), and computes
a pair across two workers on both, identically from the same states, so no contact state travels:
a run gives the serial run's bits (tests/python/test_mpy.py). Read-outs (getStress, fabricTensor,
avgNumInteractions, unbalancedForce, contacts, counters) are then collective: every rank must call
them, and each returns the whole scene's value, every cross-rank pair counted once.

Refused under mpy, with a ValueError: a dynamic poly-ellipsoid on rank 0 (mpy sends the master's
states to no worker unless mpy.MASTER_UPDATE_STATES), a periodic cell, PFacet membranes and the
engine's own sheet, and another body whose groupMask uses one of the two bits.
"""
import sys

from ._yade import wrapper

# On poly-ellipsoids only, and in the collider's avoidSelfInteractionMask: no particle-particle pair.
PARTICLE_MASK = 1 << 28
# On poly-ellipsoids and mpy's Subdomain bodies: the collider pairs them, which is how mpy finds the
# bodies a subdomain must mirror.
SHARED_MASK = 1 << 29

# Changes at each of mpy's collisions, splits and merges (the engine compares it at every step).
epoch = 0


def splitMpy():
    """yade.mpy when the current scene is split by it over two or more processes, else None.

    >>> mp = splitMpy()
    >>> rank = mp.rank if mp else 0
    """
    mp = sys.modules.get('yade.mpy')
    if mp is None or not getattr(mp.O, 'splitted', False) or not (mp.numThreads or 0) > 1:
        return None
    return mp


def allreduce(value, op='sum'):
    """The sum (op='sum'), largest ('max') or smallest ('min') of value over mpy's ranks (a number,
    or a numpy array element-wise); the value itself when the scene is not split. Collective: every
    rank must call it.

    >>> n = allreduce(len(localIds))
    """
    mp = splitMpy()
    if mp is None:
        return value
    ops = dict(sum=mp.MPI.SUM, max=mp.MPI.MAX, min=mp.MPI.MIN)
    if op not in ops:
        raise ValueError("allreduce: op = %r must be 'sum', 'max' or 'min'" % (op,))
    return mp.comm.allreduce(value, op=ops[op])


def allgather(value):
    """[value of rank 0, of rank 1, ...] over mpy's ranks ([value] when the scene is not split).
    Collective.

    >>> parts = allgather(contactsOfThisRank)
    """
    mp = splitMpy()
    return [value] if mp is None else mp.comm.allgather(value)


def _collider(O):
    return next((e for e in O.engines if isinstance(e, wrapper.InsertionSortCollider)), None)


def _reach(shape):
    """The farthest a point of the particle is from its centroid [m], in any orientation."""
    return shape.maxSemiAxis + shape.centroid.norm()


def prepare(mp):
    """What mpy's first split needs of a poly-ellipsoid scene (the module's text): the shapes' map in
    O.tags, bounds and masks of the particles, a collider whose proxy-sphere boxes cover them. Runs
    on every rank before mpy.splitScene (rank 0's scene is the one mpy then sends). Nothing is done
    for a scene without poly-ellipsoids. ValueError for what mpy cannot run (the module's text).

    >>> prepare(sys.modules['yade.mpy'])   # called by the wrapped mpy.splitScene
    """
    from . import engine, registry
    O = wrapper.Omega()
    shapes = engine.sceneShapes()
    if not shapes:
        return
    if O.periodic:
        raise ValueError('yade.mpy: a periodic scene of poly-ellipsoids is not supported (O.periodic is True)')
    both = PARTICLE_MASK | SHARED_MASK
    for b in O.bodies:
        if b is None or b.id in shapes:
            continue
        if b.groupMask & both:
            raise ValueError('yade.mpy: body %d has groupMask %d, which uses bit %d or %d that polyellipsoid '
                             'reserves for poly-ellipsoids and subdomains' % (b.id, b.groupMask, PARTICLE_MASK,
                                                                               SHARED_MASK))
        if isinstance(b.shape, wrapper.PFacet):
            raise ValueError('yade.mpy: body %d is a PFacet; PFacet membranes are not supported under mpy' % b.id)
    if engine._sheets:
        raise ValueError("yade.mpy: the engine's own membrane (membrane.elasticMembrane) is not supported under mpy")
    for i in sorted(shapes):
        b = O.bodies[i]
        if b.subdomain == 0 and b.dynamic and not mp.MASTER_UPDATE_STATES:
            raise ValueError('yade.mpy: poly-ellipsoid %d is dynamic and on subdomain 0 (the master), whose '
                             'states mpy sends to no worker (mpy.MASTER_UPDATE_STATES is False): give it a '
                             'subdomain >= 1' % i)
    # Checked first: a refused scene is left as it was.
    enlarge = 1.
    for i, s in shapes.items():
        b = O.bodies[i]
        b.groupMask = both
        b.bounded = True
        enlarge = max(enlarge, _reach(s) / b.shape.radius)
    registry.tagShapes(O, shapes)
    collider = _collider(O)
    if collider is None:
        collider = wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb(),
                                                  wrapper.Bo1_Box_Aabb(), wrapper.Bo1_Facet_Aabb()])
        engines = list(O.engines)
        at = max([k + 1 for k, e in enumerate(engines) if isinstance(e, wrapper.ForceResetter)] or [0])
        O.engines = engines[:at] + [collider] + engines[at:]
    functors = list(collider.boundDispatcher.functors)
    sphere = next((f for f in functors if isinstance(f, wrapper.Bo1_Sphere_Aabb)), None)
    if sphere is None:
        sphere = wrapper.Bo1_Sphere_Aabb()
        collider.boundDispatcher.functors = functors + [sphere]
    # A margin of rounding: the box must contain the particle, not end on it.
    sphere.aabbEnlargeFactor = max(sphere.aabbEnlargeFactor, enlarge * (1 + 1e-12))
    collider.avoidSelfInteractionMask |= PARTICLE_MASK
    if collider.verletDist < 0:
        # YADE makes a negative verletDist relative to the smallest sphere when the collider first runs,
        # but mpy hands it to the bound dispatcher before (a negative sweep: bounds shrunk, a collision
        # every step), and the master, which keeps no particle, finds no sphere (a sweep of 0).
        radii = [b.shape.radius for b in O.bodies if b is not None and isinstance(b.shape, wrapper.Sphere)]
        collider.verletDist = -collider.verletDist * min(radii)


def _beforeCollide(mp):
    """Every rank, before each of mpy's collisions: the Subdomain bodies take SHARED_MASK, mpy's
    ``collider`` is the scene's InsertionSortCollider (a worker's scene is rank 0's copy, new objects),
    and its avoidSelfInteractionMask has PARTICLE_MASK."""
    from . import engine, registry
    O = wrapper.Omega()
    if not O.tags.has_key(registry.SHAPES_TAG):
        return
    # A worker's scene is rank 0's copy now, whose tags name rank 0's engine: an engine that stepped
    # before the split (every rank under mpiexec ran the same steps, to the same bits) goes on with its
    # own contacts, its mark put back; a rebind then drops the bodies mpy erases.
    for h in engine._engines.values():
        if h.core is not None and h.nextIter is not None and O.iter in (h.nextIter - 1, h.nextIter):
            O.tags[h.tokenKey] = h.token
    collider = _collider(O)
    if collider is not None:
        mp.collider = collider
        collider.avoidSelfInteractionMask |= PARTICLE_MASK
    for i in mp.O.subD.subdomains:
        b = O.bodies[i]
        if b is not None:
            b.groupMask |= SHARED_MASK


def _keepReturned(engine, mark):
    """Bodies mpy erased and received again in one collision are the same bodies (at the first split it
    erases every other rank's body, then receives the mirrors back): not erased for the engine, so
    that their pairs keep their history (an engine that stepped before the split goes on exactly)."""
    O = wrapper.Omega()
    n = len(O.bodies)
    gone = engine._erased[mark:]
    back = {i for i in gone if i is not None and 0 <= i < n and O.bodies[i] is not None}
    if back:
        engine._erased[mark:] = [i for i in gone if i not in back]


def _bump():
    global epoch
    epoch += 1


def _patch(mp):
    """Wraps mpy's splitScene, parallelCollide and mergeScene (each calls mpy's own, unchanged)."""
    if getattr(mp, '_polyellipsoidPatched', False):
        return
    split, collide, merge = mp.splitScene, mp.parallelCollide, mp.mergeScene

    def splitScene():
        if not mp.O.splittedOnce:
            prepare(mp)
        try:
            return split()
        finally:
            _bump()

    def parallelCollide():
        from . import engine
        _beforeCollide(mp)
        mark = len(engine._erased)
        try:
            return collide()
        finally:
            _keepReturned(engine, mark)
            _bump()

    def mergeScene():
        try:
            return merge()
        finally:
            _bump()
    for f, original in ((splitScene, split), (parallelCollide, collide), (mergeScene, merge)):
        f.__wrapped__ = original
        f.__doc__ = (original.__doc__ or '') + '\n(polyellipsoid: wrapped, see polyellipsoid.distributed.)'
    mp.splitScene, mp.parallelCollide, mp.mergeScene = splitScene, parallelCollide, mergeScene
    mp._polyellipsoidPatched = True


class _MpyFinder:
    """Patches yade.mpy as it is imported after this package (a meta path finder that steps aside)."""

    def find_spec(self, name, path, target=None):
        if name != 'yade.mpy':
            return None
        import importlib.machinery
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is None or spec.loader is None:
            return None
        loader = spec.loader
        execModule = loader.exec_module

        def exec_module(module):
            execModule(module)
            _patch(module)
        loader.exec_module = exec_module
        return spec


def install():
    """Patches yade.mpy now if it is imported, else when it is (called at the package's import)."""
    if 'yade.mpy' in sys.modules:
        _patch(sys.modules['yade.mpy'])
    elif not any(isinstance(f, _MpyFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, _MpyFinder())
