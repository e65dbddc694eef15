"""polyellipsoid.triaxrun (parameters, output folder guard, loading CSV, summary, plot) and
polyellipsoid.vtk's contact network, without a triaxial run."""
import csv
import math
import os

import pytest

from polyellipsoid import triaxrun, triaxial

COLUMNS = ['iter', 'stage', 'axialStrain', 'volumetricStrain', 'q', 'qOverP']


def _synthetic(path):
    """A loading CSV with known answers: consolidation rows with a larger q/p (which the summary
    must ignore), then shear with a q/p peak of 1.5 at 4 % and dilation dEv = -0.5 dEa after 2 %."""
    rec = triaxrun.Recorder(path, COLUMNS, overwrite=0, scriptName='synthetic', plot=False)
    for k in range(5):
        rec.row([k, 'consolidation', 0., 0., 0., 3.0])
    n = 101
    for k in range(n):
        ea = 0.001 * k
        ev = 0.002 * min(ea, 0.02) / 0.02 - 0.5 * max(0., ea - 0.02)
        eta = 1.5 - 10 * abs(ea - 0.04)
        rec.row({'iter': 100 + k, 'stage': 'shear', 'axialStrain': ea, 'volumetricStrain': ev,
                 'q': 1e5 * eta, 'qOverP': eta})
    rec.close()
    return rec.path


def test_used_folder_is_refused_unless_overwrite(tmp_path):
    out = tmp_path / 'run'
    rec = triaxrun.Recorder(out, COLUMNS, overwrite=0, plot=False)
    rec.row([0, 'shear', 0, 0, 0, 0])
    rec.close()
    before = (out / 'loading.csv').read_text()
    with pytest.raises(triaxrun.OutDirInUse, match='overwrite=1'):
        triaxrun.Recorder(out, COLUMNS, overwrite=0, scriptName='myScript', plot=False)
    assert (out / 'loading.csv').read_text() == before
    rec = triaxrun.Recorder(out, COLUMNS, overwrite=1, plot=False)
    rec.close()
    assert (out / 'loading.csv').read_text() == ','.join(COLUMNS) + '\n'


def test_csv_parses_after_every_row_and_feeds_yade_plot(tmp_path):
    from yade import plot
    plot.resetData()
    rec = triaxrun.Recorder(tmp_path, COLUMNS, overwrite=0)
    stages = ['consolidation'] * 3 + ['shear'] * 4
    for k, st in enumerate(stages):
        rec.row([k, st, 0.01 * k, -0.001 * k, 1e3 * k, 0.1 * k])
        # read while the recorder is still open: every row is on disk
        with open(rec.path) as f:
            rows = list(csv.DictReader(f))
        assert len(rows) == k + 1 and list(rows[0].keys()) == COLUMNS
        assert rows[-1]['stage'] == st and float(rows[-1]['q']) == 1e3 * k
    rec.close()
    assert plot.data['q'] == [1e3 * k for k in range(len(stages))]
    assert plot.data['stage'] == [rec.codes['stage'][s] for s in stages]
    assert rec.codes['stage'] == {'consolidation': 0, 'shear': 1}


def test_bad_rows_are_refused(tmp_path):
    rec = triaxrun.Recorder(tmp_path, COLUMNS, plot=False)
    with pytest.raises(ValueError, match='6 columns'):
        rec.row([1, 2])
    with pytest.raises(ValueError, match="missing columns \\['q'"):
        rec.row({'iter': 0, 'stage': 's', 'axialStrain': 0, 'volumetricStrain': 0, 'qOverP': 0})
    with pytest.raises(ValueError, match='comma'):
        rec.row([0, 'a,b', 0, 0, 0, 0])
    rec.close()
    with pytest.raises(ValueError, match='closed'):
        rec.row([0, 's', 0, 0, 0, 0])
    with pytest.raises(ValueError, match='distinct'):
        triaxrun.Recorder(tmp_path / 'x', ['a', 'a'])


def test_summary_on_a_synthetic_path(tmp_path):
    path = _synthetic(tmp_path)
    text = triaxrun.summary(path, ['head line'], ['tail line'], path=str(tmp_path / 'summary.txt'))
    lines = text.splitlines()
    assert lines[0] == 'head line' and lines[-1] == 'tail line'
    assert (tmp_path / 'summary.txt').read_text() == text + '\n'
    assert 'peak q/p 1.5000 at axial strain 0.0400 (q 150000.0 Pa)' in lines
    phi = math.degrees(math.asin(3 * 1.5 / (6 + 1.5)))
    assert 'peak friction angle %.2f deg' % phi in lines
    # steady dilation dEv = -0.5 dEa around the peak (3 to 5 %): sin(psi) = 0.5 / 2.5
    assert ('dilatancy angle at peak q/p %.2f deg (least-squares slope of volumetric against axial strain, '
            '2 %% axial strain window centred on the peak)' % math.degrees(math.asin(0.2))) in lines
    assert 'final axial strain 0.1000, volumetric strain %.4f, q/p %.4f' % (0.002 - 0.04, 1.5 - 0.6) in lines


def _oldMaxOverWindows(ea, ev, window=0.01):
    """The estimator dilatancyAngle replaced: the largest angle from the two ends of every 1 %
    window. Kept here only to show that the oscillating test below tells the two apart."""
    psi = float('nan')
    for i in range(len(ea)):
        j = next((j for j in range(i, len(ea)) if ea[j] - ea[i] >= window), None)
        if j is None:
            break
        v = triaxial.frictionAngles(0, ev[j] - ev[i], ea[j] - ea[i])[1]
        if math.isnan(psi) or v > psi:
            psi = v
    return psi


def test_dilatancy_angle_of_a_linear_dilation_is_exact():
    ea = [0.001 * k for k in range(60)]
    ev = [0.004 - 0.5 * x for x in ea]   # dEv = -0.5 dEa: sin(psi) = 0.5 / 2.5
    exact = math.degrees(math.asin(0.2))
    assert triaxrun.dilatancyAngle(ea, ev) == pytest.approx(exact, abs=1e-9)
    assert triaxrun.dilatancyAngle(ea, ev, at=0.03) == pytest.approx(exact, abs=1e-9)
    assert triaxrun.dilatancyAngle(ea, [0.] * 60) == pytest.approx(0., abs=1e-12)
    # contraction is a negative angle: dEv = +0.5 dEa gives sin(psi) = -0.5 / 1.5
    assert triaxrun.dilatancyAngle(ea, [0.5 * x for x in ea]) == pytest.approx(math.degrees(math.asin(-1 / 3.)), abs=1e-9)


def test_dilatancy_angle_picks_the_steepest_window_or_the_one_at_the_given_strain():
    # contraction to 2 %, then dilation dEv = -0.5 dEa to 5 %, then dEv = -0.2 dEa
    ea = [0.001 * k for k in range(101)]
    ev = [0.5 * x if x <= 0.02 else 0.01 - 0.5 * (min(x, 0.05) - 0.02) - 0.2 * max(0., x - 0.05) for x in ea]
    assert triaxrun.dilatancyAngle(ea, ev) == pytest.approx(math.degrees(math.asin(0.2)), abs=1e-9)
    assert triaxrun.dilatancyAngle(ea, ev, at=0.08) == pytest.approx(math.degrees(math.asin(0.2 / 2.2)), abs=1e-9)


def test_dilatancy_angle_of_an_oscillating_volume_on_a_linear_trend():
    # Records every 0.1 % of axial strain, the volume oscillating by +-0.2 % (a period every 3.3
    # records) on the trend dEv = -0.5 dEa: a fit over 2 % recovers the trend's 11.54 deg
    # within 0.5 deg at the peak and within 1 deg for the steepest window; the two ends of a 1 %
    # window (the old estimator) are off by 5 deg and more.
    ea = [0.001 * k for k in range(151)]
    ev = [-0.5 * x + 0.002 * math.sin(2 * math.pi * k / 3.3 + 0.3) for k, x in enumerate(ea)]
    trend = math.degrees(math.asin(0.2))
    assert triaxrun.dilatancyAngle(ea, ev, at=0.06) == pytest.approx(trend, abs=0.5)
    assert triaxrun.dilatancyAngle(ea, ev) == pytest.approx(trend, abs=1.0)
    assert abs(_oldMaxOverWindows(ea, ev) - trend) > 5.0


def test_dilatancy_angle_is_nan_when_no_window_fits():
    ea = [0.001 * k for k in range(30)]
    assert math.isnan(triaxrun.dilatancyAngle(ea[:20], [0.] * 20))           # spans 1.9 % < 2 %
    assert math.isnan(triaxrun.dilatancyAngle([0., 0.02], [0., -0.01]))        # 2 records: no fit
    assert math.isnan(triaxrun.dilatancyAngle([], []))
    assert not math.isnan(triaxrun.dilatancyAngle(ea[:21], [0.] * 21))        # exactly 2 %
    with pytest.raises(ValueError, match='window'):
        triaxrun.dilatancyAngle(ea, [0.] * 30, window=0)


def test_plot_with_cyclic_stage(tmp_path):
    path = _synthetic(tmp_path)
    with open(path, 'a') as f:
        for k in range(20):
            ea = 0.1 - 0.001 * (k % 10)
            f.write('%d,cyclic,%g,0,%g,1\n' % (300 + k, ea, 5e4 * (k % 10)))
    png = triaxrun.plotLoading(path, str(tmp_path / 'loading.png'), 'synthetic')
    assert os.path.getsize(png) > 1000


def test_params_defaults_argv_and_unknown_argument():
    P = triaxrun.params('myScript', argv=['sigma3=50e3', "outDir='x y'", 'name=plain'],
                        sigma3=100e3, outDir='out', name='n', seed=3)
    assert (P.sigma3, P.outDir, P.name, P.seed) == (50e3, 'x y', 'plain', 3)
    with pytest.raises(SystemExit, match="myScript: unknown argument 'nosuch=1'"):
        triaxrun.params('myScript', argv=['nosuch=1'], sigma3=100e3)
    with pytest.raises(SystemExit, match="unknown argument 'sigma3'"):
        triaxrun.params('myScript', argv=['sigma3'], sigma3=100e3)


def test_progress_line():
    p = triaxrun.Progress('myScript', 10., start=0.)
    p.stage('shear')
    assert p.due() and not p.due()
    p.stageStart -= 10.   # 10 s into the stage at 25 %: 30 s left
    line = p.line(0.25, 1200, 'details')
    assert line.startswith('myScript: stage shear  25.0 %, step 1200, elapsed ')
    assert 'time left 30 s; details' in line
    assert 'time left unknown' in p.line(0.25, 1200, estimate=False)


def test_write_contacts_two_particles_through_the_periodic_boundary(tmp_path):
    import polyellipsoid as pe
    from polyellipsoid import vtk
    from yade import wrapper
    from yade.minieigenHP import Vector3
    O = wrapper.Omega()
    O.reset()
    m = wrapper.FrictMat(young=1e7, poisson=.3, frictionAngle=.4, density=2600)
    O.materials.append(m)
    O.periodic = True
    L = 0.1
    O.cell.setBox(L, L, L)
    s = pe.PolyEllipsoid((1e-3,) * 6)
    a = O.bodies.append(pe.body(s, m, pos=Vector3(0.0005, 0.05, 0.05)))
    b = O.bodies.append(pe.body(s, m, pos=Vector3(L - 0.0014, 0.05, 0.05)))   # 0.1 mm overlap
    c = O.bodies.append(pe.body(s, m, pos=Vector3(0.05, 0.05, 0.05)))   # alone
    O.engines = [wrapper.ForceResetter(), pe.Engine(), wrapper.NewtonIntegrator(damping=0)]
    O.dt = 1e-7
    O.step()
    O.bodies[c].state.vel = Vector3(1, 2, 3)
    path = vtk.writeContacts(str(tmp_path / 'contacts.vtk'))
    lines = open(path).read().splitlines()
    k = lines.index('POINTS 2 double')
    p = [[float(x) for x in ln.split()] for ln in lines[k + 1:k + 3]]
    # one line, across the boundary: length 1.9 mm, not the 98 mm inside the cell
    assert math.dist(p[0], p[1]) == pytest.approx(1.9e-3, rel=1e-9)
    assert lines[k + 3] == 'LINES 1 3'
    fn = float(lines[lines.index('SCALARS normalForce double 1') + 2])
    assert fn == pytest.approx(pe.norms(pe.contacts()['normalForce'])[0], rel=1e-12)
    assert fn > 0
    surf = open(vtk.writeSurfaces(str(tmp_path / 'p.vtk'), shapeIds={a: 7})).read().splitlines()
    assert 'VECTORS velocity double' in surf and 'SCALARS shapeId int 1' in surf
    i = surf.index('SCALARS shapeId int 1')
    ids = surf[surf.index('SCALARS id int 1') + 2:]
    sid = surf[i + 2:]
    assert sid[0] == '7' and ids[0] == str(a) and sid[-1] == '-1'
    j = surf.index('VECTORS velocity double')
    assert [float(x) for x in surf[i - 1].split()] == pytest.approx([1, 2, 3])  # last cell: body c
    assert j < i
    O.reset()


def test_vtk_files_read_back_with_vtk(tmp_path):
    """The legacy files parse with VTK's own reader (ParaView's), every array with its length."""
    vtkmod = pytest.importorskip('vtk')
    import polyellipsoid as pe
    from polyellipsoid import vtk
    from yade import wrapper
    from yade.minieigenHP import Vector3
    O = wrapper.Omega()
    O.reset()
    m = wrapper.FrictMat(young=1e7, poisson=.3, frictionAngle=.4, density=2600)
    O.materials.append(m)
    s = pe.PolyEllipsoid((1e-3, .8e-3, .9e-3, 1e-3, .7e-3, .9e-3))
    for k in range(3):
        O.bodies.append(pe.body(s, m, pos=Vector3(0, 0, 1.55e-3 * k)))   # z extent -0.9 to 0.7 mm
    from yade import utils
    O.bodies.append(utils.wall(-0.88e-3, axis=2, sense=1, material=m))
    O.engines = [wrapper.ForceResetter(), pe.Engine(), wrapper.NewtonIntegrator(damping=0)]
    O.dt = 1e-7
    O.step()
    n = int((pe.norms(pe.contacts()['normalForce']) > 0).sum())
    for path, cells, arrays in ((vtk.writeContacts(str(tmp_path / 'c.vtk'), boundaries=True), n,
                                 ['normalForce', 'shearForce', 'id1', 'id2', 'boundary']),
                                (vtk.writeSurfaces(str(tmp_path / 's.vtk')), None, ['id', 'velocity'])):
        r = vtkmod.vtkPolyDataReader()
        r.SetFileName(path)
        r.ReadAllScalarsOn()
        r.ReadAllVectorsOn()
        r.Update()
        d = r.GetOutput()
        if cells is not None:
            assert d.GetNumberOfLines() == cells and cells >= 3   # two between pebbles, one with the wall
        cd = d.GetCellData()
        assert sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())) == sorted(arrays)
        for i in range(cd.GetNumberOfArrays()):
            assert cd.GetArray(i).GetNumberOfTuples() == d.GetNumberOfCells()
    O.reset()


def test_place_sample_swaps_shapes_only_and_checks_the_level():
    import types
    import polyellipsoid as pe
    from yade import wrapper
    mat = wrapper.FrictMat(density=2650.)
    P = types.SimpleNamespace(seed=4, spheres=0, shapeSpread=0.2, nParticles=12, dMin=3e-3, dMax=6e-3, density=2650.,
                              angularity=0)
    library, sizes, _ = triaxrun.sample(P)
    box = ((0, 0, 0), (0.03, 0.03, 0.03))
    ids0, ids2 = [], []
    smooth = triaxrun.placeSample(P, library, sizes, box, mat, cylinder=(0.015, 0.015, 0.015), shapeIds=ids0)
    # level 0 is randomPacking itself, body for body
    from polyellipsoid import pack
    ref = pack.randomPacking(library, sizes, box, seed=4, material=mat, cylinder=(0.015, 0.015, 0.015))
    assert [(b.state.pos, b.state.ori, b.state.mass) for b in smooth.bodies] == \
        [(b.state.pos, b.state.ori, b.state.mass) for b in ref]
    assert smooth.shapes is smooth.smooth and smooth.volumeRatio == 1
    P.angularity = 2
    angular = triaxrun.placeSample(P, library, sizes, box, mat, cylinder=(0.015, 0.015, 0.015), shapeIds=ids2)
    assert ids2 == ids0
    for s, a, b0, b2 in zip(smooth.smooth, angular.shapes, smooth.bodies, angular.bodies):
        assert a.level == 2 and a.semiAxes == s.semiAxes and isinstance(a, pe.AngularPolyEllipsoid)
        # the same shape frame at the same place and turn: only the shape differs
        (x0, q0), (x2, q2) = pe.shapePose(b0, s), pe.shapePose(b2, a)
        assert [x2[k] for k in range(3)] == pytest.approx([x0[k] for k in range(3)], abs=1e-15)
        R0, R2 = q0.toRotationMatrix(), q2.toRotationMatrix()
        assert [R2[i, j] for i in range(3) for j in range(3)] == \
            pytest.approx([R0[i, j] for i in range(3) for j in range(3)], abs=1e-12)
    assert angular.solidVolume == pytest.approx(sum(a.volume for a in angular.shapes))
    assert 0.85 < angular.volumeRatio < 0.95
    for bad in (5, -1, 2.5, True, '2'):
        P.angularity = bad
        with pytest.raises(ValueError, match='myScript: angularity = %r must be an integer level 0..4' % (bad,)):
            triaxrun.checkAngularity(P, 'myScript')
