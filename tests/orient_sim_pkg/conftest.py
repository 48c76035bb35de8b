"""Puts this directory on ``sys.path`` so the simulator's tests can ``import sim_cases``."""

from __future__ import annotations

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
