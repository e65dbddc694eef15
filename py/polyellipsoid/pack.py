"""Shapes, sizes and loose packings of poly-ellipsoids for granular samples.

- ``pebbleShapes``: random pebbles around a base shape (the paper's Figure 4), unit equivalent radius.
- ``fitShape``: a shape with a given aspect ratio and sphericity.
- ``ShapeLibrary``: numbered, equally likely shapes, saved as plain text.
- ``sizesFromGradation`` / ``gradation``: equivalent diameters drawn from a sieve curve (percent
  passing by mass) and the curve of a drawn sample.
- ``randomPacking``: non-overlapping placement in a box (or a vertical cylinder), as YADE bodies.

Sizes are equivalent diameters (the diameter of the sphere of equal volume) [m]; semi-axes [m].
"""
import bisect
import math
import random

from ._yade import Vector3, Quaternion
from ._polyellipsoid import PolyEllipsoid, AngularPolyEllipsoid, contact
from .body import body

__all__ = ['pebbleShapes', 'fitShape', 'ShapeLibrary', 'sizesFromGradation', 'gradation',
           'randomPacking', 'scaledShape', 'randomOrientation']


def scaledShape(shape, diameter):
    """``shape`` scaled to the equivalent diameter ``diameter`` [m].

    >>> round(scaledShape(PolyEllipsoid((1, .7, .6, .5, .5, .35)), 2e-3).equivalentRadius, 12)
    0.001
    """
    if not (diameter > 0 and math.isfinite(diameter)):
        raise ValueError('diameter = %r must be finite and > 0' % (diameter,))
    k = 0.5 * diameter / shape.equivalentRadius
    return PolyEllipsoid(tuple(k * a for a in shape.semiAxes))


def _unit(axes):
    return scaledShape(PolyEllipsoid(tuple(axes)), 2.0)


def pebbleShapes(n, base=(1, .7, .6, .5, .5, .35), spread=0.2, seed=0, distribution='lognormal'):
    """``n`` random pebbles: each of the six semi-axes of ``base`` times an independent random factor,
    then scaled to unit equivalent radius [m] (scale them with ``scaledShape``).

    :param n: number of shapes.
    :param base: the six semi-axes (a+, a-, b+, b-, c+, c-) of the mean shape [any length unit].
    :param spread: 'lognormal': factor exp(spread * N(0, 1)); 'uniform': factor uniform in
        [1 - spread, 1 + spread] (spread < 1) [-].
    :param seed: random seed (same seed, same shapes).

    >>> shapes = pebbleShapes(100, spread=0.2, seed=1)
    >>> round(shapes[0].equivalentRadius, 12)
    1.0
    """
    if not (isinstance(n, int) and n >= 0):
        raise ValueError('n = %r must be an integer >= 0' % (n,))
    base = tuple(float(a) for a in base)
    if len(base) != 6 or not all(a > 0 and math.isfinite(a) for a in base):
        raise ValueError('base = %r must be six finite semi-axes > 0' % (base,))
    if distribution not in ('lognormal', 'uniform'):
        raise ValueError("distribution = %r must be 'lognormal' or 'uniform'" % (distribution,))
    if not (spread >= 0 and math.isfinite(spread)) or (distribution == 'uniform' and spread >= 1):
        raise ValueError('spread = %r must be >= 0 (and < 1 for uniform)' % (spread,))
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        if distribution == 'lognormal':
            f = [math.exp(spread * rng.gauss(0, 1)) for _ in range(6)]
        else:
            f = [rng.uniform(1 - spread, 1 + spread) for _ in range(6)]
        out.append(_unit([a * k for a, k in zip(base, f)]))
    return out


def _fitFamily(R, m, e):
    """Semi-axes with aspect ratio exactly R: extents 1+e (x), m(1+e) (y), (1+e)/R (z), m in [1/R, 1]."""
    L = 1.0 + e
    return (1.0, e, 0.5 * m * L, 0.5 * m * L, 0.5 * L / R, 0.5 * L / R)


def fitShape(aspectRatio, sphericity, tol=1e-4):
    """A unit-equivalent-radius shape with ``aspectRatios[0] == aspectRatio`` (longest over shortest
    extent, to round-off) and ``|sphericity - target| <= tol``.

    The search family: extents 1+e, m(1+e), (1+e)/aspectRatio along x, y, z with a- = e a+ (e = 1 a
    symmetric ellipsoid, smaller e an egg) and m between prolate (1/aspectRatio) and oblate (1).
    Symmetric shapes are tried first (e = 1, then smaller e); along each e, m is scanned and the
    sphericity bracketed and bisected.

    :raises ValueError: when no shape of the family reaches the target (e.g. a sphericity above that
        of the best ellipsoid of that aspect ratio, or below that of the sharpest egg).

    >>> s = fitShape(2.0, 0.9)
    >>> round(s.aspectRatios[0], 9), abs(s.sphericity - 0.9) <= 1e-4
    (2.0, True)
    """
    R, S = float(aspectRatio), float(sphericity)
    if not (math.isfinite(R) and R >= 1):
        raise ValueError('aspectRatio = %r must be finite and >= 1' % (aspectRatio,))
    if not (0 < S <= 1):
        raise ValueError('sphericity = %r must be in (0, 1]' % (sphericity,))
    if not (0 < tol < 0.1):
        raise ValueError('tol = %r must be in (0, 0.1)' % (tol,))
    if R == 1:
        if 1 - S <= tol:
            return _unit((1,) * 6)
        raise ValueError('aspectRatio 1 gives a sphere: sphericity 1, not %g' % S)

    def phi(m, e):
        return PolyEllipsoid(_fitFamily(R, m, e)).sphericity - S

    best = None
    for e in [1.0 - 0.05 * k for k in range(19)]:
        ms = [1 / R + (1 - 1 / R) * k / 24 for k in range(25)]
        vals = [phi(m, e) for m in ms]
        for k, v in enumerate(vals):
            if abs(v) <= tol:
                return _unit(_fitFamily(R, ms[k], e))
            if best is None or abs(v) < abs(best):
                best = v
        for k in range(24):
            if vals[k] * vals[k + 1] < 0:
                lo, hi, flo = ms[k], ms[k + 1], vals[k]
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    f = phi(mid, e)
                    if abs(f) <= tol:
                        return _unit(_fitFamily(R, mid, e))
                    if f * flo < 0:
                        hi = mid
                    else:
                        lo, flo = mid, f
                break
    raise ValueError('fitShape: sphericity %g is not reachable at aspect ratio %g (closest %g)'
                     % (S, R, S + best))


class ShapeLibrary:
    """Numbered shapes (ids 0..n-1), equally likely, at unit equivalent radius.

    Text format (``save``/``load``): comment lines start with '#'; every other line is
    ``id a+ a- b+ b- c+ c-`` with ids 0, 1, 2, ... in order.

    >>> lib = ShapeLibrary(pebbleShapes(300, seed=3))
    >>> lib.save('/tmp/shapes.txt'); len(ShapeLibrary.load('/tmp/shapes.txt'))
    300
    """

    def __init__(self, shapes):
        self.shapes = list(shapes)
        for k, s in enumerate(self.shapes):
            if not isinstance(s, PolyEllipsoid):
                raise ValueError('shape %d = %r is not a PolyEllipsoid' % (k, s))
        if not self.shapes:
            raise ValueError('a ShapeLibrary needs at least one shape')

    @classmethod
    def pebbles(cls, n=300, **kw):
        """A library of ``n`` pebbles from ``pebbleShapes(n, **kw)`` (unit equivalent radius).

        >>> len(ShapeLibrary.pebbles(300, spread=0.2, seed=1))
        300
        """
        return cls(pebbleShapes(n, **kw))

    def __len__(self):
        return len(self.shapes)

    def __getitem__(self, i):
        return self.shapes[i]

    def draw(self, rng):
        """(id, shape) of one shape, each with probability 1/len (rng: a random.Random).

        >>> i, shape = ShapeLibrary(pebbleShapes(5)).draw(random.Random(1))
        """
        i = rng.randrange(len(self.shapes))
        return i, self.shapes[i]

    def save(self, path):
        """Write the library as text (one line per shape: id and six semi-axes [-], 17 digits, so
        ``load`` gives the same shapes bit for bit). Returns the path.

        >>> ShapeLibrary(pebbleShapes(5)).save('/tmp/five.txt')
        '/tmp/five.txt'
        """
        with open(path, 'w') as f:
            f.write('# polyellipsoid ShapeLibrary: id a+ a- b+ b- c+ c- (unit equivalent radius)\n')
            for i, s in enumerate(self.shapes):
                f.write('%d %s\n' % (i, ' '.join('%.17g' % a for a in s.semiAxes)))
        return path

    @classmethod
    def load(cls, path):
        """Read a library written by ``save``. ValueError names the file and the first bad line
        (wrong field count, a non-number, ids out of order, a semi-axis <= 0 or not finite).

        >>> lib = ShapeLibrary.load('/tmp/five.txt')
        """
        shapes = []
        with open(path) as f:
            for lineNo, line in enumerate(f, 1):
                t = line.strip()
                if not t or t.startswith('#'):
                    continue
                w = t.split()
                try:
                    if len(w) != 7:
                        raise ValueError('%d fields, expected 7' % len(w))
                    i = int(w[0])
                    if i != len(shapes):
                        raise ValueError('id %d, expected %d' % (i, len(shapes)))
                    axes = tuple(float(x) for x in w[1:])
                    if not all(math.isfinite(a) and a > 0 for a in axes):
                        raise ValueError('semi-axes must be finite and > 0')
                    shapes.append(PolyEllipsoid(axes))
                except ValueError as err:
                    raise ValueError('%s line %d: %s: %r' % (path, lineNo, err, t))
        if not shapes:
            raise ValueError('%s: no shapes' % path)
        return cls(shapes)


def _checkCurve(sieveSizes, percentPassing):
    d = [float(x) for x in sieveSizes]
    p = [float(x) for x in percentPassing]
    if len(d) != len(p) or len(d) < 2:
        raise ValueError('sieveSizes and percentPassing must have the same length >= 2')
    if not all(x > 0 and math.isfinite(x) for x in d) or any(b <= a for a, b in zip(d, d[1:])):
        raise ValueError('sieveSizes = %r must be finite, > 0 and increasing' % (d,))
    if any(b < a for a, b in zip(p, p[1:])) or abs(p[0]) > 1e-12 or abs(p[-1] - 100) > 1e-9:
        raise ValueError('percentPassing = %r must rise from 0 to 100' % (p,))
    return d, p


def sizesFromGradation(sieveSizes, percentPassing, totalMass=None, n=None, density=2650., seed=0,
                       volumeFactor=math.pi / 6):
    """Equivalent diameters [m] of particles drawn so that their mass follows a gradation curve.

    The curve, percent passing by mass at each sieve size [m], is taken log-linear between sieves
    (mass uniform in log d inside each interval), from 0 % at the smallest sieve to 100 % at the
    largest. The number of particles per interval is its mass share over its mean particle mass, and
    inside an interval log d has density proportional to d^-3 (equal mass per log d).

    :param totalMass: draw until the drawn mass reaches it [kg] (the last particle crosses it), or
    :param n: draw exactly n particles (give one of the two).
    :param density: solid density [kg/m^3]; particle mass = density * volumeFactor * d^3.
    :param seed: random seed.
    :returns: list of diameters [m], largest first.

    >>> d = sizesFromGradation([2e-3, 4e-3, 8e-3], [0, 40, 100], n=500, seed=1)
    >>> len(d), min(d) >= 2e-3, max(d) <= 8e-3
    (500, True, True)
    """
    d, p = _checkCurve(sieveSizes, percentPassing)
    if (totalMass is None) == (n is None):
        raise ValueError('give exactly one of totalMass [kg] and n')
    if not (density > 0 and math.isfinite(density)):
        raise ValueError('density = %r must be finite and > 0' % (density,))
    rng = random.Random(seed)
    c = density * volumeFactor
    intervals = []  # (log d0, log d1, expected number share)
    for i in range(len(d) - 1):
        share = (p[i + 1] - p[i]) / 100
        if share <= 0:
            continue
        x0, x1 = math.log(d[i]), math.log(d[i + 1])
        meanMass = c * (x1 - x0) / ((math.exp(-3 * x0) - math.exp(-3 * x1)) / 3)
        intervals.append((x0, x1, share / meanMass))
    cum = []
    t = 0.
    for iv in intervals:
        t += iv[2]
        cum.append(t)

    def one():
        k = min(bisect.bisect_left(cum, rng.random() * t), len(intervals) - 1)
        x0, x1, _ = intervals[k]
        u = rng.random()
        a0, a1 = math.exp(-3 * x0), math.exp(-3 * x1)
        return math.exp(-math.log(a0 - u * (a0 - a1)) / 3)

    out = []
    if n is not None:
        if not (isinstance(n, int) and n >= 0):
            raise ValueError('n = %r must be an integer >= 0' % (n,))
        out = [one() for _ in range(n)]
    else:
        if not (totalMass > 0 and math.isfinite(totalMass)):
            raise ValueError('totalMass = %r must be finite and > 0' % (totalMass,))
        m = 0.
        while m < totalMass:
            x = one()
            out.append(x)
            m += c * x ** 3
    out.sort(reverse=True)
    return out


def gradation(diameters, sieveSizes):
    """Percent passing by mass [%] of a sample of equivalent diameters [m] at each sieve size [m]:
    the mass share of the particles with d <= sieve (mass proportional to d^3).

    >>> gradation([1e-3, 2e-3], [1.5e-3, 3e-3])   # 1/(1+8) of the mass is below 1.5 mm
    [11.11111111111111, 100.0]
    """
    m = [x ** 3 for x in diameters]
    total = sum(m)
    if not total > 0:
        raise ValueError('gradation: empty sample')
    return [100. * sum(mi for x, mi in zip(diameters, m) if x <= s) / total for s in sieveSizes]


def randomOrientation(rng):
    """A uniformly distributed rotation (Shoemake's method) from a random.Random.

    >>> q = randomOrientation(random.Random(0))
    """
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    q = Quaternion(a * math.cos(2 * math.pi * u2), a * math.sin(2 * math.pi * u2),
                   b * math.sin(2 * math.pi * u3), b * math.cos(2 * math.pi * u3))
    q.normalize()
    return q


def _checkAngularity(angularity):
    if not (isinstance(angularity, int) and not isinstance(angularity, bool) and 0 <= angularity <= 4):
        raise ValueError('angularity = %r must be an integer level 0..4 (0: smooth particles)' % (angularity,))
    return angularity


def randomPacking(shapes, sizes, box, seed=0, material=-1, cylinder=None, maxAttempts=2000,
                  returnPlacement=False, shapeIds=None, angularity=0):
    """Place particles at random without overlap inside a box, largest first; YADE bodies.

    :param shapes: a ShapeLibrary (each particle draws a shape, equally likely) or a list of
        PolyEllipsoid (particle i gets shapes[i % len]); any size, rescaled.
    :param sizes: equivalent diameters [m], one per particle.
    :param box: (lo, hi) corners [m]: every particle's exact AABB lies inside.
    :param cylinder: None, or (axisX, axisY, radius) [m]: also inside that vertical (z) cylinder
        (conservative: the centre's distance to the axis plus the largest semi-axis).
    :param maxAttempts: random positions tried per particle before giving up (ValueError).
    :param material: as for ``body()``.
    :param returnPlacement: also return [(shape, pos, ori)] (shape frame pose).
    :param shapeIds: a list that receives each returned particle's shape id, in order: its id in the
        ShapeLibrary, or its index in the list of shapes (e.g. for vtk.writeSurfaces' shapeIds).
    :param angularity: 0 (default): smooth poly-ellipsoids; 1..4: each particle is the
        AngularPolyEllipsoid of that mesh level inscribed in its shape, scaled so that the polyhedron
        has the equivalent diameter asked for (placed without overlap of the circumscribing smooth
        shapes, which holds the polyhedra apart too).

    Overlaps are rejected with a grid of bounding spheres (the largest semi-axis bounds the shape
    around its geometric centre), then the exact AABBs, then the exact contact test (a pair whose
    contact did not converge counts as overlapping).

    >>> bodies = randomPacking(pebbleShapes(10), [2e-3] * 10, ((0, 0, 0), (.02, .02, .02)))
    >>> ids = O.bodies.append(bodies)
    """
    angularity = _checkAngularity(angularity)
    rng = random.Random(seed)
    lo, hi = Vector3(box[0]), Vector3(box[1])
    if not all(hi[k] > lo[k] for k in range(3)):
        raise ValueError('box = %r: hi must exceed lo on every axis' % (box,))
    if isinstance(shapes, ShapeLibrary):
        def pick(i):
            return shapes.draw(rng)
    else:
        shapes = list(shapes)
        if not shapes:
            raise ValueError('shapes is empty')

        def pick(i):
            return i % len(shapes), shapes[i % len(shapes)]
    order = sorted(range(len(sizes)), key=lambda i: -sizes[i])
    picked = [pick(i) for i in range(len(sizes))]
    if angularity:
        # the smooth shape whose inscribed polyhedron has the equivalent diameter asked for
        chosen = []
        for i, (_, sh) in enumerate(picked):
            unit = scaledShape(sh, sizes[i])
            k = unit.equivalentRadius / AngularPolyEllipsoid(unit.semiAxes, angularity).equivalentRadius
            chosen.append(PolyEllipsoid(tuple(k * a for a in unit.semiAxes)))
    else:
        chosen = [scaledShape(sh, sizes[i]) for i, (_, sh) in enumerate(picked)]
    if shapeIds is not None:
        shapeIds.extend(k for k, _ in picked)
    if not chosen:
        return ([], []) if returnPlacement else []
    cell = 2 * max(s.maxSemiAxis for s in chosen)
    grid = {}
    placed = [None] * len(sizes)

    def key(p):
        return tuple(int(math.floor((p[k] - lo[k]) / cell)) for k in range(3))

    for i in order:
        s = chosen[i]
        R = s.maxSemiAxis
        ok = False
        for _ in range(maxAttempts):
            q = randomOrientation(rng)
            bmin, bmax = s.aabb(q)
            span = bmax - bmin
            if any(span[k] > hi[k] - lo[k] for k in range(3)):
                raise ValueError('particle of diameter %g does not fit in the box' % sizes[i])
            pos = Vector3(*[lo[k] - bmin[k] + rng.random() * (hi[k] - lo[k] - span[k]) for k in range(3)])
            if cylinder is not None:
                cx, cy, cr = cylinder
                if math.hypot(pos[0] - cx, pos[1] - cy) + R > cr:
                    continue
            amin, amax = pos + bmin, pos + bmax
            k0 = key(pos)
            clash = False
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        for j in grid.get((k0[0] + dx, k0[1] + dy, k0[2] + dz), ()):
                            sj, pj, qj, jmin, jmax = placed[j]
                            if (pos - pj).norm() >= R + sj.maxSemiAxis:
                                continue
                            if any(amin[k] > jmax[k] or jmin[k] > amax[k] for k in range(3)):
                                continue
                            c = contact(s, pos, q, sj, pj, qj)
                            if c is not None:
                                clash = True
                                break
                        if clash:
                            break
                    if clash:
                        break
                if clash:
                    break
            if clash:
                continue
            placed[i] = (s, pos, q, amin, amax)
            grid.setdefault(k0, []).append(i)
            ok = True
            break
        if not ok:
            n = sum(1 for x in placed if x is not None)
            raise ValueError('randomPacking: placed %d of %d particles; no room found for a particle of '
                             'diameter %g after %d attempts (enlarge the box)' % (n, len(sizes), sizes[i], maxAttempts))
    if angularity:
        placed = [(AngularPolyEllipsoid(s.semiAxes, angularity), p, q, a, b) for s, p, q, a, b in placed]
    bodies = [body(s, material, pos=p, ori=q) for s, p, q, _, _ in placed]
    if returnPlacement:
        return bodies, [(s, p, q) for s, p, q, _, _ in placed]
    return bodies
