"""The plain vectorised planning loop: the baseline that ``plan()`` is measured against.

Validation and hull (``make_part``), the transfer function, its period, the seed paper's greedy
chain of s-intervals (``find_s_intervals``: one vectorised binary search over every left end per
step, O(m log m) a step) and the recovery of the jaw angles (eq. 2). Nothing else: no
widest-margin search, no verification, no robustness report, no plan document. This is the
least any planner that returns a shortest plan must do, so ``plan()``'s time over this loop's,
measured in the same process and interleaved, is the price of everything ``plan()`` adds.
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from orient_planner_pkg.core.part import make_part
from orient_planner_pkg.core.planner import find_s_intervals, recover_plan
from orient_planner_pkg.core.symmetry import smallest_period
from orient_planner_pkg.core.transfer import Action, parse_action, transfer_function_of


def loop_plan(vertices: ArrayLike, action: str | Action = "squeeze") -> list[float]:
    """Jaw angles (world radians, execution order, not wrapped) of the greedy shortest plan."""
    part = make_part(vertices)
    f = transfer_function_of(part, parse_action(action))
    period, _order = smallest_period(f)
    steps, _final = recover_plan(find_s_intervals(f, period))
    return [s.jaw_angle for s in steps]
