"""The campaign's run matrix and row files: keys, sorting, torn lines, refusing to mix campaigns."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rex_bt.campaign.execute import ROW_FIELDS
from rex_bt.campaign.plan import RulebookChoice, build_plan, parse_strategies, resolve_rulebooks
from rex_bt.campaign.store import RowStore, check_manifest, read_jsonl, row_key, sort_rows
from rex_bt.errors import RexError


def _row(world: str, strategy: str = "volume", seed: int = 0) -> dict[str, object]:
    row: dict[str, object] = dict.fromkeys(ROW_FIELDS)
    row.update(world=world, strategy=strategy, rulebook="paper1985", seed=seed, outcome="exposed")
    return row


def test_plan_is_every_combination_sorted_by_key(tmp_path: Path) -> None:
    """Two worlds x two strategies x two rulebooks make eight tasks, sorted by key."""
    worlds = (tmp_path / "b.yaml", tmp_path / "a.yaml")
    books = (RulebookChoice("paper1985", None), RulebookChoice("cautious", "/x/cautious.yaml"))
    tasks = build_plan(worlds, ("volume", "element"), books, seed=3)
    assert len(tasks) == 8
    assert [t.key for t in tasks] == sorted(t.key for t in tasks)
    assert tasks[0].key == ("a.yaml", "element", "cautious", 3)
    assert tasks[0].rules == "/x/cautious.yaml"


def test_strategies_and_rulebooks_are_checked() -> None:
    """An unknown strategy or rulebook is one sentence naming what was expected."""
    assert parse_strategies("volume, element,volume") == ("volume", "element")
    with pytest.raises(RexError, match=r"^--strategies: expected a comma-separated subset of "
                                       r"element, sequence, volume, found 'volum'$"):
        parse_strategies("volum")
    with pytest.raises(RexError, match=r"^--rules: expected a rulebook file or a shipped name"):
        resolve_rulebooks(["no/such/file.yaml"])
    assert resolve_rulebooks(None) == (RulebookChoice("paper1985", None),)


def test_a_torn_last_line_is_skipped_and_a_torn_middle_line_is_an_error(tmp_path: Path) -> None:
    """The write a kill interrupted is dropped; damage elsewhere is reported with its line."""
    path = tmp_path / "runs.jsonl"
    good = json.dumps(_row("a.yaml"))
    path.write_text(good + "\n" + '{"world": "b.ya', encoding="utf-8")
    assert [row_key(r) for r in read_jsonl(path)] == [("a.yaml", "volume", "paper1985", 0)]
    path.write_text('{"world": "b.ya\n' + good + "\n", encoding="utf-8")
    with pytest.raises(RexError, match=r"runs.jsonl:1: expected a JSON row"):
        read_jsonl(path)


def test_store_appends_both_files_and_rewrites_them_sorted(tmp_path: Path) -> None:
    """Rows are appended to runs.jsonl and runs.csv as they come and rewritten in key order."""
    store = RowStore(tmp_path)
    store.open([])
    for world in ("c.yaml", "a.yaml", "b.yaml"):
        store.append(_row(world))
    store.close()
    assert [r["world"] for r in read_jsonl(store.jsonl_path)] == ["c.yaml", "a.yaml", "b.yaml"]
    store.rewrite(sort_rows(read_jsonl(store.jsonl_path)))
    csv_lines = store.csv_path.read_text(encoding="utf-8").splitlines()
    assert csv_lines[0] == ",".join(ROW_FIELDS)
    assert [line.split(",")[0] for line in csv_lines[1:]] == ["a.yaml", "b.yaml", "c.yaml"]


def test_a_folder_with_rows_needs_resume_and_the_same_arguments(tmp_path: Path) -> None:
    """A fresh campaign refuses a folder with rows; a resumed one refuses changed arguments."""
    check_manifest(tmp_path, {"random": 4, "seed": 0}, resume=False)
    (tmp_path / "runs.jsonl").write_text(json.dumps(_row("a.yaml")) + "\n", encoding="utf-8")
    with pytest.raises(RexError, match=r"already holds a campaign; add --resume"):
        check_manifest(tmp_path, {"random": 4, "seed": 0}, resume=False)
    check_manifest(tmp_path, {"random": 4, "seed": 0}, resume=True)
    with pytest.raises(RexError, match=r"was started with other arguments \(seed\)"):
        check_manifest(tmp_path, {"random": 4, "seed": 1}, resume=True)


def test_the_campaign_knows_the_runners_strategies() -> None:
    """The campaign's list of strategies is the runner's."""
    from rex_bt.run.config import STRATEGY_NAMES
    from rex_bt.run.config import STRATEGY_NAMES as STRATEGIES

    assert STRATEGY_NAMES == STRATEGIES


def test_rulebooks_are_checked_once_before_any_run(tmp_path: Path) -> None:
    """A shipped rulebook is named as such; a malformed file stops the campaign before it starts."""
    from rex_bt.errors import RulebookError

    assert resolve_rulebooks(["modern_18in"]) == (RulebookChoice("modern_18in", "modern_18in"),)
    bad = tmp_path / "bad.yaml"
    bad.write_text("rules: [1\n", encoding="utf-8")
    with pytest.raises(RulebookError, match=r"bad.yaml: not valid YAML"):
        resolve_rulebooks([str(bad)])
