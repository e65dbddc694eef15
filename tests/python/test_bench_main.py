"""scripts/bench/bench_main.py in its quick mode: the table's parts account for the wall time."""
import csv
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
BENCH = os.path.join(HERE, '..', '..', 'scripts', 'bench', 'bench_main.py')
ENGINE_SPLIT = ['compiled: poses', 'compiled: broadPhase', 'compiled: pairs', 'compiled: sums', 'compiled: other',
                'exchange with YADE (bridge)', 'PyRunner and Python of the engine']


def test_quick_mode_table_adds_up(tmp_path):
    out = subprocess.run([sys.executable, BENCH, '--quick', '--out', str(tmp_path)], check=True,
                         capture_output=True, text=True).stdout
    assert 'ratio' in out and 'wall' in out
    assert (tmp_path / 'main.png').stat().st_size > 0
    with open(tmp_path / 'main.csv') as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ['run', 'phase', 'seconds', 'usPerStep']
    assert {r['run'] for r in rows} == {'pebbles', 'spheres', 'gridpfacet'}
    assert 'target >= 1.5' in out and 'target <= 0.35' in out
    for run in ('pebbles', 'spheres', 'gridpfacet'):
        got = {r['phase']: float(r['seconds']) for r in rows if r['run'] == run}
        assert got['steps'] > 1000
        engines = [k for k in got if k.startswith('YADE ') or k.startswith('engine PyRunner')]
        # the sheet needs no YADE interaction; gridpfacet's node links are YADE's InteractionLoop
        loops = {'YADE InteractionLoop'} if run == 'gridpfacet' else set()
        assert set(k for k in engines if k.startswith('YADE ')) == {'YADE ForceResetter', 'YADE NewtonIntegrator'} | loops
        assert len(engines) == 3 + len(loops)
        # Engines (YADE's clocks) + the script's two parts (timed around afterStep and around the
        # run) against the wall time of the whole script: what none of them covers is the driver
        # line, which must stay small.
        measured = sum(got[k] for k in engines) + got['script between steps (afterStep)'] + \
            got['script outside the run (set-up, results)']
        assert abs(measured - got['wall']) < 0.05 * got['wall']
        assert abs(measured + got['driver (pe.run loop, YADE outside engines)'] - got['wall']) < 1e-3 * got['wall']
        # The engine's own clocks nest inside the PyRunner's execTime: its split adds up to it with
        # no part negative.
        runner = next(k for k in engines if k.startswith('engine PyRunner'))
        assert all(got[k] >= -1e-6 for k in ENGINE_SPLIT)
        assert abs(sum(got[k] for k in ENGINE_SPLIT) - got[runner]) < 1e-3 * got[runner]
