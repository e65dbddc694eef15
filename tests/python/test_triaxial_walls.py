"""scripts/triaxialWalls.py end to end on a small sample: consolidation reaches sigma3 on every wall,
no particle leaves the box, the loading-path CSV parses with its columns, a used outDir is refused;
the same sample of angular pebbles runs, a bad angularity is refused."""
import csv
import math
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'triaxialWalls.py')
COLUMNS = ['time', 'iter', 'stage', 'axialStrain', 'volumetricStrain', 'sigma1', 'sigma3', 'p', 'q', 'qOverP',
           'porosity', 'coordination', 'unbalanced', 'sigmaX', 'sigmaY', 'sigmaZ']
SIGMA3 = 80e3
DMIN = 3e-3


def _table(tmp_path, outDir, extra=''):
    table = tmp_path / 'small.table'
    table.write_text('description nParticles sigma3 strainRate axialStrain seed outDir maxSteps%s\n'
                     'small 60 %r 10.0 0.02 3 %r 60000%s\n'
                     % (' overwrite' if extra else '', SIGMA3, str(outDir), ' ' + extra if extra else ''))
    return dict(os.environ, YADE_BATCH='%s:2' % table, OMP_NUM_THREADS='1')


def _run(tmp_path, outDir, extra='', args=()):
    env = _table(tmp_path, outDir, extra)
    return subprocess.run([sys.executable, SCRIPT] + list(args), env=env, capture_output=True, text=True, timeout=150)


@pytest.fixture(scope='module')
def small_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('triax')
    out = tmp / 'out'
    r = _run(tmp, out)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return tmp, out, r


def test_csv_parses_with_columns_and_both_stages(small_run):
    _, out, _ = small_run
    with open(out / 'loading.csv') as f:
        header = f.readline().rstrip('\n').split(',')
    # the header is the recorder's documented column list, in its order
    from polyellipsoid import triaxrun
    assert header == COLUMNS == triaxrun.COLUMNS
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    assert len(rows) >= 10
    for r in rows:
        assert None not in r and len(r) == len(COLUMNS)   # no row longer or shorter than the header
        for c in COLUMNS:
            if c != 'stage':
                float(r[c])
    stages = [r['stage'] for r in rows]
    # consolidation, then shear, each once: the stages do not interleave
    k = stages.index('shear')
    assert k > 0 and set(stages[:k]) == {'consolidation'} and set(stages[k:]) == {'shear'}
    iters = [int(r['iter']) for r in rows]
    assert iters == sorted(iters) and len(set(iters)) == len(iters)
    shear = [r for r in rows if r['stage'] == 'shear']
    assert float(shear[-1]['axialStrain']) >= 0.02
    assert float(shear[-1]['sigma1']) > 1.2 * SIGMA3  # the sample carries deviatoric load


def test_shear_q_peaks_above_the_consolidated_q_and_the_summary_says_where(small_run):
    _, out, _ = small_run
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    qc = float([r for r in rows if r['stage'] == 'consolidation'][-1]['q'])
    shear = [r for r in rows if r['stage'] == 'shear']
    q = [float(r['q']) for r in shear]
    ea = [float(r['axialStrain']) for r in shear]
    assert abs(qc) < 0.01 * SIGMA3   # isotropic at the end of consolidation
    k = max(range(len(q)), key=lambda i: q[i])
    assert k > 0 and ea[k] > 0.005 and q[k] > qc + SIGMA3, (k, ea[k], q[k], qc)
    # q rises from the consolidated state to its peak
    assert all(a < b for a, b in zip(q[:k], q[1:k + 1])), q
    eta = [float(r['qOverP']) for r in shear]
    j = max(range(len(eta)), key=lambda i: eta[i])
    assert 'peak q/p %.4f at axial strain %.4f' % (eta[j], ea[j]) in (out / 'summary.txt').read_text()


def test_loading_plot_is_a_png(small_run):
    _, out, _ = small_run
    png = (out / 'loading.png').read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n' and png[12:16] == b'IHDR'
    # triaxrun.plotLoading: 6 x 7 inches at 100 dpi, two panels (no cyclic stage)
    assert (int.from_bytes(png[16:20], 'big'), int.from_bytes(png[20:24], 'big')) == (600, 700)


def test_consolidation_reaches_sigma3_on_every_wall(small_run):
    _, out, _ = small_run
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    last = [r for r in rows if r['stage'] == 'consolidation'][-1]
    for c in ('sigmaX', 'sigmaY', 'sigmaZ'):
        assert abs(float(last[c]) / SIGMA3 - 1) < 0.01, (c, last[c])
    # in shear the lateral walls keep sigma3 (a proportional control lags: within 5 %)
    shear = [r for r in rows if r['stage'] == 'shear']
    for r in shear[len(shear) // 2:]:
        for c in ('sigmaX', 'sigmaZ'):
            assert abs(float(r[c]) / SIGMA3 - 1) < 0.05, (r['iter'], c, r[c])


def test_no_particle_leaves_the_box(small_run):
    _, out, _ = small_run
    summary = (out / 'summary.txt').read_text()
    box = next(l for l in summary.splitlines() if l.startswith('box '))
    b = [float(x) for x in box.split()[1:7]]
    with open(out / 'particles.vtk') as f:
        lines = f.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith('POINTS'))
    n = int(lines[k].split()[1])
    pts = [[float(x) for x in l.split()] for l in lines[k + 1:k + 1 + n]]
    assert n > 60 * 10
    slack = 0.05 * DMIN   # contact overlap with a wall is a small fraction of a diameter
    for p in pts:
        for a in range(3):
            assert b[2 * a] - slack <= p[a] <= b[2 * a + 1] + slack, (p, b)


def test_used_out_dir_is_refused(small_run):
    tmp, out, _ = small_run
    before = (out / 'loading.csv').read_text()
    r = _run(tmp, out)
    assert r.returncode != 0 and 'overwrite' in (r.stdout + r.stderr)
    assert (out / 'loading.csv').read_text() == before


def test_angular_pebbles_of_the_same_sample_run_to_a_finite_peak(tmp_path):
    out = tmp_path / 'angular'
    r = _run(tmp_path, out, args=['angularity=2', 'axialStrain=0.01'])
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    summary = (out / 'summary.txt').read_text()
    line = next(l for l in summary.splitlines() if l.startswith('angularity 2: '))
    # the level-2 polyhedra inscribed in the smooth shapes hold about 91 % of their volume
    ratio = float(line.split('solid volume ')[1].split()[0])
    assert 0.85 < ratio < 0.95, line
    phi = float(next(l for l in summary.splitlines() if l.startswith('peak friction angle ')).split()[3])
    assert math.isfinite(phi) and 20 < phi < 60, summary
    assert 'nonConverged\': 0,' in summary


@pytest.mark.parametrize('level', ['5', '2.5', '-1'])
def test_bad_angularity_is_refused_before_anything_is_written(tmp_path, level):
    out = tmp_path / 'bad'
    r = _run(tmp_path, out, args=['angularity=' + level])
    assert r.returncode != 0 and 'ValueError' in r.stderr and 'angularity = %s ' % level in r.stderr, r.stderr[-2000:]
    assert not out.exists()


def test_set_friction_keeps_contacts_and_caps_shear(tmp_path):
    import math
    import polyellipsoid as pe
    from polyellipsoid import triaxial
    from yade import wrapper
    from sliding_pair import slidingPair
    O = wrapper.Omega()
    m = slidingPair()
    for _ in range(20):
        O.step()
    before = pe.contacts()
    assert pe.norms(before['shearForce'])[0] == 0 and pe.norms(before['normalForce'])[0] > 1
    triaxial.setFriction(0.5, [m])
    after = pe.contacts()
    assert (after['normalForce'][0] == before['normalForce'][0]).all()   # the contact survived
    for _ in range(400):
        O.step()
    c = pe.contacts()
    assert pe.norms(c['shearForce'])[0] / pe.norms(c['normalForce'])[0] == pytest.approx(math.tan(0.5), rel=1e-9)
    # The counters run on through the rebind: one pair, 420 steps, 420 evaluations; the saved state
    # keeps the step count too.
    k = pe.counters()
    assert k['steps'] == 420 and k['pairsTested'] == 420 and k['contacts'] == 1
    assert k['computeSeconds'] >= k['pairsSeconds'] > 0
    pe.save(str(tmp_path / 'rebound.yade.gz'))
    assert 'steps 420\n' in O.tags['polyellipsoid.engine.polyEllipsoidEngine.state']


def test_invariants_and_angles():
    from polyellipsoid import triaxial
    assert triaxial.invariants(300e3, 100e3) == pytest.approx((500e3 / 3, 200e3, 1.2))
    assert triaxial.frictionAngles(1.2)[0] == pytest.approx(30.)
    # no volume change: psi = 0; dilation dEv = -dEa (compression +): sin(psi) = 1/3
    assert triaxial.frictionAngles(1., 0., .01)[1] == pytest.approx(0.)
    assert triaxial.frictionAngles(1., -.01, .01)[1] == pytest.approx(math.degrees(math.asin(1 / 3)))


def test_interrupted_run_leaves_a_csv_that_parses(tmp_path):
    import time
    out = tmp_path / 'killed'
    env = _table(tmp_path, out)
    p = subprocess.Popen([sys.executable, SCRIPT], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        t0 = time.time()
        while time.time() - t0 < 60:
            time.sleep(0.5)
            if (out / 'loading.csv').exists() and len((out / 'loading.csv').read_text().splitlines()) >= 4:
                break
        assert p.poll() is None, 'the run ended before it could be interrupted'
    finally:
        p.kill()
        p.wait()
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    assert len(rows) >= 3 and list(rows[0].keys()) == COLUMNS
    for r in rows:
        assert all(r[c] not in (None, '') for c in COLUMNS)
        float(r['sigmaY'])
