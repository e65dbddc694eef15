"""Poly-ellipsoids deposited in a box of walls, on one process or split over several by yade.mpy.

The scene: nParticles pebbles (random semi-axes, 0.5-0.9 mm, and orientations, seeded) on a lattice
in a box of five walls (a floor and four sides), thrown with random velocities up to 0.1 m/s a
component and falling under a centrifuge's gravity (1000 m/s^2, so that 2000 steps of 3.5 us settle
them), with friction (frictionAngle 0.5 rad) and local damping 0.3. The script is the same for both
runs; under MPI it adds only what yade.mpy asks of any script: each pebble's
``subdomain`` (slabs along x, ranks 1..np-1; rank 0, mpy's master, keeps the walls) and
``mp.mpirun(steps)`` in place of ``O.run``. polyellipsoid does the rest (its module
``polyellipsoid.distributed``: bounds and masks, a collider, the engine's locality).

Run (from the repository's top folder; the package on sys.path by `make build`'s .pth file, or
PYTHONPATH=py):

    /usr/bin/python3 scripts/mpi/deposition.py out="'serial.json'"                   # one process
    mpiexec -np 3 /usr/bin/python3 scripts/mpi/deposition.py out="'mpi.json'"        # 3 ranks
    mpiexec --allow-run-as-root --oversubscribe -np 3 ...   # as root, or with more ranks than cores

On a cluster, the same command inside the batch job, e.g. with Slurm (one rank per core; rank 0
holds only the walls, so ask for one rank more than the particles' subdomains):

    #SBATCH --ntasks=65
    mpiexec -np $SLURM_NTASKS /usr/bin/python3 scripts/mpi/deposition.py nParticles=100000 out="'run.json'"

(OpenMPI's mpiexec: the script counts its ranks from OMPI_COMM_WORLD_SIZE; each node needs YADE
with mpi4py, as Debian's yade package has, and this package built on a shared file system).

Parameters (name=value, Python literals): nParticles (200), steps (2000), seed (1), out (a JSON file
of the final states and read-outs, written by rank 0; '' for none), threads (the engine's threads
per rank, 1), gravity (1000 m/s^2), serialFirst (under MPI: steps every rank runs with O.run before
mpy splits the scene, 0).

The JSON has, per pebble id, pos, ori (x, y, z, w), vel and angVel as exact floats, and the
read-outs every rank computes together: unbalancedForce, contacts (their number), contactList (id1,
id2 and the force on id2 [N] of each, in pe.contacts()' order), coordination
(avgNumInteractions), stress (getStress over the box's volume, Pa), floorForce (the floor's z
force, N), the engine's counters (crossRankPairs: the pairs computed on two ranks), and collisions
(mpy's collisions, split and merges: the engine's rebinds to a new set of mirrors).
"""
import json
import os
import random
import sys
import time

import polyellipsoid as pe
from polyellipsoid import triaxrun
from yade import wrapper, utils
from yade.minieigenHP import Vector3, Quaternion

O = wrapper.Omega()
SPACING = 2.1e-3  # lattice step [m]: above the largest two reaches (2 x 1.0 mm)


def lattice(n):
    """(nx, ny, nz) of a lattice of at least n sites, square in x and y, about 1.6 times as tall."""
    nx = max(1, int(round((n / 1.6) ** (1 / 3.))))
    nz = -(-n // (nx * nx))
    return nx, nx, nz


def build(nParticles, seed=1, threads=1, gravity=1000., spacing=SPACING):
    """The scene (module text), the lattice's pitch spacing [m]; returns (ids of the pebbles, the floor's
    id, the box's volume [m^3])."""
    O.reset()
    mat = O.materials.append(wrapper.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2650))
    nx, ny, nz = lattice(nParticles)
    half = 0.5 * nx * spacing
    floor = O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    for axis in (0, 1):
        O.bodies.append(utils.wall(-half, axis=axis, sense=1, material=mat))
        O.bodies.append(utils.wall(half, axis=axis, sense=-1, material=mat))
    rng = random.Random(seed)
    ids = []
    for k in range(nParticles):
        i, j, l = k % nx, k // nx % ny, k // (nx * ny)
        axes = tuple(1e-3 * rng.uniform(0.5, 0.9) for _ in range(6))
        pos = Vector3(-half + (i + 0.5) * spacing, -half + (j + 0.5) * spacing, 1.1e-3 + l * spacing)
        ori = Quaternion(Vector3(rng.random(), rng.random(), rng.random() + 1e-3).normalized(), rng.uniform(0, 3))
        b = pe.body(pe.PolyEllipsoid(axes), mat, pos=pos, ori=ori)
        b.state.vel = Vector3(*(rng.uniform(-0.1, 0.1) for _ in range(3)))
        ids.append(O.bodies.append(b))
    O.engines = [wrapper.ForceResetter(), pe.Engine(threads=threads),
                 wrapper.NewtonIntegrator(gravity=(0, 0, -gravity), damping=0.3)]
    O.dt = 0.5 * pe.criticalTimeStep()
    return ids, floor, (2 * half) ** 2 * (nz + 1) * spacing


def subdomains(ids, ranks):
    """Slabs along x of equal counts, ranks 1..ranks-1 (ties in x broken by id)."""
    order = sorted(ids, key=lambda i: (O.bodies[i].state.pos[0], i))
    workers = ranks - 1
    for k, i in enumerate(order):
        O.bodies[i].subdomain = 1 + k * workers // len(order)


def states(ids):
    """{id: [pos, ori (x, y, z, w), vel, angVel]} of this process's own pebbles."""
    mp = pe.distributed.splitMpy()
    out = {}
    for i in ids:
        b = O.bodies[i]
        if b is None or (mp is not None and b.subdomain != mp.rank):
            continue
        s = b.state
        out[i] = [list(s.pos), [s.ori[0], s.ori[1], s.ori[2], s.ori[3]], list(s.vel), list(s.angVel)]
    return out


def main():
    P = triaxrun.params('deposition', nParticles=200, steps=2000, seed=1, out='', threads=1, gravity=1000.,
                        serialFirst=0)
    ranks = int(os.environ.get('OMPI_COMM_WORLD_SIZE', '1'))
    ids, floor, volume = build(P.nParticles, P.seed, P.threads, P.gravity)
    t0 = time.perf_counter()
    if ranks > 1:
        from yade import mpy as mp
        # Every rank runs these steps alike, then mpy splits the scene with the engine's contacts in it
        # (O.run(0) would run for ever).
        if P.serialFirst > 0:
            O.run(P.serialFirst, True)
        subdomains(ids, ranks)
        mp.mpirun(P.steps - P.serialFirst)
    else:
        O.run(P.steps, True)
    seconds = time.perf_counter() - t0
    # Read-outs: collective under mpy, so every rank computes them.
    got = {}
    for part in pe.distributed.allgather(states(ids)):
        got.update(part)
    counters = pe.counters()
    c = pe.contacts()
    result = dict(ranks=ranks, steps=O.iter, seconds=seconds, collisions=pe.distributed.epoch,
                  states={str(i): got[i] for i in sorted(got)},
                  unbalancedForce=pe.unbalancedForce(), contacts=len(c['id1']),
                  contactList=[[int(a), int(b)] + [float(x) for x in f] for a, b, f in zip(c['id1'], c['id2'],
                                                                                          c['force'])],
                  coordination=pe.avgNumInteractions(), stress=[list(r) for r in pe.getStress(volume)],
                  # rank 0's: mpy added the workers' parts to it (theirs are partial)
                  floorForce=pe.distributed.allgather(O.forces.f(floor)[2] if O.bodies[floor] else 0.)[0],
                  counters={k: counters[k] for k in ('contacts', 'crossRankPairs', 'crossRankContacts',
                                                     'pairsTested', 'nonConverged') if k in counters})
    mp = pe.distributed.splitMpy()
    if mp is None or mp.rank == 0:
        print('deposition: %d pebbles, %d steps on %d process(es) in %.1f s: %d contacts, unbalanced force %.3g'
              % (len(got), O.iter, ranks, seconds, result['contacts'], result['unbalancedForce']))
        if P.out:
            with open(P.out, 'w') as f:
                json.dump(result, f)
    if mp is not None:
        mp.MPI.Finalize()


if __name__ == '__main__':
    main()
