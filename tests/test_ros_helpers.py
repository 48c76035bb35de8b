"""The shared ROS test helpers themselves: domain ids that concurrent runs do not share."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import ros_helpers

HERE = Path(__file__).resolve().parent


def test_domain_ids_claimed_by_another_process_are_not_handed_out() -> None:
    ours = [ros_helpers.next_domain_id() for _ in range(20)]
    assert len(set(ours)) == len(ours)
    assert all(ros_helpers.DOMAIN_MIN <= d <= ros_helpers.DOMAIN_MAX for d in ours)
    code = (
        f"import json, sys; sys.path.insert(0, {str(HERE)!r}); import ros_helpers as rh; "
        "print(json.dumps([rh.next_domain_id() for _ in range(20)]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    theirs = json.loads(out.stdout.strip().splitlines()[-1])
    assert len(set(theirs)) == len(theirs)
    assert not set(ours[-ros_helpers.DOMAINS_HELD_MAX :]) & set(theirs)
