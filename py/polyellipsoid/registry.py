"""Which YADE bodies are poly-ellipsoids, and their shapes.

YADE's Body cannot carry foreign data, so the package knows a body's shape two ways:

- the bodies it made (``polyellipsoid.body()``), remembered weakly (a body lives as long as a scene or
  the script holds it): a Body taken back from O.bodies is the very Python object that was appended,
  so identity tells a remembered body from a stale id of an earlier scene;
- by id, from the scene itself: a map id -> semi-axes in O.tags (``SHAPES_TAG``), which the engine
  writes whenever it binds to a changed body set. Compact, for scenes of a million bodies: the
  distinct semi-axes once, the ids as runs of consecutive ids, and per id the index of its semi-axes
  (JSON ``{"axes": [[a+, a-, b+, b-, c+, c-], ...], "runs": [[firstId, count], ...], "shape": [k, ...]}``,
  ~3 bytes a body; an angular particle's entry has a seventh number, its level:
  ``[a+, a-, b+, b-, c+, c-, level]``); the first form, ``{"id": [six semi-axes], ...}``, is still read. It travels with the scene (O.save, O.load,
  ``polyellipsoid.save``), so a loaded scene's bodies, which are new Python objects on every access,
  are found by id. Methods of O.bodies that put a new body at an old id (insertAtId, clear, replace)
  take that id out of the map (``engine`` watches them).
"""
import json
import weakref

SHAPES_TAG = 'polyellipsoid.shapes'
# id(Body) -> (weakref to the yade Body, PolyEllipsoid), in creation order. A body's entry leaves
# when the body dies (the weakref's callback), before its address can serve another object, so a
# look-up by identity is O(1) and the map holds live bodies only.
_made = {}


def remember(b, shape):
    key = id(b)
    _made[key] = (weakref.ref(b, lambda r, key=key: _made.pop(key, None)), shape)


def madeShape(b):
    """The PolyEllipsoid a live body made by polyellipsoid.body() was made with, else None."""
    got = _made.get(id(b))
    return got[1] if got is not None and got[0]() is b else None


def madeBodies():
    """[(Body, PolyEllipsoid)] for every live body made by polyellipsoid.body(), oldest first."""
    live = [(r(), s) for r, s in list(_made.values())]
    return [(b, s) for b, s in live if b is not None]


def inScene(bodies):
    """{id: PolyEllipsoid} for the remembered bodies that are in the given O.bodies now."""
    out = {}
    n = len(bodies)
    for b, s in madeBodies():
        i = b.id
        if 0 <= i < n and bodies[i] is b:
            out[i] = s
    return out


def shapeKey(shape):
    """The tuple a shape is tagged by: its six semi-axes [m], and for an AngularPolyEllipsoid its level."""
    key = tuple(shape.semiAxes)
    return key + (shape.level,) if isAngular(shape) else key


def isAngular(shape):
    """True for an AngularPolyEllipsoid (a shape, not a body)."""
    from ._polyellipsoid import AngularPolyEllipsoid
    return isinstance(shape, AngularPolyEllipsoid)


def shapeFromKey(key):
    """The shape a tagged tuple stands for (shapeKey's inverse): PolyEllipsoid or AngularPolyEllipsoid."""
    from ._polyellipsoid import PolyEllipsoid, AngularPolyEllipsoid
    if len(key) == 7:
        return AngularPolyEllipsoid(key[:6], int(key[6]))
    return PolyEllipsoid(key)


def taggedAxes(O, key=SHAPES_TAG):
    """{id: semi-axes tuple [m] (with the level last for an angular particle)} of the map in O.tags[key]
    ({} without one); ValueError if corrupt."""
    if not O.tags.has_key(key):
        return {}
    try:
        m = json.loads(O.tags[key])
        if 'axes' not in m:  # the first form, {"id": [six semi-axes]}
            return {int(i): tuple(float(x) for x in a) for i, a in m.items()}
        axes = [tuple(float(x) for x in a) for a in m['axes']]
        if any(len(a) not in (6, 7) for a in axes):
            raise ValueError('semi-axes of another length than 6 (7 with a level)')
        ids = [i for first, count in m['runs'] for i in range(int(first), int(first) + int(count))]
        if len(ids) != len(m['shape']):
            raise ValueError('%d ids, %d shape indices' % (len(ids), len(m['shape'])))
        return {i: axes[k] for i, k in zip(ids, m['shape'])}
    except (ValueError, TypeError, AttributeError, KeyError, IndexError):
        raise ValueError('the poly-ellipsoid shapes in O.tags[%r] are corrupt' % key)


def _writeAxes(O, axesById):
    """Writes {id: semi-axes tuple} as the scene's map in its compact form (see the module's text)."""
    axes, index, runs, shape = [], {}, [], []
    for i, a in sorted(axesById.items()):
        k = index.get(a)
        if k is None:
            k = index[a] = len(axes)
            axes.append(list(a))
        if runs and runs[-1][0] + runs[-1][1] == i:
            runs[-1][1] += 1
        else:
            runs.append([i, 1])
        shape.append(k)
    O.tags[SHAPES_TAG] = json.dumps(dict(axes=axes, runs=runs, shape=shape), separators=(',', ':'))


def tagShapes(O, shapes):
    """Writes {id: PolyEllipsoid or AngularPolyEllipsoid} as the scene's map in O.tags (replacing it)."""
    _writeAxes(O, {i: shapeKey(s) for i, s in shapes.items()})


def untag(O, ids=None):
    """Takes ids (None: all) out of the scene's map: a new body is at those ids, or none."""
    if not O.tags.has_key(SHAPES_TAG):
        return
    if ids is None:
        O.tags[SHAPES_TAG] = '{}'
        return
    axes = taggedAxes(O)
    if any(i in axes for i in ids):
        for i in ids:
            axes.pop(i, None)
        _writeAxes(O, axes)
