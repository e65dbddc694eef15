"""A flexible cylindrical membrane of YADE PFacets (yade.gridpfacet) around a sample, with what a
triaxial test reads off it.

The membrane is a triangulated cylinder: rings of GridNodes (each ring turned half a segment from
the one below, so the triangles are nearly equilateral), GridConnections along every triangle edge
(its own elasticity: YADE's cohesive node-to-node law) and a PFacet on every triangle. Particles touch
the PFacets through the poly-ellipsoid engine, which hands their forces to the nodes and applies the
confining pressure (polyellipsoid.setMembranePressure) in compiled code. The axis is vertical (z).

``elasticMembrane`` makes the same mesh as the engine's own thin elastic sheet instead
(constant-strain triangles in compiled code, no YADE bodies at all, no InteractionLoop needed);
it offers the same read-outs (``SheetMembrane``).

The nodes' mutual links need YADE's InteractionLoop with GridNode functors in O.engines before
the membrane is made (gridConnection makes the links at once), e.g.::

    O.engines = [ForceResetter(),
                 InteractionLoop([Ig2_GridNode_GridNode_GridNodeGeom6D()],
                                 [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True)],
                                 [Law2_ScGeom6D_CohFrictPhys_CohesionMoment()]),
                 pe.Engine(), NewtonIntegrator(damping=.3)]
    m = membrane.cylindricalMembrane((0, 0, 0), 0.012, 0.05, nCirc=24, thickness=3e-4,
                                     sheetStiffness=400, nodeMass=1e-4, facetMaterial=memMat)
"""
import math

from ._yade import wrapper, Vector3

__all__ = ['Membrane', 'cylindricalMembrane', 'nodeMaterial', 'MEMBRANE_FUNCTORS', 'SheetMembrane',
           'elasticMembrane', 'sheetOf', 'SHEET_FIRST_ID']


def MEMBRANE_FUNCTORS():
    """The InteractionLoop functor lists a membrane's node links need: (ig2s, ip2s, law2s).

    >>> ig, ip, law = MEMBRANE_FUNCTORS(); O.engines = [ForceResetter(), InteractionLoop(ig, ip, law), ...]
    """
    return ([wrapper.Ig2_GridNode_GridNode_GridNodeGeom6D()],
            [wrapper.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)],
            [wrapper.Law2_ScGeom6D_CohFrictPhys_CohesionMoment()])


def nodeMaterial(young, label='membraneNodes'):
    """The CohFrictMat of a membrane's nodes: links that never break, no moments [young: Pa].

    >>> mat = nodeMaterial(1e7)
    """
    if not (math.isfinite(young) and young > 0):
        raise ValueError('nodeMaterial: young = %r must be > 0' % (young,))
    return wrapper.CohFrictMat(young=young, poisson=0.3, density=1., frictionAngle=0., normalCohesion=1e300,
                               shearCohesion=1e300, momentRotationLaw=False, isCohesive=True, label=label)


class Membrane:
    """The bodies of a membrane and its geometry now.

    Attributes: ``nodes`` (O.bodies ids, ring by ring, bottom first), ``rings`` (lists of node ids),
    ``connections``, ``pfacets`` (ids), ``triangles`` (node-id triples of the PFacets),
    ``thickness`` [m] (twice the PFacet radius), ``centre`` (x, y of the axis) [m].
    Made by ``cylindricalMembrane``.

    >>> m = cylindricalMembrane((0, 0, 0), 0.01, 0.04, 24, 2e-4, 100., 1e-5, sheetMat)
    >>> pe.setMembranePressure(m.pfacets, 100e3)
    """

    def __init__(self, rings, connections, pfacets, triangles, thickness, centre):
        self.rings = rings
        self.nodes = [i for r in rings for i in r]
        self.connections = connections
        self.pfacets = pfacets
        self.triangles = triangles
        self.thickness = thickness
        self.centre = centre

    def _radial(self, p):
        return p[0] - self.centre[0], p[1] - self.centre[1]

    def nodeRadii(self):
        """Distance of each node from the axis [m], in ``nodes`` order.

        >>> rMax = max(m.nodeRadii())
        """
        O = wrapper.Omega()
        out = []
        for i in self.nodes:
            x, y = self._radial(O.bodies[i].state.pos)
            out.append(math.hypot(x, y))
        return out

    def innerRadius(self):
        """Mean radius of the membrane's inner surface (nodes' mean radius less half the thickness) [m].

        >>> R = m.innerRadius()
        """
        r = self.nodeRadii()
        return sum(r) / len(r) - 0.5 * self.thickness

    def _triangleAreas(self):
        """Per PFacet now: its area vector (node winding, outward) [m^2] and its centroid's offset
        from the axis (x, y) [m]."""
        O = wrapper.Omega()
        for t in self.triangles:
            p = [O.bodies[i].state.pos for i in t]
            cx, cy = self._radial((p[0] + p[1] + p[2]) / 3.)
            yield 0.5 * (p[1] - p[0]).cross(p[2] - p[0]), cx, cy

    def lateralArea(self):
        """Area of the inner surface projected on the cylinder [m^2]: sum over the triangles of their
        outward area vectors dotted with the radial direction, scaled by the inner radius over the
        node radius. A wrinkled membrane has more surface than that, but a uniform pressure (and the
        stress on the sample) acts through the projection only.

        >>> A = m.lateralArea()
        """
        a = 0.
        for av, cx, cy in self._triangleAreas():
            r = math.hypot(cx, cy)
            if r > 0:
                a += (av[0] * cx + av[1] * cy) / r
        rn = self.innerRadius() + 0.5 * self.thickness
        return abs(a) * (rn - 0.5 * self.thickness) / rn

    def volume(self):
        """Volume inside the membrane's inner surface between its end rings [m^3].

        By the divergence theorem with the field (x, y, 0)/2 (divergence 1, tangent to the end caps),
        the node surface encloses sum over triangles of area vector . (x, y, 0)/2 at the centroid
        (exact for flat triangles); the inner surface lies half a thickness further in.

        >>> V = m.volume()
        """
        v = sum(0.5 * (a[0] * cx + a[1] * cy) for a, cx, cy in self._triangleAreas())
        return abs(v) - 0.5 * self.thickness * self.lateralArea()

    def height(self):
        """Distance between the mean heights of the top and bottom rings [m].

        >>> H = m.height()
        """
        O = wrapper.Omega()
        z = [sum(O.bodies[i].state.pos[2] for i in r) / len(r) for r in (self.rings[0], self.rings[-1])]
        return z[1] - z[0]

    def contactStress(self, contacts):
        """Mean radial stress the particles exert on the membrane [Pa], compression positive: the
        outward radial components of the PFacet contact forces over the lateral area.
        ``contacts`` is polyellipsoid.contacts() (a PFacet is a contact's id1).

        >>> s = m.contactStress(pe.contacts())
        """
        import numpy as np
        on = np.isin(contacts['id1'], np.asarray(self.pfacets, dtype=np.int64))
        total = 0.
        # in contact order, as Python floats: the sum is the bits of a loop over all contacts
        for f, x in zip(contacts['force'][on].tolist(), contacts['contactPoint'][on].tolist()):
            rx, ry = self._radial(x)
            r = math.hypot(rx, ry)
            if r > 0:
                total -= (f[0] * rx + f[1] * ry) / r  # force on the particle points inward
        return total / self.lateralArea()

    def writeVtk(self, path):
        """Write the membrane's PFacet triangles (node centres) as ParaView-readable legacy VTK, with
        cell data 'pfacet' (O.bodies id) and 'radius' (the triangle centroid's distance from the
        axis) [m]. Written to a temporary name and renamed. Returns path.

        >>> m.writeVtk('out/membrane-0001.vtk')
        """
        from . import vtk
        O = wrapper.Omega()
        index = {n: k for k, n in enumerate(self.nodes)}
        pts = [O.bodies[n].state.pos for n in self.nodes]
        cells = [tuple(index[n] for n in t) for t in self.triangles]
        radius = []
        for t in self.triangles:
            c = sum((pts[index[n]] for n in t), Vector3(0, 0, 0)) / 3.
            radius.append(math.hypot(*self._radial(c)))
        return vtk._writePolyData(path, pts, cells, {'pfacet': list(self.pfacets), 'radius': radius},
                                  title='poly-ellipsoid membrane')

    def outside(self, particleIds, zBottom, zTop):
        """(radially, axially): how many of the particles have their centroid beyond the membrane's
        largest node radius, or below zBottom / above zTop [m] (the platens).

        >>> escaped, passed = m.outside(grainIds, 0., H)
        """
        O = wrapper.Omega()
        rMax = max(self.nodeRadii())
        radially = axially = 0
        for i in particleIds:
            p = O.bodies[i].state.pos
            x, y = self._radial(p)
            if math.hypot(x, y) > rMax:
                radially += 1
            if not zBottom <= p[2] <= zTop:
                axially += 1
        return radially, axially


def cylindricalMembrane(base, radius, height, nCirc, thickness, sheetStiffness, nodeMass, facetMaterial,
                        color=(0.6, 0.6, 0.8)):
    """Make a membrane and add it to O.bodies.

    :param base: centre of the bottom ring (Vector3 or 3 numbers) [m]; the axis is +z.
    :param radius: radius of the inner surface (where the particles touch) [m].
    :param height: height between the bottom and top rings [m]; rounded to whole rows of triangles.
    :param nCirc: nodes per ring (>= 6).
    :param thickness: membrane thickness [m]: twice the PFacet (and node) radius.
    :param sheetStiffness: in-plane stiffness of the sheet, Young's modulus times thickness [N/m]
        (latex 0.3 mm thick: about 400 N/m); sets the links' Young's modulus.
    :param nodeMass: mass of each node [kg] (the sheet's mass is set here, not from a density, so
        that the membrane does not limit the time step: give at least a small particle's mass).
    :param facetMaterial: the FrictMat the particles meet on the PFacets.
    :returns: a Membrane.

    >>> m = cylindricalMembrane((0, 0, 0), 0.012, 0.05, 24, 3e-4, 400., 1e-4, memMat)
    """
    from yade import gridpfacet
    O = wrapper.Omega()
    for name, v in (('radius', radius), ('height', height), ('thickness', thickness),
                    ('sheetStiffness', sheetStiffness), ('nodeMass', nodeMass)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError('cylindricalMembrane: %s = %r must be > 0' % (name, v))
    if int(nCirc) != nCirc or nCirc < 6:
        raise ValueError('cylindricalMembrane: nCirc = %r must be an integer >= 6' % (nCirc,))
    if not isinstance(facetMaterial, wrapper.FrictMat):
        raise ValueError('cylindricalMembrane: facetMaterial must be a FrictMat, not %s' % type(facetMaterial).__name__)
    nCirc = int(nCirc)
    base = Vector3(*base)
    r = 0.5 * thickness
    R = radius + r  # node centres
    side = 2 * R * math.sin(math.pi / nCirc)
    nRows = max(1, int(round(height / (side * math.sqrt(3) / 2))))
    dz = height / nRows
    # A link of an equilateral triangular net of bars of stiffness k has a sheet of stiffness
    # (Young's modulus times thickness) 2 k / sqrt(3); the bar's k is E pi r^2 / L.
    k = math.sqrt(3) / 2 * sheetStiffness
    young = k * side / (math.pi * r * r)
    if facetMaterial.id < 0:
        O.materials.append(facetMaterial)
    nodeMat = nodeMaterial(young)
    O.materials.append(nodeMat)
    rings = []
    for j in range(nRows + 1):
        ring = []
        for i in range(nCirc):
            a = 2 * math.pi * (i + 0.5 * j) / nCirc
            p = base + Vector3(R * math.cos(a), R * math.sin(a), j * dz)
            ring.append(O.bodies.append(gridpfacet.gridNode(p, r, wire=False, fixed=False, material=nodeMat,
                                                            color=color)))
        rings.append(ring)
    connections, pfacets, triangles = [], [], []
    links = set()

    def link(a, b):
        key = (min(a, b), max(a, b))
        if key not in links:
            links.add(key)
            connections.append(O.bodies.append(gridpfacet.gridConnection(a, b, r, color=color, material=facetMaterial)))

    for ring in rings:
        for i in range(nCirc):
            link(ring[i], ring[(i + 1) % nCirc])
    for j in range(nRows):
        lo, hi = rings[j], rings[j + 1]
        for i in range(nCirc):
            # hi[i] sits between lo[i] and lo[i+1]
            link(lo[i], hi[i])
            link(lo[(i + 1) % nCirc], hi[i])
    # A PFacet needs the links of its three edges; both triangles wind outward.
    for j in range(nRows):
        lo, hi = rings[j], rings[j + 1]
        for i in range(nCirc):
            for t in ((lo[i], lo[(i + 1) % nCirc], hi[i]), (lo[(i + 1) % nCirc], hi[(i + 1) % nCirc], hi[i])):
                triangles.append(t)
                pfacets.append(O.bodies.append(gridpfacet.pfacet(t[0], t[1], t[2], wire=True, color=color,
                                                                 material=facetMaterial)))
    for i in (n for ring in rings for n in ring):
        b = O.bodies[i]
        b.state.mass = nodeMass
        inertia = 0.4 * nodeMass * r * r
        b.state.inertia = Vector3(inertia, inertia, inertia)
        # Node rotations carry nothing here (no moment law; the PFacets' contacts use the nodes'
        # positions and velocities only).
        b.state.blockedDOFs = 'XYZ'
    # GridConnections only stand for the links: the PFacets are the surface the particles meet.
    for i in connections:
        O.bodies[i].mask = 0
    return Membrane(rings, connections, pfacets, triangles, thickness, (base[0], base[1]))


# The ids a sheet membrane's triangles carry in pe.contacts() (id1): SHEET_FIRST_ID + t, above the
# YADE ids of a scene (attaching refuses a scene with an id at or above it); its nodes are
# SHEET_FIRST_ID + numTriangles + i inside the engine. Not higher: the engine's id -> slot tables
# (a rebind's, the unbalanced force's) are flat, as dense as YADE's ids.
SHEET_FIRST_ID = 1 << 20


class SheetMembrane(Membrane):
    """The engine's own membrane: a thin elastic sheet of constant-strain triangles (sheet stiffness
    Et, Poisson ratio nu) integrated by the engine in compiled code, with no YADE body for any part
    of it. Its end rings are clamped to two platen walls (they move along the axis with them). The
    read-outs of Membrane (innerRadius, lateralArea, volume, height, contactStress, outside,
    writeVtk) work alike; here ``nodes`` and ``rings`` hold node indices of the sheet (not O.bodies
    ids), ``pfacets`` the triangles' ids in pe.contacts() (SHEET_FIRST_ID + t), ``triangles`` node
    index triples, ``sheet`` the compiled ElasticSheet. Made by ``elasticMembrane``.

    >>> m = elasticMembrane((0, 0, 0), 0.01, 0.04, 24, 2e-4, 100., 1e-5, sheetMat, bottom, top)
    >>> m.setPressure(100e3)
    """

    def __init__(self, sheet, nCirc, nRings, thickness, centre, material, walls, label):
        n = sheet.numNodes()
        rings = [list(range(j * nCirc, (j + 1) * nCirc)) for j in range(nRings)]
        Membrane.__init__(self, rings, [], [SHEET_FIRST_ID + t for t in range(sheet.numTriangles())],
                          [tuple(t) for t in sheet.triangles()], thickness, centre)
        assert len(self.nodes) == n
        import numpy as np
        self._triangleArray = np.array(self.triangles, dtype=np.int64).reshape(-1, 3)
        self.sheet = sheet
        self.material = material
        self.walls = walls  # (bottom, top) O.bodies ids
        self.label = label

    def _inScene(self, O):
        """Whether this membrane belongs to the scene O holds (O.reset or a load drops it)."""
        key = 'polyellipsoid.sheet.' + self.label
        return O.tags.has_key(key) and O.tags[key] == self.token

    def _attach(self, core, material):
        """Hands the sheet to a freshly bound engine core (engine.py's bind); material(m, what)
        gives the core's material slot."""
        ids = list(core.ids())
        clamps = []
        for ring, wall in ((self.rings[0], self.walls[0]), (self.rings[-1], self.walls[1])):
            if wall not in ids:
                raise ValueError('sheet membrane: wall %r is not a body of the engine' % (wall,))
            clamps.extend((i, ids.index(wall)) for i in ring)
        core.attachSheet(self.sheet, 0.5 * self.thickness, material(self.material, 'sheet membrane'),
                         SHEET_FIRST_ID, clamps)

    def positions(self):
        """Node positions now (numNodes x 3 numpy array) [m].

        >>> z = m.positions()[:, 2]
        """
        return self.sheet.positions()

    def nodeRadii(self):
        """Distance of each node from the axis [m], in ``nodes`` order.

        >>> rMax = max(m.nodeRadii())
        """
        return self._radii(self.positions()).tolist()

    def _radii(self, x):
        import numpy as np
        return np.hypot(x[:, 0] - self.centre[0], x[:, 1] - self.centre[1])

    def innerRadius(self):
        """Mean radius of the membrane's inner surface (nodes' mean radius less half the thickness) [m].

        >>> R = m.innerRadius()
        """
        return float(self._radii(self.positions()).mean()) - 0.5 * self.thickness

    def _areas(self):
        """(lateral area, volume) of the inner surface [m^2, m^3], as Membrane.lateralArea and
        Membrane.volume, from one copy of the node positions, in numpy."""
        import numpy as np
        x = self.positions()
        t = self._triangleArray
        p0, p1, p2 = x[t[:, 0]], x[t[:, 1]], x[t[:, 2]]
        a = 0.5 * np.cross(p1 - p0, p2 - p0)
        c = (p0 + p1 + p2) / 3.
        cx, cy = c[:, 0] - self.centre[0], c[:, 1] - self.centre[1]
        r = np.hypot(cx, cy)
        radial = a[:, 0] * cx + a[:, 1] * cy
        on = r > 0
        rn = float(self._radii(x).mean())  # the node radius
        inner = abs(float(np.sum(radial[on] / r[on]))) * (rn - 0.5 * self.thickness) / rn
        return inner, abs(float(np.sum(0.5 * radial))) - 0.5 * self.thickness * inner

    def lateralArea(self):
        """Area of the inner surface projected on the cylinder [m^2] (Membrane.lateralArea).

        >>> A = m.lateralArea()
        """
        return self._areas()[0]

    def volume(self):
        """Volume inside the inner surface between the end rings [m^3] (Membrane.volume).

        >>> V = m.volume()
        """
        return self._areas()[1]

    def contactStress(self, contacts):
        """Mean radial stress the particles exert on the membrane [Pa], compression positive
        (Membrane.contactStress): ``contacts`` is polyellipsoid.contacts(), the sheet's triangles
        are id1 from SHEET_FIRST_ID on.

        >>> s = m.contactStress(pe.contacts())
        """
        import numpy as np
        id1 = contacts['id1']
        on = (id1 >= SHEET_FIRST_ID) & (id1 < SHEET_FIRST_ID + len(self.triangles))
        f, x = contacts['force'][on], contacts['contactPoint'][on]
        rx, ry = x[:, 0] - self.centre[0], x[:, 1] - self.centre[1]
        r = np.hypot(rx, ry)
        ok = r > 0
        # the force on the particle points inward
        total = -float(np.sum((f[ok, 0] * rx[ok] + f[ok, 1] * ry[ok]) / r[ok]))
        return total / self.lateralArea()

    def outside(self, particleIds, zBottom, zTop):
        """(radially, axially): Membrane.outside, the particles' centroids from one bulk read.

        >>> escaped, passed = m.outside(grainIds, 0., H)
        """
        import numpy as np
        from . import engine
        ids = list(particleIds)
        if not ids:
            return 0, 0
        p = engine._positionsOf(ids)
        rMax = float(self._radii(self.positions()).max())
        r = np.hypot(p[:, 0] - self.centre[0], p[:, 1] - self.centre[1])
        return int(np.sum(r > rMax)), int(np.sum((p[:, 2] < zBottom) | (p[:, 2] > zTop)))

    def height(self):
        """Distance between the mean heights of the top and bottom rings [m].

        >>> H = m.height()
        """
        z = self.positions()[:, 2]
        return float(z[self.rings[-1]].mean() - z[self.rings[0]].mean())

    def ringForce(self, j):
        """The sheet's force on the support of ring j (0 bottom, -1 top) at the last step [N]: the
        sum of its clamped nodes' reactions, a 3-vector (numpy).

        >>> fz = m.ringForce(-1)[2]
        """
        return self.sheet.forces()[self.rings[j]].sum(axis=0)

    def setPressure(self, pressure):
        """The cell pressure [Pa] on the sheet's current faces, positive pushing inward.

        >>> m.setPressure(100e3)
        """
        import numbers
        if not (isinstance(pressure, numbers.Real) and math.isfinite(pressure)):
            raise ValueError('SheetMembrane.setPressure: pressure = %r must be a finite number [Pa]' % (pressure,))
        self.sheet.setPressure(float(pressure))  # wound outward: the front is outside

    def setVelocities(self, velocities, nodes=None):
        """Velocities [m/s] (numNodes x 3) of the listed nodes (None: all); a free node's is its
        initial velocity, a clamped node's the one it moves at (along the axis its wall's).

        >>> m.setVelocities(np.zeros((len(m.nodes), 3)))
        """
        import numpy as np
        v = np.ascontiguousarray(velocities, dtype=float)
        if v.shape != (len(self.nodes), 3):
            raise ValueError('SheetMembrane.setVelocities: velocities of shape %r, need (%d, 3)'
                             % (v.shape, len(self.nodes)))
        self.sheet.setVelocities(v, nodes)

    def hold(self):
        """Every node clamped: the sheet moves only as its nodes' velocities say (compaction).

        >>> m.hold()
        """
        self.sheet.setFixed(self.nodes, True)

    def release(self):
        """The nodes free, but the end rings (still clamped to the platens); velocities zero; the
        current shape becomes the sheet's unstressed one (as the gridpfacet membrane's links take
        their shrunk lengths as rest lengths at the end of a compaction).

        >>> m.release()
        """
        import numpy as np
        self.sheet.resetReference()
        ends = set(self.rings[0]) | set(self.rings[-1])
        self.sheet.setFixed([i for i in self.nodes if i not in ends], False)
        self.sheet.setVelocities(np.zeros((len(self.nodes), 3)), None)

    def _stateText(self):
        """The membrane for a checkpoint (engine.save): one JSON line of what SheetMembrane holds,
        then the sheet's own text (ElasticSheet.stateToText)."""
        import json
        head = dict(nCirc=len(self.rings[0]), nRings=len(self.rings), thickness=self.thickness,
                    centre=list(self.centre), material=self.material.id, walls=list(self.walls), token=self.token)
        return json.dumps(head) + '\n' + self.sheet.stateToText()

    def criticalTimeStep(self):
        """The sheet's stable time step with its free nodes now [s] (inf when all are clamped).

        >>> O.dt = 0.5 * min(pe.criticalTimeStep(), m.criticalTimeStep())
        """
        return self.sheet.criticalTimeStep()

    def writeVtk(self, path):
        """Write the sheet's triangles (node centres) as legacy VTK, with cell data 'pfacet' (the
        triangle's id in pe.contacts()), 'radius' (centroid's distance from the axis) [m], 'hoop'
        and 'axial' (the element's Cauchy stress resultant along the hoop and axial directions)
        [N/m]. Returns path.

        >>> m.writeVtk('out/membrane.vtk')
        """
        from . import vtk
        import numpy as np
        x = self.positions()
        s = self.sheet.elementStresses().reshape(-1, 3, 3)
        radius, hoop, axial = [], [], []
        for k, t in enumerate(self.triangles):
            c = x[list(t)].mean(axis=0)
            rx, ry = c[0] - self.centre[0], c[1] - self.centre[1]
            r = math.hypot(rx, ry)
            radius.append(r)
            e = np.array([-ry, rx, 0.]) / r if r > 0 else np.zeros(3)
            hoop.append(float(e @ s[k] @ e))
            axial.append(float(s[k][2, 2]))
        return vtk._writePolyData(path, [tuple(p) for p in x.tolist()], self.triangles,
                                  {'pfacet': list(self.pfacets), 'radius': radius, 'hoop': hoop, 'axial': axial},
                                  title='poly-ellipsoid sheet membrane')


def sheetOf(label='polyEllipsoidEngine'):
    """The sheet membrane (a SheetMembrane) of the poly-ellipsoid engine ``label`` in the current
    scene, or None if it has none. After O.load of a checkpoint saved with polyellipsoid.save, this
    is how a script finds the membrane again: the one it holds from before the load is updated in
    place when the engine restores the scene (at its first step, or at this call).

    >>> O.load('checkpoint.yade.gz'); mem = membrane.sheetOf()
    """
    from . import engine
    O = wrapper.Omega()
    if O.tags.has_key(engine._TAG + '.' + label + '.params') or label in engine._engines:
        engine.handle(label)  # a loaded scene is restored here, its sheet with it
    m = engine._sheets.get(label)
    return m if m is not None and m._inScene(O) else None


def _restoreSheet(label, text):
    """The SheetMembrane of a checkpoint's text (SheetMembrane._stateText): the script's object
    for this engine, if there is one, takes the saved state in place; ValueError if the text is corrupt."""
    import json
    from . import engine
    from ._polyellipsoid import ElasticSheet
    O = wrapper.Omega()
    headText, _, body = text.partition('\n')
    try:
        head = json.loads(headText)
        nCirc, nRings, thickness = int(head['nCirc']), int(head['nRings']), float(head['thickness'])
        centre, matId, walls, token = tuple(head['centre']), int(head['material']), tuple(head['walls']), head['token']
    except (ValueError, KeyError, TypeError):
        raise ValueError('engine %r: the sheet membrane in O.tags is corrupt (its header)' % label)
    if not 0 <= matId < len(O.materials):
        raise ValueError('engine %r: the sheet membrane names material %r, which the scene lacks' % (label, matId))
    sheet = ElasticSheet.fromText(body)
    if nCirc * nRings != sheet.numNodes():
        raise ValueError('engine %r: the sheet membrane in O.tags is corrupt (%d x %d rings for %d nodes)'
                         % (label, nCirc, nRings, sheet.numNodes()))
    m = engine._sheets.get(label)
    if m is None:
        m = SheetMembrane.__new__(SheetMembrane)
    SheetMembrane.__init__(m, sheet, nCirc, nRings, thickness, centre, O.materials[matId], walls, label)
    m.token = token
    O.tags['polyellipsoid.sheet.' + label] = token
    engine._sheets[label] = m
    return m


def elasticMembrane(base, radius, height, nCirc, thickness, sheetStiffness, nodeMass, facetMaterial, bottomWall,
                    topWall, poisson=1. / 3, damping=None, label='polyEllipsoidEngine'):
    """Make the engine's own membrane: cylindricalMembrane's mesh as a thin elastic sheet of
    constant-strain triangles that the poly-ellipsoid engine ``label`` integrates in compiled code,
    with no YADE bodies (it joins the engine at its next bind). Its end rings are clamped to the
    platen walls bottomWall and topWall (O.bodies ids), moving along the axis with them.

    :param base, radius, height, nCirc, thickness, sheetStiffness, nodeMass, facetMaterial: as
        cylindricalMembrane ([m], [m], [m], [-], [m], Et [N/m], [kg], a FrictMat); the triangles are
        swept by half the thickness, as PFacets.
    :param bottomWall, topWall: O.bodies ids of the Walls the bottom and top rings are clamped to.
    :param poisson: the sheet's Poisson ratio [-]; 1/3 is what cylindricalMembrane's equilateral
        net of central links gives (Et = 2 k / sqrt(3)).
    :param damping: NewtonIntegrator's damping for the nodes [-]; None: that of the first
        NewtonIntegrator in O.engines (0 without one).
    :returns: a SheetMembrane.

    >>> m = elasticMembrane((0, 0, 0), 0.012, 0.05, 24, 3e-4, 400., 1e-4, memMat, bottom, top)
    """
    from . import engine
    from ._polyellipsoid import ElasticSheet, cylinderSheet
    O = wrapper.Omega()
    for name, v in (('radius', radius), ('height', height), ('thickness', thickness),
                    ('sheetStiffness', sheetStiffness), ('nodeMass', nodeMass)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError('elasticMembrane: %s = %r must be > 0' % (name, v))
    if int(nCirc) != nCirc or nCirc < 6:
        raise ValueError('elasticMembrane: nCirc = %r must be an integer >= 6' % (nCirc,))
    if not isinstance(facetMaterial, wrapper.FrictMat):
        raise ValueError('elasticMembrane: facetMaterial must be a FrictMat, not %s' % type(facetMaterial).__name__)
    if not (isinstance(poisson, (int, float)) and -1 < poisson < 0.5):
        raise ValueError('elasticMembrane: poisson = %r must be in (-1, 0.5)' % (poisson,))
    for name, w in (('bottomWall', bottomWall), ('topWall', topWall)):
        if not (isinstance(w, int) and 0 <= w < len(O.bodies) and O.bodies[w] is not None
                and isinstance(O.bodies[w].shape, wrapper.Wall)):
            raise ValueError('elasticMembrane: %s = %r is not the id of a Wall in O.bodies' % (name, w))
    if damping is None:
        damping = next((e.damping for e in O.engines if isinstance(e, wrapper.NewtonIntegrator)), 0.)
    if not (isinstance(damping, (int, float)) and 0 <= damping < 1):
        raise ValueError('elasticMembrane: damping = %r must be in [0, 1)' % (damping,))
    if label in engine._sheets and engine._sheets[label]._inScene(O):
        raise ValueError('elasticMembrane: engine %r has a sheet membrane already' % (label,))
    base = Vector3(*base)
    nodes, tris, nc, nRings = cylinderSheet(radius + 0.5 * thickness, height, int(nCirc), base)
    sheet = ElasticSheet(nodes, tris, [float(nodeMass)] * len(nodes), float(sheetStiffness), float(poisson))
    if sheet.windingSense(base, Vector3(0, 0, 1)) != 1:
        raise ValueError('elasticMembrane: the mesh does not wind outward')  # cylinderSheet's contract
    sheet.setDamping(float(damping))
    if facetMaterial.id < 0:
        O.materials.append(facetMaterial)
    m = SheetMembrane(sheet, nc, nRings, thickness, (base[0], base[1]), facetMaterial, (bottomWall, topWall), label)
    import random
    m.token = '%016x' % random.getrandbits(64)
    O.tags['polyellipsoid.sheet.' + label] = m.token
    engine._sheets[label] = m
    engine._noteBodyChange([])  # the engine binds again, with the sheet
    return m
