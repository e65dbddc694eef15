"""Finds and imports the YADE that Debian ships, so the package also works from plain /usr/bin/python3.

YADE's Vector3/Quaternion/Matrix3 converters must be registered before the compiled module is used:
importing yade does that.
"""
import os
import sys

YADE_PY_DIRS = ('/usr/lib/x86_64-linux-gnu/yade-double/py', '/usr/lib/x86_64-linux-gnu/yade/py')

if 'yade' not in sys.modules:
    # Plain python3: run YADE's OpenMP loops on one thread, as the yade launcher does without -j.
    # OpenMP's default (all cores) made NewtonIntegrator 500x slower on a loaded 2-core machine
    # (8 ms against 16 us per step for 100 bodies), and it cannot be changed once YADE is loaded.
    os.environ.setdefault('OMP_NUM_THREADS', '1')
try:
    import yade  # noqa: F401  (inside `yade script.py` this is already loaded)
except ImportError:
    for d in YADE_PY_DIRS:
        if os.path.isdir(d) and d not in sys.path:
            sys.path.append(d)
    import yade  # noqa: F401

from yade import wrapper  # noqa: E402,F401
from yade.minieigenHP import Vector3, Quaternion, Matrix3  # noqa: E402,F401
