"""Shared test fixtures. This directory is on ``sys.path`` (rootdir conftest, no __init__.py), so
test modules import helpers as ``from ros_helpers import ...``."""

from ros_helpers import ros_domain

__all__ = ["ros_domain"]
