"""The planning core imports neither rclpy nor any ROS message package (functional core)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import orient_planner_pkg.core as core

CORE = Path(core.__file__).parent


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def test_no_module_under_the_core_imports_rclpy_or_a_msgs_package() -> None:
    files = sorted(CORE.rglob("*.py"))
    assert files
    for path in files:
        for name in _imported_modules(path):
            top = name.split(".")[0]
            assert top != "rclpy", path
            assert not top.endswith(("_msgs", "_srvs", "_interfaces")), (path, name)


def test_plan_imports_and_runs_without_loading_rclpy() -> None:
    code = (
        "import sys; from orient_planner_pkg import plan; plan([(0,0),(2,0),(0,1)]); "
        "bad = [m for m in sys.modules if m == 'rclpy' or m.split('.')[0].endswith('_msgs')]; "
        "print(bad); sys.exit(1 if bad else 0)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout + done.stderr
