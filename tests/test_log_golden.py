"""The run log: `rex run --log` writes the paper example's log as the kept record, event for event.

The record (`tests/golden/paper1985_volume.log.jsonl.gz`) was re-written in session 7 (issue 25,
log_version 2: each event field one type; tree_status feedback a list per node, world_model
`domain` for its box, halt `arm_q`; with those renamed back, every event is as before). Before
that in session 6 (issues 28, 29: the scan's potholing alternatives, the result's exposure
evidence and strike risk; nothing else moved). It was first
written in session 4 by the code of commit eb3dbaa; its digest (header `version` blanked) was the
one the code before issue 11's typed events (commit 2248560) writes on that machine once a rounded
zero has no sign. The log rounds its numbers, but their last digits are a machine's: the wrist rolls
of -1e-17 printed `-0.0` on one CPU's BLAS kernels and `0.0` on another's, and a digest recorded on
one machine failed on the next even at the commit that recorded it. So the log is compared with the
record event by event: every key, string, integer and structure exactly, every float within
FLOAT_TOL. Any change to the log's format or to the run moves far more than that, or changes a
string. If a change is deliberate, write a new record with `python tests/test_log_golden.py` and say
why in the commit.
"""

from __future__ import annotations

import gzip
import hashlib
import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
RECORD = Path(__file__).with_name("golden") / "paper1985_volume.log.jsonl.gz"
# The sha256 of the record (header version blanked), on the machine that wrote it
RECORD_SHA256 = "f7536a33ad79b9c9b257ee8616fd9eba6f20a5f2a6d4946cb8199000026b42e8"
FLOAT_TOL = 1e-4  # machine-dependent last digits of IK and BLAS sums, after the log's rounding


def _lines(text: str) -> list[Any]:
    """The log's records, the header's package version blanked."""
    records = [json.loads(line) for line in text.splitlines() if line]
    records[0]["version"] = ""
    return records


def log_digest(path: Path) -> str:
    """The sha256 of a log with its header's package version blanked."""
    lines = path.read_bytes().split(b"\n")
    header = json.loads(lines[0])
    header["version"] = ""
    lines[0] = json.dumps(header, sort_keys=True, separators=(",", ":")).encode()
    return hashlib.sha256(b"\n".join(lines)).hexdigest()


def first_difference(got: Any, want: Any, where: str = "") -> str | None:
    """Where two JSON values differ beyond FLOAT_TOL (None when they agree)."""
    if isinstance(want, bool) or isinstance(got, bool) or not (
            isinstance(want, int | float) and isinstance(got, int | float)):
        if type(got) is not type(want):
            return f"{where}: {got!r} is not {want!r}"
        if isinstance(want, dict):
            if got.keys() != want.keys():
                return f"{where}: keys {sorted(got)} are not {sorted(want)}"
            return next((d for k in want if (d := first_difference(got[k], want[k],
                                                                   f"{where}.{k}"))), None)
        if isinstance(want, list):
            if len(got) != len(want):
                return f"{where}: {len(got)} items, not {len(want)}"
            return next((d for i, (a, b) in enumerate(zip(got, want, strict=True))
                         if (d := first_difference(a, b, f"{where}[{i}]"))), None)
        return None if got == want else f"{where}: {got!r} is not {want!r}"
    if isinstance(want, int) and isinstance(got, int):
        return None if got == want else f"{where}: {got} is not {want}"
    return None if math.isclose(got, want, rel_tol=0.0, abs_tol=FLOAT_TOL) else (
        f"{where}: {got!r} is not {want!r} (beyond {FLOAT_TOL:g})")


def write_paper_log(path: Path, strategy: str) -> None:
    """Run `rex run worlds/paper_example.yaml --strategy S --log PATH` from the repository."""
    done = subprocess.run(
        [sys.executable, "-m", "rex_bt.cli", "run", "worlds/paper_example.yaml", "--strategy",
         strategy, "--log", str(path), "--json"],
        capture_output=True, text=True, cwd=REPO, check=False, timeout=300)
    assert done.returncode == 0, done.stderr


def _without_additive(records: list[Any], want: list[Any]) -> list[Any]:
    """The result's statistics less the keys declared additive that the record does not have.

    The same list as the paper JSON's (tests/test_paper_golden.py): a declared new key of the
    result is no change to the run.
    """
    from test_paper_golden import ADDITIVE_JSON_KEYS

    for got, kept in zip(records, want, strict=False):
        stats, kept_stats = (got.get("result") or {}).get("stats"), (
            kept.get("result") or {}).get("stats")
        if isinstance(stats, dict) and isinstance(kept_stats, dict):
            for key in ADDITIVE_JSON_KEYS - set(kept_stats):
                stats.pop(key, None)
    return records


def test_paper_log_is_the_kept_record(tmp_path: Path) -> None:
    """The volume strategy's paper log is the record, event for event (floats to FLOAT_TOL)."""
    path = tmp_path / "volume.jsonl"
    write_paper_log(path, "volume")
    if log_digest(path) == RECORD_SHA256:
        return  # byte for byte, as on the machine that wrote the record
    got = _lines(path.read_text())
    want = _lines(gzip.decompress(RECORD.read_bytes()).decode())
    got = _without_additive(got, want)
    assert len(got) == len(want), f"{len(got)} log lines, the record has {len(want)}"
    for n, (a, b) in enumerate(zip(got, want, strict=True)):
        difference = first_difference(a, b, f"line {n + 1}")
        assert difference is None, difference


def test_the_comparison_sees_a_changed_number_and_a_changed_word() -> None:
    """A float off by more than FLOAT_TOL, an int, a string or a missing key is a difference."""
    want = {"t_s": 1.0, "q": [0.5, -0.0], "n": 3, "kind": "motion"}
    assert first_difference({"t_s": 1.00005, "q": [0.5, 0.0], "n": 3, "kind": "motion"},
                            want) is None
    assert first_difference({"t_s": 1.001, "q": [0.5, 0.0], "n": 3, "kind": "motion"}, want)
    assert first_difference({"t_s": 1.0, "q": [0.5, 0.0], "n": 4, "kind": "motion"}, want)
    assert first_difference({"t_s": 1.0, "q": [0.5, 0.0], "n": 3, "kind": "step"}, want)
    assert first_difference({"t_s": 1.0, "q": [0.5], "n": 3, "kind": "motion"}, want)
    assert first_difference({"t_s": 1.0, "q": [0.5, 0.0], "kind": "motion"}, want)
    assert first_difference({"t_s": True, "q": [0.5, 0.0], "n": 3, "kind": "motion"}, want)


if __name__ == "__main__":
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "volume.jsonl"
        write_paper_log(out, "volume")
        RECORD.write_bytes(gzip.compress(out.read_bytes(), mtime=0))
        print("record written:", RECORD, "sha256 (version blanked)", log_digest(out))
