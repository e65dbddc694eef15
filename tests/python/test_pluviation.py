"""scripts/pluviation.py end to end on a small sample (60 pebbles in three layers, a yade-batch table
line): every pebble appended is in the box at the end, the deposit settled, its porosity and
coordination are those of a loose frictional deposit, the CSV and the VTK files hold what the
docstring says; a bad parameter or a used outDir is refused before anything runs."""
import csv
import os
import re
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'pluviation.py')
COLUMNS = ['iter', 'time', 'particles', 'contacts', 'coordination', 'unbalanced', 'depositHeight', 'kineticEnergy']
N, LAYERS = 60, 3
WIDTH = 0.018      # [m], 3 dMax: a deposit about four particles deep from 60 pebbles
DMIN = 3e-3        # the script's default [m]
TOL = 0.01         # the script's default unbalancedTol [-]


def _run(args, env=None, timeout=150):
    return subprocess.run([sys.executable, SCRIPT] + args, env=env or dict(os.environ, OMP_NUM_THREADS='1'),
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope='module')
def small_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('pluviation')
    out = tmp / 'out'
    table = tmp / 'small.table'
    table.write_text('description nParticles layers boxWidth seed outDir\n'
                     'small %d %d %r 1 %r\n' % (N, LAYERS, WIDTH, str(out)))
    r = _run([], env=dict(os.environ, YADE_BATCH='%s:2' % table, OMP_NUM_THREADS='1'))
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return out, r, (out / 'summary.txt').read_text()


def _number(summary, pattern):
    m = re.search(pattern, summary, re.M)
    assert m, 'no %r in the summary:\n%s' % (pattern, summary)
    return float(m.group(1))


def _layers(summary):
    """[(first id, last id, step)] of the summary's layer lines."""
    return [(int(a), int(b), int(s)) for a, b, s in
            re.findall(r'^layer \d+: \d+ pebbles \(ids (\d+)-(\d+)\) at step (\d+)', summary, re.M)]


def _vtkCellInts(path, name):
    lines = path.read_text().splitlines()
    n = int(next(l for l in lines if l.startswith('CELL_DATA')).split()[1])
    k = lines.index('SCALARS %s int 1' % name)
    return [int(x) for x in lines[k + 2:k + 2 + n]]


def test_deposit_settled(small_run):
    _, r, summary = small_run
    assert re.search(r'^settled yes: unbalanced', summary, re.M), summary   # 'settled no': maxSteps was hit
    assert _number(summary, r'^settled yes: unbalanced (\S+)') < TOL
    assert 'NOT SETTLED' not in r.stdout
    # the progress lines name each layer as it is appended
    assert len(re.findall(r'^pluviation: layer \d+: ', r.stdout, re.M)) == LAYERS


def test_every_pebble_appended_is_in_the_box(small_run):
    out, _, summary = small_run
    layers = _layers(summary)
    assert len(layers) == LAYERS
    appended = [i for a, b, _ in layers for i in range(a, b + 1)]
    assert len(appended) == N == len(set(appended))
    assert _number(summary, r'^particles (\d+) in') == N
    assert _number(summary, r'^escaped (\d+)') == 0
    # the final surfaces hold exactly the appended pebbles, each once ...
    assert sorted(set(_vtkCellInts(out / 'particles.vtk', 'id'))) == appended
    # ... and every surface point is inside the box: no pebble went through a wall or the floor
    lines = (out / 'particles.vtk').read_text().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith('POINTS'))
    n = int(lines[k].split()[1])
    slack = 0.05 * DMIN   # a contact's overlap with a wall is a small fraction of a diameter
    for l in lines[k + 1:k + 1 + n]:
        x, y, z = (float(v) for v in l.split())
        assert -slack <= x <= WIDTH + slack and -slack <= y <= WIDTH + slack and z >= -slack, (x, y, z)


def test_porosity_is_that_of_a_loose_deposit(small_run):
    _, _, summary = small_run
    n = _number(summary, r'^porosity (\S+) \+-')
    err = _number(summary, r'^porosity \S+ \+- (\S+)')
    bulk = _number(summary, r'^bulk porosity (\S+)')
    # Random packings of frictional pebbles lie between about 0.35 (dense) and 0.5 (loose); this run
    # gives 0.45. A deposit still in the air or blown apart is far above 0.6, one whose pebbles
    # overlap deeply (too soft a contact) below 0.3.
    assert 0.3 < n < 0.6, n
    assert err < 0.01   # the sampling error is small against that range
    # the bulk figure counts the wall zones and the rough top as voids too
    assert n < bulk < 0.8, (n, bulk)
    H = _number(summary, r'^deposit height (\S+) m')
    Vs = _number(summary, r'solid volume (\S+) m\^3')
    assert bulk == pytest.approx(1 - Vs / (WIDTH * WIDTH * H), abs=1e-4)
    # the deposit is some particles deep: 60 pebbles of 3 to 6 mm at n ~ 0.45 over 18 x 18 mm
    assert 2.5 * DMIN < H < 0.04, H


def test_coordination_is_that_of_a_settled_deposit(small_run):
    out, _, summary = small_run
    Z = _number(summary, r'^coordination (\S+) \(')
    Zm = _number(summary, r'mechanical (\S+) \(')
    # This run gives Z = 3.7 between pebbles (a quarter of the contacts are with the walls of a box
    # three particles wide). Right after the last layer lands Z is 1.7 and a deposit not yet at rest
    # stays below 3; above 8 the pebbles overlap deeply.
    assert 3 < Z < 8, Z
    # Rattlers left out and wall contacts counted, a static frictional packing needs about 4 contacts
    # a particle (3 constraints a contact against 6 degrees of freedom a particle)
    assert 3.8 < Zm < 9, Zm
    # the contact network holds the pebble-pebble contacts the coordination counts: Z = 2 C / N
    pairs = list(zip(_vtkCellInts(out / 'contacts.vtk', 'id1'), _vtkCellInts(out / 'contacts.vtk', 'id2')))
    assert len(pairs) == round(Z * N / 2)
    assert not any(_vtkCellInts(out / 'contacts.vtk', 'boundary'))   # written without the wall contacts


def test_csv_has_the_documented_columns_and_steps_up_by_a_layer(small_run):
    out, _, summary = small_run
    with open(out / 'deposit.csv') as f:
        header = f.readline().rstrip('\n').split(',')
    assert header == COLUMNS
    with open(out / 'deposit.csv') as f:
        rows = list(csv.DictReader(f))
    assert len(rows) >= 50
    for r in rows:
        assert None not in r and len(r) == len(COLUMNS)
        for c in COLUMNS:
            float(r[c])
    iters = [int(r['iter']) for r in rows]
    assert iters == sorted(iters) and len(set(iters)) == len(iters)
    counts = [int(r['particles']) for r in rows]
    assert counts == sorted(counts)
    steps = sorted(set(counts))
    assert steps == [N // LAYERS * (k + 1) for k in range(LAYERS)]
    # each count first appears on the record taken right after its layer's append
    appendedAt = [s for _, _, s in _layers(summary)]
    assert [iters[counts.index(c)] for c in steps] == [s + 1 for s in appendedAt]
    last = rows[-1]
    assert float(last['unbalanced']) < TOL
    assert float(last['coordination']) == pytest.approx(_number(summary, r'^coordination (\S+) \('), abs=1e-4)
    # at rest every pebble touches something: the deposit's height is the highest top of them all
    assert float(last['depositHeight']) == pytest.approx(_number(summary, r'^deposit height (\S+) m'), rel=1e-4)
    # the kinetic energy at rest is a tiny fraction of its peak during the rain
    ke = [float(r['kineticEnergy']) for r in rows]
    assert ke[-1] < 0.01 * max(ke)


@pytest.mark.parametrize('arg, name', [('nParticles=0', 'nParticles'), ('layers=0', 'layers'),
                                       ('nParticles=2', 'nParticles'), ('layerInterval=-1', 'layerInterval'),
                                       ("law='Hertz'", 'law')])
def test_bad_parameter_is_refused_naming_it(tmp_path, arg, name):
    out = tmp_path / 'bad'
    r = _run([arg, 'outDir=%r' % str(out)], timeout=60)
    assert r.returncode != 0
    assert re.search(r'pluviation: %s = .* must be' % name, r.stderr), r.stderr[-2000:]
    assert not out.exists()   # refused before anything was written


def test_used_out_dir_is_refused(small_run):
    out, _, _ = small_run
    before = (out / 'deposit.csv').read_text()
    r = _run(['outDir=%r' % str(out)], timeout=60)
    assert r.returncode != 0 and 'overwrite' in (r.stdout + r.stderr)
    assert (out / 'deposit.csv').read_text() == before
