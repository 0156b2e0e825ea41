"""A campaign's progress starts at once and goes on between runs: a bar, lines, or nothing."""

from __future__ import annotations

import argparse
import io
import time

import pytest

from rex_bt.campaign.progress import Progress
from rex_bt.commands.campaign import _progress_mode


def test_lines_mode_says_the_phase_at_once_and_every_few_seconds() -> None:
    """Off a terminal: a plain line at the start (with the phase), more while no run ends."""
    err = io.StringIO()
    progress = Progress(6, mode="lines", stream=err, every_s=0.05)
    progress.start("starting the workers")
    first = err.getvalue()
    assert first.startswith("rex campaign: [") and "(starting the workers)" in first
    time.sleep(0.3)  # no run finished, yet the timer keeps the log alive
    progress.close()
    lines = err.getvalue().splitlines()
    assert len(lines) >= 3 and "\r" not in err.getvalue()
    assert all(line.startswith("rex campaign: [") for line in lines)


def test_bar_mode_redraws_in_place_and_ends_the_line() -> None:
    """On a terminal: carriage-return redraws, 2/2 at the end, then one newline."""
    err = io.StringIO()
    progress = Progress(2, mode="bar", stream=err)
    progress.start("running")
    progress.advance()
    progress.advance()
    progress.close()
    text = err.getvalue()
    assert text.startswith("\r[") and text.endswith("\n") and text.count("\n") == 1
    assert " 2/2 100%" in text.rsplit("\r", 1)[-1]


def test_off_writes_nothing() -> None:
    """--quiet: no bar, no lines, no timer."""
    err = io.StringIO()
    progress = Progress(2, mode="off", stream=err)
    progress.start("running")
    progress.advance()
    progress.close()
    assert err.getvalue() == ""


@pytest.mark.parametrize(("quiet", "bar", "tty", "mode"), [
    (False, False, False, "lines"), (False, False, True, "bar"), (False, True, False, "bar"),
    (True, True, True, "off")])
def test_the_mode_follows_the_options_and_stderr(quiet: bool, bar: bool, tty: bool, mode: str,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    """A bar on a terminal or with --progress, lines off one, nothing with --quiet."""
    monkeypatch.setattr("sys.stderr.isatty", lambda: tty)
    assert _progress_mode(argparse.Namespace(quiet=quiet, progress=bar)) == mode
