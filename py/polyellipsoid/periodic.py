"""Stress and strain control of a periodic cell of poly-ellipsoids: YADE's PeriTriaxController for
contacts that live in the polyellipsoid engine (PeriTriaxController reads only O.interactions).

The cell is deformed through O.cell.velGrad (diagonal: an orthogonal cell stays orthogonal), which
NewtonIntegrator integrates into O.cell.hSize and, with YADE's default Cell.homoDeform, into the
particles' affine motion. Each axis i is either

- strain controlled (bit i of ``stressMask`` clear): the cell's log strain ln(h_ii / h0_ii) goes to
  ``goal[i]`` at the rate ``maxStrainRate[i]``, or
- stress controlled (bit i set): from the stress error and the packing's stiffness on that axis,
  the strain increment that would cancel the error, damped by ``growDamping`` and capped at
  ``maxStrainRate[i] * dt``.

Stresses come from the engine's Love-Weber tensor (polyellipsoid.getStress over O.cell.volume); signs
are YADE's: tension positive, so a confining stress is a negative goal, and compression a negative
strain. The stiffness on axis i is K_i = (1/V) sum over contacts of k_n (l_i n_i)^2 [Pa], l the
branch vector and n the contact normal, k_n = |F_n| / depth (the linear contact law), the stress
change of an affine strain increment: d sigma_ii = K_i d eps_ii.

Call ``step()`` between O.step() calls (as scripts/triaxialPeriodic.py does): then the engine's
contacts and stress are those of the step just done.

Example::

    ctrl = PeriodicStressController(goal=(-100e3,) * 3, stressMask=7, maxStrainRate=(1.,) * 3)
    while not ctrl.converged(relTol=0.005, maxUnbalanced=0.02):
        O.step(); ctrl.step()
"""
import math

import numpy as np

from ._yade import Matrix3, wrapper
from . import engine as _engine

__all__ = ['PeriodicStressController', 'cellStiffness', 'cellStrain']

_PAIRS = ((0, 1), (0, 2), (1, 2))


def _vector(v, name):
    try:
        v = [float(x) for x in v]
    except TypeError:
        v = [float(v)] * 3
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise ValueError('%s = %r must be three finite numbers' % (name, v))
    return v


def cellStiffness(label='polyEllipsoidEngine', shearRatio=None):
    """The packing's stiffness against an affine deformation of the cell [Pa], a 3 x 3 list K:

    - K[i][i], the change of sigma_ii per strain eps_ii (velGrad_ii dt):
      (1/V) sum l_i^2 (k_n n_i^2 + k_s (1 - n_i^2)), the normal and tangential springs of each
      contact stretched by the affine displacement l_i eps_ii e_i;
    - K[i][j] = K[j][i] (i < j), the change of the symmetric sigma_ij per shear velGrad_ij dt
      (x_i moving with x_j): (1/2V) sum (l_j^2 (k_n n_i^2 + k_s (1 - n_i^2)) + (k_n - k_s) n_i n_j l_i l_j),

    over the force-carrying contacts, l the branch vector, n the normal, k_n = |F_n| / depth (the
    linear contact law) and k_s = shearRatio k_n, by default the bodies' FrictMat.poisson (YADE's
    k_s / k_n; for two materials their harmonic mean). Without the k_s term K[i][i] is some 40 %
    low for an isotropic packing at poisson = 0.3, enough to make a stiffness-based gain overshoot.

    >>> K = cellStiffness(); K[1][1]
    """
    O = wrapper.Omega()
    c = _engine.contacts(label)
    d = c['penetrationDepth']
    on = d > 0
    a, b, d = c['id1'][on], c['id2'][on], d[on]
    fn, n, l = c['normalForce'][on], c['normal'][on], c['centroidVector'][on]
    # The same bits as a loop over Vector3s: |F_n| as Vector3.norm() sums it, squares by pow as
    # Python's x ** 2 (numpy's ** 2 multiplies, which differs in the last bit now and then), every
    # sum in contact order (np.cumsum, not np.sum's pairwise order).
    kn = _engine.norms(fn) / d
    if shearRatio is not None:
        ks = shearRatio * kn
    else:
        bodies = np.unique(np.concatenate((a, b)))
        poisson = np.zeros(int(bodies.max()) + 1 if len(bodies) else 0)
        for i in bodies.tolist():
            poisson[i] = O.bodies[i].material.poisson
        pa, pb = poisson[a], poisson[b]
        with np.errstate(invalid='ignore', divide='ignore'):
            harmonic = np.where(pa + pb > 0, 2 * pa * pb / (pa + pb), 0.)
        ks = np.where(pa == pb, pa, harmonic) * kn

    def total(x):
        return float(np.cumsum(x)[-1]) if len(x) else 0.
    K = [[0.] * 3 for _ in range(3)]
    n2, l2 = np.power(n, 2.), np.power(l, 2.)
    for i in range(3):
        K[i][i] = total(l2[:, i] * (kn * n2[:, i] + ks * (1 - n2[:, i])))
    for i, j in _PAIRS:
        K[i][j] = total(0.5 * (l2[:, j] * (kn * n2[:, i] + ks * (1 - n2[:, i]))
                               + (kn - ks) * n[:, i] * n[:, j] * l[:, i] * l[:, j]))
        K[j][i] = K[i][j]
    V = O.cell.volume
    return [[x / V for x in row] for row in K]


def cellStrain(h0):
    """Log strains ln(h_ii / h0_ii) of the cell along x, y, z [-] against the reference hSize ``h0``
    (a Matrix3), extension positive.

    >>> e = cellStrain(Matrix3(O.cell.hSize))
    """
    h = wrapper.Omega().cell.hSize
    return [math.log(h[i, i] / h0[i, i]) for i in range(3)]


class PeriodicStressController:
    """Drives O.cell.velGrad towards per-axis stress or strain goals (PeriTriaxController's
    semantics with dynCell=False: the stiffness-based gain; there is no cell mass).

    :param goal: three goals: stresses [Pa] (tension positive: confining is negative) on the axes
        whose bit in ``stressMask`` is set, log strains [-] (relative to the cell at construction or
        ``setReference``) on the others.
    :param stressMask: bit i set: goal[i] is a stress (1 | 4 = 5: x and z stress, y strain).
    :param maxStrainRate: largest |velGrad_ii| on each axis [1/s]; a strain-controlled axis moves
        at exactly this rate until its goal is reached.
    :param growDamping: fraction of the stiffness-based strain increment not applied per step
        (0 = full correction, 1 = none) [-].
    :param stiffnessEvery: steps between updates of the stiffness (it reads every contact) [-].
    :param shearControl: also drive the off-diagonal stresses to zero, shearing the cell through
        the upper off-diagonal velGrad_ij (i < j; an upper-triangular hSize stays so), each capped
        at min(maxStrainRate[i], maxStrainRate[j]). Without it (PeriTriaxController's way) the
        cell stays as it is and the packing may keep shear stresses of a few % of p.
    :param label: the polyellipsoid engine whose contacts and stress are used.

    >>> ctrl = PeriodicStressController((-1e5, -0.1, -1e5), stressMask=5, maxStrainRate=(1., 5., 1.))
    >>> O.step(); ctrl.step()
    """

    def __init__(self, goal, stressMask=7, maxStrainRate=(1., 1., 1.), growDamping=0.25, stiffnessEvery=5,
                 shearControl=False, label='polyEllipsoidEngine'):
        O = wrapper.Omega()
        if not O.periodic:
            raise ValueError('PeriodicStressController: the scene is not periodic (set O.periodic = True)')
        self.goal = _vector(goal, 'goal')
        if not (isinstance(stressMask, int) and 0 <= stressMask <= 7):
            raise ValueError('stressMask = %r must be an integer from 0 to 7' % (stressMask,))
        self.stressMask = stressMask
        self.maxStrainRate = _vector(maxStrainRate, 'maxStrainRate')
        if not all(r > 0 for r in self.maxStrainRate):
            raise ValueError('maxStrainRate = %r must be > 0 on every axis' % (maxStrainRate,))
        if not (0 <= growDamping < 1):
            raise ValueError('growDamping = %r must be in [0, 1)' % (growDamping,))
        self.growDamping = float(growDamping)
        if not (isinstance(stiffnessEvery, int) and stiffnessEvery >= 1):
            raise ValueError('stiffnessEvery = %r must be an integer >= 1' % (stiffnessEvery,))
        self.stiffnessEvery = stiffnessEvery
        self.shearControl = bool(shearControl)
        self.label = label
        self.stiffness = [[0.] * 3 for _ in range(3)]
        self.stiff = [0., 0., 0.]
        self.stress = [0., 0., 0.]
        self.shearStress = [0., 0., 0.]   # symmetric sigma_xy, sigma_xz, sigma_yz [Pa]
        self.strain = [0., 0., 0.]
        self.calls = 0
        self.setReference()

    def setReference(self):
        """Strains count from the cell as it is now.

        >>> ctrl.setReference()
        """
        self.h0 = Matrix3(wrapper.Omega().cell.hSize)

    def isStress(self, i):
        """True if axis i (0, 1, 2) is stress controlled.

        >>> ctrl.isStress(1)
        False
        """
        return bool(self.stressMask >> i & 1)

    def step(self):
        """Read the stress and strain, set O.cell.velGrad for the next step. Returns the diagonal
        stress [Pa] (tension positive).

        >>> ctrl.step()
        """
        O = wrapper.Omega()
        s = _engine.getStress(label=self.label)
        self.stress = [s[i, i] for i in range(3)]
        self.shearStress = [0.5 * (s[i, j] + s[j, i]) for i, j in _PAIRS]
        self.strain = cellStrain(self.h0)
        if self.calls % self.stiffnessEvery == 0:
            self.stiffness = cellStiffness(self.label)
            self.stiff = [self.stiffness[i][i] for i in range(3)]
        self.calls += 1
        dt = O.dt
        # The stress read now was computed before NewtonIntegrator moved the cell with the velGrad
        # set at the last call: the next stress will also carry that step. Without this prediction
        # the control acts on a two-step-old error and, at a gain near 1, oscillates.
        applied = O.cell.velGrad
        rate = [0., 0., 0.]
        for i in range(3):
            rmax = self.maxStrainRate[i]
            if self.isStress(i):
                err = self.goal[i] - (self.stress[i] + self.stiff[i] * applied[i, i] * dt)
                if self.stiff[i] > 0:
                    r = (1 - self.growDamping) * err / (self.stiff[i] * dt)
                else:
                    # no contact carries load along i yet: close the cell at full rate
                    r = math.copysign(rmax, err) if err != 0 else 0.
            else:
                r = (self.goal[i] - self.strain[i]) / dt
            rate[i] = max(-rmax, min(rmax, r))
        vg = Matrix3(rate[0], 0, 0, 0, rate[1], 0, 0, 0, rate[2])
        if self.shearControl:
            for k, (i, j) in enumerate(_PAIRS):
                K = self.stiffness[i][j]
                rmax = min(self.maxStrainRate[i], self.maxStrainRate[j])
                if K > 0:
                    err = -(self.shearStress[k] + K * applied[i, j] * dt)
                    vg[i, j] = max(-rmax, min(rmax, (1 - self.growDamping) * err / (K * dt)))
        O.cell.velGrad = vg
        return self.stress

    def shearErrors(self):
        """|sigma_ij| / p [-] of the symmetric off-diagonal stresses xy, xz, yz (as of the last
        ``step``), p the mean of the diagonal magnitudes.

        >>> max(ctrl.shearErrors()) < 0.01
        """
        p = sum(abs(x) for x in self.stress) / 3
        return [abs(x) / p if p > 0 else float('nan') for x in self.shearStress]

    def stressErrors(self):
        """Relative stress errors |sigma_i - goal_i| / |goal_i| [-] of the stress-controlled axes (as
        of the last ``step``; a zero goal counts the error against 1 Pa), nan for strain-controlled ones.

        >>> max(ctrl.stressErrors())
        """
        return [abs(self.stress[i] - self.goal[i]) / max(abs(self.goal[i]), 1.) if self.isStress(i)
                else float('nan') for i in range(3)]

    def converged(self, relTol, maxUnbalanced=None):
        """True when every stress-controlled axis is within ``relTol`` [-] of its goal (with
        shearControl, also every off-diagonal stress within relTol p of zero) and (if given) the
        engine's unbalanced force is below ``maxUnbalanced`` [-].

        >>> ctrl.converged(0.005, 0.02)
        """
        if any(self.isStress(i) and not e <= relTol for i, e in enumerate(self.stressErrors())):
            return False
        if self.shearControl and not all(e <= relTol for e in self.shearErrors()):
            return False
        if maxUnbalanced is not None:
            ub = _engine.unbalancedForce(label=self.label)
            if not ub < maxUnbalanced:
                return False
        return True

    def stop(self):
        """Stop deforming the cell (velGrad = 0).

        >>> ctrl.stop()
        """
        wrapper.Omega().cell.velGrad = Matrix3.Zero
