"""Which YADE bodies are poly-ellipsoids, and their shapes.

YADE's Body cannot carry foreign data, so the package remembers the bodies it made (weakly: a body
lives as long as a scene or the script holds it). A Body taken back from O.bodies is the very Python
object that was appended, so identity tells a remembered body from a stale id of an earlier scene.
The engine reads this registry when it binds to a scene and from then on keeps the id -> shape map in
its own state, which its checkpoints store: after O.load the engine's map is the one that counts.
"""
import weakref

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
