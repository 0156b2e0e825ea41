"""`rex run --transcript FILE` keeps what crossed the ground interface; `--replay FILE` reruns."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rex_bt.cli import main

REPO = Path(__file__).resolve().parents[1]
WORLD = str(REPO / "worlds" / "paper_example.yaml")


def _rex(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_a_transcript_replays_to_the_same_steps(capsys: pytest.CaptureFixture[str],
                                                 tmp_path: Path) -> None:
    """The replayed run prints the recorded run's steps; what only the truth knows is unknown."""
    transcript = tmp_path / "run.transcript"
    status, out, _ = _rex(capsys, "run", WORLD, "--rules", "paper1985", "--json",
                          "--transcript", str(transcript))
    recorded = json.loads(out)
    assert status == 0 and json.loads(transcript.read_text())["format"] == "rex-transcript"
    status, out, _ = _rex(capsys, "run", WORLD, "--rules", "paper1985", "--json",
                          "--replay", str(transcript))
    replayed = json.loads(out)
    assert status == 0 and replayed["steps"] == recorded["steps"]
    for name in ("clips", "passed", "extensions", "sim_time_s", "tool_changes"):
        assert replayed["stats"][name] == recorded["stats"][name], name
    assert recorded["stats"]["true_exposed"] is True
    assert replayed["stats"]["target_exposed_pct"] is None
    assert replayed["stats"]["true_exposed"] is None
    status, out, _ = _rex(capsys, "run", WORLD, "--rules", "paper1985", "--replay",
                          str(transcript))
    assert "truly exposed       unknown" in out and "target exposed      unknown" in out


def test_a_replay_with_another_strategy_halts_where_it_departs(capsys: pytest.CaptureFixture[str],
                                                    tmp_path: Path) -> None:
    """A run that departs from the recording halts as a fault, saying where it departed."""
    transcript = tmp_path / "run.transcript"
    _rex(capsys, "run", WORLD, "--rules", "paper1985", "--quiet", "--transcript", str(transcript))
    status, out, err = _rex(capsys, "run", WORLD, "--rules", "paper1985", "--strategy",
                            "element", "--json", "--replay", str(transcript))
    result = json.loads(out)
    assert status == 1 and result["outcome"] == "halted" and "Traceback" not in err
    assert "ReplayError" in result["reason"] and "the recording has" in result["reason"]


@pytest.mark.parametrize(("extra", "message"), [
    (("--transcript", "T", "--replay", "R"), "cannot be used together"),
    (("--transcript", "T", "--replay", "T"), "refusing to overwrite the input --replay T"),
    (("--transcript", "T", "--state", "S"), "cannot be used with --state"),
    (("--replay", WORLD), "not a REX transcript file"),
    (("--replay", "missing.transcript"), "missing.transcript"),
])
def test_bad_ground_options_exit_2_with_one_line(capsys: pytest.CaptureFixture[str],
                                                 tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                 extra: tuple[str, ...], message: str) -> None:
    """Both options, one with --state, a file that is no transcript: one line, status 2."""
    monkeypatch.chdir(tmp_path)
    status, _, err = _rex(capsys, "run", WORLD, "--rules", "paper1985", *extra)
    assert status == 2 and message in err and len(err.strip().splitlines()) == 1


def test_a_transcript_of_another_seed_is_refused(capsys: pytest.CaptureFixture[str],
                                                 tmp_path: Path) -> None:
    """The seed is part of the recording: a replay with another is refused before it starts."""
    transcript = tmp_path / "run.transcript"
    _rex(capsys, "run", WORLD, "--rules", "paper1985", "--quiet", "--transcript", str(transcript))
    status, _, err = _rex(capsys, "run", WORLD, "--rules", "paper1985", "--seed", "4",
                          "--replay", str(transcript))
    assert status == 2 and "recorded with --seed 0, not 4" in err
