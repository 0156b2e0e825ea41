"""A worker runs task after task: it starts with a run's modules; reusing it changes no row."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import robot.model
from rex_bt.campaign.execute import _pool, run_task
from rex_bt.campaign.plan import build_plan, generate_worlds, resolve_rulebooks
from robot.boxes import Lru

LOADED = "__import__('sys').modules.keys() >= {'rex_bt.run.runner', 'pinocchio', 'coal'}"


def _without_wall(row: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in row.items() if k != "wall_s"}


def test_pool_workers_start_with_a_runs_modules_imported() -> None:
    """The forkserver preloads the runner, so a new worker has it before its first task."""
    pool = _pool(1)
    try:
        assert pool.submit(eval, LOADED).result(timeout=60) is True
    finally:
        pool.shutdown()


@pytest.mark.slow
def test_a_workers_later_runs_give_the_rows_of_first_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A world run again after others in one process (built arm models reused) keeps its row."""
    monkeypatch.setattr(robot.model, "_BUILT", Lru(8))  # the first load below builds
    worlds = generate_worlds(tmp_path, 1, 0, 2) + generate_worlds(tmp_path, 1, 2, 2)  # short runs
    first, second = build_plan(worlds, ("volume",), resolve_rulebooks(None), 0)
    rows = [_without_wall(run_task(t)) for t in (first, second, first, second)]
    assert rows[0]["error"] is None and rows[1]["error"] is None
    assert rows[0] != rows[1]
    assert rows[2:] == rows[:2]
