"""The PolyEllipsoid shape as a YADE script sees it: YADE types in and out, exact values, refusals."""
import math
import random

import pytest

import polyellipsoid as pe
from yade.minieigenHP import Vector3, Quaternion, Matrix3

ASYM = (1.0, 0.7, 0.6, 0.5, 0.5, 0.35)


def test_sphere_limit_is_textbook():
    r = 0.37
    s = pe.PolyEllipsoid((r,) * 6)
    V = 4 / 3 * math.pi * r ** 3
    assert s.volume == pytest.approx(V, rel=1e-14)
    assert s.surfaceArea == pytest.approx(4 * math.pi * r * r, rel=1e-14)
    assert s.sphericity == pytest.approx(1, rel=1e-14)
    I = s.inertiaTensor
    for i in range(3):
        assert I[i, i] == pytest.approx(0.4 * V * r * r, rel=1e-14)
    assert s.isSymmetric
    assert s.equivalentRadius == pytest.approx(r, rel=1e-14)


def test_types_are_yade_types():
    s = pe.PolyEllipsoid(ASYM)
    assert isinstance(s.centroid, Vector3)
    assert isinstance(s.inertiaTensor, Matrix3)
    assert isinstance(s.principalOrientation, Quaternion)
    assert s.semiAxes == ASYM
    lo, hi = s.aabb(Quaternion((1, 0, 0), 0))
    assert isinstance(lo, Vector3) and (hi - Vector3(1, .6, .5)).norm() < 1e-15


def test_centroid_and_principal_frame():
    s = pe.PolyEllipsoid(ASYM)
    # Centroid: sum of octant volumes times 3/8 of their signed semi-axes, over the volume.
    a = ASYM
    vols = []
    for sx in (0, 1):
        for sy in (2, 3):
            for sz in (4, 5):
                vols.append((math.pi / 6 * a[sx] * a[sy] * a[sz], sx, sy, sz))
    V = sum(v for v, *_ in vols)
    cx = sum(v * 3 / 8 * (a[sx] if sx == 0 else -a[sx]) for v, sx, sy, sz in vols) / V
    assert s.volume == pytest.approx(V, rel=1e-14)
    assert s.centroid[0] == pytest.approx(cx, rel=1e-14)
    R = s.principalOrientation.toRotationMatrix()
    D = R.transpose() * s.inertiaTensor * R
    for i in range(3):
        for j in range(3):
            want = s.principalInertia[i] if i == j else 0
            assert abs(D[i, j] - want) < 1e-14 * s.principalInertia.norm()


def test_support_point_on_surface_with_normal_n():
    s = pe.PolyEllipsoid((1, .2, .8, .3, .5, .02))
    rng = random.Random(1)
    for _ in range(200):
        n = Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized()
        p = s.support(n)
        assert abs(s.F(p)) <= 1e-13
        assert (s.normalAt(p) - n).norm() < 1e-12
        assert s.supportFunction(n) == pytest.approx(n.dot(p), abs=1e-15)


def test_aabb_contains_mesh_for_random_rotations():
    s = pe.PolyEllipsoid(ASYM)
    verts, tris = s.mesh(8)
    assert len(tris) == 8 * 64 and len(verts) == 4 * 64 + 2
    rng = random.Random(2)
    for _ in range(50):
        q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.3))
        lo, hi = s.aabb(q, Vector3(1, 2, 3))
        for v in verts:
            x = Vector3(1, 2, 3) + q * v
            assert all(lo[i] - 1e-12 <= x[i] <= hi[i] + 1e-12 for i in range(3))


def test_curvatures_of_a_sphere():
    s = pe.PolyEllipsoid((2,) * 6)
    k1, k2, d1, d2 = s.curvatures(s.surfacePoint(0.3, 1.2))
    assert k1 == pytest.approx(0.5, rel=1e-13) and k2 == pytest.approx(0.5, rel=1e-13)
    assert s.curvatureRadii(s.surfacePoint(0.3, 1.2))[0] == pytest.approx(2, rel=1e-13)


@pytest.mark.parametrize('bad', [0, -1, float('nan'), float('inf')])
@pytest.mark.parametrize('i', range(6))
def test_bad_semi_axis_is_refused_by_name(bad, i):
    axes = list(ASYM)
    axes[i] = bad
    with pytest.raises(ValueError, match=['a+', 'a-', 'b+', 'b-', 'c+', 'c-'][i].replace('+', r'\+')):
        pe.PolyEllipsoid(axes)


@pytest.mark.parametrize('bad', [(1, 2, 3), 'abcdef', (1, 1, 1, 1, 1, 'x'), 5])
def test_malformed_semi_axes_are_refused(bad):
    with pytest.raises((ValueError, TypeError)):
        pe.PolyEllipsoid(bad)


def test_nan_points_and_zero_directions_are_refused():
    s = pe.PolyEllipsoid(ASYM)
    with pytest.raises(ValueError, match='x = '):
        s.F(Vector3(float('nan'), 0, 0))
    with pytest.raises(ValueError, match='n = '):
        s.support(Vector3(0, 0, 0))
    with pytest.raises(ValueError, match='theta'):
        s.surfacePoint(float('inf'), 0)
    with pytest.raises(ValueError, match='orientation'):
        s.aabb(Quaternion(float('nan'), 0, 0, 0))


@pytest.mark.parametrize('L', [1e-3, 1e3])
def test_scale_invariance(L):
    s = pe.PolyEllipsoid(ASYM)
    k = pe.PolyEllipsoid(tuple(L * a for a in ASYM))
    assert k.volume == pytest.approx(L ** 3 * s.volume, rel=1e-14)
    assert k.surfaceArea == pytest.approx(L ** 2 * s.surfaceArea, rel=1e-14)
    assert k.sphericity == pytest.approx(s.sphericity, rel=1e-14)
    assert (k.principalInertia - L ** 5 * s.principalInertia).norm() < 1e-14 * L ** 5 * s.principalInertia.norm()
    assert (k.centroid - L * s.centroid).norm() < 1e-14 * L
