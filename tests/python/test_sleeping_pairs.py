"""Sleeping pairs (pe.Engine's sleepingPairs): a pair proved apart is not solved again until its
bodies have travelled its gap. That must change nothing: the same runs with and without it end on
the very same bits (a settling heap of pebbles on a floor with a moving facet mesh, and pebbles
thrown against the elastic sheet), while most pair evaluations are in fact skipped; and so does
the broad phase's Verlet margin, which only decides how many pairs are listed."""
import random

import pytest

import polyellipsoid as pe
from thrown_pebbles import throwPebbles
from polyellipsoid import membrane
from yade import wrapper, utils
from yade.minieigenHP import Vector3, Quaternion

O = wrapper.Omega()


def _heap(sleeping):
    """Pebbles of random shapes and orientations rained on a floor wall beside a rotating plate of
    two facets (plain YADE Facets turning: their travel counts their rotation)."""
    O.reset()
    mat = O.materials.append(wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    rnd = random.Random(5)
    for k in range(60):
        a = [rnd.uniform(0.6e-3, 1.2e-3) for _ in range(6)]
        q = Quaternion(Vector3(rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1)).normalized(),
                       rnd.uniform(0, 6))
        b = pe.body(pe.PolyEllipsoid(a), mat, pos=Vector3(2.6e-3 * (k % 4), 2.6e-3 * ((k // 4) % 4), 2.5e-3 + 2.6e-3 * (k // 16)),
                    ori=q)
        b.state.vel = Vector3(rnd.uniform(-0.1, 0.1), rnd.uniform(-0.1, 0.1), -0.5)
        O.bodies.append(b)
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    lo, hi = -15e-3, 25e-3  # wide: its turn opens no gap under the pebbles
    plate = [utils.facet([Vector3(lo, lo, 1e-3), Vector3(hi, lo, 1e-3), Vector3(lo, hi, 1e-3)], material=mat, fixed=True),
             utils.facet([Vector3(hi, lo, 1e-3), Vector3(hi, hi, 1e-3), Vector3(lo, hi, 1e-3)], material=mat, fixed=True)]
    for f in plate:
        f.state.angVel = Vector3(0, 0, 0.3)  # turning about its own position, as YADE moves it
        O.bodies.append(f)
    O.engines = [wrapper.ForceResetter(), pe.Engine(sleepingPairs=sleeping),
                 wrapper.NewtonIntegrator(damping=0.6, gravity=(0, 0, -9.81))]
    O.dt = 0.5 * pe.criticalTimeStep()


def _sheet(sleeping):
    O.reset()
    O.engines = [wrapper.ForceResetter(), pe.Engine(sleepingPairs=sleeping), wrapper.NewtonIntegrator(damping=0.3)]
    sheetMat = wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0., density=0., label='sheet')
    walls = wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0., density=0., label='walls')
    O.materials.append(sheetMat)
    O.materials.append(walls)
    H = 0.02
    bottom = O.bodies.append(utils.wall(0., axis=2, sense=1, material=walls))
    top = O.bodies.append(utils.wall(H, axis=2, sense=-1, material=walls))
    m = membrane.elasticMembrane((0, 0, 0), 0.01, H, 12, 4e-4, 100., 1e-4, sheetMat, bottom, top)
    throwPebbles()
    m.release()
    m.setPressure(1e3)
    O.dt = min(1e-6, 0.5 * min(pe.criticalTimeStep(), m.criticalTimeStep()))
    return m


def _state():
    return [tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) + tuple(b.state.ori)
            for b in O.bodies]


@pytest.mark.parametrize('scene, steps, sampled', [(_heap, 15000, 200), (_sheet, 3000, 5)], ids=['heap', 'sheet'])
def test_sleeping_pairs_change_no_bit(scene, steps, sampled):
    got = {}
    for sleeping in (False, True):
        m = scene(sleeping)
        contacts = 0
        for _ in range(30):
            pe.run(steps // 30)
            contacts += pe.counters()['contacts']
        extra = m.positions().tolist() if m is not None else None
        got[sleeping] = (_state(), extra, contacts, dict(pe.counters()))
    (awake, awakeSheet, awakeContacts, awakeCounters), (asleep, asleepSheet, asleepContacts, asleepCounters) = \
        got[False], got[True]
    assert asleep == awake
    assert asleepSheet == awakeSheet
    assert asleepContacts == awakeContacts > sampled
    assert asleepCounters['newContacts'] == awakeCounters['newContacts'] > 5
    assert awakeCounters['pairsAsleep'] == 0
    # a good part of the pairs listed were not solved (pairsTested counts every pair, every step)
    assert asleepCounters['pairsAsleep'] > 0.2 * asleepCounters['pairsTested'], asleepCounters


def test_the_verlet_margin_changes_no_bit():
    """A wider margin lists more pairs and rebuilds less often; the extra pairs sleep or are apart,
    so the run is the same to the bit."""
    got = []
    for fraction in (0.1, 0.4):
        _heap(True)
        O.engines = [O.engines[0], pe.Engine(sleepingPairs=True, verletFraction=fraction), O.engines[2]]
        pe.run(6000)
        got.append((_state(), pe.counters()['broadPhaseRebuilds'], pe.counters()['pairsTested']))
    assert got[0][0] == got[1][0]
    assert got[1][1] < got[0][1] and got[1][2] > got[0][2]


def test_a_periodic_cell_keeps_every_pair_awake():
    O.reset()
    O.periodic = True
    O.cell.setBox(0.02, 0.02, 0.02)
    mat = O.materials.append(wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    for k in range(8):
        O.bodies.append(pe.body(pe.PolyEllipsoid((1e-3, .8e-3, .7e-3, .9e-3, .6e-3, .6e-3)), mat,
                                pos=Vector3(1.8e-3 * k, 1e-2, 1e-2)))
    O.engines = [wrapper.ForceResetter(), pe.Engine(), wrapper.NewtonIntegrator(damping=0.2)]
    O.dt = 0.5 * pe.criticalTimeStep()
    pe.run(200)
    assert pe.counters()['pairsTested'] > 0 and pe.counters()['pairsAsleep'] == 0
