"""A halted `rex run` says how to resume it, and lists what the halts cost."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from test_report import paper_result

from rex_bt.cli import main
from rex_bt.commands.run import resume_hint
from rex_bt.report import format_stats


def test_a_halted_run_with_state_prints_the_resume_command(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`rex run --fault stop@300s --state S` ends with `resume with: rex run --resume S`."""
    state = tmp_path / "my state.bin"
    assert main(["run", "--fault", "stop@300s", "--state", str(state)]) == 1
    out = capsys.readouterr().out
    assert out.rstrip("\n").splitlines()[-1] == f"resume with: rex run --resume '{state}'"


def test_a_halted_run_without_state_says_it_is_not_resumable() -> None:
    """Without --state the hint names the option that would have saved the run."""
    halted = replace(paper_result(), outcome="halted")
    assert "--state FILE" in (resume_hint(halted, None, None) or "")
    assert resume_hint(paper_result(), None, None) is None  # exposed: no hint


def test_a_state_file_the_halt_did_not_write_is_not_offered(tmp_path: Path) -> None:
    """A --state file left from before, unchanged by this run, is no resume point."""
    state = tmp_path / "S"
    state.write_text("old")
    info = state.stat()
    halted = replace(paper_result(), outcome="halted")
    assert resume_hint(halted, str(state), (info.st_mtime_ns, info.st_size)) == (
        "this halt saved no state (it cannot be resumed)")


def test_halt_overhead_is_in_the_listing() -> None:
    """A halted run's halt_overhead_s is a statistics line; a run never halted has none."""
    halted = paper_result(halt_overhead_s=21.0)
    assert "  halt overhead       0:00:21 of the simulated time" in format_stats(halted)
    assert "halt overhead" not in format_stats(paper_result())
