"""`rex run --transcript FILE` and `--replay FILE`: a run's ground exchanges kept, and re-played.

`--transcript` wraps the simulated ground in a `TranscriptRecorder` and writes what crossed the
interface when the run ends, however it ends. `--replay` runs the supervisor on a `ReplayGround`
instead of the simulator: the same world, rulebook and strategy take the recorded run's steps
again, and the result says the truth is unknown, as a real site's would.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from rex_bt.errors import RexError
from rex_bt.run.config import RunConfig


def add_ground_arguments(parser: argparse.ArgumentParser) -> None:
    """Add --transcript and --replay to `rex run`.

    Args:
        parser: the `rex run` parser.
    """
    parser.add_argument("--transcript", metavar="FILE", default=None,
                        help="write every command, report, halt, free move and sensor reading "
                             "that crossed the ground's interface to FILE (JSON)")
    parser.add_argument("--replay", metavar="FILE", default=None,
                        help="run on a transcript written by --transcript instead of the "
                             "simulator (same world, --rules and --strategy); truth unknown")


@dataclass
class GroundSession:
    """The run's configuration with its ground chosen, and what to do when the run ends."""

    config: RunConfig
    finish: Callable[[], None]


def ground_session(args: argparse.Namespace, config: RunConfig, world: str) -> GroundSession:
    """Choose the run's ground from --transcript and --replay.

    Args:
        args: the parsed `rex run` options.
        config: the run's configuration so far (its ground the simulator's).
        world: the world file's name as the run shows it (noted in a transcript).

    Returns:
        The configuration with its ground factory, and the step that writes the transcript.

    Raises:
        RexError: both options, either with --resume or --state, or a transcript of another
            world or seed.
    """
    transcript_path: str | None = getattr(args, "transcript", None)
    replay_path: str | None = getattr(args, "replay", None)
    if transcript_path is None and replay_path is None:
        return GroundSession(config, lambda: None)
    if transcript_path is not None and replay_path is not None:
        raise RexError("--transcript and --replay cannot be used together")
    if getattr(args, "resume", None) or getattr(args, "state", None):
        raise RexError(f"{'--transcript' if transcript_path else '--replay'} cannot be used "
                       "with --state or --resume (a saved run holds the simulator itself)")
    if replay_path is not None:
        return GroundSession(_replaying(replay_path, config), lambda: None)
    return _recording(transcript_path or "", config, world)


def _replaying(path: str, config: RunConfig) -> RunConfig:
    from rex_bt.grounds.replay import ReplayGround
    from rex_bt.run.transcript_file import load_transcript

    transcript = load_transcript(path)
    if transcript.seed != config.seed:
        raise RexError(f"--replay {path}: recorded with --seed {transcript.seed}, "
                       f"not {config.seed}")
    # the world's file name may differ (a copy); another world departs at its first command

    def replaying(*_: Any) -> ReplayGround:
        return ReplayGround(transcript)

    return replace(config, ground=replaying)


def _recording(path: str, config: RunConfig, world: str) -> GroundSession:
    from rex_bt.grounds.transcript import Transcript, TranscriptRecorder
    from rex_bt.run.build import simulated_ground
    from rex_bt.run.transcript_file import save_transcript
    from rex_bt.world.scenario_types import Scenario

    transcript = Transcript(world, config.seed)
    made: list[TranscriptRecorder] = []

    def recording(scenario: Scenario, seed: int) -> TranscriptRecorder:
        made.append(TranscriptRecorder(simulated_ground(scenario, seed), transcript))
        return made[-1]

    def finish() -> None:
        if made:
            save_transcript(path, transcript)

    return GroundSession(replace(config, ground=recording), finish)
