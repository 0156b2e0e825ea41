"""The run log's bytes: `rex run --log` writes the paper example's log as before the typed events.

The digests below are of the logs written by the code before issue 11's typed events (commit
2248560), with the header's package `version` blanked (the one field that may change without the
run changing). A change here means the log format or the run changed: if that is deliberate,
print the new digest with `python tests/test_log_golden.py` and say why in the commit.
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
    "element": "18fd8ef745438cc0758c81380c2e2fad072a665422a7b6faa3b9f4dd3a0ed468",
    "sequence": "efef3a091ce3e42f876766ced4509bcec892b329c67fd3ec17320065a77be46f",
    "volume": "6bb109a2c934eac86ac7ebe403031ae03f12e6d23600d7f326abe79350888959",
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
