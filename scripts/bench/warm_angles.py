"""How far a contact normal turns in one step of the engine benchmark's deposition: the angle
between a PE-PE contact's normal at one step and at the next, which is how far the warm start of the
next contact solve lies from its answer (bench_contact's warm rows draw it log-uniform from 1e-6 to
1e-2 rad).

The scene is bench_engine's (a column of pebbles falling into a box under strong gravity, N = 1000
by default); every `every` steps of a `settle`-second run, the normals of two consecutive steps are
compared for every pair in contact at both. Prints the fraction of turns per decade, writes
build/bench/warm_angles.csv, exits 0. About 80 s.

With --solves K, it also re-solves each pair sampled at three consecutive steps (K samples of
three steps, `every` steps apart, from simulated time --from on) with polyellipsoid.contact,
started from the previous step's normal, as the engine does, and from the normal extrapolated
linearly from the two previous steps (2 n_k - n_(k-1), which the engine does not do), and prints
how far each start lies from the answer and how many Newton iterations the solve took.

Run: /usr/bin/python3 scripts/bench/warm_angles.py [--n 1000] [--settle 0.16] [--every 100]
                                                   [--solves 6 --from 0.16]
"""
import argparse
import collections
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_engine as be  # noqa: E402  (its scene, and the polyellipsoid/yade imports)

pe, O, Vector3 = be.pe, be.O, be.Vector3


def chord(a, b):
    """|a - b| for two unit vectors: the angle between them [rad], for the small angles here."""
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def normalsByPair():
    """{(id1, id2): unit normal} of the PE-PE contacts now."""
    c = pe.contacts()
    isPe = {}
    out = {}
    for i1, i2, n in zip(c['id1'], c['id2'], c['normal']):
        for i in (i1, i2):
            if i not in isPe:
                isPe[i] = pe.isPolyEllipsoid(O.bodies[int(i)])
        if isPe[i1] and isPe[i2]:
            out[(int(i1), int(i2))] = n
    return out


def solveSamples(samples, every):
    """Newton iterations of polyellipsoid.contact for the PE-PE pairs in contact at three consecutive
    steps, from the previous normal and from the extrapolated one: {start: (Counter of iterations,
    sorted start errors [rad])}."""
    out = {'previous normal': (collections.Counter(), []), 'extrapolated': (collections.Counter(), [])}
    for _ in range(samples):
        O.run(every, True)
        n0 = normalsByPair()
        O.run(1, True)
        n1 = normalsByPair()
        O.run(1, True)
        n2 = normalsByPair()
        for k, answer in n2.items():
            if k not in n1 or k not in n0:
                continue
            b1, b2 = O.bodies[k[0]], O.bodies[k[1]]
            (p1, q1), (p2, q2) = pe.shapePose(b1), pe.shapePose(b2)
            last, prev = Vector3(*n1[k]), Vector3(*n0[k])
            for name, w in (('previous normal', last), ('extrapolated', 2 * last - prev)):
                c = pe.contact(pe.shapeOf(b1), p1, q1, pe.shapeOf(b2), p2, q2, w)
                if c is None:
                    continue
                w = w / w.norm()
                out[name][0][c.iterations] += 1
                out[name][1].append(chord(w, answer))
    for _, errs in out.values():
        errs.sort()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--n', type=int, default=1000)
    ap.add_argument('--settle', type=float, default=0.16, help='simulated time sampled [s]')
    ap.add_argument('--every', type=int, default=100, help='steps between two samples')
    ap.add_argument('--out', default='build/bench')
    ap.add_argument('--solves', type=int, default=0, help='samples of three steps re-solved (0: none)')
    ap.add_argument('--from', dest='start', type=float, default=0.16,
                    help='simulated time at which the re-solved samples start [s]')
    a = ap.parse_args()
    be.scene(a.n, False)
    steps = max(1, int(a.settle / O.dt))
    lo, hi = -12, 0  # decades [1e-12, 1) rad; smaller turns counted in the first
    counts = [0] * (hi - lo)
    total = 0
    done = 0
    while done + 1 < steps:
        run = min(a.every - 1, steps - done - 1)
        if run > 0:
            O.run(run, True)
        before = normalsByPair()
        O.run(1, True)
        after = normalsByPair()
        done += run + 1
        for k, n0 in before.items():
            n1 = after.get(k)
            if n1 is None:
                continue
            d = chord(n0, n1)
            dec = math.floor(math.log10(d)) if d > 0 else lo
            counts[min(hi - 1, max(lo, dec)) - lo] += 1
            total += 1
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, 'warm_angles.csv')
    cum = 0
    median = None
    print('%d samples of a PE-PE contact normal turning in one step (N = %d, %.2f s sampled)' % (total, a.n, a.settle))
    print('%-22s %10s %12s' % ('turn [rad]', 'fraction', 'cumulative'))
    with open(path, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['decade_low_rad', 'decade_high_rad', 'count', 'fraction'])
        for i, c in enumerate(counts):
            lowExp = lo + i
            frac = c / total if total else 0.
            cum += frac
            if median is None and cum >= 0.5:
                median = lowExp
            w.writerow(['%g' % 10. ** lowExp, '%g' % 10. ** (lowExp + 1), c, '%.6f' % frac])
            if c:
                print('%-22s %10.4f %12.4f' % ('[1e%d, 1e%d)' % (lowExp, lowExp + 1), frac, cum))
    if median is not None:
        print('median in [1e%d, 1e%d) rad' % (median, median + 1))
    print('CSV: %s' % path)
    if a.solves > 0:
        more = int(round(a.start / O.dt)) - O.iter
        if more > 0:
            O.run(more, True)
        res = solveSamples(a.solves, a.every)
        print('\nPE-PE solves re-done from t = %.3g s (%d samples of three steps, %d steps apart):'
              % (O.iter * O.dt, a.solves, a.every))
        for name, (its, errs) in res.items():
            t = sum(its.values())
            if not t:
                continue
            print('  start %-16s %6d solves, start error median %.2e rad, 90th percentile %.2e; Newton '
                  'iterations %s' % (name, t, errs[len(errs) // 2], errs[int(0.9 * (len(errs) - 1))],
                                     ', '.join('%d: %.1f %%' % (k, 100. * v / t) for k, v in sorted(its.items()))))
    return 0


if __name__ == '__main__':
    sys.exit(main())
