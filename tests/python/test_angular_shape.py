"""The angular poly-ellipsoid as a script sees it: mesh sizes, convergence to the smooth particle,
refusals that name the bad value."""
import math

import pytest

import polyellipsoid as pe
from polyellipsoid._polyellipsoid import AngularPolyEllipsoid
from yade.minieigenHP import Vector3, Matrix3

ASYM = (1.0, 0.7, 0.6, 0.5, 0.5, 0.35)


def test_vertex_and_face_counts_per_level():
    for level, n in enumerate((6, 18, 66, 258, 1026)):
        s = AngularPolyEllipsoid(ASYM, level)
        assert s.level == level and s.vertexCount == n
        assert len(s.vertices()) == n
        faces = s.faces()
        assert len(faces) == 8 * 4 ** level
        assert all(0 <= i < n for f in faces for i in f)


def test_vertices_on_the_smooth_surface_and_support_is_a_vertex():
    smooth = pe.PolyEllipsoid(ASYM)
    s = AngularPolyEllipsoid(ASYM, 3)
    verts = s.vertices()
    for x in verts:
        assert abs(smooth.F(x)) < 1e-14
    for n in (Vector3(1, .2, -.3), Vector3(-.5, 1, .7), Vector3(0, 0, -1)):
        best = max(n.dot(x) for x in verts)
        assert n.dot(s.support(n)) == pytest.approx(best, abs=1e-15)
        assert s.supportFunction(n) <= smooth.supportFunction(n) * (1 + 1e-15)


def test_mass_properties_converge_to_the_smooth_particle():
    smooth = pe.PolyEllipsoid(ASYM)
    errors = []
    for level in range(5):
        s = AngularPolyEllipsoid(ASYM, level)
        assert isinstance(s.inertia, Matrix3) and isinstance(s.centroid, Vector3)
        assert s.volume < smooth.volume and s.surfaceArea < smooth.surfaceArea
        errors.append(1 - s.volume / smooth.volume)
    # Second order: about 4x smaller per level once the mesh is fine.
    assert errors[3] / errors[4] == pytest.approx(4, rel=0.05)
    # Each octant is the unit sphere's octant scaled by its semi-axes: the relative volume error is the
    # sphere's, whatever the shape.
    sphere = pe.PolyEllipsoid((1,) * 6)
    for level in range(5):
        assert errors[level] == pytest.approx(1 - AngularPolyEllipsoid((1,) * 6, level).volume / sphere.volume,
                                              abs=1e-12)
    # At level 4 (measured: centroid 2.7e-4, inertia 9.7e-3 of the smooth values).
    fine = AngularPolyEllipsoid(ASYM, 4)
    assert (fine.centroid - smooth.centroid).norm() < 1e-3
    assert (fine.inertia - smooth.inertiaTensor).norm() < 0.011 * smooth.inertiaTensor.norm()
    assert (fine.principalInertia - smooth.principalInertia).norm() < 0.011 * smooth.principalInertia.norm()


def test_aabb_of_a_turned_particle():
    from yade.minieigenHP import Quaternion
    s = AngularPolyEllipsoid(ASYM, 2)
    q = Quaternion(Vector3(1, 2, 3).normalized(), .7)
    lo, hi = s.aabb(q, Vector3(1, 2, 3))
    pts = [q * x + Vector3(1, 2, 3) for x in s.vertices()]
    for k in range(3):
        assert hi[k] == pytest.approx(max(p[k] for p in pts), abs=1e-15)
        assert lo[k] == pytest.approx(min(p[k] for p in pts), abs=1e-15)


@pytest.mark.parametrize('axes, level, message', [
    ((1, 1, 1, -2, 1, 1), 2, 'b- = -2'),
    ((1, 1, 1, 1, float('nan'), 1), 2, 'c+ = nan'),
    ((1, 1, 1, 1, 1, float('inf')), 2, 'c- = inf'),
    ((0, 1, 1, 1, 1, 1), 2, 'a+ = 0'),
    (ASYM, 5, 'level = 5'),
    (ASYM, -1, 'level = -1'),
    ((1, 2, 3), 1, 'must be six numbers'),
])
def test_bad_input_is_a_value_error_naming_the_value(axes, level, message):
    with pytest.raises(ValueError, match='AngularPolyEllipsoid') as e:
        AngularPolyEllipsoid(axes, level)
    assert message in str(e.value)


def test_support_refuses_a_zero_direction():
    with pytest.raises(ValueError, match='not a direction'):
        AngularPolyEllipsoid(ASYM, 1).support(Vector3(0, 0, 0))


def test_repr_round_trips():
    s = AngularPolyEllipsoid(ASYM, 3)
    t = eval(repr(s), {'AngularPolyEllipsoid': AngularPolyEllipsoid})
    assert t.semiAxes == s.semiAxes and t.level == 3 and t.volume == s.volume
