"""The engine's own membrane (membrane.elasticMembrane): its read-outs match the gridpfacet
membrane's on the same mesh, a checkpoint saved with pe.save resumes on the very bits of the
straight run (pebbles and sheet nodes alike), membrane.sheetOf finds the membrane after a load,
and a corrupt sheet state is refused with a ValueError."""
import math

import pytest

import polyellipsoid as pe
from thrown_pebbles import throwPebbles
from polyellipsoid import membrane
from yade import wrapper, utils

O = wrapper.Omega()
R, H = 0.01, 0.02


def _sheetScene(nCirc=16):
    O.reset()
    O.engines = [wrapper.ForceResetter(), pe.Engine(), wrapper.NewtonIntegrator(damping=0.3)]
    sheetMat = wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0., density=0., label='sheet')
    walls = wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0., density=0., label='walls')
    O.materials.append(sheetMat)
    O.materials.append(walls)
    bottom = O.bodies.append(utils.wall(0., axis=2, sense=1, material=walls))
    top = O.bodies.append(utils.wall(H, axis=2, sense=-1, material=walls))
    m = membrane.elasticMembrane((0, 0, 0), R, H, nCirc, 4e-4, 100., 1e-4, sheetMat, bottom, top)
    return m


def _gridScene(nCirc=16):
    O.reset()
    ig, ip, law = membrane.MEMBRANE_FUNCTORS()
    O.engines = [wrapper.ForceResetter(), wrapper.InteractionLoop(ig, ip, law), pe.Engine(),
                 wrapper.NewtonIntegrator(damping=0.3)]
    sheetMat = wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0., density=0., label='sheet')
    return membrane.cylindricalMembrane((0, 0, 0), R, H, nCirc, 4e-4, 100., 1e-4, sheetMat)


def test_read_outs_are_the_gridpfacet_membranes_on_the_same_mesh():
    g = _gridScene()
    expected = (g.innerRadius(), g.lateralArea(), g.volume(), g.height(), sorted(g.nodeRadii()))
    s = _sheetScene()
    got = (s.innerRadius(), s.lateralArea(), s.volume(), s.height(), sorted(s.nodeRadii()))
    for a, b in zip(got[:4], expected[:4]):
        assert a == pytest.approx(b, rel=1e-12)
    assert got[4] == pytest.approx(expected[4], rel=1e-12)


def _throwPebbles(m):
    ids = throwPebbles()
    m.release()
    m.setPressure(1e3)
    O.dt = min(1e-6, 0.5 * min(pe.criticalTimeStep(), m.criticalTimeStep()))
    return ids


def _state(ids, m):
    bodies = [tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) + tuple(O.bodies[i].state.angVel)
              for i in ids]
    return bodies, m.positions().tolist(), m.sheet.velocities().tolist()


def test_contact_stress_is_the_radial_push_of_the_pebbles():
    m = _sheetScene()
    ids = _throwPebbles(m)
    for _ in range(60):
        O.run(50, True)
        c = pe.contacts()
        on = c['id1'] >= membrane.SHEET_FIRST_ID
        if on.sum() >= 3:
            break
    assert on.sum() >= 3
    push = 0.
    for f, x in zip(c['force'][on], c['contactPoint'][on]):
        push -= (f[0] * x[0] + f[1] * x[1]) / math.hypot(x[0], x[1])
    assert m.contactStress(c) == pytest.approx(push / m.lateralArea(), rel=1e-12)
    assert m.outside(ids, 0., H) == (0, 0)


def test_a_checkpoint_resumes_on_the_same_bits(tmp_path):
    m = _sheetScene(nCirc=12)
    ids = _throwPebbles(m)
    O.run(1500, True)
    path = str(tmp_path / 'sheet.yade.gz')
    pe.save(path)
    sheetContacts = 0
    for _ in range(30):
        O.run(50, True)
        sheetContacts += int((pe.contacts()['id1'] >= membrane.SHEET_FIRST_ID).sum())
    straight = _state(ids, m)
    O.load(path)
    assert membrane.sheetOf() is m  # the script's object, restored in place
    assert O.iter == 1500 and m.positions().tolist() != straight[1]
    O.run(1500, True)
    assert _state(ids, m) == straight
    assert sheetContacts > 10


def test_a_loaded_sheet_is_found_in_a_fresh_registry(tmp_path):
    """As in a new process: nothing of the membrane is left in the package but the scene's tags."""
    m = _sheetScene(nCirc=12)
    ids = _throwPebbles(m)
    O.run(300, True)
    path = str(tmp_path / 'sheet.yade.gz')
    pe.save(path)
    O.run(200, True)
    straight = _state(ids, m)
    from polyellipsoid import engine
    engine._sheets.clear()
    engine._engines.clear()
    O.load(path)
    again = membrane.sheetOf()
    assert again is not None and again is not m
    assert again.rings == m.rings and again.thickness == m.thickness
    O.run(200, True)
    assert _state(ids, again) == straight


def test_a_corrupt_sheet_state_is_refused(tmp_path):
    m = _sheetScene(nCirc=12)
    _throwPebbles(m)
    O.run(10, True)
    path = str(tmp_path / 'sheet.yade.gz')
    pe.save(path)
    key = 'polyellipsoid.engine.polyEllipsoidEngine.sheet'
    for bad, message in ((lambda t: t[:t.rindex('end')] + 'nd\n', 'sheet state is corrupt'),
                         (lambda t: 'not json\n' + t.partition('\n')[2], 'corrupt \\(its header\\)')):
        # (a load at the step the engine is at is the scene it has: on from a good load first)
        O.load(path)
        O.run(5, True)
        O.load(path)
        O.tags[key] = bad(O.tags[key])
        with pytest.raises(ValueError, match=message):
            membrane.sheetOf()
        # and in O.step (YADE's PyRunner turns it into a RuntimeError that carries the message)
        with pytest.raises(RuntimeError, match=message):
            O.step()


def test_no_sheet_no_sheetOf():
    O.reset()
    O.engines = [wrapper.ForceResetter(), pe.Engine(), wrapper.NewtonIntegrator()]
    assert membrane.sheetOf() is None
