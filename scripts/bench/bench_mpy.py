"""yade.mpy strong scaling of a poly-ellipsoid scene: the same N pebbles on one process (no mpy), and
split over 1, 2 and 4 workers (mpiexec -np workers+1: rank 0, mpy's master, holds the walls).

Scene: scripts/mpi/deposition.py's box of pebbles (random semi-axes 0.5-0.9 mm, a lattice of pitch
`--spacing`, 1.7 mm by default so that many touch from the start), subdomains as slabs along x.
Each case runs in processes of its own: `--warm` steps (the split, the broad phase, the first
collisions), then `--steps` timed steps (mp.mpirun, O.run for the serial case).

Per case and rank it records: the wall time per step (the slowest rank's is the run's), the engine's
own time per step (pe.counters(reduce=False)['stepSeconds']), the bodies it owns and holds (own +
mirrors), pairs followed, pairs and contacts shared with another worker (computed on both: the
redundant work), mpy's collisions in the timed steps, and what it sends per step: the states of its
bodies that other workers mirror (13 doubles each, mpy's sendRecvStates, counted from
O.subD.intersections) and the forces on the master's bodies (the pickled list isendRecvForces sends,
measured with pickle). From the per-rank numbers a model gives the cost of a step at 64 workers in
4 x 4 x 4 blocks (printed with its assumptions): t = a n_own + b n_mirror + r (n_own + n_mirror) +
messages (latency + bytes / bandwidth) + two collectives, a the serial engine's time per particle, b
its per-body phases (state read, pose, box, broad phase: what a mirror costs), r the rest of a step
per body held (NewtonIntegrator, the collider's check, mpy's Python and waits, measured on one
worker), the mirrors from the slabs' measured layer scaled to a block's faces.

Run: /usr/bin/python3 scripts/bench/bench_mpy.py [--n 100000] [--workers 1,2,4] [--steps 20]
(`make bench-mpy`). Writes build/bench/mpy.csv (one row per case and rank) and mpy.json; prints the
table. `--model build/bench/mpy.json` prints an earlier run's table and model again. On a 2-core machine 2 and 4 workers are oversubscribed: their wall times measure the machine,
not the method; the work and message columns do not depend on it.
"""
import argparse
import csv
import json
import os
import pickle
import subprocess
import sys
import time

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
PYTHON = '/usr/bin/python3'


def rankMain(args):
    """One process of a case (under mpiexec or alone): builds, warms, times, writes its numbers."""
    sys.path.insert(0, os.path.join(TOP, 'scripts', 'mpi'))
    import deposition
    import polyellipsoid as pe
    from polyellipsoid import distributed
    from yade import wrapper
    O = wrapper.Omega()
    ranks = int(os.environ.get('OMPI_COMM_WORLD_SIZE', '1'))
    t0 = time.perf_counter()
    ids, floor, volume = deposition.build(args.n, seed=1, spacing=args.spacing)
    build = time.perf_counter() - t0
    mp = None
    if ranks > 1:
        from yade import mpy as mp
        mp.VERBOSE_OUTPUT = False
        deposition.subdomains(ids, ranks)
        run = mp.mpirun
    else:
        def run(n):
            O.run(n, True)
    t1 = time.perf_counter()
    run(args.warm)
    warm = time.perf_counter() - t1
    c0 = pe.counters(reduce=False)
    e0 = distributed.epoch
    if mp is not None:
        mp.comm.barrier()
    t2 = time.perf_counter()
    run(args.steps)
    wall = time.perf_counter() - t2
    c1 = pe.counters(reduce=False)
    rank = mp.rank if mp else 0
    h = pe.engine.handle()
    own = h.core.ownershipCounts()  # serially: every body local, no pair across ranks
    statesSent = forceBytes = 0
    if mp is not None and rank > 0:
        sub = mp.O.subD
        ints = sub.intersections
        statesSent = sum(len(ints[k]) for k in ints[rank] if k not in (0, rank))
        forces0 = [[i, O.forces.f(i), O.forces.t(i)] for i in sub.mirrorIntersections[0]] if 0 in ints[rank] else []
        forceBytes = len(pickle.dumps(forces0)) if forces0 else 0
    row = dict(workers=ranks - 1, rank=rank, n=args.n, build_s=build, warm_s=warm, steps=args.steps,
               wall_ms_per_step=1e3 * wall / args.steps,
               engine_ms_per_step=1e3 * (c1['stepSeconds'] - c0['stepSeconds']) / args.steps,
               # what every body held costs, owned or mirrored: its state read, pose, box, broad phase
               perBody_ms_per_step=1e3 * sum(c1[k] - c0[k] for k in ('posesSeconds', 'broadPhaseSeconds',
                                                                     'bridgeSeconds')) / args.steps,
               own=own['localParticles'], mirrors=len(h.shapes) - own['localParticles'], pairs=own['pairs'],
               crossRankPairs=own['crossRankPairs'], crossRankContacts=own['crossRankContacts'],
               contacts=own['contacts'], collisions=distributed.epoch - e0,
               statesSentPerStep=statesSent, stateBytesPerStep=13 * 8 * statesSent, forceBytesPerStep=forceBytes)
    rows = distributed.allgather(row)
    if rank == 0:
        with open(args.rankOut, 'w') as f:
            json.dump(rows, f)
    if mp is not None:
        mp.MPI.Finalize()


def model(rows, n, ranks=64):
    """The cost of a step at `ranks` workers from the measured per-rank work and messages (see the text)."""
    serial = [r for r in rows if r['workers'] == 0][0]
    a = serial['engine_ms_per_step'] / serial['own']  # ms per owned particle-step, no mpy
    faces = {}
    for r in rows:
        if r['workers'] >= 2 and r['rank'] > 0:
            faces[r['workers'], r['rank']] = 1 if r['rank'] in (1, r['workers']) else 2
    split = [r for r in rows if (r['workers'], r['rank']) in faces]
    # A mirror costs what any held body costs (state read, pose, box, broad phase; the serial run's
    # share of those phases per body), not its pairs' sums or force writes.
    b = serial['perBody_ms_per_step'] / serial['own']
    mirrorsPerFace = max([r['mirrors'] / faces[r['workers'], r['rank']] for r in split] or [0.])
    crossPerFace = max([r['crossRankPairs'] / faces[r['workers'], r['rank']] for r in split] or [0.])
    # What a step costs besides the engine (NewtonIntegrator, the collider's check, mpy's PyRunners and
    # waits), per body held, measured on one worker (no mirrors); the serial run's share is YADE's own.
    one = [r for r in rows if r['workers'] == 1 and r['rank'] == 1]
    other = max(0., one[0]['wall_ms_per_step'] - one[0]['engine_ms_per_step']) / n if one else 0.
    yade = max(0., serial['wall_ms_per_step'] - serial['engine_ms_per_step']) / n
    # 64 workers as 4 x 4 x 4 blocks of n/64 particles: a block's face holds (n/64)^(2/3) particles
    # where a slab's held n^(2/3): the measured mirror layer scaled by that ratio, six faces.
    own = n / ranks
    faceScale = (own / n) ** (2 / 3.)
    mirrors = 6 * mirrorsPerFace * faceScale
    cross = 6 * crossPerFace * faceScale
    stateBytes = 13 * 8 * mirrors  # this rank's bodies its neighbours mirror: about as many as it mirrors
    latency, bandwidth = 2e-3, 5e6  # ms a message (InfiniBand-class), bytes per ms (5 GB/s)
    messages = 26 + 1  # states to the face, edge and corner neighbours, forces to the master
    collective = 2 * latency * 6  # mpy's allreduce and barrier every step, log2(64) = 6 stages
    compute = a * own + b * mirrors
    comm = messages * latency + stateBytes / bandwidth + collective
    rest = other * (own + mirrors)
    return dict(ranks=ranks, own=own, mirrors=mirrors, crossRankPairs=cross, a_ms=a, b_ms=b, compute_ms=compute,
                comm_ms=comm, other_ms=rest, total_ms=compute + comm + rest, serial_ms=(a + yade) * n,
                speedup=(a + yade) * n / (compute + comm + rest),
                assumptions='a = %.3g ms per owned particle-step (the serial engine), b = %.3g ms a mirror (the '
                            'serial per-body phases), the rest of a step (Newton, the collider check, mpy\'s '
                            'Python and waits) %.3g ms a body held (one worker here; serially %.3g), 4x4x4 blocks, '
                            '%.0f us latency, %.0f GB/s, 27 messages and 2 collectives a step, collisions not '
                            'counted' % (a, b, other, yade, latency * 1e3, bandwidth / 1e6))


def report(rows, n, steps):
    """Prints the table of rows and the model."""
    m = model(rows, n)
    print('\nN = %d pebbles, %d timed steps; per rank (rank 0 = master: walls only)' % (n, steps))
    head = ('workers', 'rank', 'own', 'mirrors', 'pairs', 'crossRankPairs', 'crossRankContacts', 'wall_ms_per_step',
            'engine_ms_per_step', 'stateBytesPerStep', 'forceBytesPerStep', 'collisions')
    print('| ' + ' | '.join(head) + ' |')
    print('|' + '---|' * len(head))
    for r in rows:
        print('| ' + ' | '.join(('%.1f' % r[k]) if isinstance(r[k], float) else str(r[k]) for k in head) + ' |')
    print('\nModel at 64 workers: %.0f own and %.0f mirrored particles a rank, %.0f cross-rank pairs; '
          'engine %.2f ms + messages %.3f ms + the rest %.2f ms = %.2f ms a step against %.0f ms serial '
          '(speed-up %.0f)\n(%s)' % (m['own'], m['mirrors'], m['crossRankPairs'], m['compute_ms'], m['comm_ms'],
                                     m['other_ms'], m['total_ms'], m['serial_ms'], m['speedup'], m['assumptions']))
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--n', type=float, default=1e5)
    ap.add_argument('--workers', default='1,2,4')
    ap.add_argument('--steps', type=int, default=20)
    ap.add_argument('--warm', type=int, default=5)
    ap.add_argument('--spacing', type=float, default=1.7e-3)
    ap.add_argument('--out', default=os.path.join(TOP, 'build', 'bench'))
    ap.add_argument('--rank', action='store_true', help=argparse.SUPPRESS)
    ap.add_argument('--rankOut', help=argparse.SUPPRESS)
    ap.add_argument('--model', help='print the table and model of an earlier mpy.json, run nothing')
    args = ap.parse_args()
    args.n = int(args.n)
    if args.rank:
        return rankMain(args)
    if args.model:
        with open(args.model) as f:
            d = json.load(f)
        rows = d['rows']
        n = d.get('n', rows[0]['n'])
        report(rows, n, d.get('steps', rows[0]['steps']))
        return
    os.makedirs(args.out, exist_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS='1')
    env['PYTHONPATH'] = os.path.join(TOP, 'py') + (os.pathsep + env['PYTHONPATH'] if env.get('PYTHONPATH') else '')
    rows = []
    for w in [0] + [int(x) for x in args.workers.split(',')]:
        out = os.path.join(args.out, 'mpy-%d.json' % w)
        cmd = [PYTHON, os.path.abspath(__file__), '--rank', '--rankOut', out, '--n', str(args.n), '--steps',
               str(args.steps), '--warm', str(args.warm), '--spacing', str(args.spacing)]
        if w:
            cmd = ['mpiexec', '--allow-run-as-root', '--oversubscribe', '-np', str(w + 1)] + cmd
        t = time.perf_counter()
        r = subprocess.run(cmd, env=env, cwd=TOP, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit('bench_mpy: %d workers failed:\n%s\n%s' % (w, r.stdout[-2000:], r.stderr[-2000:]))
        with open(out) as f:
            got = json.load(f)
        rows += got
        print('bench_mpy: %d workers done in %.0f s' % (w, time.perf_counter() - t), flush=True)
    keys = list(rows[0])
    with open(os.path.join(args.out, 'mpy.csv'), 'w', newline='') as f:
        wr = csv.DictWriter(f, keys)
        wr.writeheader()
        wr.writerows(rows)
    with open(os.path.join(args.out, 'mpy.json'), 'w') as f:
        json.dump(dict(n=args.n, steps=args.steps, rows=rows, model64=model(rows, args.n)), f, indent=1)
    report(rows, args.n, args.steps)

if __name__ == '__main__':
    main()
