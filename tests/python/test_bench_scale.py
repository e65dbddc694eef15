"""scripts/bench/bench_scale.py in quick mode (N = 1e4, a short compression, a few timed steps): the
table's columns, and the engine's memory per particle reported and finite."""
import csv
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'bench', 'bench_scale.py')


def test_quick_table(tmp_path):
    p = subprocess.run([sys.executable, SCRIPT, '--quick', '--out', str(tmp_path)], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True, timeout=120)
    assert p.returncode == 0, p.stdout
    with open(os.path.join(str(tmp_path), 'scale.csv')) as f:
        rows = list(csv.DictReader(f))
    sys.path.insert(0, os.path.dirname(SCRIPT))
    import bench_scale
    assert list(rows[0].keys()) == bench_scale.COLUMNS
    assert {(r['case'], r['threads']) for r in rows} == {('polyellipsoids', '1'), ('polyellipsoids', '2'),
                                                         ('spheres', '1'), ('spheres', '2')}
    for r in rows:
        assert int(r['n']) == 10000
        for k in ('us_per_particle_step', 'setup_s', 'yade_B', 'run_B', 'peak_rss_MB'):
            assert math.isfinite(float(r[k])) and float(r[k]) > 0, (k, r)
        if r['case'] == 'polyellipsoids':
            assert math.isfinite(float(r['engine_cpp_B'])) and float(r['engine_cpp_B']) > 0
    assert 'us/p-step' in p.stdout and 'eng_cpp_B' in p.stdout


def test_sizes_refused():
    p = subprocess.run([sys.executable, SCRIPT, '--sizes', 'many'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       universal_newlines=True, timeout=60)
    assert p.returncode != 0 and "--sizes = 'many'" in p.stdout
