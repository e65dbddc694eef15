"""Law bindings (ip2FrictPhys, FrictContact) against YADE's own Ip2_FrictMat_FrictMat_FrictPhys and
Law2_ScGeom_FrictPhys_CundallStrack on real YADE interactions.

Run: /usr/bin/python3 -m pytest tests/python/test_law.py
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, '/usr/lib/x86_64-linux-gnu/yade-double/py')
sys.path.insert(0, os.path.join(HERE, '..', '..', 'py'))
import yade  # noqa: E402,F401  (registers the Vector3 converters first)
from yade import utils  # noqa: E402
from yade import wrapper  # noqa: E402
from yade.minieigenHP import Vector3, Matrix3  # noqa: E402
# Through the package, so that the module is loaded once even when conftest.py imported the package.
from polyellipsoid import _polyellipsoid as pe  # noqa: E402

import pytest  # noqa: E402

O = wrapper.Omega()


def scene(withIntegrator=False):
    O.reset()
    O.engines = [
        wrapper.ForceResetter(),
        wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb(),
                                       wrapper.Bo1_Facet_Aabb(), wrapper.Bo1_Box_Aabb()],
                                      verletDist=-0.5 if withIntegrator else 0),  # Verlet needs NewtonIntegrator
        wrapper.InteractionLoop(
            [wrapper.Ig2_Sphere_Sphere_ScGeom(), wrapper.Ig2_Wall_Sphere_ScGeom(),
             wrapper.Ig2_Facet_Sphere_ScGeom(), wrapper.Ig2_Box_Sphere_ScGeom()],
            [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()], [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
    ] + ([wrapper.NewtonIntegrator(damping=0)] if withIntegrator else [])
    O.dt = 1e-5


def mat(E, nu, phi):
    return O.materials.append(wrapper.FrictMat(young=E, poisson=nu, frictionAngle=phi, density=2600))


MATS = [(2e7, 0.3, 0.35), (5e7, 0.2, 0.5), (1e9, 0.25, 0.1), (3e6, 0.45, 0.7)]


@pytest.mark.parametrize('a,b', [(0, 1), (1, 0), (2, 3), (3, 2), (0, 0)])
def test_ip2_matches_yade_on_a_sphere_sphere_interaction(a, b):
    scene()
    m1, m2 = mat(*MATS[a]), mat(*MATS[b])
    O.bodies.append(utils.sphere((0, 0, 0), 0.05, material=m1))
    O.bodies.append(utils.sphere((0.079, 0.002, -0.001), 0.03, material=m2))
    O.step()
    i = O.interactions[0, 1]
    kn, ks, tanPhi = pe.ip2FrictPhys(*MATS[a], *MATS[b], i.geom.refR1, i.geom.refR2)
    assert (i.geom.refR1, i.geom.refR2) == (0.05, 0.03)
    assert kn == i.phys.kn and ks == i.phys.ks and tanPhi == i.phys.tangensOfFrictionAngle


def test_ip2_matches_yade_for_wall_facet_and_box_radii():
    scene()
    m1, m2 = mat(*MATS[0]), mat(*MATS[1])
    O.bodies.append(utils.wall((0, 0, 0), axis=2, material=m1))
    O.bodies.append(utils.sphere((0, 0, 0.099), 0.1, material=m2))
    O.bodies.append(utils.facet([(5, -1, 0.5), (7, -1, 0.5), (6, 1, 0.5)], material=m1))
    O.bodies.append(utils.sphere((6, 0, 0.64), 0.15, material=m2))
    O.bodies.append(utils.box((10, 0, 2), (1, 1, 1), material=m1))
    O.bodies.append(utils.sphere((10, 0, 3.19), 0.2, material=m2))
    O.step()
    seen = {}
    for i in O.interactions:
        if not i.isReal:
            continue
        kind = type(O.bodies[i.id1].shape).__name__
        r = O.bodies[i.id2].shape.radius
        expected = {'Wall': (r, r), 'Facet': (2 * r, r), 'Box': (r, r)}[kind]  # ReferenceRadii.hpp
        assert (i.geom.refR1, i.geom.refR2) == pytest.approx(expected, rel=1e-15), kind
        kn, ks, tanPhi = pe.ip2FrictPhys(*MATS[0], *MATS[1], i.geom.refR1, i.geom.refR2)
        assert (kn, ks, tanPhi) == (i.phys.kn, i.phys.ks, i.phys.tangensOfFrictionAngle), kind
        seen[kind] = True
    assert set(seen) == {'Wall', 'Facet', 'Box'}


@pytest.mark.parametrize('a,b', [(0, 1), (1, 0), (2, 3)])
def test_ip2_mindlin_matches_yade(a, b):
    scene()
    O.engines[2].physDispatcher.functors = [wrapper.Ip2_FrictMat_FrictMat_MindlinPhys()]
    O.engines[2].lawDispatcher.functors = [wrapper.Law2_ScGeom_MindlinPhys_Mindlin()]
    m1, m2 = mat(*MATS[a]), mat(*MATS[b])
    O.bodies.append(utils.sphere((0, 0, 0), 0.05, material=m1))
    O.bodies.append(utils.sphere((0.079, 0.002, -0.001), 0.03, material=m2))
    O.step()
    i = O.interactions[0, 1]
    kno, kso, tanPhi = pe.ip2MindlinPhys(*MATS[a], *MATS[b], i.geom.refR1, i.geom.refR2)
    assert kno == pytest.approx(i.phys.kno, rel=1e-15)
    assert kso == pytest.approx(i.phys.kso, rel=1e-15)
    assert tanPhi == i.phys.tangensOfFrictionAngle


def sphereGeom(x1, r1, x2, r2):
    n = x2 - x1
    d = n.norm()
    n = n / d
    pen = r1 + r2 - d
    cp = x1 + (r1 - 0.5 * pen) * n
    return cp, n, pen, cp - x1, cp - x2


def test_law_steps_match_yade_under_prescribed_motion():
    # Both bodies have all DOFs blocked: they keep their velocities and spins while moving, so the contact
    # turns, twists, builds up shear and slides; each step the bindings get the states YADE's
    # InteractionLoop saw (positions before the step's NewtonIntegrator) and must give YADE's forces.
    scene(withIntegrator=True)
    m1, m2 = mat(*MATS[0]), mat(*MATS[1])
    O.bodies.append(utils.sphere((0, 0, 0), 0.05, material=m1))
    O.bodies.append(utils.sphere((0.0795, 0.004, 0.003), 0.03, material=m2))
    s1, s2 = O.bodies[0].state, O.bodies[1].state
    s1.blockedDOFs = s2.blockedDOFs = 'xyzXYZ'
    s1.vel, s1.angVel = Vector3(0.02, 0.005, -0.01), Vector3(3, -20, 40)
    s2.vel, s2.angVel = Vector3(-0.08, 0.045, 0.03), Vector3(60, 10, -25)
    c = pe.FrictContact(*MATS[0], *MATS[1], 0.05, 0.03)
    slid = stuck = 0
    for k in range(60):
        x1, x2 = Vector3(s1.pos), Vector3(s2.pos)
        O.step()
        cp, n, pen, b1, b2 = sphereGeom(x1, 0.05, x2, 0.03)
        f2, t1, t2 = c.step(cp, n, pen, b1, b2, Vector3(s1.vel), Vector3(s1.angVel), Vector3(s2.vel),
                            Vector3(s2.angVel), O.dt)
        i = O.interactions[0, 1]
        scale = i.phys.normalForce.norm()
        assert (f2 - O.forces.f(1)).norm() <= 1e-13 * scale, k
        assert (-f2 - O.forces.f(0)).norm() <= 1e-13 * scale, k
        assert (t1 - O.forces.t(0)).norm() <= 1e-13 * scale * 0.05, k
        assert (t2 - O.forces.t(1)).norm() <= 1e-13 * scale * 0.05, k
        assert (c.shearForce - i.phys.shearForce).norm() <= 1e-13 * scale, k
        assert (c.shearInc - i.geom.shearInc).norm() <= 1e-16, k
        if c.shearForce.norm() >= (1 - 1e-12) * c.tangensOfFrictionAngle * c.normalForce.norm():
            slid += 1
        else:
            stuck += 1
    assert slid > 5 and stuck > 5


def test_lost_contact_returns_none_and_restarts_fresh():
    c = pe.FrictContact(*MATS[0], *MATS[1], 0.05, 0.03)
    z = Vector3(0, 0, 0)
    n = Vector3(0, 0, 1)
    v = Vector3(0.3, 0, 0)
    r = c.step(Vector3(0, 0, 0.05), n, 1e-4, Vector3(0, 0, 0.05), Vector3(0, 0, -0.03), z, z, v, z, 1e-5)
    assert r is not None and c.isReal
    f2 = r[0]
    assert f2.dot(n) == pytest.approx(c.kn * 1e-4, rel=1e-14)
    assert c.step(Vector3(0, 0, 0.05), n, -1e-6, Vector3(0, 0, 0.05), Vector3(0, 0, -0.03), z, z, v, z, 1e-5) is None
    assert not c.isReal
    c.step(Vector3(0, 0, 0.05), n, 1e-4, Vector3(0, 0, 0.05), Vector3(0, 0, -0.03), z, z, v, z, 1e-5)
    assert (c.shearForce + c.ks * c.shearInc).norm() <= 1e-15 * c.shearForce.norm()
    c.neverErase = True
    r = c.step(Vector3(0, 0, 0.05), n, -1e-6, Vector3(0, 0, 0.05), Vector3(0, 0, -0.03), z, z, v, z, 1e-5)
    assert r is not None and r[0].norm() == 0


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match='material1.young'):
        pe.ip2FrictPhys(-1, 0.3, 0.5, 1e7, 0.3, 0.5, 0.1, 0.1)
    with pytest.raises(ValueError, match='material2.frictionAngle'):
        pe.ip2FrictPhys(1e7, 0.3, 0.5, 1e7, 0.3, 2.0, 0.1, 0.1)
    with pytest.raises(ValueError, match='radius1'):
        pe.ip2FrictPhys(1e7, 0.3, 0.5, 1e7, 0.3, 0.5, 0, 0)
    with pytest.raises(ValueError, match='radius2'):
        pe.ip2FrictPhys(1e7, 0.3, 0.5, 1e7, 0.3, 0.5, 0.1, math.nan)
    c = pe.FrictContact(1e7, 0.3, 0.5, 1e7, 0.3, 0.5, 0.1, 0.1)
    z = Vector3(0, 0, 0)
    with pytest.raises(ValueError, match='dt'):
        c.step(z, Vector3(0, 0, 1), 1e-4, z, z, z, z, z, z, 0.0)
    with pytest.raises(ValueError, match='normal'):
        c.step(z, Vector3(0, 0, 2), 1e-4, z, z, z, z, z, z, 1e-5)
    with pytest.raises(ValueError, match='normalRatio'):
        c.setDampingRatios(1, 1, -0.1, 0)


def test_damping_off_by_default_and_set_from_ratios():
    c = pe.FrictContact(1e7, 0.3, 0.5, 1e7, 0.3, 0.5, 0.1, 0.1)
    assert c.cn == 0 and c.cs == 0
    c.setDampingRatios(2.0, 3.0, 0.2, 0.1)
    assert c.cn == pytest.approx(2 * 0.2 * math.sqrt(c.kn * 1.2), rel=1e-15)
    assert c.cs == pytest.approx(2 * 0.1 * math.sqrt(c.ks * 1.2), rel=1e-15)


def test_law_matches_yade_across_a_deforming_periodic_cell():
    # Two blocked, spinning spheres touching through the periodic boundary of a sheared and compressed
    # cell. YADE 2023.02a facts this pins down for the engine: body 2's image is shifted by
    # hSize * cellDist with the hSize already integrated for this step (the cell moves before the
    # InteractionLoop), while the image's velocity is velGrad * (previous step's hSize) * cellDist;
    # the sphere kinematics multiply it by alpha like the velocities (ShearKinematics.hpp).
    scene(withIntegrator=True)
    O.periodic = True
    O.cell.hSize = Matrix3(1, 0, 0, 0, 1, 0, 0, 0, 1)
    m = mat(*MATS[0])
    O.bodies.append(utils.sphere((0.5, 0.5, 0.05), 0.1, material=m))
    O.bodies.append(utils.sphere((0.52, 0.5, 0.9505), 0.1, material=m))
    O.cell.velGrad = Matrix3(0, 0, 0.7, 0, 0, 0, 0, 0, -0.5)
    s1, s2 = O.bodies[0].state, O.bodies[1].state
    s1.blockedDOFs = s2.blockedDOFs = 'xyzXYZ'
    s1.angVel, s2.angVel = Vector3(1, 2, 3), Vector3(-3, 1, 2)
    c = pe.FrictContact(*MATS[0], *MATS[0], 0.1, 0.1)
    for k in range(20):
        x1, x2 = Vector3(s1.pos), Vector3(s2.pos)
        v1, v2, w1, w2 = Vector3(s1.vel), Vector3(s2.vel), Vector3(s1.angVel), Vector3(s2.angVel)
        hPrev, L = Matrix3(O.cell.hSize), Matrix3(O.cell.velGrad)
        O.step()
        i = O.interactions[0, 1]
        assert i.isReal
        cd = Vector3(*[float(x) for x in i.cellDist])
        assert cd != Vector3(0, 0, 0)
        x2s = x2 + O.cell.hSize * cd
        cp, n, pen, b1, b2 = sphereGeom(x1, 0.1, x2s, 0.1)
        assert pen == i.geom.penetrationDepth
        f2, t1, t2 = c.step(cp, n, pen, b1, b2, v1, w1, v2, w2, O.dt, L * hPrev * cd)
        scale = i.phys.normalForce.norm()
        assert (f2 - O.forces.f(1)).norm() <= 1e-13 * scale, k
        assert (t1 - O.forces.t(0)).norm() <= 1e-13 * scale * 0.1, k
        assert (t2 - O.forces.t(1)).norm() <= 1e-13 * scale * 0.1, k
        assert (c.shearInc - i.geom.shearInc).norm() <= 1e-15 * i.geom.shearInc.norm(), k
        # The other reading of the image velocity is measurably wrong here.
        if k == 19:
            wrong = pe.FrictContact(*MATS[0], *MATS[0], 0.1, 0.1)
            wrong.step(cp, n, pen, b1, b2, v1, w1, v2, w2, O.dt, L * O.cell.hSize * cd)
            assert (wrong.shearInc - i.geom.shearInc).norm() > 1e-9 * i.geom.shearInc.norm()
