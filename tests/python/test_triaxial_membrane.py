"""scripts/triaxialMembrane.py end to end on a small sample: compaction, consolidation to sigma3 on
the platens (mean) and the membrane, a short monotonic shear; no particle leaves the membrane or
passes a platen; the CSV parses with its columns; the VTK files are there; a used outDir is refused."""
import csv
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'triaxialMembrane.py')
SIGMA3 = 80e3
TOL = 0.01


def _run(tmp_path, outDir, extra=''):
    table = tmp_path / 'small.table'
    table.write_text('description nParticles sigma3 strainRate axialStrain consolidationTol seed outDir maxSteps%s\n'
                     'small 40 %r 10.0 0.01 %r 2 %r 80000%s\n'
                     % (' overwrite' if extra else '', SIGMA3, TOL, str(outDir), ' ' + extra if extra else ''))
    env = dict(os.environ, YADE_BATCH='%s:2' % table, OMP_NUM_THREADS='1')
    return subprocess.run([sys.executable, SCRIPT], env=env, capture_output=True, text=True, timeout=400)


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
    stages = [r['stage'] for r in rows]
    assert stages[0] == 'compaction' and 'consolidation' in stages and stages[-1] == 'shear'
    for r in rows:
        for c, v in r.items():
            if c != 'stage':
                float(v)
    for name in ('loading.png', 'particles.vtk', 'contacts.vtk', 'membrane.vtk', 'summary.txt'):
        assert (out / name).stat().st_size > 0, name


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
    assert float(shear[-1]['q']) > 0  # compression raises the deviator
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
