// runSteps: the loop of polyellipsoid.run (py/polyellipsoid/driver.py), YADE's O.step() called from
// compiled code on the calling thread, with the GIL held throughout.
//
// Why: O.run(n, True) steps on YADE's worker thread while the caller waits without the GIL, so every
// PyRunner (the engine among them) must take the GIL and a fresh Python thread state from the waiting
// thread, each step; O.step() from the script's thread runs the same engines in the same order
// (Scene::moveToNextTimeStep, as YADE's SimulationFlow::singleAction) with no hand-over. A loop in C++
// costs less per step than one in Python bytecode; what it checks between steps is what
// SimulationFlow checks (stopAtIter, stopAtTime) plus the flags the Python side raises (O.pause() from
// a PyRunner, Ctrl-C) and the caller's callback.
#include "python/Exports.hpp"

#include <Python.h>
#include <boost/python.hpp>
#include <stdexcept>

namespace bp = boost::python;

namespace pe::py {

namespace {

// Attribute names made once: a lookup by an interned string skips building one each step.
struct Names {
    PyObject *iter, *stopAtIter, *time, *stopAtTime;
    Names()
        : iter(PyUnicode_InternFromString("iter")), stopAtIter(PyUnicode_InternFromString("stopAtIter")),
          time(PyUnicode_InternFromString("time")), stopAtTime(PyUnicode_InternFromString("stopAtTime")) {}
};

// The attribute `name` of `o` as a double (O.iter, O.stopAtIter, O.time, O.stopAtTime).
double numberAttr(PyObject* o, PyObject* name) {
    PyObject* v = PyObject_GetAttr(o, name);
    if (!v) bp::throw_error_already_set();
    const double x = PyFloat_AsDouble(v);
    Py_DECREF(v);
    if (x == -1.0 && PyErr_Occurred()) bp::throw_error_already_set();
    return x;
}

void setAttr(PyObject* o, PyObject* name, PyObject* value) {
    if (!value || PyObject_SetAttr(o, name, value) != 0) {
        Py_XDECREF(value);
        bp::throw_error_already_set();
    }
    Py_DECREF(value);
}

// Steps the scene of `omega` (a yade.wrapper.Omega) until, after a step: afterStep() returns true
// (afterStep, if not None, is called after every `every`-th step of this call), O.iter reaches
// O.stopAtIter (> 0; then O.stopAtIter = -1, as YADE's SimulationFlow), O.time reaches O.stopAtTime
// (> 0; then -1), or flags[0] is true (the Python side's reason: O.pause(), Ctrl-C). Pending signals
// are handled after each step, so that a Python SIGINT handler sets its flag there. An exception from
// a step, from afterStep or from a signal handler propagates, the scene where that step left it.
// Returns the number of steps made.
long runSteps(bp::object omega, bp::object afterStep, long every, bp::list flags) {
    if (every < 1) throw std::invalid_argument("every must be >= 1 [steps]");
    static const Names names;
    PyObject* o = omega.ptr();
    PyObject* step = PyObject_GetAttrString(o, "step");
    if (!step) bp::throw_error_already_set();
    const bp::object stepOwner{bp::handle<>(step)};
    PyObject* call = afterStep.is_none() ? nullptr : afterStep.ptr();
    PyObject* flagList = flags.ptr();
    if (PyList_GET_SIZE(flagList) < 1) throw std::invalid_argument("flags must hold one item");
    long done = 0;
    for (;;) {
        PyObject* r = PyObject_CallNoArgs(step);
        if (!r) bp::throw_error_already_set();
        Py_DECREF(r);
        ++done;
        if (PyErr_CheckSignals() != 0) bp::throw_error_already_set();
        if (call && done % every == 0) {
            PyObject* stop = PyObject_CallNoArgs(call);
            if (!stop) bp::throw_error_already_set();
            const int truth = PyObject_IsTrue(stop);
            Py_DECREF(stop);
            if (truth < 0) bp::throw_error_already_set();
            if (truth) break;
        }
        const double stopAtIter = numberAttr(o, names.stopAtIter);
        if (stopAtIter > 0 && numberAttr(o, names.iter) == stopAtIter) {
            setAttr(o, names.stopAtIter, PyLong_FromLong(-1));
            break;
        }
        const double stopAtTime = numberAttr(o, names.stopAtTime);
        if (stopAtTime > 0 && numberAttr(o, names.time) >= stopAtTime) {
            setAttr(o, names.stopAtTime, PyFloat_FromDouble(-1.0));
            break;
        }
        const int raised = PyObject_IsTrue(PyList_GET_ITEM(flagList, 0));
        if (raised < 0) bp::throw_error_already_set();
        if (raised) break;
    }
    return done;
}

} // namespace

void exportDriver() {
    bp::def("runSteps", runSteps,
            (bp::arg("omega"), bp::arg("afterStep"), bp::arg("every"), bp::arg("flags")),
            "The loop of polyellipsoid.run (use that): O.step() from compiled code with the GIL held until,\n"
            "after a step, afterStep() (called every `every` steps, if not None) returns true, O.stopAtIter\n"
            "or O.stopAtTime is reached (then reset to -1, as YADE), or flags[0] is true. Returns the\n"
            "number of steps made [-].\n\n"
            ">>> runSteps(O, None, 1, [False])");
}

} // namespace pe::py
