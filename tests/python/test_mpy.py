"""Poly-ellipsoids under yade.mpy (polyellipsoid.distributed): scripts/mpi/deposition.py, 200 frictional
pebbles thrown into a box of walls for 2000 steps, run on one process and on 3 MPI ranks (rank 0 the
walls, two workers the pebbles in slabs along x), must end in the same states and read-outs.

mpiexec is run oversubscribed (3 ranks on a 2-core machine) and as root if need be. Without mpiexec
the test fails: Debian's yade depends on openmpi-bin, so its absence is a broken installation.
"""
import json
import math
import os
import shutil
import subprocess

import pytest

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
SCRIPT = os.path.join(TOP, 'scripts', 'mpi', 'deposition.py')
PYTHON = '/usr/bin/python3'
STEPS = 2000


def _env():
    env = dict(os.environ)
    # This checkout's package, before the .pth file's (which may name another checkout).
    env['PYTHONPATH'] = os.path.join(TOP, 'py') + (os.pathsep + env['PYTHONPATH'] if env.get('PYTHONPATH') else '')
    env['OMP_NUM_THREADS'] = '1'
    return env


def _run(cmd, out, steps=STEPS, extra=()):
    r = subprocess.run(cmd + ['steps=%d' % steps, "out='%s'" % out] + list(extra), env=_env(), cwd=TOP,
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, 'command %s failed (%d):\n%s\n%s' % (cmd, r.returncode, r.stdout[-3000:],
                                                                   r.stderr[-3000:])
    with open(out) as f:
        return json.load(f)


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp('mpy')
    serial = _run([PYTHON, SCRIPT], str(d / 'serial.json'))
    mpi = _run(_mpiexec(), str(d / 'mpi.json'))
    return serial, mpi


def _mpiexec():
    mpiexec = shutil.which('mpiexec')
    assert mpiexec, "mpiexec not found: install openmpi-bin (Debian's yade depends on it)"
    return [mpiexec, '--allow-run-as-root', '--oversubscribe', '-np', '3', PYTHON, SCRIPT]


def test_engine_that_stepped_before_the_split_goes_on_exactly(tmp_path):
    """300 steps on every rank alike, then 200 under mpy: the engine's contacts (shear history with the
    floor, the walls, other pebbles) carry over the split, which erases every other rank's body and
    sends the mirrors back."""
    serial = _run([PYTHON, SCRIPT], str(tmp_path / 'serial.json'), 500)
    mpi = _run(_mpiexec(), str(tmp_path / 'mpi.json'), 500, ['serialFirst=300'])
    assert mpi['ranks'] == 3 and mpi['steps'] == 500
    assert serial['contacts'] > 10
    assert mpi['states'] == serial['states']  # bit for bit


def _relative(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b))) / math.sqrt(sum(y * y for y in b))


def test_runs_are_what_they_claim(runs):
    serial, mpi = runs
    assert serial['ranks'] == 1 and mpi['ranks'] == 3
    assert serial['steps'] == mpi['steps'] == STEPS
    assert len(serial['states']) == 200
    # Enough happened for the comparison to mean something: many contacts, some across the two
    # workers (computed on both), with the floor (forces summed by mpy on the master).
    assert serial['contacts'] > 100
    assert mpi['counters']['crossRankContacts'] > 5
    assert serial['floorForce'] < 0  # the pebbles push the floor down
    # mpy collided again (mirrors came and went, the engine rebound), but not at every step.
    assert 3 <= mpi['collisions'] < STEPS // 10, mpi['collisions']


def test_states_match_serial(runs):
    serial, mpi = runs
    assert sorted(mpi['states']) == sorted(serial['states'])
    worst = {k: 0. for k in ('pos', 'ori', 'vel', 'angVel')}
    for i, s in serial['states'].items():
        m = mpi['states'][i]
        for k, a, b in zip(worst, m, s):
            worst[k] = max(worst[k], _relative(a, b) if any(b) else math.sqrt(sum(x * x for x in a)))
    print('largest relative differences, mpy against serial:', worst)
    assert worst['pos'] <= 1e-9, worst
    assert worst['ori'] <= 1e-9, worst
    # Velocities change sign and pass through zero: relative to the largest speed.
    vmax = max(math.sqrt(sum(x * x for x in s[2])) for s in serial['states'].values())
    dv = max(math.sqrt(sum((x - y) ** 2 for x, y in zip(mpi['states'][i][2], s[2])))
             for i, s in serial['states'].items())
    assert dv <= 1e-9 * vmax, (dv, vmax)


def test_readouts_match_serial(runs):
    serial, mpi = runs
    # Each cross-rank contact is counted once, the floor's and walls' on the worker that computed them.
    assert mpi['contacts'] == serial['contacts']
    assert mpi['counters']['contacts'] == serial['counters']['contacts'] == serial['contacts']
    assert mpi['counters']['nonConverged'] == serial['counters']['nonConverged'] == 0
    # pe.contacts(): every rank's contacts gathered in the serial order, each pair's force computed
    # from the same bits on whichever rank counts it
    assert mpi['contactList'] == serial['contactList']
    for k in ('unbalancedForce', 'coordination', 'floorForce'):
        assert abs(mpi[k] - serial[k]) <= 1e-9 * abs(serial[k]), (k, mpi[k], serial[k])
    scale = max(abs(x) for r in serial['stress'] for x in r)
    for rm, rs in zip(mpi['stress'], serial['stress']):
        for x, y in zip(rm, rs):
            assert abs(x - y) <= 1e-9 * scale, (mpi['stress'], serial['stress'])


BAD_SCENE = r'''
import sys
sys.path.insert(0, SCRIPTS)
sys.argv = ['x']
import deposition
from yade import wrapper
ids, floor, volume = deposition.build(20)
from yade import mpy as mp
deposition.subdomains(ids, 3)
wrapper.Omega().bodies[ids[0]].subdomain = 0
try:
    mp.mpirun(5)
except ValueError as e:
    sys.stdout.write('refused: %s\n' % e)  # one write: the ranks share the pipe
    sys.stdout.flush()
    mp.MPI.Finalize()
    sys.exit(0)
print('ran on', flush=True)
'''


def test_a_dynamic_pebble_on_the_master_is_refused(tmp_path):
    """mpy sends the master's states to no worker: every rank refuses the scene with a ValueError that
    names the body, before mpy splits it, rather than running a pebble the workers see frozen."""
    script = tmp_path / 'bad.py'
    script.write_text(BAD_SCENE.replace('SCRIPTS', repr(os.path.join(TOP, 'scripts', 'mpi'))))
    cmd = _mpiexec()
    r = subprocess.run(cmd[:-2] + [PYTHON, str(script)], env=_env(), cwd=TOP, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert r.stdout.count('refused: yade.mpy: poly-ellipsoid 5 is dynamic and on subdomain 0') == 3, r.stdout[-2000:]
    assert 'ran on' not in r.stdout
