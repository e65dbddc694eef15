"""Puts this checkout's package first on sys.path and loads YADE, so tests run against the tree."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'py'))

import polyellipsoid  # noqa: E402,F401  (imports YADE first)
