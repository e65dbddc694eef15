"""scripts/triaxialPeriodic.py end to end on a small sample, and polyellipsoid.periodic's
controller: consolidation reaches sigma3 on all three axes of polyellipsoid.getStress(), the axial
axis follows the requested strain rate, the lateral axes keep sigma3, the CSV and the VTK parse; the
same sample of angular pebbles runs in the periodic cell, a bad angularity is refused."""
import csv
import math
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'triaxialPeriodic.py')
COLUMNS = ['time', 'iter', 'stage', 'axialStrain', 'volumetricStrain', 'sigma1', 'sigma3', 'p', 'q', 'qOverP',
           'porosity', 'coordination', 'unbalanced', 'sigmaX', 'sigmaY', 'sigmaZ']
SIGMA3 = 80e3
RATE = 10.
TOL = 0.005


def _args(outDir):
    return ['nParticles=100', 'dMax=4.5e-3', 'sigma3=%r' % SIGMA3, 'strainRate=%r' % RATE, 'axialStrain=0.02',
            'seed=3', 'consolidationTol=%r' % TOL, 'maxSteps=60000', 'recordEvery=100', 'outDir=%r' % str(outDir)]


@pytest.fixture(scope='module')
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp('peri') / 'out'
    env = dict(os.environ, OMP_NUM_THREADS='1')
    env.pop('YADE_BATCH', None)
    r = subprocess.run([sys.executable, SCRIPT] + _args(out), env=env, capture_output=True, text=True, timeout=200)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    return out, rows, r


def test_csv_parses_with_both_stages(small_run):
    out, rows, r = small_run
    with open(out / 'loading.csv') as f:
        header = f.readline().rstrip('\n').split(',')
    from polyellipsoid import triaxrun
    assert header == COLUMNS == triaxrun.COLUMNS   # the walls script's columns, as its docstring says
    assert all(None not in row and len(row) == len(COLUMNS) for row in rows)
    for row in rows:
        for c in COLUMNS:
            if c != 'stage':
                v = float(row[c])
                # before the first contact q/p and the unbalanced force are undefined (nan)
                assert math.isfinite(v) or (c in ('qOverP', 'unbalanced') and float(row['p']) == 0), (c, row)
    stages = [row['stage'] for row in rows]
    k = stages.index('shear')
    assert k > 0 and set(stages[:k]) == {'consolidation'} and set(stages[k:]) == {'shear'}
    assert 'maxSteps' not in r.stdout
    shear = [row for row in rows if row['stage'] == 'shear']
    assert float(shear[-1]['axialStrain']) >= 0.02
    assert float(shear[-1]['sigma1']) > 1.2 * SIGMA3   # the sample carries deviatoric load


def test_shear_q_peaks_above_the_consolidated_q(small_run):
    out, rows, _ = small_run
    qc = float([row for row in rows if row['stage'] == 'consolidation'][-1]['q'])
    shear = [row for row in rows if row['stage'] == 'shear']
    q = [float(row['q']) for row in shear]
    ea = [float(row['axialStrain']) for row in shear]
    assert abs(qc) < 2 * TOL * SIGMA3   # isotropic within the consolidation tolerance
    k = max(range(len(q)), key=lambda i: q[i])
    assert k > 0 and ea[k] > 0.005 and q[k] > qc + SIGMA3, (k, ea[k], q[k], qc)
    eta = [float(row['qOverP']) for row in shear]
    j = max(range(len(eta)), key=lambda i: eta[i])
    assert 'peak q/p %.4f at axial strain %.4f' % (eta[j], ea[j]) in (out / 'summary.txt').read_text()
    png = (out / 'loading.png').read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n'


def test_consolidation_reaches_sigma3_on_all_three_axes(small_run):
    _, rows, _ = small_run
    last = [row for row in rows if row['stage'] == 'consolidation'][-1]
    for c in ('sigmaX', 'sigmaY', 'sigmaZ'):
        assert abs(float(last[c]) / SIGMA3 - 1) < TOL, (c, last[c])
    assert float(last['unbalanced']) < 0.02


def test_axial_axis_follows_the_strain_rate_and_lateral_axes_keep_sigma3(small_run):
    _, rows, _ = small_run
    shear = [row for row in rows if row['stage'] == 'shear']
    assert len(shear) >= 5
    t = [float(row['time']) for row in shear]
    lnh = [math.log(1 - float(row['axialStrain'])) for row in shear]
    assert 0 < -lnh[0] < -lnh[1]
    for k in range(1, len(shear)):
        rate = -(lnh[k] - lnh[0]) / (t[k] - t[0])
        # one step is h -> h (1 - RATE dt): ln(1 - RATE dt) / dt departs from RATE by RATE^2 dt / 2
        assert rate == pytest.approx(RATE, rel=1e-4), (k, rate)
    for row in shear[len(shear) // 2:]:
        for c in ('sigmaX', 'sigmaZ'):
            assert abs(float(row[c]) / SIGMA3 - 1) < 0.05, (row['iter'], c, row[c])


def test_contact_network_parses(small_run):
    out, _, _ = small_run
    lines = (out / 'contacts.vtk').read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith('POINTS'))
    n = int(lines[k].split()[1])
    pts = [[float(x) for x in ln.split()] for ln in lines[k + 1:k + 1 + n]]
    assert lines[k + 1 + n] == 'LINES %d %d' % (n // 2, 3 * (n // 2)) and n >= 100
    # a line joins the centroids of touching pebbles, through the cell faces to the touching image:
    # shorter than half the cell (the broad phase's limit on a pebble's box), where a line to the
    # wrong image would be about a cell width long
    cell = next(ln for ln in (out / 'summary.txt').read_text().splitlines() if ln.startswith('cell '))
    h = [float(x) for x in cell.split()[1:10]]
    width = min(h[0], h[4], h[8])
    for a, b in zip(pts[0::2], pts[1::2]):
        assert 0 < math.dist(a, b) < 0.5 * width


def test_used_out_dir_is_refused(small_run):
    out, _, _ = small_run
    before = (out / 'loading.csv').read_text()
    r = subprocess.run([sys.executable, SCRIPT] + _args(out), capture_output=True, text=True, timeout=60)
    assert r.returncode != 0 and 'overwrite' in (r.stdout + r.stderr)
    assert (out / 'loading.csv').read_text() == before


def test_controller_refuses_bad_input_and_non_periodic_scene():
    from polyellipsoid import periodic
    from yade import wrapper
    O = wrapper.Omega()
    O.reset()
    with pytest.raises(ValueError, match='not periodic'):
        periodic.PeriodicStressController((-1e5,) * 3)
    O.periodic = True
    O.cell.setBox(1, 1, 1)
    with pytest.raises(ValueError, match='stressMask = 8'):
        periodic.PeriodicStressController((-1e5,) * 3, stressMask=8)
    with pytest.raises(ValueError, match='maxStrainRate'):
        periodic.PeriodicStressController((-1e5,) * 3, maxStrainRate=(1, 0, 1))
    with pytest.raises(ValueError, match='goal'):
        periodic.PeriodicStressController((-1e5, float('nan'), 0))
    with pytest.raises(ValueError, match='growDamping'):
        periodic.PeriodicStressController((-1e5,) * 3, growDamping=1)
    O.reset()


def _runArgs(args, timeout):
    env = dict(os.environ, OMP_NUM_THREADS='1')
    env.pop('YADE_BATCH', None)
    return subprocess.run([sys.executable, SCRIPT] + args, env=env, capture_output=True, text=True, timeout=timeout)


def test_angular_pebbles_of_the_same_sample_run_in_the_periodic_cell(tmp_path):
    out = tmp_path / 'angular'
    # a faster, looser consolidation than the smooth run's: a level-2 step costs several smooth ones
    args = [a for a in _args(out) if a.split('=')[0] not in ('axialStrain', 'consolidationTol')]
    r = _runArgs(args + ['angularity=2', 'axialStrain=0.005', 'consolidationTol=0.02', 'unbalancedTol=0.1',
                         'maxStrainRate=30.'], timeout=400)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    summary = (out / 'summary.txt').read_text()
    line = next(l for l in summary.splitlines() if l.startswith('angularity 2: '))
    # the level-2 polyhedra inscribed in the smooth shapes hold about 91 % of their volume
    ratio = float(line.split('solid volume ')[1].split()[0])
    assert 0.85 < ratio < 0.95, line
    assert 'consolidated at step' in summary
    phi = float(next(l for l in summary.splitlines() if l.startswith('peak friction angle ')).split()[3])
    assert math.isfinite(phi) and 10 < phi < 60, summary
    assert "'nonConverged': 0," in summary
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    consolidated = [row for row in rows if row['stage'] == 'consolidation'][-1]
    for key in ('sigmaX', 'sigmaY', 'sigmaZ'):
        assert abs(float(consolidated[key]) / SIGMA3 - 1) < 0.02, (key, consolidated[key])
    assert all(0 < float(row['porosity']) < 1 for row in rows)
    # no particle escapes a periodic cell, but one that tunnelled through another would leave
    # contact lines longer than half the cell: none is
    cell = next(ln for ln in summary.splitlines() if ln.startswith('cell '))
    h = [float(x) for x in cell.split()[1:10]]
    lines = (out / 'contacts.vtk').read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith('POINTS'))
    pts = [[float(x) for x in ln.split()] for ln in lines[k + 1:k + 1 + int(lines[k].split()[1])]]
    assert pts and all(0 < math.dist(a, b) < 0.5 * min(h[0], h[4], h[8]) for a, b in zip(pts[0::2], pts[1::2]))


@pytest.mark.parametrize('level', ['5', '2.5', '-1'])
def test_bad_angularity_is_refused_before_anything_is_written(tmp_path, level):
    out = tmp_path / 'bad'
    r = _runArgs(_args(out) + ['angularity=' + level], timeout=60)
    assert r.returncode != 0 and 'ValueError' in r.stderr and 'angularity = %s ' % level in r.stderr, r.stderr[-2000:]
    assert not out.exists()
