"""The widest margins: among the shortest chains of s-intervals, one whose smallest margin is the
largest possible (and the shortest chain whose every margin is at least a given one).

What a margin is (section 4.1 of the seed paper). A plan is a chain ``Θ_1 … Θ_k`` of s-intervals:
``Θ_k`` spans a period, ``Θ_1`` is a single step, and before the action that collapses ``Θ_j``
the part lies in ``s(Θ_{j+1})`` shifted into ``Θ_j``. Centred, it leaves
``ε_j = (|Θ_j| − |s(Θ_{j+1})|) / 2`` on each side: the part may be off by any angle below ``ε_j``
before that action and the result is the same (``Θ_j`` is closed on the left and open on the
right). No plan of the same actions does better at that step: for *any* jaw angles with margins
``ε'_j``, take ``Θ'_j`` the smallest s-interval holding every orientation the part can have before
action ``j`` (disturbances included). The images of monotone maps are intervals whose hull is the
image of the hull, so ``Θ'_j ⊇ s(Θ'_{j+1}) ± ε'_j`` and ``ε'_j ≤ (|Θ'_j| − |s(Θ'_{j+1})|)/2``:
every plan is dominated by a chain, and the chain's margins are the plan's best ones. So
"largest smallest margin among plans of length k" is "largest bottleneck among chains of length k".

The search. A chain's links only compare widths, so feasibility with every margin ``≥ μ`` is
decided greedily (the paper's Theorem 1 argument with a threshold): from the widest single step
``W_1``, take each time the widest s-interval with ``|s(Θ)| ≤ W_j − 2μ``; any other chain with
margins ``≥ μ`` is at every level at most as wide (induction: its next image is at most
``W'_j − 2μ ≤ W_j − 2μ``). Hence the shortest length ``L(μ)`` is nondecreasing in ``μ`` and the
answer is ``μ* = max {μ : L(μ) ≤ k}``. The greedy needs only the frontier of s-intervals
(:mod:`.frontier`); with it one greedy run costs ``O(k log F)``, and a batch of thresholds runs
at once. The set ``{μ : L(μ) ≤ k}`` is ``(0, μ*]``, closed because each chain's feasible set is
closed, and ``μ*`` is the bottleneck of some chain. The search brackets it: every feasible probe
``μ`` yields a chain whose actual bottleneck ``b(μ) ≥ μ`` is feasible too (jump the lower end to
it), every infeasible probe lowers the upper end, and it stops when ``b⁺ = b · (1 + 1e−12)`` is
infeasible: then no chain of length ``k`` has a bottleneck above ``b⁺``, so ``μ* = b`` to 1e−12.

Ties: a link must shrink the image by more than ``STRICT_TOL`` (as in the paper's planner), so
exact ties are never read as progress.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .banded import BandedStepFunction
from .errors import PlanningError
from .frontier import Frontier, frontier
from .planner import SInterval
from .tolerances import STRICT_TOL

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Thresholds evaluated together in one batched greedy run.
BATCH = 48
#: Single-threshold jumps between batched rounds.
JUMPS = 3
#: ``μ*`` is found to this relative precision (then ``μ* · (1 + RELATIVE)`` is infeasible).
RELATIVE = 1e-12
#: Realisations of a frontier pair within this (radians) count as the same pair when choosing
#: which one to use (float noise between symmetric copies).
SAME_PAIR_TOL = 1e-12


class MarginSearchError(PlanningError):
    """No chain meets the request (raised inside the core, turned into a coded refusal)."""

    code = "no_chain"

    def __init__(self, message: str, *, best_margin: float | None) -> None:
        super().__init__(message)
        self.best_margin = best_margin


@dataclass(frozen=True)
class ChainResult:
    """The chosen chain ``Θ_1 … Θ_k`` (paper order) and what the search established.

    Attributes:
        chain: the s-intervals, ``Θ_1`` (a single step) first, ``Θ_k`` (a period) last.
        bottleneck: the smallest margin of the chain (radians), None for a one-step plan.
        shortest_length: the length of the shortest plan without a margin requirement.
        class_start: the step (index in one turn) whose value band opens the class of
            orientations the chain collapses (``Θ_k``'s first step).
        levels: ``(first step, number of steps)`` of each ``Θ_j`` (indices in one turn).
    """

    chain: list[SInterval]
    bottleneck: float | None
    shortest_length: int
    class_start: int
    levels: list[tuple[int, int]]


class _Problem:
    """The chain search of one banded transfer function: frontier, first step and target."""

    def __init__(self, f: BandedStepFunction, period: float, order: int) -> None:
        m = len(f)
        if m % order:
            raise PlanningError(f"{m} steps do not split into {order} periods")
        self.f = f
        self.m = m
        self.r = m // order
        self.period = period
        self.a, self.b, self.lo, self.hi = f.extended(turns=2)
        single = self.a[1 : m + 1] - self.b[:m]
        self.first_width = float(single.max())
        # Among (nearly) equally wide steps the first one, as the paper's planner does.
        self.first_left = int(np.flatnonzero(single >= self.first_width - SAME_PAIR_TOL)[0])
        target = self.hi[np.arange(m) + self.r - 1] - self.lo[:m]
        target = np.where(f.clean, target, np.inf)
        self.target_image = float(target.min())
        self.target_images = target
        self.front: Frontier = frontier(f, order)
        self.x = self.front.image_width
        self.w = self.front.width
        self._x_ext = np.concatenate([self.x, [0.0, 0.0, 0.0]])
        self._x_list: list[float] = self.x.tolist()
        self._w_list: list[float] = self.w.tolist()

    # --- the greedy with threshold μ, batched over thresholds ------------------------------

    def greedy(self, mus: FloatArray, max_length: int) -> tuple[IntArray, FloatArray]:
        """Length of the greedy chain for each threshold (0 when it does not reach a period
        within ``max_length`` steps) and the chain's actual bottleneck.

        States are frontier indices plus three extra ones: the first step, "done" (a period
        reached) and "dead" (no wider interval admissible); each level is a handful of array
        operations over the whole batch.
        """
        mus = np.asarray(mus, dtype=float)
        count = len(mus)
        if self.r == 1:
            return np.ones(count, dtype=np.intp), np.full(count, np.inf)
        n = len(self.w)
        start, done, dead = n, n + 1, n + 2
        w_ext, cap, reach_ok = self._states()
        x, x_ext, target = self.x, self._x_ext, self.target_image
        twomu = 2.0 * mus
        state = np.full(count, start, dtype=np.intp)
        length = np.zeros(count, dtype=np.intp)
        bottleneck = np.full(count, np.inf)
        # Per level a fixed handful of operations on the batch: a state that is done stays done
        # (its width is +inf) and a dead one stays dead (-inf, no admissible next interval).
        for level in range(2, max_length + 1):
            cur = w_ext[state]
            loose = cur - twomu
            q = x.searchsorted(loose, side="right")
            q -= 1
            np.minimum(q, cap[state], out=q)
            running = state != done
            reach = loose >= target
            reach &= reach_ok[state]
            nxt = w_ext[q]
            grow = nxt > cur
            # the margin of this link: to the period-wide target, else to the next interval
            margin = cur - np.where(reach, target, x_ext[q])
            margin *= 0.5
            np.minimum(bottleneck, margin, out=bottleneck, where=(reach | grow) & running)
            newly = reach & running
            length[newly] = level
            state = np.where(reach, done, np.where(grow, q, dead))
            if level % 8 == 0 and not np.any((state != done) & (state != dead)):
                break
        return length, bottleneck

    def _states(self) -> tuple[FloatArray, IntArray, NDArray[np.bool_]]:
        """Per state: its width, the strict cap on the next frontier index, and whether the
        period-wide target is strictly admissible from it (cached)."""
        cached = getattr(self, "_state_arrays", None)
        if cached is not None:
            return cached  # type: ignore[no-any-return]
        n = len(self.w)
        w_ext = np.concatenate([self.w, [self.first_width, np.inf, -np.inf]])
        cap = np.searchsorted(self.x, w_ext - STRICT_TOL, side="left") - 1
        cap[n + 1] = n + 1  # done stays done
        cap[n + 2] = -1
        reach_ok = self.target_image < w_ext - STRICT_TOL
        reach_ok[n + 2] = False
        self._state_arrays = (w_ext, cap.astype(np.intp), reach_ok)
        return self._state_arrays

    def feasible_length(self, mu: float, max_length: int) -> tuple[int, float]:
        """``greedy`` for one threshold, in plain Python (cheaper than arrays for one chain)."""
        if self.r == 1:
            return 1, math.inf
        x, w = self._x_list, self._w_list
        width, bottleneck = self.first_width, math.inf
        target = self.target_image
        for level in range(2, max_length + 1):
            loose, strict = width - 2.0 * mu, width - STRICT_TOL
            if target <= loose and target < strict:
                return level, min(bottleneck, (width - target) / 2)
            q = min(bisect.bisect_right(x, loose), bisect.bisect_left(x, strict)) - 1
            if q < 0 or w[q] <= width:
                return 0, bottleneck
            bottleneck = min(bottleneck, (width - x[q]) / 2)
            width = w[q]
        return 0, bottleneck

    def upper_bound(self, length: int) -> float:
        """No chain of ``length`` steps has a bottleneck above this (radians).

        The margins of a chain telescope: ``2 Σ ε_j = W_1 − T + Σ_{j≥2} (|Θ_j| − |s(Θ_j)|)``,
        and every interval gains at most the frontier's largest ``w − x`` (the period-wide one
        ``T − x_T``), so ``(length − 1) · 2μ ≤ W_1 − x_T + (length − 2) · max gain``.
        """
        if length < 2:
            return math.inf
        gain = float(np.max(self.w - self.x)) if len(self.w) else 0.0
        bound = (self.first_width - self.target_image + (length - 2) * gain) / (2 * (length - 1))
        return min(self.period, bound * (1 + 1e-9) + 8 * float(np.spacing(self.period)))

    # --- the chain itself -----------------------------------------------------------------

    def chain(self, mu: float) -> tuple[list[SInterval], list[tuple[int, int]]]:
        """The greedy chain at threshold ``mu`` (it must reach a period) and its levels as
        ``(first step, number of steps)``; the last level's first step opens the class."""
        m, r = self.m, self.r
        a, b, lo, hi = (v.tolist() for v in (self.a, self.b, self.lo, self.hi))
        xs, ws = self._x_list, self._w_list
        lefts, steps = self.front.left.tolist(), self.front.steps.tolist()
        left = self.first_left
        out = [SInterval(b[left], a[left + 1], lo[left], hi[left])]
        levels = [(left, 1)]
        if r == 1:
            return out, levels
        width = self.first_width
        for _ in range(len(self.front) + 2):
            loose, strict = width - 2.0 * mu, width - STRICT_TOL
            if self.target_image <= loose and self.target_image < strict:
                # The period-wide interval: among (nearly) equal ones the first at or after the
                # current left end (the paper's choice for the rectangle).
                ties = np.flatnonzero(self.target_images <= self.target_image + SAME_PAIR_TOL)
                i = int(ties[np.argmin((ties - left) % m)])
                out.append(SInterval(b[i], b[i] + self.period, lo[i], hi[i + r - 1]))
                levels.append((i, r))
                return out, levels
            q = min(bisect.bisect_right(xs, loose), bisect.bisect_left(xs, strict)) - 1
            if q < 0 or ws[q] <= width:
                raise PlanningError("the chain search lost its chain (numerical fault)")
            i0, ell = lefts[q], steps[q]
            # Shifting by whole periods gives the same pair; take the copy whose left end comes
            # first at or after the current one.
            i = (left + (i0 - left) % r) % m
            out.append(SInterval(b[i], a[i + ell], lo[i], hi[i + ell - 1]))
            levels.append((i, ell))
            width, left = ws[q], i
        raise PlanningError("the chain search did not converge")

    # --- searches over μ ------------------------------------------------------------------

    def best_threshold(self, max_length: int, lo: float) -> float:
        """``μ*``: the largest threshold whose greedy chain still has at most ``max_length``
        steps, given a feasible ``lo`` (see the module docstring).

        Between batched rounds a few single-threshold "jumps" run (probe just above the current
        bottleneck; if feasible, its chain's bottleneck is the new lower end): the final check
        that ``lo⁺`` is infeasible is such a jump, and it costs one chain instead of a batch.
        """
        hi = self.upper_bound(max_length)
        # Margins are differences of angles of up to a few radians: below this they are noise.
        floor = 8 * float(np.spacing(self.period))
        while True:
            for _ in range(JUMPS):
                probe = lo + max(RELATIVE * lo, floor)
                if probe >= hi:
                    return lo
                length, bottleneck = self.feasible_length(probe, max_length)
                if length == 0:
                    return lo
                # The probe is feasible; its chain's bottleneck may be larger (a jump), or
                # smaller by rounding (an ulp of the widths).
                lo = max(probe, bottleneck)
            probe = lo + max(RELATIVE * lo, floor)
            if probe >= hi:
                return lo
            if hi / probe > 4.0:
                mus = np.geomspace(probe, hi, BATCH + 2)[1:-1]
            else:
                mus = np.linspace(probe, hi, BATCH + 2)[1:-1]
            lengths, bottlenecks = self.greedy(mus, max_length)
            feasible = lengths > 0
            if feasible.any():
                best = int(np.flatnonzero(feasible)[-1])
                lo = max(lo, float(mus[best]), float(bottlenecks[best]))
            above = np.flatnonzero(~feasible & (mus > lo))
            if len(above):
                hi = min(hi, float(mus[above[0]]))

    def best_any_length(self) -> float | None:
        """The largest smallest margin of a plan of any length (radians); None when a period is
        one step (no margins)."""
        if self.r == 1:
            return None
        cap = len(self.front) + 3
        length, bottleneck = self.greedy(np.array([0.0]), cap)
        if length[0] == 0:
            return 0.0
        return self.best_threshold(cap, float(bottleneck[0]))


def widest_margin_chain(
    f: BandedStepFunction,
    period: float,
    order: int,
    *,
    min_margin: float | None = None,
) -> ChainResult:
    """The chain of the shortest plan with the largest smallest margin.

    Args:
        f: the (banded) transfer function.
        period, order: its period ``T`` (radians) and ``2π / T``.
        min_margin: if given (radians), the shortest chain whose every margin is at least this
            large, and among those one with the largest smallest margin.

    Returns:
        The chain in the paper's order and its bottleneck.

    Raises:
        MarginSearchError: no chain reaches a period (``best_margin`` None: the transfer function
            cannot be oriented), or none with every margin ``≥ min_margin`` (``best_margin``: the
            best smallest margin of any length).
    """
    problem = _Problem(f, period, order)
    if problem.r == 1:
        # One step per period: the first action is the plan, and the band opening the step must
        # hold no member at rest (else a part could stay outside the step's value band).
        if not f.clean.all():
            raise MarginSearchError(
                "a discontinuity band can hold a resting part: no step is certain", best_margin=None
            )
        chain, levels = problem.chain(0.0)
        return ChainResult(chain, None, 1, levels[-1][0], levels)
    cap = len(problem.front) + 3
    shortest, b0 = problem.feasible_length(0.0, cap)
    if shortest == 0:
        raise MarginSearchError("no chain of s-intervals reaches a period", best_margin=None)
    target = shortest
    lo = b0
    if min_margin is not None and min_margin > 0:
        target, b_min = problem.feasible_length(min_margin, cap)
        if target == 0:
            best = problem.best_any_length()
            raise MarginSearchError(
                f"no plan has every margin at least {math.degrees(min_margin):.4g} deg",
                best_margin=best,
            )
        lo = b_min
    mu = problem.best_threshold(target, lo)
    chain, levels = problem.chain(mu)
    margins = [(chain[j].width - chain[j + 1].image_width) / 2 for j in range(len(chain) - 1)]
    return ChainResult(chain, min(margins) if margins else None, shortest, levels[-1][0], levels)


def best_margin_any_length(f: BandedStepFunction, period: float, order: int) -> float | None:
    """The largest smallest margin any plan of any length reaches (radians)."""
    return _Problem(f, period, order).best_any_length()
