"""``orient-plan`` on hostile part files: each one line ``error: …`` with its reason and exit 2,
within bounded time, never a traceback."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

EXE = shutil.which("orient-plan", path=str(Path(sys.executable).parent))
TRIANGLE = '{"vertices":[[0,0],[40,0],[0,30]]}'


def square(k: float, offset: float = 0.0) -> bytes:
    pts = [[x * k + offset, y * k] for x, y in ((0, 0), (60, 0), (60, 40), (0, 40))]
    return json.dumps({"vertices": pts}).encode()


def sparse(path: Path) -> None:
    with path.open("wb") as f:  # 65 MiB of zeros without writing them
        f.truncate(65 * 1024 * 1024)


HOSTILE: dict[str, tuple[bytes | Callable[[Path], None], str]] = {
    "invalid UTF-8": (b'{"vertices":\xff\xfe}', "not UTF-8"),
    "random bytes": (bytes(range(256)) * 4, "not"),
    "zero bytes": (b"", "empty"),
    "10^5-deep nesting": (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
    "a repeated key": (TRIANGLE[:-1].encode() + b',"vertices":[]}', "appears twice"),
    "an integer of 5,000 digits": (
        TRIANGLE.replace("40", "4" * 5000).encode(),
        "cannot hold",
    ),
    "1e200 coordinates": (square(1e200), "beyond the 1e+60"),
    "subnormal coordinates": (square(5e-324), "subnormal"),
    "a small part far from the origin": (square(1.0, 1e17), "cannot resolve"),
    "a self-touching outline": (
        json.dumps({"vertices": [[0, 0], [4, 0], [2, 2], [4, 4], [0, 4], [2, 2]]}).encode(),
        "crosses or touches itself",
    ),
    "a file over 64 MiB": (sparse, "larger than"),
}


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_a_hostile_part_file_exits_2_with_one_error_line(tmp_path: Path, name: str) -> None:
    assert EXE is not None
    content, needle = HOSTILE[name]
    path = tmp_path / "part.json"
    if callable(content):
        content(path)
    else:
        path.write_bytes(content)
    done = subprocess.run(
        [EXE, str(path)], capture_output=True, text=True, timeout=60, env=dict(os.environ)
    )
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), done.stderr
    assert needle in lines[0]
    assert len(lines[0]) < 600
