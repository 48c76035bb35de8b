"""Recorder tests: this directory's helpers (``bag_samples``, ``recording_helpers``) importable
whatever pytest's import mode, and no helper process outliving its test."""

import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

HERE = str(Path(__file__).resolve().parent)
if HERE not in sys.path:
    sys.path.insert(0, HERE)


@pytest.fixture(autouse=True)
def _no_leftover_processes() -> Iterator[None]:
    """After each test, stop what the recording helpers started and a failure left running."""
    yield
    from recording_helpers import stop_leftovers

    stop_leftovers()
