"""Scale benchmark: set-up time, microseconds per particle-step and resident memory per particle of
a dense packing of N poly-ellipsoids (N = 1e4, 1e5, 1e6), next to the same N of YADE spheres of
equal volume (YADE's own collider and InteractionLoop).

Scene (both cases alike): a cubic lattice of pebbles (pack.pebbleShapes(16) at four sizes, equivalent
diameters 0.9 to 1.2 D, D = 10 mm), random orientations, sites jittered by +-0.9 % of the spacing,
the spacing 1.02 times the largest extent of any shape, in a periodic cell. The cell shrinks
(O.cell.velGrad, a log strain of -`--strain` per step, NewtonIntegrator moving the particles
affinely) until the coordination reaches `--z` (pe.avgNumInteractions; utils.avgNumInteractions for
the spheres), a few hundred steps; then the cell stops and the packing is timed over `--steps`
steps in `--chunks` chunks, each chunk's time the sum of the engines' own clocks
(O.timingEnabled); the table gives the fastest chunk (the one least disturbed by other load on a
shared machine). The engine is timed on 1 and 2 threads (pe.setThreads, the same steps' bits);
YADE's spheres on OMP_NUM_THREADS=1 and 2 (YADE fixes its OpenMP threads when it loads, so each
count is a process of its own).

Every case runs in a child process of its own, so that its memory is its own:
- ``yade_B``: resident memory of the bodies in YADE (O.bodies, and for pebbles the package's record
  of the bodies it made), per particle, from before the first body to after O.bodies.append;
- ``run_B``: what running added, per particle, from there to the end (pebbles: the engine, its
  Python handle and the per-step exchange; spheres: YADE's collider and interactions);
- ``engine_cpp_B``: pebbles only, the engine's containers as the engine counts them
  (EngineCore.memoryUse: capacity times element size), per particle; ``--detail`` prints them by
  structure.
Set-up times [s]: ``bodies_s`` (making the Body objects, pe.body / utils.sphere), ``append_s``
(O.bodies.append), ``bind_s`` (pebbles: the engine's bind to the scene), ``first_step_s`` (the first
step: broad phase made, pairs listed), ``compress_s`` (the compression, steps as ``compress_steps``).

Run: /usr/bin/python3 scripts/bench/bench_scale.py [--sizes 1e4,1e5,1e6] [--quick]
Writes build/bench/scale.csv and build/bench/scale.png; prints the table and each phase's time.
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import time

import csvout

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, '..', '..')

COLUMNS = ['case', 'n', 'threads', 'us_per_particle_step', 'contacts_per_particle', 'bodies_s', 'append_s',
           'bind_s', 'first_step_s', 'compress_s', 'compress_steps', 'setup_s', 'yade_B', 'run_B', 'engine_cpp_B',
           'peak_rss_MB']

D = 0.01  # mean equivalent diameter [m]
SIZES = (0.9, 1.0, 1.1, 1.2)  # equivalent diameters, in D


def rss():
    """This process's resident memory [bytes] (VmRSS), and its peak (VmHWM)."""
    got = {}
    with open('/proc/self/status') as f:
        for line in f:
            if line.startswith(('VmRSS', 'VmHWM')):
                got[line.split(':')[0]] = int(line.split()[1]) * 1024
    return got['VmRSS'], got['VmHWM']


def lattice(n, seed=1):
    """(shapes, [(shape index, position, orientation)] per particle, cell side [m]): the scene's
    pebbles on a cubic lattice, the same for both cases (a sphere takes its pebble's volume)."""
    import polyellipsoid as pe
    from polyellipsoid import pack
    from yade.minieigenHP import Vector3, Quaternion
    shapes = [pack.scaledShape(s, k * D) for k in SIZES for s in pack.pebbleShapes(16, seed=seed)]
    ext = max(max(a[0] + a[1], a[2] + a[3], a[4] + a[5]) for a in (s.semiAxes for s in shapes))
    pitch = 1.02 * ext
    side = int(math.ceil(n ** (1 / 3.) - 1e-9))
    rng = random.Random(seed)
    jitter = 0.009 * pitch
    sites = []
    for k in range(n):
        i, j, l = k % side, (k // side) % side, k // (side * side)
        pos = Vector3(pitch * (i + 0.5) + rng.uniform(-jitter, jitter), pitch * (j + 0.5) + rng.uniform(-jitter, jitter),
                      pitch * (l + 0.5) + rng.uniform(-jitter, jitter))
        q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 2 * math.pi))
        sites.append((rng.randrange(len(shapes)), pos, q))
    assert isinstance(shapes[0], pe.PolyEllipsoid)
    return shapes, sites, side * pitch


def child(case, n, a):
    """One case in this process: builds, binds, compresses and times; prints its row as JSON."""
    sys.path.insert(0, os.path.join(ROOT, 'py'))
    import polyellipsoid as pe
    from yade import wrapper as W, utils
    from yade.minieigenHP import Matrix3
    O = W.Omega()
    row = dict(case=case, n=n)
    shapes, sites, side = lattice(n)
    r0, _ = rss()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.5, density=2600))
    t = time.time()
    if case == 'polyellipsoids':
        made = [pe.body(shapes[k], mat, pos=p, ori=q) for k, p, q in sites]
    else:
        made = [utils.sphere(p, shapes[k].equivalentRadius, material=mat) for k, p, q in sites]
    row['bodies_s'] = time.time() - t
    del sites
    t = time.time()
    O.bodies.append(made)
    row['append_s'] = time.time() - t
    del made
    O.periodic = True
    O.cell.setBox(side, side, side)
    r1, _ = rss()
    row['yade_B'] = (r1 - r0) / n
    if case == 'polyellipsoids':
        O.engines = [W.ForceResetter(), pe.Engine(threads=2), W.NewtonIntegrator(damping=0.4)]
        O.dt = 0.5 * pe.criticalTimeStep()
        t = time.time()
        pe.engine.handle()
        row['bind_s'] = time.time() - t
        coordination = pe.avgNumInteractions
    else:
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
                     W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [W.Ip2_FrictMat_FrictMat_FrictPhys()],
                                       [W.Law2_ScGeom_FrictPhys_CundallStrack()]),
                     W.NewtonIntegrator(damping=0.4)]
        O.dt = 0.5 * utils.PWaveTimeStep()
        row['bind_s'] = 0.

        def coordination():
            return utils.avgNumInteractions()
    t = time.time()
    O.step()
    row['first_step_s'] = time.time() - t
    print('  %s N=%d: bodies %.1f s, append %.1f s, bind %.1f s, first step %.1f s' % (
        case, n, row['bodies_s'], row['append_s'], row['bind_s'], row['first_step_s']), file=sys.stderr, flush=True)
    # Compression: a log strain of -a.strain per step on every axis until the coordination is reached.
    t = time.time()
    O.cell.velGrad = Matrix3(-a.strain / O.dt, 0, 0, 0, -a.strain / O.dt, 0, 0, 0, -a.strain / O.dt)
    steps = 0
    while steps < a.max_compress and coordination() < a.z:
        O.run(a.check_every, True)
        steps += a.check_every
    O.cell.velGrad = Matrix3(0, 0, 0, 0, 0, 0, 0, 0, 0)
    O.run(2, True)
    row['compress_s'] = time.time() - t
    row['compress_steps'] = steps + 2
    row['setup_s'] = row['bodies_s'] + row['append_s'] + row['bind_s'] + row['first_step_s']
    print('  %s N=%d: compressed in %d steps, %.1f s, coordination %.2f' % (
        case, n, steps + 2, row['compress_s'], coordination()), file=sys.stderr, flush=True)

    def timed(steps, chunks):
        per = max(1, steps // chunks)
        best = math.inf
        O.timingEnabled = True
        for _ in range(chunks):
            e0 = sum(e.execTime for e in O.engines)
            O.run(per, True)
            best = min(best, 1e-9 * (sum(e.execTime for e in O.engines) - e0) / (per * n))
        O.timingEnabled = False
        return 1e6 * best
    rows = []
    if case == 'polyellipsoids':
        for threads in (1, 2):
            pe.setThreads(threads)
            O.run(2, True)  # the workers made and warm outside the timing
            rows.append(dict(row, threads=threads, us_per_particle_step=timed(a.steps, a.chunks)))
        assert pe.counters()['nonConverged'] == 0
        z = pe.avgNumInteractions()
        use = pe.engine.handle().core.memoryUse()
        cpp = sum(use.values())
        if a.detail:
            for k, v in sorted(use.items()):
                print('    %-40s %8.1f B/particle' % (k, v / n), file=sys.stderr)
    else:
        threads = int(os.environ.get('OMP_NUM_THREADS', '1'))
        rows.append(dict(row, threads=threads, us_per_particle_step=timed(a.steps, a.chunks)))
        z = utils.avgNumInteractions()
        cpp = None
    r2, peak = rss()
    for r in rows:
        r.update(contacts_per_particle=z, run_B=(r2 - r1) / n, peak_rss_MB=peak / 2**20,
                 engine_cpp_B=cpp / n if cpp is not None else '')
    print(json.dumps(rows), flush=True)


def run(case, n, threads, a):
    """The rows of one case, from a child process (OMP_NUM_THREADS=threads)."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    argv = [sys.executable, os.path.abspath(__file__), '--child', case, '--n', str(n), '--strain', repr(a.strain),
            '--z', repr(a.z), '--steps', str(a.steps), '--chunks', str(a.chunks), '--max-compress', str(a.max_compress),
            '--check-every', str(a.check_every)] + (['--detail'] if a.detail else [])
    t = time.time()
    p = subprocess.run(argv, env=env, stdout=subprocess.PIPE, universal_newlines=True)
    if p.returncode != 0:
        raise RuntimeError('%s N=%d failed (exit %d)' % (case, n, p.returncode))
    rows = json.loads(p.stdout.strip().splitlines()[-1])
    print('%s N=%d (OMP_NUM_THREADS=%d): %.0f s in all' % (case, n, threads, time.time() - t), flush=True)
    return rows


def sizes(text):
    try:
        got = [int(float(x)) for x in text.split(',') if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError('--sizes = %r must be numbers separated by commas, e.g. 1e4,1e5' % text)
    if not got or any(x < 8 for x in got):
        raise argparse.ArgumentTypeError('--sizes = %r: each size must be >= 8' % text)
    return got


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--sizes', type=sizes, default=[10000, 100000, 1000000], help='particle counts (default 1e4,1e5,1e6)')
    ap.add_argument('--quick', action='store_true', help='N = 1e4 only, a short compression and a few timed steps')
    ap.add_argument('--steps', type=int, default=100, help='timed steps per thread count')
    ap.add_argument('--chunks', type=int, default=4, help='the timed steps come in this many chunks')
    ap.add_argument('--strain', type=float, default=1.5e-3, help='log strain of the cell per compression step [-]')
    ap.add_argument('--z', type=float, default=4.0, help='coordination at which the compression stops [-]')
    ap.add_argument('--max-compress', type=int, default=1500, help='compression steps at most')
    ap.add_argument('--check-every', type=int, default=25, help='compression steps between coordination checks')
    ap.add_argument('--detail', action='store_true', help="print the engine's memory by structure")
    ap.add_argument('--out', default=os.path.join('build', 'bench'))
    ap.add_argument('--child', choices=('polyellipsoids', 'spheres'), help=argparse.SUPPRESS)
    ap.add_argument('--n', type=int, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        child(a.child, a.n, a)
        return
    if a.quick:
        a.sizes, a.steps, a.chunks, a.max_compress, a.check_every, a.strain = [10000], 6, 2, 150, 25, 3e-3
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    rows = []
    for n in a.sizes:
        rows += run('polyellipsoids', n, 1, a)
        for threads in (1, 2):
            rows += run('spheres', n, threads, a)
    path = os.path.join(a.out, 'scale.csv')
    csvout.writeRows(path, COLUMNS, rows)
    print('%-15s %8s %3s %9s %6s %8s %8s %7s %7s %8s %6s %8s %8s %8s %8s %8s' % (
        'case', 'n', 'thr', 'us/p-step', 'Z', 'bodies_s', 'append_s', 'bind_s', 'step1_s', 'compr_s', 'csteps',
        'setup_s', 'yade_B', 'run_B', 'eng_cpp_B', 'peak_MB'))
    for r in rows:
        print('%-15s %8d %3d %9.3f %6.2f %8.1f %8.2f %7.2f %7.2f %8.1f %6d %8.1f %8.0f %8.0f %8s %8.0f' % (
            r['case'], r['n'], r['threads'], r['us_per_particle_step'], r['contacts_per_particle'], r['bodies_s'],
            r['append_s'], r['bind_s'], r['first_step_s'], r['compress_s'], r['compress_steps'], r['setup_s'],
            r['yade_B'], r['run_B'], '%.0f' % r['engine_cpp_B'] if r['engine_cpp_B'] != '' else '-', r['peak_rss_MB']))
    pe1 = {r['n']: r for r in rows if r['case'] == 'polyellipsoids' and r['threads'] == 1}
    if len(pe1) > 1:
        lo, hi = min(pe1), max(pe1)
        print('cost per particle-step at N=%d vs N=%d (engine, 1 thread): %+.0f%%' % (
            hi, lo, 100 * (pe1[hi]['us_per_particle_step'] / pe1[lo]['us_per_particle_step'] - 1)))
    print('in all %.0f s; wrote %s' % (time.time() - t0, path))
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
        for case, th in (('spheres', 1), ('spheres', 2), ('polyellipsoids', 1), ('polyellipsoids', 2)):
            rs = [r for r in rows if r['case'] == case and r['threads'] == th]
            ax.plot([r['n'] for r in rs], [r['us_per_particle_step'] for r in rs], 'o-', label='%s, %d thread(s)' % (case, th))
        for case, key, label in (('spheres', 'yade_B', 'YADE spheres: bodies'), ('spheres', 'run_B', 'YADE spheres: running'),
                                 ('polyellipsoids', 'yade_B', 'pebbles: YADE bodies'),
                                 ('polyellipsoids', 'run_B', 'pebbles: engine (RSS)'),
                                 ('polyellipsoids', 'engine_cpp_B', 'pebbles: engine (containers)')):
            rs = [r for r in rows if r['case'] == case and r['threads'] == 1]
            bx.plot([r['n'] for r in rs], [r[key] for r in rs], 'o-', label=label)
        bx.axhline(1000, color='grey', ls=':', label='1 kB target')
        for x, yl in ((ax, 'us per particle-step'), (bx, 'bytes per particle')):
            x.set_xscale('log')
            x.set_xlabel('particles')
            x.set_ylabel(yl)
            x.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, 'scale.png'), dpi=100)
    except ImportError:
        pass


if __name__ == '__main__':
    main()
