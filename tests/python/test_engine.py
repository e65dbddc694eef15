"""The engine in YADE's loop: energy, checkpoints, periodic cells, deposition, bad states."""
import math
import os
import random

import numpy as np
import pytest

import polyellipsoid as pe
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


def collide(dtFraction, phase):
    """Elastic frictionless collision of two asymmetric particles, no damping: relative change of
    the kinetic energy from before to after contact. phase in [0, 1) shifts the first touch within a
    time step."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0, density=2600))
    s = pe.PolyEllipsoid(SHAPE)
    a = O.bodies.append(pe.body(s, mat, pos=Vector3(0, 0, 0), ori=Quaternion(Vector3(1, 2, 3).normalized(), 0.4)))
    O.dt = dtFraction * pe.criticalTimeStep()
    x = 0.0175 + 1e-3 + phase * 1.0 * O.dt   # relative speed 1 m/s: phase * dt of flight
    b = O.bodies.append(pe.body(s, mat, pos=Vector3(x, 0.002, 0.001), ori=Quaternion(Vector3(-1, 0, 2).normalized(), 1.1)))
    O.bodies[a].state.vel = Vector3(0.5, 0, 0)
    O.bodies[b].state.vel = Vector3(-0.5, 0, 0)
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0)]
    E0 = kinetic([a, b])
    O.run(int(0.004 / O.dt), True)
    c = pe.counters()
    assert c['newContacts'] == 1 and c['contacts'] == 0 and c['nonConverged'] == 0
    return abs(kinetic([a, b]) - E0) / E0


def test_elastic_collision_conserves_energy_and_converges_with_dt():
    # One collision's error swings with where in a step the first touch falls (and with octant
    # changes of the contact point); averaged over that phase it shows the integrator's order.
    phases = [k / 6 for k in range(6)]
    fractions = (0.1, 0.05, 0.025, 0.0125)
    errs = [np.mean([collide(f, p) for p in phases]) for f in fractions]
    assert max(collide(0.1, p) for p in phases) < 0.01
    assert all(e1 > e2 for e1, e2 in zip(errs, errs[1:])), errs
    # About fourfold per halving of dt: a least-squares order of 2 on log-log axes.
    order = np.polyfit(np.log(fractions), np.log(errs), 1)[0]
    assert 1.6 < order < 2.6, (order, errs)


def deposit(n, seed=1, steps=30000, shapes=None):
    O.reset()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.4, density=2600))
    rng = random.Random(seed)
    shapes = shapes or [pe.PolyEllipsoid(tuple(a * rng.uniform(0.8, 1.2) for a in SHAPE)) for _ in range(8)]
    side = int(math.ceil(n ** (1 / 3.)))
    ids = []
    for k in range(n):
        i, j, l = k % side, (k // side) % side, k // side ** 2
        q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
        ids.append(O.bodies.append(pe.body(shapes[k % len(shapes)], mat,
                                           pos=Vector3(0.022 * (i - side / 2 + 0.5), 0.022 * (j - side / 2 + 0.5), 0.015 + 0.022 * l),
                                           ori=q)))
    half = 0.011 * side + 0.01
    walls = O.bodies.append(utils.aabbWalls([Vector3(-half, -half, 0), Vector3(half, half, 0.05 + 0.022 * (n // side ** 2 + 1))],
                                            thickness=0.01, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0.4, gravity=(0, 0, -9.81))]
    O.dt = 0.5 * pe.criticalTimeStep()
    O.run(steps, True)
    return ids, walls, half


def test_deposition_settles_and_walls_carry_the_weight():
    ids, walls, half = deposit(125, steps=20000)
    # Settled to 1e-4: the particles' summed resultant, which is what separates the walls' reaction
    # from the weight, is at most that share of the summed contact forces (a few weights in a heap
    # five particles deep). At 1e-2 a collective sway of the heap still moved the reaction by 1.4e-3.
    for chunk in range(8):
        if pe.unbalancedForce() < 1e-4:
            break
        O.run(10000, True)
    c = pe.counters()
    assert c['nonConverged'] == 0
    assert pe.unbalancedForce() < 1e-4
    weight = sum(O.bodies[i].state.mass for i in ids) * 9.81
    Fz = sum(O.forces.f(w)[2] for w in walls)
    assert -Fz == pytest.approx(weight, rel=1e-3)
    for i in ids:
        p = O.bodies[i].state.pos
        assert abs(p[0]) < half and abs(p[1]) < half and p[2] > 0
    # No particle inside another by more than half its least semi-axis.
    cc = pe.contacts()
    assert cc['penetrationDepth'].max() < 0.5 * min(SHAPE)
    # The Love-Weber stress of a settled heap is compressive vertically.
    s = pe.getStress(volume=(2 * half) ** 2 * 0.05)
    assert s[2, 2] < 0


def test_checkpoint_resumes_exactly(tmp_path):
    ids, walls, half = deposit(27, steps=3000)
    path = str(tmp_path / 'run.yade.gz')
    pe.save(path)
    O.run(2000, True)
    straight = [tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) for i in ids]
    O.load(path)
    assert O.iter == 3000
    O.run(2000, True)
    resumed = [tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) for i in ids]
    assert np.max(np.abs(np.array(straight) - np.array(resumed))) <= 1e-12 * np.max(np.abs(straight))


def lattice(side, pitch=0.012, threads=1, seed=5):
    """side**3 particles on a cubic lattice above a floor wall, pitch so close that the boxes of
    neighbours overlap: many pairs, some contacts."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.4, density=2600))
    rng = random.Random(seed)
    shapes = [pe.PolyEllipsoid(tuple(a * rng.uniform(0.8, 1.2) for a in SHAPE)) for _ in range(8)]
    ids = []
    for k in range(side ** 3):
        i, j, l = k % side, (k // side) % side, k // side ** 2
        q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
        ids.append(O.bodies.append(pe.body(shapes[k % 8], mat, pos=Vector3(pitch * i, pitch * j, 0.012 + pitch * l), ori=q)))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(threads=threads), W.NewtonIntegrator(damping=0.4, gravity=(0, 0, -9.81))]
    O.dt = 0.5 * pe.criticalTimeStep()
    return ids


def processThreads():
    return len(os.listdir('/proc/self/task'))


def test_thread_count_changes_nothing_but_speed(tmp_path):
    """From one checkpoint, 1 and 2 threads give the same bits, in a scene above every parallel
    threshold of the engine: >= 256 bodies (poses and boxes, sums per body), >= 512 pairs (pair
    list, pairs), >= 4096 pairs (the incidence's blocks). With 2 the engine runs its worker: the
    process has one thread more than with 1 (the only sign of the pool the public surface shows;
    that the worker took chunks is not observable from here)."""
    ids = lattice(10, pitch=0.011)
    O.run(20, True)
    path = str(tmp_path / 'run.yade.gz')
    pe.save(path)
    runs, threads = [], []
    for n in (1, 2):
        O.load(path)
        pe.setThreads(n)
        O.run(60, True)
        threads.append(processThreads())
        c = pe.counters()
        assert len(ids) >= 256 and c['candidatePairs'] >= 4096, c   # the pair list: candidates + wall pairs
        assert c['pairsTested'] / c['steps'] >= 4096 and c['contacts'] > 100 and c['nonConverged'] == 0, c
        runs.append([tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.angVel) for i in ids])
        # The phases' times are parts of the compiled work's.
        phases = [c[k] for k in ('posesSeconds', 'broadPhaseSeconds', 'pairsSeconds', 'sumsSeconds')]
        assert min(phases) >= 0 and c['pairsSeconds'] > 0
        assert sum(phases) <= c['computeSeconds']
    assert runs[0] == runs[1]
    assert threads[1] == threads[0] + 1, threads
    with pytest.raises(ValueError, match='threads = -1'):
        pe.setThreads(-1)
    with pytest.raises(ValueError, match='threads = 1.5'):
        pe.setThreads(1.5)


def test_two_threads_inside_yade_give_the_bits_of_one():
    """Enough bodies and pairs that the engine's workers share the loops (>= 256 bodies, >= 512
    pairs), inside YADE's own simulation thread, with the count changed between steps."""
    runs = []
    for threads in ((1, 1), (2, 1), (2, 2)):
        ids = lattice(9, threads=threads[0])
        O.run(20, True)
        pe.setThreads(threads[1])
        O.run(20, True)
        c = pe.counters()
        assert c['pairsTested'] / c['steps'] >= 512 and c['contacts'] > 50 and c['nonConverged'] == 0
        runs.append([tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.angVel) for i in ids])
    assert runs[1] == runs[0] and runs[2] == runs[0]


def test_checkpoint_saved_with_plain_O_save_is_refused(tmp_path):
    deposit(8, steps=500)
    path = str(tmp_path / 'plain.yade.gz')
    O.save(path)
    O.run(100, True)   # the live engine moves on: the file's scene is now an earlier one
    O.load(path)
    with pytest.raises(Exception, match='no engine state'):
        O.step()


def test_corrupt_checkpoint_state_is_refused(tmp_path):
    deposit(8, steps=500)
    path = str(tmp_path / 'run.yade.gz')
    pe.save(path)
    O.run(100, True)
    O.load(path)
    key = [k for k in O.tags.keys() if k.endswith('.state')][0]
    O.tags[key] = O.tags[key].replace('pairs', 'pears')
    with pytest.raises(Exception, match='corrupt'):
        O.step()
    # Nothing was lost: the same file loads and runs.
    O.load(path)
    O.step()
    assert O.iter == 501


def test_periodic_contact_across_the_boundary():
    # Two particles touching through the cell boundary, and the same pair inside the cell: same force.
    def run(periodic):
        O.reset()
        mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.4, density=2600))
        s = pe.PolyEllipsoid(SHAPE)
        L = 0.1
        if periodic:
            O.periodic = True
            O.cell.setBox(L, L, L)
            xa, xb = 0.004, L - 0.0125   # 0.5 mm overlap through the boundary
        else:
            xa, xb = 0.05 + 0.004, 0.05 - 0.0125
        a = O.bodies.append(pe.body(s, mat, pos=Vector3(xa, 0.05, 0.05)))
        b = O.bodies.append(pe.body(s, mat, pos=Vector3(xb, 0.05, 0.05)))
        O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0)]
        O.dt = 0.1 * pe.criticalTimeStep()
        O.run(1, True)
        return O.forces.f(a), O.forces.f(b), pe.counters()['contacts']
    fa, fb, n = run(True)
    ga, gb, m = run(False)
    assert n == m == 1
    assert (fa - ga).norm() <= 1e-9 * ga.norm() and ga.norm() > 0
    assert (fb + fa).norm() <= 1e-12 * fa.norm()


def test_periodic_particle_crossing_keeps_its_contact():
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.4, density=2600))
    s = pe.PolyEllipsoid(SHAPE)
    O.periodic = True
    O.cell.setBox(0.1, 0.1, 0.1)
    a = O.bodies.append(pe.body(s, mat, pos=Vector3(0.095, 0.05, 0.05)))
    b = O.bodies.append(pe.body(s, mat, pos=Vector3(0.095, 0.05, 0.05 + 0.0084)))
    # Both carried at a prescribed velocity: the 0.1 mm overlap stays while they cross.
    for i in (a, b):
        O.bodies[i].state.blockedDOFs = 'xyzXYZ'
        O.bodies[i].state.vel = Vector3(0.5, 0, 0)
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0)]
    O.dt = 0.2 * pe.criticalTimeStep()
    counts = []
    for k in range(40):
        O.run(int(0.0004 / O.dt) + 1, True)
        counts.append(pe.counters()['contacts'])
    assert O.bodies[a].state.pos[0] > 0.1   # crossed the boundary
    assert all(c == 1 for c in counts), counts
    assert pe.counters()['newContacts'] == 1


def test_nan_state_is_refused_with_the_body_named():
    deposit(8, steps=10)
    O.bodies[3].state.vel = Vector3(float('nan'), 0, 0)
    with pytest.raises(Exception, match='body 3'):
        O.step()


def test_sliding_across_a_shared_facet_edge_keeps_one_continuous_contact():
    # A particle pressed into a floor of two YADE facets (a square split along its diagonal),
    # carried across the shared edge at constant overlap: one contact, constant normal force.
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.0, density=2600))
    L = 0.05
    f1 = O.bodies.append(utils.facet([(-L, -L, 0), (L, -L, 0), (L, L, 0)], material=mat))
    f2 = O.bodies.append(utils.facet([(-L, -L, 0), (L, L, 0), (-L, L, 0)], material=mat))
    s = pe.PolyEllipsoid(SHAPE)
    p = O.bodies.append(pe.body(s, mat, pos=Vector3(0.01, -0.01, 0.0035 - 1e-4)))
    O.bodies[p].state.blockedDOFs = 'xyzXYZ'
    O.bodies[p].state.vel = Vector3(-1, 1, 0)   # across the diagonal x = y
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0)]
    O.dt = 0.1 * pe.criticalTimeStep()
    fz = []
    n = int(0.02 / O.dt)
    for k in range(40):
        O.run(max(1, n // 40), True)
        assert pe.counters()['contacts'] == 1
        fz.append(O.forces.f(f1)[2] + O.forces.f(f2)[2])
    assert O.bodies[p].state.pos[0] < O.bodies[p].state.pos[1]   # it crossed
    fz = np.array(fz)
    assert fz.min() < 0 and (fz.max() - fz.min()) <= 1e-9 * abs(fz).max()
