"""The README's first script prints what the README says it prints."""
import os
import re
import subprocess

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')


def _blocks(section):
    """The indented blocks (4 spaces) of a README section, in order, as text."""
    text = open(os.path.join(ROOT, 'README.md')).read()
    body = text.split('## ' + section + '\n', 1)[1].split('\n## ', 1)[0]
    blocks, cur = [], []
    for line in body.split('\n'):
        if line.startswith('    ') or (cur and line == ''):
            cur.append(line[4:])
        elif cur:
            blocks.append('\n'.join(cur).strip('\n'))
            cur = []
    if cur:
        blocks.append('\n'.join(cur).strip('\n'))
    return blocks


def test_the_first_script_prints_what_the_readme_shows(tmp_path):
    script, printed = _blocks('A first script')
    path = tmp_path / 'heap.py'
    path.write_text(script + '\n')
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, 'py'), OMP_NUM_THREADS='1')
    out = subprocess.run(['/usr/bin/python3', str(path)], env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    got = [l for l in out.stdout.splitlines() if not l.startswith('Using python version')]
    assert got == printed.splitlines()
    assert re.search(r'step \d+', got[0])
