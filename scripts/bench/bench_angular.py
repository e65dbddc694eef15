"""Angular benchmark (issue 22, scene level): microseconds per particle-step and the engine's memory
per particle of a settled deposition of angular poly-ellipsoids (levels 1, 2, 3), beside smooth
poly-ellipsoids of the same semi-axes, YADE spheres of the smooth shapes' volume and YADE's own
Polyhedra of the same angular particles, all timed in one run on one thread.

Scenes (deposition.py: bench_engine's column on a jittered lattice, its box and gravity):
- spheres, smooth: fall from the lattice and settle for --settle s of simulated time, as in
  bench_engine (pe.PolyEllipsoid bodies and pe.Engine; YADE spheres with YADE's collider and
  InteractionLoop);
- angularL: the settled smooth scene with each particle swapped for AngularPolyEllipsoid(its
  semi-axes, L) at the same geometric centre and orientation; inscribed, so smaller (level 1: 0.70
  of the volume, 2: 0.91, 3: 0.98), the column then settles again for --resettle s;
- polyhedraL (N of --poly-n): the settled angularL scene with each particle pe.toPolyhedra of its
  shape at its place, the box's six inner faces YADE Walls, InsertionSortCollider(Bo1_Polyhedra_Aabb,
  Bo1_Wall_Aabb), Ig2_Polyhedra_Polyhedra_PolyhedraGeom and Ig2_Wall_Polyhedra_PolyhedraGeom,
  Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys, Law2_PolyhedraGeom_PolyhedraPhys_Volumetric. It is
  not settled again (a step costs YADE thousands of times the engine's, about a minute at N = 1000),
  but stepped once before it is saved, so that its interactions exist when it is timed. Its
  PolyhedraMat young (--poly-young; kn = young / 2 [N/m^3] on the overlap volume) gives the angular
  overlaps forces of the order of the weights, at the angular scene's time step; it is not in
  equilibrium (its unbalanced force is in the table) and keeps most, not all, of the contacts.
Each scene's contacts per particle (2 x contacts / N, the box's included) and unbalanced force are
in the table, so that the comparison is between dense packings in contact.

Timing (as bench_engine): every scene is saved once settled and timed in --chunks rounds, each round
one chunk of every scene (--steps / --chunks steps; Polyhedra --poly-steps) from where its last chunk
left it, the order reversed from round to round. A chunk's time is the sum of its engines' own clocks
(O.timingEnabled). The table gives each scene's fastest chunk and the ratios round by round (chunks
timed within seconds of each other) with their median, since the machine is shared. Memory: the
engine's containers (EngineCore.memoryUse, as bench_scale.py) per particle after the last chunk.

Issue 22's targets: angular level 2 within 3x the smooth particles per particle-step at N = 4000;
angular at least 100x faster than YADE's Polyhedra on the same scene.

Run: /usr/bin/python3 scripts/bench/bench_angular.py [--n 1000 4000] [--levels 1 2 3] [--quick]
Writes build/bench/angular.csv and build/bench/angular.png; prints the table.
"""
import argparse
import os
import shutil
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'py'))
sys.path.insert(1, HERE)
import polyellipsoid as pe  # noqa: E402
import csvout  # noqa: E402
import deposition  # noqa: E402
import bench_engine as be  # noqa: E402  (its chunk timers and statistics)
from yade import wrapper as W, utils  # noqa: E402

O = W.Omega()
COLUMNS = ['case', 'level', 'n', 'us_per_particle_step', 'median_us', 'ratio_to_smooth', 'median_ratio_to_smooth',
           'ratio_to_spheres', 'median_ratio_to_spheres', 'polyhedra_per_angular', 'median_polyhedra_per_angular',
           'contacts_per_particle', 'unbalanced', 'engine_B_per_particle', 'bridge_us', 'compute_us', 'steps_timed',
           'setup_s']


def frictMat():
    """bench_engine's FrictMat (young 5e6 Pa, density 2600 kg/m^3), appended to O.materials: its id."""
    return O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.5, density=2600))


def engineScene(bodies, box):
    """The engine's scene of `bodies` (made by pe.body) in the box, as bench_engine's."""
    O.bodies.append(bodies)
    O.bodies.append(deposition.boxWalls(box, O.materials[0]))
    O.engines = [W.ForceResetter(), pe.Engine(threads=1), W.NewtonIntegrator(damping=0.4, gravity=deposition.GRAVITY)]
    O.dt = 0.5 * pe.criticalTimeStep()


def poses():
    """(shape, geometric centre [m], orientation) of every engine particle of the scene."""
    return [(pe.shapeOf(b),) + tuple(pe.shapePose(b)) for b in O.bodies if b is not None and pe.isPolyEllipsoid(b)]


def angularScene(smooth, level, box):
    """The smooth scene's particles `smooth` (poses()) as AngularPolyEllipsoid of `level`, in place."""
    O.reset()
    mat = frictMat()
    shapes = {}
    for s, _, _ in smooth:
        shapes.setdefault(s.semiAxes, pe.AngularPolyEllipsoid(s.semiAxes, level))
    engineScene([pe.body(shapes[s.semiAxes], mat, pos=c, ori=q) for s, c, q in smooth], box)


def polyhedraScene(angular, box, young, dt):
    """YADE's Polyhedra of the particles `angular` (poses()) in place, the box's inner faces Walls."""
    O.reset()
    # YADE's Polyhedra intersection warns "Unhandled switch case:0" for every pair that overlapped
    # at the step before (it keeps no separating plane then): thousands of lines a step, printed
    # inside the timed InteractionLoop, with no error behind them.
    from yade import log
    log.setLevel('Polyhedra_support.cpp', log.ERROR)
    mat = W.PolyhedraMat(young=young, poisson=0.3, frictionAngle=0.5, density=2600)
    O.materials.append(mat)
    O.bodies.append([pe.toPolyhedra(s, mat, pos=c, ori=q) for s, c, q in angular])
    lo, hi, _ = box
    for axis in range(3):
        O.bodies.append(utils.wall(lo[axis], axis=axis, sense=1, material=mat))
        O.bodies.append(utils.wall(hi[axis], axis=axis, sense=-1, material=mat))
    # The engine's Verlet margin (verletFraction 0.1 of the least semi-axis): YADE's collider would
    # otherwise rebuild every step, having no sphere to take a margin from.
    margin = 0.1 * min(s.minSemiAxis for s, _, _ in angular)
    O.engines = [W.ForceResetter(),
                 W.InsertionSortCollider([W.Bo1_Polyhedra_Aabb(), W.Bo1_Wall_Aabb()], verletDist=margin),
                 W.InteractionLoop([W.Ig2_Polyhedra_Polyhedra_PolyhedraGeom(), W.Ig2_Wall_Polyhedra_PolyhedraGeom()],
                                   [W.Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys()],
                                   [W.Law2_PolyhedraGeom_PolyhedraPhys_Volumetric()]),
                 W.NewtonIntegrator(damping=0.4, gravity=deposition.GRAVITY)]
    O.dt = dt


def settle(seconds):
    """Runs the scene for `seconds` of simulated time [s] (at least one step)."""
    O.run(max(1, int(round(seconds / O.dt))), True)


def build(n, a, where):
    """Settles and saves every scene of size n: {case: (checkpoint, level, set-up wall seconds)}, in
    the order built."""
    got = {}
    t = time.time()
    be.scene(n, True)
    settle(a.settle)
    got['spheres'] = (os.path.join(where, '%d-spheres.yade.gz' % n), 0, time.time() - t)
    O.save(got['spheres'][0])
    t = time.time()
    be.scene(n, False)
    box = deposition.lattice(n)[2]
    settle(a.settle)
    smooth = poses()
    got['smooth'] = (os.path.join(where, '%d-smooth.yade.gz' % n), 0, time.time() - t)
    pe.save(got['smooth'][0])
    print('N=%d: spheres settled in %.0f s, smooth in %.0f s' % (n, got['spheres'][2], got['smooth'][2]), flush=True)
    for level in a.levels:
        t = time.time()
        angularScene(smooth, level, box)
        settle(a.resettle)
        case = 'angular%d' % level
        got[case] = (os.path.join(where, '%d-%s.yade.gz' % (n, case)), level, time.time() - t)
        pe.save(got[case][0])
        print('N=%d: %s settled again in %.0f s' % (n, case, got[case][2]), flush=True)
        if n in a.poly_n and level in a.poly_levels:
            t = time.time()
            polyhedraScene(poses(), box, a.poly_young, O.dt)
            # One step before the save makes every interaction (without it the first chunk cost 2.7
            # times a later one), so that every chunk times steps alike.
            O.step()
            case = 'polyhedra%d' % level
            got[case] = (os.path.join(where, '%d-%s.yade.gz' % (n, case)), level, time.time() - t)
            O.save(got[case][0])
    return got


def stepsOf(case, a):
    """Steps in one chunk of the scene `case`."""
    return a.poly_steps if case.startswith('polyhedra') else max(1, a.steps // a.chunks)


def polyhedraChunk(n, path, steps):
    """One chunk of a saved Polyhedra scene, saved again after it. Unlike bench_engine's sphere chunk
    it takes no untimed step after the load (a Polyhedra step costs about a minute at N = 1000): the
    scene was saved after a step (build), so its interactions exist and the first step after the
    load differs from the others by the collider's first sort alone."""
    O.load(path)
    row = be.timed(n, True, steps)
    O.save(path)
    return row


def chunk(n, case, path, steps):
    """One chunk of a saved scene: its row (for the engine with its memory); saved again after it."""
    if case == 'spheres':
        return be.sphereChunk(n, path, steps)
    if case.startswith('polyhedra'):
        return polyhedraChunk(n, path, steps)
    row = be.engineChunk(n, path, steps, (1,))[1]
    row['engine_B_per_particle'] = sum(pe.engine.handle().core.memoryUse().values()) / float(n)
    return row


def rounds(scenes, a):
    """{(n, case): [row per round]}: every scene of `scenes` ({(n, case): checkpoint}) timed in
    a.chunks rounds of one chunk each, the order reversed from one round to the next: a busy spell
    of the machine then slows one round of every scene, not all of one. The Polyhedra scenes take
    part in the first a.poly_chunks rounds only."""
    got = {key: [] for key in scenes}
    keys = list(scenes)
    for k in range(a.chunks):
        for n, case in (keys if k % 2 == 0 else keys[::-1]):
            if case.startswith('polyhedra') and k >= a.poly_chunks:
                continue
            t = time.time()
            got[(n, case)].append(chunk(n, case, scenes[(n, case)], stepsOf(case, a)))
            if case.startswith('polyhedra'):
                print('  round %d: N=%d %s chunk in %.0f s' % (k, n, case, time.time() - t), flush=True)
        print('round %d of %d done' % (k + 1, a.chunks), flush=True)
    return got


def ratio(got, key, ref):
    """(fastest chunk over fastest chunk, median of same-round ratios) of scene key against ref."""
    fast = min(c['us_per_particle_step'] for c in got[key]) / min(c['us_per_particle_step'] for c in got[ref])
    return fast, be.median(be.ratios(got[key], got[ref], 'us_per_particle_step'))


def table(built, got, a):
    """The CSV's rows, one a scene in the order built: its fastest chunk, the last chunk's state, and
    its ratios to the smooth scene, to the spheres and (Polyhedra) to the angular scene it copies."""
    rows = []
    for n, case in got:
        chunks = got[(n, case)]
        r = dict(chunks[-1])
        _, level, setup = built[(n, case)]
        r.update(case=case, level=level, n=n, setup_s=setup, steps_timed=stepsOf(case, a) * len(chunks),
                 us_per_particle_step=min(c['us_per_particle_step'] for c in chunks),
                 median_us=be.median([c['us_per_particle_step'] for c in chunks]))
        for k in ('bridge_us', 'compute_us', 'engine_B_per_particle'):
            if k in r:
                r[k] = min(c[k] for c in chunks)
        r['ratio_to_smooth'], r['median_ratio_to_smooth'] = ratio(got, (n, case), (n, 'smooth'))
        r['ratio_to_spheres'], r['median_ratio_to_spheres'] = ratio(got, (n, case), (n, 'spheres'))
        if case.startswith('polyhedra'):
            r['polyhedra_per_angular'], r['median_polyhedra_per_angular'] = ratio(got, (n, case),
                                                                                  (n, 'angular%d' % level))
        rows.append(r)
    return rows


def targets(rows, n):
    """Issue 22's targets, as (text, met) pairs; met is judged on the median of same-round ratios."""
    out = []
    for r in rows:
        if r['n'] == n and r['case'] == 'angular2':
            out.append(('angular level 2 / smooth per particle-step at N = %d: %.2f (median of rounds %.2f); '
                        'target <= 3' % (n, r['ratio_to_smooth'], r['median_ratio_to_smooth']),
                        r['median_ratio_to_smooth'] <= 3))
        if r['case'].startswith('polyhedra'):
            out.append(('YADE Polyhedra / angular level %d per particle-step at N = %d: %.0f (median of rounds '
                        '%.0f); target >= 100' % (r['level'], r['n'], r['polyhedra_per_angular'],
                                                  r['median_polyhedra_per_angular']),
                        r['median_polyhedra_per_angular'] >= 100))
    return out


def write(rows, a):
    """Writes the rows to a.out/angular.csv (COLUMNS; '' where a column does not apply): its path."""
    path = os.path.join(a.out, 'angular.csv')
    csvout.writeRows(path, COLUMNS, rows)
    return path


def show(rows):
    """Prints the table: us per particle-step, its ratios, contacts, unbalanced force, engine memory."""
    print('%-11s %5s %8s %8s %8s %8s %8s %9s %6s %8s %8s %8s' % (
        'case', 'n', 'us/p-st', 'median', '/smooth', '(median)', '/spheres', 'contacts', 'unbal', 'eng_B/p',
        'exchange', 'compiled'))

    def f(r, k, fmt):
        return fmt % r[k] if r.get(k, '') != '' else '-'
    for r in rows:
        print('%-11s %5d %8.3f %8.3f %8.2f %8.2f %8.2f %9.2f %6.0e %8s %8s %8s' % (
            r['case'], r['n'], r['us_per_particle_step'], r['median_us'], r['ratio_to_smooth'],
            r['median_ratio_to_smooth'], r['ratio_to_spheres'], r['contacts_per_particle'], r['unbalanced'],
            f(r, 'engine_B_per_particle', '%.0f'), f(r, 'bridge_us', '%.3f'), f(r, 'compute_us', '%.3f')))


def plot(rows, a):
    """a.out/angular.png: us per particle-step of every scene, one bar per N (log scale)."""
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        return
    cases = []
    for r in rows:
        if r['case'] not in cases:
            cases.append(r['case'])
    ns = sorted(set(r['n'] for r in rows))
    fig, ax = plt.subplots(figsize=(7, 4))
    width = 0.8 / len(ns)
    for j, n in enumerate(ns):
        at = {r['case']: r['us_per_particle_step'] for r in rows if r['n'] == n}
        xs = [i + (j - (len(ns) - 1) / 2.) * width for i, c in enumerate(cases) if c in at]
        ax.bar(xs, [at[c] for c in cases if c in at], width, label='N = %d' % n)
    ax.set_xticks(range(len(cases)))
    ax.set_xticklabels(cases, rotation=20)
    ax.set_yscale('log')
    ax.set_ylabel('us per particle-step (1 thread, fastest chunk)')
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, 'angular.png'), dpi=100)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--n', type=int, nargs='+', default=[1000, 4000])
    ap.add_argument('--levels', type=int, nargs='+', default=[1, 2, 3], choices=range(5))
    ap.add_argument('--poly-n', type=int, nargs='*', default=[1000], help='N of the Polyhedra scenes')
    ap.add_argument('--poly-levels', type=int, nargs='*', default=[2], help='levels of the Polyhedra scenes')
    ap.add_argument('--poly-young', type=float, default=2e10, help="Polyhedra's young [Pa]: 1/kn = 2/young [N/m^3]")
    ap.add_argument('--steps', type=int, default=240, help='timed steps per scene (Polyhedra: --poly-steps a chunk)')
    ap.add_argument('--chunks', type=int, default=6, help='the timed steps come in this many chunks (rounds)')
    ap.add_argument('--poly-steps', type=int, default=1, help='timed steps per chunk of a Polyhedra scene')
    ap.add_argument('--poly-chunks', type=int, default=2, help='rounds (the first ones) that time the Polyhedra')
    ap.add_argument('--settle', type=float, default=0.1, help='simulated settling time from the lattice [s]')
    ap.add_argument('--resettle', type=float, default=0.02, help='simulated settling time of the angular swap [s]')
    ap.add_argument('--quick', action='store_true', help='N = 50, level 2 and its Polyhedra, a few short chunks')
    ap.add_argument('--out', default=os.path.join('build', 'bench'))
    a = ap.parse_args()
    if a.quick:
        a.n, a.levels, a.poly_n, a.poly_levels = [50], [2], [50], [2]
        a.steps, a.chunks, a.poly_steps, a.poly_chunks, a.settle, a.resettle = 10, 2, 2, 2, 0.01, 0.002
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    where = tempfile.mkdtemp(prefix='bench_angular_')
    try:
        built = {}
        for n in a.n:
            for case, v in build(n, a, where).items():
                built[(n, case)] = v
        print('scenes settled in %.0f s' % (time.time() - t0), flush=True)
        t1 = time.time()
        got = rounds({key: v[0] for key, v in built.items()}, a)
        print('%d rounds timed in %.0f s' % (a.chunks, time.time() - t1), flush=True)
    finally:
        shutil.rmtree(where, ignore_errors=True)
    rows = table(built, got, a)
    path = write(rows, a)
    show(rows)
    print()
    for text, met in targets(rows, max(a.n)):
        print('%s: %s' % (text, 'met' if met else 'missed'))
    plot(rows, a)
    print('in all %.0f s; wrote %s' % (time.time() - t0, path))


if __name__ == '__main__':
    main()
