"""Nothing lost: a halted run saved to disk and resumed ends as the unbroken run; logs survive."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.run.state import load_state
from tests.safety_fixtures import WORLD, run_with, stats_without_time, unbroken


def test_halt_at_a_random_time_then_resume_matches_the_unbroken_run(tmp_path: Path) -> None:
    """A run stopped at a random time, saved and resumed from disk ends with the same statistics."""
    at_s = random.Random(6).uniform(20.0, unbroken().stats.sim_time_s - 20.0)
    state = tmp_path / "run.state"
    halted, rec = run_with([f"stop@{at_s:.1f}s"], RunConfig(state_path=state))
    assert halted.outcome == "halted" and state.is_file()
    assert [p.name for p in tmp_path.iterdir()] == ["run.state"], "no temporary file is left"
    saved = load_state(state)
    resumed = run_scenario(saved.ground.scenario, RunConfig.resuming(saved))
    interrupted = len([e for e in rec.of("halt") if "arm_q" in e.data])
    expected, got = stats_without_time(unbroken()), stats_without_time(resumed)
    assert got.pop("passed") == expected.pop("passed") + 3 * interrupted  # halt, report, re-send
    assert got == expected
    assert (resumed.outcome, resumed.reason) == (unbroken().outcome, unbroken().reason)
    assert [s.rule for s in resumed.steps] == [s.rule for s in unbroken().steps]


def test_resume_on_the_command_line(tmp_path: Path) -> None:
    """`rex run --fault stop@..s --state F` then `rex run --resume F` ends like `rex run`."""
    state = tmp_path / "s.state"
    cmd = [sys.executable, "-m", "rex_bt.cli", "run", str(WORLD), "--json"]
    first = subprocess.run([*cmd, "--fault", "stop@150s", "--state", str(state)],
                           capture_output=True, text=True, check=False)
    assert first.returncode == 1 and json.loads(first.stdout)["outcome"] == "halted"
    second = subprocess.run([sys.executable, "-m", "rex_bt.cli", "run", "--resume", str(state),
                             "--json"], capture_output=True, text=True, check=False)
    doc = json.loads(second.stdout)
    assert doc["outcome"] == unbroken().outcome
    assert doc["stats"]["excavated_pct"] == unbroken().as_json()["stats"]["excavated_pct"]


def test_a_killed_run_leaves_a_log_valid_to_its_last_complete_line(tmp_path: Path) -> None:
    """SIGKILL mid-run: every complete line of the JSON-lines log parses."""
    log = tmp_path / "run.jsonl"
    proc = subprocess.Popen(
        [sys.executable, "-m", "rex_bt.cli", "run", str(WORLD), "--log", str(log),
         "--fault", "person@100s-900000s"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and (not log.exists() or log.read_text().count("\n") < 4):
        time.sleep(0.05)
    assert proc.poll() is None, "still running when killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    text = log.read_text()
    lines = text.split("\n")
    complete = lines[:-1]  # the last piece has no newline yet (or is empty)
    assert len(complete) >= 4
    for line in complete:
        json.loads(line)
