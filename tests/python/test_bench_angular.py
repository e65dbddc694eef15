"""scripts/bench/bench_angular.py in quick mode (N = 50, level 2 and its Polyhedra, two short rounds):
the CSV's rows, finite positive timings and ratios, the engine's memory, and both targets printed."""
import csv
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'bench', 'bench_angular.py')


def test_quick_table(tmp_path):
    p = subprocess.run([sys.executable, SCRIPT, '--quick', '--out', str(tmp_path)], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True, timeout=120)
    assert p.returncode == 0, p.stdout
    with open(os.path.join(str(tmp_path), 'angular.csv')) as f:
        rows = list(csv.DictReader(f))
    sys.path.insert(0, os.path.dirname(SCRIPT))
    import bench_angular
    assert list(rows[0].keys()) == bench_angular.COLUMNS
    assert [r['case'] for r in rows] == ['spheres', 'smooth', 'angular2', 'polyhedra2']
    for r in rows:
        assert int(r['n']) == 50
        for k in ('us_per_particle_step', 'median_us', 'ratio_to_smooth', 'median_ratio_to_smooth',
                  'ratio_to_spheres', 'contacts_per_particle', 'steps_timed', 'setup_s'):
            assert math.isfinite(float(r[k])) and float(r[k]) > 0, (k, r)
        engine = r['case'] in ('smooth', 'angular2')
        for k in ('engine_B_per_particle', 'bridge_us', 'compute_us'):
            assert (math.isfinite(float(r[k])) and float(r[k]) > 0) if engine else r[k] == '', (k, r)
    assert float(rows[1]['ratio_to_smooth']) == 1.0
    assert math.isfinite(float(rows[3]['polyhedra_per_angular'])) and float(rows[3]['polyhedra_per_angular']) > 0
    assert (tmp_path / 'angular.png').stat().st_size > 0
    assert 'angular level 2 / smooth' in p.stdout and 'YADE Polyhedra / angular level 2' in p.stdout
    assert 'Unhandled switch' not in p.stdout
