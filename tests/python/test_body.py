"""pe.body(): a real YADE body with the exact mass, principal inertia and frames, refusing bad input."""
import math

import pytest

import polyellipsoid as pe
from yade import wrapper
from yade.minieigenHP import Vector3, Quaternion

O = wrapper.Omega()
ASYM = (1e-3, .7e-3, .6e-3, .5e-3, .5e-3, .35e-3)


@pytest.fixture(autouse=True)
def scene():
    O.reset()
    O.materials.append(wrapper.FrictMat(young=1e8, poisson=.3, frictionAngle=.5, density=2650, label='rock'))
    yield
    O.reset()


def test_state_holds_exact_mass_and_principal_inertia():
    s = pe.PolyEllipsoid(ASYM)
    q = Quaternion(Vector3(1, 2, 3).normalized(), 0.7)
    b = pe.body(s, 'rock', pos=Vector3(1, 2, 3), ori=q)
    assert b.state.mass == pytest.approx(2650 * s.volume, rel=1e-15)
    assert (b.state.inertia - 2650 * s.principalInertia).norm() <= 1e-15 * b.state.inertia.norm()
    assert (b.state.pos - (Vector3(1, 2, 3) + q * s.centroid)).norm() < 1e-15
    assert b.aspherical and b.mask == 0 and not b.bounded
    assert not pe.body(pe.PolyEllipsoid((1e-3,) * 6), 'rock').aspherical
    assert b.shape.radius == pytest.approx(s.equivalentRadius)
    # The principal frame, seen globally, diagonalises the global inertia tensor.
    Rs = q.toRotationMatrix()
    Iglob = Rs * (2650 * s.inertiaTensor) * Rs.transpose()
    Rp = b.state.ori.toRotationMatrix()
    D = Rp.transpose() * Iglob * Rp
    for i in range(3):
        assert D[i, i] == pytest.approx(b.state.inertia[i], rel=1e-12)


def test_shape_pose_inverts_body():
    s = pe.PolyEllipsoid(ASYM)
    q = Quaternion(Vector3(-1, 2, .3).normalized(), 2.1)
    i = O.bodies.append(pe.body(s, pos=Vector3(.1, -.2, .3), ori=q))
    pos, ori = pe.shapePose(O.bodies[i])
    assert (pos - Vector3(.1, -.2, .3)).norm() < 1e-15
    assert ori.angularDistance(q) < 1e-12
    assert pe.isPolyEllipsoid(i)


def test_plain_sphere_is_not_a_poly_ellipsoid():
    from yade import utils
    i = O.bodies.append(utils.sphere((0, 0, 0), 1))
    assert pe.shapeOf(i) is None
    with pytest.raises(ValueError, match='not a poly-ellipsoid'):
        pe.shapePose(O.bodies[i])


def test_bad_material_is_refused_by_name():
    s = pe.PolyEllipsoid(ASYM)
    with pytest.raises(ValueError, match='material = 7'):
        pe.body(s, 7)
    with pytest.raises(ValueError, match="'granite'"):
        pe.body(s, 'granite')
    O.materials.append(wrapper.ElastMat(density=1000))
    with pytest.raises(ValueError, match='not a FrictMat'):
        pe.body(s, -1)
    with pytest.raises(ValueError, match='density = 0'):
        pe.body(s, wrapper.FrictMat(density=0))
    with pytest.raises(ValueError, match='density = -5'):
        pe.body(s, wrapper.FrictMat(density=-5))


def test_bad_pose_is_refused_by_name():
    s = pe.PolyEllipsoid(ASYM)
    with pytest.raises(ValueError, match='pos = '):
        pe.body(s, 'rock', pos=Vector3(float('nan'), 0, 0))
    with pytest.raises(ValueError, match='ori = '):
        pe.body(s, 'rock', ori=Quaternion(2, 0, 0, 0))
    with pytest.raises(ValueError, match='shape = '):
        pe.body((1, 1, 1, 1, 1, 1), 'rock')


def test_body_runs_in_yade_without_yade_contacts():
    # Two overlapping poly-ellipsoids under YADE's own collider: no interaction is ever made.
    s = pe.PolyEllipsoid(ASYM)
    from yade import utils
    O.bodies.append([pe.body(s, pos=Vector3(0, 0, 0)), pe.body(s, pos=Vector3(1e-4, 0, 0))])
    ref = O.bodies.append(utils.sphere((1, 0, 0), 1e-3))
    O.engines = [wrapper.ForceResetter(), wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb()]),
                 wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom()], [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()],
                                         [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 wrapper.NewtonIntegrator(gravity=(0, 0, -9.81))]
    O.dt = 1e-6
    O.run(10, True)
    assert len(O.interactions) == 0
    # Falls freely, exactly like a plain sphere far away.
    assert O.bodies[0].state.vel[2] < 0
    assert O.bodies[0].state.vel[2] == pytest.approx(O.bodies[ref].state.vel[2], rel=1e-14)
