"""Engine benchmark: microseconds per particle-step of a dense poly-ellipsoid deposition in a box,
next to the same scene made of YADE spheres of equal volume (YADE's own collider and
InteractionLoop), timed in the same run.

Each scene falls from a jittered lattice and settles for 0.16 s of simulated time (unbalanced force
~1e-3, 5.4 contacts per pebble, 4.8 per sphere), then is timed over 480 steps in 12 chunks of 40;
each of the engine's chunks runs twice from the same saved state, on 1 and on 2 threads (the same
steps, as any thread count gives the same bits). Each timing is the fastest chunk's: on a shared
machine the slower ones measure the other load, not this code. The 2-thread speed-up is also given
chunk by chunk, on the same steps. A step's time is the sum of its engines' times (O.timingEnabled),
for both scenes. (A restored engine rebuilds its pair list at its first step, which is not timed, so
a 40-step chunk has fewer broad-phase rebuilds than 40 steps of a continuous run, which rebuilds
about once in 35 steps here, together ~5 % of its compiled work on one thread. Shorter chunks would
leave them out.)

Then the engine at N = 4000 is timed again the same way while another process keeps one core busy
(case polyellipsoids-loaded): its workers must give way, not make a step slower than one thread.

Run: make bench-engine   (or /usr/bin/python3 scripts/bench/bench_engine.py [--n 1000 4000 16000])
Writes build/bench/engine.csv and build/bench/engine.png; prints the table.
"""
import argparse
import csv
import math
import os
import random
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'py'))
import polyellipsoid as pe  # noqa: E402
from yade import wrapper as W, utils  # noqa: E402
from yade.minieigenHP import Vector3, Quaternion  # noqa: E402

O = W.Omega()
BASE = (1.0, 0.7, 0.6, 0.5, 0.5, 0.35)
SCALE = 0.005


def scene(n, spheres, seed=1):
    """A column of particles on a loose lattice (spacing 1.02 of the longest extent), falling
    into a box. Each lattice site is shifted sideways at random (the same shifts for both scenes):
    spheres on an exact lattice would fall in straight columns and settle as chains with two
    contacts each, no packing at all."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.5, density=2600))
    rng = random.Random(seed)
    shapes = [pe.PolyEllipsoid(tuple(SCALE * a * rng.uniform(0.85, 1.15) for a in BASE)) for _ in range(16)]
    pitch = 2.04 * SCALE
    side = max(2, int(round((n / 4.) ** (1 / 3.))))   # a column four times as tall as wide
    nz = int(math.ceil(n / float(side * side)))
    jitter = 0.04 * pitch
    k = 0
    for l in range(nz):
        for j in range(side):
            for i in range(side):
                if k == n:
                    break
                s = shapes[k % len(shapes)]
                pos = Vector3(pitch * (i + 0.5) + rng.uniform(-jitter, jitter),
                              pitch * (j + 0.5) + rng.uniform(-jitter, jitter), pitch * (l + 0.5))
                q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
                if spheres:
                    O.bodies.append(utils.sphere(pos, s.equivalentRadius, material=mat))
                else:
                    O.bodies.append(pe.body(s, mat, pos=pos, ori=q))
                k += 1
    O.bodies.append(utils.aabbWalls([Vector3(0, 0, 0), Vector3(pitch * side, pitch * side, pitch * (nz + 2))],
                                    thickness=pitch, material=mat))
    # Strong gravity packs the column within the settling time; the timing does not depend on it.
    g = (0, 0, -200.)
    if spheres:
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()]),
                     W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()],
                                       [W.Ip2_FrictMat_FrictMat_FrictPhys()], [W.Law2_ScGeom_FrictPhys_CundallStrack()]),
                     W.NewtonIntegrator(damping=0.4, gravity=g)]
        O.dt = 0.5 * utils.PWaveTimeStep()
    else:
        O.engines = [W.ForceResetter(), pe.Engine(threads=1), W.NewtonIntegrator(damping=0.4, gravity=g)]
        O.dt = 0.5 * pe.criticalTimeStep()


def contactsNow(spheres):
    if spheres:
        return sum(1 for i in O.interactions if i.isReal)
    return pe.counters()['contacts']


def unbalanced(spheres):
    return utils.unbalancedForce() if spheres else pe.unbalancedForce()


def timed(n, spheres, steps):
    """One chunk of `steps` steps: its row (us per particle-step, and for the engine its split)."""
    c0 = None if spheres else pe.counters()
    # The engines' own clocks (O.timingEnabled), not the wall time around O.run: O.run(n, True)
    # returns only at the next of its 20 ms polls, which made short chunks up to 20 ms too long.
    O.timingEnabled = True
    e0 = sum(e.execTime for e in O.engines)
    O.run(steps, True)
    wall = 1e-9 * (sum(e.execTime for e in O.engines) - e0)
    row = dict(n=n, us_per_particle_step=1e6 * wall / (steps * n))
    if not spheres:
        c1 = pe.counters()
        row['bridge_us'] = 1e6 * (c1['bridgeSeconds'] - c0['bridgeSeconds']) / (steps * n)
        row['compute_us'] = 1e6 * (c1['computeSeconds'] - c0['computeSeconds']) / (steps * n)
        row['rebuilds'] = c1['broadPhaseRebuilds'] - c0['broadPhaseRebuilds']
        assert c1['nonConverged'] == 0
    return row


def fastest(n, spheres, threads, chunks):
    """The row of a scene's chunks on `threads` threads: each timing column's least value over the
    chunks (the one least disturbed by whatever else ran on the machine), counts summed, and the
    packing's state now."""
    row = dict(chunks[0])
    for k in ('us_per_particle_step', 'bridge_us', 'compute_us'):
        if k in row:
            row[k] = min(c[k] for c in chunks)
    if 'rebuilds' in row:
        row['rebuilds'] = sum(c['rebuilds'] for c in chunks)
    row.update(case='spheres' if spheres else 'polyellipsoids', threads=threads,
               contacts_per_particle=2. * contactsNow(spheres) / n, unbalanced=unbalanced(spheres))
    return row


def pairedChunks(n, steps, chunks):
    """The engine's chunks on 1 and on 2 threads over the very same steps: before each chunk the
    scene is saved (pe.save), then the chunk runs from that state on each thread count in turn
    (the order alternating from chunk to chunk). Any thread count gives the same bits, so both do
    the same work, broad-phase rebuilds included. Returns {threads: [row per chunk]}."""
    import shutil
    import tempfile
    per = max(1, steps // chunks)
    got = {1: [], 2: []}
    where = tempfile.mkdtemp(prefix='bench_engine_')
    try:
        path = os.path.join(where, 'chunk.yade.gz')
        for k in range(chunks):
            pe.save(path)
            for threads in ((1, 2) if k % 2 == 0 else (2, 1)):
                # Forget the live engine, so that both runs restore it from the checkpoint and do
                # the same work (the same broad-phase rebuilds): a scene loaded at the step the live
                # engine is at would otherwise go on with it.
                pe.engine._engines.clear()
                O.load(path)
                pe.setThreads(threads)
                O.run(2, True)  # the workers made and warm outside the timing
                got[threads].append(timed(n, False, per))
    finally:
        shutil.rmtree(where, ignore_errors=True)
    return got


def speedups(got):
    """Per chunk, the compiled work's time on 1 thread over that on 2 (the same steps)."""
    return [a['compute_us'] / b['compute_us'] for a, b in zip(got[1], got[2])]


def busyCompetitor():
    """Another process that keeps one core busy (a loaded machine), until it is killed."""
    import subprocess
    return subprocess.Popen([sys.executable, '-c', 'while True: pass'])


def measure(n, spheres, settle, steps, chunks=4, loaded=False):
    """Rows of one scene: settled for `settle` simulated seconds (dense, unbalanced force ~1e-3),
    then timed in `chunks` chunks of steps/chunks steps (for the engine: pairedChunks). loaded (the
    engine only): while another process keeps one core busy, under case polyellipsoids-loaded; the
    engine's workers must then give way, not make the step slower than on one thread."""
    scene(n, spheres)
    O.run(max(1, int(settle / O.dt)), True)
    if spheres:
        per = max(1, steps // chunks)
        return [fastest(n, True, 1, [timed(n, True, per) for _ in range(chunks)])]
    other = busyCompetitor() if loaded else None
    try:
        got = pairedChunks(n, steps, chunks)
    finally:
        if other:
            other.kill()
            other.wait()
    rows = [fastest(n, False, threads, got[threads]) for threads in (1, 2)]
    rows[1]['speedups'] = speedups(got)
    if loaded:
        for r in rows:
            r['case'] = 'polyellipsoids-loaded'
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--n', type=int, nargs='+', default=[1000, 4000, 16000])
    ap.add_argument('--steps', type=int, default=480, help='timed steps per scene and thread count')
    ap.add_argument('--chunks', type=int, default=12, help='the timed steps come in this many chunks')
    ap.add_argument('--settle', type=float, default=0.16, help='simulated settling time [s]')
    ap.add_argument('--loaded-n', type=int, default=4000,
                    help='also time the engine at this N beside a process that keeps one core busy (0: skip)')
    ap.add_argument('--out', default='build/bench')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for n in a.n:
        t0 = time.time()
        ref = measure(n, True, a.settle, a.steps, a.chunks)[0]
        ref['ratio_to_spheres'] = 1.0
        rows.append(ref)
        for r in measure(n, False, a.settle, a.steps, a.chunks):
            r['ratio_to_spheres'] = r['us_per_particle_step'] / ref['us_per_particle_step']
            rows.append(r)
        print('N=%d measured in %.0f s' % (n, time.time() - t0), flush=True)
    if a.loaded_n:
        ref = [r for r in rows if r['case'] == 'spheres' and r['n'] == a.loaded_n]
        for r in measure(a.loaded_n, False, a.settle, a.steps, a.chunks, loaded=True):
            r['ratio_to_spheres'] = r['us_per_particle_step'] / ref[0]['us_per_particle_step'] if ref else float('nan')
            rows.append(r)
    cols = ['case', 'n', 'threads', 'us_per_particle_step', 'contacts_per_particle', 'ratio_to_spheres',
            'bridge_us', 'compute_us', 'unbalanced', 'rebuilds']
    path = os.path.join(a.out, 'engine.csv')
    with open(path + '.tmp', 'w', newline='') as f:
        w = csv.DictWriter(f, cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, '') for k in cols})
    os.replace(path + '.tmp', path)
    print('%-22s %6s %7s %10s %9s %8s %9s %10s %10s %8s' % tuple(c[:10] for c in cols))
    for r in rows:
        print('%-22s %6d %7d %10.3f %9.2f %8.2f %9s %10s %10.1e %8s' % (
            r['case'], r['n'], r['threads'], r['us_per_particle_step'], r['contacts_per_particle'],
            r['ratio_to_spheres'], '%.3f' % r['bridge_us'] if 'bridge_us' in r else '-',
            '%.3f' % r['compute_us'] if 'compute_us' in r else '-', r['unbalanced'], r.get('rebuilds', '-')))
    for case in ('polyellipsoids', 'polyellipsoids-loaded'):
        pes = [r for r in rows if r['case'] == case]
        for n in sorted(set(r['n'] for r in pes)):
            one = [r for r in pes if r['n'] == n and r['threads'] == 1][0]
            two = [r for r in pes if r['n'] == n and r['threads'] == 2][0]
            sp = sorted(two['speedups'])
            print('%s N=%d: compiled work 2 threads vs 1: %.2fx faster (fastest chunks); on the same steps, '
                  'chunk by chunk: %s, median %.2fx%s' % (
                      case, n, one['compute_us'] / two['compute_us'], ' '.join('%.2f' % x for x in two['speedups']),
                      0.5 * (sp[(len(sp) - 1) // 2] + sp[len(sp) // 2]),
                      ' (one core taken by another process)' if case.endswith('loaded') else ''))
    pes = [r for r in rows if r['case'] == 'polyellipsoids']
    one = {r['n']: r['us_per_particle_step'] for r in pes if r['threads'] == 1}
    print('cost per particle-step at N=%d vs N=%d (1 thread): %+.0f%%' % (max(a.n), min(a.n), 100 * (one[max(a.n)] / one[min(a.n)] - 1)))
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        for case, th in (('spheres', 1), ('polyellipsoids', 1), ('polyellipsoids', 2)):
            rs = [r for r in rows if r['case'] == case and r['threads'] == th]
            ax.plot([r['n'] for r in rs], [r['us_per_particle_step'] for r in rs], 'o-', label='%s, %d thread(s)' % (case, th))
        ax.set_xscale('log')
        ax.set_xlabel('particles')
        ax.set_ylabel('us per particle-step')
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, 'engine.png'), dpi=100)
    except ImportError:
        pass
    print('wrote %s' % path)


if __name__ == '__main__':
    main()
