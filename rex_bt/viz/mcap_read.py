"""A run log read back from either form: JSON lines (`--log`) or MCAP (`--mcap`).

An MCAP written by `rex run --mcap` carries the log's lines, one message each, on `/rex/record`;
they read as the JSON-lines log does (`rex_bt.record.log.parse_log`). The file is read in order,
record by record, so an MCAP cut off mid-run (no footer) still gives the ticks it holds.
"""

from __future__ import annotations

import io
import os
import stat
from pathlib import Path

from rex_bt.record.log import LogError, RunLog, parse_log, read_log
from rex_bt.world.input_files import MAX_LOG_BYTES, InputFileError, read_input_bytes

MCAP_MAGIC = b"\x89MCAP0\r\n"
RECORD_TOPIC = "/rex/record"  # the log's lines, one message each (`rex_bt.viz.mcap_topics`)


def is_mcap(path: str | Path) -> bool:
    """True when `path` is a regular file starting with MCAP's magic bytes.

    Anything else is False without being opened (a FIFO would block the open), and is left to
    the log reader's refusal by type.
    """
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            return False
        with open(path, "rb") as f:
            return f.read(len(MCAP_MAGIC)) == MCAP_MAGIC
    except (OSError, ValueError):
        return False


def record_lines(path: str | Path, raw: bytes) -> tuple[bytes, bool]:
    """The log's text held in an MCAP's `/rex/record`, and whether the file was cut off."""
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader

    record_ids: set[int] = set()
    lines: list[bytes] = []
    cut = False
    try:
        for record in StreamReader(io.BytesIO(raw), record_size_limit=MAX_LOG_BYTES).records:
            if isinstance(record, Channel) and record.topic == RECORD_TOPIC:
                record_ids.add(record.id)
            elif isinstance(record, Message) and record.channel_id in record_ids:
                lines.append(bytes(record.data))
    except Exception:  # struct, zstd, lz4 and mcap errors alike
        cut = True  # a file cut off mid-write, or damaged after the part read
    if not lines:
        raise LogError(f"{path}: not a REX run: expected an MCAP with a {RECORD_TOPIC} topic "
                       "(written by `rex run --mcap`)")
    return b"".join(line + b"\n" for line in lines), cut


def read_run_log(path: str | Path) -> RunLog:
    """The log of a run from its JSON-lines log or its MCAP file."""
    if not is_mcap(path):
        return read_log(path)
    try:
        raw = read_input_bytes(path, "a REX log or MCAP file", MAX_LOG_BYTES)
    except InputFileError as err:
        raise LogError(f"{path}: cannot read the log: expected {err.what}, found {err.found}"
                       ) from None
    text, cut = record_lines(path, raw)
    log = parse_log(path, text)
    return log if not cut else RunLog(log.header, log.ticks, log.result, True, log.skipped,
                                      log.skipped_events)
