"""VTK output readable by ParaView: particle surfaces as legacy-format polydata.

Files are written to a temporary name and renamed, so a reader (or an interrupted run) never sees a
half-written file.
"""
import os

from ._yade import Vector3, Quaternion, wrapper
from .body import shapePose
from . import registry


def _atomicWrite(path, text):
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        f.write(text)
    os.replace(tmp, path)


def writeShapes(path, placed, resolution=6):
    """Write surfaces of shapes placed by hand: ``placed`` is a list of (PolyEllipsoid, pos, ori),
    pos the geometric centre [m] and ori the rotation shape -> global. Cell data 'particle' numbers
    them in list order. Returns the path.

    >>> writeShapes('/tmp/one.vtk', [(PolyEllipsoid((1,) * 6), Vector3(0, 0, 0), Quaternion.Identity)])
    '/tmp/one.vtk'
    """
    pts, polys, owner = [], [], []
    for k, (shape, pos, ori) in enumerate(placed):
        verts, tris = shape.mesh(resolution)
        base = len(pts)
        pts.extend(pos + ori * v for v in verts)
        polys.extend((base + a, base + b, base + c) for a, b, c in tris)
        owner.extend([k] * len(tris))
    return _writePolyData(path, pts, polys, {'particle': owner})


def writeSurfaces(path, resolution=6):
    """Write the surface of every poly-ellipsoid body in O.bodies; cell data 'id' is the body id.
    Returns the path.

    >>> writeSurfaces('/tmp/particles.vtk')
    '/tmp/particles.vtk'
    """
    bodies = wrapper.Omega().bodies
    pts, polys, ids = [], [], []
    from .engine import sceneShapes
    for bid, shape in sorted(sceneShapes().items()):
        pos, ori = shapePose(bodies[bid], shape)
        verts, tris = shape.mesh(resolution)
        base = len(pts)
        pts.extend(pos + ori * v for v in verts)
        polys.extend((base + a, base + b, base + c) for a, b, c in tris)
        ids.extend([bid] * len(tris))
    return _writePolyData(path, pts, polys, {'id': ids})


def _writePolyData(path, pts, polys, cellData):
    out = ['# vtk DataFile Version 3.0', 'poly-ellipsoid surfaces', 'ASCII', 'DATASET POLYDATA',
           'POINTS %d double' % len(pts)]
    out.extend('%.17g %.17g %.17g' % (p[0], p[1], p[2]) for p in pts)
    out.append('POLYGONS %d %d' % (len(polys), 4 * len(polys)))
    out.extend('3 %d %d %d' % t for t in polys)
    out.append('CELL_DATA %d' % len(polys))
    for name, values in cellData.items():
        out.append('SCALARS %s int 1' % name)
        out.append('LOOKUP_TABLE default')
        out.extend(str(v) for v in values)
    _atomicWrite(path, '\n'.join(out) + '\n')
    return path
