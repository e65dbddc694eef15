"""PFacet membranes: polyellipsoid.membrane builds a closed triangulated cylinder whose geometry
read-outs match the cylinder; the engine's confining pressure reaches the GridNodes through
O.forces (resultant zero, radial sum = pressure times area), survives a checkpoint, and a pebble
pressed by the membrane gets the PFacets' reaction; bad input is refused."""
import math

import pytest

import polyellipsoid as pe
from thrown_pebbles import throwPebbles
from polyellipsoid import membrane
from yade import wrapper
from yade.minieigenHP import Vector3

O = wrapper.Omega()
R, H = 0.01, 0.02


def _scene(nCirc=16, blocked=True):
    O.reset()
    ig, ip, law = membrane.MEMBRANE_FUNCTORS()
    O.engines = [wrapper.ForceResetter(), wrapper.InteractionLoop(ig, ip, law), pe.Engine(),
                 wrapper.NewtonIntegrator(damping=0.3)]
    sheet = wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0., density=0., label='sheet')
    m = membrane.cylindricalMembrane((0, 0, 0), R, H, nCirc, 4e-4, 100., 1e-4, sheet)
    if blocked:
        for i in m.nodes:
            O.bodies[i].state.blockedDOFs = 'xyzXYZ'
    O.dt = 1e-6
    return m, sheet


def test_geometry_of_a_fresh_membrane():
    m, _ = _scene(nCirc=32)
    assert len(m.rings[0]) == 32 and len(m.pfacets) == 2 * 32 * (len(m.rings) - 1)
    assert m.innerRadius() == pytest.approx(R, rel=1e-12)
    assert m.height() == pytest.approx(H, rel=1e-12)
    # a polygon of 32 sides: area and volume a little below the circle's, by the polygon's factors
    poly = 32 / (2 * math.pi) * math.sin(2 * math.pi / 32)
    assert m.volume() == pytest.approx(math.pi * R * R * H * poly, rel=2e-3)
    assert m.lateralArea() == pytest.approx(2 * math.pi * R * H * math.sin(math.pi / 32) / (math.pi / 32), rel=2e-3)
    # every link of every triangle is a YADE interaction
    assert len([i for i in O.interactions if i.isReal]) == len(m.connections)


def test_pressure_reaches_the_nodes_with_zero_resultant():
    m, _ = _scene()
    p = 2e3
    pe.setMembranePressure(m.pfacets, p)
    O.step()
    total, radial = Vector3(0, 0, 0), 0.
    for i in m.nodes:
        f = O.forces.f(i)
        x = O.bodies[i].state.pos
        r = math.hypot(x[0], x[1])
        total += f
        radial -= (f[0] * x[0] + f[1] * x[1]) / r
    assert total.norm() < 1e-12 * p * R * H
    # radial resultant = p times the node surface's projected area (inner area scaled back out)
    rn = m.innerRadius() + 0.5 * m.thickness
    assert radial == pytest.approx(p * m.lateralArea() * rn / m.innerRadius(), rel=0.02)
    # the PFacets themselves carry nothing: their nodes do
    assert all(O.forces.f(i).norm() == 0 for i in m.pfacets)


def test_pressure_survives_a_checkpoint(tmp_path):
    m, _ = _scene()
    pe.setMembranePressure(m.pfacets, 1e3)
    O.step()
    path = str(tmp_path / 'mem.yade.gz')
    pe.save(path)
    O.step()
    before = [O.forces.f(i) for i in m.nodes]
    O.load(path)
    O.step()
    after = [O.forces.f(i) for i in m.nodes]
    assert all((a - b).norm() == 0 for a, b in zip(after, before))


def test_pebble_inside_is_pushed_by_the_membrane_and_balances_it():
    m, _ = _scene(nCirc=12)
    mat = wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650, label='grain')
    O.materials.append(mat)
    shape = pe.PolyEllipsoid((6e-3, 5e-3, 5.5e-3, 4.5e-3, 4e-3, 4e-3))
    # off the axis, reaching through the membrane's inner surface on the +x side
    bid = O.bodies.append(pe.body(shape, mat, pos=Vector3(R - 5.5e-3, 0, H / 2)))
    O.bodies[bid].state.blockedDOFs = 'xyzXYZ'
    O.step()
    c = pe.contacts()
    assert len(c['id1']) >= 1 and set(int(i) for i in c['id1']) <= set(m.pfacets)
    f = O.forces.f(bid)
    assert f[0] < 0  # pushed back towards the axis
    # action and reaction: the nodes took exactly the opposite
    onNodes = Vector3(0, 0, 0)
    for i in m.nodes:
        onNodes += O.forces.f(i)
    assert (onNodes + f).norm() < 1e-10 * f.norm()


def test_bad_input_is_refused_with_the_value():
    m, sheet = _scene()
    with pytest.raises(ValueError, match='not a PFacet'):
        pe.setMembranePressure([m.nodes[0]], 1e3)
    with pytest.raises(ValueError, match='pressure'):
        pe.setMembranePressure(m.pfacets, float('nan'))
    with pytest.raises(ValueError, match='axisDirection'):
        pe.setMembranePressure(m.pfacets, 1e3, axisDirection=(0, 0, 0))
    with pytest.raises(ValueError, match='radius = -1'):
        membrane.cylindricalMembrane((0, 0, 0), -1, H, 12, 4e-4, 100., 1e-4, sheet)
    with pytest.raises(ValueError, match='nCirc'):
        membrane.cylindricalMembrane((0, 0, 0), R, H, 4, 4e-4, 100., 1e-4, sheet)
    with pytest.raises(ValueError, match='FrictMat'):
        membrane.cylindricalMembrane((0, 0, 0), R, H, 12, 4e-4, 100., 1e-4, None)


def test_pebbles_sliding_over_the_mesh_resume_exactly_from_a_checkpoint(tmp_path):
    """Pebbles thrown at the rigid membrane slide across its PFacets' edges (the facet contacts
    warm-started, the mesh rule handing contacts between neighbours): a run resumed from a
    checkpoint takes the very bits of the straight run. (Two materials: an engine that told a loaded
    scene's materials apart by id() of short-lived Python objects gave the frictionless membrane
    the pebbles' friction.)"""
    m, sheet = _scene(nCirc=12)
    ids = throwPebbles()
    O.run(1500, True)
    path = str(tmp_path / 'mesh.yade.gz')
    pe.save(path)
    facetContacts = 0
    for _ in range(30):
        O.run(50, True)
        facetContacts += sum(1 for i in pe.contacts()['id1'] if int(i) in set(m.pfacets))
    straight = [tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) + tuple(O.bodies[i].state.angVel) for i in ids]
    O.load(path)
    O.run(1500, True)
    resumed = [tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) + tuple(O.bodies[i].state.angVel) for i in ids]
    assert resumed == straight
    assert facetContacts > 10
