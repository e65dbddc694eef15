"""Sphere limit against YADE itself: poly-ellipsoids with six equal semi-axes, driven by our engine,
reproduce YADE's native sphere runs (Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
Ig2_Box_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack, same dt)."""
import math
import random

import numpy as np
import pytest

import polyellipsoid as pe
from yade import wrapper, utils
from yade.minieigenHP import Vector3, Quaternion

from sphere_runs import run  # noqa: E402

O = wrapper.Omega()
W = wrapper


def native(gravity, damping=0.):
    return [W.ForceResetter(),
            W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb(), W.Bo1_Box_Aabb()]),
            W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()],
                              [W.Ip2_FrictMat_FrictMat_FrictPhys()], [W.Law2_ScGeom_FrictPhys_CundallStrack()]),
            W.NewtonIntegrator(damping=damping, gravity=gravity)]


def ours(gravity, damping=0.):
    return [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=damping, gravity=gravity)]


def compare(spheres, boundaries, gravity, dt, steps, every=10, damping=0., **kw):
    a, _ = run(spheres, boundaries, native(gravity, damping), dt, steps, every, False, **kw)
    b, _ = run(spheres, boundaries, ours(gravity, damping), dt, steps, every, True, **kw)
    return a, b


def relErr(a, b, block):
    x, y = a[..., block], b[..., block]
    scale = np.max(np.abs(x)) + 1e-300
    return np.max(np.abs(x - y)) / scale


def test_normal_impact():
    r = 0.01
    sph = [((0, 0, 0), r, (0.5, 0, 0), (0, 0, 0)), ((2.05 * r, 0, 0), r, (-0.5, 0, 0), (0, 0, 0))]
    a, b = compare(sph, [], (0, 0, 0), 1e-6, 3000)
    # The pair did collide and bounce.
    assert a[-1, 0, 3] < 0 < a[-1, 1, 3]
    for blk in (slice(0, 3), slice(3, 6)):
        assert relErr(a, b, blk) < 1e-9


def test_oblique_impact_with_friction_and_spin():
    r = 0.01
    sph = [((0, 0, 0), r, (0.5, 0.2, 0), (0, 0, 30)), ((2.05 * r, 0.6 * r, 0.1 * r), 0.8 * r, (-0.5, 0, 0.1), (5, 0, 0))]
    a, b = compare(sph, [], (0, 0, 0), 1e-6, 4000)
    assert np.abs(a[-1, :, 6:9] - a[0, :, 6:9]).max() > 1   # friction changed the spins
    for blk in (slice(0, 3), slice(3, 6), slice(6, 9)):
        assert relErr(a, b, blk) < 1e-9, blk


def test_sphere_rolling_down_an_inclined_wall():
    # A YADE Wall is axis-aligned, so the slope is made by tilting gravity by 20 degrees.
    r, th = 0.01, math.radians(20)
    g = (9.81 * math.sin(th), 0, -9.81 * math.cos(th))
    sph = [((0, 0, r * 0.999), r, (0, 0, 0), (0, 0, 0))]
    a, b = compare(sph, [lambda m: utils.wall(0, axis=2, sense=1, material=m)], g, 2e-6, 20000, every=100,
                   friction=0.6)
    assert a[-1, 0, 3] > 0.05 and abs(a[-1, 0, 7]) > 1  # it rolled: moving and spinning
    for blk in (slice(0, 3), slice(3, 6), slice(6, 9)):
        assert relErr(a, b, blk) < 1e-9, blk


def test_deposition_of_200_spheres_agrees_after_first_contact():
    # The first 1000 steps of contact in a 200-sphere deposition (spheres start a few radii above
    # the floor of an aabbWalls box). The settled packing's porosity and coordination are compared
    # by scripts/checks/sphereDeposition.py (make stress): its run is too long for make test.
    rng = random.Random(42)
    r0 = 0.005
    sph = []
    for i in range(200):
        r = r0 * rng.uniform(0.8, 1.2)
        sph.append(((-0.035 + 0.0125 * (i % 6), -0.035 + 0.0125 * ((i // 6) % 6), 0.008 + 0.0125 * (i // 36)), r))
    radii = np.array([r for _, r in sph])
    lo, hi = Vector3(-0.045, -0.045, 0), Vector3(0.045, 0.045, 0.2)

    def runOne(usePE):
        O.reset()
        mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.4, density=2600))
        ids = []
        for pos, r in sph:
            b = pe.body(pe.PolyEllipsoid((r,) * 6), mat, pos=Vector3(*pos)) if usePE else utils.sphere(pos, r, material=mat)
            ids.append(O.bodies.append(b))
        O.bodies.append(utils.aabbWalls([lo, hi], thickness=0.01, material=mat))
        traj = []
        import builtins
        builtins._peRecord = lambda: traj.append((O.iter, np.array([list(O.bodies[i].state.pos) for i in ids])))
        O.engines = (ours if usePE else native)((0, 0, -9.81), damping=0.3) + [
            W.PyRunner(command='_peRecord()', iterPeriod=50)]
        O.dt = 0.3 * utils.PWaveTimeStep()
        O.run(3000, True)
        return traj

    a, b = runOne(False), runOne(True)
    assert [it for it, _ in a] == [it for it, _ in b]
    first = next(k for k, (it, p) in enumerate(a) if np.min(p[:, 2] - radii) < 0)
    assert a[first][0] < 1500
    n = 0
    for k in range(first, len(a)):
        if a[k][0] > a[first][0] + 1000:
            break
        assert np.max(np.abs(a[k][1] - b[k][1])) < 1e-6 * r0, (k, a[k][0])
        n += 1
    assert n >= 20
