"""A killed `rex campaign` keeps its finished rows, and --resume ends with each run exactly once."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rex_bt.campaign.store import read_jsonl, row_key

N_WORLDS = 10


def _campaign(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "rex_bt.cli", "campaign", "--random", str(N_WORLDS),
            "--seed", "5", "--strategies", "volume", "--workers", "1", "--no-plots",
            "--out", str(out), *extra]


def _lines(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines()) if path.exists() else 0


@pytest.mark.slow
def test_kill_then_resume_runs_each_task_exactly_once(tmp_path: Path) -> None:
    """Killed after a few rows (and with a torn last line), --resume runs only the missing ones."""
    out = tmp_path / "camp"
    jsonl = out / "runs.jsonl"
    proc = subprocess.Popen(_campaign(out), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while _lines(jsonl) < 3 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)  # the campaign and its pool workers, ours alone
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL, proc.stderr.read() if proc.stderr else ""
    kept = read_jsonl(jsonl)
    assert 3 <= len(kept) < N_WORLDS
    with jsonl.open("a", encoding="utf-8") as f:
        f.write('{"world": "world_000')  # what a kill in the middle of a write leaves

    done = subprocess.run(_campaign(out, "--resume"), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"{N_WORLDS} runs ({N_WORLDS - len(kept)} now, {len(kept)} resumed, 0 failed)" in (
        done.stdout)
    rows = read_jsonl(jsonl)
    keys = [row_key(r) for r in rows]
    assert len(_lines_of(jsonl)) == N_WORLDS
    assert keys == sorted({(f"world_{s:05d}.yaml", "volume", "paper1985", 5)
                           for s in range(5, 5 + N_WORLDS)})
    for old in kept:  # finished rows are kept as they were, not run again
        assert old in rows
    csv_rows = (out / "runs.csv").read_text(encoding="utf-8").splitlines()[1:]
    assert [line.split(",")[0] for line in csv_rows] == [k[0] for k in keys]


def _lines_of(path: Path) -> list[str]:
    return [line for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
