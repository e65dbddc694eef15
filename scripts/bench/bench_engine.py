"""Engine benchmark: microseconds per particle-step of a dense poly-ellipsoid deposition in a box,
next to the same scene made of YADE spheres of equal volume (YADE's own collider and
InteractionLoop), timed in the same run.

Each scene falls from a jittered lattice and settles for 0.16 s of simulated time (unbalanced force
~1e-3, 5.4 contacts per pebble, 4.8 per sphere) and is saved; then all scenes are timed over 480
steps in 12 rounds: each round runs one 40-step chunk of every scene (N = 1000, 4000, 16000, spheres
and pebbles), from where its last chunk left it, the order reversed from round to round. The
engine's chunk runs twice from the same saved state, on 1 and on 2 threads (the same steps, as any
thread count gives the same bits). A step's time is the sum of its engines' times
(O.timingEnabled), for both scenes.

Two statistics, as the machine is shared and its host's busy spells last seconds:
- the table: each timing column's fastest chunk (the one least disturbed by other load);
- round by round: ratios of chunks of the same round (timed within seconds of each other, so under
  the same conditions), and their median: 2 threads against 1 (the very same steps), pebbles
  against spheres, N = 16000 against N = 1000.
(A restored engine rebuilds its pair list at its first step, which is not timed, so a 40-step
chunk has fewer broad-phase rebuilds than 40 steps of a continuous run, which rebuilds about once
in 35 steps here, together ~5 % of its compiled work on one thread.)

Then the engine at N = 4000 is timed again in 6 rounds while another process keeps one core busy
(case polyellipsoids-loaded): its workers must give way, not make a step slower than one thread.

Run: make bench-engine   (or /usr/bin/python3 scripts/bench/bench_engine.py [--n 1000 4000 16000])
Writes build/bench/engine.csv and build/bench/engine.png; prints the table.
"""
import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'py'))
sys.path.insert(1, HERE)
import polyellipsoid as pe  # noqa: E402
import csvout  # noqa: E402
import deposition  # noqa: E402
from yade import wrapper as W, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402,F401  (warm_angles.py takes it from here)

O = W.Omega()


def scene(n, spheres, seed=1):
    """A column of particles on deposition.lattice's sites (a loose, jittered lattice) falling into a
    box: poly-ellipsoids, or YADE spheres of equal volume at the same sites."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=5e6, poisson=0.3, frictionAngle=0.5, density=2600))
    shapes, sites, box = deposition.lattice(n, seed)
    for k, pos, q in sites:
        if spheres:
            O.bodies.append(utils.sphere(pos, shapes[k].equivalentRadius, material=mat))
        else:
            O.bodies.append(pe.body(shapes[k], mat, pos=pos, ori=q))
    O.bodies.append(deposition.boxWalls(box, mat))
    if spheres:
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()]),
                     W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()],
                                       [W.Ip2_FrictMat_FrictMat_FrictPhys()],
                                       [W.Law2_ScGeom_FrictPhys_CundallStrack()]),
                     W.NewtonIntegrator(damping=0.4, gravity=deposition.GRAVITY)]
        O.dt = 0.5 * utils.PWaveTimeStep()
    else:
        O.engines = [W.ForceResetter(), pe.Engine(threads=1),
                     W.NewtonIntegrator(damping=0.4, gravity=deposition.GRAVITY)]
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
    row.update(contacts_per_particle=2. * contactsNow(spheres) / n, unbalanced=unbalanced(spheres))
    return row


def fastest(spheres, threads, chunks):
    """The row of a scene's chunks on `threads` threads: each timing column's least value over the
    chunks (the one least disturbed by whatever else ran on the machine), counts summed, and the
    packing's state after the last chunk."""
    row = dict(chunks[-1])
    for k in ('us_per_particle_step', 'bridge_us', 'compute_us'):
        if k in row:
            row[k] = min(c[k] for c in chunks)
    if 'rebuilds' in row:
        row['rebuilds'] = sum(c['rebuilds'] for c in chunks)
    row.update(case='spheres' if spheres else 'polyellipsoids', threads=threads)
    return row


def settled(n, spheres, settle, path):
    """Builds a scene, settles it for `settle` simulated seconds (dense, unbalanced force ~1e-3) and
    saves it to `path` (the engine's state with it)."""
    scene(n, spheres)
    O.run(max(1, int(settle / O.dt)), True)
    if spheres:
        O.save(path)
    else:
        pe.save(path)


def sphereChunk(n, path, steps):
    """One chunk of the sphere scene saved at `path`, which then holds the state after it."""
    pe.engine._engines.clear()
    O.load(path)
    O.run(2, True)  # the collider's first sort after loading, outside the timing
    row = timed(n, True, steps)
    O.save(path)
    return row


def engineChunk(n, path, steps, order):
    """One chunk of the engine's scene saved at `path`, run from that state on each thread count of
    `order` in turn; `path` then holds the state after it. Any thread count gives the same bits, so
    all do the same work, broad-phase rebuilds included. Returns {threads: row}."""
    got = {}
    for threads in order:
        # Forget the live engine, so that every run restores it from the checkpoint and does the
        # same work (the same broad-phase rebuilds): a scene loaded at the step the live engine is
        # at would otherwise go on with it.
        pe.engine._engines.clear()
        O.load(path)
        pe.setThreads(threads)
        O.run(2, True)  # the workers made and warm outside the timing
        got[threads] = timed(n, False, steps)
    pe.save(path)
    return got


def busyCompetitor():
    """Another process that keeps one core busy (a loaded machine), until it is killed."""
    import subprocess
    return subprocess.Popen([sys.executable, '-c', 'while True: pass'])


def rounds(scenes, steps, chunks, loaded=False):
    """Times every scene of `scenes` ({(n, spheres): checkpoint path}) in `chunks` rounds of one
    chunk each (steps/chunks steps; the engine's on 1 and 2 threads), the scenes' order reversed
    from one round to the next: a busy spell of the machine (seconds long) then slows one round of
    every scene, not all of one scene, and the ratios of chunks of the same round compare work
    done under the same conditions. loaded: while another process keeps one core busy.
    Returns {(n, spheres): {threads: [row per round]}}."""
    per = max(1, steps // chunks)
    got = {key: {1: []} if key[1] else {1: [], 2: []} for key in scenes}
    keys = sorted(scenes)
    other = busyCompetitor() if loaded else None
    try:
        for k in range(chunks):
            for n, spheres in (keys if k % 2 == 0 else keys[::-1]):
                path = scenes[(n, spheres)]
                if spheres:
                    got[(n, spheres)][1].append(sphereChunk(n, path, per))
                else:
                    for threads, row in engineChunk(n, path, per, (1, 2) if k % 2 == 0 else (2, 1)).items():
                        got[(n, spheres)][threads].append(row)
    finally:
        if other:
            other.kill()
            other.wait()
    return got


def median(xs):
    xs = sorted(xs)
    return 0.5 * (xs[(len(xs) - 1) // 2] + xs[len(xs) // 2])


def ratios(a, b, key):
    """Round by round, a's `key` over b's."""
    return [x[key] / y[key] for x, y in zip(a, b)]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--n', type=int, nargs='+', default=[1000, 4000, 16000])
    ap.add_argument('--steps', type=int, default=480, help='timed steps per scene and thread count')
    ap.add_argument('--chunks', type=int, default=12, help='the timed steps come in this many chunks (rounds)')
    ap.add_argument('--settle', type=float, default=0.16, help='simulated settling time [s]')
    ap.add_argument('--loaded-n', type=int, default=4000,
                    help='also time the engine at this N beside a process that keeps one core busy (0: skip)')
    ap.add_argument('--out', default='build/bench')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    import shutil
    import tempfile
    where = tempfile.mkdtemp(prefix='bench_engine_')
    try:
        scenes = {}
        for n in a.n:
            t0 = time.time()
            for spheres in (True, False):
                scenes[(n, spheres)] = os.path.join(where, '%d-%s.yade.gz' % (n, 'spheres' if spheres else 'pe'))
                settled(n, spheres, a.settle, scenes[(n, spheres)])
            print('N=%d settled in %.0f s' % (n, time.time() - t0), flush=True)
        t0 = time.time()
        got = rounds(scenes, a.steps, a.chunks)
        print('%d rounds timed in %.0f s' % (a.chunks, time.time() - t0), flush=True)
        loadedGot = None
        if a.loaded_n and (a.loaded_n, False) in scenes:
            loadedGot = rounds({(a.loaded_n, False): scenes[(a.loaded_n, False)]}, a.steps, max(1, a.chunks // 2),
                               loaded=True)[(a.loaded_n, False)]
    finally:
        shutil.rmtree(where, ignore_errors=True)
    rows = []
    for n in a.n:
        ref = fastest(True, 1, got[(n, True)][1])
        ref['ratio_to_spheres'] = 1.0
        rows.append(ref)
        for threads in (1, 2):
            r = fastest(False, threads, got[(n, False)][threads])
            r['ratio_to_spheres'] = r['us_per_particle_step'] / ref['us_per_particle_step']
            rows.append(r)
    if loadedGot:
        ref = [r for r in rows if r['case'] == 'spheres' and r['n'] == a.loaded_n][0]
        for threads in (1, 2):
            r = fastest(False, threads, loadedGot[threads])
            r['case'] = 'polyellipsoids-loaded'
            r['ratio_to_spheres'] = r['us_per_particle_step'] / ref['us_per_particle_step']
            rows.append(r)
    cols = ['case', 'n', 'threads', 'us_per_particle_step', 'contacts_per_particle', 'ratio_to_spheres',
            'bridge_us', 'compute_us', 'unbalanced', 'rebuilds']
    path = os.path.join(a.out, 'engine.csv')
    csvout.writeRows(path, cols, rows)
    print('%-22s %6s %7s %10s %9s %8s %9s %10s %10s %8s' % tuple(c[:10] for c in cols))
    for r in rows:
        print('%-22s %6d %7d %10.3f %9.2f %8.2f %9s %10s %10.1e %8s' % (
            r['case'], r['n'], r['threads'], r['us_per_particle_step'], r['contacts_per_particle'],
            r['ratio_to_spheres'], '%.3f' % r['bridge_us'] if 'bridge_us' in r else '-',
            '%.3f' % r['compute_us'] if 'compute_us' in r else '-', r['unbalanced'], r.get('rebuilds', '-')))
    # Same-round ratios (the rounds above): each compares chunks timed within seconds of each other.
    print('\nRound by round (%d rounds; chunk by chunk on the same steps for the thread counts):' % a.chunks)
    lo, hi = min(a.n), max(a.n)
    for n in a.n:
        pe1, pe2, sph = got[(n, False)][1], got[(n, False)][2], got[(n, True)][1]
        sp = ratios(pe1, pe2, 'compute_us')
        rs = ratios(pe1, sph, 'us_per_particle_step')
        print('N=%d: compiled work 2 threads vs 1: median %.2fx (%s); ratio to spheres (1 thread): median %.2f; '
              'exchange with YADE (1 thread): median %.3f us' % (
                  n, median(sp), ' '.join('%.2f' % x for x in sp), median(rs), median(c['bridge_us'] for c in pe1)))
    if loadedGot:
        sp = ratios(loadedGot[1], loadedGot[2], 'compute_us')
        print('N=%d, one core taken by another process: 2 threads vs 1: median %.2fx (%s)' % (
            a.loaded_n, median(sp), ' '.join('%.2f' % x for x in sp)))
    if hi != lo:
        sc = ratios(got[(hi, False)][1], got[(lo, False)][1], 'us_per_particle_step')
        one = {r['n']: r['us_per_particle_step'] for r in rows if r['case'] == 'polyellipsoids' and r['threads'] == 1}
        print('cost per particle-step at N=%d vs N=%d (1 thread): %+.0f%% (fastest chunks), median of same-round '
              'ratios %+.0f%%' % (hi, lo, 100 * (one[hi] / one[lo] - 1), 100 * (median(sc) - 1)))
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
