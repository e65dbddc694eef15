"""scripts/triaxialMembrane.py end to end on a small sample (its default membrane, the engine's elastic
sheet): compaction, consolidation to sigma3 on the platens (mean) and the membrane, a short monotonic
shear; no particle leaves the membrane or passes a platen; the CSV parses with its columns; the VTK
files are there, the membrane's with the sheet's element stresses; a used outDir is refused; the
same sample of angular pebbles runs in the sheet and in gridpfacet, a bad angularity is refused."""
import csv
import math
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'triaxialMembrane.py')
SIGMA3 = 80e3
TOL = 0.01
# scripts/triaxialMembrane.py's loading.csv: the walls script's first 13 columns, then the platens'
# and the membrane's stresses, the Love-Weber stress, the cell pressure and the sample's size.
COLUMNS = ['time', 'iter', 'stage', 'axialStrain', 'volumetricStrain', 'sigma1', 'sigma3', 'p', 'q', 'qOverP',
           'porosity', 'coordination', 'unbalanced', 'sigmaTop', 'sigmaBottom', 'sigmaMembrane',
           'loveWeberAxial', 'loveWeberRadial', 'cellPressure', 'radius', 'height', 'escaped']


def _run(tmp_path, outDir, extra='', args=(), timeout=400):
    table = tmp_path / 'small.table'
    table.write_text('description nParticles sigma3 strainRate axialStrain consolidationTol seed outDir maxSteps%s\n'
                     'small 40 %r 10.0 0.01 %r 2 %r 80000%s\n'
                     % (' overwrite' if extra else '', SIGMA3, TOL, str(outDir), ' ' + extra if extra else ''))
    env = dict(os.environ, YADE_BATCH='%s:2' % table, OMP_NUM_THREADS='1')
    return subprocess.run([sys.executable, SCRIPT] + list(args), env=env, capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope='module')
def small_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('membrane')
    out = tmp / 'out'
    r = _run(tmp, out)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    return tmp, out, r, rows


def test_stages_run_and_csv_parses(small_run):
    _, out, _, rows = small_run
    with open(out / 'loading.csv') as f:
        assert f.readline().rstrip('\n').split(',') == COLUMNS
    from polyellipsoid import triaxrun
    assert COLUMNS[:13] == triaxrun.COLUMNS[:13]
    stages = [r['stage'] for r in rows]
    # compaction, consolidation, shear, in that order, each once
    order = [s for k, s in enumerate(stages) if k == 0 or s != stages[k - 1]]
    assert order == ['compaction', 'consolidation', 'shear'], order
    for r in rows:
        assert None not in r and len(r) == len(COLUMNS)
        for c, v in r.items():
            if c != 'stage':
                float(v)
    # each stage's end leaves its snapshot (particles, contacts, membrane) beside the final ones
    for stage in ('compaction', 'consolidation', ''):
        for kind in ('particles', 'contacts', 'membrane'):
            name = '%s%s.vtk' % (kind, '-' + stage if stage else '')
            assert (out / name).read_text().startswith('# vtk DataFile Version 3.0\n'), name
    summary = (out / 'summary.txt').read_text()
    assert 'particles outside the membrane or past a platen: at most 0 at any record' in summary
    assert "the engine's elastic sheet" in summary
    assert 'SCALARS hoop double' in (out / 'membrane.vtk').read_text()


def test_consolidated_to_sigma3_on_platens_and_membrane(small_run):
    _, _, _, rows = small_run
    last = [r for r in rows if r['stage'] == 'consolidation'][-1]
    platens = 0.5 * (float(last['sigmaTop']) + float(last['sigmaBottom']))
    assert abs(platens / SIGMA3 - 1) < TOL
    assert abs(float(last['sigmaMembrane']) / SIGMA3 - 1) < TOL
    assert float(last['unbalanced']) < 0.02


def test_shear_follows_the_platen_and_nothing_escapes(small_run):
    _, _, _, rows = small_run
    shear = [r for r in rows if r['stage'] == 'shear']
    assert float(shear[-1]['axialStrain']) >= 0.01
    # the top platen moves at strainRate (10/s) times the consolidated height: the axial strain
    # grows at exactly that rate
    t = [float(r['time']) for r in shear]
    ea = [float(r['axialStrain']) for r in shear]
    assert len(shear) >= 3
    for k in range(1, len(shear)):
        assert (ea[k] - ea[0]) / (t[k] - t[0]) == pytest.approx(10.0, rel=1e-6), k
    # the height column is that of the strain
    h0 = float(shear[0]['height']) / (1 - ea[0])
    assert [float(r['height']) for r in shear] == pytest.approx([h0 * (1 - e) for e in ea], rel=1e-8)
    # compression raises the deviator well above the consolidated one
    qc = float([r for r in rows if r['stage'] == 'consolidation'][-1]['q'])
    assert max(float(r['q']) for r in shear) > qc + 0.5 * SIGMA3
    assert all(int(float(r['escaped'])) == 0 for r in rows)


def test_used_outdir_is_refused(small_run):
    tmp, out, _, _ = small_run
    r = _run(tmp, out)
    assert r.returncode != 0 and 'already holds a run' in (r.stdout + r.stderr)


def test_cyclic_load_runs_its_cycles_between_the_bounds(tmp_path):
    out = tmp_path / 'cyclic'
    table = tmp_path / 'cyclic.table'
    table.write_text("description nParticles sigma3 loading cycles cycleLow cycleHigh strainRate axialStrain seed outDir "
                     "maxSteps\ncyc 40 %r 'cyclic' 2 0.2 0.8 10.0 0.005 2 %r 90000\n" % (SIGMA3, str(out)))
    env = dict(os.environ, YADE_BATCH='%s:2' % table, OMP_NUM_THREADS='1')
    r = subprocess.run([sys.executable, SCRIPT], env=env, capture_output=True, text=True, timeout=400)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert 'cycles completed 2 of 2' in (out / 'summary.txt').read_text()
    with open(out / 'loading.csv') as f:
        rows = [x for x in csv.DictReader(f) if x['stage'] == 'cyclic']
    # the platen turned at the bounds: q went up to about 0.8 sigma3 and came back down to 0.2
    q = [float(x['q']) for x in rows]
    assert max(q) > 0.6 * SIGMA3 and min(q[len(q) // 3:]) < 0.4 * SIGMA3


def _angularSummary(out, r, level=2):
    """The summary of an angular run, checked: it ran, nothing escaped, the peak is finite."""
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    summary = (out / 'summary.txt').read_text()
    line = next(l for l in summary.splitlines() if l.startswith('angularity %d: ' % level))
    # the level-2 polyhedra inscribed in the smooth shapes hold about 91 % of their volume
    ratio = float(line.split('solid volume ')[1].split()[0])
    assert 0.85 < ratio < 0.95, line
    assert 'consolidated at step' in summary
    phi = float(next(l for l in summary.splitlines() if l.startswith('peak friction angle ')).split()[3])
    assert math.isfinite(phi) and 10 < phi < 60, summary
    assert 'particles outside the membrane or past a platen: at most 0 at any record' in summary
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    assert all(int(float(row['escaped'])) == 0 for row in rows)
    # the porosity is the polyhedra's: 1 - their volume over the membrane's at the first record
    assert all(0 < float(row['porosity']) < 1 for row in rows)
    return summary


@pytest.mark.parametrize('membrane', ['sheet', 'gridpfacet'])
def test_angular_pebbles_of_the_same_sample_reach_a_finite_peak(tmp_path, membrane):
    out = tmp_path / 'angular'
    # a faster compaction and a looser consolidation than the smooth run's: a level-2 step costs
    # several smooth ones, and the test asks only that the angular sample is held and sheared
    r = _run(tmp_path, out, args=['angularity=2', 'axialStrain=0.005', 'compactionRate=100.', 'consolidationTol=0.05',
                                  'unbalancedTol=0.1', 'membrane=%r' % membrane])
    summary = _angularSummary(out, r)
    assert ('PFacets' in summary) == (membrane == 'gridpfacet')


@pytest.mark.parametrize('level', ['5', '2.5', '-1'])
def test_bad_angularity_is_refused_before_anything_is_written(tmp_path, level):
    out = tmp_path / 'bad'
    r = _run(tmp_path, out, args=['angularity=' + level], timeout=60)
    assert r.returncode != 0 and 'ValueError' in r.stderr and 'angularity = %s ' % level in r.stderr, r.stderr[-2000:]
    assert not out.exists()
