"""polyellipsoid's read-outs of the engine's contacts against YADE's own functions on scenes YADE can
compute itself (spheres: poly-ellipsoids with six equal semi-axes): unbalancedForce, getStress,
avgNumInteractions; the fabric tensor and the contacts' numpy columns on hand-made scenes; and the
package's public surface (every public function documented with an example)."""
import inspect
import math

import numpy as np
import pytest

import polyellipsoid as pe
from yade import wrapper as W, utils
from yade.minieigenHP import Vector3

O = W.Omega()
R = 0.005


def native(gravity, damping):
    return [W.ForceResetter(),
            W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb(), W.Bo1_Box_Aabb()]),
            W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()],
                              [W.Ip2_FrictMat_FrictMat_FrictPhys()], [W.Law2_ScGeom_FrictPhys_CundallStrack()]),
            W.NewtonIntegrator(damping=damping, gravity=gravity)]


def scene(centres, usePE, gravity=(0, 0, -9.81), damping=0.3, floor=True):
    """Spheres of radius R at ``centres`` (YADE's or ours), a floor Wall at z = 0."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, poisson=0.3, frictionAngle=0.4, density=2600))
    ids = [O.bodies.append(pe.body(pe.PolyEllipsoid((R,) * 6), mat, pos=Vector3(*c)) if usePE
                           else utils.sphere(c, R, material=mat)) for c in centres]
    if floor:
        O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.engines = ([W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=damping, gravity=gravity)] if usePE
                 else native(gravity, damping))
    O.dt = 0.3 * utils.PWaveTimeStep()
    return ids


# A loose heap falling on the floor: spheres on a 3 x 3 grid in three layers, the layers shifted.
HEAP = [(2.1 * R * i + 0.7 * R * (k % 2), 2.1 * R * j + 0.5 * R * (k % 2), 1.05 * R + 2.2 * R * k)
        for k in range(3) for j in range(3) for i in range(3)]


def test_unbalanced_force_is_yades_for_spheres_gravity_included():
    # The same run as YADE spheres and as our spheres; at every sample both functions are read,
    # the mean and the largest resultant, and compared while the two runs are still the same run
    # (a heap's impacts soon amplify the runs' rounding differences).
    def run(usePE):
        ids = scene(HEAP, usePE)
        out, pos = [], []
        for k in range(150):
            for _ in range(10):
                O.step()
            if usePE:
                out.append((pe.unbalancedForce(), pe.unbalancedForce(useMaxForce=True)))
            else:
                out.append((utils.unbalancedForce(), utils.unbalancedForce(True)))
            pos.append([list(O.bodies[i].state.pos) for i in ids])
        return np.array(out), np.array(pos)
    (a, pa), (b, pb) = run(False), run(True)
    # the ratio of a resultant to the contact forces amplifies the runs' difference ~1e4-fold
    same = np.abs(pa - pb).max(axis=(1, 2)) < 3e-11 * R
    # nan, in both, while no sphere touches anything (no contact force to compare with)
    touching = np.isfinite(a[:, 0])
    assert (np.isfinite(b[:, 0]) == touching).all()
    on = same & touching
    assert on.sum() >= 20 and a[on, 0].max() > 0.5, (same, touching)   # impacts: far from balanced
    assert np.abs(b[on] / a[on] - 1).max() < 1e-6, np.abs(b[on] / a[on] - 1).max()


def test_unbalanced_force_of_a_resting_sphere_counts_its_weight():
    # O.forces holds the wall's push only; YADE adds m g, so a sphere at rest is balanced (about
    # 1e-13, not 1, as it would be without gravity).
    for usePE in (False, True):
        scene([(0, 0, 0.99 * R)], usePE, damping=0.5)
        for _ in range(20000):
            O.step()
        ub = pe.unbalancedForce() if usePE else utils.unbalancedForce()
        assert ub < 1e-9, (usePE, ub)
    assert O.forces.f(0)[2] == pytest.approx(O.bodies[0].state.mass * 9.81, rel=1e-9)
    # Bodies that are not dynamic are left out, as in YADE: none left, nan.
    O.bodies[0].dynamic = False
    assert math.isnan(pe.unbalancedForce())


def test_get_stress_is_yades_for_spheres():
    # A tetrahedron squeezed by 1 % of R and sheared (one sphere slides across the others): the same
    # Love-Weber tensor, f (x) l with its asymmetric part, as YADE's. No walls: YADE's branch to a
    # wall runs to the wall's position, a number of no mechanical meaning.
    d = 1.98 * R
    centres = [(0, 0, 0), (d, 0, 0), (0.5 * d, d * math.sqrt(3) / 2, 0), (0.5 * d, d / (2 * math.sqrt(3)), d * math.sqrt(2. / 3))]
    out = []
    for usePE in (False, True):
        scene(centres, usePE, gravity=(0, 0, 0), damping=0., floor=False)
        O.bodies[3].state.vel = Vector3(0.3, 0.1, 0)
        for _ in range(3):   # before the cluster springs apart
            O.step()
        # YADE's getStress takes the branches from the positions NewtonIntegrator has just moved,
        # the forces from before the move (ours: both from before): a last step a millionth as
        # long makes the move negligible.
        O.dt *= 1e-6
        O.step()
        out.append(pe.getStress(1e-6) if usePE else utils.getStress(1e-6))
    a, b = (np.array([[s[i, j] for j in range(3)] for i in range(3)]) for s in out)
    assert np.trace(a) < 0   # compression: negative
    assert np.abs(a - a.T).max() > 1e-3 * np.abs(a).max()   # the shear forces' asymmetric part
    assert np.abs(b - a).max() <= 1e-6 * np.abs(a).max(), (a, b)
    with pytest.raises(ValueError, match='volume'):
        pe.getStress()
    with pytest.raises(ValueError, match='volume = -1'):
        pe.getStress(-1.)


def test_avg_num_interactions_is_yades_for_spheres():
    # A chain A-B-C, a pair D-E, a lone F, no walls: 3 contacts, 6 particles; A touches nothing else.
    centres = [(0, 0, 0), (1.98 * R, 0, 0), (3.96 * R, 0, 0), (0, 5 * R, 0), (1.98 * R, 5 * R, 0), (0, 10 * R, 0)]
    got = {}
    for usePE in (False, True):
        scene(centres, usePE, gravity=(0, 0, 0), damping=0., floor=False)
        O.step()
        if usePE:
            got[usePE] = (pe.avgNumInteractions(), pe.avgNumInteractions(skipFree=True))
        else:
            got[usePE] = (utils.avgNumInteractions(), utils.avgNumInteractions(skipFree=True))
    # Z = 2 * 3 / 6; Thornton's, with one contact for A, C, D, E and none for F: (6 - 4) / (6 - 1 - 4)
    assert got[False] == pytest.approx((1., 2.), rel=1e-15)
    assert got[True] == got[False]


def test_avg_num_interactions_with_boundaries_and_fabric_tensor():
    # Two on the floor touching each other along x, one above the first touching it along z.
    centres = [(0, 0, 0.99 * R), (1.98 * R, 0, 0.99 * R), (0, 0, 2.97 * R)]
    scene(centres, True, gravity=(0, 0, 0), damping=0.)
    O.step()
    c = pe.contacts()
    assert len(c['id1']) == 4   # 2 between particles, 2 with the floor
    assert pe.avgNumInteractions() == pytest.approx(4 / 3, rel=1e-15)
    assert pe.avgNumInteractions(withBoundaries=True) == pytest.approx(6 / 3, rel=1e-15)
    # n: 2, 1, 1 (without the floor): (4 - 2) / (3 - 0 - 2)
    assert pe.avgNumInteractions(skipFree=True) == pytest.approx(2., rel=1e-15)
    F, n = pe.fabricTensor()
    assert n == 2   # the floor's contacts are not in the fabric
    Fa = np.array([[F[i, j] for j in range(3)] for i in range(3)])
    assert Fa == pytest.approx(np.diag([0.5, 0., 0.5]), abs=1e-12)
    assert np.trace(Fa) == pytest.approx(1., rel=1e-14)


def test_contacts_are_numpy_columns_made_from_the_engine():
    centres = [(0, 0, 0.99 * R), (1.98 * R, 0, 0.99 * R)]
    ids = scene(centres, True, gravity=(0, 0, 0), damping=0.)
    O.step()
    c = pe.contacts()
    assert tuple(c.keys()) == pe.CONTACT_COLUMNS
    n = len(c['id1'])
    assert n == 3
    for k, v in c.items():
        assert isinstance(v, np.ndarray) and v.flags['C_CONTIGUOUS'] and len(v) == n, k
        assert v.dtype == (np.int64 if k in ('id1', 'id2') else np.float64), k
        assert v.shape == ((n,) if k in ('id1', 'id2', 'penetrationDepth') else (n, 3)), k
    pair = np.flatnonzero((c['id1'] != 2) & (c['id2'] != 2))   # body 2 is the floor
    assert len(pair) == 1
    k = pair[0]
    assert sorted((c['id1'][k], c['id2'][k])) == ids
    assert c['penetrationDepth'][k] == pytest.approx(0.02 * R, rel=1e-9)
    assert c['normal'][k] == pytest.approx([1, 0, 0] if c['id1'][k] == ids[0] else [-1, 0, 0], abs=1e-12)
    assert np.abs(c['centroidVector'][k]).max() == pytest.approx(1.98 * R, rel=1e-12)
    # boundaries are id1, and the force on body 2 is the law's normal plus shear force
    floor = np.flatnonzero(c['id1'] == 2)
    assert len(floor) == 2
    assert c['force'] == pytest.approx(c['normalForce'] + c['shearForce'], rel=1e-15, abs=0)
    # each particle's O.forces is the sum of its contacts' forces
    f = np.zeros((3, 3))
    for a, b, x in zip(c['id1'], c['id2'], c['force']):
        f[b] += x
        f[a] -= x
    for i in ids:
        assert f[i] == pytest.approx(list(O.forces.f(i)), rel=1e-12)
    assert pe.norms(c['force']) == pytest.approx(np.linalg.norm(c['force'], axis=1), rel=1e-15)
    # the arrays are copies: the next step does not change them
    before = {k: v.copy() for k, v in c.items()}
    O.bodies[ids[1]].state.vel = Vector3(-1, 0, 0)
    O.step()
    assert all((before[k] == c[k]).all() for k in c)


def test_norms_sum_as_vector3_norm():
    rng = np.random.default_rng(3)
    v = rng.normal(size=(2000, 3)) * 10. ** rng.uniform(-6, 6, size=(2000, 1))
    assert [float(x) for x in pe.norms(v)] == [Vector3(*r).norm() for r in v.tolist()]


def test_public_surface_is_documented_with_examples():
    """Everything in __all__ of the package and its modules has a docstring with an example."""
    from polyellipsoid import body, membrane, pack, periodic, triaxial, triaxrun, vtk
    assert 'setThreads' in pe.__all__
    missing = []
    for mod in (pe, body, membrane, pack, periodic, triaxial, triaxrun, vtk):
        for name in getattr(mod, '__all__', []):
            obj = getattr(mod, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            members = [(name, obj)]
            if inspect.isclass(obj) and obj.__module__.startswith('polyellipsoid.'):
                members += [('%s.%s' % (name, k), v) for k, v in vars(obj).items()
                            if inspect.isfunction(v) and not k.startswith('_')]
            for what, f in members:
                doc = inspect.getdoc(f) or ''
                if '>>>' not in doc and 'Example' not in doc:
                    missing.append('%s.%s' % (mod.__name__, what))
    assert not missing, missing
