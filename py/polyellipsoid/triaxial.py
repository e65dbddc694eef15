"""Bookkeeping for triaxial tests on poly-ellipsoid samples: friction changes that keep the contacts,
and the usual soil-mechanics invariants. The engine's read-outs (unbalanced force, coordination
number, stress, fabric) are polyellipsoid's own: ``unbalancedForce``, ``avgNumInteractions``,
``getStress``, ``fabricTensor``.

Signs: YADE's (tension positive) inside; the ``invariants`` function takes compression positive
stresses and strains as soil mechanics does.
"""
import math

from ._yade import wrapper
from . import engine as _engine

__all__ = ['setFriction', 'invariants', 'frictionAngles']


def setFriction(frictionAngle, materials, label='polyEllipsoidEngine'):
    """Set ``frictionAngle`` [rad] on the given FrictMat objects and on the engine's existing
    contacts, keeping their normal and shear forces (the YADE habit of changing
    ``i.phys.tangensOfFrictionAngle`` of the live interactions after changing the material).

    Each contact takes tan(phi) = tan(min(phi1, phi2)) of its two bodies' materials, as Ip2 makes it,
    under either law (CundallStrack's FrictPhys, Mindlin's MindlinPhys); its stiffnesses and shear
    history stay. Done in memory by ``polyellipsoid.engine.refresh(refreshFriction=True)``.

    :param frictionAngle: the new friction angle [rad], in [0, pi/2).
    :param materials: FrictMat objects (e.g. from O.materials) to change.
    :param label: the engine's label.

    >>> setFriction(math.radians(30), [O.materials['grains']])
    """
    phi = float(frictionAngle)
    if not 0 <= phi < math.pi / 2:
        raise ValueError('setFriction: frictionAngle = %r must be in [0, pi/2) rad' % (frictionAngle,))
    for m in materials:
        if not isinstance(m, wrapper.FrictMat):
            raise ValueError('setFriction: material %r is not a FrictMat' % (m,))
        m.frictionAngle = phi
    _engine.refresh(label, refreshFriction=True)


def invariants(s1, s3):
    """(p, q, q/p) [Pa, Pa, -] of an axisymmetric state sigma1, sigma2 = sigma3 (compression
    positive, Pa): p = (s1 + 2 s3) / 3, q = s1 - s3.

    >>> invariants(300e3, 100e3)
    (166666.66666666666, 200000.0, 1.2)
    """
    p = (s1 + 2 * s3) / 3
    q = s1 - s3
    return p, q, (q / p if p != 0 else float('nan'))


def frictionAngles(qOverP, dEv=None, dEa=None):
    """Mobilised friction angle [deg] from q/p in triaxial compression, sin(phi) = 3 M / (6 + M), and,
    given increments of volumetric and axial strain (compression positive), the dilatancy angle
    [deg], sin(psi) = -dEv / (2 dEa - dEv) (positive when the sample dilates).

    >>> round(frictionAngles(1.2)[0], 3)
    30.0
    """
    M = qOverP
    phi = math.degrees(math.asin(max(-1., min(1., 3 * M / (6 + M)))))
    psi = None
    if dEv is not None and dEa:
        psi = math.degrees(math.asin(max(-1., min(1., -dEv / (2 * dEa - dEv)))))
    return phi, psi
