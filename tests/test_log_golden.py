"""The run log's bytes: `rex run --log` writes the paper example's log as before the typed events.

The digests below are of the logs written by the code before issue 11's typed events (commit
2248560), with the header's package `version` blanked (the one field that may change without the
run changing). Re-recorded in session 4, when the log stopped writing `-0.0`: the digests of
2248560 did not hold on a fresh machine (AMD EPYC, the same package versions on the index), even
at the commit that recorded them; the log carried 1245 wrist rolls of -1e-17 printed `-0.0`,
whose sign is the BLAS kernels' choice, not the run's. A change here means the log format or
the run changed: if that is deliberate, print the new digest with
`python tests/test_log_golden.py` and say why in the commit.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# strategy -> sha256 of the paper example's log (header version blanked); element and sequence
# were recorded too, only volume is run here (each run costs ~10 s)
LOG_SHA256 = {
    "element": "50827eea8a1ec967a4c7b9734483c3b65832e7108cc7acb132dcefcadb0c1e15",
    "sequence": "8045f58a39c783f9337fa9e9f7d773b42c9c6a925db3a9b5d335044372470a8c",
    "volume": "61bc7a7ef2ea92b23f682862f99b32a8318dee44d59c5581f341dbeacbe56684",
}


def log_digest(path: Path) -> str:
    """The sha256 of a log with its header's package version blanked."""
    lines = path.read_bytes().split(b"\n")
    header = json.loads(lines[0])
    header["version"] = ""
    lines[0] = json.dumps(header, sort_keys=True, separators=(",", ":")).encode()
    return hashlib.sha256(b"\n".join(lines)).hexdigest()


def write_paper_log(path: Path, strategy: str) -> None:
    """Run `rex run worlds/paper_example.yaml --strategy S --log PATH` from the repository."""
    done = subprocess.run(
        [sys.executable, "-m", "rex_bt.cli", "run", "worlds/paper_example.yaml", "--strategy",
         strategy, "--log", str(path), "--json"],
        capture_output=True, text=True, cwd=REPO, check=False, timeout=300)
    assert done.returncode == 0, done.stderr


def test_paper_log_bytes_are_unchanged(tmp_path: Path) -> None:
    """The volume strategy's paper log is byte for byte the log written before typed events."""
    path = tmp_path / "volume.jsonl"
    write_paper_log(path, "volume")
    assert log_digest(path) == LOG_SHA256["volume"]


if __name__ == "__main__":
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        for name in LOG_SHA256:
            out = Path(tmp) / f"{name}.jsonl"
            write_paper_log(out, name)
            print(name, log_digest(out))
