"""`rex reach` draws a progress bar on a terminal's stderr and leaves --json stdout clean."""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import pytest

from rex_bt import cli
from rex_bt.commands import reach_grid

PAPER = Path(__file__).resolve().parent.parent / "worlds" / "paper_example.yaml"


class _Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self) -> bool:
        """Claim to be a terminal, as an interactive stderr is."""
        return True


def test_bar_on_a_terminal_and_json_stays_parseable(capsys: pytest.CaptureFixture[str],
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """On a terminal the bar is redrawn in place to 100 %, and stdout is exactly the JSON."""
    terminal = _Terminal()
    monkeypatch.setattr(reach_grid, "PROGRESS_AFTER_S", -1.0)
    monkeypatch.setattr(sys, "stderr", terminal)
    status = cli.main(["reach", str(PAPER), "--resolution", "1.0", "--json"])
    out = capsys.readouterr().out
    err = terminal.getvalue()
    assert status == 0
    assert json.loads(out)["world"] == "paper_example"
    assert err.count("\r") >= 11 and err.endswith("\n")
    assert f"[{'#' * reach_grid.BAR_WIDTH}] 100 %" in err
    assert "done, now" not in err  # the line-per-table form is for pipes only
