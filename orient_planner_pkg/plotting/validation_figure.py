"""Figures of a validation: final yaws against the prediction, and a catalogue's success rates.

Drawn with matplotlib's object API on an Agg canvas (no pyplot state, no display needed).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter, ScalarFormatter

from ..validation.outcomes import CAUSES, CODE, distance_to_prediction
from ..validation.report import Report

#: At most this many samples are drawn as points (evenly by index); the histogram has all.
MAX_POINTS = 20_000

COLOURS = {
    "ok": "tab:green",
    "off_prediction": "tab:red",
    "tipped": "tab:purple",
    "left_jaws": "tab:orange",
    "fault": "tab:gray",
}


def draw_validation(report: Report, path: Path | str) -> Path:
    """Write a PNG: top, every final yaw (deg) by sample, coloured by outcome, over the
    predicted orientations (lines) and intervals widened by the yaw tolerance (bands); bottom,
    a histogram of each completed run's distance from the prediction."""
    job, out = report.job, report.outcomes
    fig = Figure(figsize=(9, 6.5), layout="constrained")
    FigureCanvasAgg(fig)
    top, bottom = fig.subplots(2, 1, height_ratios=[2, 1])
    tol = math.degrees(job.yaw_tolerance)
    for lo, hi in job.intervals:
        a, b = math.degrees(lo), math.degrees(hi)
        if b < a:
            b += 360.0
        for shift in (-360.0, 0.0, 360.0):
            top.axhspan(a - tol + shift, b + tol + shift, color="tab:blue", alpha=0.12, lw=0)
            top.axhspan(a + shift, b + shift, color="tab:blue", alpha=0.35, lw=0.8)
    yaws = np.degrees(out.final_yaw)
    shown = np.zeros(len(out), dtype=bool)
    shown[:: max(1, -(-len(out) // MAX_POINTS))] = True
    shown |= out.cause != CODE["ok"]  # every miss is drawn
    for cause in CAUSES:
        if cause == "skipped":
            continue
        count = int(np.sum(out.cause == CODE[cause]))
        pick = (out.cause == CODE[cause]) & shown
        if not count:
            continue
        y = yaws[pick]
        # faults have no final yaw: draw them on the lower edge
        y = np.where(np.isnan(y), -8.0, y)
        top.scatter(
            out.index[pick],
            y,
            s=6 if cause == "ok" else 14,
            color=COLOURS[cause],
            label=f"{cause} ({count})",
            zorder=3,
        )
    top.set_ylim(-15, 365)
    top.set_yticks(range(0, 361, 45))
    top.set_xlabel("sample")
    top.set_ylabel("final yaw (deg, world)")
    lo, hi = report.confidence_interval
    top.set_title(
        f"{job.part_name}, {job.action.value}, {job.mode}: {report.successes}/{report.trials} "
        f"= {100 * report.success_rate:.2f}% (95% {100 * lo:.2f}–{100 * hi:.2f}%); "
        f"predicted: blue (±{tol:g}° lighter)",
        fontsize=9,
    )
    top.legend(loc="upper right", fontsize=8, markerscale=2)
    done = ~np.isnan(out.final_yaw)
    err = np.degrees(distance_to_prediction(out.final_yaw[done], job.intervals))
    if len(err):
        top_err = max(float(err.max()), 2 * tol, 0.1)
        bins = np.linspace(0.0, top_err, 60)
        hit = err <= tol
        bottom.hist(
            [err[hit], err[~hit]],
            bins=bins,
            color=["tab:green", "tab:red"],
            label=["hit", "off prediction"],
            stacked=True,
            log=True,
        )
        bottom.yaxis.set_major_formatter(ScalarFormatter())
        bottom.yaxis.set_minor_formatter(NullFormatter())
        bottom.axvline(tol, color="tab:red", lw=1, ls="--", label=f"hit limit {tol:g}°")
        bottom.legend(fontsize=8)
    bottom.set_xlabel("distance of the final yaw from the predicted set (deg)")
    bottom.set_ylabel("runs")
    target = Path(path)
    fig.savefig(target, dpi=110)
    return target


def draw_catalogue(
    names: Sequence[str],
    reports: Sequence[Report | None],
    path: Path | str,
    title: str = "validation of the catalogue",
) -> Path:
    """Write a PNG of each part's success rate with its 95 % interval (a refused part: no bar)."""
    fig = Figure(figsize=(8, 0.45 * len(names) + 1.6), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ys = list(range(len(names)))
    for y, rep in zip(ys, reports, strict=True):
        if rep is None:
            ax.text(0.5, y, "no result", va="center", ha="center", fontsize=8, color="tab:red")
            continue
        lo, hi = rep.confidence_interval
        rate = rep.success_rate
        ax.barh(y, 100 * rate, color="tab:green" if lo >= 0.99 else "tab:orange", height=0.6)
        ax.errorbar(
            100 * rate,
            y,
            xerr=[[100 * (rate - lo)], [100 * (hi - rate)]],
            color="k",
            capsize=3,
            lw=1,
        )
        ax.text(
            102, y, f"{100 * rate:.2f}%  [{100 * lo:.2f}, {100 * hi:.2f}]", va="center", fontsize=8
        )
    ax.set_yticks(ys, labels=list(names), fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, 145)
    ax.set_xticks(range(0, 101, 20))
    ax.set_xlabel("success rate (%), 95% Wilson interval")
    ax.set_title(title, fontsize=9)
    target = Path(path)
    fig.savefig(target, dpi=110)
    return target
