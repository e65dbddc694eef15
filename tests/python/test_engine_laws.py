"""The engine's optional contact laws in YADE's loop: Hertz-Mindlin against YADE's own
Ip2_FrictMat_FrictMat_MindlinPhys + Law2_ScGeom_MindlinPhys_Mindlin runs of spheres (same dt),
rolling resistance, and checkpoints of both."""
import json
import math
import random

import numpy as np
import pytest

import polyellipsoid as pe
from yade import wrapper as W, utils
from yade.minieigenHP import Vector3, Quaternion

import sphere_runs  # noqa: E402

O = W.Omega()


def native(krot=0., ktwist=0., eta=0., betan=None):
    ip2 = W.Ip2_FrictMat_FrictMat_MindlinPhys(krot=krot, ktwist=ktwist, eta=eta)
    if betan is not None:
        ip2.betan = betan
    law = W.Law2_ScGeom_MindlinPhys_Mindlin(includeMoment=krot > 0 or ktwist > 0)
    return [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
            W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law]),
            W.NewtonIntegrator(damping=0)]


def ours(krot=0., ktwist=0., eta=0., betan=None):
    return [W.ForceResetter(),
            pe.Engine(law='Mindlin', krot=krot, ktwist=ktwist, rollingFriction=eta, betan=betan or 0.),
            W.NewtonIntegrator(damping=0)]


def run(spheres, engines, dt, steps, usePE, every=10):
    """spheres: [(pos, radius, vel, angVel)], no boundaries. Returns (samples, bodies, 9): pos, vel, angVel."""
    return sphere_runs.run(spheres, [], engines, dt, steps, every, usePE)[0]


def relErr(a, b, block):
    x, y = a[..., block], b[..., block]
    return np.max(np.abs(x - y)) / (np.max(np.abs(x)) + 1e-300)


def test_mindlin_normal_impact_is_yades():
    r = 0.01
    sph = [((0, 0, 0), r, (0.5, 0, 0), (0, 0, 0)), ((2.05 * r, 0, 0), r, (-0.5, 0, 0), (0, 0, 0))]
    a = run(sph, native(), 1e-6, 3000, False)
    b = run(sph, ours(), 1e-6, 3000, True)
    assert a[-1, 0, 3] < 0 < a[-1, 1, 3]   # they met and bounced
    for blk in (slice(0, 3), slice(3, 6)):
        assert relErr(a, b, blk) < 1e-9, blk
    # Hertz, not the linear law: the same impact under CundallStrack ends elsewhere.
    O.reset()
    c = run(sph, [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0)], 1e-6, 3000, True)
    assert relErr(a, c, slice(0, 3)) > 1e-4


def test_mindlin_oblique_impact_with_damping_spin_and_rolling_moments_is_yades():
    r = 0.01
    sph = [((0, 0, 0), r, (0.5, 0.2, 0), (0, 0, 30)), ((2.05 * r, 0.6 * r, 0.1 * r), 0.8 * r, (-0.5, 0, 0.1), (5, 0, 0))]
    # krot large enough that the bending moment reaches its cap eta (r1 + r2) / 2 |Fn| (with eta = 0
    # the spins end 4e-2 off)
    kw = dict(krot=0.1, ktwist=5e-3, eta=0.02, betan=0.2)
    a = run(sph, native(**kw), 1e-6, 4000, False)
    b = run(sph, ours(**kw), 1e-6, 4000, True)
    assert np.abs(a[-1, :, 6:9] - a[0, :, 6:9]).max() > 1   # friction and moments changed the spins
    for blk in (slice(0, 3), slice(3, 6), slice(6, 9)):
        assert relErr(a, b, blk) < 1e-9, blk


def rollOnWall(law, krot=0., rollingFriction=0., steps=10000):
    """A sphere-limit ball rolling without slip at 0.1 m/s on a wall under gravity: (t, vx) samples."""
    O.reset()
    r = 0.01
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2600))
    b = pe.body(pe.PolyEllipsoid((r,) * 6), mat, pos=Vector3(0, 0, r))
    # Started at the depth that carries its weight, so that it does not bounce: linear kn = E r
    # (reference radii r, r); Hertz kno = 4/3 E* sqrt(r), the wall being flat.
    weight = b.state.mass * 9.81
    young, poisson = O.materials[mat].young, O.materials[mat].poisson
    E = young / (2 * (1 - poisson ** 2))
    b.state.pos = Vector3(0, 0, r - (weight / (young * r) if law == 'CundallStrack'
                                     else (weight / (4 / 3 * E * math.sqrt(r))) ** (2 / 3)))
    b.state.vel = Vector3(0.1, 0, 0)
    pe.setAngularVelocity(b, Vector3(0, 0.1 / r, 0))
    i = O.bodies.append(b)
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(law=law, krot=krot, rollingFriction=rollingFriction),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
    O.dt = 1e-5
    out = []
    for _ in range(steps // 50):
        for _ in range(50):
            O.step()
        out.append((O.time, O.bodies[i].state.vel[0]))
    return np.array(out)


@pytest.mark.parametrize('law', ['CundallStrack', 'Mindlin'])
def test_rolling_resistance_decelerates_a_rolling_ball(law):
    free = rollOnWall(law)
    assert abs(free[-1, 1] - 0.1) < 1e-3 * 0.1   # no moment: it rolls on
    eta = 0.1
    held = rollOnWall(law, krot=0.1, rollingFriction=eta)
    # The bending moment saturates at eta r |Fn| = eta r m g; on a solid ball rolling without
    # slip that decelerates it by eta g / (1 + 2/5). The fit spans many periods of the undamped
    # contact oscillations that the moment's onset excites (measured: 2e-5 off for CundallStrack,
    # 2e-3 for Mindlin, whose slower shear mode averages out less in 0.1 s).
    late = held[len(held) // 10:]
    decel = -np.polyfit(late[:, 0], late[:, 1], 1)[0]
    assert decel == pytest.approx(eta * 9.81 / 1.4, rel=0.01)
    assert held[-1, 1] < 0.1 - 0.5 * eta * 9.81 / 1.4 * held[-1, 0]


def deposit(steps):
    O.reset()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.4, density=2600))
    rng = random.Random(3)
    ids = []
    for k in range(8):
        s = pe.PolyEllipsoid(tuple(a * rng.uniform(0.8, 1.2) for a in (0.01, 0.007, 0.006, 0.005, 0.005, 0.0035)))
        q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
        ids.append(O.bodies.append(pe.body(s, mat, pos=Vector3(0.022 * (k % 2), 0.022 * ((k // 2) % 2), 0.012 + 0.022 * (k // 4)), ori=q)))
    O.bodies.append(utils.aabbWalls([Vector3(-0.02, -0.02, 0), Vector3(0.045, 0.045, 0.1)], thickness=0.01, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(law='Mindlin', betan=0.1, krot=1e-4, ktwist=1e-4, rollingFriction=0.1),
                 W.NewtonIntegrator(damping=0.2, gravity=(0, 0, -9.81))]
    O.dt = 0.3 * pe.criticalTimeStep()
    O.run(steps, True)
    return ids


def test_mindlin_checkpoint_resumes_exactly_and_another_law_is_refused(tmp_path):
    ids = deposit(6000)
    assert pe.counters()['contacts'] > 4
    path = str(tmp_path / 'mindlin.yade.gz')
    pe.save(path)
    O.run(1500, True)
    straight = np.array([tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) for i in ids])
    O.load(path)
    O.run(1500, True)
    resumed = np.array([tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) for i in ids])
    assert np.max(np.abs(straight - resumed)) <= 1e-12 * np.max(np.abs(straight))
    # The same checkpoint read by an engine with the linear law: refused, naming both laws.
    O.load(path)
    key = [k for k in O.tags.keys() if k.endswith('.params')][0]
    params = json.loads(O.tags[key])
    for k in ('law', 'betan', 'betas', 'krot', 'ktwist', 'rollingFriction'):
        params.pop(k)
    O.tags[key] = json.dumps(params)
    with pytest.raises(Exception, match='saved with law Mindlin and rolling resistance; this engine has law CundallStrack'):
        O.step()


def test_bad_law_parameters_are_refused():
    with pytest.raises(ValueError, match="law = 'Hertz'"):
        pe.Engine(law='Hertz')
    with pytest.raises(ValueError, match='betan'):
        pe.Engine(betan=0.1)   # Mindlin's damping, linear law
    with pytest.raises(ValueError, match='normalDamping'):
        pe.Engine(law='Mindlin', normalDamping=0.1)
    with pytest.raises(ValueError, match='rollingFriction'):
        pe.Engine(rollingFriction=0.1)   # no stiffness to build the moment
    with pytest.raises(ValueError, match='krot'):
        pe.Engine(krot=-1.)
