"""A campaign's rows on disk: `runs.jsonl` and `runs.csv`, appended and flushed row by row."""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Iterable
from pathlib import Path
from typing import IO, Any

from rex_bt.campaign.execute import ROW_FIELDS, Row
from rex_bt.campaign.plan import Key
from rex_bt.errors import RexError

JSONL_NAME = "runs.jsonl"
CSV_NAME = "runs.csv"
MANIFEST_NAME = "campaign.json"


def row_key(row: Row) -> Key:
    """Key a row by world file name, strategy, rulebook and seed."""
    return (str(row["world"]), str(row["strategy"]), str(row["rulebook"]), int(row["seed"]))


def sort_rows(rows: Iterable[Row]) -> list[Row]:
    """Rows sorted by key, so that the final files do not depend on completion order."""
    return sorted(rows, key=row_key)


def read_jsonl(path: Path) -> list[Row]:
    """Read a JSON-lines file's rows, the last by key winning; a torn last line is skipped."""
    if not path.exists():
        return []
    rows: dict[Key, Row] = {}
    lines = path.read_text(encoding="utf-8").splitlines()
    for n, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
            key = row_key(row)
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as err:
            if n == len(lines):  # the write a kill interrupted
                continue
            raise RexError(f"{path}:{n}: expected a JSON row, found {line[:60]!r}") from err
        rows[key] = row
    return list(rows.values())


def _csv_value(value: Any) -> Any:
    return "" if value is None else value


def _csv_line(row: Row) -> str:
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow([_csv_value(row.get(f)) for f in ROW_FIELDS])
    return buffer.getvalue()


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


class RowStore:
    """The output folder's row files; `append` writes each row to both files and flushes."""

    def __init__(self, out_dir: Path):
        self.out_dir = out_dir
        self.jsonl_path = out_dir / JSONL_NAME
        self.csv_path = out_dir / CSV_NAME
        self._jsonl: IO[str] | None = None
        self._csv: IO[str] | None = None

    def existing_rows(self) -> list[Row]:
        """Read the rows a previous (perhaps killed) run of this campaign finished."""
        return read_jsonl(self.jsonl_path)

    def open(self, rows: list[Row]) -> None:
        """Start both files afresh holding `rows` (clean of any torn line), ready to append."""
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.rewrite(rows)
        self._jsonl = self.jsonl_path.open("a", encoding="utf-8")
        self._csv = self.csv_path.open("a", encoding="utf-8", newline="")

    def append(self, row: Row) -> None:
        """Append one finished row to both files, flushed so that a kill keeps it."""
        if self._jsonl is None or self._csv is None:
            raise RuntimeError("RowStore.append before open")
        self._jsonl.write(json.dumps(row, sort_keys=False) + "\n")
        self._jsonl.flush()
        self._csv.write(_csv_line(row))
        self._csv.flush()

    def close(self) -> None:
        """Close the files (idempotent)."""
        for handle in (self._jsonl, self._csv):
            if handle is not None:
                handle.close()
        self._jsonl = self._csv = None

    def rewrite(self, rows: list[Row]) -> None:
        """Replace both files with `rows`, in the given order."""
        header = io.StringIO()
        csv.writer(header, lineterminator="\n").writerow(ROW_FIELDS)
        _atomic_write(self.csv_path, header.getvalue() + "".join(_csv_line(r) for r in rows))
        _atomic_write(self.jsonl_path, "".join(json.dumps(r) + "\n" for r in rows))


# manifest keys that record what the arguments gave (not arguments): a campaign started before
# one existed still resumes
RECORDED_ONLY = frozenset({"rulebooks"})


def check_manifest(out_dir: Path, manifest: dict[str, Any], resume: bool) -> None:
    """Refuse to mix campaigns: a fresh one needs an empty OUT, a resumed one the same arguments."""
    path = out_dir / MANIFEST_NAME
    has_rows = (out_dir / JSONL_NAME).exists() and (out_dir / JSONL_NAME).stat().st_size > 0
    if not resume:
        if has_rows:
            raise RexError(f"{out_dir}: already holds a campaign; add --resume or use a new --out")
    elif path.exists():
        before = json.loads(path.read_text(encoding="utf-8"))
        changed = sorted(k for k in set(before) | set(manifest)
                         if before.get(k) != manifest.get(k)
                         and not (k in RECORDED_ONLY and k not in before))
        if changed:
            raise RexError(
                f"{out_dir}: was started with other arguments ({', '.join(changed)}); "
                "resume with the same ones or use a new --out"
            )
    out_dir.mkdir(parents=True, exist_ok=True)
    _atomic_write(path, json.dumps(manifest, indent=2, sort_keys=True) + "\n")
