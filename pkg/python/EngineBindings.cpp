// EngineCore: the compiled engine as the Python package drives it from YADE's loop.
// The exchange with YADE is in bulk: one flat list of states in (Subdomain.getStateValuesFromIds:
// pos, vel, angVel, ori per body), forces and torques out through O.forces.addF/addT, called from
// here for the bodies that got any, with no Python loop in between.
#include "engine/PolyEllipsoidEngine.hpp"
#include "engine/Readouts.hpp"
#include "engine/WallClock.hpp"
#include "python/Checks.hpp"
#include "python/Exports.hpp"
#include "python/PyAngularPolyEllipsoid.hpp"
#include "python/PyPolyEllipsoid.hpp"

#include <boost/python.hpp>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace bp = boost::python;

namespace pe::py {

namespace {

// Seconds spent in the exchange with YADE and in compiled work, cumulative.
struct Timing {
    double bridge = 0, compute = 0;
};

struct PyEngine {
    PolyEllipsoidEngine engine;
    Timing timing;
    std::vector<bp::object> idObjects; // Python ints of the bodies' YADE ids, per slot
    bp::object vector;                 // the YADE Vector3 that carries forces to O.forces
    // Slots whose YADE state the engine reads (a PFacet's comes from its nodes), in slot order.
    std::vector<int> stateSlots;
    int stateSlotsFor = -1; // number of bodies stateSlots was made for
    const std::vector<int>& readSlots() {
        const EngineBodies& b = engine.bodies();
        if (stateSlotsFor != b.size()) {
            stateSlots.clear();
            // The engine's sheet (slots from yadeSlots() on) has no YADE body: its states are its own.
            for (int s = 0; s < engine.yadeSlots(); ++s)
                if (!b.isPFacet(s)) stateSlots.push_back(s);
            stateSlotsFor = b.size();
        }
        return stateSlots;
    }
    explicit PyEngine(const EngineParams& p) : engine(p) {}
};

std::shared_ptr<PyEngine> makeEngine(Real verletFraction, Real tolerance, Real normalDamping,
                                     Real shearDamping, bool neverErase, int threads, const std::string& law,
                                     Real betan, Real betas, Real krot, Real ktwist, Real rollingFriction,
                                     bool sleepingPairs, const std::string& angularContactPoint) {
    EngineParams p;
    p.verletFraction = checkFinite(verletFraction, "verletFraction");
    p.ig2.tolerance = checkFinite(tolerance, "tolerance");
    if (!(tolerance > 0))
        throw std::invalid_argument("tolerance = " + std::to_string(tolerance) + " must be > 0");
    p.normalDampingRatio = checkFinite(normalDamping, "normalDamping");
    p.shearDampingRatio = checkFinite(shearDamping, "shearDamping");
    p.neverErase = neverErase;
    p.sleepingPairs = sleepingPairs;
    p.threads = threads; // checked by the engine's constructor
    if (law == contactLawName(ContactLaw::CundallStrack))
        p.law = ContactLaw::CundallStrack;
    else if (law == contactLawName(ContactLaw::Mindlin))
        p.law = ContactLaw::Mindlin;
    else
        throw std::invalid_argument("law = '" + law + "' must be 'CundallStrack' or 'Mindlin'");
    p.betan = checkFinite(betan, "betan");
    p.betas = checkFinite(betas, "betas");
    p.krot = checkFinite(krot, "krot");
    p.ktwist = checkFinite(ktwist, "ktwist");
    p.rollingFriction = checkFinite(rollingFriction, "rollingFriction");
    if (angularContactPoint == "patch")
        p.angularContactPoint = ContactPointRule::PatchCentroid;
    else if (angularContactPoint == "witness")
        p.angularContactPoint = ContactPointRule::WitnessMidpoint;
    else
        throw std::invalid_argument("angularContactPoint = '" + angularContactPoint +
                                    "' must be 'patch' or 'witness'");
    return std::make_shared<PyEngine>(p); // the engine checks the ranges
}

int addMaterial(PyEngine& e, Real young, Real poisson, Real frictionAngle) {
    FrictMat m;
    m.young = young;
    m.poisson = poisson;
    m.frictionAngle = frictionAngle;
    return e.engine.addMaterial(m);
}
int addPE(PyEngine& e, int id, const PyPolyEllipsoid& s, int mat, Real mass) {
    return e.engine.addPolyEllipsoid(id, s.shape, mat, mass);
}
// Many poly-ellipsoids in one call, in this order (slots follow it): ids, shapeIndex (into shapes),
// materials and masses are sequences of equal length (lists, tuples or numpy arrays).
void addPEs(PyEngine& e, const bp::object& ids, const bp::object& shapes, const bp::object& shapeIndex,
            const bp::object& materials, const bp::object& masses) {
    std::vector<const PyPolyEllipsoid*> lib;
    const int nShapes = int(bp::len(shapes));
    lib.reserve(nShapes);
    for (int k = 0; k < nShapes; ++k) {
        bp::extract<const PyPolyEllipsoid&> s(shapes[k]);
        if (!s.check())
            throw std::invalid_argument("addPolyEllipsoids: shapes[" + std::to_string(k) +
                                        "] is not a PolyEllipsoid");
        lib.push_back(&s());
    }
    // Each column as a Python sequence of its own (a list or tuple as it is, other sequences copied).
    const auto column = [](const bp::object& o, const char* name) {
        PyObject* f = PySequence_Fast(o.ptr(), name);
        if (!f) bp::throw_error_already_set();
        return bp::handle<>(f);
    };
    const bp::handle<> id = column(ids, "addPolyEllipsoids: ids must be a sequence"),
                       si = column(shapeIndex, "addPolyEllipsoids: shapeIndex must be a sequence"),
                       ma = column(materials, "addPolyEllipsoids: materials must be a sequence"),
                       ms = column(masses, "addPolyEllipsoids: masses must be a sequence");
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(id.get());
    if (PySequence_Fast_GET_SIZE(si.get()) != n || PySequence_Fast_GET_SIZE(ma.get()) != n ||
        PySequence_Fast_GET_SIZE(ms.get()) != n)
        throw std::invalid_argument("addPolyEllipsoids: ids, shapeIndex, materials and masses must have one "
                                    "entry per body (" +
                                    std::to_string(n) + " ids)");
    const auto integer = [](const bp::handle<>& col, Py_ssize_t i) {
        const long v = PyLong_AsLong(PySequence_Fast_GET_ITEM(col.get(), i));
        if (v == -1 && PyErr_Occurred()) bp::throw_error_already_set();
        return v;
    };
    for (Py_ssize_t i = 0; i < n; ++i) {
        const long yid = integer(id, i), k = integer(si, i), mat = integer(ma, i);
        const double mass = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(ms.get(), i));
        if (mass == -1 && PyErr_Occurred()) bp::throw_error_already_set();
        if (k < 0 || k >= nShapes)
            throw std::invalid_argument("addPolyEllipsoids: body " + std::to_string(yid) + ": shapeIndex " +
                                        std::to_string(k) + " is not among the " + std::to_string(nShapes) +
                                        " shapes");
        e.engine.addPolyEllipsoid(int(yid), lib[k]->shape, int(mat), mass);
    }
}
void reserve(PyEngine& e, int n) {
    e.engine.reserve(n);
}
// {structure: bytes} of the engine's containers (PolyEllipsoidEngine::memoryUse), and this
// binding's own per-slot objects.
bp::dict memoryUse(const PyEngine& e) {
    bp::dict d;
    for (const auto& [name, bytes] : e.engine.memoryUse())
        d[name] = (d.has_key(name) ? bp::extract<long>(d[name])() : 0L) + long(bytes);
    // A Python int of an id beyond the small-int cache: its object, and the pointer to it.
    d["bindings: id objects and read slots"] =
        long(e.idObjects.capacity() * sizeof(bp::object) + e.idObjects.size() * 32 + bytesOf(e.stateSlots));
    return d;
}
int addAngularPE(PyEngine& e, int id, const PyAngularPolyEllipsoid& s, int mat, Real mass) {
    return e.engine.addAngularPolyEllipsoid(id, s.shape, mat, mass);
}
int addSphere(PyEngine& e, int id, Real r, int mat, Real mass) {
    return e.engine.addSphere(id, r, mat, mass);
}
int addBox(PyEngine& e, int id, const Vector3r& ext, int mat) {
    return e.engine.addBox(id, ext, mat);
}
int addFacet(PyEngine& e, int id, const Vector3r& a, const Vector3r& b, const Vector3r& c, Real r, int mat) {
    return e.engine.addFacet(id, {a, b, c}, r, mat);
}
int addWall(PyEngine& e, int id, int axis, int sense, int mat) {
    return e.engine.addWall(id, axis, sense, mat);
}
int addNode(PyEngine& e, int id, Real mass) {
    return e.engine.addNode(id, mass);
}
int addPFacet(PyEngine& e, int id, int n1, int n2, int n3, Real r, int mat) {
    return e.engine.addPFacet(id, {n1, n2, n3}, r, mat);
}
void setMembranePressure(PyEngine& e, const bp::object& slots, Real pressure, const Vector3r& axisPoint,
                         const Vector3r& axisDir) {
    std::vector<int> s;
    const int n = int(bp::len(slots));
    s.reserve(n);
    for (int i = 0; i < n; ++i)
        s.push_back(bp::extract<int>(slots[i])());
    e.engine.setMembranePressure(s, pressure, axisPoint, axisDir);
}

void attachSheet(PyEngine& e, const std::shared_ptr<ElasticSheet>& sheet, Real radius, int material,
                 int firstId, const bp::object& clamps) {
    std::vector<std::array<int, 2>> c;
    const int n = int(bp::len(clamps));
    for (int i = 0; i < n; ++i)
        c.push_back({bp::extract<int>(clamps[i][0])(), bp::extract<int>(clamps[i][1])()});
    e.engine.attachSheet(sheet, checkFinite(radius, "radius"), material, firstId, c);
    e.stateSlotsFor = -1;
}

bp::list ids(const PyEngine& e) {
    bp::list l;
    for (int id : e.engine.bodies().yadeId)
        l.append(id);
    return l;
}
bp::list stateIds(PyEngine& e) {
    bp::list l;
    for (int s : e.readSlots())
        l.append(e.engine.bodies().yadeId[s]);
    return l;
}

// O.forces.addF/addT for every body that got a force or torque. The calls themselves are the floor of the
// exchange, so nothing else is made per call: the id objects are made once, and one YADE Vector3
// (held by Python, written through a reference to its Eigen storage) carries every force and
// torque, in one argument tuple reused for all calls (YADE's addF copies the vector).
void writeForces(PyEngine& e, const bp::object& forces) {
    const PolyEllipsoidEngine& eng = e.engine;
    const auto& yid = eng.bodies().yadeId;
    if (e.idObjects.size() != yid.size()) {
        e.idObjects.clear();
        for (int id : yid)
            e.idObjects.emplace_back(id);
        e.vector = bp::object(Vector3r::Zero().eval());
    }
    Vector3r& v = bp::extract<Vector3r&>(e.vector)();
    const bp::object addF = forces.attr("addF"), addT = forces.attr("addT");
    PyObject* args = PyTuple_New(2);
    if (!args) bp::throw_error_already_set();
    Py_INCREF(Py_None);
    PyTuple_SET_ITEM(args, 0, Py_None);
    Py_INCREF(e.vector.ptr());
    PyTuple_SET_ITEM(args, 1, e.vector.ptr());
    bp::handle<> hold(args);
    auto call = [&](const bp::object& fn, int slot, const Vector3r& x) {
        v = x;
        PyObject* id = e.idObjects[slot].ptr();
        Py_INCREF(id);
        PyObject* old = PyTuple_GET_ITEM(args, 0);
        PyTuple_SET_ITEM(args, 0, id);
        Py_DECREF(old);
        PyObject* r = PyObject_Call(fn.ptr(), args, nullptr);
        if (!r) bp::throw_error_already_set();
        Py_DECREF(r);
    };
    // A zero adds nothing: a membrane node under pressure alone has no torque, and the calls are the
    // cost here.
    const int yadeSlots = eng.yadeSlots(); // the sheet's nodes take their loads in the engine
    for (int s : eng.loadedSlots()) {
        if (s >= yadeSlots) break; // ascending
        const Vector3r& f = eng.force(s);
        const Vector3r& t = eng.torque(s);
        if (f != Vector3r::Zero()) call(addF, s, f);
        if (t != Vector3r::Zero()) call(addT, s, t);
    }
}

// states: the flat list Subdomain.getStateValuesFromIds returns for stateIds(): per body pos(3), vel(3),
// angVel(3), ori(4, as x y z w). forces: O.forces. cell: O.cell.hSize, velGrad, prevHSize, or None.
void step(PyEngine& e, const bp::object& states, Real dt, bp::object forces, const bp::object& hSize,
          const bp::object& velGrad, const bp::object& prevHSize) {
    const auto t0 = WallClock::now();
    PolyEllipsoidEngine& eng = e.engine;
    const std::vector<int>& slots = e.readSlots();
    const int n = int(slots.size());
    PyObject* list = states.ptr();
    if (!PyList_Check(list) || PyList_GET_SIZE(list) != 13 * n)
        throw std::invalid_argument("states must be a list of 13 numbers per body of stateIds() (" +
                                    std::to_string(13 * n) + ")");
    for (int i = 0; i < n; ++i) {
        const int s = slots[i];
        double v[13];
        bool plain = true; // all Python floats: read directly (the general conversion costs 2-3x)
        for (int k = 0; k < 13; ++k) {
            PyObject* x = PyList_GET_ITEM(list, 13 * i + k);
            plain = plain && PyFloat_CheckExact(x);
            v[k] = plain ? PyFloat_AS_DOUBLE(x) : PyFloat_AsDouble(x);
        }
        if (!plain && PyErr_Occurred()) bp::throw_error_already_set();
        BodyState st;
        st.pos = Vector3r(v[0], v[1], v[2]);
        st.vel = Vector3r(v[3], v[4], v[5]);
        st.angVel = Vector3r(v[6], v[7], v[8]);
        st.ori = Eigen::Quaterniond(v[12], v[9], v[10], v[11]); // YADE lists x y z w
        eng.setState(s, st);
    }
    if (hSize.is_none()) {
        eng.setCell(nullptr);
    } else {
        const Matrix3r h = bp::extract<Matrix3r>(hSize)();
        const Matrix3r g = bp::extract<Matrix3r>(velGrad)();
        const Matrix3r hp = bp::extract<Matrix3r>(prevHSize)();
        eng.setCell(&h, g, &hp);
    }
    const auto t1 = WallClock::now();
    eng.step(dt);
    const auto t2 = WallClock::now();
    writeForces(e, forces);
    const auto t3 = WallClock::now();
    e.timing.bridge += seconds(t0, t1) + seconds(t2, t3);
    e.timing.compute += seconds(t1, t2);
}

bp::dict counters(const PyEngine& e) {
    const EngineCounters& c = e.engine.counters();
    bp::dict d;
    d["steps"] = c.steps;
    d["pairsTested"] = c.pairsTested;
    d["contacts"] = c.contacts;
    d["newContacts"] = c.newContacts;
    d["pairsAsleep"] = c.pairsAsleep;
    d["nonConverged"] = c.nonConverged;
    d["broadPhaseRebuilds"] = c.broadRebuilds;
    d["candidatePairs"] = (long)e.engine.broadPhase().stats().candidatePairs;
    d["bridgeSeconds"] = e.timing.bridge;
    d["posesSeconds"] = c.posesSeconds;
    d["broadPhaseSeconds"] = c.broadSeconds;
    d["pairsSeconds"] = c.pairsSeconds;
    d["sumsSeconds"] = c.sumsSeconds;
    d["computeSeconds"] = e.timing.compute;
    return d;
}

// A new C-contiguous numpy array (numpy.empty) and its data, written from here through the buffer
// protocol: the module needs neither numpy's headers nor boost_numpy, only numpy at run time.
template <class T>
T* newArray(const bp::object& empty, bp::dict& out, const char* key, int n, int width, const char* dtype) {
    bp::object a = width == 1 ? empty(bp::make_tuple(n), dtype) : empty(bp::make_tuple(n, width), dtype);
    Py_buffer view;
    if (PyObject_GetBuffer(a.ptr(), &view, PyBUF_C_CONTIGUOUS | PyBUF_WRITABLE | PyBUF_FORMAT) != 0)
        bp::throw_error_already_set();
    const bool fits = view.itemsize == Py_ssize_t(sizeof(T)) && view.len == Py_ssize_t(sizeof(T)) * n * width;
    T* data = static_cast<T*>(view.buf);
    PyBuffer_Release(&view); // the array, held by out, keeps its memory
    if (!fits)
        throw std::logic_error(std::string("contacts: numpy gave an array of another layout for ") + key);
    out[key] = a;
    return data;
}

// Every real contact as columns of numpy arrays, in pair order: ids, contact point, normal, depth,
// normal and shear force on body 2, the total force on body 2, and the vector between the centroids
// (body 2's periodic image minus body 1).
bp::dict contacts(const PyEngine& e) {
    const PolyEllipsoidEngine& eng = e.engine;
    const auto& yid = eng.bodies().yadeId;
    std::vector<std::size_t> real;
    for (std::size_t i = 0; i < eng.pairs().size(); ++i) // under an ownership: those this rank counts
        if (eng.pairs()[i].real && eng.ownership().counts(eng.pairs()[i])) real.push_back(i);
    const int n = int(real.size());
    const bp::object empty = bp::import("numpy").attr("empty");
    bp::dict d;
    std::int64_t* id1 = newArray<std::int64_t>(empty, d, "id1", n, 1, "i8");
    std::int64_t* id2 = newArray<std::int64_t>(empty, d, "id2", n, 1, "i8");
    double* point = newArray<double>(empty, d, "contactPoint", n, 3, "f8");
    double* normal = newArray<double>(empty, d, "normal", n, 3, "f8");
    double* depth = newArray<double>(empty, d, "penetrationDepth", n, 1, "f8");
    double* fn = newArray<double>(empty, d, "normalForce", n, 3, "f8");
    double* fs = newArray<double>(empty, d, "shearForce", n, 3, "f8");
    double* force = newArray<double>(empty, d, "force", n, 3, "f8");
    double* branch = newArray<double>(empty, d, "centroidVector", n, 3, "f8");
    const auto put = [](double* row, const Vector3r& v) {
        for (int k = 0; k < 3; ++k)
            row[k] = v[k];
    };
    for (int k = 0; k < n; ++k) {
        const std::size_t i = real[k];
        const EnginePair& p = eng.pairs()[i];
        const EngineContact& c = eng.contactOf(i);
        id1[k] = yid[p.b1];
        id2[k] = yid[p.b2];
        put(point + 3 * k, c.geom.contactPoint);
        put(normal + 3 * k, c.geom.normal);
        depth[k] = c.geom.penetrationDepth;
        put(fn + 3 * k, c.phys.normalForce);
        put(fs + 3 * k, c.phys.shearForce);
        put(force + 3 * k, eng.pairForces(i).force2);
        put(branch + 3 * k, c.geom.branch1 - c.geom.branch2);
    }
    return d;
}

Matrix3r stress(const PyEngine& e, Real volume) {
    if (!(std::isfinite(volume) && volume > 0))
        throw std::invalid_argument("getStress: volume = " + std::to_string(volume) + " must be > 0");
    return loveWeberStress(e.engine, volume);
}
bp::tuple fabric(const PyEngine& e) {
    int n = 0;
    const Matrix3r F = fabricTensor(e.engine, &n);
    return bp::make_tuple(F, n);
}
Real coordination(const PyEngine& e, bool withBoundaries, bool skipFree) {
    return coordinationNumber(e.engine, withBoundaries, skipFree);
}
// ids: YADE ids of the dynamic poly-ellipsoids; their resultant is O.forces (forces) plus mass
// times gravity, as YADE's Shop::unbalancedForce makes it.
std::vector<Vector3r> resultantsOf(const PyEngine& e, const bp::object& forces, const bp::object& ids,
                                   const Vector3r& gravity) {
    const EngineBodies& b = e.engine.bodies();
    std::vector<int> slotOf;
    for (int s = 0; s < e.engine.yadeSlots(); ++s) { // a sheet's ids are no YADE body's
        const int id = b.yadeId[s];
        if (id >= int(slotOf.size())) slotOf.resize(id + 1, -1);
        slotOf[id] = s;
    }
    const bp::object f = forces.attr("f");
    const int n = int(bp::len(ids));
    std::vector<Vector3r> resultants;
    resultants.reserve(n);
    for (int k = 0; k < n; ++k) {
        const int id = bp::extract<int>(ids[k])();
        const int s = 0 <= id && id < int(slotOf.size()) ? slotOf[id] : -1;
        if (s < 0 || !isParticle(b.kind[s]))
            throw std::invalid_argument("unbalancedForce: body " + std::to_string(id) +
                                        " is not a poly-ellipsoid of the engine");
        resultants.push_back(bp::extract<Vector3r>(f(id))() + b.mass[s] * gravity);
    }
    return resultants;
}
Real unbalanced(const PyEngine& e, const bp::object& forces, const bp::object& ids, const Vector3r& gravity,
                bool useMaxForce) {
    return unbalancedForce(e.engine, resultantsOf(e, forces, ids, gravity), useMaxForce);
}
// (sumF, maxF, nF, sumC, nC): what unbalancedForce is made of, for a sum over ranks.
bp::tuple unbalancedSumsOf(const PyEngine& e, const bp::object& forces, const bp::object& ids,
                           const Vector3r& gravity) {
    const UnbalancedSums u = unbalancedSums(e.engine, resultantsOf(e, forces, ids, gravity));
    return bp::make_tuple(u.sumF, u.maxF, u.nF, u.sumC, u.nC);
}
// (sum n_b, N, N0, N1) over this rank's particles, for a sum over ranks.
bp::tuple coordinationCountsOf(const PyEngine& e, bool withBoundaries) {
    const CoordinationCounts c = coordinationCounts(e.engine, withBoundaries);
    return bp::make_tuple(c.sum, c.N, c.N0, c.N1);
}
// owners: per slot (ids() order), the rank owning the body.
void setOwnership(PyEngine& e, int rank, const bp::object& owners) {
    std::vector<int> o;
    const int n = int(bp::len(owners));
    o.reserve(n);
    for (int i = 0; i < n; ++i)
        o.push_back(bp::extract<int>(owners[i])());
    e.engine.setOwnership(rank, std::move(o));
}
// Under an ownership: the real contacts this rank counts, the followed pairs another worker computes
// too, and the real ones among them (the decomposition's redundant work).
bp::dict ownershipCounts(const PyEngine& e) {
    const PolyEllipsoidEngine& eng = e.engine;
    const Ownership& own = eng.ownership();
    long counted = 0, cross = 0, crossReal = 0, local = 0;
    for (const EnginePair& p : eng.pairs()) {
        counted += p.real && own.counts(p);
        cross += own.crossRank(p);
        crossReal += p.real && own.crossRank(p);
    }
    for (int s = 0; s < eng.bodies().size(); ++s)
        local += isParticle(eng.bodies().kind[s]) && own.local(s);
    bp::dict d;
    d["contacts"] = counted;
    d["crossRankPairs"] = cross;
    d["crossRankContacts"] = crossReal;
    d["pairs"] = long(eng.pairs().size());
    d["localParticles"] = local;
    d["bodies"] = eng.bodies().size();
    return d;
}
bp::list forcesOf(const PyEngine& e) {
    bp::list l;
    for (int s = 0; s < e.engine.bodies().size(); ++s)
        l.append(bp::make_tuple(e.engine.force(s), e.engine.torque(s)));
    return l;
}

// Takes over from's contacts after the scene's bodies changed (PolyEllipsoidEngine::adoptContacts),
// and from's timing, so that counters() runs on.
void adoptContacts(PyEngine& e, const PyEngine& from, bool refreshFriction, const bp::object& goneIds) {
    std::vector<int> gone;
    const int n = int(bp::len(goneIds));
    gone.reserve(n);
    for (int i = 0; i < n; ++i)
        gone.push_back(bp::extract<int>(goneIds[i])());
    e.engine.adoptContacts(from.engine, refreshFriction, gone);
    e.timing = from.timing;
}

std::string stateToText(const PyEngine& e) {
    return e.engine.stateToText();
}
void stateFromText(PyEngine& e, const std::string& s) {
    e.engine.stateFromText(s);
}
void setThreads(PyEngine& e, int threads) {
    e.engine.setThreads(threads);
}
int size(const PyEngine& e) {
    return e.engine.bodies().size();
}
Real smallestSize(const PyEngine& e) {
    return e.engine.smallestSize();
}

} // namespace

void exportEngine() {
    bp::class_<PyEngine, std::shared_ptr<PyEngine>, boost::noncopyable>(
        "EngineCore",
        "The compiled poly-ellipsoid engine (pkg/engine/PolyEllipsoidEngine). polyellipsoid.Engine "
        "drives it from O.engines; use that, not this, in scripts.",
        bp::no_init)
        .def("__init__",
             bp::make_constructor(&makeEngine, bp::default_call_policies(),
                                  (bp::arg("verletFraction") = 0.1, bp::arg("tolerance") = 1e-12,
                                   bp::arg("normalDamping") = 0.0, bp::arg("shearDamping") = 0.0,
                                   bp::arg("neverErase") = false, bp::arg("threads") = 0,
                                   bp::arg("law") = std::string("CundallStrack"), bp::arg("betan") = 0.0,
                                   bp::arg("betas") = 0.0, bp::arg("krot") = 0.0, bp::arg("ktwist") = 0.0,
                                   bp::arg("rollingFriction") = 0.0, bp::arg("sleepingPairs") = true,
                                   bp::arg("angularContactPoint") = std::string("patch"))))
        .def("addMaterial", &addMaterial, (bp::arg("young"), bp::arg("poisson"), bp::arg("frictionAngle")))
        .def("addPolyEllipsoid", &addPE,
             (bp::arg("id"), bp::arg("shape"), bp::arg("material"), bp::arg("mass")))
        .def("addPolyEllipsoids", &addPEs,
             (bp::arg("ids"), bp::arg("shapes"), bp::arg("shapeIndex"), bp::arg("materials"),
              bp::arg("masses")),
             "Many poly-ellipsoids at once, slots in this order: body i is ids[i], shapes[shapeIndex[i]], "
             "material index materials[i], mass masses[i] [kg].")
        .def("reserve", &reserve, bp::arg("n"), "Room for n bodies in all, before they are added.")
        .def("memoryUse", &memoryUse,
             "{structure: bytes} held by the engine's containers (capacity times element size).")
        .def("addAngularPolyEllipsoid", &addAngularPE,
             (bp::arg("id"), bp::arg("shape"), bp::arg("material"), bp::arg("mass")),
             "An angular poly-ellipsoid (AngularPolyEllipsoid); refused under law Mindlin and beside "
             "smooth poly-ellipsoids (ValueError naming the bodies).")
        .def("addSphere", &addSphere,
             (bp::arg("id"), bp::arg("radius"), bp::arg("material"), bp::arg("mass")))
        .def("addBox", &addBox, (bp::arg("id"), bp::arg("extents"), bp::arg("material")))
        .def("addFacet", &addFacet,
             (bp::arg("id"), bp::arg("v0"), bp::arg("v1"), bp::arg("v2"), bp::arg("radius"),
              bp::arg("material")))
        .def("addWall", &addWall, (bp::arg("id"), bp::arg("axis"), bp::arg("sense"), bp::arg("material")))
        .def("addNode", &addNode, (bp::arg("id"), bp::arg("mass")),
             "A GridNode that spans PFacets (it touches nothing itself); returns its slot.")
        .def("addPFacet", &addPFacet,
             (bp::arg("id"), bp::arg("node1"), bp::arg("node2"), bp::arg("node3"), bp::arg("radius"),
              bp::arg("material")),
             "A PFacet spanned by three node slots (from addNode); returns its slot.")
        .def("setMembranePressure", &setMembranePressure,
             (bp::arg("slots"), bp::arg("pressure"), bp::arg("axisPoint"), bp::arg("axisDirection")),
             "Pressure [Pa] on these PFacet slots along their inward normals (inward: towards the axis).")
        .def(
            "attachSheet", &attachSheet,
            (bp::arg("sheet"), bp::arg("radius"), bp::arg("material"), bp::arg("firstId"), bp::arg("clamps")),
            "The engine's own membrane (an ElasticSheet), after every body: its triangles swept by radius "
            "[m], with this material slot, ids firstId + t (nodes firstId + numTriangles + i); clamps: "
            "(node, wall slot) pairs, each node fixed and moved along the wall's axis with it.")
        .def("ids", &ids, "YADE ids of the bodies, in slot order.")
        .def("stateIds", &stateIds, "YADE ids of the bodies whose states step() takes, in that order.")
        .def("step", &step,
             (bp::arg("states"), bp::arg("dt"), bp::arg("forces"), bp::arg("hSize"), bp::arg("velGrad"),
              bp::arg("prevHSize")))
        .def("counters", &counters)
        .def("contacts", &contacts, "{column: numpy array} of the real contacts (polyellipsoid.contacts).")
        .def("stress", &stress, bp::arg("volume"), "Love-Weber stress [Pa], compression negative.")
        .def("fabric", &fabric, "(fabric tensor, number of particle-particle contacts)")
        .def("coordinationNumber", &coordination, (bp::arg("withBoundaries"), bp::arg("skipFree")),
             "Contacts per poly-ellipsoid (polyellipsoid.avgNumInteractions).")
        .def("unbalancedForce", &unbalanced,
             (bp::arg("forces"), bp::arg("ids"), bp::arg("gravity"), bp::arg("useMaxForce")),
             "YADE's unbalanced force over the bodies ids (polyellipsoid.unbalancedForce).")
        .def("unbalancedSums", &unbalancedSumsOf, (bp::arg("forces"), bp::arg("ids"), bp::arg("gravity")),
             "(sumF, maxF, nF, sumC, nC) of unbalancedForce, this rank's part under an ownership.")
        .def("coordinationCounts", &coordinationCountsOf, bp::arg("withBoundaries"),
             "(sum of contacts per particle, N, N0, N1) over this rank's particles.")
        .def("setOwnership", &setOwnership, (bp::arg("rank"), bp::arg("owners")),
             "Under yade.mpy: per slot (ids() order) the rank owning the body, and this process's rank.")
        .def("ownershipCounts", &ownershipCounts,
             "Under an ownership: contacts counted here, cross-rank pairs and contacts, pairs, local "
             "particles.")
        .def("forces", &forcesOf, "[(force, torque)] per slot, this step's contact sums.")
        .def("adoptContacts", &adoptContacts,
             (bp::arg("other"), bp::arg("refreshFriction") = false, bp::arg("goneIds") = bp::list()),
             "Before this core's first step: take over other's contacts (matched by YADE id pair, all "
             "their state), its counters and timing; drop those of bodies gone or in goneIds (ids erased "
             "since other was bound). refreshFriction: tan(phi) again from this core's materials.")
        .def("stateToText", &stateToText)
        .def("stateFromText", &stateFromText)
        .def("smallestSize", &smallestSize)
        .def("setThreads", &setThreads, bp::arg("threads"),
             "OpenMP threads from the next step on (0 = OpenMP's default).")
        .def("__len__", &size);
}

} // namespace pe::py
