"""Poly-ellipsoid particles (Peters et al. 2009) for YADE.

Eight ellipsoid octants with six semi-axes (a+, a-, b+, b-, c+, c-), closed-form mass properties and
octant-aware contact detection, driven from YADE scripts through one engine in O.engines.

Example (inside ``yade -n -x script.py`` or plain ``/usr/bin/python3``)::

    import polyellipsoid as pe
    from yade import O, FrictMat, Vector3, Quaternion
    mat = O.materials.append(FrictMat(young=1e8, poisson=.3, frictionAngle=.5, density=2650))
    shape = pe.PolyEllipsoid((1e-3, .7e-3, .6e-3, .5e-3, .5e-3, .35e-3))
    bid = O.bodies.append(pe.body(shape, mat, pos=Vector3(0, 0, 0.01)))

Units are SI throughout (m, kg, s, Pa, rad).

Process-wide, on import: from plain /usr/bin/python3 (YADE not yet loaded) the package sets
OMP_NUM_THREADS=1 unless it is set already, before it loads YADE, so that YADE's own OpenMP loops
run on one thread as under the yade launcher without -j (on all cores they made NewtonIntegrator
500x slower on a loaded 2-core machine; OpenMP reads the variable once, when YADE loads it). Set
OMP_NUM_THREADS before the import to choose another count. Inside ``yade`` nothing is set.
``Engine()`` lowers sys.setswitchinterval (see its docstring). The package puts one name in
builtins, ``__polyellipsoid_step__``: the engine's PyRunner calls it at each step. Importing the
package also wraps the methods of YADE's ``BodyContainer`` that erase, insert, clear, replace or
clump bodies (erase, insertAtId, clear, replace, clump, appendClumped, addToClump, releaseFromClump, replaceByClumps,
deleteClumpMember, deleteClumpBody), for every scene of the process: each calls YADE's own method,
then counts the change, so that the engine rebinds at its next step (keeping its contacts) at the cost
of an O(1) check per step. Erasures made by YADE's C++ engines are not seen this way (see
``polyellipsoid.engine``). It also wraps yade.mpy's splitScene, parallelCollide and mergeScene when
mpy is imported (before or after the package; a meta path finder waits for it), so that
poly-ellipsoid scenes run under ``mp.mpirun`` (``polyellipsoid.distributed`` says what they do).

Read-outs of the engine's contacts (which are not in O.interactions): ``getStress``,
``fabricTensor``, ``avgNumInteractions``, ``unbalancedForce``, ``contacts`` (numpy arrays),
``counters``.
"""
from . import _yade  # noqa: F401  (must come first: registers YADE's converters)
from ._polyellipsoid import PolyEllipsoid  # noqa: F401
# The paper's angular variant (its Figure 7): body() takes it, the engine computes its contacts.
from ._polyellipsoid import AngularPolyEllipsoid  # noqa: F401
from ._polyellipsoid import contact, contactWall, contactBox, contactSphere, contactFacet  # noqa: F401
from .body import body, shapePose, shapeOf, isPolyEllipsoid, isAngular, setAngularVelocity, toPolyhedra  # noqa: F401

__all__ = ['PolyEllipsoid', 'AngularPolyEllipsoid', 'contact', 'contactWall', 'contactBox', 'contactSphere', 'contactFacet', 'body', 'shapePose', 'shapeOf', 'isPolyEllipsoid', 'isAngular', 'setAngularVelocity', 'toPolyhedra']
from .engine import Engine, save, counters, criticalTimeStep, getStress, fabricTensor, avgNumInteractions  # noqa: E402,F401
from .engine import unbalancedForce, contacts, CONTACT_COLUMNS, norms, setMembranePressure, setThreads  # noqa: E402,F401
from .engine import refresh  # noqa: E402,F401

__all__ += ['Engine', 'save', 'counters', 'criticalTimeStep', 'getStress', 'fabricTensor', 'avgNumInteractions',
            'unbalancedForce', 'contacts', 'CONTACT_COLUMNS', 'norms', 'setMembranePressure', 'setThreads', 'refresh']
from .driver import run  # noqa: E402,F401
__all__ += ['run']
from . import distributed  # noqa: E402
distributed.install()
