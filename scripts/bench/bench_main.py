"""The main job's cost by phase: scripts/triaxialMembrane.py (defaults: 300 pebbles in the engine's
elastic sheet; spheres=1, the same sample of volume-equivalent spheres; and membrane=gridpfacet, the
pebbles in YADE's own membrane, the script's former default, as the reference) run as it is, each in
its own process, with O.timingEnabled and the engine's counters. The last lines give the targets:
the pebbles' cost per step in the run over the spheres' (>= 1.5), and the pebbles' wall time over
gridpfacet's (<= 0.35). ``--paper``: the same for `make paper`'s run (1,700 pebbles, cyclic; the
default membrane and gridpfacet only). ``--filed``: also the script as it stood when the issue that
set these targets was filed (main at commit FILED_COMMIT, "today's script" of its text: 101 s then),
built from git in build/bench/filed-<commit> and run as it was, timed as a whole: the wall time's
target against it (its gridpfacet reference has become faster with the engine since).

Phases (seconds of wall time, and microseconds per step):
- the engine's PyRunner, split into its compiled work by phase (pe.counters(): posesSeconds,
  broadPhaseSeconds, pairsSeconds, sumsSeconds, and the rest of computeSeconds), the exchange with
  YADE (bridgeSeconds: bulk read of the states, forces and torques written back), and the
  PyRunner's own cost (its execTime minus the engine's stepSeconds: YADE's pyRunString compiling
  and running the command, the engine's bookkeeping in Python);
- every other YADE engine of O.engines (execTime): ForceResetter, NewtonIntegrator (and with
  gridpfacet the InteractionLoop of the membrane's node links);
- the script between steps (the time spent in the afterStep it hands to pe.run: controller and
  recording), the driver (pe.run's loop minus engines and afterStep: YADE's step outside its
  engines and the loop itself), and the script outside the run (sample, membrane, results);
- wall: the whole script, from its first line to its last.
The table's lines add up to the wall time: engines + script between steps + driver + script outside
the run. The driver is what nothing else accounts for; it is a few per cent at most (the quick mode's
test checks that the sum of the measured parts is within 5 % of the wall time).

With ``--drivers``: the per-step cost of ways of stepping (O.run(n, True), a Python loop of O.step(),
pe.run, and O.run under other sys.setswitchinterval values), timed in alternating rounds on the
README's nine-pebble scene and on the membrane scene at three points of the default run (after 2,000
steps: compaction; after 10,000: consolidation; after the shear of the quick run: shear), without the
script's controller (the platens and membrane go on as the script left them).

Run: /usr/bin/python3 scripts/bench/bench_main.py [--quick] [--paper] [--no-reference] [--filed] [--drivers]
     [--out build/bench] [-- name=value ...  (passed to triaxialMembrane.py)]
Writes build/bench/main.csv and main.png (and drivers.csv with --drivers), the runs' output in
build/bench/main-pebbles, main-spheres and main-gridpfacet; prints the tables.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, '..', '..')
SCRIPT = os.path.join(ROOT, 'scripts', 'triaxialMembrane.py')
# A shorter run of the same script: fewer pebbles, 1 % of axial strain (about a fifth of the steps).
QUICK = ['nParticles=60', 'axialStrain=0.01']
# Both runs stop by 60,000 steps: the pebbles' default run takes 32,384; the spheres' consolidation did
# not converge within 139,000 steps (unbalanced force or platen error out of tolerance), and the
# script's own maxSteps (600,000) is 25 minutes.
MAX_STEPS = ['maxSteps=60000']
# `make paper`'s run: the paper's size and load, to the script's own maxSteps.
PAPER = ['nParticles=1700', 'loading=cyclic']
# Main when issue 21 (a membrane that costs less than its sample) was filed.
FILED_COMMIT = 'd828a8c'
COMPILED = ('posesSeconds', 'broadPhaseSeconds', 'pairsSeconds', 'sumsSeconds')
CSV_COLUMNS = ['run', 'phase', 'seconds', 'usPerStep']


def runScript(args):
    """Runs the membrane script with `args` (name=value) as the script it is. In a namespace of its
    own, not runpy's: YADE publishes engine labels through __builtins__ as a module, which runpy's
    temporary __main__ holds as a dict."""
    import builtins
    sys.argv = [SCRIPT] + list(args)
    with open(SCRIPT) as f:
        code = compile(f.read(), SCRIPT, 'exec')
    try:
        exec(code, {'__name__': '__main__', '__file__': SCRIPT, '__builtins__': builtins})
    except SystemExit as e:
        if e.code not in (None, 0):
            raise


def child(outPath, scriptArgs):
    """In a fresh process: run the membrane script as a script (__main__), timed, and write what was
    measured to outPath (JSON)."""
    sys.path.insert(0, os.path.join(ROOT, 'py'))
    t0 = time.perf_counter()
    import polyellipsoid as pe
    from yade import wrapper
    O = wrapper.Omega()
    O.timingEnabled = True
    spent = {'loop': 0., 'afterStep': 0., 'afterStepCalls': 0}
    run = pe.run

    def timedRun(nSteps=-1, afterStep=None, every=1):
        def timedAfterStep():
            a = time.perf_counter()
            try:
                return afterStep()
            finally:
                spent['afterStep'] += time.perf_counter() - a
                spent['afterStepCalls'] += 1
        a = time.perf_counter()
        try:
            return run(nSteps, None if afterStep is None else timedAfterStep, every)
        finally:
            spent['loop'] += time.perf_counter() - a

    pe.run = timedRun  # the script calls pe.run: its time and its afterStep's are measured
    runScript(scriptArgs)
    wall = time.perf_counter() - t0
    engines = [dict(name=e.label or type(e).__name__, kind=type(e).__name__, seconds=1e-9 * e.execTime,
                    calls=e.execCount) for e in O.engines]
    c = pe.counters()
    with open(outPath, 'w') as f:
        json.dump(dict(args=list(scriptArgs), wall=wall, steps=O.iter, engines=engines,
                       counters={k: v for k, v in c.items() if isinstance(v, (int, float))}, **spent), f)


def measure(name, scriptArgs, where, out):
    """Runs the script in a child process, its output in out/main-<name>; returns its measurements
    (dict)."""
    path = os.path.join(where, name + '.json')
    outDir = os.path.join(out, 'main-' + name)
    args = list(scriptArgs) + ['outDir=%r' % outDir, 'overwrite=1', 'progressSeconds=1e9']
    t0 = time.time()
    subprocess.run([sys.executable, os.path.abspath(__file__), '--child', path, '--'] + args, check=True,
                   stdout=subprocess.DEVNULL)
    with open(path) as f:
        m = json.load(f)
    m['name'] = name
    print('%s: %d steps in %.0f s' % (name, m['steps'], time.time() - t0), flush=True)
    return m


def filedRun(scriptArgs, out):
    """Builds main as of FILED_COMMIT (its Python module only) from this repository's git and runs
    its membrane script with `scriptArgs`; returns {'name': 'filed', 'wall': s, 'steps': n}."""
    ref = os.path.abspath(os.path.join(out, 'filed-' + FILED_COMMIT))
    if not os.path.exists(os.path.join(ref, 'py', 'polyellipsoid', '_polyellipsoid.so')):
        os.makedirs(ref, exist_ok=True)
        tar = subprocess.run(['git', '-C', ROOT, 'archive', FILED_COMMIT], check=True, capture_output=True).stdout
        subprocess.run(['tar', '-x', '-C', ref], input=tar, check=True)
        subprocess.run(['cmake', '-S', ref, '-B', os.path.join(ref, 'build'), '-G', 'Ninja',
                        '-DCMAKE_BUILD_TYPE=Release'], check=True, stdout=subprocess.DEVNULL)
        subprocess.run(['ninja', '-C', os.path.join(ref, 'build'), '_polyellipsoid'], check=True,
                       stdout=subprocess.DEVNULL)
    outDir = os.path.join(os.path.abspath(out), 'main-filed')
    args = [a for a in scriptArgs if not a.startswith('maxSteps=')] + ['outDir=%r' % outDir, 'overwrite=1']
    t0 = time.perf_counter()
    subprocess.run([sys.executable, os.path.join(ref, 'scripts', 'triaxialMembrane.py')] + args, check=True,
                   stdout=subprocess.DEVNULL, cwd=ref)
    wall = time.perf_counter() - t0
    steps = 0
    with open(os.path.join(outDir, 'summary.txt')) as f:
        for line in f:
            if line.startswith('steps '):
                steps = int(line.split()[1].rstrip(','))
    print('filed (%s): %d steps in %.0f s' % (FILED_COMMIT, steps, wall), flush=True)
    return dict(name='filed', wall=wall, steps=steps)


def phases(m):
    """The phases of one run, in table order: (label, seconds, depth); depth 1 lines split the line
    above them."""
    c = m['counters']
    rows = []
    engineSum = 0.
    for e in m['engines']:
        engineSum += e['seconds']
        if e['kind'] == 'PyRunner' and e['name'] == 'polyEllipsoidEngine':
            rows.append(('engine PyRunner (%s)' % e['name'], e['seconds'], 0))
            for k in COMPILED:
                rows.append(('compiled: ' + k[:-len('Seconds')], c[k], 1))
            rows.append(('compiled: other', c['computeSeconds'] - sum(c[k] for k in COMPILED), 1))
            rows.append(('exchange with YADE (bridge)', c['bridgeSeconds'], 1))
            rows.append(('PyRunner and Python of the engine', e['seconds'] - c['stepSeconds'], 1))
        else:
            rows.append(('YADE %s' % e['name'], e['seconds'], 0))
    outside = m['wall'] - m['loop']
    driver = m['loop'] - engineSum - m['afterStep']
    rows += [('script between steps (afterStep)', m['afterStep'], 0),
             ('driver (pe.run loop, YADE outside engines)', driver, 0),
             ('script outside the run (set-up, results)', outside, 0),
             ('wall', m['wall'], 0)]
    return rows


def accounted(m):
    """Engines + afterStep + the script outside the run: the measured parts, against the wall time
    (what the driver line is made of is what they leave)."""
    return sum(e['seconds'] for e in m['engines']) + m['afterStep'] + (m['wall'] - m['loop'])


def table(runs):
    """Text table of the runs side by side, and the ratio of the first run to the second per step."""
    per = [dict((label, (s, d)) for label, s, d in phases(m)) for m in runs]
    labels = [label for label, _, _ in phases(runs[0])]
    for m in runs[1:]:
        labels += [label for label, _, _ in phases(m) if label not in labels]
    head = '%-46s' % 'phase' + ''.join('%12s %10s' % (m['name'] + ' [s]', 'us/step') for m in runs)
    if len(runs) >= 2:
        head += ' %9s' % 'ratio'
    lines = [head, '%-46s' % 'steps' + ''.join('%12d %10s' % (m['steps'], '') for m in runs)]
    for label in labels:
        depth = next(p[label][1] for p in per if label in p)
        text = '%-46s' % (('  ' * depth) + label)
        vals = []
        for m, p in zip(runs, per):
            if label in p:
                s = p[label][0]
                vals.append(1e6 * s / max(1, m['steps']))
                text += '%12.2f %10.1f' % (s, vals[-1])
            else:
                vals.append(None)
                text += '%12s %10s' % ('-', '-')
        if len(runs) >= 2 and None not in vals[:2] and vals[1] > 0:
            text += ' %9.2f' % (vals[0] / vals[1])
        lines.append(text)
    return '\n'.join(lines)


def targets(runs):
    """The issue's targets as lines: a run's stepping cost per step (its pe.run loop: engines, the script
    between steps, the driver; set-up and results left out) of the pebbles over the spheres' (at least
    1.5: the particles should be what costs), and the whole wall time of the default membrane over
    gridpfacet's (at most 0.35)."""
    by = {m['name']: m for m in runs}
    lines = []
    perStep = {k: m['loop'] / max(1, m['steps']) for k, m in by.items() if 'loop' in m}
    if 'spheres' in by:
        lines.append('per step in the run: pebbles %.0f us, spheres %.0f us: %.2fx (target >= 1.5)' % (
            1e6 * perStep['pebbles'], 1e6 * perStep['spheres'], perStep['pebbles'] / perStep['spheres']))
    if 'gridpfacet' in by:
        lines.append('wall time: pebbles in the sheet %.1f s, in gridpfacet %.1f s: %.2f (target <= 0.35); '
                     'per step %.2f' % (by['pebbles']['wall'], by['gridpfacet']['wall'],
                                        by['pebbles']['wall'] / by['gridpfacet']['wall'],
                                        perStep['pebbles'] / perStep['gridpfacet']))
    if 'filed' in by:
        lines.append('wall time: pebbles in the sheet %.1f s, the script when the targets were set (%s) %.1f s: '
                     '%.2f (target <= 0.35)' % (by['pebbles']['wall'], FILED_COMMIT, by['filed']['wall'],
                                               by['pebbles']['wall'] / by['filed']['wall']))
    return '\n'.join(lines)


def writeCsv(runs, path):
    with open(path + '.tmp', 'w', newline='') as f:
        w = csv.writer(f, lineterminator='\n')
        w.writerow(CSV_COLUMNS)
        for m in runs:
            w.writerow([m['name'], 'steps', m['steps'], ''])
            for label, s, _ in phases(m):
                w.writerow([m['name'], label, '%.6g' % s, '%.6g' % (1e6 * s / max(1, m['steps']))])
    os.replace(path + '.tmp', path)


def plot(runs, path):
    """Stacked bars of microseconds per step, one bar a run, one colour a top-level phase."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 3.5))
    labels = []
    for m in runs:
        labels += [lb for lb, _, d in phases(m) if d == 0 and lb != 'wall' and lb not in labels]
    for k, m in enumerate(runs):
        left = 0.
        got = {lb: s for lb, s, d in phases(m) if d == 0}
        for j, lb in enumerate(labels):
            us = 1e6 * max(0., got.get(lb, 0.)) / max(1, m['steps'])
            ax.barh(k, us, left=left, color='C%d' % (j % 10), label=lb if k == 0 else None)
            left += us
    ax.set_yticks(range(len(runs)))
    ax.set_yticklabels([m['name'] for m in runs])
    ax.set_xlabel('wall time per step [us]')
    ax.legend(fontsize=7, loc='center left', bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# --- ways of stepping ----------------------------------------------------------------------------
DRIVERS = ['O.run(n, True)', 'O.run, switchinterval 5e-3', 'O.run, switchinterval 1e-6', 'O.step() loop',
           'pe.run(n)']


def stepWith(option, n):
    """n steps of the current scene by `option` (one of DRIVERS)."""
    import polyellipsoid as pe
    from yade import wrapper
    O = wrapper.Omega()
    interval = sys.getswitchinterval()
    if 'switchinterval' in option:
        sys.setswitchinterval(float(option.split()[-1]))
    try:
        if option.startswith('O.run'):
            O.run(n, True)
        elif option == 'O.step() loop':
            step = O.step
            for _ in range(n):
                step()
        else:
            pe.run(n)
    finally:
        sys.setswitchinterval(interval)


def timeDrivers(scene, n, rounds):
    """Per option: one dict per round (us per step: wall, engines, the engine PyRunner's own cost,
    the rest = the driver's), the options' order reversed from round to round."""
    import polyellipsoid as pe
    from yade import wrapper
    O = wrapper.Omega()
    O.timingEnabled = True
    got = {o: [] for o in DRIVERS}
    stepWith('pe.run(n)', 50)  # warm
    for r in range(rounds):
        for option in (DRIVERS if r % 2 == 0 else DRIVERS[::-1]):
            e0 = [e.execTime for e in O.engines]
            s0 = pe.counters()['stepSeconds']
            t0 = time.perf_counter()
            stepWith(option, n)
            wall = time.perf_counter() - t0
            de = [1e-9 * (e.execTime - a) for e, a in zip(O.engines, e0)]
            runner = sum(d for d, e in zip(de, O.engines) if e.label == 'polyEllipsoidEngine')
            own = runner - (pe.counters()['stepSeconds'] - s0)
            got[option].append(dict(scene=scene, wall=1e6 * wall / n, engines=1e6 * sum(de) / n,
                                    pyRunnerOwn=1e6 * own / n, driver=1e6 * (wall - sum(de)) / n))
    return got


def ninePebbles():
    """The README's example: nine pebbles dropped on a wall."""
    import polyellipsoid as pe
    from yade import wrapper as W, utils
    from yade.minieigenHP import Vector3
    O = W.Omega()
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e8, poisson=.3, frictionAngle=.5, density=2650))
    s = pe.PolyEllipsoid((1e-3, .7e-3, .6e-3, .5e-3, .5e-3, .35e-3))
    O.bodies.append([pe.body(s, mat, pos=Vector3(0, 0, 2e-3 * k)) for k in range(1, 10)])
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.engines = [W.ForceResetter(), pe.Engine(), W.NewtonIntegrator(damping=.3, gravity=(0, 0, -9.81))]
    O.dt = .5 * pe.criticalTimeStep()
    pe.run(200)


def driverChild(outPath, which, n, rounds, where):
    """In a fresh process: one scene (`which`: 'nine', or script arguments for the membrane), then
    the drivers timed on it; rows to outPath (JSON)."""
    sys.path.insert(0, os.path.join(ROOT, 'py'))
    import polyellipsoid  # noqa: F401
    if which == 'nine':
        ninePebbles()
        scene = 'nine pebbles'
    else:
        args = json.loads(which)
        runScript(args + ['outDir=%r' % os.path.join(where, 'drivers'), 'overwrite=1', 'progressSeconds=1e9'])
        scene = 'membrane, ' + ' '.join(args)
    got = timeDrivers(scene, n, rounds)
    with open(outPath, 'w') as f:
        json.dump(got, f)


def median(xs):
    xs = sorted(xs)
    return 0.5 * (xs[(len(xs) - 1) // 2] + xs[len(xs) // 2])


def drivers(where, out, quick):
    # (scene, steps per chunk, rounds): the membrane's steps cost ~100 times the nine pebbles'
    membrane = [['maxSteps=2000'], ['maxSteps=10000']] + [QUICK if quick else ['axialStrain=0.01']]
    scenes = [('nine', 2000 if quick else 10000, 3 if quick else 5)]
    scenes += [(json.dumps(a), 200 if quick else 1000, 3) for a in membrane]
    rows = []
    for which, steps, rounds in scenes:
        path = os.path.join(where, 'drivers.json')
        subprocess.run([sys.executable, os.path.abspath(__file__), '--driver-child', path, which, str(steps),
                        str(rounds), where], check=True, stdout=subprocess.DEVNULL)
        with open(path) as f:
            got = json.load(f)
        ref = got[DRIVERS[0]]
        for option in DRIVERS:
            rs = got[option]
            rows.append(dict(scene=rs[0]['scene'], option=option, steps=steps, rounds=rounds,
                             wall=median(r['wall'] for r in rs), engines=median(r['engines'] for r in rs),
                             pyRunnerOwn=median(r['pyRunnerOwn'] for r in rs), driver=median(r['driver'] for r in rs),
                             ratio=median(r['wall'] / q['wall'] for r, q in zip(rs, ref))))
        print('timed the drivers on %s' % rows[-1]['scene'], flush=True)
    cols = ['scene', 'option', 'steps', 'rounds', 'wall', 'engines', 'pyRunnerOwn', 'driver', 'ratio']
    path = os.path.join(out, 'drivers.csv')
    with open(path, 'w', newline='') as f:
        w = csv.DictWriter(f, cols, lineterminator='\n')
        w.writeheader()
        for r in rows:
            w.writerow({k: ('%.4g' % r[k] if isinstance(r[k], float) else r[k]) for k in cols})
    print('\nWays of stepping, us per step (medians over the alternating rounds; ratio: wall over O.run(n, True)\'s '
          'of the same round, median):')
    print('%-44s %-28s %9s %9s %12s %9s %7s' % ('scene', 'option', 'wall', 'engines', 'PyRunner own', 'driver',
                                                'ratio'))
    for r in rows:
        print('%-44s %-28s %9.1f %9.1f %12.1f %9.1f %7.2f' % (r['scene'][:44], r['option'], r['wall'], r['engines'],
                                                             r['pyRunnerOwn'], r['driver'], r['ratio']))
    print('wrote %s' % path)


def main():
    if len(sys.argv) > 2 and sys.argv[1] == '--child':
        return child(sys.argv[2], sys.argv[4:] if sys.argv[3:4] == ['--'] else sys.argv[3:])
    if len(sys.argv) > 2 and sys.argv[1] == '--driver-child':
        return driverChild(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), sys.argv[6])
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--quick', action='store_true', help='a shorter run: %s' % ' '.join(QUICK))
    ap.add_argument('--drivers', action='store_true', help='also time the ways of stepping')
    ap.add_argument('--no-main', action='store_true', help='skip the two runs of the script (with --drivers)')
    ap.add_argument('--no-reference', action='store_true',
                    help="skip the run with membrane='gridpfacet' (YADE's own membrane, the script's former default)")
    ap.add_argument('--paper', action='store_true',
                    help="the paper's size instead (%s): the default membrane against gridpfacet, no spheres"
                    % ' '.join(PAPER))
    ap.add_argument('--filed', action='store_true',
                    help='also the membrane script as of commit %s, when the targets were set' % FILED_COMMIT)
    ap.add_argument('--out', default=os.path.join('build', 'bench'))
    ap.add_argument('scriptArgs', nargs='*', help='name=value for triaxialMembrane.py (after --)')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    base = (PAPER if a.paper else MAX_STEPS + (QUICK if a.quick else [])) + a.scriptArgs
    with tempfile.TemporaryDirectory(prefix='bench_main_') as where:
        if not a.no_main:
            runs = [measure('pebbles', base, where, a.out)]
            if not a.paper:
                runs.append(measure('spheres', base + ['spheres=1'], where, a.out))
            if not a.no_reference:
                runs.append(measure('gridpfacet', base + ['membrane=gridpfacet'], where, a.out))
            filed = [filedRun(base, a.out)] if a.filed else []
            print()
            print(table(runs))
            for m in runs:
                print('%s: measured parts (engines, afterStep, outside the run) %.1f s of %.1f s wall (%.1f %%)' % (
                    m['name'], accounted(m), m['wall'], 100 * accounted(m) / m['wall']))
            print(targets(runs + filed))
            path = os.path.join(a.out, 'main.csv')
            writeCsv(runs, path)
            try:
                plot(runs, os.path.join(a.out, 'main.png'))
            except ImportError:
                pass
            print('wrote %s' % path)
        if a.drivers:
            drivers(where, a.out, a.quick)


if __name__ == '__main__':
    main()
