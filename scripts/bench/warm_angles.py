"""How far a contact normal turns in one step of the engine benchmark's deposition: the angle
between a PE-PE contact's normal at one step and at the next, which is how far the warm start of the
next contact solve lies from its answer (bench_contact's warm rows draw it log-uniform from 1e-6 to
1e-2 rad).

The scene is bench_engine's (a column of pebbles falling into a box under strong gravity, N = 1000
by default); every `every` steps of a `settle`-second run, the normals of two consecutive steps are
compared for every pair in contact at both. Prints the fraction of turns per decade, writes
build/bench/warm_angles.csv, exits 0. About 80 s.

Run: /usr/bin/python3 scripts/bench/warm_angles.py [--n 1000] [--settle 0.16] [--every 100]
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_engine as be  # noqa: E402  (its scene, and the polyellipsoid/yade imports)

pe, O = be.pe, be.O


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


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--n', type=int, default=1000)
    ap.add_argument('--settle', type=float, default=0.16, help='simulated time sampled [s]')
    ap.add_argument('--every', type=int, default=100, help='steps between two samples')
    ap.add_argument('--out', default='build/bench')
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
            d = math.sqrt(sum((x - y) ** 2 for x, y in zip(n0, n1)))  # chord = angle here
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
    return 0


if __name__ == '__main__':
    sys.exit(main())
