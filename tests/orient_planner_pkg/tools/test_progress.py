"""The progress bar draws on a terminal only, and ends its line."""

from __future__ import annotations

import io

from orient_planner_pkg.tools.progress import ProgressBar


def test_the_bar_redraws_one_line_and_ends_it() -> None:
    out = io.StringIO()
    bar = ProgressBar("fourgon", out, force=True, interval=0.0)
    bar.update(5, 10)
    bar.update(10, 10)
    bar.close()
    text = out.getvalue()
    assert text.count("\r") == 2 and text.endswith("\n")
    assert "fourgon [###############" in text and "10/10" in text
    assert f"[{'#' * 30}]" in text


def test_nothing_is_drawn_when_the_stream_is_not_a_terminal() -> None:
    out = io.StringIO()  # isatty() is False
    bar = ProgressBar("fourgon", out)
    bar.update(10, 10)
    bar.close()
    assert out.getvalue() == ""
