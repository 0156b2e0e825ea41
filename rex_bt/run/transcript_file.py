"""A run's ground transcript as a file: written by `rex run --transcript`, read by `--replay`.

The same plain-JSON object graph as a state file (`state_codec`: allow-listed classes only, the
whole document checked before anything is built), under its own format name and version.
"""

from __future__ import annotations

from pathlib import Path

from rex_bt.grounds.transcript import Transcript
from rex_bt.run.state import read_document, write_document
from rex_bt.run.state_classes import StateError
from rex_bt.run.state_codec import build_graph, check_graph, encode_graph

TRANSCRIPT_FORMAT = "rex-transcript"
TRANSCRIPT_VERSION = 1
_WHAT = "REX transcript"
_ROOT = "rex_bt.grounds.transcript.Transcript"


def save_transcript(path: str | Path, transcript: Transcript) -> Path:
    """Write `transcript` atomically.

    Args:
        path: the file to write.
        transcript: what crossed the ground's interface in one run.

    Returns:
        The path written.

    Raises:
        StateError: a report holds something that is not plain data.
    """
    target = Path(path)
    write_document(target, {"format": TRANSCRIPT_FORMAT, "version": TRANSCRIPT_VERSION,
                            "world": transcript.world, "seed": transcript.seed,
                            "transcript": encode_graph(transcript)})
    return target


def load_transcript(path: str | Path) -> Transcript:
    """Read a transcript file, checked whole before anything is built.

    Args:
        path: a file `save_transcript` wrote.

    Returns:
        The `Transcript`.

    Raises:
        StateError: not a REX transcript of this version, or one no run writes.
    """
    body = read_document(path, TRANSCRIPT_FORMAT, TRANSCRIPT_VERSION, _WHAT).get("transcript")
    try:
        check_graph(body, "transcript")
        if not (isinstance(body, dict) and body.get("$obj") == _ROOT):
            raise StateError(f"transcript: expected a transcript ({_ROOT})")
        transcript = build_graph(body)
    except StateError as err:
        raise StateError(f"{path}: not a valid {_WHAT}: {err}") from err
    except RecursionError as err:
        raise StateError(f"{path}: not a valid {_WHAT}: nested too deeply") from err
    if not isinstance(transcript, Transcript):  # the root tag was checked; belt and braces
        raise StateError(f"{path}: not a valid {_WHAT}: its root is no transcript")
    return transcript
