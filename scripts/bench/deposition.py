"""The engine benchmarks' scene: a column of particles on a jittered lattice, falling into a box.

bench_engine.py and bench_angular.py build their scenes from the same sites, so that every kind of
particle (YADE spheres, smooth and angular poly-ellipsoids, YADE Polyhedra) is timed in the same
box from the same start.
"""
import math
import random

import polyellipsoid as pe
from yade import utils
from yade.minieigenHP import Vector3, Quaternion

BASE = (1.0, 0.7, 0.6, 0.5, 0.5, 0.35)  # semi-axes a+, a-, b+, b-, c+, c- of the mean shape, in SCALE
SCALE = 0.005  # [m]
GRAVITY = (0, 0, -200.)  # [m/s^2]: strong, so that the column packs within a short settling time


def lattice(n, seed=1):
    """(shapes, sites, box): 16 poly-ellipsoid shapes (BASE * SCALE, each semi-axis scaled by
    0.85..1.15 at random), n sites [(shape index, position [m], orientation)] on a loose lattice
    (spacing 1.02 of the longest extent) four times as tall as wide, and the box (lo, hi, thickness)
    [m] of walls around them. Each site is shifted sideways at random: spheres on an exact lattice
    would fall in straight columns and settle as chains with two contacts each, no packing at all.

    >>> shapes, sites, box = lattice(1000)
    >>> len(sites), shapes[sites[0][0]].semiAxes
    """
    rng = random.Random(seed)
    shapes = [pe.PolyEllipsoid(tuple(SCALE * a * rng.uniform(0.85, 1.15) for a in BASE)) for _ in range(16)]
    pitch = 2.04 * SCALE
    side = max(2, int(round((n / 4.) ** (1 / 3.))))
    nz = int(math.ceil(n / float(side * side)))
    jitter = 0.04 * pitch
    sites = []
    for k in range(n):
        i, j, l = k % side, (k // side) % side, k // (side * side)
        x = pitch * (i + 0.5) + rng.uniform(-jitter, jitter)
        pos = Vector3(x, pitch * (j + 0.5) + rng.uniform(-jitter, jitter), pitch * (l + 0.5))
        q = Quaternion(Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized(), rng.uniform(0, 6.28))
        sites.append((k % len(shapes), pos, q))
    return shapes, sites, (Vector3(0, 0, 0), Vector3(pitch * side, pitch * side, pitch * (nz + 2)), pitch)


def boxWalls(box, material):
    """The six YADE Box bodies of utils.aabbWalls around `box` = (lo, hi, thickness) [m], as one list.

    >>> O.bodies.append(boxWalls(lattice(1000)[2], mat))
    """
    lo, hi, thickness = box
    return utils.aabbWalls([lo, hi], thickness=thickness, material=material)
