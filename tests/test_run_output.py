"""`rex run` on a terminal streams its listing; the screen then holds the same report as a pipe."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
STATUS = re.compile(r"\r(rex run: [^\r\n]*)?\x1b\[K")  # a status line drawn, or wiped


def _rex(*argv: str, tty: bool) -> str:
    """Run `rex argv` with stdout and stderr on a pseudo-terminal (or a pipe); return the text."""
    command = [sys.executable, "-m", "rex_bt.cli", *argv]
    if not tty:
        done = subprocess.run(command, capture_output=True, text=True, cwd=REPO, timeout=300,
                              check=False)
        return done.stdout
    master, slave = os.openpty()
    proc = subprocess.Popen(command, stdout=slave, stderr=slave, stdin=subprocess.DEVNULL,
                            cwd=REPO)
    os.close(slave)
    chunks = []
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        chunks.append(chunk)
    os.close(master)
    proc.wait(timeout=300)
    return b"".join(chunks).decode().replace("\r\n", "\n")


def test_terminal_screen_is_the_piped_report_plus_status() -> None:
    """On a terminal the streamed steps and the end's report are the pipe's bytes, less status."""
    screen = _rex("run", tty=True)
    assert "rex run: sim " in screen  # the live status was drawn
    assert STATUS.sub("", screen) == _rex("run", tty=False)


def test_quiet_on_a_terminal_draws_no_status() -> None:
    """`--quiet` on a terminal prints the report at the end only: no status line."""
    screen = _rex("run", "--quiet", tty=True)
    assert "\x1b[K" not in screen and screen == _rex("run", tty=False)
