"""polyellipsoid.run (py/polyellipsoid/driver.py) against YADE's O.run(n, True): the same bits, and
the same behaviour for stops, pauses, errors and Ctrl-C."""
import os
import signal
import sys
import threading

import pytest

import polyellipsoid as pe
from yade import wrapper as W, utils
from yade.minieigenHP import Vector3

O = W.Omega()


def ninePebbles(extra=()):
    """The README's example (nine pebbles dropped on a wall), with `extra` engines before Newton."""
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e8, poisson=.3, frictionAngle=.5, density=2650))
    s = pe.PolyEllipsoid((1e-3, .7e-3, .6e-3, .5e-3, .5e-3, .35e-3))
    O.bodies.append([pe.body(s, mat, pos=Vector3(0, 0, 2e-3 * k)) for k in range(1, 10)])
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine()] + list(extra) + [W.NewtonIntegrator(damping=.3, gravity=(0, 0, -9.81))]
    O.dt = .5 * pe.criticalTimeStep()


def states():
    return [(repr(b.state.pos), repr(b.state.ori), repr(b.state.vel), repr(b.state.angVel)) for b in O.bodies] + \
        [(repr(O.forces.f(b.id)), repr(O.forces.t(b.id))) for b in O.bodies]


def test_same_bits_as_O_run():
    ninePebbles()
    O.run(700, True)
    ref = (states(), O.iter, O.time, O.stopAtIter)
    ninePebbles()
    assert pe.run(700) == 700
    assert (states(), O.iter, O.time, O.stopAtIter) == ref
    assert ref[1] == 700 and ref[3] == -1   # O.run resets stopAtIter, so does run


def test_periodic_engines_run_at_the_same_steps():
    got = {}
    calls = sys.modules['__main__'].__dict__.setdefault('peDriverCalls', [])  # where PyRunners run
    for how in ('O.run', 'pe.run'):
        ninePebbles([W.PyRunner(command='peDriverCalls.append(O.iter)', iterPeriod=7)])
        del calls[:]
        O.run(50, True) if how == 'O.run' else pe.run(50)
        got[how] = list(calls)
    assert got['O.run'] == got['pe.run'] and len(got['O.run']) > 5


def test_pause_from_a_pyrunner_stops_after_that_step_as_O_run():
    ends = {}
    for how in ('O.run', 'pe.run'):
        ninePebbles([W.PyRunner(command='O.pause()', iterPeriod=7, initRun=False)])
        n = O.run(100, True) if how == 'O.run' else pe.run(100)
        ends[how] = (O.iter, O.stopAtIter, states())
        if how == 'pe.run':
            assert n == O.iter
    assert ends['O.run'] == ends['pe.run']
    assert ends['O.run'][1] == 100   # left set, as YADE leaves it


def test_pause_is_restored_after_the_run():
    before = W.Omega.__dict__['pause']
    ninePebbles()
    pe.run(3)
    assert W.Omega.__dict__['pause'] is before


def test_stop_at_iter_and_time_set_meanwhile():
    ninePebbles([W.PyRunner(command='O.stopAtIter = O.iter + 3', iterPeriod=1, nDo=2, initRun=False)])
    O.run(100, True)
    ref = O.iter
    ninePebbles([W.PyRunner(command='O.stopAtIter = O.iter + 3', iterPeriod=1, nDo=2, initRun=False)])
    pe.run(100)
    assert O.iter == ref < 100
    ninePebbles()
    O.stopAtTime = 20.5 * O.dt
    assert pe.run() == 21 and O.stopAtTime == -1


def test_error_in_a_pyrunner_propagates_as_under_O_run():
    runner = 'if O.iter == 5: raise ValueError("boom at five")'
    ninePebbles([W.PyRunner(command=runner, iterPeriod=1)])
    with pytest.raises(RuntimeError) as ref:
        O.run(10, True)
    refIter = O.iter
    ninePebbles([W.PyRunner(command=runner, iterPeriod=1)])
    with pytest.raises(RuntimeError) as got:
        pe.run(10)
    assert O.iter == refIter == 5
    assert 'boom at five' in str(got.value) and str(got.value).splitlines()[0] == str(ref.value).splitlines()[0]
    pe.run(2)   # the scene steps on afterwards (the PyRunner raises at step 5 only)
    assert O.iter == 7


def test_after_step_every_and_its_stop():
    ninePebbles()
    seen = []

    def after():
        seen.append(O.iter)
        return O.iter >= 40

    assert pe.run(100, after, every=10) == 40
    assert seen == [10, 20, 30, 40]
    # called after the last step too
    seen.clear()
    pe.run(5, lambda: seen.append(O.iter))
    assert seen == [41, 42, 43, 44, 45]

    def fails():
        raise KeyError('afterStep failed')

    with pytest.raises(KeyError, match='afterStep failed'):
        pe.run(10, fails, every=3)
    assert O.iter == 48


def test_ctrl_c_ends_the_run_after_a_whole_step():
    if threading.current_thread() is not threading.main_thread():
        pytest.skip('signals reach the main thread only')
    # A process started in the background by a shell without job control inherits SIGINT ignored,
    # and Python then leaves it so: pe.run takes over Ctrl-C only from Python's default handler.
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        ninePebbles()
        pe.run(1)
        timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        with pytest.raises(KeyboardInterrupt, match='interrupted after step'):
            pe.run(10 ** 8)
        timer.join()
        k = O.iter
        got = states()
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, before)
    ninePebbles()
    O.run(k, True)
    assert states() == got   # no step was cut short


def test_no_locals_copied_into_main_globals():
    # YADE's PyRunner (updateGlobals) copies the innermost Python frame's locals into __main__'s
    # globals under O.step(): run's loop frame has none.
    main = sys.modules['__main__'].__dict__
    ninePebbles()
    pe.run(3, lambda: False)
    assert not {'flags', 'omegaPause', 'interrupt', 'afterStep', 'every', 'nSteps'} & set(main)


def test_arguments_are_checked():
    ninePebbles()
    with pytest.raises(ValueError, match='nSteps'):
        pe.run(2.5)
    with pytest.raises(ValueError, match='every'):
        pe.run(10, lambda: False, every=0)
    with pytest.raises(ValueError, match='afterStep'):
        pe.run(10, afterStep=3)
    with pytest.raises(RuntimeError, match='within a run'):
        pe.run(3, lambda: pe.run(1))
    assert O.iter == 1


def test_the_engine_runs_on_its_short_command_and_a_checkpoint_on_the_importing_one(tmp_path):
    """Running, the engine's PyRunner calls the name the package put in builtins (YADE compiles the
    command at every step) without updateGlobals; pe.save writes the command that imports the
    package, so the checkpoint runs in a process that never imported it, on the same bits."""
    import subprocess
    ninePebbles()
    runner = O.engines[1]
    assert runner.updateGlobals is False
    pe.run(300)
    assert runner.command == "__polyellipsoid_step__('polyEllipsoidEngine')"
    path = str(tmp_path / 'nine.yade.gz')
    pe.save(path)
    assert runner.command == "__polyellipsoid_step__('polyEllipsoidEngine')"
    pe.run(200)
    here = states()
    script = ("import sys; sys.path.append('/usr/lib/x86_64-linux-gnu/yade-double/py'); import yade\n"
              "from yade import wrapper as W\nO = W.Omega()\nO.load(%r)\n"
              "assert 'polyellipsoid' not in sys.modules\n"
              "assert O.engines[1].command.startswith('__import__'), O.engines[1].command\n"
              "O.run(200, True)\nassert O.engines[1].command.startswith('__polyellipsoid_step__')\n"
              "print(repr([(repr(b.state.pos), repr(b.state.ori), repr(b.state.vel), repr(b.state.angVel)) "
              "for b in O.bodies] + [(repr(O.forces.f(b.id)), repr(O.forces.t(b.id))) for b in O.bodies]))\n" % path)
    env = dict(os.environ, PYTHONPATH=os.path.join(os.path.dirname(__file__), '..', '..', 'py'),
               OMP_NUM_THREADS='1')
    out = subprocess.run(['/usr/bin/python3', '-c', script], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip().splitlines()[-1] == repr(here)
