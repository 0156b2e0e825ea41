"""A campaign's rulebook file travels with each task, so a worker needs no copy of the file."""

from __future__ import annotations

import pickle
from dataclasses import replace
from pathlib import Path

from rex_bt.campaign.execute import run_task
from rex_bt.campaign.plan import build_plan, resolve_rulebooks

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = ROOT / "rex_bt" / "knowledge" / "improved.yaml"


def test_rulebook_text_is_in_the_task(tmp_path: Path) -> None:
    """A file rulebook's task carries the file's text (and survives pickling for Dask)."""
    book = tmp_path / "mine.yaml"
    book.write_text(SHIPPED.read_text(encoding="utf-8"), encoding="utf-8")
    (task,) = build_plan((ROOT / "worlds" / "paper_example.yaml",), ("volume",),
                         resolve_rulebooks([str(book)]), 0)
    assert task.rules_text == book.read_text(encoding="utf-8")
    assert pickle.loads(pickle.dumps(task)) == task
    (named,) = build_plan((ROOT / "worlds" / "paper_example.yaml",), ("volume",),
                          resolve_rulebooks(["keyhole"]), 0)
    assert named.rules == "keyhole" and named.rules_text is None  # shipped: found by name


def test_run_uses_the_text_when_the_file_is_gone(tmp_path: Path) -> None:
    """The worker runs the rulebook it was sent, after the file was deleted, under its name."""
    book = tmp_path / "mine.yaml"
    text = SHIPPED.read_text(encoding="utf-8")
    book.write_text(text, encoding="utf-8")
    (task,) = build_plan((ROOT / "worlds" / "paper_example.yaml",), ("volume",),
                         resolve_rulebooks([str(book)]), 0)
    book.unlink()  # as on a Dask worker without the campaign's disk
    row = run_task(task)
    assert row["error"] is None and row["outcome"] != "error"
    assert row["rulebook"] == "mine"
    without = run_task(replace(task, rules_text=None))  # what a worker did before: no such file
    assert without["outcome"] == "error" and "no such file" in without["error"]
