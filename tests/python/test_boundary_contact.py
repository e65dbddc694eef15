"""Boundary contacts of a poly-ellipsoid (wall, box, sphere, facet) from Python, cross-checked
against YADE's own Ig2_*_Sphere_ScGeom functors in the sphere limit."""
import math
import os
import random
import sys

sys.path.insert(0, '/usr/lib/x86_64-linux-gnu/yade-double/py')
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'py'))
import yade  # noqa: E402  (registers the Vector3/Quaternion converters first)
from yade import utils  # noqa: E402
from yade.minieigenHP import Quaternion, Vector3  # noqa: E402
# Through the package, so that the module is loaded once (two names would register it twice).
from polyellipsoid import _polyellipsoid as pe  # noqa: E402
import pytest  # noqa: E402

O = yade.Omega()
I = Quaternion((1, 0, 0), 0)


def sphereShape(r):
    return pe.PolyEllipsoid((r, r, r, r, r, r))


def yadeGeom(boundary, center, radius, ig2):
    """penetrationDepth, normal, contactPoint of YADE's contact between a boundary body and a sphere."""
    O.reset()
    b = O.bodies.append(boundary)
    s = O.bodies.append(utils.sphere(center, radius))
    O.engines = [
        yade.ForceResetter(),
        yade.InsertionSortCollider([yade.Bo1_Sphere_Aabb(), yade.Bo1_Wall_Aabb(), yade.Bo1_Box_Aabb(),
                                    yade.Bo1_Facet_Aabb()]),
        yade.InteractionLoop([ig2], [yade.Ip2_FrictMat_FrictMat_FrictPhys()],
                             [yade.Law2_ScGeom_FrictPhys_CundallStrack()]),
        yade.NewtonIntegrator(gravity=(0, 0, 0)),  # the collider wants one; geom is computed before it moves anything
    ]
    O.dt = 1e-8
    O.step()
    i = O.interactions[b, s]
    assert i.id1 == b  # the boundary is body 1, as in our functors
    g = i.geom
    yadeGeom.bodyPos = Vector3(O.bodies[b].state.pos)
    return g.penetrationDepth, Vector3(g.normal), Vector3(g.contactPoint)


def close(a, b, tol):
    return (a - b).norm() <= tol


def test_wall_sphere_matches_yade():
    rng = random.Random(1)
    for k in range(12):
        r = 0.1 + rng.random()
        axis, sense = k % 3, (k // 3) % 3 - 1
        c = Vector3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
        pos = c[axis] - (sense or 1) * r * rng.uniform(0.2, 0.9)
        d, n, cp = yadeGeom(utils.wall(pos, axis=axis, sense=sense), c, r, yade.Ig2_Wall_Sphere_ScGeom())
        res = pe.contactWall(axis, pos, sense, sphereShape(r), c, I)
        assert res is not None and res.converged
        assert abs(res.penetrationDepth - d) < 1e-14
        assert close(res.normal, n, 1e-15)
        assert close(res.contactPoint, cp, 1e-14)


def test_box_sphere_matches_yade():
    rng = random.Random(2)
    for k in range(12):
        r = 0.1 + 0.3 * rng.random()
        ext = Vector3(0.3 + rng.random(), 0.3 + rng.random(), 0.3 + rng.random())
        q = Quaternion(Vector3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized(), rng.uniform(0, 3))
        center = Vector3(0.1, 0.2, 0.3)
        # Sphere centre off a face, an edge or a corner, overlapping.
        local = Vector3(*[e * rng.choice((-1, 1)) * (1 if j <= k % 3 else rng.uniform(-0.5, 0.5)) for j, e in enumerate(ext)])
        out = Vector3(*[math.copysign(1, local[j]) if j <= k % 3 else 0 for j in range(3)]).normalized()
        c = center + q * (local + 0.6 * r * out)
        box = utils.box(center, ext, orientation=q)
        d, n, cp = yadeGeom(box, c, r, yade.Ig2_Box_Sphere_ScGeom())
        res = pe.contactBox(center, ext, q, sphereShape(r), c, I)
        assert res is not None and res.converged
        assert abs(res.penetrationDepth - d) < 1e-13
        assert close(res.normal, n, 1e-12)
        assert close(res.contactPoint, cp, 1e-12)


def test_sphere_sphere_matches_yade():
    rng = random.Random(3)
    for k in range(12):
        r1, r2 = 0.1 + rng.random(), 0.1 + rng.random()
        c1 = Vector3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
        c2 = c1 + (r1 + r2) * rng.uniform(0.6, 0.99) * Vector3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized()
        d, n, cp = yadeGeom(utils.sphere(c1, r1), c2, r2, yade.Ig2_Sphere_Sphere_ScGeom())
        res = pe.contactSphere(c1, r1, sphereShape(r2), c2, I)
        assert res is not None and res.converged
        assert abs(res.penetrationDepth - d) < 1e-14
        assert close(res.normal, n, 1e-14)
        assert close(res.contactPoint, cp, 1e-14)


def test_facet_sphere_matches_yade():
    rng = random.Random(4)
    v = [Vector3(0, 0, 0), Vector3(1, 0.1, 0.2), Vector3(0.2, 1, -0.1)]
    for k in range(12):
        r = 0.1 + 0.2 * rng.random()
        # Over the face, beyond an edge, beyond a vertex.
        a, b = [(0.3, 0.3), (0.53, 0.53), (-0.04, -0.04)][k % 3]
        p = v[0] + a * (v[1] - v[0]) + b * (v[2] - v[0])
        nrm = (v[1] - v[0]).cross(v[2] - v[0]).normalized()
        c = p + (0.7 * r if k % 3 == 0 else 0.3 * r) * nrm * (1 if k % 2 else -1)
        d, n, cp = yadeGeom(utils.facet(v), c, r, yade.Ig2_Facet_Sphere_ScGeom())
        res = pe.contactFacet(v[0], v[1], v[2], 0, sphereShape(r), c, I)
        assert res is not None and res.converged
        assert abs(res.penetrationDepth - d) < 1e-13
        assert close(res.normal, n, 1e-12)
        assert close(res.contactPoint, cp, 1e-12)
        assert res.feature == ['face', 'edge1', 'vertex0'][k % 3]
        assert close(res.branch1, res.contactPoint - yadeGeom.bodyPos, 1e-14)


def test_poly_ellipsoid_on_wall_closed_form():
    s = pe.PolyEllipsoid((1.0, 0.7, 0.6, 0.5, 0.5, 0.35))
    res = pe.contactWall(2, 0.0, 1, s, Vector3(0, 0, 0.3), I)
    assert abs(res.penetrationDepth - 0.05) < 1e-15
    assert res.normal == Vector3(0, 0, 1)
    assert pe.contactWall(2, 0.0, 1, s, Vector3(0, 0, 0.4), I) is None
    # Branch vectors: from the wall's point on the axis, and from the particle's centroid.
    assert close(res.branch2, res.contactPoint - (Vector3(0, 0, 0.3) + s.centroid), 1e-15)
    assert close(res.branch1, res.contactPoint, 1e-15)


def test_separated_is_none_and_box_face():
    s = pe.PolyEllipsoid((0.2, 0.1, 0.15, 0.1, 0.1, 0.05))
    assert pe.contactSphere(Vector3(0, 0, 0), 0.1, s, Vector3(1, 0, 0), I) is None
    assert pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), 0, s, Vector3(0.3, 0.3, 1), I) is None
    res = pe.contactBox(Vector3(0, 0, 0), Vector3(1, 1, 1), I, s, Vector3(0.2, 0.1, 1.04), I)
    assert abs(res.penetrationDepth - 0.01) < 1e-15 and res.normal == Vector3(0, 0, 1)
    # A PFacet adds its radius.
    f0 = pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), 0, s, Vector3(0.3, 0.3, 0.04), I)
    f1 = pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), 0.02, s, Vector3(0.3, 0.3, 0.04), I)
    assert abs(f1.penetrationDepth - f0.penetrationDepth - 0.02) < 1e-15
    assert f0.feature == 'face'


def test_facet_previous_normal_changes_no_contact_and_ends_a_separated_pair():
    """A particle moved along a PFacet's edge, outside and inside its reach: with its last normal as
    previousNormal each contact is the same as without, and each separated pair is None."""
    s = pe.PolyEllipsoid((0.2, 0.1, 0.15, 0.1, 0.1, 0.05))
    v = (Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0))
    rng = random.Random(3)
    last, contacts, separated = None, 0, 0
    for k in range(400):
        # beside the edge v0-v1 (y < 0), from 0.05 inside its reach to 0.05 outside
        pos = Vector3(0.1 + 0.002 * k, -0.12 + 0.1 * math.sin(0.05 * k), 0.1 * math.cos(0.03 * k))
        ori = Quaternion(Vector3(1, 2, 3).normalized(), 0.01 * k)
        cold = pe.contactFacet(v[0], v[1], v[2], 0.02, s, pos, ori)
        warm = pe.contactFacet(v[0], v[1], v[2], 0.02, s, pos, ori, previousNormal=last)
        if cold is None:
            assert warm is None
            separated += 1
            # a pair already separated by its last direction: the face normal, roughly, turned
            last = Vector3(0, -1, 0.2 * rng.uniform(-1, 1)).normalized()
            continue
        contacts += 1
        for a in ('penetrationDepth', 'normal', 'contactPoint', 'branch1', 'branch2', 'feature', 'iterations'):
            assert getattr(warm, a) == getattr(cold, a), a
        last = cold.normal
    assert contacts > 50 and separated > 50


@pytest.mark.parametrize('call, name', [
    (lambda s: pe.contactWall(3, 0, 1, s, Vector3(0, 0, 0), I), 'axis'),
    (lambda s: pe.contactWall(0, 0, 2, s, Vector3(0, 0, 0), I), 'sense'),
    (lambda s: pe.contactWall(0, float('nan'), 1, s, Vector3(0, 0, 0), I), 'position'),
    (lambda s: pe.contactWall(0, 0, 1, s, Vector3(0, float('inf'), 0), I), 'pos'),
    (lambda s: pe.contactBox(Vector3(0, 0, 0), Vector3(1, -1, 1), I, s, Vector3(0, 0, 0), I), 'extents'),
    (lambda s: pe.contactBox(Vector3(0, 0, 0), Vector3(1, 1, 1), Quaternion(2, 0, 0, 0), s, Vector3(0, 0, 0), I),
     'boxOri'),
    (lambda s: pe.contactSphere(Vector3(0, 0, 0), 0, s, Vector3(0, 0, 0), I), 'radius'),
    (lambda s: pe.contactSphere(Vector3(float('nan'), 0, 0), 1, s, Vector3(0, 0, 0), I), 'center'),
    (lambda s: pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), -1, s, Vector3(0, 0, 0), I),
     'radius'),
    (lambda s: pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(2, 0, 0), 0, s, Vector3(0, 0, 0), I),
     'degenerate'),
    (lambda s: pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), 0, s, Vector3(0, 0, 0),
                               Quaternion(0.5, 0, 0, 0)), 'ori'),
    (lambda s: pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), 0, s, Vector3(0, 0, 0), I,
                               previousNormal=Vector3(0, 0, 0)), 'previousNormal'),
    (lambda s: pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), 0, s, Vector3(0, 0, 0), I,
                               previousNormal=Vector3(float('nan'), 0, 1)), 'previousNormal'),
    (lambda s: pe.contactFacet(Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), 0, s, Vector3(0, 0, 0), I,
                               previousNormal=(0, 0, 1, 0)), 'previousNormal'),
])
def test_bad_arguments_name_the_value(call, name):
    s = pe.PolyEllipsoid((0.2, 0.1, 0.15, 0.1, 0.1, 0.05))
    with pytest.raises(ValueError, match=name):
        call(s)
