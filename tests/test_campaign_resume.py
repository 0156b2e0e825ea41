"""A killed `rex campaign` keeps its finished rows, and --resume ends with each run exactly once."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rex_bt.campaign.plan import world_file_name
from rex_bt.campaign.store import read_jsonl, row_key
from rex_bt.world.worldgen import generate_world_text

SEEDS = (4, 5, 7, 11, 14, 15)  # worlds whose volume runs take about a second or less


def _campaign(worlds: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "rex_bt.cli", "campaign", "--worlds", str(worlds),
            "--strategies", "volume", "--workers", "1", "--no-plots", "--out", str(out), *extra]


def _lines(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines()) if path.exists() else 0


@pytest.mark.slow
def test_kill_then_resume_runs_each_task_exactly_once(tmp_path: Path) -> None:
    """Killed after a few rows (and with a torn last line), --resume runs only the missing ones."""
    worlds, out = tmp_path / "worlds", tmp_path / "camp"
    worlds.mkdir()
    for seed in SEEDS:
        (worlds / world_file_name(seed)).write_text(generate_world_text(seed), encoding="utf-8")
    jsonl = out / "runs.jsonl"
    proc = subprocess.Popen(_campaign(worlds, out), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while _lines(jsonl) < 2 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)  # the campaign and its pool workers, ours alone
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL, proc.stderr.read() if proc.stderr else ""
    kept = read_jsonl(jsonl)
    assert 2 <= len(kept) < len(SEEDS)
    with jsonl.open("a", encoding="utf-8") as f:
        f.write('{"world": "world_000')  # what a kill in the middle of a write leaves

    done = subprocess.run(_campaign(worlds, out, "--resume"), capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    n = len(SEEDS)
    assert f"{n} runs ({n - len(kept)} now, {len(kept)} resumed, 0 failed)" in done.stdout
    rows = read_jsonl(jsonl)
    keys = [row_key(r) for r in rows]
    assert len(_lines_of(jsonl)) == n
    assert keys == [(world_file_name(s), "volume", "paper1985", 0) for s in SEEDS]
    for old in kept:  # finished rows are kept as they were, not run again
        assert old in rows
    csv_rows = (out / "runs.csv").read_text(encoding="utf-8").splitlines()[1:]
    assert [line.split(",")[0] for line in csv_rows] == [k[0] for k in keys]


def _lines_of(path: Path) -> list[str]:
    return [line for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
