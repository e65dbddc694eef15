"""VTK output readable by ParaView: particle surfaces and the contact network as legacy-format
polydata.

Files are written to a temporary name and renamed, so a reader (or an interrupted run) never sees a
half-written file.
"""
import os

from ._yade import Vector3, wrapper
from .body import shapePose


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


def writeSurfaces(path, resolution=6, shapeIds=None):
    """Write the surface of every poly-ellipsoid body in O.bodies. Cell data (per triangle, of the
    particle it belongs to): 'id' the body id, 'velocity' its centroid velocity [m/s] and, given
    ``shapeIds`` ({body id: shape id}, e.g. numbers in a ShapeLibrary), 'shapeId' (-1 for a body
    not in it). Returns the path.

    >>> writeSurfaces('/tmp/particles.vtk')
    '/tmp/particles.vtk'
    """
    import numpy as np
    bodies = wrapper.Omega().bodies
    from .engine import sceneShapes
    items = sorted(sceneShapes().items())
    pts, polys, ids, vel, sid = [], [], [], [], []
    base = 0
    for bid, shape in items:
        b = bodies[bid]
        pos, ori = shapePose(b, shape)
        verts, tris = shape.mesh(resolution)
        # the rotation applied as a matrix to all vertices at once: one numpy product per particle
        R = ori.toRotationMatrix()
        R = np.array([[R[i, j] for j in range(3)] for i in range(3)])
        V = np.array([(v[0], v[1], v[2]) for v in verts])
        pts.append(V @ R.T + np.array([pos[0], pos[1], pos[2]]))
        polys.append(np.array(tris, dtype=np.int64) + base)
        base += len(verts)
        # a particle's cell data is one value repeated over its triangles: formatted once
        n = len(tris)
        v = b.state.vel
        ids.append(('%d\n' % bid) * n)
        vel.append(('%.17g %.17g %.17g\n' % (v[0], v[1], v[2])) * n)
        if shapeIds is not None:
            sid.append(('%d\n' % int(shapeIds.get(bid, -1))) * n)

    def stack(blocks, shape, dtype):
        return np.concatenate(blocks) if blocks else np.zeros(shape, dtype=dtype)
    cellData = {'id': _Formatted('int', ''.join(ids)), 'velocity': _Formatted('vector', ''.join(vel))}
    if shapeIds is not None:
        cellData['shapeId'] = _Formatted('int', ''.join(sid))
    return _writePolyData(path, stack(pts, (0, 3), float), stack(polys, (0, 3), np.int64), cellData)


def _isParticle(b):
    # a GridNode is a Sphere to YADE but a membrane node here: a boundary
    sh = b.shape
    return isinstance(sh, wrapper.Sphere) and not isinstance(sh, wrapper.GridNode)


def writeContacts(path, label='polyEllipsoidEngine', boundaries=False):
    """Write the contact network of the engine ``label``: one line per force-carrying contact
    between two particles (poly-ellipsoids or YADE spheres), from the centroid of the first to the
    centroid of the second (in a periodic cell, of its image that touches the first: a line may
    stick out of the cell). With ``boundaries``, also the contacts with walls, boxes, facets and
    grid nodes, drawn from the particle's centroid to the contact point. Cell data: 'normalForce'
    and 'shearForce' magnitudes [N], 'id1', 'id2' the body ids, 'boundary' (1 for a boundary
    contact). Returns the path.

    >>> writeContacts('/tmp/contacts.vtk')
    '/tmp/contacts.vtk'
    """
    from .engine import contacts, norms, sceneShapes
    bodies = wrapper.Omega().bodies
    c = contacts(label)
    pe = sceneShapes()
    fnAll, fsAll = norms(c['normalForce']), norms(c['shearForce'])
    carrying = fnAll > 0
    i1s, i2s = c['id1'][carrying].tolist(), c['id2'][carrying].tolist()
    cps, ds = c['contactPoint'][carrying].tolist(), c['centroidVector'][carrying].tolist()
    fns, fss = fnAll[carrying].tolist(), fsAll[carrying].tolist()
    kind = {}

    def particle(i):
        if i not in kind:
            kind[i] = i in pe or (i < len(bodies) and _isParticle(bodies[i]))  # a sheet's ids are above
        return kind[i]
    pts, lines = [], []
    data = {'normalForce': [], 'shearForce': [], 'id1': [], 'id2': [], 'boundary': []}
    for i1, i2, cp, fn, fs, d in zip(i1s, i2s, cps, fns, fss, ds):
        p1, p2 = particle(i1), particle(i2)
        if p1 and p2:
            a = bodies[i1].state.pos
            b = a + Vector3(*d)
        elif boundaries and (p1 or p2):
            a, b = bodies[i1 if p1 else i2].state.pos, Vector3(*cp)
        else:
            continue
        lines.append((len(pts), len(pts) + 1))
        pts.extend((a, b))
        data['normalForce'].append(fn)
        data['shearForce'].append(fs)
        data['id1'].append(i1)
        data['id2'].append(i2)
        data['boundary'].append(0 if p1 and p2 else 1)
    return _writePolyData(path, pts, lines, data, title='poly-ellipsoid contact network', kind='LINES')


class _Formatted:
    """Cell data already formatted: kind 'int', 'double' or 'vector', text one value a line."""

    def __init__(self, kind, text):
        self.kind, self.text = kind, text


def _isArray(values):
    return hasattr(values, 'dtype') and hasattr(values, 'ndim')


def _rows(fmt, array):
    # one %-format over the whole array: the per-row loop stays in C
    flat = array.ravel().tolist()
    return (fmt * len(array)) % tuple(flat) if len(array) else ''


def _cellArray(name, values):
    if isinstance(values, _Formatted):
        head = {'int': ['SCALARS %s int 1' % name, 'LOOKUP_TABLE default'],
                'double': ['SCALARS %s double 1' % name, 'LOOKUP_TABLE default'],
                'vector': ['VECTORS %s double' % name]}[values.kind]
        return head + [values.text]
    if _isArray(values):
        import numpy as np
        if values.ndim == 2:
            return ['VECTORS %s double' % name, _rows('%.17g %.17g %.17g\n', values)]
        if np.issubdtype(values.dtype, np.integer):
            return ['SCALARS %s int 1' % name, 'LOOKUP_TABLE default', _rows('%d\n', values)]
        return ['SCALARS %s double 1' % name, 'LOOKUP_TABLE default', _rows('%.17g\n', values)]
    if values and not isinstance(values[0], (int, float)):
        out = ['VECTORS %s double' % name]
        out.extend('%.17g %.17g %.17g' % (v[0], v[1], v[2]) for v in values)
        return out
    if all(isinstance(v, int) for v in values):
        out = ['SCALARS %s int 1' % name, 'LOOKUP_TABLE default']
        out.extend(str(v) for v in values)
        return out
    out = ['SCALARS %s double 1' % name, 'LOOKUP_TABLE default']
    out.extend('%.17g' % v for v in values)
    return out


def _writePolyData(path, pts, cells, cellData, title='poly-ellipsoid surfaces', kind='POLYGONS'):
    """pts: a sequence of 3-vectors or an (n, 3) numpy array; cells: index tuples or an (m, k)
    integer array; cellData: name -> a list, or a numpy array (1-d: scalars, (m, 3): vectors)."""
    out = ['# vtk DataFile Version 3.0', title, 'ASCII', 'DATASET POLYDATA', 'POINTS %d double' % len(pts)]
    if _isArray(pts):
        out.append(_rows('%.17g %.17g %.17g\n', pts))
    else:
        out.extend('%.17g %.17g %.17g' % (p[0], p[1], p[2]) for p in pts)
    if _isArray(cells):
        k = cells.shape[1] if cells.ndim == 2 else 0
        out.append('%s %d %d' % (kind, len(cells), (k + 1) * len(cells)))
        out.append(_rows(' '.join(['%d'] * (k + 1)) + '\n', _withCounts(cells)))
    else:
        out.append('%s %d %d' % (kind, len(cells), sum(len(t) + 1 for t in cells)))
        out.extend(' '.join(str(x) for x in (len(t),) + tuple(t)) for t in cells)
    out.append('CELL_DATA %d' % len(cells))
    for name, values in cellData.items():
        out.extend(_cellArray(name, values))
    # blocks made by _rows end in a newline already: no empty line between them and the next
    text = '\n'.join(x[:-1] if x.endswith('\n') else x for x in out) + '\n'
    _atomicWrite(path, text)
    return path


def _withCounts(cells):
    import numpy as np
    return np.hstack([np.full((len(cells), 1), cells.shape[1], dtype=cells.dtype), cells])
