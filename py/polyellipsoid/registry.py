"""Which YADE bodies are poly-ellipsoids, and their shapes.

YADE's Body cannot carry foreign data, so the package knows a body's shape two ways:

- the bodies it made (``polyellipsoid.body()``), remembered weakly (a body lives as long as a scene or
  the script holds it): a Body taken back from O.bodies is the very Python object that was appended,
  so identity tells a remembered body from a stale id of an earlier scene;
- by id, from the scene itself: a map id -> semi-axes in O.tags (``SHAPES_TAG``), which the engine
  writes whenever it binds to a changed body set. It travels with the scene (O.save, O.load,
  ``polyellipsoid.save``), so a loaded scene's bodies, which are new Python objects on every access,
  are found by id. Methods of O.bodies that put a new body at an old id (insertAtId, clear, replace)
  take that id out of the map (``engine`` watches them).
"""
import json
import weakref

SHAPES_TAG = 'polyellipsoid.shapes'
_made = []  # (weakref to yade Body, PolyEllipsoid) in creation order


def remember(b, shape):
    _made.append((weakref.ref(b), shape))


def madeBodies():
    """[(Body, PolyEllipsoid)] for every live body made by polyellipsoid.body(), oldest first."""
    live = [(r(), s) for r, s in _made]
    _made[:] = [(r, s) for r, s in _made if r() is not None]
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


def taggedAxes(O, key=SHAPES_TAG):
    """{id: semi-axes tuple [m]} of the map in O.tags[key] ({} without one); ValueError if corrupt."""
    if not O.tags.has_key(key):
        return {}
    try:
        return {int(i): tuple(float(x) for x in a) for i, a in json.loads(O.tags[key]).items()}
    except (ValueError, TypeError, AttributeError):
        raise ValueError('the poly-ellipsoid shapes in O.tags[%r] are corrupt' % key)


def tagShapes(O, shapes):
    """Writes {id: PolyEllipsoid} as the scene's map in O.tags (replacing it)."""
    O.tags[SHAPES_TAG] = json.dumps({str(i): list(s.semiAxes) for i, s in sorted(shapes.items())},
                                    separators=(',', ':'))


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
        O.tags[SHAPES_TAG] = json.dumps({str(i): list(a) for i, a in sorted(axes.items())}, separators=(',', ':'))
