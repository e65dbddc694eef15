"""polyellipsoid.pack: shape statistics, shape fitting, the shape library file, gradation sampling and
non-overlapping packings."""
import math
import random

import pytest

import polyellipsoid as pe
from polyellipsoid import pack
from yade import wrapper
from yade.minieigenHP import Vector3

BASE = (1, .7, .6, .5, .5, .35)


def _mean_std(x):
    m = sum(x) / len(x)
    return m, math.sqrt(sum((v - m) ** 2 for v in x) / (len(x) - 1))


def test_pebbles_unit_size_and_lognormal_statistics():
    n, spread = 1000, 0.2
    shapes = pack.pebbleShapes(n, base=BASE, spread=spread, seed=7)
    assert len(shapes) == n
    assert all(abs(s.equivalentRadius - 1) < 1e-12 for s in shapes)
    # the common scale cancels in ratios: log(a_i/a_j) - log(b_i/b_j) = spread (z_i - z_j)
    for i, j in ((0, 1), (2, 5), (3, 4)):
        d = [math.log(s.semiAxes[i] / s.semiAxes[j]) - math.log(BASE[i] / BASE[j]) for s in shapes]
        m, sd = _mean_std(d)
        expected = spread * math.sqrt(2)
        assert abs(m) < 4 * expected / math.sqrt(n), (i, j, m)
        assert abs(sd / expected - 1) < 0.1, (i, j, sd)  # std of the estimate ~ 1/sqrt(2n) = 2.2 %


def test_pebbles_uniform_bounds_seed_and_errors():
    s = 0.3
    shapes = pack.pebbleShapes(300, base=BASE, spread=s, seed=1, distribution='uniform')
    lo, hi = (1 - s) / (1 + s), (1 + s) / (1 - s)
    ratios = [(x.semiAxes[0] / x.semiAxes[1]) / (BASE[0] / BASE[1]) for x in shapes]
    assert all(lo - 1e-12 <= r <= hi + 1e-12 for r in ratios)
    assert max(ratios) > 1.3 and min(ratios) < 0.77  # the range is used, not a constant
    again = pack.pebbleShapes(300, base=BASE, spread=s, seed=1, distribution='uniform')
    assert [x.semiAxes for x in again] == [x.semiAxes for x in shapes]
    other = pack.pebbleShapes(300, base=BASE, spread=s, seed=2, distribution='uniform')
    assert [x.semiAxes for x in other] != [x.semiAxes for x in shapes]
    with pytest.raises(ValueError):
        pack.pebbleShapes(3, spread=1.2, distribution='uniform')
    with pytest.raises(ValueError):
        pack.pebbleShapes(3, base=(1, 1, 1, 1, 1))
    with pytest.raises(ValueError):
        pack.pebbleShapes(3, distribution='normal')


@pytest.mark.parametrize('ar,sph', [(2.0, 0.9), (2.0, 0.93), (3.0, 0.8), (1.5, 0.94), (1.5, 0.95), (1.5, 0.97), (4.0, 0.7), (1.2, 0.99)])
def test_fit_shape_meets_targets(ar, sph):
    tol = 1e-4
    s = pack.fitShape(ar, sph, tol=tol)
    assert abs(s.aspectRatios[0] - ar) < 1e-9
    assert abs(s.sphericity - sph) <= tol
    assert abs(s.equivalentRadius - 1) < 1e-12


def test_fit_shape_unreachable_and_bad_input():
    with pytest.raises(ValueError, match='not reachable'):
        pack.fitShape(1.5, 0.99)   # above the best shape of the family at that aspect ratio
    with pytest.raises(ValueError, match='not reachable'):
        pack.fitShape(2.0, 0.3)
    with pytest.raises(ValueError):
        pack.fitShape(0.5, 0.9)
    with pytest.raises(ValueError):
        pack.fitShape(2.0, 1.5)


def test_library_round_trip_and_equal_likelihood(tmp_path):
    lib = pack.ShapeLibrary.pebbles(300, seed=4)
    path = str(tmp_path / 'lib.txt')
    lib.save(path)
    back = pack.ShapeLibrary.load(path)
    assert len(back) == 300
    assert all(tuple(a.semiAxes) == tuple(b.semiAxes) for a, b in zip(lib.shapes, back.shapes))
    small = pack.ShapeLibrary(lib.shapes[:10])
    rng = random.Random(3)
    counts = [0] * 10
    n = 20000
    for _ in range(n):
        counts[small.draw(rng)[0]] += 1
    sigma = math.sqrt(n * 0.1 * 0.9)
    assert all(abs(c - n / 10) < 5 * sigma for c in counts)


@pytest.mark.parametrize('bad,msg', [
    ('2 1 1 1 1 1', 'line 4'),          # six fields
    ('2 1 1 1 1 1 x', 'line 4'),        # not a number
    ('5 1 1 1 1 1 1', 'line 4'),        # id out of order
    ('2 1 1 -1 1 1 1', 'line 4'),       # negative semi-axis
])
def test_library_corrupt_file_names_the_line(tmp_path, bad, msg):
    path = tmp_path / 'bad.txt'
    path.write_text('# header\n0 1 1 1 1 1 1\n1 1 .5 1 1 1 1\n%s\n3 1 1 1 1 1 1\n' % bad)
    with pytest.raises(ValueError, match=msg):
        pack.ShapeLibrary.load(str(path))


SIEVES = [2e-3, 4e-3, 8e-3, 16e-3]
PASSING = [0, 20, 60, 100]


def _curve(d):
    """The gradation curve, log-linear between sieves [%]."""
    for k in range(len(SIEVES) - 1):
        if SIEVES[k] <= d <= SIEVES[k + 1]:
            t = math.log(d / SIEVES[k]) / math.log(SIEVES[k + 1] / SIEVES[k])
            return PASSING[k] + t * (PASSING[k + 1] - PASSING[k])
    raise ValueError(d)


def test_gradation_of_drawn_sample_matches_curve():
    # 8 kg of particles of 2 to 16 mm: ~77000 particles, ~1900 of them in the coarsest interval that
    # carries 40 % of the mass. Over 20 seeds the largest deviation at any probe was 1.7 points
    # (sampling noise): tolerance 2.5 points at 8 sizes, sieves and in between (log-linear).
    probe = SIEVES + [3e-3, 5.5e-3, 11e-3, 13e-3]
    for seed in range(3):
        d = pack.sizesFromGradation(SIEVES, PASSING, totalMass=8., density=2650, seed=seed)
        assert min(d) >= SIEVES[0] and max(d) <= SIEVES[-1]
        got = pack.gradation(d, probe)
        for s, g in zip(probe, got):
            assert abs(g - _curve(s)) < 2.5, (seed, s, g, _curve(s))


def test_gradation_mass_and_count_modes():
    rho = 2650
    target = 0.05
    d = pack.sizesFromGradation(SIEVES, PASSING, totalMass=target, density=rho, seed=1)
    m = [rho * math.pi / 6 * x ** 3 for x in d]
    assert target <= sum(m) < target + max(m)
    d = pack.sizesFromGradation(SIEVES, PASSING, n=123, seed=1)
    assert len(d) == 123 and d == sorted(d, reverse=True)
    assert pack.gradation([1e-3, 2e-3], [1.5e-3, 3e-3]) == pytest.approx([100 / 9, 100])
    with pytest.raises(ValueError):
        pack.sizesFromGradation(SIEVES, [0, 30, 20, 100], n=5)
    with pytest.raises(ValueError):
        pack.sizesFromGradation(SIEVES, PASSING, n=5, totalMass=1)
    with pytest.raises(ValueError):
        pack.sizesFromGradation([4e-3, 2e-3], [0, 100], n=5)


def _fresh_scene():
    O = wrapper.Omega()
    O.reset()
    return O, O.materials.append(wrapper.FrictMat(young=1e8, poisson=.3, frictionAngle=.5, density=2650))


def _check_placement(placed, lo, hi):
    for s, p, q in placed:
        a, b = s.aabb(q, p)
        assert all(a[k] >= lo[k] - 1e-12 and b[k] <= hi[k] + 1e-12 for k in range(3))
    n = 0
    for i in range(len(placed)):
        for j in range(i + 1, len(placed)):
            si, pi, qi = placed[i]
            sj, pj, qj = placed[j]
            if (pi - pj).norm() < si.maxSemiAxis + sj.maxSemiAxis:
                n += 1
                assert pe._polyellipsoid.contact(si, pi, qi, sj, pj, qj) is None, (i, j)
    return n


def test_random_packing_no_overlap_inside_box():
    O, mat = _fresh_scene()
    lib = pack.ShapeLibrary.pebbles(50, seed=2)
    sizes = pack.sizesFromGradation([2e-3, 4e-3], [0, 100], n=80, seed=2)
    vol = sum(math.pi / 6 * d ** 3 for d in sizes)
    L = (vol / 0.3) ** (1. / 3)
    lo, hi = Vector3(0, 0, 0), Vector3(L, L, L)
    bodies, placed = pack.randomPacking(lib, sizes, (lo, hi), seed=5, material=mat, returnPlacement=True)
    assert len(bodies) == 80
    close = _check_placement(placed, lo, hi)
    assert close > 20  # a packing this dense has many pairs whose bounding spheres overlap: the exact test ran
    # the bodies carry the placement, and the engine finds no contact after one step
    for b, (s, p, q) in zip(bodies, placed):
        assert (pe.shapePose(b, s)[0] - p).norm() < 1e-12 * L
    O.bodies.append(bodies)
    O.engines = [wrapper.ForceResetter(), pe.Engine(), wrapper.NewtonIntegrator()]
    O.dt = 1e-7
    O.step()
    assert len(pe.contacts()['id1']) == 0
    assert pe.counters()['pairsTested'] > 0


def test_random_packing_cylinder_and_too_small_box():
    O, mat = _fresh_scene()
    shapes = pack.pebbleShapes(5, seed=1)
    sizes = [2e-3] * 40
    lo, hi = Vector3(-.01, -.01, 0), Vector3(.01, .01, .02)
    bodies, placed = pack.randomPacking(shapes, sizes, (lo, hi), seed=1, material=mat, cylinder=(0, 0, .008),
                                        returnPlacement=True)
    _check_placement(placed, lo, hi)
    for s, p, q in placed:
        assert math.hypot(p[0], p[1]) + s.maxSemiAxis <= .008 + 1e-12
    with pytest.raises(ValueError, match='placed'):
        pack.randomPacking(shapes, [4e-3] * 200, ((0, 0, 0), (.01, .01, .01)), material=mat, maxAttempts=50)


def test_random_packing_reports_each_particles_shape_id():
    lib = pack.ShapeLibrary.pebbles(20, spread=0.3, seed=4)
    sizes = [2e-3 + 1e-4 * k for k in range(12)]
    ids = []
    bodies = pack.randomPacking(lib, sizes, ((0, 0, 0), (.03, .03, .03)), seed=2, shapeIds=ids)
    assert len(ids) == len(bodies) == len(sizes)
    for b, k, d in zip(bodies, ids, sizes):
        s, ref = pe.shapeOf(b), lib.shapes[k]
        # the library shape scaled to the particle's size: same semi-axis ratios
        ratio = [x / y for x, y in zip(s.semiAxes, ref.semiAxes)]
        assert max(ratio) - min(ratio) < 1e-12 * max(ratio)
        assert s.equivalentRadius == pytest.approx(d / 2, rel=1e-12)
