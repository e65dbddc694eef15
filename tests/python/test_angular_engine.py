"""Angular poly-ellipsoids as bodies of the engine: the YADE body, its contacts with every kind the
engine knows, resting on a face, settling in a box, bits independent of threads and of a
checkpoint, energy of an elastic collision, a heap mixed with smooth poly-ellipsoids, and the
refusals (Mindlin, bad shapes)."""
import math
import random

import numpy as np
import pytest

import polyellipsoid as pe
from polyellipsoid import vtk
from yade import wrapper as W, utils
from yade.minieigenHP import Vector3, Quaternion

O = W.Omega()
SHAPE = (0.01, 0.007, 0.006, 0.005, 0.005, 0.0035)


def kinetic(ids):
    E = 0.
    for i in ids:
        st = O.bodies[i].state
        wb = st.ori.conjugate() * st.angVel
        E += 0.5 * st.mass * st.vel.squaredNorm() + 0.5 * sum(st.inertia[k] * wb[k] ** 2 for k in range(3))
    return E


def randomOri(rng):
    return Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))


def angleBetween(q1, q2):
    """The turn from q1 to q2 [rad], in [0, pi]."""
    a = (q1.conjugate() * q2).normalized().toAxisAngle()[1]
    return min(a, 2 * math.pi - a)


def states(ids):
    return [tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) + tuple(O.bodies[i].state.angVel)
            + tuple(O.bodies[i].state.ori) for i in ids]


# --- the body -----------------------------------------------------------------------------------

def test_body_has_the_polyhedrons_exact_mass_centroid_and_inertia():
    O.reset()
    mat = W.FrictMat(density=2650)
    s = pe.AngularPolyEllipsoid(SHAPE, 2)
    q = Quaternion(Vector3(1, 2, 3).normalized(), 0.7)
    b = pe.body(s, mat, pos=Vector3(1, 2, 3), ori=q)
    assert b.state.mass == pytest.approx(2650 * s.volume, rel=1e-14)
    # the polyhedron's own volume, below the smooth particle's (it is inscribed)
    assert s.volume < pe.PolyEllipsoid(SHAPE).volume
    for k in range(3):
        assert b.state.inertia[k] == pytest.approx(2650 * s.principalInertia[k], rel=1e-14)
    assert (b.state.pos - (Vector3(1, 2, 3) + q * s.centroid)).norm() < 1e-15
    # the proxy sphere: volume-equivalent, out of YADE's collider
    assert b.shape.radius == pytest.approx((3 * s.volume / (4 * math.pi)) ** (1 / 3.), rel=1e-14)
    assert b.mask == 0 and not b.bounded and b.aspherical
    i = O.bodies.append(b)
    assert pe.isPolyEllipsoid(i) and pe.isAngular(i) and pe.shapeOf(i) is s
    pos, ori = pe.shapePose(O.bodies[i])
    assert (pos - Vector3(1, 2, 3)).norm() < 1e-14
    assert angleBetween(ori, q) < 1e-7
    smooth = O.bodies.append(pe.body(pe.PolyEllipsoid(SHAPE), mat))
    assert pe.isPolyEllipsoid(smooth) and not pe.isAngular(smooth)


@pytest.mark.parametrize('axes, level, named', [
    (SHAPE, 5, 'level'), (SHAPE, -1, 'level'),
    ((0.01, -0.007, 0.006, 0.005, 0.005, 0.0035), 2, '-0.007'),
    ((0.01, 0.007, 0.0, 0.005, 0.005, 0.0035), 2, 'semi'),
    ((0.01, 0.007, float('nan'), 0.005, 0.005, 0.0035), 2, 'nan')])
def test_bad_shape_is_refused_naming_the_value(axes, level, named):
    with pytest.raises(ValueError, match=named):
        pe.body(pe.AngularPolyEllipsoid(axes, level), W.FrictMat(density=2650))


def test_shape_of_a_loaded_scene_is_angular_again(tmp_path):
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    i = O.bodies.append(pe.body(pe.AngularPolyEllipsoid(SHAPE, 3), mat, pos=(0, 0, 0.02)))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(gravity=(0, 0, -9.81))]
    O.dt = 1e-5
    O.step()
    path = str(tmp_path / 'one.yade.gz')
    pe.save(path)
    O.load(path)
    s = pe.shapeOf(i)
    assert isinstance(s, pe.AngularPolyEllipsoid) and s.level == 3 and tuple(s.semiAxes) == SHAPE
    assert pe.isAngular(i)


# --- refusals -----------------------------------------------------------------------------------

def _oneAngular(law):
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    i = O.bodies.append(pe.body(pe.AngularPolyEllipsoid(SHAPE, 1), mat, pos=(0, 0, 0.02)))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(law=law), W.NewtonIntegrator(gravity=(0, 0, -9.81))]
    O.dt = 1e-5
    return i, mat


def test_mindlin_with_angular_bodies_is_refused():
    i, _ = _oneAngular('Mindlin')
    # at the bind (refresh binds now; a step binds first), a ValueError (YADE's PyRunner re-raises
    # it as a RuntimeError with the message)
    with pytest.raises(ValueError, match="angular poly-ellipsoid %d: law 'Mindlin'" % i):
        pe.refresh()
    with pytest.raises(Exception, match="angular poly-ellipsoid %d: law 'Mindlin'" % i):
        O.step()


def test_angular_beside_smooth_particles_take_the_smooth_angular_contact():
    """The bind takes both kinds; a smooth pebble and an angular one pressed together get their
    contact (Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom), whichever comes first in O.bodies:
    the angular pebble's vertex (-a-, 0, 0) 1e-4 into the smooth one's a+ pole."""
    for smoothFirst in (False, True):
        O.reset()
        mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
        smooth = pe.body(pe.PolyEllipsoid(SHAPE), mat, pos=(0, 0, 0))
        angular = pe.body(pe.AngularPolyEllipsoid(SHAPE, 2), mat, pos=(SHAPE[0] + SHAPE[1] - 1e-4, 0, 0))
        ids = [O.bodies.append(b) for b in ((smooth, angular) if smoothFirst else (angular, smooth))]
        O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(gravity=(0, 0, 0))]
        O.dt = 0.1 * pe.criticalTimeStep()
        pe.refresh()
        O.step()
        c = pe.counters()
        assert c['nonConverged'] == 0 and c['contacts'] == 1, c
        cc = pe.contacts()
        assert (cc['id1'][0], cc['id2'][0]) == tuple(ids)
        # the vertex's overlap along x (the smooth pole's normal: the minimum translation distance)
        assert cc['penetrationDepth'][0] == pytest.approx(1e-4, rel=1e-9)
        # each pushed away from the other along x
        s, a = smooth.id, angular.id
        assert O.forces.f(s)[0] < 0 < O.forces.f(a)[0]
        assert O.forces.f(s)[0] == pytest.approx(-O.forces.f(a)[0], rel=1e-12)


# --- resting, settling, bits --------------------------------------------------------------------

def _restOnFloor(floor, steps=60000, damping=0.8, seed=3):
    """One level-2 particle dropped on a floor of the given kind and settled with strong local
    damping, its leftover spin about the vertical (which no torque damps) then stopped: (id, floor ids)."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    rng = random.Random(seed)
    i = O.bodies.append(pe.body(pe.AngularPolyEllipsoid(SHAPE, 2), mat, pos=(0, 0, 0.012), ori=randomOri(rng)))
    if floor == 'wall':
        f = [O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))]
    elif floor == 'box':
        f = [O.bodies.append(utils.box((0, 0, -0.01), (0.05, 0.05, 0.01), fixed=True, material=mat))]
    else:
        L = 0.05
        f = [O.bodies.append(utils.facet([Vector3(-L, -L, 0), Vector3(L, -L, 0), Vector3(L, L, 0)], fixed=True, material=mat)),
             O.bodies.append(utils.facet([Vector3(-L, -L, 0), Vector3(L, L, 0), Vector3(-L, L, 0)], fixed=True, material=mat))]
    newton = W.NewtonIntegrator(damping=damping, gravity=(0, 0, -9.81))
    O.engines = [W.ForceResetter(), pe.Engine(), newton]
    O.dt = 0.5 * pe.criticalTimeStep()
    pe.run(steps)
    pe.setAngularVelocity(O.bodies[i], Vector3(0, 0, 0))
    return i, f, newton


def _restingDrift(i, steps):
    """Translation [m] and turn [rad] of body i over steps more steps, and its last speed [m/s]."""
    st = O.bodies[i].state
    p0, q0 = Vector3(st.pos), Quaternion(st.ori)
    pe.run(steps)
    st = O.bodies[i].state
    return (st.pos - p0).norm(), angleBetween(q0, st.ori), st.vel.norm()


@pytest.mark.parametrize('seed', [3, 4])
def test_resting_on_a_face_on_a_wall_stays_at_rest(seed):
    i, walls, newton = _restOnFloor('wall', steps=100000, seed=seed)
    newton.damping = 0.4   # YADE's usual local damping from here on
    c = pe.contacts()
    assert len(c['id1']) == 1 and c['id1'][0] == walls[0]
    # on a face: the contact point is the patch centre, under the centroid
    st = O.bodies[i].state
    assert math.hypot(c['contactPoint'][0][0] - st.pos[0], c['contactPoint'][0][1] - st.pos[1]) < 0.5 * min(SHAPE)
    moved, turn, speed = _restingDrift(i, 20000)
    assert moved < 1e-9 and turn < 1e-7 and speed < 1e-9, (moved, turn, speed)
    # The weight rests on the wall, and nothing else moves it.
    assert -O.forces.f(walls[0])[2] == pytest.approx(O.bodies[i].state.mass * 9.81, rel=1e-6)
    assert pe.counters()['nonConverged'] == 0


@pytest.mark.parametrize('floor', ['box', 'facets'])
def test_a_box_or_facets_carry_the_particle_as_a_wall_does(floor):
    i, f, _ = _restOnFloor(floor, steps=20000)
    st = O.bodies[i].state
    c = pe.contacts()
    assert set(c['id1']) <= set(f) and len(c['id1']) >= 1
    # resting low, on its floor: above it by no more than its semi-axes, and not through it
    pos, ori = pe.shapePose(O.bodies[i])
    lowest = min((pos + ori * v)[2] for v in pe.shapeOf(i).vertices())
    assert -1e-5 < lowest < 0, lowest
    assert st.pos[2] < max(SHAPE)
    assert pe.counters()['nonConverged'] == 0


def test_a_sphere_bounces_off_an_angular_particle():
    i, walls, _ = _restOnFloor('wall', steps=20000)
    p = O.bodies[i].state.pos
    mat = O.bodies[i].material
    s = O.bodies.append(utils.sphere((p[0], p[1], p[2] + 0.015), 0.002, material=mat))
    seen = None
    for k in range(4000):
        pe.run(1)
        c = pe.contacts()
        hit = [j for j in range(len(c['id1'])) if c['id1'][j] == s]
        if hit:
            seen = (c['id2'][hit[0]], c['penetrationDepth'][hit[0]], c['normal'][hit[0]])
            break
    assert seen is not None
    # body 1 the sphere, body 2 the particle, the normal from the sphere down into it
    assert seen[0] == i and seen[1] > 0 and seen[2][2] < -0.5, seen
    for k in range(2000):
        pe.run(1)
        if s not in set(pe.contacts()['id1']):
            break
    assert O.bodies[s].state.vel[2] > 0 and O.bodies[s].state.pos[2] > p[2]   # thrown back up
    assert pe.counters()['nonConverged'] == 0


def rain(n=30, threads=0, seed=11, level=2, sleeping=True, mixed=False):
    """n angular particles of random shapes rained into a box of walls (mixed: every other one a
    smooth poly-ellipsoid)."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.4, density=2600))
    rng = random.Random(seed)
    ids = []
    side = 3
    for k in range(n):
        axes = tuple(a * rng.uniform(0.7, 1.3) for a in SHAPE)
        i, j, l = k % side, (k // side) % side, k // side ** 2
        shape = pe.PolyEllipsoid(axes) if mixed and k % 2 else pe.AngularPolyEllipsoid(axes, level)
        b = pe.body(shape, mat,
                    pos=Vector3(0.022 * (i - 1), 0.022 * (j - 1), 0.015 + 0.022 * l), ori=randomOri(rng))
        b.state.vel = Vector3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), -0.3)
        ids.append(O.bodies.append(b))
    half = 0.045
    walls = O.bodies.append(utils.aabbWalls([Vector3(-half, -half, 0), Vector3(half, half, 0.3)], thickness=0.01,
                                            material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(threads=threads, sleepingPairs=sleeping),
                 W.NewtonIntegrator(damping=0.4, gravity=(0, 0, -9.81))]
    O.dt = 0.5 * pe.criticalTimeStep()
    return ids, walls, half


def test_thirty_angular_particles_settle_in_a_box():
    ids, walls, half = rain(threads=2)
    O.run(15000, True)
    for chunk in range(10):
        if pe.unbalancedForce() < 0.05:
            break
        O.run(5000, True)
    c = pe.counters()
    assert pe.unbalancedForce() < 0.05
    assert c['nonConverged'] == 0
    for i in ids:
        st = O.bodies[i].state
        assert all(math.isfinite(x) for x in tuple(st.pos) + tuple(st.vel) + tuple(st.angVel))
        pos, ori = pe.shapePose(O.bodies[i])
        lowest = min((pos + ori * v)[2] for v in pe.shapeOf(i).vertices())
        assert lowest > -1e-3 * min(SHAPE), (i, lowest)   # no body below the floor, beyond a contact's depth
        assert abs(st.pos[0]) < half and abs(st.pos[1]) < half
    cc = pe.contacts()
    pp = [(a, b) for a, b in zip(cc['id1'], cc['id2']) if a in ids and b in ids]
    assert len(pp) > 20   # a heap: particles rest on particles
    assert cc['penetrationDepth'].max() < 0.1 * min(SHAPE)
    # the walls carry the weight (settled to a few per cent)
    weight = sum(O.bodies[i].state.mass for i in ids) * 9.81
    assert -sum(O.forces.f(w)[2] for w in walls) == pytest.approx(weight, rel=0.1)


def test_one_and_two_threads_end_on_identical_bits():
    runs = []
    for threads in (1, 2):
        ids, _, _ = rain(threads=threads)
        O.run(8000, True)
        assert pe.counters()['contacts'] > 5
        runs.append(states(ids))
    assert runs[0] == runs[1]


def test_two_threads_share_a_large_angular_scene_on_the_bits_of_one():
    """Above the engine's parallel thresholds (>= 256 bodies, >= 512 pairs)."""
    runs = []
    for threads in (1, 2):
        O.reset()
        mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.4, density=2600))
        rng = random.Random(5)
        ids = []
        for k in range(343):
            i, j, l = k % 7, (k // 7) % 7, k // 49
            axes = tuple(a * rng.uniform(0.8, 1.2) for a in SHAPE)
            ids.append(O.bodies.append(pe.body(pe.AngularPolyEllipsoid(axes, 1), mat,
                                               pos=Vector3(0.011 * i, 0.011 * j, 0.012 + 0.011 * l), ori=randomOri(rng))))
        O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
        O.engines = [W.ForceResetter(), pe.Engine(threads=threads), W.NewtonIntegrator(damping=0.4, gravity=(0, 0, -9.81))]
        O.dt = 0.5 * pe.criticalTimeStep()
        O.run(40, True)
        c = pe.counters()
        assert c['pairsTested'] / c['steps'] >= 512 and c['contacts'] > 50 and c['nonConverged'] == 0, c
        runs.append(states(ids))
    assert runs[0] == runs[1]


def checkpointResumes(path, ids):
    """Saves the scene to `path`, runs 3000 steps, loads it and runs the same 3000 steps: True if the
    bodies `ids` end in the same states, to the bit."""
    saved = O.iter
    pe.save(path)
    O.run(3000, True)
    straight = states(ids)
    O.load(path)
    assert O.iter == saved
    O.run(3000, True)
    return states(ids) == straight


def test_checkpoint_resumes_exactly(tmp_path):
    ids, _, _ = rain()
    O.run(8000, True)
    assert pe.counters()['contacts'] > 5
    assert checkpointResumes(str(tmp_path / 'rain.yade.gz'), ids)


def test_sleeping_pairs_change_no_bit():
    got = []
    for sleeping in (False, True):
        ids, _, _ = rain(sleeping=sleeping)
        O.run(5000, True)
        got.append((states(ids), pe.counters()['pairsAsleep']))
    assert got[0][0] == got[1][0]
    assert got[0][1] == 0 and got[1][1] > 0


# --- energy ------------------------------------------------------------------------------------

def collide(dtFraction, phase, level=2, point='patch'):
    """Elastic frictionless collision of two angular particles, no damping: relative change of the
    kinetic energy from before to after contact; phase in [0, 1) shifts the first touch in a step."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0, density=2600))
    s = pe.AngularPolyEllipsoid(SHAPE, level)
    a = O.bodies.append(pe.body(s, mat, pos=Vector3(0, 0, 0), ori=Quaternion(Vector3(1, 2, 3).normalized(), 0.4)))
    O.dt = dtFraction * pe.criticalTimeStep()
    x = 0.0175 + 1e-3 + phase * O.dt
    b = O.bodies.append(pe.body(s, mat, pos=Vector3(x, 0.002, 0.001), ori=Quaternion(Vector3(-1, 0, 2).normalized(), 1.1)))
    O.bodies[a].state.vel = Vector3(0.5, 0, 0)
    O.bodies[b].state.vel = Vector3(-0.5, 0, 0)
    O.engines = [W.ForceResetter(), pe.Engine(angularContactPoint=point), W.NewtonIntegrator(damping=0)]
    E0 = kinetic([a, b])
    O.run(int(0.004 / O.dt), True)
    c = pe.counters()
    assert c['newContacts'] >= 1 and c['contacts'] == 0 and c['nonConverged'] == 0, c
    return abs(kinetic([a, b]) - E0) / E0


def test_elastic_collision_at_the_witness_points_conserves_energy_better_as_dt_shrinks():
    """Engine(angularContactPoint='witness'): the force acts where the gradient of the depth's
    energy does, so only the integrator's error is left."""
    phases = [k / 4 for k in range(4)]
    errs = [np.mean([collide(f, p, point='witness') for p in phases]) for f in (0.1, 0.025)]
    assert errs[0] < 2e-3 and errs[1] < 0.4 * errs[0], errs


def test_elastic_collision_keeps_kinetic_energy_to_a_few_per_cent():
    errs = [collide(0.1, p) for p in (0, 0.5)]
    assert max(errs) < 0.05, errs


@pytest.mark.xfail(strict=True, reason=(
    'the angular functors put the force at the centroid of the overlap patch, not at the witness '
    '(support) points, where the gradient of 1/2 kn depth^2 acts: the normal force does work over '
    'a collision, ~3 % at any dt (dt 0.1 and 0.025 of criticalTimeStep: 3.2 % and 3.3 %); with the '
    'witnesses\' midpoint (angularContactPoint=\'witness\') the error is 1.1e-3 and 2.7e-4'))
def test_elastic_collision_conserves_energy_better_as_dt_shrinks():
    phases = [k / 4 for k in range(4)]
    errs = [np.mean([collide(f, p) for p in phases]) for f in (0.1, 0.025)]
    assert errs[1] < 0.5 * errs[0], errs


# --- output -------------------------------------------------------------------------------------

def test_vtk_writes_the_polyhedron(tmp_path):
    s = pe.AngularPolyEllipsoid(SHAPE, 1)
    path = vtk.writeShapes(str(tmp_path / 'a.vtk'), [(s, Vector3(0, 0, 0), Quaternion.Identity)])
    text = open(path).read()
    assert 'POINTS %d double' % s.vertexCount in text
    assert 'POLYGONS %d' % len(s.faces()) in text


def test_vtk_surfaces_of_a_scene_hold_the_angular_bodies(tmp_path):
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    s = pe.AngularPolyEllipsoid(SHAPE, 2)
    O.bodies.append(pe.body(s, mat, pos=(0, 0, 0.02)))
    O.bodies.append(pe.body(s, mat, pos=(0.03, 0, 0.02)))
    text = open(vtk.writeSurfaces(str(tmp_path / 's.vtk'))).read()
    assert 'POINTS %d double' % (2 * s.vertexCount) in text
    assert 'POLYGONS %d' % (2 * len(s.faces())) in text


# --- samplers and YADE's own polyhedra ------------------------------------------------------------

def test_random_packing_with_angularity_places_angular_particles():
    from polyellipsoid import pack
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    shapes = pack.pebbleShapes(4, seed=2)
    bodies = pack.randomPacking(shapes, [4e-3] * 12, ((0, 0, 0), (0.02, 0.02, 0.03)), material=mat, angularity=2)
    ids = O.bodies.append(bodies)
    for i in ids:
        s = pe.shapeOf(i)
        assert isinstance(s, pe.AngularPolyEllipsoid) and s.level == 2
        assert 2 * s.equivalentRadius == pytest.approx(4e-3, rel=1e-12)
    O.bodies.append(utils.aabbWalls([Vector3(0, 0, 0), Vector3(0.02, 0.02, 0.03)], thickness=0.002, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0.4, gravity=(0, 0, -9.81))]
    O.dt = 0.5 * pe.criticalTimeStep()
    O.step()
    # placed apart: no two polyhedra touch at the start
    c = pe.contacts()
    assert not [1 for a, b in zip(c['id1'], c['id2']) if a in ids and b in ids]
    with pytest.raises(ValueError, match='angularity = 5'):
        pack.randomPacking(shapes, [4e-3], ((0, 0, 0), (0.02, 0.02, 0.03)), angularity=5)


def test_to_polyhedra_is_the_same_polyhedron_in_yade():
    s = pe.AngularPolyEllipsoid(SHAPE, 2)
    q = Quaternion(Vector3(1, 2, 3).normalized(), 0.7)
    ours = pe.body(s, W.FrictMat(density=2650), pos=Vector3(1, 2, 3), ori=q)
    theirs = pe.toPolyhedra(s, W.PolyhedraMat(density=2650), pos=Vector3(1, 2, 3), ori=q)
    assert theirs.state.mass == pytest.approx(ours.state.mass, rel=1e-9)
    assert (theirs.state.pos - ours.state.pos).norm() < 1e-12
    assert sorted(theirs.state.inertia) == pytest.approx(sorted(ours.state.inertia), rel=1e-8)
    with pytest.raises(ValueError, match='level'):
        pe.toPolyhedra(pe.PolyEllipsoid(SHAPE), W.PolyhedraMat(density=2650))
    assert len(pe.toPolyhedra(pe.PolyEllipsoid(SHAPE), W.PolyhedraMat(density=2650), level=1).shape.v) == 18


def test_angular_pebbles_thrown_against_the_elastic_sheet():
    """The engine's own membrane: its triangles are facets to the angular particles too."""
    from polyellipsoid import membrane
    O.reset()
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0.3)]
    sheetMat = W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0., density=0., label='sheet')
    walls = W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0., density=0., label='walls')
    O.materials.append(sheetMat)
    O.materials.append(walls)
    H = 0.02
    bottom = O.bodies.append(utils.wall(0., axis=2, sense=1, material=walls))
    top = O.bodies.append(utils.wall(H, axis=2, sense=-1, material=walls))
    m = membrane.elasticMembrane((0, 0, 0), 0.01, H, 12, 4e-4, 100., 1e-4, sheetMat, bottom, top)
    mat = W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650, label='grain')
    O.materials.append(mat)
    shape = pe.AngularPolyEllipsoid((2e-3, 1.5e-3, 1.8e-3, 1.4e-3, 1.2e-3, 1.3e-3), 2)
    ids = []
    for k in range(6):
        a = 2 * math.pi * k / 6
        b = O.bodies.append(pe.body(shape, mat, pos=Vector3(0.006 * math.cos(a), 0.006 * math.sin(a), 0.005 + 0.002 * k)))
        O.bodies[b].state.vel = Vector3(math.cos(a) - 0.8 * math.sin(a), math.sin(a) + 0.8 * math.cos(a), 0.3)
        ids.append(b)
    m.release()
    m.setPressure(1e3)
    O.dt = min(1e-6, 0.5 * min(pe.criticalTimeStep(), m.criticalTimeStep()))
    onSheet = set()
    for k in range(20):
        pe.run(150)
        c = pe.contacts()
        onSheet |= {int(a) for a, b in zip(c['id1'], c['id2']) if a >= 2 ** 20 and b in ids}
    assert len(onSheet) >= 6, onSheet   # the pebbles met the sheet's triangles
    assert pe.counters()['nonConverged'] == 0
    for i in ids:
        st = O.bodies[i].state
        assert all(math.isfinite(x) for x in tuple(st.pos) + tuple(st.vel))
        assert math.hypot(st.pos[0], st.pos[1]) < 0.0125   # held in by the membrane


def test_a_rebind_that_changes_nothing_changes_no_bit():
    got = []
    for rebind in (False, True):
        ids, _, _ = rain()
        O.run(8000, True)
        if rebind:
            pe.refresh()   # a new core, the contacts (warm vertices too) adopted in memory
        O.run(2000, True)
        assert pe.counters()['contacts'] > 5
        got.append(states(ids))
    assert got[0] == got[1]


# --- a heap of smooth and angular pebbles -------------------------------------------------------

def smoothAngularPairs(ids):
    cc = pe.contacts()
    return sum(1 for a, b in zip(cc['id1'], cc['id2'])
               if a in ids and b in ids and pe.isAngular(int(a)) != pe.isAngular(int(b)))


def test_a_mixed_heap_of_smooth_and_angular_pebbles_settles():
    ids, walls, half = rain(threads=2, mixed=True)
    assert sum(pe.isAngular(i) for i in ids) == 15
    O.run(15000, True)
    for chunk in range(10):
        if pe.unbalancedForce() < 0.05:
            break
        O.run(5000, True)
    c = pe.counters()
    assert pe.unbalancedForce() < 0.05
    assert c['nonConverged'] == 0
    for i in ids:
        st = O.bodies[i].state
        assert all(math.isfinite(x) for x in tuple(st.pos) + tuple(st.vel) + tuple(st.angVel))
        assert abs(st.pos[0]) < half and abs(st.pos[1]) < half and st.pos[2] > 0
    assert smoothAngularPairs(ids) > 5   # smooth pebbles rest on angular ones and the other way round
    cc = pe.contacts()
    assert cc['penetrationDepth'].max() < 0.1 * min(SHAPE)
    weight = sum(O.bodies[i].state.mass for i in ids) * 9.81
    assert -sum(O.forces.f(w)[2] for w in walls) == pytest.approx(weight, rel=0.1)


def test_a_mixed_heap_on_one_and_two_threads_ends_on_identical_bits():
    runs = []
    for threads in (1, 2):
        ids, _, _ = rain(threads=threads, mixed=True)
        O.run(10000, True)
        assert smoothAngularPairs(ids) > 2
        runs.append(states(ids))
    assert runs[0] == runs[1]


def test_a_mixed_heap_resumes_a_checkpoint_exactly(tmp_path):
    ids, _, _ = rain(mixed=True)
    O.run(10000, True)
    assert smoothAngularPairs(ids) > 2
    assert checkpointResumes(str(tmp_path / 'mixed.yade.gz'), ids)


def test_a_rebind_of_a_mixed_heap_changes_no_bit():
    got = []
    for rebind in (False, True):
        ids, _, _ = rain(mixed=True)
        O.run(9000, True)
        if rebind:
            pe.refresh()
        O.run(2000, True)
        assert smoothAngularPairs(ids) > 2
        got.append(states(ids))
    assert got[0] == got[1]


def test_sleeping_pairs_of_a_mixed_heap_change_no_bit():
    got = []
    for sleeping in (False, True):
        ids, _, _ = rain(sleeping=sleeping, mixed=True)
        O.run(5000, True)
        got.append((states(ids), pe.counters()['pairsAsleep']))
    assert got[0][0] == got[1][0]
    assert got[0][1] == 0 and got[1][1] > 0
