"""A run whose body set changes: pluviation, erasures, friction changes keep every contact's history."""
import math
import random

import numpy as np
import pytest

import polyellipsoid as pe
from polyellipsoid import triaxial
from yade import wrapper as W, utils
from yade.minieigenHP import Vector3, Quaternion

from sliding_pair import slidingPair  # noqa: E402

O = W.Omega()
SHAPE = (0.01, 0.007, 0.006, 0.005, 0.005, 0.0035)


def shapes(seed=3):
    rng = random.Random(seed)
    return [pe.PolyEllipsoid(tuple(a * rng.uniform(0.8, 1.2) for a in SHAPE)) for _ in range(6)]


def heapScene(seed=3, friction=0.4, gravity=(0, 0, -9.81)):
    """A floor, and 27 pebbles on a lattice above it (ids 1..27)."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=friction, density=2600))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    rng = random.Random(seed)
    lib = shapes(seed)
    for k in range(27):
        i, j, l = k % 3, (k // 3) % 3, k // 9
        q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
        O.bodies.append(pe.body(lib[k % 6], mat, pos=Vector3(0.021 * i, 0.021 * j, 0.0055 + 0.021 * l), ori=q))
    O.engines = [W.ForceResetter(), pe.Engine(threads=1), W.NewtonIntegrator(damping=0.4, gravity=gravity)]
    O.dt = 0.5 * pe.criticalTimeStep()
    return mat, lib, rng


@pytest.fixture(scope='module')
def heap(tmp_path_factory):
    """The heap after 20000 steps (settling, sheared contacts), saved."""
    heapScene()
    O.run(20000, True)
    path = str(tmp_path_factory.mktemp('heap') / 'heap.yade.gz')
    pe.save(path)
    return path


def batches(lib, rng, top, n=5, per=4):
    """Where each batch of pebbles enters: 2.5 cm above the heap's top centroid, falling at 0.5 m/s."""
    out = []
    for b in range(n):
        batch = []
        for k in range(per):
            q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
            batch.append((lib[(b + k) % 6], Vector3(0.01 + 0.022 * (k % 2), 0.01 + 0.022 * (k // 2), top + 0.025), q))
        out.append(batch)
    return out


def states(ids):
    return [repr((O.bodies[i].state.pos, O.bodies[i].state.ori, O.bodies[i].state.vel, O.bodies[i].state.angVel))
            for i in ids]


def pluviate(path, mode):
    """From the saved heap (a loaded scene: its shapes found by id), 'append': batches appended
    every 100 steps; 'refresh': the same pebbles parked far away from the start, non-dynamic, moved
    into place at those steps and the engine refreshed; 'park': the same without the refresh."""
    O.load(path)
    mat = O.materials[0]
    lib = shapes()
    top = max(O.bodies[i].state.pos[2] for i in range(1, 28))
    plan = batches(lib, random.Random(9), top)
    parked = []
    if mode != 'append':
        for b, batch in enumerate(plan):
            for k, (s, p, q) in enumerate(batch):
                i = O.bodies.append(pe.body(s, mat, pos=Vector3(1 + 0.05 * (4 * b + k), 0, 1), ori=q))
                O.bodies[i].dynamic = False
                parked.append(i)
    O.run(100, True)
    contactsAtFirst = contactMap()
    k = landed = 0
    for batch in plan:
        for s, p, q in batch:
            b = pe.body(s, mat, pos=p, ori=q)
            if mode == 'append':
                O.bodies[O.bodies.append(b)].state.vel = Vector3(0, 0, -0.5)
            else:
                st = O.bodies[parked[k]].state
                st.pos, st.ori = b.state.pos, b.state.ori
                st.vel, st.angVel, st.angMom = Vector3(0, 0, -0.5), Vector3(0, 0, 0), Vector3(0, 0, 0)
                O.bodies[parked[k]].dynamic = True
            k += 1
        if mode == 'refresh':
            pe.refresh()
        O.run(100, True)
        landed = max(landed, sum(1 for i, j in contactMap() if j > 27))
    for _ in range(6):
        O.run(100, True)
        landed = max(landed, sum(1 for i, j in contactMap() if j > 27))
    return states(range(1 + 27 + k)), pe.contacts(), contactsAtFirst, landed, pe.counters()


def test_pluviation_equals_a_run_refreshed_without_change(heap):
    a, ca, first, landed, ka = pluviate(heap, 'append')
    b, cb, _, _, kb = pluviate(heap, 'refresh')
    c, cc, _, _, _ = pluviate(heap, 'park')
    # The heap's contacts carry shear when the batches come; the batches land on it.
    assert len(first) > 30 and sum(1 for n, s in first.values() if np.linalg.norm(s) > 0) > 30
    assert landed >= 3 and (pe.norms(ca['shearForce']) > 0).sum() > 10
    assert O.iter == 21200 and ka['nonConverged'] == kb['nonConverged'] == 0
    assert a == b   # every state, bit for bit
    assert a == c   # and the same as never rebinding at all
    for k in ('id1', 'id2', 'normalForce', 'shearForce'):
        assert (ca[k] == cb[k]).all() and (ca[k] == cc[k]).all(), k


def restingPebble(append):
    """A pebble held on the floor by static friction under gravity tilted 10 degrees; a far-away
    pebble appended after it settled (or not)."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.5, density=2600))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    s = pe.PolyEllipsoid(SHAPE)
    p = O.bodies.append(pe.body(s, mat, pos=Vector3(0, 0, 0.0035 - 2e-5)))
    g = 9.81 * Vector3(math.sin(math.radians(10)), 0, -math.cos(math.radians(10)))
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=0.4, gravity=g)]
    O.dt = 0.5 * pe.criticalTimeStep()
    O.run(4000, True)
    x0 = O.bodies[p].state.pos
    if append:
        O.bodies.append(pe.body(s, mat, pos=Vector3(1, 0, 1)))
    O.run(1000, True)
    c = pe.contacts()
    assert list(c['id2']) == [p]
    return (O.bodies[p].state.pos - x0).norm() / min(SHAPE), c['shearForce'][0], c['normalForce'][0], x0


def test_a_resting_pebble_does_not_move_when_a_far_pebble_is_appended():
    moved, fs, fn, x0 = restingPebble(append=False)
    moved2, fs2, fn2, x02 = restingPebble(append=True)
    # Static friction holds it: a shear force of about m g sin(10 deg), below the cap.
    assert np.linalg.norm(fs) > 0.1 * math.tan(math.radians(10)) * np.linalg.norm(fn)
    assert np.linalg.norm(fs) < math.tan(0.5) * np.linalg.norm(fn)
    assert x0 == x02 and moved == moved2 and (fs == fs2).all() and (fn == fn2).all()


def contactMap():
    c = pe.contacts()
    return {(int(a), int(b)): (tuple(n), tuple(s)) for a, b, n, s in
            zip(c['id1'], c['id2'], c['normalForce'], c['shearForce'])}


def test_erasing_a_body_drops_exactly_its_contacts(heap):
    O.load(heap)
    mat, lib = O.materials[0], shapes()
    before = contactMap()
    count = {}
    for a, b in before:
        count[a] = count.get(a, 0) + 1
        count[b] = count.get(b, 0) + 1
    victim = max((i for i in count if i != 0), key=lambda i: count[i])
    assert count[victim] >= 3
    O.bodies.erase(victim)
    pe.refresh()
    after = contactMap()
    assert after == {k: v for k, v in before.items() if victim not in k}   # the others' forces too
    O.run(10, True)
    assert all(victim not in k for k in contactMap())
    # Erased and stepped at once (the engine sees it by itself), then a pebble appended.
    other = max((i for i in count if i not in (0, victim)), key=lambda i: count[i])
    O.bodies.erase(other)
    O.step()
    new = O.bodies.append(pe.body(lib[0], mat, pos=Vector3(0, 0, 0.06)))
    O.run(10, True)
    assert all(other not in k for k in contactMap())
    # The last id, and a new body put at an erased id: it takes over no contact of the old one.
    O.bodies.erase(new)
    O.step()
    k = pe.counters()['steps']
    O.bodies.insertAtId(pe.body(lib[1], mat, pos=Vector3(0.5, 0, 0.5)), victim)
    O.run(5, True)
    assert all(victim not in k for k in contactMap())
    assert pe.counters()['steps'] == k + 5 and pe.shapeOf(victim) is lib[1]


def test_an_erasure_the_engine_was_not_told_of_is_seen_at_the_scene_first():
    # YADE's own erase (as its C++ engines call it), not the package's wrapper: YADE's
    # useRedirection turning true shows the scene's first erasure, so the step does not read it.
    heapScene()
    O.run(50, True)
    W.BodyContainer.erase.__wrapped__(O.bodies, 5)
    O.run(5, True)
    assert all(5 not in k for k in contactMap())


def test_refresh_of_an_unknown_engine_is_refused():
    heapScene()
    O.step()
    with pytest.raises(ValueError, match='nosuch'):
        pe.refresh(label='nosuch')


@pytest.mark.parametrize('law', ['CundallStrack', 'Mindlin'])
def test_set_friction_takes_effect_under_both_laws(law):
    m = slidingPair(law)
    O.run(20, True)
    before = pe.contacts()
    assert pe.norms(before['shearForce'])[0] == 0 and pe.norms(before['normalForce'])[0] > 0.1
    triaxial.setFriction(0.5, [m])
    after = pe.contacts()
    assert (after['normalForce'][0] == before['normalForce'][0]).all()   # the contact survived
    O.run(400, True)
    c = pe.contacts()
    assert pe.norms(c['shearForce'])[0] / pe.norms(c['normalForce'])[0] == pytest.approx(math.tan(0.5), rel=1e-9)
    assert pe.counters()['newContacts'] == 1
    with pytest.raises(ValueError, match='frictionAngle = 2'):
        triaxial.setFriction(2, [m])
