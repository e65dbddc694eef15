"""YADE bodies for poly-ellipsoids: exact mass and principal inertia, a proxy sphere, no YADE contacts."""
import math

from ._yade import Vector3, Quaternion, wrapper
from ._polyellipsoid import PolyEllipsoid, AngularPolyEllipsoid
from . import registry


def _checkVector(v, name):
    try:
        v = Vector3(v)
    except Exception:
        raise ValueError('%s = %r is not a Vector3' % (name, v))
    if not all(math.isfinite(x) for x in v):
        raise ValueError('%s = %r must be finite' % (name, v))
    return v


def _checkQuaternion(q, name):
    if not isinstance(q, Quaternion):
        raise ValueError('%s = %r is not a Quaternion' % (name, q))
    c = list(q)
    if not all(math.isfinite(x) for x in c):
        raise ValueError('%s = %r must be finite' % (name, q))
    if abs(q.norm() - 1) > 1e-6:
        raise ValueError('%s = %r must be a unit quaternion (norm %g)' % (name, q, q.norm()))
    q = Quaternion(q)
    q.normalize()
    return q


def _material(material):
    O = wrapper.Omega()
    if isinstance(material, wrapper.Material):
        mat = material
    elif isinstance(material, int):
        if not -len(O.materials) <= material < len(O.materials):
            raise ValueError('material = %d is not in O.materials (it holds %d)' % (material, len(O.materials)))
        mat = O.materials[material]
    elif isinstance(material, str):
        try:
            mat = O.materials[material]
        except Exception:
            raise ValueError('material = %r: no material with that label in O.materials' % material)
    else:
        raise ValueError('material = %r must be a FrictMat, an O.materials id or a label' % (material,))
    if not isinstance(mat, wrapper.FrictMat):
        raise ValueError('material = %s is not a FrictMat' % type(mat).__name__)
    if not (math.isfinite(mat.density) and mat.density > 0):
        raise ValueError('material density = %r must be finite and > 0' % mat.density)
    return mat


def body(shape, material=-1, pos=Vector3(0, 0, 0), ori=Quaternion((1, 0, 0), 0), color=None):
    """A YADE Body for a poly-ellipsoid, ready for ``O.bodies.append``.

    :param shape: a PolyEllipsoid, or an AngularPolyEllipsoid (the polyhedron inscribed in one: its
        own exact volume, centroid and inertia; the engine computes its contacts as a polytope's)
        (semi-axes in m).
    :param material: a FrictMat, its id in O.materials, or its label (default: the last one).
    :param pos: where the shape frame's origin (the geometric centre) is, global [m].
    :param ori: rotation from the shape frame to global axes (Quaternion).
    :param color: Vector3 RGB in [0, 1] for the proxy sphere (random if None).

    The body's State holds what YADE integrates: mass = density * volume [kg], the principal moments
    of inertia [kg m^2], ``state.pos`` at the centroid and ``state.ori`` at the principal frame, both
    derived from ``pos``/``ori``; ``shapePose(b)`` gives the shape frame back. The body is aspherical
    (NewtonIntegrator integrates its angular momentum; a shape with
    equal principal moments, e.g. a sphere, takes YADE's spherical path, exact for it), carries a proxy Sphere of the volume-equivalent
    radius (for tools that expect spheres: PWaveTimeStep, the GUI, TriaxialStressController's
    porosity), and has groupMask 0, so YADE's own collider never makes a contact for it: its contacts
    are the poly-ellipsoid engine's.

    >>> b = body(PolyEllipsoid((1e-3,) * 6), FrictMat(density=2650))
    >>> round(b.state.mass / (2650 * 4 / 3 * 3.141592653589793 * 1e-9), 12)
    1.0
    """
    if not isinstance(shape, (PolyEllipsoid, AngularPolyEllipsoid)):
        raise ValueError('shape = %r is not a PolyEllipsoid or an AngularPolyEllipsoid' % (shape,))
    mat = _material(material)
    pos = _checkVector(pos, 'pos')
    ori = _checkQuaternion(ori, 'ori')
    b = wrapper.Body()
    b.shape = wrapper.Sphere(radius=shape.equivalentRadius)
    if color is not None:
        b.shape.color = _checkVector(color, 'color')
    b.material = mat
    b.state.mass = mat.density * shape.volume
    b.state.inertia = mat.density * shape.principalInertia
    b.state.pos = pos + ori * shape.centroid
    q = ori * shape.principalOrientation
    q.normalize()
    b.state.ori = q
    b.state.refPos = b.state.pos
    b.state.refOri = b.state.ori
    # NewtonIntegrator's spherical path is exact for an isotropic inertia (a sphere, or any shape
    # whose principal moments coincide), and it is YADE's own path for spheres.
    I = shape.principalInertia
    b.aspherical = not (I[2] - I[0] <= 1e-14 * I[2])
    b.mask = 0
    b.bounded = False
    registry.remember(b, shape)
    return b


def shapeOf(b):
    """The shape (PolyEllipsoid or AngularPolyEllipsoid) of a body made by ``body()`` (a Body or its id
    in O.bodies), else None.

    A body made in this process is known by identity; one of a scene loaded from a file (whose Python
    objects are new ones) by its id, from the shapes the scene carries in O.tags.

    >>> shapeOf(O.bodies.append(utils.sphere((0, 0, 0), 1))) is None   # a plain sphere
    True
    """
    O = wrapper.Omega()
    bodies = O.bodies
    if isinstance(b, int):
        if not 0 <= b < len(bodies) or bodies[b] is None:
            return None
        b = bodies[b]
    shape = registry.madeShape(b)
    if shape is not None:
        return shape
    i = b.id
    if 0 <= i < len(bodies) and bodies[i] is not None:
        axes = registry.taggedAxes(O).get(i)
        if axes is not None:
            return registry.shapeFromKey(axes)
    return None


def isPolyEllipsoid(b):
    """True when the body (or its O.bodies id) was made by ``body()`` (from either shape; ``isAngular``
    tells the angular ones).

    >>> [b.id for b in O.bodies if isPolyEllipsoid(b)]
    """
    return shapeOf(b) is not None


def isAngular(b):
    """True when the body (or its O.bodies id) was made by ``body()`` from an AngularPolyEllipsoid.

    >>> [b.id for b in O.bodies if isAngular(b)]
    """
    s = shapeOf(b)
    return s is not None and registry.isAngular(s)


def shapePose(b, shape=None):
    """(pos, ori) of a body's shape frame: its geometric centre [m] and the rotation shape -> global.

    The inverse of what ``body()`` does with its ``pos``/``ori``.

    >>> b = body(PolyEllipsoid((1, .7, .6, .5, .5, .35)), FrictMat(density=1), pos=(1, 2, 3))
    >>> shapePose(b)[0]   # Vector3(1, 2, 3) up to round-off
    """
    shape = shape or shapeOf(b)
    if shape is None:
        raise ValueError('body %r is not a poly-ellipsoid made by polyellipsoid.body()' % (getattr(b, 'id', b),))
    st = b.state if not isinstance(b, int) else wrapper.Omega().bodies[b].state
    q = st.ori * shape.principalOrientation.conjugate()
    q.normalize()
    return st.pos - q * shape.centroid, q


def setAngularVelocity(b, angVel):
    """Give a body an angular velocity [rad/s, global axes] the way YADE integrates it.

    NewtonIntegrator integrates an aspherical body from its angular momentum ``state.angMom``, not
    from ``state.angVel``: setting angVel alone is lost at the next step. This sets both,
    angMom = R diag(inertia) R^T angVel with R the principal frame.

    >>> setAngularVelocity(O.bodies[0], Vector3(0, 10, 0.01))
    """
    w = _checkVector(angVel, 'angVel')
    st = b.state
    R = st.ori.toRotationMatrix()
    wp = R.transpose() * w
    st.angVel = w
    st.angMom = R * Vector3(st.inertia[0] * wp[0], st.inertia[1] * wp[1], st.inertia[2] * wp[2])


def toPolyhedra(shape, material, pos=Vector3(0, 0, 0), ori=Quaternion((1, 0, 0), 0), level=None):
    """The same particle as a native YADE Polyhedra body (yade.polyhedra_utils.polyhedra), for
    comparison with YADE's own polyhedral contacts: the vertices of ``shape`` (an
    AngularPolyEllipsoid, or a PolyEllipsoid with ``level``: its inscribed polyhedron of that level)
    placed as ``body()`` places it.

    :param material: a PolyhedraMat (YADE's Polyhedra contacts need one) [its density in kg/m^3].
    :param pos: where the shape frame's origin (the geometric centre) is, global [m].
    :param ori: rotation from the shape frame to global axes.
    :param level: the mesh level 0..4 when ``shape`` is a PolyEllipsoid (ValueError otherwise).

    YADE computes the polyhedron's mass, centroid and inertia itself (its State then agrees with
    ``body()``'s to rounding: the same polyhedron).

    >>> b = toPolyhedra(AngularPolyEllipsoid((1e-3,) * 6, 2), PolyhedraMat(density=2650))
    """
    if isinstance(shape, PolyEllipsoid):
        if level is None:
            raise ValueError('toPolyhedra: a PolyEllipsoid needs level = 0..4 (its inscribed polyhedron)')
        shape = AngularPolyEllipsoid(shape.semiAxes, level)
    elif not isinstance(shape, AngularPolyEllipsoid):
        raise ValueError('shape = %r is not an AngularPolyEllipsoid or a PolyEllipsoid' % (shape,))
    elif level is not None and level != shape.level:
        raise ValueError('level = %r differs from the shape\'s level %d' % (level, shape.level))
    if not isinstance(material, wrapper.PolyhedraMat):
        raise ValueError('material = %r must be a PolyhedraMat' % (material,))
    pos = _checkVector(pos, 'pos')
    ori = _checkQuaternion(ori, 'ori')
    from yade import polyhedra_utils
    return polyhedra_utils.polyhedra(material, v=[pos + ori * v for v in shape.vertices()])
