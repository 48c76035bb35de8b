"""Draw recorded and re-simulated traces of each trial on one figure: the part yaw after every
action (deg, unwrapped from the placement) when the bag has ground truth, else the jaw gap after
every close (mm). The first divergence is marked. Writes a PNG (matplotlib, Agg backend).
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.ticker import MaxNLocator

from .compare import TrialComparison


def _unwrapped_deg(values: list[float | None], start: float | None) -> list[float]:
    """Degrees, each value moved by whole turns to lie within 180° of the one before."""
    out: list[float] = []
    previous = None if start is None else math.degrees(start)
    for v in values:
        if v is None:
            out.append(math.nan)
            continue
        d = math.degrees(v)
        if previous is not None:
            d = previous + math.remainder(d - previous, 360.0)
        out.append(d)
        previous = d
    return out


def draw_comparisons(
    comparisons: list[TrialComparison], path: Path, *, title: str = "", ground_truth: bool = True
) -> Path:
    """Write the figure to ``path`` (parents created) and return it."""
    n = max(1, len(comparisons))
    fig, axes = plt.subplots(n, 1, figsize=(9.0, 2.6 * n + 0.6), squeeze=False)
    for ax, c in zip(axes[:, 0], comparisons, strict=False):
        steps = list(c.steps)
        if ground_truth:
            x = [0, *[s.action for s in steps]]
            start = c.recorded_initial_yaw
            rec = _unwrapped_deg([start, *[s.recorded_yaw for s in steps]], None)
            first = None if math.isnan(rec[0]) else math.radians(rec[0])
            sim_yaws = [c.resimulated_initial_yaw, *[s.resimulated_yaw for s in steps]]
            sim = _unwrapped_deg(sim_yaws, first)
            ax.plot(x, rec, "o", color="tab:orange", ms=7, mfc="none", label="recorded")
            ax.plot(x, sim, "-", marker=".", color="tab:blue", lw=1.2, label="re-simulated")
            ax.set_ylabel("part yaw (°)")
        else:
            closes = [s for s in steps if s.label.endswith(" close")]
            x = [s.action for s in closes]
            rec = [math.nan if s.recorded_gap is None else 1000 * s.recorded_gap for s in closes]
            sim = [
                math.nan if s.resimulated_gap is None else 1000 * s.resimulated_gap for s in closes
            ]
            ax.plot(x, rec, "o", color="tab:orange", ms=7, mfc="none", label="recorded gap")
            ax.plot(x, sim, "-", marker=".", color="tab:blue", lw=1.2, label="model's gap")
            ax.set_ylabel("gap after close (mm)")
        d = c.first_divergence
        fd = c.final_difference_deg
        head = f"trial {c.trial}"
        if fd is not None:
            head += f": final yaws {fd:.3f}° apart"
        if d is not None:
            ax.axvline(d.action, color="tab:red", ls="--", lw=1.0)
            ax.annotate(
                f"first divergence: action {d.action} ({d.label})",
                (d.action, 1.0),
                xycoords=("data", "axes fraction"),
                xytext=(4, -12),
                textcoords="offset points",
                color="tab:red",
                fontsize=8,
            )
            head += f"; diverges at action {d.action}"
        else:
            head += "; no divergence"
        ax.set_title(head, fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    axes[-1, 0].set_xlabel("action (0 = placement)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
