"""Mass properties and frames reach YADE: an asymmetric poly-ellipsoid spun near its intermediate
principal axis flips (the tennis-racket effect) when Euler's equations say it must."""
import math

import numpy as np
import pytest

import polyellipsoid as pe
from yade import wrapper
from yade.minieigenHP import Vector3, Quaternion

O = wrapper.Omega()


def eulerFlipTimes(I, w0, dt, steps):
    """Sign changes of the intermediate body-frame component, from Euler's torque-free equations
    integrated by RK4 (independent of YADE)."""
    a, b, c = ((I[1] - I[2]) / I[0], (I[2] - I[0]) / I[1], (I[0] - I[1]) / I[2])

    def f(w):
        return (a * w[1] * w[2], b * w[2] * w[0], c * w[0] * w[1])

    def add(w, k, h):
        return (w[0] + h * k[0], w[1] + h * k[1], w[2] + h * k[2])
    w = tuple(float(x) for x in w0)
    h = dt
    flips, prev = [], w[1]
    for k in range(steps):
        k1 = f(w); k2 = f(add(w, k1, h / 2)); k3 = f(add(w, k2, h / 2)); k4 = f(add(w, k3, h))
        w = tuple(w[j] + h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) for j in range(3))
        if w[1] * prev < 0:
            flips.append((k + 1) * h)
        prev = w[1]
    return flips


def spin(shapeOrInertia, w0, dt, steps):
    O.reset()
    O.materials.append(wrapper.FrictMat(density=2000))
    if isinstance(shapeOrInertia, pe.PolyEllipsoid):
        b = pe.body(shapeOrInertia, -1, ori=Quaternion(Vector3(1, 2, 3).normalized(), 0.8))
    else:
        from yade import utils
        b = utils.sphere((0, 0, 0), 1)
        b.state.inertia, b.state.mass, b.aspherical = shapeOrInertia, 1, True
        b.state.ori = Quaternion(Vector3(1, 2, 3).normalized(), 0.8)
    i = O.bodies.append(b)
    R = b.state.ori.toRotationMatrix()
    pe.setAngularVelocity(b, R * Vector3(*w0))
    O.engines = [wrapper.ForceResetter(), wrapper.NewtonIntegrator(damping=0)]
    O.dt = dt
    flips, energy, mom = [], [], []
    prev = w0[1]
    for k in range(steps):
        O.step()
        st = O.bodies[i].state
        wb = st.ori.conjugate() * st.angVel
        if wb[1] * prev < 0:
            flips.append(O.time)
        prev = wb[1]
        if k % 50 == 0:
            energy.append(0.5 * sum(st.inertia[j] * wb[j] ** 2 for j in range(3)))
            mom.append(st.angMom.norm())
    return flips, np.array(energy), np.array(mom), O.bodies[i].state.inertia


def test_intermediate_axis_flips_at_euler_times():
    shape = pe.PolyEllipsoid((0.30, 0.22, 0.16, 0.13, 0.08, 0.06))
    I = 2000 * np.array(shape.principalInertia)
    assert I[0] < I[1] < I[2]
    w0 = (0.5, 40.0, 0.5)   # rad/s, principal frame: near the intermediate axis
    dt, steps = 2.5e-5, 64000
    flips, energy, mom, Iyade = spin(shape, w0, dt, steps)
    ref = eulerFlipTimes(I, w0, dt, steps)
    assert len(ref) >= 3 and len(flips) >= 3
    # The first flip, set by the principal moments alone (growth rate of the instability), matches
    # Euler's equations. Later flips sit on an orbit near the separatrix, where the period grows like
    # the log of the distance to it: YADE's aspherical integrator drifts the energy by ~0.5 % over
    # this run (O(dt), the same for any body), enough to move them by several percent.
    assert flips[0] == pytest.approx(ref[0], rel=0.01)
    # The same inertia in a plain YADE body flips at the same steps, and drifts no less: the mass
    # properties and principal frame reached YADE exactly.
    plainFlips, e2, m2, _ = spin(Vector3(*I), w0, dt, steps)
    assert len(plainFlips) == len(flips)
    for a, b in zip(flips, plainFlips):
        assert abs(a - b) <= 1.5 * dt
    drift = lambda x: np.max(np.abs(x - x[0])) / x[0]
    assert drift(energy) <= 1.01 * drift(e2) + 1e-12
    assert drift(mom) <= 1.01 * drift(m2) + 1e-12

