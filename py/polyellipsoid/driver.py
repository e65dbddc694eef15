"""Stepping a YADE scene from the script's own thread: ``run(nSteps)``, O.run(nSteps, True) without
its hand-over of the GIL.

What YADE does (2023.02a, core/yadeWrapper.cpp and core/SimulationFlow.cpp): ``O.run(n, True)`` sets
O.stopAtIter = O.iter + n, starts YADE's worker thread, and waits for it in a loop that releases the
GIL and sleeps 40 ms at a time (so it returns up to 40 ms after the last step). The worker runs
Scene::moveToNextTimeStep (every engine of O.engines in order), then stops when O.iter reaches
O.stopAtIter (resetting it to -1) or O.time reaches O.stopAtTime, or after the step in which
O.pause() was called. Every PyRunner on that worker takes the GIL with PyGILState_Ensure: a
thread state made and freed each time, tens of microseconds per PyRunner per step.
``O.step()`` runs the same moveToNextTimeStep on the calling thread, holding the GIL, and nothing
else. ``run`` loops over O.step() in compiled code (``_polyellipsoid.runSteps``) and checks between
steps what YADE's worker checks, so it gives the same steps, bit for bit, as O.run(n, True).
"""
import signal
import threading

from ._yade import wrapper
from ._polyellipsoid import runSteps

__all__ = ['run']

# The arguments of the runSteps call in progress. Not locals of the frame that calls runSteps: a
# PyRunner with updateGlobals (YADE's default; the engine's has it off) run by O.step() copies the locals of
# the innermost Python frame into __main__'s globals at every call, and a frame with no locals
# copies nothing (a script's own loop of O.step() at module level copies its globals onto
# themselves; in a function it would spread its locals into the script's globals).
_call = []


def _loop():
    return runSteps(*_call[-1])


def run(nSteps=-1, afterStep=None, every=1):
    """Run the scene for ``nSteps`` steps on this thread, as ``O.run(nSteps, True)`` does, without
    handing the GIL to YADE's worker thread at every PyRunner (the poly-ellipsoid engine is one):
    15-20 us less per PyRunner and step (measured: scripts/bench/bench_main.py --drivers), and no
    wait of up to 40 ms at the end. Returns the number of steps made.

    Behaves as O.run(nSteps, True) for a YADE script:

    - the same engines in the same order each step (O.step(): Scene::moveToNextTimeStep), so the
      same bits; O.iter, O.time, engines' iterPeriod / virtPeriod as under O.run;
    - stops when O.iter reaches O.stopAtIter (set to O.iter + nSteps if nSteps > 0, else left as it
      is: -1 runs until stopped) or O.time reaches O.stopAtTime (> 0), each reset to -1 then, as
      YADE; a PyRunner may change either meanwhile;
    - O.pause() called during the run (from a PyRunner or from ``afterStep``) ends it after the
      current step, as under O.run (O.stopAtIter then stays set, as O.run leaves it);
    - an exception in a step (a PyRunner's, as YADE's RuntimeError 'PyRunner error ...') or in
      ``afterStep`` propagates, the scene left where that step stopped;
    - Ctrl-C (on the main thread) ends the run after the current step, with KeyboardInterrupt; a
      second Ctrl-C interrupts the step itself.

    Unlike O.run, O.running is False meanwhile (O.step() refuses a running scene, so does this),
    and the caller's thread is busy: no other Python code runs but PyRunners and ``afterStep``.

    :param nSteps: steps to run [-]; <= 0: until O.stopAtIter, O.stopAtTime, O.pause(), or
        ``afterStep`` says so.
    :param afterStep: None, or a function of no argument called after every ``every``-th step of
        this run, the last one included (the scene complete, as after O.step()); a true return
        value ends the run.
    :param every: steps between calls of ``afterStep`` [-], >= 1.

    >>> import polyellipsoid as pe
    >>> pe.run(1000)                                   # as O.run(1000, True)
    1000
    >>> pe.run(-1, afterStep=lambda: pe.unbalancedForce() < 0.01, every=100)   # until settled
    """
    O = wrapper.Omega()
    if int(nSteps) != nSteps:
        raise ValueError('run: nSteps = %r must be an integer [steps]' % (nSteps,))
    if int(every) != every or every < 1:
        raise ValueError('run: every = %r must be an integer >= 1 [steps]' % (every,))
    if afterStep is not None and not callable(afterStep):
        raise ValueError('run: afterStep = %r must be None or a function of no argument' % (afterStep,))
    if O.running:
        raise RuntimeError('run: the scene is running (O.run without wait): O.pause() or O.wait() first')
    if _call:
        raise RuntimeError('run: called from within a run (a PyRunner or afterStep)')
    if nSteps > 0:
        O.stopAtIter = O.iter + int(nSteps)
    if O.subStepping:
        O.subStepping = False  # as YADE's worker: sub-stepping is for O.step() by hand
    flags = [None]  # why the run stops early: 'pause' or 'interrupt'
    omegaPause = wrapper.Omega.pause

    def pause(self):
        flags[0] = 'pause'

    interrupt = None
    if threading.current_thread() is threading.main_thread() and \
            signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        def interrupt(signum, frame):
            if flags[0] == 'interrupt':
                raise KeyboardInterrupt
            flags[0] = 'interrupt'
        signal.signal(signal.SIGINT, interrupt)
    # O.pause() does nothing while the scene is not running on YADE's worker: here it marks the
    # end of the run instead. Every Omega() shares its class, so every handle on the scene sees it.
    wrapper.Omega.pause = pause
    _call.append((O, afterStep, int(every), flags))
    try:
        done = _loop()
    finally:
        _call.pop()
        wrapper.Omega.pause = omegaPause
        if interrupt is not None:
            signal.signal(signal.SIGINT, signal.default_int_handler)
    if flags[0] == 'interrupt':
        raise KeyboardInterrupt('polyellipsoid.run: interrupted after step %d' % O.iter)
    return done
