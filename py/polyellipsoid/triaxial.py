"""Bookkeeping for triaxial tests on poly-ellipsoid samples: friction changes that keep the contacts,
unbalanced force and coordination number from the engine, and the usual soil-mechanics invariants.

Signs: YADE's (tension positive) inside; the ``invariants`` function takes compression positive
stresses and strains as soil mechanics does.
"""
import math

from ._yade import wrapper
from . import engine as _engine
from . import registry

__all__ = ['setFriction', 'unbalancedForce', 'coordinationNumber', 'invariants', 'frictionAngles']


def setFriction(frictionAngle, materials, label='polyEllipsoidEngine'):
    """Set ``frictionAngle`` [rad] on the given FrictMat objects and on the engine's existing
    contacts, keeping their normal and shear forces (the YADE habit of changing
    ``i.phys.tangensOfFrictionAngle`` of the live interactions after changing the material).

    The engine copies material properties when it binds; this rebinds it and rewrites the
    contacts' tan(phi) = tan(min(phi1, phi2)) in its saved state before restoring it.

    >>> setFriction(math.radians(30), [O.materials['grains']])
    """
    O = wrapper.Omega()
    for m in materials:
        m.frictionAngle = frictionAngle
    h = _engine.handle(label)
    text = h.core.stateToText()
    h.bind()
    phi = [O.bodies[i].material.frictionAngle for i in h.ids]
    lines = text.split('\n')
    out, inPairs = [], False
    for ln in lines:
        if ln.startswith('pairs '):
            inPairs = True
            out.append(ln)
            continue
        if inPairs and ln and ln != 'end':
            w = ln.split()
            s1, s2 = int(w[0]), int(w[1])
            # fields: b1 b2 cellDist(3) real hasNormal normal(3) kn ks tan ...
            w[12] = repr(math.tan(min(phi[s1], phi[s2])))
            ln = ' '.join(w)
        elif ln == 'end':
            inPairs = False
        out.append(ln)
    h.core.stateFromText('\n'.join(out))


def _forceNorms(contacts):
    f = contacts['force']
    return [v.norm() for v in f]


def unbalancedForce(contacts, label=None):
    """YADE's unbalanced force from the engine: mean |resultant force| over the poly-ellipsoids over
    mean |contact force| over the contacts [-]. ``contacts`` is ``handle().core.contacts()``.
    Gravity is not included (O.forces holds contact forces only). Returns nan without contacts.

    >>> unbalancedForce(polyellipsoid.engine.handle().core.contacts())
    """
    O = wrapper.Omega()
    norms = [x for x in _forceNorms(contacts) if x > 0]
    if not norms:
        return float('nan')
    mean = sum(norms) / len(norms)
    ids = list(registry.inScene(O.bodies).keys())
    if not ids:
        return float('nan')
    res = sum(O.forces.f(i).norm() for i in ids) / len(ids)
    return res / mean


def coordinationNumber(contacts, particleIds, withWalls=False):
    """Mean number of force-carrying contacts per particle [-]: 2 N_pp / N_p, or with withWalls
    (2 N_pp + N_pw) / N_p. Contacts with zero normal force do not count.

    >>> coordinationNumber(polyellipsoid.engine.handle().core.contacts(), ids)
    """
    pid = set(particleIds)
    if not pid:
        return float('nan')
    n = 0
    for a, b, fn in zip(contacts['id1'], contacts['id2'], contacts['normalForce']):
        if fn.norm() <= 0:
            continue
        k = (a in pid) + (b in pid)
        if k == 2:
            n += 2
        elif k == 1 and withWalls:
            n += 1
    return n / len(pid)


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
