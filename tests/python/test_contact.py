"""polyellipsoid._polyellipsoid.contact: PE-PE contact geometry as a YADE script sees it."""
import math
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, '/usr/lib/x86_64-linux-gnu/yade-double/py')
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'py'))
import yade  # noqa: E402,F401  (registers YADE's Vector3/Quaternion converters first)
# One module object only: loading the .so under a second name would register its classes twice.
from polyellipsoid import _polyellipsoid as pe  # noqa: E402
from yade.minieigenHP import Vector3, Quaternion  # noqa: E402

import pytest  # noqa: E402

ASYM = (1.0, 0.7, 0.6, 0.5, 0.5, 0.35)
IDENT = Quaternion(1, 0, 0, 0)


def randomQuat(rng):
    q = Quaternion(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1))
    q.normalize()
    return q


def randomUnit(rng):
    v = Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1))
    return v / v.norm()


def place(s1, pos1, ori1, s2, ori2, n, delta):
    """Centre of body 2 so that it touches body 1 along n and is then pushed in by delta."""
    p1 = pos1 + ori1 * s1.support(ori1.conjugate() * n)
    return p1 - ori2 * s2.support(ori2.conjugate() * (-n)) - delta * n


def test_sphere_sphere_is_yade_formula():
    r1, r2 = 0.4, 0.7
    s1, s2 = pe.PolyEllipsoid((r1,) * 6), pe.PolyEllipsoid((r2,) * 6)
    c1, c2 = Vector3(0.1, -0.2, 0.3), Vector3(0.9, 0.2, 0.1)
    c = pe.contact(s1, c1, IDENT, s2, c2, IDENT)
    d = c2 - c1
    depth = r1 + r2 - d.norm()
    n = d / d.norm()
    assert c.converged
    assert c.penetrationDepth == pytest.approx(depth, abs=1e-14)
    assert (c.normal - n).norm() < 1e-14
    assert (c.contactPoint - (c1 + (r1 - depth / 2) * n)).norm() < 1e-14
    assert (c.branch1 - (c.contactPoint - c1)).norm() < 1e-14
    assert (c.branch2 - (c.contactPoint - c2)).norm() < 1e-14
    assert isinstance(c.normal, Vector3)


def test_constructed_contacts_have_known_depth_and_normal():
    rng = random.Random(3)
    s1, s2 = pe.PolyEllipsoid(ASYM), pe.PolyEllipsoid((0.4, 0.3, 0.5, 0.45, 0.2, 0.004))
    ell = min(s1.minSemiAxis, s2.minSemiAxis)
    for _ in range(200):
        o1, o2 = randomQuat(rng), randomQuat(rng)
        n = randomUnit(rng)
        delta = ell * 10 ** rng.uniform(-9, -2)
        pos1 = Vector3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
        pos2 = place(s1, pos1, o1, s2, o2, n, delta)
        c = pe.contact(s1, pos1, o1, s2, pos2, o2)
        assert c is not None and c.converged
        assert c.penetrationDepth == pytest.approx(delta, abs=1e-12 * ell)
        assert (c.normal - n).norm() < 1e-8
        # Branches from the centroids, not the geometric centres.
        assert (c.branch1 - (c.contactPoint - (pos1 + o1 * s1.centroid))).norm() < 1e-14
        assert (c.branch2 - (c.contactPoint - (pos2 + o2 * s2.centroid))).norm() < 1e-14
        # The same contact warm-started from a nearby normal.
        w = pe.contact(s1, pos1, o1, s2, pos2, o2, previousNormal=(n + 1e-3 * randomUnit(rng)))
        assert w.penetrationDepth == pytest.approx(c.penetrationDepth, abs=1e-12 * ell)
        assert (w.normal - c.normal).norm() < 1e-8
        # Swapped: the normal flips, depth and point stay.
        sw = pe.contact(s2, pos2, o2, s1, pos1, o1)
        assert sw.penetrationDepth == pytest.approx(c.penetrationDepth, abs=1e-12 * ell)
        assert (sw.normal + c.normal).norm() < 1e-8
        assert (sw.contactPoint - c.contactPoint).norm() < 1e-8


def test_separated_is_none_cold_and_warm():
    rng = random.Random(4)
    s1, s2 = pe.PolyEllipsoid(ASYM), pe.PolyEllipsoid((0.3, 0.3, 0.03, 0.03, 0.3, 0.3))
    ell = min(s1.minSemiAxis, s2.minSemiAxis)
    for _ in range(200):
        o1, o2 = randomQuat(rng), randomQuat(rng)
        n = randomUnit(rng)
        gap = ell * 10 ** rng.uniform(-9, -1)
        pos2 = place(s1, Vector3(0, 0, 0), o1, s2, o2, n, -gap)
        assert pe.contact(s1, Vector3(0, 0, 0), o1, s2, pos2, o2) is None
        assert pe.contact(s1, Vector3(0, 0, 0), o1, s2, pos2, o2, previousNormal=n) is None
        # Pushed in by twice the gap, it touches by the gap.
        c = pe.contact(s1, Vector3(0, 0, 0), o1, s2, pos2 - 2 * gap * n, o2, previousNormal=n)
        assert c is not None
        assert c.penetrationDepth == pytest.approx(gap, abs=1e-12 * ell)


@pytest.mark.parametrize('arg', ['pos1', 'pos2'])
@pytest.mark.parametrize('bad', [float('nan'), float('inf'), -float('inf')])
def test_nonfinite_position_names_argument(arg, bad):
    s = pe.PolyEllipsoid(ASYM)
    kw = dict(pos1=Vector3(0, 0, 0), pos2=Vector3(1, 0, 0))
    kw[arg] = Vector3(0, bad, 0)
    with pytest.raises(ValueError, match=arg):
        pe.contact(s, kw['pos1'], IDENT, s, kw['pos2'], IDENT)


@pytest.mark.parametrize('arg', ['ori1', 'ori2'])
def test_bad_orientation_names_argument(arg):
    s = pe.PolyEllipsoid(ASYM)
    for bad in (Quaternion(float('nan'), 0, 0, 0), Quaternion(2, 0, 0, 0)):
        oris = {'ori1': IDENT, 'ori2': IDENT}
        oris[arg] = bad
        with pytest.raises(ValueError, match=arg):
            pe.contact(s, Vector3(0, 0, 0), oris['ori1'], s, Vector3(1, 0, 0), oris['ori2'])


def test_bad_previous_normal_names_argument():
    s = pe.PolyEllipsoid(ASYM)
    for bad in (Vector3(0, 0, 0), Vector3(float('nan'), 1, 0), Vector3(float('inf'), 0, 0)):
        with pytest.raises(ValueError, match='previousNormal'):
            pe.contact(s, Vector3(0, 0, 0), IDENT, s, Vector3(1, 0, 0), IDENT, previousNormal=bad)
    with pytest.raises(ValueError, match='previousNormal'):
        pe.contact(s, Vector3(0, 0, 0), IDENT, s, Vector3(1, 0, 0), IDENT, previousNormal='up')


def test_result_attributes():
    s = pe.PolyEllipsoid(ASYM)
    c = pe.contact(s, Vector3(0, 0, 0), IDENT, s, Vector3(1.5, 0.1, 0), IDENT)
    assert c.converged is True
    assert isinstance(c.iterations, int) and c.iterations >= 1
    assert abs(c.normal.norm() - 1) < 1e-15
    assert c.penetrationDepth > 0
    assert 'penetrationDepth' in repr(c)
    assert 'previousNormal' in pe.contact.__doc__
