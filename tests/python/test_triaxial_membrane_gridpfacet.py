"""scripts/triaxialMembrane.py membrane='gridpfacet' (YADE's GridNodes, GridConnections and PFacets
instead of the default elastic sheet) end to end on a small sample: consolidation to sigma3 on the
platens and the membrane within the script's tolerance, no particle leaves the membrane or passes a
platen, the membrane VTK is written with the PFacets' ids and radii and no sheet stresses."""
import csv
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'triaxialMembrane.py')
SIGMA3 = 80e3
TOL = 0.01


def test_gridpfacet_membrane_consolidates_and_keeps_the_sample(tmp_path):
    out = tmp_path / 'out'
    table = tmp_path / 'small.table'
    table.write_text('description nParticles sigma3 strainRate axialStrain consolidationTol seed outDir maxSteps '
                     'membrane\nsmall 40 %r 10.0 0.01 %r 2 %r 80000 %r\n' % (SIGMA3, TOL, str(out), 'gridpfacet'))
    env = dict(os.environ, YADE_BATCH='%s:2' % table, OMP_NUM_THREADS='1')
    r = subprocess.run([sys.executable, SCRIPT], env=env, capture_output=True, text=True, timeout=400)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    with open(out / 'loading.csv') as f:
        rows = list(csv.DictReader(f))
    summary = (out / 'summary.txt').read_text()
    assert 'consolidated at step' in summary
    assert 'at most 0 at any record' in summary
    assert all(int(row['escaped']) == 0 for row in rows)
    # the record made when consolidation was reached, the last of its stage
    first = [row for row in rows if row['stage'] == 'consolidation'][-1]
    for key in ('sigmaTop', 'sigmaBottom', 'sigmaMembrane'):
        assert abs(float(first[key]) / SIGMA3 - 1) < 2 * TOL, (key, first[key])
    vtk = (out / 'membrane.vtk').read_text()
    assert 'SCALARS radius double' in vtk and 'SCALARS pfacet int' in vtk and 'hoop' not in vtk
    assert 'PFacets' in summary and "engine's elastic sheet" not in summary
