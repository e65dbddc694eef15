"""What every triaxial script needs around its loading: parameters, the output folder, the loading
path (a CSV, also fed to yade.plot), a progress line, the loading plot and the summary.

Used by scripts/triaxialWalls.py, scripts/triaxialPeriodic.py and scripts/triaxialMembrane.py.
The CSV holds one line per record, compression positive (stresses [Pa], strains [-]); a column
named ``stage`` holds the stage name ('consolidation', 'shear', 'cyclic', ...).

Example::

    from polyellipsoid import triaxrun
    P = triaxrun.params('myTriax', sigma3=100e3, outDir='myTriax-out', overwrite=0)
    rec = triaxrun.Recorder(P.outDir, ['iter', 'stage', 'axialStrain', 'volumetricStrain', 'q', 'qOverP'],
                            P.overwrite, scriptName='myTriax')
    rec.row({'iter': 0, 'stage': 'shear', 'axialStrain': 0., 'volumetricStrain': 0., 'q': 0., 'qOverP': 0.})
    rec.close()
    triaxrun.plotLoading(rec.path, 'loading.png', 'my test')
    print(triaxrun.summary(rec.path, ['myTriax summary']))
"""
import ast
import collections
import csv
import math
import os
import sys
import time

from ._yade import wrapper  # noqa: F401  (loads YADE before yade.utils / yade.plot)
from . import triaxial

__all__ = ['COLUMNS', 'params', 'sample', 'checkAngularity', 'placeSample', 'PlacedSample', 'OutDirInUse', 'guardOutDir', 'Recorder', 'Progress', 'readRows', 'plotLoading',
           'summary', 'dilatancyAngle']

# The loading-path columns of the triaxial scripts: time [s], iter, stage, axial and volumetric
# strain [-], sigma1 (axial), sigma3 (mean lateral), p, q [Pa], q/p [-], porosity, coordination
# number, unbalanced force [-], the three axial stresses sigmaX, sigmaY, sigmaZ [Pa] (y is axial).
COLUMNS = ['time', 'iter', 'stage', 'axialStrain', 'volumetricStrain', 'sigma1', 'sigma3', 'p', 'q', 'qOverP',
           'porosity', 'coordination', 'unbalanced', 'sigmaX', 'sigmaY', 'sigmaZ']


def params(scriptName, argv=None, **defaults):
    """The script's parameters: ``defaults`` (name=value), replaced by a yade-batch table line
    (utils.readParamsFromTable, YADE_BATCH) and then by ``name=value`` arguments in ``argv``
    (default sys.argv[1:]; a value is a Python literal, else taken as a string). Returns
    yade.params.table (attributes by name).

    An argument that is not ``name=value`` with a known name ends the script (SystemExit) with a
    message that names it and the script.

    >>> P = params('triaxialWalls', argv=['sigma3=50e3'], sigma3=100e3, outDir='out')
    >>> P.sigma3
    50000.0
    """
    from yade import utils
    utils.readParamsFromTable(unknownOk=True, **defaults)
    from yade.params import table as P
    for arg in (sys.argv[1:] if argv is None else argv):
        name, eq, value = arg.partition('=')
        if not eq or not hasattr(P, name):
            sys.exit('%s: unknown argument %r (expected name=value with a parameter name)' % (scriptName, arg))
        try:
            setattr(P, name, ast.literal_eval(value))
        except (ValueError, SyntaxError):
            setattr(P, name, value)
    return P


def sample(P):
    """The sample every triaxial script builds from the same parameters, so that the assemblies test
    the same sample: (library, sizes, solidVolume). ``library`` is 300 pebble shapes (a ShapeLibrary
    drawn with P.seed and P.shapeSpread), or one sphere shape if P.spheres; ``sizes`` are
    P.nParticles equivalent diameters [m] drawn by mass, log-uniform from P.dMin to P.dMax;
    ``solidVolume`` is their total volume [m^3].

    >>> library, sizes, Vs = sample(P)
    """
    from . import pack
    from ._polyellipsoid import PolyEllipsoid
    if int(P.spheres):
        library = [PolyEllipsoid((1.,) * 6)]   # same sizes (equivalent diameters), no shape
    else:
        library = pack.ShapeLibrary.pebbles(300, spread=P.shapeSpread, seed=P.seed)
    sizes = pack.sizesFromGradation([P.dMin, P.dMax], [0, 100], n=int(P.nParticles), density=P.density, seed=P.seed)
    return library, sizes, sum(math.pi / 6 * d ** 3 for d in sizes)


def checkAngularity(P, scriptName):
    """P.angularity, checked: an integer mesh level 0..4 (0: the smooth poly-ellipsoids), else a
    ValueError that names the script. Call it before the output folder is made, so that a bad level
    leaves no folder that the corrected run would then refuse.

    >>> level = checkAngularity(P, 'triaxialMembrane')
    """
    level = P.angularity
    if not (isinstance(level, int) and not isinstance(level, bool) and 0 <= level <= 4):
        raise ValueError('%s: angularity = %r must be an integer level 0..4 (0: smooth pebbles)' % (scriptName, level))
    return level


class PlacedSample(collections.namedtuple('PlacedSample', 'bodies smooth shapes')):
    """What ``placeSample`` returns: ``bodies`` (YADE bodies, to append), ``smooth`` (each body's
    smooth PolyEllipsoid of the placement) and ``shapes`` (each body's own shape: the smooth one, or
    its AngularPolyEllipsoid); ``solidVolume`` is the volume of ``shapes`` [m^3] and ``volumeRatio``
    that over the smooth shapes' volume [-] (1 for smooth particles).

    >>> placed = placeSample(P, library, sizes, box, grains)
    >>> porosity = 1 - placed.solidVolume / boxVolume
    """
    __slots__ = ()

    @property
    def solidVolume(self):
        return sum(s.volume for s in self.shapes)

    @property
    def volumeRatio(self):
        return self.solidVolume / sum(s.volume for s in self.smooth)


def placeSample(P, library, sizes, box, material, cylinder=None, shapeIds=None):
    """The triaxial scripts' sample as YADE bodies: ``pack.randomPacking(library, sizes, box,
    seed=P.seed, material=material, cylinder=cylinder, shapeIds=shapeIds)`` (library and sizes from
    ``sample(P)``, box ((lo), (hi)) [m], cylinder None or (axisX, axisY, radius) [m]); with
    P.angularity = L (1..4, see ``checkAngularity``) each smooth particle of that same placement is
    swapped for ``AngularPolyEllipsoid(semiAxes, L)`` at the same position and orientation.

    So the levels differ in angularity alone: the seed, sizes, shapes, positions and orientations are
    those of the smooth sample. The polyhedron is inscribed in its smooth shape (level 2: about 0.91
    of its volume), so the angular sample starts looser and no angular pair or wall overlaps where the
    smooth ones did not. This differs on purpose from ``randomPacking(..., angularity=L)``, which
    enlarges each shape so that the polyhedron keeps the equivalent diameter asked for, and so places
    another sample. Returns a PlacedSample (bodies, smooth, shapes; solidVolume [m^3], volumeRatio).

    >>> library, sizes, Vs = sample(P)
    >>> placed = placeSample(P, library, sizes, ((0, 0, 0), (L, L, L)), grains)
    >>> grainIds = O.bodies.append(placed.bodies)
    """
    from . import pack
    from ._polyellipsoid import AngularPolyEllipsoid
    from .body import body
    level = checkAngularity(P, 'placeSample')
    bodies, placement = pack.randomPacking(library, sizes, box, seed=P.seed, material=material, cylinder=cylinder,
                                           shapeIds=shapeIds, returnPlacement=True)
    smooth = [s for s, _, _ in placement]
    if not level:
        return PlacedSample(bodies, smooth, smooth)
    angular = [AngularPolyEllipsoid(s.semiAxes, level) for s in smooth]
    return PlacedSample([body(a, material, pos=p, ori=q) for a, (_, p, q) in zip(angular, placement)], smooth, angular)


class OutDirInUse(FileExistsError):
    """The output folder already holds a run (its loading.csv) and overwrite was not asked for.

    >>> try:
    ...     rec = Recorder(P.outDir, COLUMNS, P.overwrite)
    ... except OutDirInUse as err:
    ...     sys.exit(str(err))
    """


def guardOutDir(outDir, overwrite, scriptName, fileName='loading.csv'):
    """Refuse (OutDirInUse) a folder that already holds ``fileName`` unless ``overwrite`` is true;
    otherwise create the folder. Returns the path of ``fileName`` in it.

    >>> csvPath = guardOutDir('/tmp/run1', 0, 'triaxialWalls')
    """
    path = os.path.join(str(outDir), fileName)
    if os.path.exists(path) and not int(overwrite):
        raise OutDirInUse('%s: %s already holds a run (%s); set overwrite=1 or choose another outDir'
                          % (scriptName, outDir, fileName))
    os.makedirs(str(outDir), exist_ok=True)
    return path


class Recorder:
    """The loading path: a CSV in ``outDir`` (a header, then one line per ``row``, flushed, so an
    interrupted run leaves a file that parses) and the same values added to yade.plot.data.

    yade.plot takes numbers only: a text column (``stage``) goes there as the index of the value in
    ``self.codes[column]`` (0 for the first value met, 1 for the next new one, ...).

    :param outDir: folder of the run; refused (OutDirInUse) if it holds ``fileName`` and not
        ``overwrite``.
    :param columns: column names, in order.
    :param overwrite: true to replace an earlier run in outDir.
    :param scriptName: names the script in messages.
    :param plot: also feed yade.plot.addData.

    >>> rec = Recorder('/tmp/run1', ['iter', 'stage', 'q'], overwrite=1)
    >>> rec.row([0, 'shear', 1.5e3]); rec.row({'iter': 10, 'stage': 'shear', 'q': 2e3}); rec.close()
    """

    def __init__(self, outDir, columns, overwrite=0, scriptName='triaxrun', fileName='loading.csv', plot=True):
        self.columns = [str(c) for c in columns]
        if not self.columns or len(set(self.columns)) != len(self.columns):
            raise ValueError('columns = %r must be distinct names, at least one' % (columns,))
        self.outDir = str(outDir)
        self.path = guardOutDir(outDir, overwrite, scriptName, fileName)
        self.scriptName = scriptName
        self.plot = bool(plot)
        self.codes = {}
        self.rows = 0
        self._file = open(self.path, 'w', newline='')
        # '\n' line ends, not csv's default '\r\n': a loading CSV is a Unix text file, which line tools
        # and byte-for-byte comparisons of runs take as it is
        self._writer = csv.writer(self._file, lineterminator='\n')
        self._writer.writerow(self.columns)
        self._file.flush()

    def row(self, values):
        """Write one record: a dict with exactly the columns as keys, or a list in column order.
        Numbers are written with 10 significant digits, text as it is: a comma or a newline in it
        is refused (csv.writer would quote it, and loading CSVs stay unquoted for tools that split
        lines at commas).

        >>> rec.row({'iter': 10, 'stage': 'shear', 'q': 2e3})
        """
        if isinstance(values, dict):
            missing = [c for c in self.columns if c not in values]
            extra = [k for k in values if k not in self.columns]
            if missing or extra:
                raise ValueError('row: missing columns %r, unknown columns %r' % (missing, extra))
            values = [values[c] for c in self.columns]
        else:
            values = list(values)
            if len(values) != len(self.columns):
                raise ValueError('row: %d values for %d columns %r' % (len(values), len(self.columns), self.columns))
        if self._file is None:
            raise ValueError('row: the recorder of %s is closed' % self.path)
        text = []
        for c, v in zip(self.columns, values):
            if isinstance(v, str):
                if ',' in v or '\n' in v or '\r' in v:
                    raise ValueError('row: column %s = %r holds a comma or a newline' % (c, v))
                text.append(v)
            else:
                text.append('%.10g' % v)
        self._writer.writerow(text)
        self._file.flush()
        self.rows += 1
        if self.plot:
            from yade import plot
            d = {}
            for c, v in zip(self.columns, values):
                if isinstance(v, str):
                    codes = self.codes.setdefault(c, {})
                    v = codes.setdefault(v, len(codes))
                d[c] = float(v)
            plot.addData(**d)

    def close(self):
        """Close the CSV (further rows are refused).

        >>> rec.close()
        """
        if self._file is not None:
            self._file.close()
            self._file = None


class Progress:
    """A progress line every ``seconds`` of wall time: stage, percent done, step, elapsed time and
    the time left in the stage (from the rate since the stage began, once past 1 %).

    >>> prog = Progress('triaxialWalls', 10.)
    >>> prog.stage('shear')
    >>> if prog.due(): prog.report(0.25, 1200, 'wall stresses 100.0 100.0 100.0 kPa')
    """

    def __init__(self, scriptName, seconds=10., start=None):
        if not (seconds >= 0 and math.isfinite(seconds)):
            raise ValueError('seconds = %r must be finite and >= 0' % (seconds,))
        self.scriptName = scriptName
        self.seconds = float(seconds)
        self.t0 = time.time() if start is None else start
        self.stageName, self.stageStart = None, self.t0
        self.next = time.time()

    def stage(self, name):
        """Mark the start of stage ``name`` (the time-left estimate counts from here).

        >>> prog.stage('consolidation')
        """
        self.stageName, self.stageStart = name, time.time()

    def due(self):
        """True when a progress line is due (and schedules the next one).

        >>> prog.due()
        True
        """
        now = time.time()
        if now < self.next:
            return False
        self.next = now + self.seconds
        return True

    def line(self, fraction, step, details='', estimate=True):
        """The progress text: ``fraction`` [-] of the stage done, ``step`` the iteration, ``details``
        appended after a semicolon; without ``estimate`` the time left is 'unknown'.

        >>> prog.line(0.5, 100, 'p 100 kPa')
        """
        now = time.time()
        frac = max(0., min(1., fraction))
        left = 'unknown'
        if estimate and frac > 0.01:
            left = '%.0f s' % max(0., (now - self.stageStart) / frac * (1 - frac))
        text = '%s: stage %s %5.1f %%, step %d, elapsed %.0f s, time left %s' % (
            self.scriptName, self.stageName, 100 * frac, step, now - self.t0, left)
        return text + ('; ' + details if details else '')

    def report(self, fraction, step, details='', estimate=True):
        """Print ``line(...)`` and flush stdout.

        >>> prog.report(0.5, 100)
        """
        print(self.line(fraction, step, details, estimate))
        sys.stdout.flush()


def readRows(csvPath):
    """The records of a loading CSV as a list of dicts (text as read).

    >>> rows = readRows('triaxialWalls-out/loading.csv')
    """
    with open(csvPath) as f:
        return list(csv.DictReader(f))


def _series(rows, stage, names):
    sel = [r for r in rows if r['stage'] == stage]
    return [[float(r[n]) for r in sel] for n in names]


def plotLoading(csvPath, pngPath, title, stages=('shear', 'cyclic')):
    """Plot q [kPa] and the volumetric strain [%] against the axial strain [%] of the named stages
    of a loading CSV (columns stage, axialStrain, volumetricStrain, q) to a PNG; the stages absent
    from the CSV are skipped, so with a 'cyclic' stage its loops show beside the shear. Returns
    pngPath.

    >>> plotLoading('out/loading.csv', 'out/loading.png', 'triaxial, 300 pebbles')
    'out/loading.png'
    """
    rows = readRows(csvPath)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    present = [s for s in stages if any(r['stage'] == s for r in rows)]
    cyclic = 'cyclic' in present
    # The cycles lie within a fraction of a per cent of strain: their loops get a panel of their own.
    fig, ax = plt.subplots(3 if cyclic else 2, 1, figsize=(6, 10 if cyclic else 7))
    ax[1].sharex(ax[0])
    for s in present:
        ea, ev, q = _series(rows, s, ('axialStrain', 'volumetricStrain', 'q'))
        ax[0].plot([100 * x for x in ea], [x / 1e3 for x in q], label=s)
        ax[1].plot([100 * x for x in ea], [100 * x for x in ev], label=s)
    ax[0].set_ylabel('q [kPa]')
    ax[0].set_title(title)
    ax[1].set_ylabel('volumetric strain [%] (compression +)')
    ax[1].set_xlabel('axial strain [%]')
    if len(present) > 1:
        ax[0].legend()
    if cyclic:
        ea, q = _series(rows, 'cyclic', ('axialStrain', 'q'))
        ax[2].plot([100 * x for x in ea], [x / 1e3 for x in q], color='C1')
        ax[2].set_xlabel('axial strain [%] (cyclic stage)')
        ax[2].set_ylabel('q [kPa]')
    for a in ax:
        a.grid(True)
    fig.tight_layout()
    fig.savefig(pngPath, dpi=100)
    plt.close(fig)
    return pngPath


def _fittedWindows(ea, ev, window):
    """Every window of the records: for each record i, records i..j with j the first later record
    where ea[j] - ea[i] >= window, if the window holds at least 3 records. Yields (i, j, slope) with
    slope the least-squares dEv/dEa over the window's records."""
    n = len(ea)
    for i in range(n):
        j = next((j for j in range(i, n) if ea[j] - ea[i] >= window), None)
        if j is None:
            return
        if j - i < 2:
            continue
        xs, ys = ea[i:j + 1], ev[i:j + 1]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        sxx = sum((x - mx) * (x - mx) for x in xs)
        sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
        yield i, j, sxy / sxx


def dilatancyAngle(ea, ev, window=0.02, at=None):
    """Dilatancy angle [deg] from a least-squares fit of the volumetric strain ``ev`` [-] against the
    axial strain ``ea`` [-] (compression positive) over an axial strain window of ``window`` [-]:
    with s = dEv/dEa the fitted slope, sin(psi) = -s / (2 - s), positive when the sample dilates
    (triaxial.frictionAngles). A window runs from a record i to the first later record j with
    ea[j] - ea[i] >= window and needs at least 3 records.

    - ``at=None``: the steepest dilation, the largest psi over all windows;
    - ``at=x``: the window whose middle ((ea[i] + ea[j]) / 2) is nearest to the axial strain x [-],
      e.g. the peak of q/p (what ``summary`` reports: the fit is one estimate, where the largest of
      many picks the window whose noise dilates most).

    A fit averages an oscillating volume out, which the slope between a window's two ends did not
    (that reported 90 deg for spheres in a membrane). nan if no window fits.

    >>> round(dilatancyAngle([0, .01, .02, .03], [0, -.01, -.02, -.03]), 3)
    19.471
    >>> round(dilatancyAngle([0, .01, .02, .03, .04], [0, 0, 0, -.01, -.02], at=0.03), 3)
    19.471
    """
    ea, ev = [float(x) for x in ea], [float(x) for x in ev]
    if len(ea) != len(ev):
        raise ValueError('dilatancyAngle: %d axial and %d volumetric strains' % (len(ea), len(ev)))
    if not window > 0:
        raise ValueError('dilatancyAngle: window = %r must be > 0 [-]' % (window,))
    best = None  # (key, slope): the smallest key wins
    for i, j, slope in _fittedWindows(ea, ev, window):
        key = slope if at is None else abs(0.5 * (ea[i] + ea[j]) - at)
        if best is None or key < best[0]:
            best = (key, slope)
    if best is None:
        return float('nan')
    return triaxial.frictionAngles(0, best[1], 1.)[1]


def summary(csvPath, head=(), tail=(), stage='shear', path=None):
    """The summary of a run: the ``head`` lines, then from the records of ``stage`` the peak q/p (its
    axial strain and q), the peak friction angle, the dilatancy angle at the peak (dilatancyAngle
    over the 2 % axial strain window centred on the peak q/p) and the final values, then the
    ``tail`` lines. Written to ``path`` if given.
    Returns the text (lines joined by newlines; no stage records: head and tail only).

    >>> text = summary('out/loading.csv', ['my run', 'run time 12 s'], path='out/summary.txt')
    """
    rows = readRows(csvPath)
    lines = list(head)
    ea, ev, q, eta = _series(rows, stage, ('axialStrain', 'volumetricStrain', 'q', 'qOverP'))
    if ea:
        k = max(range(len(eta)), key=lambda i: eta[i])
        phiPeak = triaxial.frictionAngles(eta[k])[0]
        lines += ['peak q/p %.4f at axial strain %.4f (q %.1f Pa)' % (eta[k], ea[k], q[k]),
                  'peak friction angle %.2f deg' % phiPeak,
                  'dilatancy angle at peak q/p %.2f deg (least-squares slope of volumetric against axial strain, '
                  '2 %% axial strain window centred on the peak)' % dilatancyAngle(ea, ev, 0.02, at=ea[k]),
                  'final axial strain %.4f, volumetric strain %.4f, q/p %.4f' % (ea[-1], ev[-1], eta[-1])]
    lines += list(tail)
    text = '\n'.join(lines)
    if path is not None:
        with open(path, 'w') as f:
            f.write(text + '\n')
    return text
