"""Shows poly-ellipsoid particles: prints their mass properties and writes their surfaces to VTK.

Run: make demo   (or /usr/bin/python3 scripts/demo.py --out build/demo, or yade -n -x scripts/demo.py)
"""
import argparse
import math
import os
import sys

# Under `yade -x` __file__ names yade's launcher: take this script's own path from its code.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys._getframe().f_code.co_filename)), '..', 'py'))
import polyellipsoid as pe  # noqa: E402
from polyellipsoid import vtk  # noqa: E402
from yade.minieigenHP import Vector3, Quaternion  # noqa: E402

SHAPES = [
    ('sphere', (1, 1, 1, 1, 1, 1)),
    ('ellipsoid', (1.5, 1.5, 1, 1, .6, .6)),
    ('pebble', (1, .7, .6, .5, .5, .35)),
    ('egg', (1.4, .8, .8, .8, .8, .8)),
    ('half-dome', (1, 1, 1, 1, 1, .02)),
    ('disc', (1, 1, 1, 1, .05, .05)),
    ('needle', (1, 1, .1, .1, .1, .1)),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--out', default='build/demo', help='output folder')
    args, _ = ap.parse_known_args()
    os.makedirs(args.out, exist_ok=True)
    print('%-10s %-32s %9s %9s %9s %28s %7s %12s' % ('name', 'semi-axes', 'volume', 'area', 'sphericity',
                                                    'principal inertia (rho=1)', 'AR', 'centroid'))
    placed = []
    for k, (name, axes) in enumerate(SHAPES):
        s = pe.PolyEllipsoid(axes)
        I = s.principalInertia
        ar = s.aspectRatios
        print('%-10s %-32s %9.5f %9.5f %9.5f %9.5f %9.5f %9.5f %7.3f %12s' % (
            name, str(axes), s.volume, s.surfaceArea, s.sphericity, I[0], I[1], I[2], ar[0],
            '(%.3f,%.3f,%.3f)' % tuple(s.centroid)))
        q = Quaternion(Vector3(1, 1, 0).normalized(), 0.4 * k)
        placed.append((s, Vector3(3.2 * k, 0, 0), q))
    path = vtk.writeShapes(os.path.join(args.out, 'shapes.vtk'), placed, resolution=12)
    print('wrote %s: %d particle surfaces (open in ParaView)' % (path, len(placed)))


if __name__ == '__main__':
    main()
